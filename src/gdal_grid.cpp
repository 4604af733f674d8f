// iaco3d — GeoTIFF / NetCDF (GEBCO) bathymetry through GDAL, when it is available.
#include <cmath>
#include <limits>

#include "map_io.hpp"

#ifdef IACO3D_HAVE_GDAL
#include <gdal_priv.h>
#endif

namespace iaco3d {

#ifdef IACO3D_HAVE_GDAL
bool haveGdal() { return true; }

BathymetryGrid readGdalGrid(const std::string& path) {
  GDALAllRegister();
  CPLPushErrorHandler(CPLQuietErrorHandler);
  GDALDataset* ds = static_cast<GDALDataset*>(GDALOpen(path.c_str(), GA_ReadOnly));
  CPLPopErrorHandler();
  if (!ds)
    throw MapError("cannot read bathymetry file '" + path + "': not a raster GDAL can open (" +
                   std::string(CPLGetLastErrorMsg()) + ")");
  struct Closer {
    GDALDataset* d;
    ~Closer() { GDALClose(d); }
  } closer{ds};
  if (ds->GetRasterCount() < 1) throw MapError("bathymetry file '" + path + "' has no band");
  double gt[6];
  if (ds->GetGeoTransform(gt) != CE_None)
    throw MapError("bathymetry file '" + path + "' has no geotransform (georeferencing)");
  if (gt[2] != 0 || gt[4] != 0)
    throw MapError("bathymetry file '" + path + "' is rotated; only north-up grids are supported");
  const bool northUp = gt[5] < 0;  // rows north -> south (GeoTIFF); NetCDF is often south-up
  const double dx = gt[1], dy = std::abs(gt[5]);
  if (!(dx > 0) || !(dy > 0) || std::abs(dx - dy) > 1e-9 * dx)
    throw MapError("bathymetry file '" + path + "' has cells of " + detail::str(dx) + " x " +
                   detail::str(dy) + " m; square cells are required");
  const int nx = ds->GetRasterXSize(), ny = ds->GetRasterYSize();
  GDALRasterBand* band = ds->GetRasterBand(1);
  int hasNodata = 0;
  const double nodata = band->GetNoDataValue(&hasNodata);
  std::vector<double> buf(std::size_t(nx) * ny);
  if (band->RasterIO(GF_Read, 0, 0, nx, ny, buf.data(), nx, ny, GDT_Float64, 0, 0) != CE_None)
    throw MapError("cannot read the raster data of '" + path + "'");
  BathymetryGrid g;
  g.cell = dx;
  g.xll = gt[0];
  g.yll = northUp ? gt[3] - dy * ny : gt[3];
  g.elevation.resize(nx, ny);
  for (int r = 0; r < ny; ++r)
    for (int c = 0; c < nx; ++c) {
      const double v = buf[std::size_t(r) * nx + c];
      g.elevation(c, northUp ? ny - 1 - r : r) = (hasNodata && v == nodata) || !std::isfinite(v)
                                                     ? std::numeric_limits<double>::quiet_NaN()
                                                     : v;
    }
  g.validate();
  return g;
}
#else
bool haveGdal() { return false; }

BathymetryGrid readGdalGrid(const std::string& path) {
  throw MapError("cannot read '" + path +
                 "': only ESRI ASCII grids (.asc) are supported by this build (GDAL not found)");
}
#endif

}  // namespace iaco3d
