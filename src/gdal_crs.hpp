// iaco3d — the label of a GDAL/OGR spatial reference in reports and messages, shared by the
// raster reader (gdal_grid.cpp) and the currents reader (currents_netcdf.cpp). Only included
// where GDAL is (IACO3D_HAVE_GDAL).
#pragma once

#include <ogr_spatialref.h>

#include <string>

#include "iaco3d/maps/printable.hpp"

namespace iaco3d::detail {

/// "EPSG:32610" when the CRS has (or can be matched to) an EPSG code, else its name.
inline std::string crsLabel(const OGRSpatialReference& srs) {
  OGRSpatialReference s(srs);
  const char* name = s.GetAuthorityName(nullptr);
  if (!name) {
    s.AutoIdentifyEPSG();
    name = s.GetAuthorityName(nullptr);
  }
  const char* code = s.GetAuthorityCode(nullptr);
  if (name && code) return std::string(name) + ":" + code;
  return printable(s.GetName() ? s.GetName() : "unnamed CRS", 120);
}

}  // namespace iaco3d::detail
