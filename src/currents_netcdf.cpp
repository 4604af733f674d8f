// iaco3d — CF NetCDF ocean-current files through libnetcdf (issue 21 item 1). Everything a file
// may get wrong is a MapError naming the file, the variable and what is allowed; lon/lat grids are
// resampled onto a regular grid of a metric CRS (the UTM zone of the centre, or target_epsg) with
// GDAL's coordinate transformations, and the east/north components rotated onto the grid's axes.
#include "currents_netcdf.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "iaco3d/core/files.hpp"
#include "iaco3d/maps/printable.hpp"

#ifdef IACO3D_HAVE_NETCDF
#include <netcdf.h>
#include <netcdf_mem.h>
#endif
#ifdef IACO3D_HAVE_GDAL
#include <cpl_error.h>
#include <ogr_spatialref.h>

#include "gdal_crs.hpp"
#endif

namespace iaco3d {

#ifdef IACO3D_HAVE_NETCDF
namespace {

/// Most samples of one velocity component (per variable, all records): 2^25 (256 MiB as doubles
/// while reading), e.g. 1000 × 1000 cells × 32 levels × 1 record.
constexpr double kMaxSamples = double(1 << 25);
/// A velocity above this is taken for a units error, not an ocean current [m/s].
constexpr double kMaxPlausibleSpeed = 20;

MapError fileError(const std::string& name, const std::string& what) {
  return MapError("currents file '" + detail::printable(name, 200) + "': " + what);
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}
std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

struct CloseNc {
  int id = -1;
  ~CloseNc() {
    if (id >= 0) nc_close(id);
  }
};

/// The bytes of a file, read at offsets (a file on disk or a buffer in memory).
struct Bytes {
  const unsigned char* mem = nullptr;
  std::ifstream* file = nullptr;
  std::uint64_t size = 0;

  bool read(std::uint64_t at, void* out, std::size_t n) const {
    if (at > size || n > size - at) return false;
    if (mem) {
      std::memcpy(out, mem + at, n);
      return true;
    }
    file->clear();
    file->seekg(std::streamoff(at));
    return bool(file->read(static_cast<char*>(out), std::streamsize(n)));
  }
};

/// Guards libnetcdf against the classic-format (CDF-1/2/5) header of a damaged file: libnetcdf
/// allocates what a header's counts declare before it finds the data missing (seen: a 724-byte
/// file that made it allocate 16 GiB). The header is walked once, strictly: every list tag is
/// the format's (or ABSENT), every type one of the format's, and every count (dimensions,
/// attributes, variables, name bytes, values, dimension ids) fits in the bytes left in the file;
/// else MapError. A header that passes is walked by libnetcdf the same way. netCDF-4 (HDF5) files
/// are not walked.
void checkClassicHeader(const Bytes& b, const std::string& name) {
  unsigned char magic[4];
  if (!b.read(0, magic, 4) || std::memcmp(magic, "CDF", 3) != 0) return;
  const int version = magic[3];
  if (version != 1 && version != 2 && version != 5) return;
  const std::size_t countBytes = version == 5 ? 8 : 4;
  std::uint64_t at = 4;
  auto damaged = [&](const std::string& what) {
    return fileError(
        name, "its header " + what + " (at byte " + detail::str(at) + "): a damaged NetCDF file");
  };
  auto big = [&](std::size_t n) -> std::uint64_t {  // a big-endian unsigned of n bytes
    unsigned char buf[8] = {0};
    if (!b.read(at, buf, n)) throw damaged("ends early");
    at += n;
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < n; ++i) v = (v << 8) | buf[i];
    return v;
  };
  auto fits = [&](std::uint64_t count, std::uint64_t each, const char* what) {
    const std::uint64_t left = b.size - std::min(at, b.size);
    if (count > left / each)
      throw damaged("declares " + detail::str(count) + " " + what + " in " + detail::str(left) +
                    " remaining bytes");
  };
  // a list: its tag (or ABSENT: 0 and a count of 0) and its count
  auto list = [&](std::uint64_t tag, std::uint64_t each, const char* what) {
    const std::uint64_t t = big(4), n = big(countBytes);
    if (t != tag && !(t == 0 && n == 0)) throw damaged("has a list tag " + detail::str(t));
    fits(n, each, what);
    return n;
  };
  auto skip = [&](std::uint64_t bytes) {
    fits(bytes, 1, "bytes");
    at += (bytes + 3) / 4 * 4;
  };
  auto skipName = [&] { skip(big(countBytes)); };
  // sizes of NC_BYTE .. NC_DOUBLE (CDF-1/2), .. NC_UINT64 (CDF-5)
  static const std::uint64_t kTypeSize[] = {0, 1, 1, 2, 4, 4, 8, 1, 2, 4, 8, 8};
  const std::uint64_t lastType = version == 5 ? 11 : 6;
  auto typeSize = [&] {
    const std::uint64_t t = big(4);
    if (t < 1 || t > lastType) throw damaged("has a type " + detail::str(t));
    return kTypeSize[t];
  };
  auto skipAttributes = [&] {
    const std::uint64_t n = list(12, 12, "attributes");  // NC_ATTRIBUTE
    for (std::uint64_t i = 0; i < n; ++i) {
      skipName();
      const std::uint64_t each = typeSize();
      const std::uint64_t count = big(countBytes);
      fits(count, each, "attribute values");
      skip(count * each);
    }
  };
  big(countBytes);                                       // numrecs
  const std::uint64_t dims = list(10, 8, "dimensions");  // NC_DIMENSION
  std::vector<bool> record;  // per dimension: the record (unlimited) one, length 0
  for (std::uint64_t i = 0; i < dims; ++i) {
    skipName();
    record.push_back(big(countBytes) == 0);
  }
  skipAttributes();
  const std::uint64_t vars = list(11, 16, "variables");  // NC_VARIABLE
  for (std::uint64_t i = 0; i < vars; ++i) {
    skipName();
    const std::uint64_t ndims = big(countBytes);
    fits(ndims, countBytes, "dimension ids");
    bool isRecord = false;
    for (std::uint64_t d = 0; d < ndims; ++d) {
      const std::uint64_t id = big(countBytes);
      if (id >= dims) throw damaged("names a dimension id beyond its dimensions");
      if (d == 0) isRecord = record[id];
    }
    skipAttributes();
    typeSize();
    const std::uint64_t vsize = big(countBytes);
    const std::uint64_t begin = big(version == 1 ? 4 : 8);
    // A fixed-size variable's data must be in the file (a truncated file: libnetcdf reads the
    // missing values as fill values, found by scripts/ros_stress.py through ~load_currents).
    if (!isRecord && (begin > b.size || vsize > b.size - begin))
      throw damaged("places a variable's " + detail::str(vsize) + " bytes at byte " +
                    detail::str(begin) + " of a " + detail::str(b.size) +
                    "-byte file: the file is truncated");
  }
}

/// The role of a dimension of the velocity variables.
enum class Role { kNone, kX, kY, kZ, kT };

struct Dim {
  int id = -1;
  std::string name;
  std::size_t len = 0;
  Role role = Role::kNone;
  int coord = -1;  ///< coordinate variable, -1 when there is none
};

struct Reader {
  int nc;
  std::string name;

  MapError error(const std::string& what) const { return fileError(name, what); }
  void check(int status, const std::string& what) const {
    if (status != NC_NOERR) throw error(what + " (" + nc_strerror(status) + ")");
  }

  std::string varName(int var) const {
    char buf[NC_MAX_NAME + 1] = {0};
    check(nc_inq_varname(nc, var, buf), "cannot read a variable's name");
    return buf;
  }
  /// A text attribute (NC_CHAR or a single NC_STRING), trimmed; nullopt when absent.
  std::optional<std::string> text(int var, const char* att) const {
    nc_type t = NC_NAT;
    std::size_t len = 0;
    if (nc_inq_att(nc, var, att, &t, &len) != NC_NOERR) return std::nullopt;
    if (t == NC_CHAR) {
      if (len > (1u << 20)) throw error(std::string("attribute ") + att + " is too long");
      std::string s(len, '\0');
      check(nc_get_att_text(nc, var, att, s.data()), std::string("cannot read attribute ") + att);
      s.erase(std::find(s.begin(), s.end(), '\0'), s.end());
      return trim(s);
    }
    if (t == NC_STRING && len == 1) {
      char* p = nullptr;
      check(nc_get_att_string(nc, var, att, &p), std::string("cannot read attribute ") + att);
      std::string s = p ? p : "";
      nc_free_string(1, &p);
      return trim(s);
    }
    return std::nullopt;
  }
  /// A numeric attribute's values (at most 16); empty when absent or not numeric.
  std::vector<double> numbers(int var, const char* att) const {
    nc_type t = NC_NAT;
    std::size_t len = 0;
    if (nc_inq_att(nc, var, att, &t, &len) != NC_NOERR) return {};
    if (t == NC_CHAR || t == NC_STRING || len == 0 || len > 16) return {};
    std::vector<double> v(len);
    check(nc_get_att_double(nc, var, att, v.data()), std::string("cannot read attribute ") + att);
    return v;
  }
  std::vector<int> dims(int var) const {
    int n = 0;
    check(nc_inq_varndims(nc, var, &n), "cannot read a variable's dimensions");
    std::vector<int> d(std::size_t(std::max(n, 0)));
    if (n > 0) check(nc_inq_vardimid(nc, var, d.data()), "cannot read a variable's dimensions");
    return d;
  }
  nc_type type(int var) const {
    nc_type t = NC_NAT;
    check(nc_inq_vartype(nc, var, &t), "cannot read a variable's type");
    return t;
  }
  static bool numeric(nc_type t) { return t >= NC_BYTE && t <= NC_UINT64 && t != NC_CHAR; }

  /// The velocity variable of one component: by standard_name, else by the usual names.
  int findVelocity(const char* standardName, std::initializer_list<const char*> names) const {
    int nvars = 0;
    check(nc_inq_nvars(nc, &nvars), "cannot list the variables");
    for (int v = 0; v < nvars; ++v)
      if (numeric(type(v)) && text(v, "standard_name") == std::string(standardName)) return v;
    for (const char* n : names) {
      int v = -1;
      if (nc_inq_varid(nc, n, &v) == NC_NOERR && numeric(type(v))) return v;
    }
    return -1;
  }
  std::string variableList() const {
    int nvars = 0;
    check(nc_inq_nvars(nc, &nvars), "cannot list the variables");
    std::string s;
    for (int v = 0; v < nvars && v < 30; ++v) s += (s.empty() ? "" : ", ") + varName(v);
    if (nvars > 30) s += ", ...";
    return s.empty() ? "none" : detail::printable(s, 400);
  }

  /// The dimension's role from its coordinate variable's axis, standard_name and units, else from
  /// its name.
  Dim describe(int dimid) const {
    Dim d;
    d.id = dimid;
    char buf[NC_MAX_NAME + 1] = {0};
    check(nc_inq_dim(nc, dimid, buf, &d.len), "cannot read a dimension");
    d.name = buf;
    int v = -1;
    if (nc_inq_varid(nc, buf, &v) == NC_NOERR && dims(v) == std::vector<int>{dimid} &&
        numeric(type(v)))
      d.coord = v;
    if (d.coord >= 0) {
      const std::string axis = lower(text(v, "axis").value_or(""));
      const std::string sn = lower(text(v, "standard_name").value_or(""));
      const std::string units = lower(text(v, "units").value_or(""));
      if (axis == "x" || sn == "longitude" || sn == "projection_x_coordinate" ||
          sn == "grid_longitude" || units.rfind("degrees_e", 0) == 0 ||
          units.rfind("degree_e", 0) == 0)
        d.role = Role::kX;
      else if (axis == "y" || sn == "latitude" || sn == "projection_y_coordinate" ||
               sn == "grid_latitude" || units.rfind("degrees_n", 0) == 0 ||
               units.rfind("degree_n", 0) == 0)
        d.role = Role::kY;
      else if (axis == "z" || sn == "depth" || sn == "altitude" || sn == "height" ||
               text(v, "positive"))
        d.role = Role::kZ;
      else if (axis == "t" || sn == "time" || units.find(" since ") != std::string::npos)
        d.role = Role::kT;
    }
    if (d.role == Role::kNone) {
      const std::string n = lower(d.name);
      if (n == "x" || n == "lon" || n == "longitude" || n == "nav_lon") d.role = Role::kX;
      if (n == "y" || n == "lat" || n == "latitude" || n == "nav_lat") d.role = Role::kY;
      if (n == "z" || n == "depth" || n == "lev" || n == "level" || n == "deptht")
        d.role = Role::kZ;
      if (n == "time" || n == "t" || n == "time_counter") d.role = Role::kT;
    }
    return d;
  }

  std::vector<double> values(int var, std::size_t n, const std::string& what) const {
    if (double(n) > kMaxSamples)
      throw error("the " + what + " has " + detail::str(n) + " values: allowed at most " +
                  detail::str(kMaxSamples));
    std::vector<double> out(n);
    if (n) check(nc_get_var_double(nc, var, out.data()), "cannot read the " + what);
    return out;
  }

  /// The value the library fills unwritten data with (declared or the type's default).
  std::optional<double> fillValue(int var) const {
    const auto declared = numbers(var, "_FillValue");
    if (!declared.empty()) return declared[0];
    int noFill = 0;
    unsigned char buf[8] = {0};
    const nc_type t = type(var);
    if (nc_inq_var_fill(nc, var, &noFill, buf) != NC_NOERR || noFill) return std::nullopt;
    switch (t) {
      case NC_BYTE: return double(*reinterpret_cast<signed char*>(buf));
      case NC_UBYTE: return double(buf[0]);
      case NC_SHORT: {
        std::int16_t x;
        std::memcpy(&x, buf, 2);
        return double(x);
      }
      case NC_USHORT: {
        std::uint16_t x;
        std::memcpy(&x, buf, 2);
        return double(x);
      }
      case NC_INT: {
        std::int32_t x;
        std::memcpy(&x, buf, 4);
        return double(x);
      }
      case NC_UINT: {
        std::uint32_t x;
        std::memcpy(&x, buf, 4);
        return double(x);
      }
      case NC_FLOAT: {
        float x;
        std::memcpy(&x, buf, 4);
        return double(x);
      }
      case NC_DOUBLE: {
        double x;
        std::memcpy(&x, buf, 8);
        return x;
      }
      default: return std::nullopt;
    }
  }
};

/// The factor from the velocity's units to m/s; throws for unknown units.
double velocityFactor(const Reader& r, int var, const std::string& vname) {
  const auto u = r.text(var, "units");
  if (!u)
    throw r.error("velocity variable '" + detail::printable(vname) +
                  "' states no units: unknown units (allowed m/s or cm/s)");
  std::string s = lower(*u);
  s.erase(std::remove(s.begin(), s.end(), ' '), s.end());
  for (const char* m :
       {"m/s", "ms-1", "ms**-1", "ms^-1", "m.s-1", "m/sec", "meter/second", "meters/second",
        "metre/second", "metres/second", "metersecond-1", "meterssecond-1", "metresecond-1",
        "metressecond-1", "meterspersecond", "metrespersecond"})
    if (s == m) return 1.0;
  for (const char* c :
       {"cm/s", "cms-1", "cms**-1", "cms^-1", "cm.s-1", "cm/sec", "centimeter/second",
        "centimeters/second", "centimetre/second", "centimetres/second", "centimeterspersecond"})
    if (s == c) return 0.01;
  throw r.error("velocity variable '" + detail::printable(vname) + "' has unknown units '" +
                detail::printable(*u, 60) + "': allowed m/s or cm/s (m s-1, cm s-1, ...)");
}

/// Seconds per unit of a CF time axis "UNIT since DATE"; the DATE part in `epoch`.
double timeFactor(const Reader& r, const std::string& units, std::string& epoch) {
  const std::string l = lower(units);
  const auto at = l.find(" since ");
  if (at == std::string::npos)
    throw r.error("unusable time axis: units '" + detail::printable(units, 60) +
                  "' are not 'seconds|minutes|hours|days since DATE'");
  const std::string unit = trim(l.substr(0, at));
  epoch = trim(units.substr(at + 7));
  for (const char* s : {"seconds", "second", "secs", "sec", "s"})
    if (unit == s) return 1;
  for (const char* s : {"minutes", "minute", "mins", "min"})
    if (unit == s) return 60;
  for (const char* s : {"hours", "hour", "hrs", "hr", "h"})
    if (unit == s) return 3600;
  for (const char* s : {"days", "day", "d"})
    if (unit == s) return 86400;
  throw r.error("unusable time axis: unit '" + detail::printable(unit, 30) +
                "' (allowed seconds, minutes, hours or days since a date; months and years "
                "depend on the calendar)");
}

/// Days from 1970-01-01 to y-m-d, proleptic Gregorian (H. Hinnant's days_from_civil).
long long daysFromCivil(long long y, unsigned m, unsigned d) {
  y -= m <= 2;
  const long long era = (y >= 0 ? y : y - 399) / 400;
  const unsigned yoe = unsigned(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + (long long)doe - 719468;
}
void civilFromDays(long long z, long long& y, unsigned& m, unsigned& d) {
  z += 719468;
  const long long era = (z >= 0 ? z : z - 146096) / 146097;
  const unsigned doe = unsigned(z - era * 146097);
  const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  y = (long long)yoe + era * 400;
  const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const unsigned mp = (5 * doy + 2) / 153;
  d = doy - (153 * mp + 2) / 5 + 1;
  m = mp < 10 ? mp + 3 : mp - 9;
  y += m <= 2;
}

/// The ISO 8601 time of `offset_s` seconds after a CF epoch "YYYY-MM-DD[ hh:mm:ss][Z]" in the
/// standard calendar; "" when the epoch cannot be parsed.
std::string isoTime(const std::string& epoch, double offset_s) {
  int Y = 0, M = 0, D = 0, h = 0, mi = 0;
  double s = 0;
  const int n = std::sscanf(epoch.c_str(), "%d-%d-%d%*[ T]%d:%d:%lf", &Y, &M, &D, &h, &mi, &s);
  if (n < 3 || M < 1 || M > 12 || D < 1 || D > 31 || h < 0 || h > 24 || mi < 0 || mi > 59 ||
      !(s >= 0 && s < 61))
    return "";
  const double total = double(daysFromCivil(Y, unsigned(M), unsigned(D))) * 86400 + h * 3600 +
                       mi * 60 + s + offset_s;
  if (!std::isfinite(total) || std::abs(total) > 1e14) return "";
  const double days = std::floor(total / 86400);
  double rest = total - days * 86400;
  long long y = 0;
  unsigned m = 0, d = 0;
  civilFromDays((long long)days, y, m, d);
  const int hh = int(rest / 3600);
  rest -= hh * 3600;
  const int mm = int(rest / 60);
  rest -= mm * 60;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04lld-%02u-%02uT%02d:%02d:%02dZ", y, m, d, hh, mm,
                int(std::floor(rest)));
  return buf;
}

/// One axis, read and put in increasing order: `reversed` says the file's order was decreasing.
struct ReadAxis {
  GridAxis axis;
  bool reversed = false;
};

ReadAxis increasing(const Reader& r, std::vector<double> v, const std::string& what) {
  ReadAxis a;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      throw r.error("the " + what + " axis has a non-finite value at index " + detail::str(i));
  if (v.size() > 1 && v[1] < v[0]) {
    std::reverse(v.begin(), v.end());
    a.reversed = true;
  }
  for (std::size_t i = 1; i < v.size(); ++i)
    if (!(v[i] > v[i - 1]))
      throw r.error("the " + what + " axis is not strictly monotonic at index " + detail::str(i) +
                    " (" + detail::str(v[i - 1]) + ", " + detail::str(v[i]) + ")");
  a.axis.values = std::move(v);
  return a;
}

/// Metres per unit of a projected x/y axis; 0 for degrees; throws for anything else.
double horizontalFactor(const Reader& r, const Dim& d) {
  const std::string units = lower(r.text(d.coord, "units").value_or(""));
  const std::string sn = lower(r.text(d.coord, "standard_name").value_or(""));
  if (units.rfind("degree", 0) == 0 || sn == "longitude" || sn == "latitude") return 0;
  if (units == "m" || units == "meter" || units == "meters" || units == "metre" ||
      units == "metres")
    return 1;
  if (units == "km" || units == "kilometer" || units == "kilometers" || units == "kilometre" ||
      units == "kilometres")
    return 1000;
  throw r.error("the " + detail::printable(d.name) + " axis has unknown units '" +
                detail::printable(units, 40) +
                "': allowed metres (m, km) of a projected CRS or degrees of longitude/latitude");
}

/// The CRS a projected file states through grid_mapping ("" when none).
std::string projectedCrs(const Reader& r, int uvar) {
  const auto gm = r.text(uvar, "grid_mapping");
  int v = -1;
  if (!gm || nc_inq_varid(r.nc, gm->c_str(), &v) != NC_NOERR) return "";
  if (const auto code = r.text(v, "epsg_code")) return detail::printable(*code, 40);
#ifdef IACO3D_HAVE_GDAL
  for (const char* att : {"crs_wkt", "spatial_ref"})
    if (const auto wkt = r.text(v, att)) {
      OGRSpatialReference s;
      if (s.importFromWkt(wkt->c_str()) == OGRERR_NONE) return detail::crsLabel(s);
    }
#endif
  return detail::printable(r.text(v, "grid_mapping_name").value_or(*gm), 80);
}

/// The raw samples of one component in the output order ((t · nz + k) · ny + j) · nx + i, in m/s,
/// NaN for fill values.
std::vector<float> readComponent(const Reader& r, int var, const std::string& vname,
                                 const std::vector<Dim>& dims, const ReadAxis* axes[4]) {
  const double factor = velocityFactor(r, var, vname);
  double total = 1;
  for (const Dim& d : dims) total *= double(d.len);
  const std::vector<double> raw = r.values(var, std::size_t(total), "velocity " + vname);
  const std::optional<double> fill = r.fillValue(var);
  std::vector<double> missing = r.numbers(var, "missing_value");
  std::vector<double> range = r.numbers(var, "valid_range");
  const std::vector<double> vmin = r.numbers(var, "valid_min"), vmax = r.numbers(var, "valid_max");
  double lo = -std::numeric_limits<double>::infinity(), hi = -lo;
  if (range.size() == 2) lo = range[0], hi = range[1];
  if (!vmin.empty()) lo = vmin[0];
  if (!vmax.empty()) hi = vmax[0];
  const std::vector<double> scale = r.numbers(var, "scale_factor");
  const std::vector<double> offset = r.numbers(var, "add_offset");
  const double a = scale.empty() ? 1.0 : scale[0], b = offset.empty() ? 0.0 : offset[0];
  if (!std::isfinite(a) || !std::isfinite(b))
    throw r.error("velocity " + detail::printable(vname) +
                  " has a non-finite scale_factor or "
                  "add_offset");
  const bool nanFill = fill && std::isnan(*fill);
  // Output sizes and the file strides of each role (0 for a role the variable lacks).
  std::size_t n[4] = {1, 1, 1, 1}, stride[4] = {0, 0, 0, 0};  // x, y, z, t
  std::size_t s = 1;
  for (std::size_t d = dims.size(); d-- > 0;) {
    const int k = dims[d].role == Role::kX   ? 0
                  : dims[d].role == Role::kY ? 1
                  : dims[d].role == Role::kZ ? 2
                  : dims[d].role == Role::kT ? 3
                                             : -1;
    if (k >= 0) n[k] = dims[d].len, stride[k] = s;
    s *= dims[d].len;
  }
  std::vector<float> out(static_cast<std::size_t>(total));
  std::size_t at = 0;
  for (std::size_t t = 0; t < n[3]; ++t)
    for (std::size_t z = 0; z < n[2]; ++z)
      for (std::size_t y = 0; y < n[1]; ++y)
        for (std::size_t x = 0; x < n[0]; ++x) {
          const std::size_t c[4] = {x, y, z, t};
          std::size_t src = 0;
          for (int k = 0; k < 4; ++k)
            src += (axes[k] && axes[k]->reversed ? n[k] - 1 - c[k] : c[k]) * stride[k];
          const double v = raw[src];
          const bool isFill = (fill && v == *fill) || (nanFill && std::isnan(v)) ||
                              std::find(missing.begin(), missing.end(), v) != missing.end() ||
                              v < lo || v > hi;
          if (isFill) {
            out[at++] = std::numeric_limits<float>::quiet_NaN();
            continue;
          }
          if (!std::isfinite(v))
            throw r.error("velocity " + detail::printable(vname) + " holds " +
                          (std::isnan(v) ? "NaN" : "an infinite value") + " at index " +
                          detail::str(src) +
                          " that is no declared fill value (_FillValue, missing_value): NaN/inf "
                          "velocities are refused");
          const double ms = (v * a + b) * factor;
          if (!(std::abs(ms) <= kMaxPlausibleSpeed))
            throw r.error("velocity " + detail::printable(vname) + " of " + detail::str(ms) +
                          " m/s at index " + detail::str(src) + ": allowed at most " +
                          detail::str(kMaxPlausibleSpeed) + " m/s (wrong units?)");
          out[at++] = float(ms);
        }
  return out;
}

/// Each component is at most kMaxPlausibleSpeed (readComponent); the speed, |(u, v, w)| of a
/// sample, must be too (found by fuzz_currents: two components of 19 m/s each were accepted).
void requirePlausibleSpeeds(const Reader& r, const std::vector<float>& u,
                            const std::vector<float>& v, const std::vector<float>& w) {
  for (std::size_t i = 0; i < u.size(); ++i) {
    const double c = w.empty() ? 0.0 : double(w[i]);
    const double speed = std::sqrt(double(u[i]) * u[i] + double(v[i]) * v[i] + c * c);
    if (speed > kMaxPlausibleSpeed)  // NaN (a fill value) is no speed
      throw r.error("a current of " + detail::str(speed) + " m/s at sample " + detail::str(i) +
                    ": allowed at most " + detail::str(kMaxPlausibleSpeed) + " m/s (wrong units?)");
  }
}

#ifdef IACO3D_HAVE_GDAL
/// Resamples a lon/lat field onto a regular grid of a metric CRS: the largest axis-aligned box
/// inside the transformed lon/lat rectangle, at the field's own spacing (at its centre);
/// east/north components rotated onto the grid's x/y by the local direction of north.
void toMetric(const Reader& r, CurrentsFile& f, const CurrentsFileOptions& o, GridAxis lon,
              GridAxis lat, const GridAxis& z, const GridAxis& t, const std::vector<float>& u,
              const std::vector<float>& v, const std::vector<float>& w) {
  if (lon.size() < 2 || lat.size() < 2)
    throw r.error("a lon/lat grid needs at least 2 longitudes and 2 latitudes");
  if (lon.values.front() < -540 || lon.values.back() > 540 || lat.values.front() < -90 ||
      lat.values.back() > 90)
    throw r.error("longitudes " + detail::str(lon.values.front()) + " .. " +
                  detail::str(lon.values.back()) + " or latitudes " +
                  detail::str(lat.values.front()) + " .. " + detail::str(lat.values.back()) +
                  " are outside the Earth's");
  const double lon0 = 0.5 * (lon.values.front() + lon.values.back());
  const double lat0 = 0.5 * (lat.values.front() + lat.values.back());
  int epsg = o.target_epsg;
  if (epsg == 0) {
    const double l = std::remainder(lon0, 360.0);
    epsg = (lat0 >= 0 ? 32600 : 32700) + std::clamp(int(std::floor((l + 180) / 6)) + 1, 1, 60);
  }
  OGRSpatialReference geo, target;
  geo.importFromEPSG(4326);
  if (target.importFromEPSG(epsg) != OGRERR_NONE || !target.IsProjected() ||
      std::abs(target.GetLinearUnits() - 1.0) > 1e-12)
    throw r.error("target_epsg = " + detail::str(epsg) + " is not a metric projected CRS");
  geo.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  target.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  struct Quiet {  // PROJ's complaints become our messages, not stderr lines
    Quiet() { CPLPushErrorHandler(CPLQuietErrorHandler); }
    ~Quiet() { CPLPopErrorHandler(); }
  } quiet;
  std::unique_ptr<OGRCoordinateTransformation> fwd(
      OGRCreateCoordinateTransformation(&geo, &target));
  std::unique_ptr<OGRCoordinateTransformation> inv(
      OGRCreateCoordinateTransformation(&target, &geo));
  if (!fwd || !inv) throw r.error("GDAL cannot transform lon/lat to EPSG:" + detail::str(epsg));
  auto project = [&](double x, double y) {
    double px = x, py = y;
    if (!fwd->Transform(1, &px, &py) || !std::isfinite(px) || !std::isfinite(py))
      throw r.error("lon/lat (" + detail::str(x) + ", " + detail::str(y) +
                    ") cannot be put into EPSG:" + detail::str(epsg));
    return Eigen::Vector2d(px, py);
  };
  // the inner box: the innermost point of each transformed edge
  const double L0 = lon.values.front(), L1 = lon.values.back();
  const double B0 = lat.values.front(), B1 = lat.values.back();
  double xlo = -kInf, xhi = kInf, ylo = -kInf, yhi = kInf;
  constexpr int kEdge = 64;
  for (int s = 0; s <= kEdge; ++s) {
    const double fl = L0 + (L1 - L0) * s / kEdge, fb = B0 + (B1 - B0) * s / kEdge;
    xlo = std::max(xlo, project(L0, fb).x());
    xhi = std::min(xhi, project(L1, fb).x());
    ylo = std::max(ylo, project(fl, B0).y());
    yhi = std::min(yhi, project(fl, B1).y());
  }
  const auto [ci, cf] = lon.locate(lon0);
  const auto [cj, cg] = lat.locate(lat0);
  (void)cf;
  (void)cg;
  const double h =
      std::min((project(lon.values[ci + 1], lat0) - project(lon.values[ci], lat0)).norm(),
               (project(lon0, lat.values[cj + 1]) - project(lon0, lat.values[cj])).norm());
  if (!(xhi > xlo) || !(yhi > ylo) || !(h > 0))
    throw r.error("the lon/lat grid covers no area in EPSG:" + detail::str(epsg));
  const double nxd = std::floor((xhi - xlo) / h) + 1, nyd = std::floor((yhi - ylo) / h) + 1;
  if (nxd * nyd * double(z.size() * t.size()) > kMaxSamples)
    throw r.error("the lon/lat grid resampled at " + detail::str(h) + " m would have " +
                  detail::str(nxd * nyd * double(z.size() * t.size())) +
                  " samples: allowed at most " + detail::str(kMaxSamples));
  const std::size_t nx = std::size_t(nxd), ny = std::size_t(nyd), nz = z.size(), nt = t.size();
  GridAxis X, Y;
  for (std::size_t i = 0; i < nx; ++i) X.values.push_back(xlo + h * double(i));
  for (std::size_t j = 0; j < ny; ++j) Y.values.push_back(ylo + h * double(j));
  std::vector<float> U(nx * ny * nz * nt), V(U.size()), W(w.empty() ? 0 : U.size());
  const std::size_t snx = lon.size(), sny = lat.size();
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      double gx = X.values[i], gy = Y.values[j];
      if (!inv->Transform(1, &gx, &gy) || !std::isfinite(gx) || !std::isfinite(gy))
        throw r.error("a grid point cannot be put back into lon/lat");
      const Eigen::Vector2d p = project(gx, gy);
      Eigen::Vector2d north = project(gx, std::min(gy + 1e-4, 90.0)) - p;
      north.normalize();
      const Eigen::Vector2d east(north.y(), -north.x());
      const bool inside = gx >= L0 && gx <= L1 && gy >= B0 && gy <= B1;
      const auto [si, fx] = lon.locate(gx);
      const auto [sj, fy] = lat.locate(gy);
      for (std::size_t n = 0; n < nz * nt; ++n) {
        double su = 0, sv = 0, sw = 0;
        bool known = inside;
        for (int c = 0; c < 4 && known; ++c) {
          const int di = c & 1, dj = c >> 1;
          const double wg = (di ? fx : 1 - fx) * (dj ? fy : 1 - fy);
          if (wg == 0) continue;
          const std::size_t at = (n * sny + sj + std::size_t(dj)) * snx + si + std::size_t(di);
          if (std::isnan(u[at]) || std::isnan(v[at]) || (!w.empty() && std::isnan(w[at]))) {
            known = false;
            break;
          }
          su += wg * u[at];
          sv += wg * v[at];
          if (!w.empty()) sw += wg * w[at];
        }
        const std::size_t out = (n * ny + j) * nx + i;
        const Eigen::Vector2d g = su * east + sv * north;
        U[out] = known ? float(g.x()) : NAN;
        V[out] = known ? float(g.y()) : NAN;
        if (!W.empty()) W[out] = known ? float(sw) : NAN;
      }
    }
  f.field = GridCurrents(X, Y, z, t, std::move(U), std::move(V), std::move(W), o.outside);
  f.crs = "EPSG:" + detail::str(epsg);
  f.crs_source = "EPSG:4326 (longitude/latitude degrees)";
}
#endif

CurrentsFile readOpen(int nc, const std::string& name, const CurrentsFileOptions& options) {
  CurrentsFileOptions o = options;
  o.validate();
  const Reader r{nc, name};
  CurrentsFile f;
  const int uvar = r.findVelocity("eastward_sea_water_velocity", {"u", "uo", "water_u"});
  const int vvar = r.findVelocity("northward_sea_water_velocity", {"v", "vo", "water_v"});
  const int wvar = r.findVelocity("upward_sea_water_velocity", {"w", "wo", "water_w"});
  if (uvar < 0 || vvar < 0)
    throw r.error(std::string("no velocity variable: no ") + (uvar < 0 ? "eastward" : "northward") +
                  " component (standard_name eastward_sea_water_velocity / "
                  "northward_sea_water_velocity, or a variable u/v, uo/vo, water_u/water_v); "
                  "the file has: " +
                  r.variableList());
  f.u_name = detail::printable(r.varName(uvar));
  f.v_name = detail::printable(r.varName(vvar));
  const std::vector<int> udims = r.dims(uvar);
  if (r.dims(vvar) != udims)
    throw r.error("mismatched dimensions: " + f.u_name + " and " + f.v_name +
                  " are not defined on the same dimensions");
  if (wvar >= 0) {
    f.w_name = detail::printable(r.varName(wvar));
    if (r.dims(wvar) != udims)
      throw r.error("mismatched dimensions: " + f.w_name + " is not defined on the dimensions of " +
                    f.u_name);
  }
  std::vector<Dim> dims;
  const Dim* role[4] = {nullptr, nullptr, nullptr, nullptr};  // x, y, z, t
  for (int id : udims) dims.push_back(r.describe(id));
  for (const Dim& d : dims) {
    const int k = d.role == Role::kX   ? 0
                  : d.role == Role::kY ? 1
                  : d.role == Role::kZ ? 2
                  : d.role == Role::kT ? 3
                                       : -1;
    if (k < 0) {
      if (d.len == 1) continue;
      throw r.error("mismatched dimensions: dimension '" + detail::printable(d.name) + "' (" +
                    detail::str(d.len) + ") of " + f.u_name +
                    " is none of time, depth, y|lat, x|lon");
    }
    if (role[k])
      throw r.error("mismatched dimensions: '" + detail::printable(role[k]->name) + "' and '" +
                    detail::printable(d.name) + "' of " + f.u_name + " are both " +
                    (k == 0   ? "x"
                     : k == 1 ? "y"
                     : k == 2 ? "depth"
                              : "time") +
                    " axes");
    role[k] = &d;
  }
  if (!role[0] || !role[1] || role[0]->coord < 0 || role[1]->coord < 0)
    throw r.error("mismatched dimensions: " + f.u_name +
                  " needs an x|lon and a y|lat dimension, each with its coordinate variable");
  ReadAxis axes[4];
  const ReadAxis* ax[4] = {nullptr, nullptr, nullptr, nullptr};
  // x, y
  const double hx = horizontalFactor(r, *role[0]), hy = horizontalFactor(r, *role[1]);
  if ((hx == 0) != (hy == 0))
    throw r.error("mismatched dimensions: one horizontal axis is in degrees, the other in metres");
  for (int k = 0; k < 2; ++k) {
    std::vector<double> c = r.values(role[k]->coord, role[k]->len, k ? "y axis" : "x axis");
    const double s = k ? hy : hx;
    if (s > 0)
      for (double& x : c) x *= s;
    axes[k] = increasing(r, std::move(c), k ? "y" : "x");
    ax[k] = &axes[k];
  }
  // depth: z = elevation, up
  if (role[2] && role[2]->coord >= 0) {
    const Dim& d = *role[2];
    std::vector<double> c = r.values(d.coord, d.len, "depth axis");
    const std::string pos = lower(r.text(d.coord, "positive").value_or(""));
    const std::string sn = lower(r.text(d.coord, "standard_name").value_or(""));
    const std::string units = lower(r.text(d.coord, "units").value_or("m"));
    bool down;
    if (pos == "down")
      down = true;
    else if (pos == "up")
      down = false;
    else if (pos.empty() && (sn == "depth" || lower(d.name).find("depth") != std::string::npos))
      down = true;
    else if (pos.empty() && (sn == "altitude" || sn == "height"))
      down = false;
    else
      throw r.error("the vertical axis '" + detail::printable(d.name) +
                    "' states no usable positive ('" + detail::printable(pos, 20) +
                    "'): allowed positive = down or up");
    if (units != "m" && units != "meter" && units != "meters" && units != "metre" &&
        units != "metres")
      throw r.error("the vertical axis '" + detail::printable(d.name) + "' has unknown units '" +
                    detail::printable(units, 30) + "': allowed metres");
    if (down)
      for (double& x : c) x = -x;
    axes[2] = increasing(r, std::move(c), "depth");
    ax[2] = &axes[2];
  } else if (role[2] && role[2]->len > 1) {
    throw r.error("mismatched dimensions: the depth dimension '" +
                  detail::printable(role[2]->name) + "' has no coordinate variable");
  } else {
    axes[2].axis.values = {0.0};
  }
  // time
  if (role[3] && (role[3]->coord >= 0 || role[3]->len > 1)) {
    const Dim& d = *role[3];
    if (d.coord < 0)
      throw r.error("unusable time axis: dimension '" + detail::printable(d.name) +
                    "' has no coordinate variable");
    const auto units = r.text(d.coord, "units");
    if (!units) throw r.error("unusable time axis: it states no units");
    std::string epoch;
    const double factor = timeFactor(r, *units, epoch);
    std::vector<double> c = r.values(d.coord, d.len, "time axis");
    for (std::size_t i = 0; i < c.size(); ++i)
      if (!std::isfinite(c[i]) || (i > 0 && !(c[i] > c[i - 1])))
        throw r.error("unusable time axis: values not finite and strictly increasing at index " +
                      detail::str(i));
    const double t0 = c.empty() ? 0 : c[0];
    for (double& x : c) x = (x - t0) * factor;
    f.time_offset_s = t0 * factor;
    const std::string cal = lower(r.text(d.coord, "calendar").value_or("standard"));
    const bool gregorian = cal == "standard" || cal == "gregorian" || cal == "proleptic_gregorian";
    f.time_origin = gregorian ? isoTime(epoch, f.time_offset_s) : "";
    if (f.time_origin.empty())
      f.time_origin = detail::str(t0) + " " + detail::printable(*units, 60) + " (calendar " +
                      detail::printable(cal, 20) + ")";
    axes[3] = increasing(r, std::move(c), "time");
    ax[3] = &axes[3];
  } else {
    axes[3].axis.values = {0.0};
  }
  const std::vector<float> u = readComponent(r, uvar, f.u_name, dims, ax);
  const std::vector<float> v = readComponent(r, vvar, f.v_name, dims, ax);
  const std::vector<float> w =
      wvar >= 0 ? readComponent(r, wvar, f.w_name, dims, ax) : std::vector<float>{};
  requirePlausibleSpeeds(r, u, v, w);
  if (hx == 0) {
#ifdef IACO3D_HAVE_GDAL
    toMetric(r, f, o, axes[0].axis, axes[1].axis, axes[2].axis, axes[3].axis, u, v, w);
#else
    throw r.error(
        "is in longitude/latitude degrees: putting it into a metric CRS needs GDAL, "
        "which this build lacks");
#endif
  } else {
    try {
      f.field =
          GridCurrents(axes[0].axis, axes[1].axis, axes[2].axis, axes[3].axis, u, v, w, o.outside);
    } catch (const MapError& e) {
      throw r.error(e.what());
    }
    f.crs = projectedCrs(r, uvar);
  }
  f.fill_values = f.field.fillCount();
  return f;
}

}  // namespace

double isoSeconds(const std::string& iso) {
  // YYYY-MM-DD[Thh:mm[:ss[.fff]]][Z | ±hh[:mm]] (a space in place of the T too)
  int Y = 0, M = 0, D = 0, h = 0, mi = 0, used = 0;
  double s = 0;
  const char* c = iso.c_str();
  if (std::sscanf(c, "%5d-%2d-%2d%n", &Y, &M, &D, &used) != 3)
    return std::numeric_limits<double>::quiet_NaN();
  c += used;
  if (*c == 'T' || *c == ' ') {
    ++c;
    if (std::sscanf(c, "%2d:%2d%n", &h, &mi, &used) != 2)
      return std::numeric_limits<double>::quiet_NaN();
    c += used;
    if (*c == ':') {
      if (std::sscanf(c + 1, "%lf%n", &s, &used) != 1 || !std::isdigit(c[1]))
        return std::numeric_limits<double>::quiet_NaN();
      c += 1 + used;
    }
  }
  double zone = 0;  // seconds east of UTC
  if (*c == 'Z') {
    ++c;
  } else if (*c == '+' || *c == '-') {
    int zh = 0, zm = 0;
    const int sign = *c == '-' ? -1 : 1;
    if (std::sscanf(c + 1, "%2d%n", &zh, &used) != 1)
      return std::numeric_limits<double>::quiet_NaN();
    c += 1 + used;
    if (*c == ':' && std::sscanf(c + 1, "%2d%n", &zm, &used) == 1) c += 1 + used;
    zone = sign * (zh * 3600.0 + zm * 60.0);
  }
  if (*c != '\0' || M < 1 || M > 12 || D < 1 || D > 31 || h < 0 || h > 24 || mi < 0 || mi > 59 ||
      !(s >= 0 && s < 61))
    return std::numeric_limits<double>::quiet_NaN();
  return double(daysFromCivil(Y, unsigned(M), unsigned(D))) * 86400 + h * 3600 + mi * 60 + s - zone;
}

std::string isoTimeAfter(const std::string& origin, double offset_s) {
  return isoTime(origin, offset_s);
}

bool haveNetcdf() { return true; }

CurrentsFile readCurrentsNetcdf(const std::string& path, const CurrentsFileOptions& options) {
  const std::uintmax_t size = requireRegularFile(path, "currents file");
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw fileError(path, "cannot be opened");
    checkClassicHeader(Bytes{nullptr, &in, size}, path);
  }
  CloseNc nc;
  const int status = nc_open(path.c_str(), NC_NOWRITE, &nc.id);
  if (status != NC_NOERR) {
    nc.id = -1;
    throw fileError(
        path, std::string("not a NetCDF file libnetcdf can open (") + nc_strerror(status) + ")");
  }
  return readOpen(nc.id, path, options);
}

CurrentsFile readCurrentsNetcdfMemory(const void* data, std::size_t size, const std::string& name,
                                      const CurrentsFileOptions& options) {
  checkClassicHeader(Bytes{static_cast<const unsigned char*>(data), nullptr, size}, name);
  CloseNc nc;
  const int status = nc_open_mem(name.c_str(), NC_NOWRITE, size, const_cast<void*>(data), &nc.id);
  if (status != NC_NOERR) {
    nc.id = -1;
    throw fileError(
        name, std::string("not a NetCDF file libnetcdf can open (") + nc_strerror(status) + ")");
  }
  return readOpen(nc.id, name, options);
}

#else
bool haveNetcdf() { return false; }

double isoSeconds(const std::string&) { return std::numeric_limits<double>::quiet_NaN(); }
std::string isoTimeAfter(const std::string&, double) { return ""; }

CurrentsFile readCurrentsNetcdf(const std::string& path, const CurrentsFileOptions&) {
  throw MapError("cannot read currents file '" + path +
                 "': this build has no NetCDF support (libnetcdf-dev not found)");
}
CurrentsFile readCurrentsNetcdfMemory(const void*, std::size_t, const std::string& name,
                                      const CurrentsFileOptions&) {
  throw MapError("cannot read currents file '" + name +
                 "': this build has no NetCDF support (libnetcdf-dev not found)");
}
#endif

}  // namespace iaco3d
