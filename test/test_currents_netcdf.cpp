// The NetCDF currents reader (issue 21 item 1): CF variables and axes in any order, packed and
// cm/s values, fill values, lon/lat grids put into UTM with the vectors rotated, and each named
// error on its own fixture (test/data/currents/make_currents_fixtures.py).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <string>

#include "currents_netcdf.hpp"

namespace {
using namespace iaco3d;

const std::string kDir = std::string(IACO3D_SOURCE_DIR) + "/test/data/currents/";

std::string errorOf(const std::string& file) {
  try {
    readCurrentsNetcdf(kDir + file);
  } catch (const MapError& e) {
    return e.what();
  }
  return "";
}

TEST(CurrentsNetcdf, ProjectedFileWithPackedCmPerSecondAndAFillValue) {
  ASSERT_TRUE(haveNetcdf());
  const CurrentsFile f = readCurrentsNetcdf(kDir + "projected_xy.nc");
  EXPECT_EQ(f.u_name, "east");
  EXPECT_EQ(f.v_name, "north");
  EXPECT_EQ(f.w_name, "");
  EXPECT_EQ(f.crs, "EPSG:32610");
  EXPECT_EQ(f.time_origin, "2024-03-01T06:00:00Z");
  EXPECT_EQ(f.fill_values, 1u);
  const GridCurrents& g = f.field;
  EXPECT_FALSE(g.steady());
  // y was stored decreasing, depth positive down: both come out increasing, z = -depth
  EXPECT_EQ(g.yAxis().values, (std::vector<double>{0, 100, 200}));
  EXPECT_EQ(g.zAxis().values, (std::vector<double>{-50, 0}));
  EXPECT_EQ(g.tAxis().values, (std::vector<double>{0, 7200}));
  // u = 0.1 + 1e-3 x - 2e-3 depth + 0.05 t[h];  v = -0.2 + 1e-3 y (packed, cm/s)
  const Vec3 a = g.velocity(Vec3(200, 0, 0), 0);
  EXPECT_NEAR(a.x(), 0.3, 1e-6);
  EXPECT_NEAR(a.y(), -0.2, 1e-6);
  EXPECT_NEAR(g.velocity(Vec3(200, 0, -50), 0).x(), 0.2, 1e-6);
  EXPECT_NEAR(g.velocity(Vec3(200, 200, 0), 7200).x(), 0.4, 1e-6);
  EXPECT_NEAR(g.velocity(Vec3(200, 200, 0), 7200).y(), 0.0, 1e-6);
  const Vec3 m = g.velocity(Vec3(250, 150, -25), 3600);  // linear: interpolation is exact
  EXPECT_NEAR(m.x(), 0.1 + 0.25 - 0.05 + 0.05, 1e-6);
  EXPECT_NEAR(m.y(), -0.2 + 0.15, 1e-6);
  // the fill value: no information, not zero
  EXPECT_FALSE(knownCurrent(g.velocity(Vec3(100, 100, 0), 0)));
  EXPECT_FALSE(knownCurrent(g.velocity(Vec3(50, 50, -10), 0)));
  EXPECT_TRUE(knownCurrent(g.velocity(Vec3(250, 50, -10), 0)));
  // outside: unknown by default, still water when asked
  EXPECT_FALSE(knownCurrent(g.velocity(Vec3(301, 50, -10), 0)));
  CurrentsFileOptions zero;
  zero.outside = CurrentsOutside::kZero;
  EXPECT_EQ(readCurrentsNetcdf(kDir + "projected_xy.nc", zero).field.velocity(Vec3(301, 0, 0), 0),
            Vec3::Zero());
}

TEST(CurrentsNetcdf, DimensionsInReverseOrderElevationUpAndDays) {
  const CurrentsFile f = readCurrentsNetcdf(kDir + "hycom_reversed.nc");
  EXPECT_EQ(f.u_name, "water_u");
  EXPECT_EQ(f.w_name, "water_w");
  EXPECT_EQ(f.time_origin, "2000-01-01T00:00:00Z");
  EXPECT_EQ(f.field.tAxis().values, (std::vector<double>{0, 21600}));
  EXPECT_EQ(f.field.zAxis().values, (std::vector<double>{-40, -10}));
  // u = 0.3 + 0.01 z, v = 0.001 (x - 1000) + t[days], w = 0.001
  const Vec3 c = f.field.velocity(Vec3(2000, 0, -10), 21600);
  EXPECT_NEAR(c.x(), 0.2, 1e-7);  // stored as float samples
  EXPECT_NEAR(c.y(), 1.25, 1e-7);
  EXPECT_NEAR(c.z(), 0.001, 1e-7);
  const Vec3 d = f.field.velocity(Vec3(1250, 250, -40), 0);
  EXPECT_NEAR(d.x(), -0.1, 1e-7);
  EXPECT_NEAR(d.y(), 0.25, 1e-7);
}

TEST(CurrentsNetcdf, LonLatGridIsPutIntoUtmWithTheVectorsRotated) {
  const CurrentsFile f = readCurrentsNetcdf(kDir + "lonlat_cmems.nc");
  EXPECT_EQ(f.u_name, "uo");
  EXPECT_EQ(f.crs, "EPSG:32610");  // the UTM zone of the centre, -124.15 E
  EXPECT_NE(f.crs_source.find("4326"), std::string::npos);
  EXPECT_EQ(f.fill_values, 0u);
  const CurrentBounds b = f.field.bounds();
  ASSERT_TRUE(std::isfinite(b.lo.x()) && std::isfinite(b.hi.y()));
  // inside 0.1 deg x 0.08 deg (~7.4 km x 8.9 km), nodes at the field's own spacing at its
  // centre (0.02 deg of longitude, ~1.48 km): the box loses less than one spacing
  const double h = f.field.xAxis().values[1] - f.field.xAxis().values[0];
  EXPECT_NEAR(h, 1484, 5);
  EXPECT_LE(b.hi.x() - b.lo.x(), 7420);
  EXPECT_GT(b.hi.x() - b.lo.x(), 7420 - h);
  EXPECT_LE(b.hi.y() - b.lo.y(), 8900);
  EXPECT_GT(b.hi.y() - b.lo.y(), 8900 - h);
  const Vec3 c =
      f.field.velocity(Vec3(0.5 * (b.lo.x() + b.hi.x()), 0.5 * (b.lo.y() + b.hi.y()), -3), 0);
  // 0.5 m/s east; grid north differs from true north by the meridian convergence
  // gamma ~ (lon - lon0) sin(lat) = -1.15 deg sin(48.24 deg) = -0.86 deg: east points slightly
  // to grid south-east west of the central meridian
  EXPECT_NEAR(c.head<2>().norm(), 0.5, 1e-5);
  const double angle = std::atan2(c.y(), c.x()) * 180 / M_PI;
  EXPECT_NEAR(angle, -1.15 * std::sin(48.24 * M_PI / 180), 0.03);
}

TEST(CurrentsNetcdf, EachFaultOfAFileIsANamedError) {
  EXPECT_NE(errorOf("bad_no_velocity.nc").find("no velocity variable"), std::string::npos);
  EXPECT_NE(errorOf("bad_no_velocity.nc").find("temperature"), std::string::npos);
  EXPECT_NE(errorOf("bad_mismatched.nc").find("mismatched dimensions"), std::string::npos);
  EXPECT_NE(errorOf("bad_nan.nc").find("NaN"), std::string::npos) << errorOf("bad_nan.nc");
  EXPECT_NE(errorOf("bad_units.nc").find("unknown units 'knots'"), std::string::npos)
      << errorOf("bad_units.nc");
  EXPECT_NE(errorOf("bad_time.nc").find("unusable time axis"), std::string::npos)
      << errorOf("bad_time.nc");
  EXPECT_NE(errorOf("bad_time_order.nc").find("unusable time axis"), std::string::npos);
  // found by fuzz_currents: each component at most 20 m/s, the speed of a sample above it
  EXPECT_NE(errorOf("bad_fast_diagonal.nc").find("m/s at sample"), std::string::npos)
      << errorOf("bad_fast_diagonal.nc");
  for (const char* f : {"bad_no_velocity.nc", "bad_units.nc", "bad_time.nc"})
    EXPECT_NE(errorOf(f).find(f), std::string::npos) << "names the file";
}

// Found by scripts/ros_stress.py (~load_currents): the first half of a valid file loaded, the
// missing values read as fill values by libnetcdf. Every cut that loses variable data is refused.
TEST(CurrentsNetcdf, ATruncatedFileIsRefusedNamingIt) {
  std::ifstream in(kDir + "shelf_jet.nc", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 1000u);
  EXPECT_NO_THROW(readCurrentsNetcdfMemory(bytes.data(), bytes.size(), "whole.nc"));
  const std::string file = std::string(IACO3D_BINARY_DIR) + "/cut.nc";
  for (const std::size_t cut : {bytes.size() / 2, bytes.size() - 4, bytes.size() - 1}) {
    std::ofstream(file, std::ios::binary | std::ios::trunc).write(bytes.data(), long(cut));
    for (const bool memory : {false, true}) {  // the file path (nc_open) read it as fill values
      try {
        if (memory)
          readCurrentsNetcdfMemory(bytes.data(), cut, "cut.nc");
        else
          readCurrentsNetcdf(file);
        ADD_FAILURE() << "a file cut at " << cut << " of " << bytes.size() << " bytes loaded"
                      << (memory ? " from memory" : "");
      } catch (const MapError& e) {
        EXPECT_NE(std::string(e.what()).find("cut.nc"), std::string::npos) << e.what();
      }
    }
  }
}

TEST(CurrentsNetcdf, NotARegularFileOrNotNetcdfIsRefusedBeforeReading) {
  EXPECT_THROW(readCurrentsNetcdf("/dev/zero"), MapError);
  EXPECT_THROW(readCurrentsNetcdf(kDir), MapError);
  EXPECT_THROW(readCurrentsNetcdf(kDir + "missing.nc"), MapError);
  const std::string text = std::string(IACO3D_BINARY_DIR) + "/not_netcdf.nc";
  std::ofstream(text) << "netcdf? no\n";
  try {
    readCurrentsNetcdf(text);
    FAIL();
  } catch (const MapError& e) {
    EXPECT_NE(std::string(e.what()).find("not a NetCDF file"), std::string::npos) << e.what();
  }
}

TEST(CurrentsNetcdf, AHeaderDeclaringMoreThanTheFileHoldsIsRefusedBeforeLibnetcdfAllocates) {
  // found by fuzz_currents: headers of < 1 KB that make libnetcdf allocate 16 GiB and 7 GiB
  for (const char* name : {"regression-huge-dimension-count", "regression-oom-bad-attribute-type"})
    try {
      readCurrentsNetcdf(std::string(IACO3D_SOURCE_DIR) + "/fuzz/corpus/currents/" + name);
      FAIL() << name;
    } catch (const MapError& e) {
      EXPECT_NE(std::string(e.what()).find("a damaged NetCDF file"), std::string::npos) << e.what();
    }
  // every fixture's header passes the guard
  for (const char* g : {"projected_xy.nc", "lonlat_cmems.nc", "hycom_reversed.nc"})
    EXPECT_NO_THROW(readCurrentsNetcdf(kDir + g)) << g;
}

TEST(CurrentsNetcdf, MemoryReadEqualsFileRead) {
  std::ifstream in(kDir + "projected_xy.nc", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const CurrentsFile a = readCurrentsNetcdf(kDir + "projected_xy.nc");
  const CurrentsFile b = readCurrentsNetcdfMemory(bytes.data(), bytes.size(), "mem.nc");
  ASSERT_EQ(a.field.sampleCount(), b.field.sampleCount());
  for (double x : {0.0, 55.0, 210.0})
    for (double t : {0.0, 1000.0}) {
      const Vec3 p(x, 150, -20), va = a.field.velocity(p, t), vb = b.field.velocity(p, t);
      EXPECT_EQ(knownCurrent(va), knownCurrent(vb));
      if (knownCurrent(va)) {
        EXPECT_EQ(va, vb);
      }
    }
  EXPECT_THROW(readCurrentsNetcdfMemory("CDF\x01garbage", 11, "mem.nc"), MapError);
}

}  // namespace
