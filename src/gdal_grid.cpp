// iaco3d — GeoTIFF / NetCDF (GEBCO) bathymetry through GDAL, when it is available: the raster's
// CRS is read, and a geographic (degrees) or otherwise non-metric raster is reprojected to a
// metric CRS with GDAL's warper (bilinear) before it becomes a grid.
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "map_io.hpp"

#ifdef IACO3D_HAVE_GDAL
#include <cpl_string.h>
#include <gdal_priv.h>
#include <gdal_utils.h>
#include <ogr_spatialref.h>

#include "gdal_crs.hpp"
#endif

namespace iaco3d {

#ifdef IACO3D_HAVE_GDAL
namespace {

struct CloseDataset {
  void operator()(GDALDataset* d) const { GDALClose(d); }
};
using Dataset = std::unique_ptr<GDALDataset, CloseDataset>;

MapError fileError(const std::string& path, const std::string& what) {
  return MapError("bathymetry file '" + path + "': " + what);
}

Dataset openRaster(const std::string& path) {
  GDALAllRegister();
  // Esri ASCII values as doubles (GDAL's default is float32), as the built-in reader keeps them.
  const char* const openOptions[] = {"DATATYPE=Float64", nullptr};
  CPLPushErrorHandler(CPLQuietErrorHandler);
  Dataset ds(static_cast<GDALDataset*>(
      GDALOpenEx(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, nullptr,
                 lowerExtension(path) == "asc" ? openOptions : nullptr, nullptr)));
  CPLPopErrorHandler();
  if (!ds)
    throw MapError("cannot read bathymetry file '" + path + "': not a raster GDAL can open (" +
                   detail::printable(CPLGetLastErrorMsg(), 200) + ")");
  if (ds->GetRasterCount() < 1) throw fileError(path, "has no band");
  return ds;
}

using detail::crsLabel;  // gdal_crs.hpp

/// A projected or local CRS in metres.
bool isMetric(const OGRSpatialReference& srs) {
  return (srs.IsProjected() || srs.IsLocal()) && std::abs(srs.GetLinearUnits() - 1.0) < 1e-12;
}

/// The EPSG code of the WGS 84 / UTM zone that holds the centre of the raster.
int utmZoneOfCentre(GDALDataset& ds, const OGRSpatialReference& srs, const std::string& path) {
  double gt[6];
  ds.GetGeoTransform(gt);
  double x = gt[0] + gt[1] * ds.GetRasterXSize() / 2 + gt[2] * ds.GetRasterYSize() / 2;
  double y = gt[3] + gt[4] * ds.GetRasterXSize() / 2 + gt[5] * ds.GetRasterYSize() / 2;
  OGRSpatialReference src(srs), wgs84;
  wgs84.importFromEPSG(4326);
  src.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  wgs84.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);  // x = longitude
  std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(&src, &wgs84));
  if (!ct || !ct->Transform(1, &x, &y) || !std::isfinite(x) || std::abs(y) > 90)
    throw fileError(path, "its centre cannot be located in longitude and latitude (CRS " +
                              crsLabel(srs) + "); name a metric CRS with target_epsg");
  const int zone = std::clamp(int(std::floor((x + 180) / 6)) + 1, 1, 60);
  return (y >= 0 ? 32600 : 32700) + zone;
}

/// Throws unless `epsg` is a metric CRS GDAL knows.
void checkTargetCrs(int epsg, const std::string& path) {
  OGRSpatialReference t;
  if (t.importFromEPSG(epsg) != OGRERR_NONE || !isMetric(t))
    throw fileError(path, "target_epsg = " + detail::str(epsg) +
                              " is not a metric projected CRS (a UTM zone is: 326xx north, "
                              "327xx south)");
}

/// The raster reprojected to EPSG:`epsg` by GDAL's warper: bilinear, float64, square cells,
/// NODATA (and the area outside the source) as NaN.
Dataset warpTo(GDALDataset& src, int epsg, const std::string& path) {
  const std::string srs = "EPSG:" + std::to_string(epsg);
  const char* const args[] = {"-t_srs", srs.c_str(), "-r",         "bilinear", "-ot",  "Float64",
                              "-of",    "MEM",       "-dstnodata", "nan",      nullptr};
  GDALWarpAppOptions* opts = GDALWarpAppOptionsNew(const_cast<char**>(args), nullptr);
  GDALDatasetH in = GDALDataset::ToHandle(&src);
  int usageError = 0;
  CPLPushErrorHandler(CPLQuietErrorHandler);
  Dataset out(GDALDataset::FromHandle(GDALWarp("", nullptr, 1, &in, opts, &usageError)));
  CPLPopErrorHandler();
  GDALWarpAppOptionsFree(opts);
  if (!out)
    throw fileError(path, "GDAL cannot reproject it to " + srs + " (" +
                              detail::printable(CPLGetLastErrorMsg(), 200) + ")");
  return out;
}

/// GDAL reads a raster block by block, and a pixel-interleaved block holds every band: a file
/// may declare blocks far larger than its raster (seen: 16387 x 3 pixels, 49472 bands, 3.2 GB
/// a block), which GDAL would allocate before finding the data missing. A block with all its
/// bands may take no more than the grid's own buffer (8 B a cell) or 256 MiB, whichever is more.
void checkBlockSize(GDALDataset& ds, GDALRasterBand& band, int nx, int ny,
                    const std::string& path) {
  int bx = 0, by = 0;
  band.GetBlockSize(&bx, &by);
  const double pixel = GDALGetDataTypeSizeBytes(band.GetRasterDataType());
  const double bands = ds.GetRasterCount();
  const double block = double(bx) * double(by) * pixel * bands;
  const double allowed = std::max(256.0 * (1 << 20), 8.0 * double(nx) * double(ny));
  if (bx < 1 || by < 1 || !(block <= allowed))
    throw fileError(path, "declares blocks of " + detail::str(bx) + " x " + detail::str(by) +
                              " pixels in " + detail::str(bands) + " band(s), " +
                              detail::str(block / (1 << 20)) + " MiB a block; at most " +
                              detail::str(allowed / (1 << 20)) + " MiB are allowed for a " +
                              detail::str(nx) + " x " + detail::str(ny) +
                              " grid (a bathymetry raster has one band)");
}

/// The first band of a north-up (or south-up) raster with square cells, as a grid.
BathymetryGrid gridOf(GDALDataset& ds, const std::string& path) {
  double gt[6];
  if (ds.GetGeoTransform(gt) != CE_None)
    throw fileError(path, "has no geotransform (georeferencing)");
  if (gt[2] != 0 || gt[4] != 0)
    throw fileError(path, "is rotated; only north-up grids are supported");
  const bool northUp = gt[5] < 0;  // rows north -> south (GeoTIFF); NetCDF is often south-up
  const double dx = gt[1], dy = std::abs(gt[5]);
  if (!(dx > 0) || !(dy > 0) || std::abs(dx - dy) > 1e-9 * dx)
    throw fileError(path, "has cells of " + detail::str(dx) + " x " + detail::str(dy) +
                              " m; square cells are required");
  const int nx = ds.GetRasterXSize(), ny = ds.GetRasterYSize();
  detail::checkGridCells(nx, ny, detail::FileError{path});
  GDALRasterBand* band = ds.GetRasterBand(1);
  checkBlockSize(ds, *band, nx, ny, path);
  int hasNodata = 0;
  const double nodata = band->GetNoDataValue(&hasNodata);
  std::vector<double> buf(std::size_t(nx) * std::size_t(ny));
  if (band->RasterIO(GF_Read, 0, 0, nx, ny, buf.data(), nx, ny, GDT_Float64, 0, 0) != CE_None)
    throw fileError(path, "cannot read the raster data");
  BathymetryGrid g;
  g.cell = dx;
  g.xll = gt[0];
  g.yll = northUp ? gt[3] - dy * ny : gt[3];
  g.elevation.resize(nx, ny);
  for (int r = 0; r < ny; ++r)
    for (int c = 0; c < nx; ++c) {
      const double v = buf[std::size_t(r) * std::size_t(nx) + std::size_t(c)];
      const bool missing = (hasNodata && v == nodata) || !std::isfinite(v);
      g.elevation(c, northUp ? ny - 1 - r : r) =
          missing ? std::numeric_limits<double>::quiet_NaN() : v;
    }
  return g;
}

}  // namespace

bool haveGdal() { return true; }

BathymetryGrid readGdalGrid(const std::string& path, const RasterOptions& options) {
  Dataset ds = openRaster(path);
  const OGRSpatialReference* srs = ds->GetSpatialRef();
  if (!srs) {
    if (options.target_epsg != 0)
      throw fileError(path, "states no CRS, so it cannot be reprojected to target_epsg = " +
                                detail::str(options.target_epsg));
    BathymetryGrid g = gridOf(*ds, path);  // no CRS stated: taken as metres, as before
    if (detail::looksLikeDegrees(g.xll, g.yll, g.cell))
      throw fileError(path,
                      "states no CRS and its corner and cell size look like degrees; "
                      "assign one (gdal_edit.py -a_srs EPSG:4326 or a metric code)");
    g.validate();
    return g;
  }
  const std::string own = crsLabel(*srs);
  int target = options.target_epsg;
  if (target != 0) checkTargetCrs(target, path);
  if (target == 0 && !isMetric(*srs)) target = utmZoneOfCentre(*ds, *srs, path);
  if (target != 0 && own != "EPSG:" + std::to_string(target)) {
    Dataset warped = warpTo(*ds, target, path);
    BathymetryGrid g = gridOf(*warped, path);
    g.crs = "EPSG:" + std::to_string(target);
    g.crs_source = own;
    g.validate();
    return g;
  }
  BathymetryGrid g = gridOf(*ds, path);
  g.crs = own;
  g.validate();
  return g;
}
#else
bool haveGdal() { return false; }

BathymetryGrid readGdalGrid(const std::string& path, const RasterOptions&) {
  throw MapError("cannot read '" + path +
                 "': only ESRI ASCII grids (.asc) are supported by this build (GDAL not found)");
}
#endif

}  // namespace iaco3d
