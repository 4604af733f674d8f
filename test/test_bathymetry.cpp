// The bathymetry map source: bilinear seabed, the free-space rules, the exact segment test
// against dense sampling, and the default lattices.
#include <gtest/gtest.h>

#include "fixtures.hpp"

namespace iaco3d::test {
namespace {

TEST(Seabed, BilinearBetweenCellCentresConstantAtTheEdges) {
  BathymetryGrid g = flatGrid(3, 2, 0, 10);  // x 0..30, y 0..20
  g.elevation << -10, -20,                   //
      -30, -40,                              //
      -50, -60;                      // elevation(i, j): i = 0..2 rows of this literal, j = 0..1
  EXPECT_EQ(g.seabed(5, 5), -10);    // centre of cell (0, 0)
  EXPECT_EQ(g.seabed(15, 15), -40);  // centre of cell (1, 1)
  EXPECT_DOUBLE_EQ(g.seabed(10, 5), -20);   // halfway between (0, 0) and (1, 0)
  EXPECT_DOUBLE_EQ(g.seabed(10, 10), -25);  // the mean of four centres
  EXPECT_DOUBLE_EQ(g.seabed(7.5, 5), -15);  // a quarter of the way
  EXPECT_EQ(g.seabed(0, 0), -10);           // outer half cell: constant
  EXPECT_EQ(g.seabed(30, 20), -60);
  EXPECT_EQ(g.seabed(30, 15), -60);
  EXPECT_TRUE(std::isnan(g.seabed(-0.1, 5)));
  EXPECT_TRUE(std::isnan(g.seabed(5, 20.1)));
}

TEST(BathymetryMap, FreeMeansAboveTheSeabedWithClearanceAndBelowTheMinimumDepth) {
  BathymetryOptions o;
  o.clearance = 5;
  o.min_depth = 2;
  const BathymetryMap map(flatGrid(4, 4, -50, 10), o);
  EXPECT_TRUE(map.isFree(Vec3(20, 20, -45)));  // exactly the clearance
  EXPECT_FALSE(map.isFree(Vec3(20, 20, -45.01)));
  EXPECT_TRUE(map.isFree(Vec3(20, 20, -2)));  // exactly the minimum depth
  EXPECT_FALSE(map.isFree(Vec3(20, 20, -1.99)));
  EXPECT_FALSE(map.isFree(Vec3(41, 20, -20)));  // off the grid
  EXPECT_NE(map.whyNotFree(Vec3(20, 20, -47)).find("less than the clearance 5 m"),
            std::string::npos);
  EXPECT_NE(map.whyNotFree(Vec3(20, 20, -1)).find("above the minimum depth"), std::string::npos);
  EXPECT_NE(map.whyNotFree(Vec3(41, 20, -20)).find("outside the map"), std::string::npos);
  EXPECT_NE(map.whyNotFree(Vec3(20, 20, -60)).find("inside the seabed"), std::string::npos);
  const BathymetryMap plain(flatGrid(4, 4, -50, 10));
  EXPECT_FALSE(plain.isFree(Vec3(20, 20, -50)));  // on the seabed is not free
  EXPECT_TRUE(plain.isFree(Vec3(20, 20, -49.999)));
  EXPECT_TRUE(plain.isFree(Vec3(20, 20, 0)));  // the surface, with no minimum depth
}

TEST(BathymetryMap, WhyNotFreeIsEmptyExactlyWhereFree) {
  const BundledProblem p("b_steep_slope_21x21.asc");
  BathymetryOptions o;
  o.clearance = 20;
  o.min_depth = 10;
  const BathymetryMap map(p.map.grid(), o);
  const BathymetryGrid& g = map.grid();
  for (int n = 0; n < 3000; ++n) {
    const double x = g.xll - 500 + unit(3 * n) * (g.xmax() - g.xll + 1000);
    const double y = g.yll - 500 + unit(3 * n + 1) * (g.ymax() - g.yll + 1000);
    const double z = -1300 + unit(3 * n + 2) * 1310;
    const Vec3 q(x, y, z);
    EXPECT_EQ(map.isFree(q), map.whyNotFree(q).empty()) << detail::str(q);
  }
}

/// The smallest height above the seabed minus the clearance along a segment, sampled densely.
double sampledMargin(const BathymetryMap& map, const Vec3& a, const Vec3& b, int samples) {
  double m = kInf;
  for (int s = 0; s <= samples; ++s) {
    const Vec3 q = a + (double(s) / samples) * (b - a);
    const double gap = q.z() - map.grid().seabed(q.x(), q.y());
    if (std::isnan(gap)) return -kInf;
    m = std::min(m, gap - map.options().clearance);
  }
  return m;
}

TEST(BathymetryMap, ExactSegmentTestAgreesWithDenseSampling) {
  const BundledProblem p("b_steep_slope_21x21.asc");
  for (const double clearance : {0.0, 30.0}) {
    BathymetryOptions o;
    o.clearance = clearance;
    const BathymetryMap map(p.map.grid(), o);
    const BathymetryGrid& g = map.grid();
    int free = 0, blocked = 0;
    for (int n = 0; n < 600; ++n) {
      auto point = [&](std::uint64_t h, double reach) {
        const double x = g.xll + 500 + unit(h) * (g.xmax() - g.xll - 1000);
        const double y = g.yll + 500 + unit(h + 1) * (g.ymax() - g.yll - 1000);
        const double z = g.seabed(x, y) + clearance + 1 + unit(h + 2) * reach;
        return Vec3(x, y, std::min(z, 0.0));
      };
      // Short and long segments with both ends free, near the seabed.
      const Vec3 a = point(10 * n, 200);
      Vec3 b = point(10 * n + 5, 200);
      if (n % 2) b = a + (b - a) * (1500 / (b - a).norm());
      if (!map.isFree(a) || !map.isFree(b)) continue;
      const bool exact = map.isSegmentFree(a, b);
      EXPECT_EQ(exact, map.isSegmentFree(b, a)) << detail::str(a) << " " << detail::str(b);
      const double sampled = sampledMargin(map, a, b, 20000);
      if (exact) {
        ++free;
        EXPECT_GE(sampled, -1e-9) << detail::str(a) << " -> " << detail::str(b);
      } else {
        ++blocked;
        EXPECT_LT(sampled, 1e-3) << detail::str(a) << " -> " << detail::str(b);
      }
    }
    EXPECT_GT(free, 50) << "clearance " << clearance;
    EXPECT_GT(blocked, 50) << "clearance " << clearance;
  }
}

TEST(BathymetryMap, DefaultAndSpacedLattices) {
  const BundledProblem p("a_flat_shelf_21x21.asc");
  const BathymetryGrid& g = p.map.grid();
  const LatticeGeometry d = p.map.defaultGeometry(11);
  EXPECT_TRUE((d.shape == Index3(21, 21, 11)).all());
  EXPECT_DOUBLE_EQ(d.origin.x(), g.xll + 500);
  EXPECT_DOUBLE_EQ(d.origin.y(), g.yll + 500);
  EXPECT_DOUBLE_EQ(d.origin.z(), g.minElevation());
  EXPECT_NEAR(d.position(Index3(0, 0, 10)).z(), 0.0, 1e-9);  // the top level is the surface
  EXPECT_DOUBLE_EQ(g.minElevation(), -95.2);
  const LatticeGeometry s = p.map.geometryWithSpacing(Vec3(2000, 3000, 10));
  EXPECT_TRUE((s.shape == Index3(10, 7, 10)).all());  // 21 km / 2 km, 21 km / 3 km, 95.2 m / 10 m
  // Centred over the grid: equal margins on both sides.
  EXPECT_NEAR(s.origin.x() - g.xll, g.xmax() - s.position(s.shape - 1).x(), 1e-6);
  EXPECT_NEAR(s.origin.y() - g.yll, g.ymax() - s.position(s.shape - 1).y(), 1e-6);
  // The lattice holds the map's answer at every node.
  const Lattice lat = Lattice::fromMap(p.map, s);
  for (int k = 0; k < s.shape[2]; ++k)
    for (int j = 0; j < s.shape[1]; ++j)
      for (int i = 0; i < s.shape[0]; ++i)
        ASSERT_EQ(lat.feasible(Index3(i, j, k)), p.map.isFree(s.position(Index3(i, j, k))));
  EXPECT_TRUE(
      (s.nearest(s.position(Index3(3, 4, 5)) + Vec3(900, -1400, 4)) == Index3(3, 4, 5)).all());
  EXPECT_FALSE(s.contains(Index3(10, 0, 0)));
  EXPECT_FALSE(s.contains(Index3(0, -1, 0)));
}

// --- the ESRI ASCII reader: bounds before allocation, escaped content, degrees, depths ---------

/// The MapError message of readEsriAscii(path), "" when it reads.
std::string ascError(const std::string& path) {
  try {
    readEsriAscii(path);
  } catch (const MapError& e) {
    return e.what();
  }
  return "";
}

const char* kMetricCorner = "xllcorner 280000\nyllcorner 5300000\ncellsize 100\n";

// Issue 10 item 3: 50000 × 50000 overflowed an int ("expected -1794967296 values") and
// 8·ncols·nrows bytes were reserved before any value was read (100k × 100k: bad_alloc).
TEST(EsriAscii, HugeHeadersAreRefusedBeforeAllocating) {
  const TempDir dir("asc");
  for (const char* n : {"50000", "100000"}) {
    const std::string path =
        dir.file(std::string("huge_") + n + ".asc",
                 std::string("ncols ") + n + "\nnrows " + n + "\n" + kMetricCorner + "-1 -2 -3\n");
    const std::string m = ascError(path);
    EXPECT_NE(m.find("ncols × nrows = " + std::string(n) + " × " + n), std::string::npos) << m;
    EXPECT_NE(m.find("at most " + detail::str(BathymetryGrid::kMaxCells) + " cells"),
              std::string::npos)
        << m;
    EXPECT_EQ(m.find('-' + std::string("1794967296")), std::string::npos) << m;
  }
  // Within the cell bound but far more values promised than the file holds: refused from the
  // file's size, before the grid (800 MB here) is allocated.
  const std::string path = dir.file(
      "promises.asc", std::string("ncols 10000\nnrows 10000\n") + kMetricCorner + "-1 -2 -3\n");
  const std::string m = ascError(path);
  EXPECT_NE(m.find("expected 100000000 values (ncols × nrows), but only 10 bytes follow"),
            std::string::npos)
      << m;
}

// Issue 10 item 6: raw binary bytes of a file were echoed in the map error.
TEST(EsriAscii, BinaryContentIsEscapedInErrors) {
  const TempDir dir("asc");
  const std::string header = std::string("ncols 2\nnrows 1\n") + kMetricCorner;
  const std::string bad[] = {
      header + "-1 \x01\x02\xff\x1b[31m\n",                         // a value
      std::string("ncols 2\nnrows 1\nx\x7f\x80ll\x1b 3\n-1 -2\n"),  // a header key
      std::string("ncols \x01\x02\n"),                              // a header value
      header + "-1 " + std::string(300, '7') + "e\n",               // a long token
  };
  for (const std::string& content : bad) {
    const std::string m = ascError(dir.file("binary.asc", content));
    ASSERT_FALSE(m.empty());
    for (const char c : m)
      EXPECT_TRUE(static_cast<unsigned char>(c) >= 0x20 || c == '\n') << "raw byte in: " << m;
    EXPECT_LT(m.size(), 400u) << m;
  }
  EXPECT_NE(ascError(dir.file("v.asc", bad[0])).find("'\\x01\\x02\\xFF\\x1B[31m'"),
            std::string::npos);
}

// Issue 10 item 8: a grid in degrees was planned on as metres.
TEST(EsriAscii, DegreesWithoutAPrjAreRefusedSayingHowToStateTheCrs) {
  const TempDir dir("asc");
  const std::string degrees =
      "ncols 2\nnrows 1\nxllcorner -125.97\nyllcorner 48.62\ncellsize 0.0166667\n-1 -2\n";
  const std::string m = ascError(dir.file("deg.asc", degrees));
  EXPECT_NE(m.find("looks like geographic degrees"), std::string::npos) << m;
  EXPECT_NE(m.find(".prj"), std::string::npos) << m;
  EXPECT_NE(m.find("EPSG:4326"), std::string::npos) << m;
  // A metric CRS stated in a .prj: read as it is, its name reported.
  dir.file("local.prj", "PROJCS[\"tank survey, local metres\",LOCAL_DATUM[\"x\"]]");
  const BathymetryGrid g = readEsriAscii(dir.file("local.asc", degrees));
  EXPECT_EQ(g.crs, "tank survey, local metres");
  // A geographic .prj: the core reader cannot reproject and says which reader does.
  dir.file("geo.prj", "GEOGCS[\"GCS_WGS_1984\",DATUM[\"D_WGS_1984\"]]");
  EXPECT_NE(ascError(dir.file("geo.asc", degrees)).find("readBathymetry"), std::string::npos);
  // Metric headers need no .prj.
  EXPECT_EQ(readEsriAscii(
                dir.file("m.asc", "ncols 2\nnrows 1\n" + std::string(kMetricCorner) + "-1 -2\n"))
                .crs,
            "");
}

TEST(BathymetryMap, PositiveDepthsAreRecognisedAndTheOptionNamed) {
  const BathymetryMap map(flatGrid(4, 4, 40.1));
  try {
    map.defaultGeometry();
    FAIL() << "expected MapError";
  } catch (const MapError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("z = 40.1 m"), std::string::npos) << m;
    EXPECT_NE(m.find("depths positive down"), std::string::npos) << m;
    EXPECT_NE(m.find("depth_positive_down = true"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace iaco3d::test
