// iaco3d — a bathymetry (seabed elevation) grid as a map source, and the ESRI ASCII reader.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "iaco3d/core/files.hpp"
#include "iaco3d/core/options.hpp"
#include "iaco3d/maps/printable.hpp"
#include "iaco3d/search/lattice.hpp"

namespace iaco3d {

/// A regular grid of seabed elevations [m, z up, negative below sea level].
/// Cell (i, j) has its centre at (x0 + (i + ½)·cell, y0 + (j + ½)·cell); i runs along x (west →
/// east) and j along y (south → north). NaN marks NODATA.
struct BathymetryGrid {
  Eigen::ArrayXXd elevation;  ///< (ncols, nrows) = (along x, along y)
  double xll = 0;             ///< x of the grid's lower-left corner [m]
  double yll = 0;             ///< y of the grid's lower-left corner [m]
  double cell = 1;            ///< cell size [m]
  /// The grid's coordinate reference system, metric: "EPSG:32610", a CRS name, or "" when the
  /// file does not state one (then the coordinates are taken as metres).
  std::string crs;
  /// The CRS the file was in when the reader reprojected it to `crs` (e.g. "EPSG:4326"), else "".
  std::string crs_source;

  /// Largest grid accepted [cells]: the smallest lattice over a grid has 2 levels per cell, so
  /// a larger grid could not be planned on anyway; 8 bytes a cell, 800 MB.
  static constexpr long long kMaxCells = LatticeGeometry::kMaxNodes / 2;

  int ncols() const { return int(elevation.rows()); }
  int nrows() const { return int(elevation.cols()); }
  double xmax() const { return xll + cell * ncols(); }
  double ymax() const { return yll + cell * nrows(); }

  /// Deepest seabed point [m] (NODATA ignored); throws MapError when every cell is NODATA.
  double minElevation() const {
    double m = std::numeric_limits<double>::infinity();
    for (Eigen::Index c = 0; c < elevation.size(); ++c)
      if (std::isfinite(elevation(c))) m = std::min(m, elevation(c));
    if (!std::isfinite(m)) throw MapError("bathymetry grid holds no data (every cell is NODATA)");
    return m;
  }

  /// Bilinear seabed elevation between cell centres [m]; constant extrapolation in the outer half
  /// cell. NaN outside the grid or where a NODATA cell is in the interpolation support.
  double seabed(double x, double y) const {
    const int nx = ncols(), ny = nrows();
    if (!(x >= xll && x <= xmax() && y >= yll && y <= ymax()))
      return std::numeric_limits<double>::quiet_NaN();
    const double fx = std::clamp((x - xll) / cell - 0.5, 0.0, double(nx - 1));
    const double fy = std::clamp((y - yll) / cell - 0.5, 0.0, double(ny - 1));
    const int i0 = std::min(int(fx), std::max(nx - 2, 0));
    const int j0 = std::min(int(fy), std::max(ny - 2, 0));
    const int i1 = std::min(i0 + 1, nx - 1), j1 = std::min(j0 + 1, ny - 1);
    const double tx = fx - i0, ty = fy - j0;
    const double a = elevation(i0, j0), b = elevation(i1, j0), c = elevation(i0, j1),
                 d = elevation(i1, j1);
    // A corner of zero weight is left out, so a NODATA neighbour does not blank a point it has
    // no influence on (a cell centre, or a line of centres), whichever side it lies on.
    auto lerp = [](double t, double p, double q) {
      return t == 0 ? p : t == 1 ? q : (1 - t) * p + t * q;
    };
    return lerp(ty, lerp(tx, a, b), lerp(tx, c, d));
  }

  /// Throws MapError if the grid is not usable.
  void validate() const {
    if (elevation.rows() < 1 || elevation.cols() < 1) throw MapError("bathymetry grid is empty");
    if (!(cell > 0) || !std::isfinite(cell))
      throw MapError("bathymetry cellsize " + detail::str(cell) + " must be a finite number > 0");
    if (!std::isfinite(xll) || !std::isfinite(yll))
      throw MapError("bathymetry corner (" + detail::str(xll) + ", " + detail::str(yll) +
                     ") is not finite");
    minElevation();
  }
};

namespace detail {

/// A MapError that names the file it is about.
struct FileError {
  std::string path;
  MapError operator()(const std::string& what) const {
    return MapError("bathymetry file '" + path + "': " + what);
  }
};

/// Throws unless ncols × nrows fits the memory bound (BathymetryGrid::kMaxCells); counted in 64
/// bits, before anything is allocated.
inline void checkGridCells(double ncols, double nrows, const FileError& fail) {
  const double cells = ncols * nrows;
  if (cells > double(BathymetryGrid::kMaxCells))
    throw fail("ncols × nrows = " + str(ncols) + " × " + str(nrows) + " = " + str(cells) +
               " cells; at most " + str(BathymetryGrid::kMaxCells) +
               " cells are allowed (8 bytes each; resample the grid coarser)");
}

/// The longest token (header key, header value, cell value) an ESRI ASCII grid may hold: far
/// above any number's text (a double needs at most 24 characters), so a file with no whitespace
/// (e.g. /dev/zero behind a symbolic link) is refused instead of read into one endless string.
constexpr std::size_t kMaxEsriToken = 256;

/// The next token of an ESRI ASCII grid, at most kMaxEsriToken characters; false at the end.
inline bool esriToken(std::istream& in, std::string& tok, const FileError& fail) {
  const BoundedRead r = readToken(in, tok, kMaxEsriToken);
  if (r == BoundedRead::kTooLong)
    throw fail("a token longer than " + str(kMaxEsriToken) + " characters ('" + printable(tok, 40) +
               "...'): not an ESRI ASCII grid");
  return r == BoundedRead::kOk;
}

/// True when a grid's corner and cell size look like geographic degrees rather than metres.
inline bool looksLikeDegrees(double xll, double yll, double cell) {
  return std::abs(xll) <= 180 && std::abs(yll) <= 90 && cell < 1;
}

/// The header of an ESRI ASCII grid.
struct EsriHeader {
  double ncols = -1, nrows = -1, x = NAN, y = NAN, cell = NAN, nodata = NAN;
  bool xCenter = false, yCenter = false, hasNodata = false;
  int lines = 0;
  std::streampos dataStart = 0;  ///< where the first value starts
};

/// Stores one header entry; returns false for an unknown key.
inline bool setEsriKey(EsriHeader& h, const std::string& lower, double value) {
  if (lower == "ncols")
    h.ncols = value;
  else if (lower == "nrows")
    h.nrows = value;
  else if (lower == "xllcorner" || lower == "xllcenter")
    h.x = value, h.xCenter = lower == "xllcenter";
  else if (lower == "yllcorner" || lower == "yllcenter")
    h.y = value, h.yCenter = lower == "yllcenter";
  else if (lower == "cellsize")
    h.cell = value;
  else if (lower == "nodata_value")
    h.nodata = value, h.hasNodata = true;
  else
    return false;
  return true;
}

/// Reads "key value" lines up to the first value of the grid.
inline EsriHeader readEsriHeader(std::istream& in, const FileError& fail) {
  EsriHeader h;
  h.dataStart = in.tellg();
  std::string key;
  while (esriToken(in, key, fail)) {
    std::string lower = key;
    std::transform(lower.begin(), lower.end(), lower.begin(), ::tolower);
    if (!std::isalpha(static_cast<unsigned char>(lower[0]))) break;
    std::string valueText;
    if (!esriToken(in, valueText, fail))
      throw fail("header key '" + printable(key) + "' has no value");
    char* end = nullptr;
    const double value = std::strtod(valueText.c_str(), &end);
    if (end == valueText.c_str() || *end != '\0')
      throw fail("header '" + printable(key) + "' has a non-numeric value '" +
                 printable(valueText) + "'");
    if (!setEsriKey(h, lower, value)) throw fail("unknown header key '" + printable(key) + "'");
    ++h.lines;
    h.dataStart = in.tellg();
  }
  if (h.lines == 0) throw fail("not an ESRI ASCII grid (no header)");
  return h;
}

inline void checkEsriHeader(const EsriHeader& h, const FileError& fail) {
  if (!(h.ncols >= 1 && h.ncols <= 100000 && h.ncols == std::floor(h.ncols)))
    throw fail("ncols = " + str(h.ncols) + " must be a whole number in 1 .. 100000");
  if (!(h.nrows >= 1 && h.nrows <= 100000 && h.nrows == std::floor(h.nrows)))
    throw fail("nrows = " + str(h.nrows) + " must be a whole number in 1 .. 100000");
  checkGridCells(h.ncols, h.nrows, fail);
  if (!std::isfinite(h.x) || !std::isfinite(h.y))
    throw fail("header needs finite xllcorner (or xllcenter) and yllcorner (or yllcenter)");
  if (!(h.cell > 0) || !std::isfinite(h.cell))
    throw fail("cellsize = " + str(h.cell) + " must be a finite number > 0");
}

/// Each value takes at least one character and one separator: refuses a header that promises
/// more values than the file can hold, before the grid is allocated.
inline void checkEsriDataSize(const EsriHeader& h, std::uintmax_t bytes, const FileError& fail) {
  if (h.dataStart < 0) return;  // no position: the reader counts the values
  const long long cells = static_cast<long long>(h.ncols) * static_cast<long long>(h.nrows);
  const long long left = static_cast<long long>(bytes) - static_cast<long long>(h.dataStart);
  if (left < 2 * cells - 1)
    throw fail("expected " + str(cells) + " values (ncols × nrows), but only " + str(left) +
               " bytes follow the header");
}

/// The .prj file beside a grid (same name, extension .prj), or "" when there is none. Anything
/// of that name counts (a directory, a device, a dangling link): the readers then refuse it by
/// name (requirePrjFile) rather than plan without the CRS it was meant to state.
inline std::string prjPathOf(const std::string& path) {
  for (const char* ext : {".prj", ".PRJ"}) {
    std::filesystem::path p(path);
    p.replace_extension(ext);
    std::error_code ec;
    if (std::filesystem::symlink_status(p, ec).type() != std::filesystem::file_type::not_found &&
        !ec)
      return p.string();
  }
  return "";
}

/// The largest .prj file read [bytes]: a WKT CRS takes a few kilobytes.
constexpr std::uintmax_t kMaxPrjBytes = 1 << 20;

/// Throws MapError unless the .prj `prj` is a regular file of at most kMaxPrjBytes; its size.
inline std::uintmax_t requirePrjFile(const std::string& prj) {
  return requireRegularFile(prj, ".prj file", kMaxPrjBytes);
}

/// The first quoted name of a WKT CRS (PROJCS["NAD83 / UTM zone 10N", ...] gives that name).
inline std::string wktName(const std::string& wkt) {
  const auto a = wkt.find('"');
  const auto b = a == std::string::npos ? a : wkt.find('"', a + 1);
  return b == std::string::npos ? "" : wkt.substr(a + 1, b - a - 1);
}

/// The CRS of an ESRI ASCII grid without GDAL: its .prj names it. A grid that looks like degrees
/// and states no CRS is refused (it would be planned on as metres), and so is a .prj in
/// geographic coordinates, which only the GDAL reader (readBathymetry) can reproject.
inline std::string esriCrs(const std::string& path, double xll, double yll, double cell,
                           const FileError& fail) {
  const std::string prj = prjPathOf(path);
  if (prj.empty()) {
    if (looksLikeDegrees(xll, yll, cell))
      throw fail("the header looks like geographic degrees (xllcorner " + str(xll) +
                 ", yllcorner " + str(yll) + ", cellsize " + str(cell) +
                 " < 1) and no .prj file states the coordinate reference system; iaco3d plans in "
                 "metres. State the CRS in a .prj file beside the grid (for degrees: gdalsrsinfo "
                 "-o wkt1_esri EPSG:4326 > " +
                 std::filesystem::path(path).replace_extension(".prj").string() +
                 ", then the reader reprojects to UTM; for a metric grid the EPSG code of its "
                 "CRS), or reproject it yourself (gdalwarp -t_srs EPSG:<metric code>)");
    return "";
  }
  std::string wkt(std::size_t(requirePrjFile(prj)), '\0');
  std::ifstream in(prj, std::ios::binary);
  in.read(wkt.data(), std::streamsize(wkt.size()));
  wkt.resize(std::size_t(in.gcount()));
  std::string upper = wkt.substr(0, 16);
  std::transform(upper.begin(), upper.end(), upper.begin(), ::toupper);
  if (upper.rfind("GEOGCS", 0) == 0 || upper.rfind("GEOGCRS", 0) == 0)
    throw fail(".prj file '" + prj +
               "' states geographic coordinates (degrees); readEsriAscii reads metres only: "
               "read the grid with readBathymetry (GDAL), which reprojects it to UTM");
  return printable(wktName(wkt), 120);
}

/// One cell of an ESRI ASCII grid, the same in every reader (the native one, and GDAL's for a
/// grid under another name): the NODATA value and `nan` are NODATA (NaN); a token that is not
/// wholly a number, or an infinite value, is refused naming it and its row and column (1-based
/// in the message, r and c 0-based here).
inline double esriCell(const std::string& tok, bool hasNodata, double nodata, long long r,
                       long long c, const FileError& fail) {
  char* end = nullptr;
  const double v = std::strtod(tok.c_str(), &end);
  const auto where = [&] { return " at row " + str(r + 1) + ", column " + str(c + 1); };
  if (end == tok.c_str() || *end != '\0')
    throw fail("value '" + printable(tok) + "'" + where() + " is not a number");
  const bool missing = (hasNodata && v == nodata) || std::isnan(v);
  if (!missing && !std::isfinite(v))
    throw fail("value '" + printable(tok) + "'" + where() + " is not finite");
  return missing ? std::numeric_limits<double>::quiet_NaN() : v;
}

/// Reads the nrows × ncols values (rows north → south) into g.elevation.
inline void readEsriValues(std::istream& in, const EsriHeader& h, BathymetryGrid& g,
                           const FileError& fail) {
  const int nx = int(h.ncols), ny = int(h.nrows);
  const long long cells = static_cast<long long>(nx) * ny;
  g.elevation.resize(nx, ny);
  std::string tok;
  for (int r = 0; r < ny; ++r) {
    for (int c = 0; c < nx; ++c) {
      if (!esriToken(in, tok, fail))
        throw fail("expected " + str(cells) + " values, found " +
                   str(static_cast<long long>(r) * nx + c));
      g.elevation(c, ny - 1 - r) = esriCell(tok, h.hasNodata, h.nodata, r, c, fail);
    }
  }
  if (esriToken(in, tok, fail)) throw fail("more values than ncols × nrows = " + str(cells));
}

}  // namespace detail

/// Reads an ESRI ASCII grid (.asc): header ncols, nrows, xllcorner|xllcenter,
/// yllcorner|yllcenter, cellsize, optional NODATA_value; then nrows rows north → south.
/// The grid must be metric: a header that looks like degrees (|xll| <= 180, |yll| <= 90,
/// cellsize < 1) needs a .prj beside it, and a geographic .prj needs readBathymetry (GDAL).
/// Throws MapError naming the file, the line and what is wrong; quoted file content is escaped.
/// Only a regular file is opened (a device, FIFO, directory or socket is refused by name before
/// any byte is read), and every token is bounded (kMaxEsriToken).
inline BathymetryGrid readEsriAscii(const std::string& path) {
  const std::uintmax_t bytes = requireRegularFile(path, "bathymetry file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MapError("cannot open bathymetry file '" + path + "'");
  const detail::FileError fail{path};
  const detail::EsriHeader h = detail::readEsriHeader(in, fail);
  detail::checkEsriHeader(h, fail);
  BathymetryGrid g;
  g.cell = h.cell;
  g.xll = h.xCenter ? h.x - h.cell / 2 : h.x;
  g.yll = h.yCenter ? h.y - h.cell / 2 : h.y;
  g.crs = detail::esriCrs(path, g.xll, g.yll, g.cell, fail);
  detail::checkEsriDataSize(h, bytes, fail);
  in.clear();
  in.seekg(h.dataStart);
  detail::readEsriValues(in, h, g, fail);
  try {
    g.validate();
  } catch (const MapError& e) {
    throw fail(e.what());  // name the file (e.g. every cell NODATA)
  }
  return g;
}

namespace detail {
/// Throws InvalidInput when the envelope's band is empty: max_altitude_m at or below the
/// clearance, or max_depth_m at or below min_depth.
inline void checkEnvelope(double clearance, double minDepth, double maxDepth, double maxAltitude) {
  if (maxAltitude > 0 && !(maxAltitude > clearance))
    throw InvalidInput("map.max_altitude_m = " + str(maxAltitude) +
                       " m leaves no water above the seabed: allowed 0 (none) or more than "
                       "map.clearance = " +
                       str(clearance) + " m");
  if (maxDepth > 0 && !(maxDepth > minDepth))
    throw InvalidInput("map.max_depth_m = " + str(maxDepth) +
                       " m leaves no water below the surface: allowed 0 (none) or more than "
                       "map.min_depth = " +
                       str(minDepth) + " m");
}
}  // namespace detail

/// Feasibility rules of the bathymetry source.
struct BathymetryOptions {
  double clearance = 0.0;  ///< minimum height above the seabed [m]
  double min_depth = 0.0;  ///< minimum depth below the surface z = 0 [m]
  /// The vehicle's envelope (issue 23): its rated depth, never deeper (z >= −max_depth_m; 0:
  /// none), and the highest it may be above the seabed (terrain following; 0: none), with
  /// `clearance` as the band's lower bound.
  double max_depth_m = 0.0;
  double max_altitude_m = 0.0;

  template <class V>
  void visit(V&& v) {
    v(clearance, FieldInfo{"clearance", "m", 0, 1e5, "minimum height above the seabed"});
    v(min_depth, FieldInfo{"min_depth", "m", 0, 1e5, "minimum depth below the sea surface"});
    v(max_depth_m, FieldInfo{"max_depth_m", "m", 0, 1e5, "rated depth: never deeper (0: none)"});
    v(max_altitude_m, FieldInfo{"max_altitude_m", "m", 0, 1e5,
                                "never higher above the seabed than this (0: none)"});
  }
  void validate() {
    detail::validateFields("map", *this);
    detail::checkEnvelope(clearance, min_depth, max_depth_m, max_altitude_m);
  }
  /// True when max_depth_m or max_altitude_m bounds the water the vehicle may use.
  bool hasEnvelope() const { return max_depth_m > 0 || max_altitude_m > 0; }
};

/// The seabed under one horizontal footprint, shared by every segment over it: the moves of one
/// lattice column to one column of the next plane, at every level and every climb. Along the
/// footprint the seabed h(t) is piecewise quadratic (one bilinear patch between two crossings of
/// cell-centre lines), so for a climb r the highest point of h(t) − r·t, t ∈ [0, 1], is found in
/// closed form per piece; a segment from height z_a climbing by r then clears the seabed by
/// G = z_a − that, at its lowest. BathymetryMap::segmentFan builds it; verdict() decides a
/// segment in O(1) where G is farther than a rounding bound from the threshold, and leaves the
/// rest to the exact test (isSegmentFree), so every verdict equals the exact test's.
class SegmentFan {
 public:
  enum Verdict : int { kUndecided = -1, kBlocked = 0, kFree = 1 };

  /// The segment from height za climbing by climbs[r] (the r-th climb given to segmentFan):
  /// kFree / kBlocked when its lowest clearance G is clear of the threshold, kUndecided
  /// otherwise (NODATA under the footprint, or G within the rounding bound). Both ends must
  /// already be known free (isFree): the fan judges the seabed along the segment only.
  int verdict(double za, int r) const {
    if (!usable_) return kUndecided;
    const double G = za - highest_[std::size_t(r)];
    const double m = slack_ + kRelative * std::abs(za);
    if (G >= need_ + m) return kFree;
    if (G < need_ - m) return kBlocked;
    return kUndecided;
  }

 private:
  friend class BathymetryMap;
  /// Relative rounding bound: 1e-9 is ~4.5e6 times the double epsilon, far above the rounding
  /// of the exact test's samples and of this closed form (a few operations each).
  static constexpr double kRelative = 1e-9;
  bool usable_ = false;
  double need_ = 0;              ///< the clearance the exact test asks for (>= 0)
  double slack_ = 0;             ///< the rounding bound of everything but z_a [m]
  std::vector<double> highest_;  ///< max_t h(t) − climb·t, by climb
};

/// The bathymetry map source: a point is free when it lies over the grid, strictly above the
/// seabed, at least `clearance` above it and at least `min_depth` below the surface.
class BathymetryMap {
 public:
  BathymetryMap(BathymetryGrid grid, BathymetryOptions opts = {})
      : grid_(std::move(grid)), opts_(opts) {
    grid_.validate();
    opts_.validate();
  }

  const BathymetryGrid& grid() const { return grid_; }
  const BathymetryOptions& options() const { return opts_; }

  bool isFree(const Vec3& p) const { return margin(p) >= 0; }

  std::string whyNotFree(const Vec3& p) const {
    if (!p.allFinite()) return "the position is not finite";
    const double s = grid_.seabed(p.x(), p.y());
    if (std::isnan(s)) {
      if (!(p.x() >= grid_.xll && p.x() <= grid_.xmax() && p.y() >= grid_.yll &&
            p.y() <= grid_.ymax()))
        return "it lies outside the map (x " + detail::str(grid_.xll) + " .. " +
               detail::str(grid_.xmax()) + " m, y " + detail::str(grid_.yll) + " .. " +
               detail::str(grid_.ymax()) + " m)";
      return "the map has no data there (NODATA)";
    }
    if (p.z() > -opts_.min_depth)
      return "it is above the minimum depth (z must be <= " + detail::str(-opts_.min_depth) + " m)";
    if (p.z() <= s) return "it is inside the seabed (seabed at z = " + detail::str(s) + " m)";
    if (p.z() - s < opts_.clearance)
      return "it is " + detail::str(p.z() - s) + " m above the seabed, less than the clearance " +
             detail::str(opts_.clearance) + " m";
    return whyOutsideEnvelope(p);
  }

  /// Why p lies outside the vehicle's envelope (max_depth_m, max_altitude_m), or "".
  std::string whyOutsideEnvelope(const Vec3& p) const {
    if (opts_.max_depth_m > 0 && p.z() < -opts_.max_depth_m)
      return "it is " + detail::str(-p.z()) +
             " m deep, deeper than max_depth_m = " + detail::str(opts_.max_depth_m) + " m";
    const double s = grid_.seabed(p.x(), p.y());
    if (opts_.max_altitude_m > 0 && p.z() - s > opts_.max_altitude_m)
      return "it is " + detail::str(p.z() - s) + " m above the seabed, higher than " +
             "max_altitude_m = " + detail::str(opts_.max_altitude_m) + " m";
    return "";
  }

  /// Exact test of the straight segment a–b: the seabed along a segment is piecewise quadratic
  /// (bilinear patches between cell centres), so each piece's minimum clearance is found in
  /// closed form rather than by sampling.
  bool isSegmentFree(const Vec3& a, const Vec3& b) const {
    if (!isFree(a) || !isFree(b)) return false;  // the depth limit is linear: ends suffice
    const double need = std::max(opts_.clearance, 0.0);
    // The envelope's altitude bound (the depth bound is linear: the ends suffice).
    const double top = opts_.max_altitude_m > 0 ? opts_.max_altitude_m : kInf;
    // Quick accept: the lower end clears the highest grid value under the segment's footprint
    // (a bilinear patch never exceeds its corners), and the upper end is within the altitude
    // bound over the lowest. NaN (NODATA) fails and falls through.
    if (std::min(a.z(), b.z()) - maxUnder(a, b) >= need &&
        std::min(a.z(), b.z()) > maxUnder(a, b) &&
        (top == kInf || std::max(a.z(), b.z()) - minUnder(a, b) <= top))
      return true;
    // Exact test: break the segment where it crosses lines of cell centres; on each piece the
    // seabed is one bilinear patch, so the height above it is a quadratic in t.
    double buf[64];
    std::vector<double> heap;
    double* ts = buf;
    int n = 0;
    const int cap =
        2 + crossingCount(a.x(), b.x(), grid_.ncols()) + crossingCount(a.y(), b.y(), grid_.nrows());
    if (cap > 64) {
      heap.resize(std::size_t(cap));
      ts = heap.data();
    }
    ts[n++] = 0.0;
    ts[n++] = 1.0;
    addCrossings(a.x(), b.x(), grid_.xll, grid_.ncols(), ts, n);
    addCrossings(a.y(), b.y(), grid_.yll, grid_.nrows(), ts, n);
    std::sort(ts, ts + n);
    auto gap = [&](double t) {
      const Vec3 p = a + t * (b - a);
      return p.z() - grid_.seabed(p.x(), p.y());  // NaN over NODATA
    };
    double g0 = gap(0.0);
    for (int i = 0; i + 1 < n; ++i) {
      const double t0 = ts[i], t1 = ts[i + 1];
      if (t1 - t0 < 1e-12) continue;
      const double gm = gap(0.5 * (t0 + t1)), g1 = gap(t1);
      if (!(g0 >= need && g1 >= need && gm >= need) || !(g0 > 0 && g1 > 0 && gm > 0)) return false;
      if (!(g0 <= top && g1 <= top && gm <= top)) return false;
      // Quadratic through the three samples, in s = (t − t0)/(t1 − t0) ∈ [0, 1].
      const double c2 = 2 * (g0 - 2 * gm + g1), c1 = -3 * g0 + 4 * gm - g1;
      const double sv = c2 != 0 ? -c1 / (2 * c2) : -1;
      if (sv > 0 && sv < 1) {
        const double gv = g0 + c1 * sv + c2 * sv * sv;  // lowest when c2 > 0, highest when < 0
        if (c2 > 0 && (gv < need || gv <= 0)) return false;
        if (c2 < 0 && gv > top) return false;
      }
      g0 = g1;
    }
    return true;
  }

  /// The seabed under the horizontal footprint of a–b (their z is ignored) for the segments
  /// that share it, climbing by each of `climbs` [m] (SegmentFan::verdict). The footprint is cut
  /// where it crosses lines of cell centres exactly as isSegmentFree cuts it.
  SegmentFan segmentFan(const Vec3& a, const Vec3& b, const std::vector<double>& climbs) const {
    SegmentFan f;
    if (opts_.max_altitude_m > 0) return f;  // judges the lowest clearance only: exact test
    f.need_ = std::max(opts_.clearance, 0.0);
    std::vector<double> ts{0.0, 1.0};
    ts.resize(std::size_t(2 + crossingCount(a.x(), b.x(), grid_.ncols()) +
                          crossingCount(a.y(), b.y(), grid_.nrows())));
    int n = 2;
    addCrossings(a.x(), b.x(), grid_.xll, grid_.ncols(), ts.data(), n);
    addCrossings(a.y(), b.y(), grid_.yll, grid_.nrows(), ts.data(), n);
    std::sort(ts.begin(), ts.begin() + n);
    auto h = [&](double t) {
      const Vec3 p = a + t * (b - a);
      return grid_.seabed(p.x(), p.y());  // NaN over NODATA
    };
    // Per piece: h(s) = h0 + b1 s + b2 s² in s = (t − t0)/(t1 − t0), through three samples.
    struct Piece {
      double t0, dt, h0, b1, b2;
    };
    std::vector<Piece> pieces;
    double h0 = h(0.0), hAbs = std::abs(h0);
    for (int i = 0; i + 1 < n; ++i) {
      const double t0 = ts[std::size_t(i)], t1 = ts[std::size_t(i) + 1];
      if (t1 - t0 < 1e-12) continue;
      const double hm = h(0.5 * (t0 + t1)), h1 = h(t1);
      if (!std::isfinite(hm) || !std::isfinite(h1) || !std::isfinite(h0)) return f;  // NODATA
      pieces.push_back({t0, t1 - t0, h0, -3 * h0 + 4 * hm - h1, 2 * (h0 - 2 * hm + h1)});
      hAbs = std::max({hAbs, std::abs(hm), std::abs(h1)});
      h0 = h1;
    }
    // Rounding bound: the samples' positions round by ~eps·|x| horizontally, which moves the
    // seabed by up to its steepest slope (corner range / cell) times that; the rest is ~eps of
    // the heights and climbs. kRelative of each term is far above either.
    const double lo = minUnder(a, b), hi = maxUnder(a, b);
    if (!std::isfinite(lo) || !std::isfinite(hi)) return f;
    const double slope = 2 * (hi - lo) / grid_.cell;
    const double reach = 1 + std::abs(a.x()) + std::abs(a.y()) + std::abs(b.x()) + std::abs(b.y());
    double climbAbs = 0;
    for (double c : climbs) climbAbs = std::max(climbAbs, std::abs(c));
    f.slack_ = SegmentFan::kRelative * (1 + hAbs + climbAbs + f.need_ + slope * reach);
    f.highest_.reserve(climbs.size());
    for (double c : climbs) f.highest_.push_back(highestBelow(pieces, c));
    f.usable_ = true;
    return f;
  }

  /// The default lattice of the CLI: one plane per grid column and one node per row at the cell
  /// centres, and `levels` depth levels from the deepest seabed point up to the surface.
  LatticeGeometry defaultGeometry(int levels = 11) const {
    if (levels < 2 || levels > 100000)
      throw InvalidInput("levels = " + detail::str(levels) +
                         " is out of range: allowed 2 .. 100000");
    const double zmin = deepestWater();
    LatticeGeometry g;
    g.origin = Vec3(grid_.xll + grid_.cell / 2, grid_.yll + grid_.cell / 2, zmin);
    g.spacing = Vec3(grid_.cell, grid_.cell, -zmin / (levels - 1));
    g.shape = Index3(grid_.ncols(), grid_.nrows(), levels);
    return g;
  }

  /// A lattice with its own spacing [m] over the grid's extent: planes and nodes every
  /// spacing.x/y from half a spacing inside the grid's edges, levels every spacing.z from the
  /// deepest seabed point up to the surface.
  LatticeGeometry geometryWithSpacing(const Vec3& spacing) const {
    if (!spacing.allFinite() || (spacing.array() <= 0).any())
      throw InvalidInput("spacing " + detail::str(spacing) +
                         " is invalid: each component must be a finite number > 0 m");
    const double zmin = deepestWater();
    const double w = grid_.xmax() - grid_.xll, h = grid_.ymax() - grid_.yll;
    const auto count = [](double extent, double step) {
      return std::max(1.0, std::floor(extent / step + 1e-9));
    };
    const double nx = count(w, spacing.x()), ny = count(h, spacing.y()),
                 nz = std::floor(-zmin / spacing.z() + 1e-9) + 1;
    if (nx * ny * nz > double(LatticeGeometry::kMaxNodes))
      throw InvalidInput("spacing " + detail::str(spacing) + " gives " + detail::str(nx * ny * nz) +
                         " nodes; at most " + detail::str(LatticeGeometry::kMaxNodes) +
                         " are allowed (use a coarser spacing)");
    LatticeGeometry g;
    g.spacing = spacing;
    g.shape = Index3(int(nx), int(ny), int(nz));
    g.origin = Vec3(grid_.xll + (w - (nx - 1) * spacing.x()) / 2,
                    grid_.yll + (h - (ny - 1) * spacing.y()) / 2, zmin);
    return g;
  }

 private:
  /// The deepest seabed point [m], the bottom of every lattice; throws MapError when the grid
  /// holds no water.
  double deepestWater() const {
    const double zmin = grid_.minElevation();
    if (!(zmin < 0))
      throw MapError("the deepest seabed point is at z = " + detail::str(zmin) +
                     " m, not below sea level: there is no water to plan in. Every value of the "
                     "grid is >= 0 (elevation z up expects the seabed below 0): if the grid holds "
                     "depths positive down, read it with depth_positive_down = true");
    return zmin;
  }

  /// Signed margin: >= 0 when the point is free.
  double margin(const Vec3& p) const {
    if (!p.allFinite()) return -1;
    const double s = grid_.seabed(p.x(), p.y());
    if (std::isnan(s)) return -1;
    const double above = p.z() - s;
    if (!(above > 0)) return -1;
    double m = std::min(above - opts_.clearance, -opts_.min_depth - p.z());
    if (opts_.max_depth_m > 0) m = std::min(m, p.z() + opts_.max_depth_m);
    if (opts_.max_altitude_m > 0) m = std::min(m, opts_.max_altitude_m - above);
    return m;
  }

  /// Upper bound on the number of centre lines crossed along one axis.
  int crossingCount(double a, double b, int n) const {
    return std::min(n, int(std::abs(b - a) / grid_.cell) + 2);
  }

  /// Appends the parameters t in (0, 1) where a + t (b − a) crosses a line of cell centres.
  void addCrossings(double a, double b, double origin, int n, double* ts, int& count) const {
    if (a == b || n < 2) return;
    const double c = grid_.cell;
    const double lo = std::min(a, b), hi = std::max(a, b);
    const int i0 = std::max(0, int(std::ceil((lo - origin) / c - 0.5)));
    const int i1 = std::min(n - 1, int(std::floor((hi - origin) / c - 0.5)));
    for (int i = i0; i <= i1; ++i) {
      const double t = (origin + (i + 0.5) * c - a) / (b - a);
      if (t > 0 && t < 1) ts[count++] = t;
    }
  }

  /// max over t ∈ [0, 1] of h(t) − climb·t over the pieces of a footprint: on each piece
  /// h(s) − climb·(t0 + s·dt) is a quadratic in s ∈ [0, 1], highest at an end or, when concave,
  /// at its vertex.
  template <class Pieces>
  static double highestBelow(const Pieces& pieces, double climb) {
    double m = -std::numeric_limits<double>::infinity();
    for (const auto& p : pieces) {
      const double c1 = p.b1 - climb * p.dt;  // f(s) = h0 − climb·t0 + c1 s + b2 s²
      const double base = p.h0 - climb * p.t0;
      m = std::max({m, base, base + c1 + p.b2});
      if (p.b2 < 0) {
        const double sv = -c1 / (2 * p.b2);
        if (sv > 0 && sv < 1) m = std::max(m, base + c1 * sv + p.b2 * sv * sv);
      }
    }
    return m;
  }

  /// Lowest grid value in the bilinear support of the segment's horizontal footprint (NaN if a
  /// NODATA cell is in it).
  double minUnder(const Vec3& a, const Vec3& b) const { return -extremeUnder(a, b, -1.0); }

  /// Highest grid value in the bilinear support of the segment's horizontal footprint
  /// (NaN if a NODATA cell is in it).
  double maxUnder(const Vec3& a, const Vec3& b) const { return extremeUnder(a, b, 1.0); }

  /// max of sign·elevation over the bilinear support of the footprint (NaN on NODATA).
  double extremeUnder(const Vec3& a, const Vec3& b, double sign) const {
    const int nx = grid_.ncols(), ny = grid_.nrows();
    auto range = [](double lo, double hi, double origin, double cell, int n, int& i0, int& i1) {
      i0 = std::clamp(int(std::floor((lo - origin) / cell - 0.5)), 0, n - 1);
      i1 = std::clamp(int(std::ceil((hi - origin) / cell - 0.5)), 0, n - 1);
    };
    int i0, i1, j0, j1;
    range(std::min(a.x(), b.x()), std::max(a.x(), b.x()), grid_.xll, grid_.cell, nx, i0, i1);
    range(std::min(a.y(), b.y()), std::max(a.y(), b.y()), grid_.yll, grid_.cell, ny, j0, j1);
    double m = -std::numeric_limits<double>::infinity();
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const double e = grid_.elevation(i, j);
        if (std::isnan(e)) return e;
        m = std::max(m, sign * e);
      }
    return m;
  }

  BathymetryGrid grid_;
  BathymetryOptions opts_;
};

}  // namespace iaco3d
