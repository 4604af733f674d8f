// GDAL-backed rasters read into the same grid as the ESRI ASCII reader: a GeoTIFF (north-up) and
// a south-up raster written here with GDAL from a bundled grid must read back cell for cell.
#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "iaco3d/maps/bathymetry.hpp"
#include "map_io.hpp"

namespace {

const std::string kGrid = std::string(IACO3D_SOURCE_DIR) + "/data/b_steep_slope_21x21.asc";

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("iaco3d_gdal_" + name)).string();
}

/// Writes a grid as a one-band GeoTIFF; southUp flips the row order and the geotransform.
void writeTiff(const iaco3d::BathymetryGrid& g, const std::string& path, bool southUp,
               double nodata, int nodataCol, int nodataRow) {
  GDALAllRegister();
  GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GTiff");
  ASSERT_NE(drv, nullptr);
  const int nx = g.ncols(), ny = g.nrows();
  GDALDataset* ds = drv->Create(path.c_str(), nx, ny, 1, GDT_Float32, nullptr);
  ASSERT_NE(ds, nullptr);
  double gt[6] = {g.xll, g.cell, 0, southUp ? g.yll : g.ymax(), 0, southUp ? g.cell : -g.cell};
  ds->SetGeoTransform(gt);
  std::vector<float> buf(std::size_t(nx) * ny);
  for (int r = 0; r < ny; ++r)
    for (int c = 0; c < nx; ++c) {
      const int j = southUp ? r : ny - 1 - r;
      buf[std::size_t(r) * nx + c] =
          (c == nodataCol && j == nodataRow) ? float(nodata) : float(g.elevation(c, j));
    }
  GDALRasterBand* band = ds->GetRasterBand(1);
  band->SetNoDataValue(nodata);
  ASSERT_EQ(band->RasterIO(GF_Write, 0, 0, nx, ny, buf.data(), nx, ny, GDT_Float32, 0, 0), CE_None);
  GDALClose(ds);
}

void expectSame(const iaco3d::BathymetryGrid& a, const iaco3d::BathymetryGrid& b, int nodataCol,
                int nodataRow) {
  ASSERT_EQ(a.ncols(), b.ncols());
  ASSERT_EQ(a.nrows(), b.nrows());
  EXPECT_DOUBLE_EQ(a.xll, b.xll);
  EXPECT_DOUBLE_EQ(a.yll, b.yll);
  EXPECT_DOUBLE_EQ(a.cell, b.cell);
  for (int j = 0; j < a.nrows(); ++j)
    for (int i = 0; i < a.ncols(); ++i) {
      if (i == nodataCol && j == nodataRow) {
        EXPECT_TRUE(std::isnan(b.elevation(i, j)));
      } else {
        EXPECT_NEAR(a.elevation(i, j), b.elevation(i, j), 1e-3) << i << "," << j;
      }
    }
}

TEST(Gdal, IsCompiledIn) { EXPECT_TRUE(iaco3d::haveGdal()); }

TEST(Gdal, NorthUpGeoTiffMatchesTheAsciiGrid) {
  const iaco3d::BathymetryGrid asc = iaco3d::readEsriAscii(kGrid);
  const std::string path = tempPath("north.tif");
  writeTiff(asc, path, false, -9999, 3, 7);
  expectSame(asc, iaco3d::readBathymetry(path), 3, 7);
  std::filesystem::remove(path);
}

TEST(Gdal, SouthUpRasterMatchesTheAsciiGrid) {
  const iaco3d::BathymetryGrid asc = iaco3d::readEsriAscii(kGrid);
  const std::string path = tempPath("south.tif");
  writeTiff(asc, path, true, -32768, 10, 0);
  expectSame(asc, iaco3d::readBathymetry(path), 10, 0);
  std::filesystem::remove(path);
}

TEST(Gdal, NodataCellMakesItsColumnInfeasible) {
  const iaco3d::BathymetryGrid asc = iaco3d::readEsriAscii(kGrid);
  const std::string path = tempPath("hole.tif");
  writeTiff(asc, path, false, -9999, 5, 5);
  const iaco3d::BathymetryMap map(iaco3d::readBathymetry(path));
  const iaco3d::Vec3 above(asc.xll + 5.5 * asc.cell, asc.yll + 5.5 * asc.cell, -10.0);
  EXPECT_FALSE(map.isFree(above));
  EXPECT_NE(map.whyNotFree(above).find("NODATA"), std::string::npos);
  std::filesystem::remove(path);
}

TEST(Gdal, UnreadableFilesGiveAMapErrorNamingTheFile) {
  const std::string path = tempPath("garbage.tif");
  { std::ofstream(path) << "this is not a raster\n"; }
  try {
    iaco3d::readBathymetry(path);
    FAIL() << "expected MapError";
  } catch (const iaco3d::MapError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_THROW(iaco3d::readBathymetry(tempPath("does_not_exist.nc")), iaco3d::MapError);
  std::filesystem::remove(path);
}

/// The MapError of readBathymetry(path), or "" when it reads the file.
std::string readError(const std::string& path) {
  try {
    iaco3d::readBathymetry(path);
  } catch (const iaco3d::MapError& e) {
    return e.what();
  }
  return "";
}

TEST(Gdal, SpecialFilesAreRefusedByNameBeforeGdalOpensThem) {
  // Issue 25: a FIFO blocked GDALOpenEx in open(); a device or directory is refused by kind.
  const std::string dir = tempPath("special");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir + "/dir.tif");
  std::filesystem::create_symlink("/dev/zero", dir + "/zero.tif");
  ASSERT_EQ(::mkfifo((dir + "/fifo.tif").c_str(), 0600), 0);
  EXPECT_NE(readError(dir + "/zero.tif").find("is a character device"), std::string::npos);
  EXPECT_NE(readError(dir + "/fifo.tif").find("is a FIFO"), std::string::npos);
  EXPECT_NE(readError(dir + "/dir.tif").find("is a directory"), std::string::npos);
  EXPECT_NE(readError("/dev/urandom").find("is a character device"), std::string::npos);
  // A .prj beside a raster that is not a regular file is refused too (GDAL would read it).
  {
    std::ofstream(dir + "/grid.txt") << "ncols 2\nnrows 1\nxllcorner 0\nyllcorner 0\n"
                                        "cellsize 10\n-5 -6\n";
  }
  std::filesystem::create_symlink("/dev/zero", dir + "/grid.prj");
  const std::string prj = readError(dir + "/grid.txt");
  EXPECT_NE(prj.find(".prj file"), std::string::npos) << prj;
  EXPECT_NE(prj.find("is a character device"), std::string::npos) << prj;
  std::filesystem::remove_all(dir);
}

TEST(Gdal, EsriGridsUnderAnyNameReadNonFiniteCellsAsTheNativeReader) {
  // Issue 25: through GDAL (any name but .asc) `nan`, `inf` and `abc` cells were read as 0 m;
  // the native reader takes nan as NODATA and refuses inf and abc by name.
  const std::string header = "ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 10\n";
  const std::string path = tempPath("cells.txt"), asc = tempPath("cells.asc");
  const auto write = [&](const std::string& cells) {
    std::ofstream(path) << header << cells;
    std::ofstream(asc) << header << cells;
  };
  write("-5 nan -7\n-8 -9 -10\n");
  const iaco3d::BathymetryGrid viaGdal = iaco3d::readBathymetry(path);
  const iaco3d::BathymetryGrid native = iaco3d::readEsriAscii(asc);
  ASSERT_EQ(viaGdal.ncols(), 3);
  EXPECT_TRUE(std::isnan(viaGdal.elevation(1, 1)));  // row 1 (north), column 2: NODATA
  EXPECT_TRUE(std::isnan(native.elevation(1, 1)));
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 3; ++i) {
      if (i != 1 || j != 1) {
        EXPECT_EQ(viaGdal.elevation(i, j), native.elevation(i, j));
      }
    }
  for (const char* bad : {"inf", "-inf", "abc", "1e999"}) {
    write(std::string("-5 -6 -7\n-8 ") + bad + " -10\n");
    const std::string err = readError(path);
    EXPECT_NE(err.find(std::string("value '") + bad + "' at row 2, column 2 is not"),
              std::string::npos)
        << bad << ": " << err;
    std::string nativeErr;
    try {
      iaco3d::readEsriAscii(asc);
    } catch (const iaco3d::MapError& e) {
      nativeErr = e.what();
    }
    EXPECT_EQ(err.substr(err.find(": ")), nativeErr.substr(nativeErr.find(": "))) << bad;
  }
  std::filesystem::remove(path);
  std::filesystem::remove(asc);
}

TEST(Gdal, BlocksFarLargerThanTheRasterAreRefusedBeforeGdalAllocatesThem) {
  // fuzz_gdal's input: a 328-byte TIFF declaring 16387 x 3 pixels in 49472 pixel-interleaved
  // bands, so one strip of band 1 is 3.2 GB; GDAL allocated it (out of memory under the fuzzer)
  // and only then found the data missing.
  const std::string path =
      IACO3D_SOURCE_DIR "/fuzz/corpus/gdal/regression-49472-interleaved-bands.tif";
  try {
    iaco3d::readBathymetry(path);
    FAIL() << "expected MapError";
  } catch (const iaco3d::MapError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("49472 band(s)"), std::string::npos) << what;
    EXPECT_NE(what.find("MiB are allowed"), std::string::npos) << what;
  }
}

}  // namespace

namespace {
TEST(Gdal, NetCdfGridMatchesTheAsciiGrid) {
  GDALAllRegister();
  GDALDriver* nc = GetGDALDriverManager()->GetDriverByName("netCDF");
  if (!nc) GTEST_SKIP() << "this GDAL has no netCDF driver";
  const iaco3d::BathymetryGrid asc = iaco3d::readEsriAscii(kGrid);
  const std::string tif = tempPath("for_nc.tif"), path = tempPath("grid.nc");
  writeTiff(asc, tif, false, -9999, 2, 2);
  GDALDataset* src = static_cast<GDALDataset*>(GDALOpen(tif.c_str(), GA_ReadOnly));
  ASSERT_NE(src, nullptr);
  GDALDataset* dst = nc->CreateCopy(path.c_str(), src, FALSE, nullptr, nullptr, nullptr);
  ASSERT_NE(dst, nullptr);
  GDALClose(dst);
  GDALClose(src);
  expectSame(asc, iaco3d::readBathymetry(path), 2, 2);
  std::filesystem::remove(tif);
  std::filesystem::remove(path);
}
}  // namespace

// --- geographic rasters, CRS, depths positive down (issue 10 item 8) ---------------------------
#include <gdal_utils.h>
#include <ogr_spatialref.h>

#include "gdal_crs.hpp"
#include "iaco3d/iaco3d.hpp"

namespace {

const std::string kShelf = std::string(IACO3D_SOURCE_DIR) + "/data/a_flat_shelf_21x21.asc";

/// Runs a GDAL utility's C API (gdal_translate, gdalwarp) on one dataset: make(argv) creates
/// its options, run(in, options) writes the output, done(options) frees them.
template <class Make, class Run, class Done>
void gdalUtility(const std::string& src, std::vector<std::string> args, Make make, Run run,
                 Done done) {
  GDALAllRegister();
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  auto* options = make(argv.data(), nullptr);
  GDALDatasetH in = GDALOpen(src.c_str(), GA_ReadOnly);
  ASSERT_NE(in, nullptr) << src;
  GDALDatasetH out = run(in, options);
  ASSERT_NE(out, nullptr);
  GDALClose(out);
  GDALClose(in);
  done(options);
}

void gdalTranslate(const std::string& src, const std::string& dst, std::vector<std::string> args) {
  gdalUtility(
      src, std::move(args), GDALTranslateOptionsNew,
      [&](GDALDatasetH in, GDALTranslateOptions* o) {
        return GDALTranslate(dst.c_str(), in, o, nullptr);
      },
      GDALTranslateOptionsFree);
}

void gdalWarp(const std::string& src, const std::string& dst, std::vector<std::string> args) {
  gdalUtility(
      src, std::move(args), GDALWarpAppOptionsNew,
      [&](GDALDatasetH in, GDALWarpAppOptions* o) {
        return GDALWarp(dst.c_str(), nullptr, 1, &in, o, nullptr);
      },
      GDALWarpAppOptionsFree);
}

bool haveNetCdf() {
  GDALAllRegister();
  return GetGDALDriverManager()->GetDriverByName("netCDF") != nullptr;
}

/// The exact optimum between two world points on the lattice `g` over the grid [m].
double optimumLength(const iaco3d::BathymetryGrid& grid, const iaco3d::LatticeGeometry& g,
                     const iaco3d::Vec3& a, const iaco3d::Vec3& b) {
  const iaco3d::BathymetryMap map(grid);
  const iaco3d::Lattice lattice = iaco3d::Lattice::fromMap(map, g);
  const iaco3d::SearchGraph graph(lattice, map, iaco3d::snapToLattice(lattice, map, a, "start"),
                                  iaco3d::snapToLattice(lattice, map, b, "goal"), {});
  const iaco3d::PlanResult r = iaco3d::planOptimal(graph);
  EXPECT_TRUE(bool(r));
  return r.length_m;
}

// The GEBCO-like NetCDF of the issue (the shelf grid labelled as 1' cells in EPSG:4326) was
// planned on with 0.0167 "m" cells: a 9.9 m path across 35 km. It is now reprojected to the UTM
// zone of its centre (10N): cells of ~1.5 km, 25.7 km × 38.9 km.
TEST(GdalCrs, GeographicNetCdfIsReprojectedToTheUtmZoneOfItsCentre) {
  if (!haveNetCdf()) GTEST_SKIP() << "this GDAL has no netCDF driver";
  const std::string nc = tempPath("shelf.nc");
  gdalTranslate(
      kShelf, nc,
      {"-of", "netCDF", "-a_srs", "EPSG:4326", "-a_ullr", "-125.97", "48.97", "-125.62", "48.62"});
  const iaco3d::BathymetryGrid g = iaco3d::readBathymetry(nc);
  EXPECT_EQ(g.crs, "EPSG:32610");
  EXPECT_EQ(g.crs_source, "EPSG:4326");
  EXPECT_GT(g.cell, 1000);
  EXPECT_LT(g.cell, 2000);
  EXPECT_NEAR(g.xmax() - g.xll, 0.35 * 111320 * std::cos(48.795 * M_PI / 180), 2500);
  EXPECT_NEAR(g.ymax() - g.yll, 0.35 * 111200, 2500);
  // Zone 10N: x around 500 km ± 3°, y = 5.4e6 m at 48.8° N.
  EXPECT_GT(g.xll, 200000);
  EXPECT_LT(g.xmax(), 800000);
  EXPECT_NEAR(0.5 * (g.yll + g.ymax()), 5.405e6, 2e4);
  // An explicit target CRS: UTM 9N (the zone west of it) is honoured; a geographic one refused.
  iaco3d::RasterOptions o;
  o.target_epsg = 32609;
  EXPECT_EQ(iaco3d::readBathymetry(nc, o).crs, "EPSG:32609");
  o.target_epsg = 4326;
  EXPECT_THROW(iaco3d::readBathymetry(nc, o), iaco3d::MapError);
  std::filesystem::remove(nc);
}

// Round trip: the UTM original warped to EPSG:4326 (as GEBCO distributes it) and read back is
// the same seabed (mean |difference| at the original's cell centres < 1 m, after two bilinear
// resamplings) and plans the same route: on the original's lattice, the exact optimum between the
// same two points differs by less than 1 %.
TEST(GdalCrs, GeographicCopyPlansTheRouteOfItsUtmOriginal) {
  if (!haveNetCdf()) GTEST_SKIP() << "this GDAL has no netCDF driver";
  const std::string utm = tempPath("shelf_utm.tif"), geo = tempPath("shelf_geo.nc");
  gdalTranslate(kShelf, utm, {"-of", "GTiff", "-a_srs", "EPSG:32610"});
  gdalWarp(utm, geo, {"-of", "netCDF", "-t_srs", "EPSG:4326", "-r", "bilinear"});
  const iaco3d::BathymetryGrid original = iaco3d::readEsriAscii(kShelf);
  const iaco3d::BathymetryGrid back = iaco3d::readBathymetry(geo);
  EXPECT_EQ(back.crs, "EPSG:32610");
  EXPECT_EQ(back.crs_source, "EPSG:4326");
  double sum = 0;
  int n = 0;
  for (int j = 1; j + 1 < original.nrows(); ++j)
    for (int i = 1; i + 1 < original.ncols(); ++i) {
      const double x = original.xll + (i + 0.5) * original.cell;
      const double y = original.yll + (j + 0.5) * original.cell;
      const double d = back.seabed(x, y) - original.elevation(i, j);
      if (std::isfinite(d)) sum += std::abs(d), ++n;
    }
  EXPECT_GT(n, 300);
  EXPECT_LT(sum / n, 1.0) << "mean |seabed difference| [m]";
  const iaco3d::LatticeGeometry g = iaco3d::BathymetryMap(original).defaultGeometry(11);
  const double y = original.yll + 10500, z = -60;
  const iaco3d::Vec3 a(original.xll + 3500, y, z), b(original.xmax() - 3500, y + 4000, z);
  const double lo = optimumLength(original, g, a, b), lg = optimumLength(back, g, a, b);
  EXPECT_NEAR(lg, lo, 0.01 * lo) << "UTM original " << lo << " m, via EPSG:4326 " << lg << " m";
  std::filesystem::remove(utm);
  std::filesystem::remove(geo);
}

TEST(GdalCrs, EsriGridWithAGeographicPrjIsReprojected) {
  const std::string dir = tempPath("prj_dir");
  std::filesystem::create_directories(dir);
  const std::string asc = dir + "/deg.asc";
  {
    std::ofstream(asc) << "ncols 3\nnrows 2\nxllcorner -125.97\nyllcorner 48.62\n"
                          "cellsize 0.0166666667\n-50 -60 -70\n-55 -65 -75\n";
  }
  EXPECT_THROW(iaco3d::readBathymetry(asc), iaco3d::MapError);  // no .prj: refused
  OGRSpatialReference wgs;
  wgs.importFromEPSG(4326);
  wgs.morphToESRI();
  char* wkt = nullptr;
  wgs.exportToWkt(&wkt);
  { std::ofstream(dir + "/deg.prj") << wkt; }
  CPLFree(wkt);
  const iaco3d::BathymetryGrid g = iaco3d::readBathymetry(asc);
  EXPECT_EQ(g.crs, "EPSG:32610");
  EXPECT_GT(g.cell, 100);
  std::filesystem::remove_all(dir);
}

TEST(GdalCrs, MetricRasterKeepsItsCrs) {
  const std::string utm = tempPath("keep_utm.tif");
  gdalTranslate(kShelf, utm, {"-of", "GTiff", "-a_srs", "EPSG:32610"});
  const iaco3d::BathymetryGrid g = iaco3d::readBathymetry(utm);
  EXPECT_EQ(g.crs, "EPSG:32610");
  EXPECT_EQ(g.crs_source, "");
  EXPECT_DOUBLE_EQ(g.cell, 1000);
  std::filesystem::remove(utm);
}

TEST(GdalCrs, DepthsPositiveDownAreRecognisedAndReadWithTheOption) {
  const iaco3d::BathymetryGrid asc = iaco3d::readEsriAscii(kGrid);
  iaco3d::BathymetryGrid depths = asc;
  depths.elevation = -asc.elevation;
  const std::string path = tempPath("depths.tif");
  writeTiff(depths, path, false, -9999, 4, 4);
  try {
    iaco3d::BathymetryMap(iaco3d::readBathymetry(path)).defaultGeometry();
    ADD_FAILURE() << "positive depths accepted as elevations";
  } catch (const iaco3d::MapError& e) {
    EXPECT_NE(std::string(e.what()).find("depth_positive_down = true"), std::string::npos)
        << e.what();
  }
  iaco3d::RasterOptions o;
  o.depth_positive_down = true;
  expectSame(asc, iaco3d::readBathymetry(path, o), 4, 4);
  std::filesystem::remove(path);
}

TEST(GdalCrs, RasterOptionsAreValidatedFromTheirTable) {
  iaco3d::RasterOptions o;
  o.target_epsg = -1;
  EXPECT_THROW(iaco3d::readBathymetry(kGrid, o), iaco3d::InvalidInput);
  o.target_epsg = 32610;  // a grid without a stated CRS cannot be reprojected
  EXPECT_THROW(iaco3d::readBathymetry(kGrid, o), iaco3d::MapError);
  int fields = 0;
  o.visit([&](const auto&, const iaco3d::FieldInfo&) { ++fields; });
  EXPECT_EQ(fields, 2);
}

// A CF grid mapping's stated EPSG code is taken only where GDAL matches the definition to it.
TEST(GdalCrs, AStatedEpsgCodeIsTakenOnlyWhereItMatchesTheDefinition) {
  OGRSpatialReference cf;  // what GDAL makes of a CF latitude_longitude mapping on WGS 84's axes
  ASSERT_EQ(cf.importFromWkt("GEOGCS[\"unknown\",DATUM[\"unnamed\",SPHEROID[\"Spheroid\","
                             "6378137,298.257223563]],PRIMEM[\"Greenwich\",0],UNIT[\"degree\","
                             "0.0174532925199433]]"),
            OGRERR_NONE);
  EXPECT_EQ(iaco3d::detail::crsLabel(cf), "unknown");
  EXPECT_EQ(iaco3d::detail::statedEpsgMatching(cf, "EPSG:4326").value_or(""), "EPSG:4326");
  EXPECT_EQ(iaco3d::detail::statedEpsgMatching(cf, "4326").value_or(""), "EPSG:4326");
  // a projected code, a datum on another ellipsoid (NAD27: Clarke 1866), no code at all
  for (const char* wrong : {"EPSG:32610", "EPSG:4267", "EPSG:", "WGS84", ""})
    EXPECT_FALSE(iaco3d::detail::statedEpsgMatching(cf, wrong)) << wrong;
}

// Issue 23's "Why": a geographic NetCDF (GEBCO's layout: CF lat/lon axes in degrees, elevation
// in metres; the fixture is written by ncgen, test/data/bathymetry/make_bathymetry_fixtures.py)
// is reprojected to UTM, and a request between two points in open water delivers a path that
// begins and ends exactly at them (it began 540 m from the start, at its lattice node).
TEST(GdalCrs, AGeographicNetCdfPlansFromTheRequestedPointToTheRequestedPoint) {
  if (!haveNetCdf()) GTEST_SKIP() << "this GDAL has no netCDF driver";
  const iaco3d::BathymetryGrid g = iaco3d::readBathymetry(std::string(IACO3D_SOURCE_DIR) +
                                                          "/test/data/bathymetry/lonlat_shelf.nc");
  EXPECT_EQ(g.crs, "EPSG:32610");
  // reprojected from the CRS its CF grid mapping states (GDAL alone names it "unknown": its
  // ellipsoid is WGS 84's, its datum unnamed; the mapping's epsg_code says which)
  EXPECT_EQ(g.crs_source, "EPSG:4326");
  EXPECT_GT(g.cell, 1000);
  EXPECT_LT(g.cell, 2000);
  iaco3d::BathymetryOptions bo;
  bo.clearance = 10;
  const iaco3d::BathymetryMap map(g, bo);
  const iaco3d::Lattice lattice = iaco3d::Lattice::fromMap(map, map.defaultGeometry(11));
  const iaco3d::LatticeGeometry& lg = lattice.geometry();
  // Two points in open water, off the nodes (a third of a cell from them, between levels).
  const iaco3d::Vec3 start = lg.position(iaco3d::Index3(2, 12, 8)) +
                             lg.spacing.cwiseProduct(iaco3d::Vec3(0.3, -0.35, 0.4));
  const iaco3d::Vec3 goal = lg.position(iaco3d::Index3(lg.shape[0] - 3, 10, 8)) +
                            lg.spacing.cwiseProduct(iaco3d::Vec3(-0.3, 0.3, -0.45));
  ASSERT_TRUE(map.isFree(start)) << map.whyNotFree(start);
  ASSERT_TRUE(map.isFree(goal)) << map.whyNotFree(goal);
  iaco3d::RequestOptions o;
  o.planner.algorithm = iaco3d::Algorithm::kOptimal;
  const iaco3d::PlanOutcome out = iaco3d::planRequest(
      map, lattice, iaco3d::PlanRequest{iaco3d::Endpoint::at(start), iaco3d::Endpoint::at(goal), 1},
      o);
  ASSERT_EQ(out.status, iaco3d::RequestStatus::kSuccess) << out.message;
  const std::vector<iaco3d::Vec3>& path = *out.deliveredPath(*out.best());
  EXPECT_EQ(path.front(), start);
  EXPECT_EQ(path.back(), goal);
  EXPECT_TRUE(out.start_join.joined);
  EXPECT_TRUE(out.goal_join.joined);
  EXPECT_GT((start - lg.position(out.start)).norm(), 100) << "the start is no lattice node";
  EXPECT_EQ(iaco3d::whyPathIsInvalid(map, path), "");
}

}  // namespace
