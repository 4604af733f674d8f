// iaco3d — GeoTIFF / NetCDF (GEBCO) bathymetry through GDAL, when it is available: the raster's
// CRS is read, and a geographic (degrees) or otherwise non-metric raster is reprojected to a
// metric CRS with GDAL's warper (bilinear) before it becomes a grid.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <istream>
#include <limits>
#include <memory>
#include <streambuf>
#include <vector>

#include "iaco3d/core/files.hpp"
#include "map_io.hpp"

#ifdef IACO3D_HAVE_GDAL
#include <cpl_string.h>
#include <cpl_vsi.h>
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

/// Only a regular file reaches GDAL (a device, FIFO, directory or socket is refused by name,
/// before GDAL opens it and blocks or reads without end), and so does a .prj beside it; GDAL's
/// in-memory files (/vsimem/, the fuzzer's) have no such kinds and pass.
void requireRasterFile(const std::string& path) {
  if (path.rfind("/vsimem/", 0) == 0) return;
  requireRegularFile(path, "bathymetry file");
  const std::string prj = detail::prjPathOf(path);
  if (!prj.empty()) detail::requirePrjFile(prj);
}

/// A GDAL file (a real one or /vsimem/) as a std::streambuf, so that the ESRI ASCII tokenizer of
/// the native reader (detail::esriToken) reads it.
class VsiBuf : public std::streambuf {
 public:
  explicit VsiBuf(const std::string& path) : f_(VSIFOpenL(path.c_str(), "rb")) {}
  ~VsiBuf() override {
    if (f_) VSIFCloseL(f_);
  }
  VsiBuf(const VsiBuf&) = delete;
  VsiBuf& operator=(const VsiBuf&) = delete;
  bool isOpen() const { return f_ != nullptr; }

 protected:
  int_type underflow() override {
    if (!f_) return traits_type::eof();
    const std::size_t n = VSIFReadL(buf_, 1, sizeof buf_, f_);
    if (n == 0) return traits_type::eof();
    setg(buf_, buf_, buf_ + n);
    return traits_type::to_int_type(buf_[0]);
  }

 private:
  VSILFILE* f_;
  char buf_[1 << 16];
};

/// An Esri ASCII grid that GDAL read (a name other than .asc, or a .prj beside it): its cells
/// mean what they mean to the native reader (detail::esriCell). GDAL itself reads `inf` as
/// infinity and `abc` as 0 m (or, with integer-looking data, `nan` too), so every cell's text is
/// checked: a non-number or an infinite value is refused naming its row and column; `nan` and
/// the NODATA value are NODATA. The header lines (keyword, value) are GDAL's to judge.
void checkEsriCellsAsNativeReader(const std::string& path, GDALRasterBand& band, int ncols) {
  VsiBuf buf(path);
  if (!buf.isOpen()) throw fileError(path, "cannot be read again to check its cells");
  std::istream in(&buf);
  const detail::FileError fail{path};
  int hasNodata = 0;
  const double nodata = band.GetNoDataValue(&hasNodata);
  std::string tok;
  bool header = true;
  long long n = 0;
  while (detail::esriToken(in, tok, fail)) {
    if (header && std::isalpha(static_cast<unsigned char>(tok[0]))) {
      if (!detail::esriToken(in, tok, fail)) break;  // the keyword's value: GDAL checked it
      continue;
    }
    header = false;
    detail::esriCell(tok, hasNodata != 0, nodata, n / ncols, n % ncols, fail);
    ++n;
  }
}

Dataset openRaster(const std::string& path) {
  requireRasterFile(path);
  GDALAllRegister();
  // Esri ASCII values as doubles (GDAL's default is float32, or int32 for integer-looking data,
  // which turns `nan` into 0), as the built-in reader keeps them: for .asc at once, for an Esri
  // grid under another name once GDAL has said what it is.
  const char* const openOptions[] = {"DATATYPE=Float64", nullptr};
  const auto open = [&](bool asEsri) {
    CPLPushErrorHandler(CPLQuietErrorHandler);
    Dataset d(
        static_cast<GDALDataset*>(GDALOpenEx(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY,
                                             nullptr, asEsri ? openOptions : nullptr, nullptr)));
    CPLPopErrorHandler();
    return d;
  };
  const bool asc = lowerExtension(path) == "asc";
  Dataset ds = open(asc);
  const bool esri = ds && ds->GetDriver() &&
                    std::string(ds->GetDriver()->GetDescription()) == std::string("AAIGrid");
  if (esri && !asc) ds = open(true);
  if (!ds)
    throw MapError("cannot read bathymetry file '" + path + "': not a raster GDAL can open (" +
                   detail::printable(CPLGetLastErrorMsg(), 200) + ")");
  if (ds->GetRasterCount() < 1) throw fileError(path, "has no band");
  if (esri) checkEsriCellsAsNativeReader(path, *ds->GetRasterBand(1), ds->GetRasterXSize());
  return ds;
}

using detail::crsLabel;  // gdal_crs.hpp

/// The label of the dataset's CRS: crsLabel, or where that finds no authority code (a NetCDF's CF
/// grid mapping without a WKT: GDAL names its CRS "unknown"), the EPSG code the grid mapping
/// states (`epsg_code` or `EPSG_code` of the variable the band's `grid_mapping` names, as GDAL's
/// netCDF driver lists them: "crs#epsg_code") when it matches the definition.
std::string datasetCrsLabel(GDALDataset& ds, const OGRSpatialReference& srs) {
  const std::string own = crsLabel(srs);
  if (own.find(':') != std::string::npos) return own;
  const char* gm = ds.GetRasterBand(1)->GetMetadataItem("grid_mapping");
  if (!gm) return own;
  for (const char* att : {"#epsg_code", "#EPSG_code"})
    if (const char* code = ds.GetMetadataItem((std::string(gm) + att).c_str()))
      if (const auto epsg = detail::statedEpsgMatching(srs, code)) return *epsg;
  return own;
}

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
  const std::string own = datasetCrsLabel(*ds, *srs);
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
