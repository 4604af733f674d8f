// iaco3d — reading map files for the front ends (CLI, ROS node). Not part of the header-only core:
// GeoTIFF / NetCDF go through GDAL, which is optional (IACO3D_HAVE_GDAL).
#pragma once

#include <algorithm>
#include <string>

#include "iaco3d/maps/bathymetry.hpp"

namespace iaco3d {

/// True when this build reads rasters other than ESRI ASCII (through GDAL).
bool haveGdal();

/// Reads any raster GDAL understands (GeoTIFF, NetCDF/GEBCO, ...) as a bathymetry grid.
/// Throws MapError (always, when GDAL is not compiled in).
BathymetryGrid readGdalGrid(const std::string& path);

inline std::string lowerExtension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos) return "";
  std::string e = path.substr(dot + 1);
  std::transform(e.begin(), e.end(), e.begin(), ::tolower);
  return e;
}

/// Reads a bathymetry grid: .asc with the built-in reader, anything else through GDAL.
inline BathymetryGrid readBathymetry(const std::string& path) {
  if (lowerExtension(path) == "asc") return readEsriAscii(path);
  return readGdalGrid(path);
}

}  // namespace iaco3d
