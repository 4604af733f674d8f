// iaco3d — ocean-current files (NetCDF, CF conventions) for the front ends (issue 21 item 1).
// Not part of the header-only core: the file is read through libnetcdf (IACO3D_HAVE_NETCDF), and
// lon/lat grids are put into a metric CRS through GDAL's coordinate transformations (PROJ), the
// way src/gdal_grid.cpp puts rasters into one.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <exception>
#include <string>

#include "iaco3d/core/options.hpp"
#include "iaco3d/maps/currents.hpp"

namespace iaco3d {

/// How a currents file becomes a GridCurrents. One table (visit) for the CLI, ROS and the docs.
struct CurrentsFileOptions {
  /// What a lattice (or the vehicle's time) reaching beyond the file's grid gets.
  CurrentsOutside outside = CurrentsOutside::kError;
  /// EPSG code of the metric CRS a lon/lat file is put into (the map's CRS, as for rasters:
  /// RasterOptions::target_epsg); 0 = the UTM zone of the grid's centre. A file in projected
  /// metres is taken in its own CRS.
  int target_epsg = 0;

  template <class V>
  void visit(V&& v) {
    v(outside, FieldInfo{"currents_outside",
                         "",
                         0,
                         1,
                         "a lattice or time beyond the current field: refused, or still water",
                         {"error", "zero"}});
    v(target_epsg, FieldInfo{"currents_target_epsg", "", 0, 999999,
                             "EPSG code of the metric CRS a lon/lat currents file is put into "
                             "(0: the UTM zone of its centre)"});
  }
  void validate() { detail::validateFields("currents", *this); }
};

/// A current field read from a file, with what the report says about it.
struct CurrentsFile {
  GridCurrents field;
  std::string u_name, v_name, w_name;  ///< the variables used (w_name empty: no vertical current)
  std::string crs;              ///< the CRS of the field's x/y ("" when the file states none)
  std::string crs_source;       ///< the file's own CRS when it was transformed (lon/lat), else ""
  std::string time_origin;      ///< the time of t = 0 (the first record), ISO 8601 or the CF text
  double time_offset_s = 0;     ///< t = 0 in seconds after the CF epoch of the time units
  std::size_t fill_values = 0;  ///< samples without information (fill values: land, no data)
};

/// True when this build reads NetCDF currents.
bool haveNetcdf();

/// Seconds from 1970-01-01T00:00:00Z to an ISO 8601 time YYYY-MM-DD[Thh:mm[:ss[.fff]]][Z|±hh[:mm]]
/// (UTC without a zone; proleptic Gregorian); NaN when it is not one (or without NetCDF).
double isoSeconds(const std::string& iso);

/// The ISO 8601 time `offset_s` seconds after `origin` (an ISO time, CurrentsFile::time_origin),
/// to the second; "" when origin is not one (or without NetCDF).
std::string isoTimeAfter(const std::string& origin, double offset_s);

/// Reads a CF NetCDF currents file: velocities by standard_name (eastward/northward/upward_sea_
/// water_velocity), else u/v/w, uo/vo/wo, water_u/water_v/water_w; m/s or cm/s (packed values
/// unpacked); dimensions (time?, depth?, y|lat, x|lon) in any order; depth positive down or up
/// (its `positive`); x/y in projected metres or lon/lat degrees; a CF time axis. Throws MapError
/// naming what is wrong (no velocity variable, mismatched dimensions, NaN/inf velocities, unknown
/// units, unusable time axis, ...); always when NetCDF is not compiled in.
CurrentsFile readCurrentsNetcdf(const std::string& path, const CurrentsFileOptions& options = {});

/// The same from a file's bytes in memory (the fuzz harness); `name` appears in messages.
CurrentsFile readCurrentsNetcdfMemory(const void* data, std::size_t size, const std::string& name,
                                      const CurrentsFileOptions& options = {});

/// The EPSG code of "EPSG:NNNN", else 0.
inline int epsgOf(const std::string& crs) {
  if (crs.rfind("EPSG:", 0) != 0) return 0;
  try {
    return std::stoi(crs.substr(5));
  } catch (const std::exception&) {
    return 0;
  }
}

/// Reads a currents file for a lattice of a map in CRS `mapCrs` ("" when the map states none):
/// a lon/lat file goes into the map's CRS (when options.target_epsg is 0), a projected file in
/// another CRS is refused, and the lattice's box [lo, hi] and the departure `depart_s` must lie
/// within the field's information (requireCurrentCoverage). Used by the CLI (--currents) and the
/// ROS node (~currents_file, ~load_currents).
/// @throw InvalidInput / MapError naming the file and the problem.
inline CurrentsFile readCurrentsFor(const std::string& path, CurrentsFileOptions options,
                                    const std::string& mapCrs, const Vec3& lo, const Vec3& hi,
                                    double depart_s) {
  options.validate();
  if (options.target_epsg == 0) options.target_epsg = epsgOf(mapCrs);
  CurrentsFile f = readCurrentsNetcdf(path, options);
  if (!mapCrs.empty() && !f.crs.empty() && f.crs != mapCrs)
    throw InvalidInput("currents file '" + path + "' is in " + f.crs + " but the map is in " +
                       mapCrs + ": allowed a currents file in the map's CRS (or in lon/lat)");
  requireCurrentCoverage(f.field, lo, hi, depart_s, depart_s, options.outside,
                         "currents file '" + path + "'");
  return f;
}

/// A departure (the CLI's --depart, the ROS node's ~depart) in seconds after the field's time
/// origin: a number as it is, an ISO 8601 time converted with CurrentsFile::time_origin. Throws
/// InvalidInput naming `flag` and the value when it is neither, when the field has no ISO time
/// origin (naming `secondsFlag`, the seconds alternative), or when the time is outside the
/// field's time axis (unless `outside` is zero), naming both.
inline double departSeconds(const std::string& text, const CurrentsFile& f, const std::string& file,
                            CurrentsOutside outside, const std::string& flag = "--depart",
                            const std::string& secondsFlag = "--depart-s") {
  const std::string what = flag + " " + text;
  char* end = nullptr;
  const double number = std::strtod(text.c_str(), &end);
  if (!text.empty() && end && *end == '\0' && std::isfinite(number)) return number;
  const double at = isoSeconds(text);
  if (!std::isfinite(at))
    throw InvalidInput(what +
                       " is neither an ISO 8601 time (YYYY-MM-DDThh:mm:ssZ, or with a zone "
                       "+hh:mm) nor seconds after the current field's time origin");
  const double origin = isoSeconds(f.time_origin);
  if (!std::isfinite(origin))
    throw InvalidInput(what + " needs the current field's time origin in ISO 8601, and '" + file +
                       "' has none (its time origin: '" + f.time_origin +
                       "'; no CF time axis, or another calendar): allowed " + secondsFlag +
                       " seconds");
  const double t = at - origin;
  const CurrentBounds b = f.field.bounds();
  if (!b.containsTime(t) && outside == CurrentsOutside::kError)
    throw InvalidInput(what + " is " + detail::str(t) + " s after the time origin of '" + file +
                       "', outside its time axis " + isoTimeAfter(f.time_origin, b.t_lo) + " .. " +
                       isoTimeAfter(f.time_origin, b.t_hi) + " (" + detail::str(b.t_lo) + " .. " +
                       detail::str(b.t_hi) +
                       " s): allowed a departure inside it, or currents_outside = zero");
  return t;
}

}  // namespace iaco3d
