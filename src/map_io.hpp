// iaco3d — reading map files for the front ends (CLI, ROS node). Not part of the header-only core:
// GeoTIFF / NetCDF go through GDAL, which is optional (IACO3D_HAVE_GDAL).
#pragma once

#include <algorithm>
#include <string>

#include "iaco3d/core/options.hpp"
#include "iaco3d/maps/bathymetry.hpp"

namespace iaco3d {

/// How a raster file becomes a bathymetry grid (elevation z up, metres, metric CRS). One table
/// (visit) for the CLI, the ROS parameters and the docs.
struct RasterOptions {
  /// The raster holds depths positive down (many survey products): z = −value.
  bool depth_positive_down = false;
  /// EPSG code of the metric CRS that a geographic (degrees) or otherwise non-metric raster is
  /// reprojected to with GDAL's warper; 0 = the UTM zone of the grid's centre. A raster already in
  /// metres is reprojected only when a code is given and differs from its own.
  int target_epsg = 0;

  template <class V>
  void visit(V&& v) {
    v(depth_positive_down,
      FieldInfo{"depth_positive_down", "", 0, 1,
                "the raster holds depths positive down: read elevation z = -value"});
    v(target_epsg, FieldInfo{"target_epsg", "", 0, 999999,
                             "EPSG code of the metric CRS a geographic or non-metric raster is "
                             "reprojected to (0: the UTM zone of the grid's centre)"});
  }
  void validate() { detail::validateFields("raster", *this); }
};

/// True when this build reads rasters other than ESRI ASCII (through GDAL).
bool haveGdal();

/// Reads any raster GDAL understands (GeoTIFF, NetCDF/GEBCO, Esri ASCII with a .prj, ...) as a
/// bathymetry grid, reprojecting a geographic or non-metric one to a metric CRS (see
/// RasterOptions::target_epsg); BathymetryGrid::crs says which. depth_positive_down is applied by
/// readBathymetry, not here. Throws MapError (always, when GDAL is not compiled in).
BathymetryGrid readGdalGrid(const std::string& path, const RasterOptions& options = {});

inline std::string lowerExtension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos) return "";
  std::string e = path.substr(dot + 1);
  std::transform(e.begin(), e.end(), e.begin(), ::tolower);
  return e;
}

/// Reads a bathymetry grid: .asc with the built-in reader (or through GDAL when a .prj beside it
/// states its CRS and GDAL is compiled in), anything else through GDAL. Throws InvalidInput for
/// bad options, MapError for a file that cannot be used.
inline BathymetryGrid readBathymetry(const std::string& path, const RasterOptions& options = {}) {
  RasterOptions o = options;
  o.validate();
  const bool builtIn =
      lowerExtension(path) == "asc" && (detail::prjPathOf(path).empty() || !haveGdal());
  if (builtIn && o.target_epsg != 0)
    throw MapError("bathymetry file '" + path + "': target_epsg = " + detail::str(o.target_epsg) +
                   " needs the grid's CRS, stated in a .prj file beside it, and GDAL");
  BathymetryGrid g = builtIn ? readEsriAscii(path) : readGdalGrid(path, o);
  if (o.depth_positive_down) g.elevation = -g.elevation;  // NaN (NODATA) stays NaN
  return g;
}

}  // namespace iaco3d
