// iaco3d — the label of a GDAL/OGR spatial reference in reports and messages, shared by the
// raster reader (gdal_grid.cpp) and the currents reader (currents_netcdf.cpp). Only included
// where GDAL is (IACO3D_HAVE_GDAL).
#pragma once

#include <cpl_conv.h>
#include <ogr_spatialref.h>

#include <cctype>
#include <optional>
#include <string>

#include "iaco3d/maps/printable.hpp"

namespace iaco3d::detail {

/// "EPSG:32610" when the CRS has (or can be matched to) an EPSG code, else its name (for a CF
/// grid mapping without a WKT GDAL names it "unknown": see statedEpsgMatching).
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

/// `stated` ("EPSG:4326", "epsg:4326" or "4326": a CF grid mapping's `epsg_code`) as
/// "EPSG:<code>" when GDAL matches the definition of `srs` to that code (one of
/// OGRSpatialReference::FindMatches' candidates: a CF grid mapping's ellipsoid and parameters name
/// no datum, so GDAL alone cannot tell WGS 84 from the other datums on its ellipsoid); nullopt when
/// it states none, no EPSG code, or one that contradicts the definition.
inline std::optional<std::string> statedEpsgMatching(const OGRSpatialReference& srs,
                                                     const std::string& stated) {
  std::string code = stated;
  if (code.size() > 5 && (code.compare(0, 5, "EPSG:") == 0 || code.compare(0, 5, "epsg:") == 0))
    code = code.substr(5);
  if (code.empty() || code.size() > 9) return std::nullopt;
  for (char c : code)
    if (!std::isdigit(static_cast<unsigned char>(c))) return std::nullopt;
  int n = 0;
  int* confidence = nullptr;
  OGRSpatialReferenceH* matches = srs.FindMatches(nullptr, &n, &confidence);
  bool found = false;
  for (int i = 0; i < n && !found; ++i) {
    const OGRSpatialReference* m = OGRSpatialReference::FromHandle(matches[i]);
    const char* name = m->GetAuthorityName(nullptr);
    const char* c = m->GetAuthorityCode(nullptr);
    found = name && c && std::string(name) == "EPSG" && code == c;
  }
  OSRFreeSRSArray(matches);
  CPLFree(confidence);
  if (!found) return std::nullopt;
  return "EPSG:" + code;
}

}  // namespace iaco3d::detail
