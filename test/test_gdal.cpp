// GDAL-backed rasters read into the same grid as the ESRI ASCII reader: a GeoTIFF (north-up) and
// a south-up raster written here with GDAL from a bundled grid must read back cell for cell.
#include <gdal_priv.h>
#include <gtest/gtest.h>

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
