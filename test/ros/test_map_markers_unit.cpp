// The RViz markers of src/ros/map_markers.hpp without a ROS master: the seabed mesh is bounded,
// land and NODATA are told apart, positions are local and exaggerated, an OctoMap's voxels are
// coarsened beyond their bound and still cover every occupied voxel.
#include <gtest/gtest.h>

#include <cmath>

#include "../../src/ros/map_markers.hpp"

namespace {

using iaco3d::BathymetryGrid;
using iaco3d::Vec3;
using iaco3d::ros1::MarkerView;
using visualization_msgs::Marker;

bool sameColour(const std_msgs::ColorRGBA& a, const std_msgs::ColorRGBA& b) {
  return a.r == b.r && a.g == b.g && a.b == b.b && a.a == b.a;
}

/// A sloping seabed (-1000 m in the west to -100 m in the east), `land` columns of land in the
/// east, and a NODATA block in the south-west corner.
BathymetryGrid slope(int nx, int ny, int land = 0) {
  BathymetryGrid g;
  g.elevation.resize(nx, ny);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      g.elevation(i, j) = i >= nx - land ? 50.0 + i : -1000.0 + 900.0 * i / std::max(nx - 1, 1);
  g.elevation.block(0, 0, 3, 3).setConstant(std::nan(""));
  g.xll = 300000, g.yll = 5400000, g.cell = 100;
  return g;
}

MarkerView localView(double exaggeration) {
  MarkerView v;
  v.frames.map_origin = Vec3(300000, 5400000, 0);
  v.exaggeration = exaggeration;
  return v;
}

TEST(MapMarkers, TheStrideKeepsTheMeshWithinItsBoundAndNoCoarserThanNeeded) {
  using iaco3d::ros1::seabedStride;
  EXPECT_EQ(seabedStride(179, 106), 1);  // the bundled coast: 2 * 178 * 105 triangles
  for (const auto& [nx, ny] : {std::pair{2000, 1500}, {5000, 5000}, {317, 20000}, {1, 500}}) {
    const int s = seabedStride(nx, ny);
    const auto tris = [&](long long st) { return 2 * ((nx - 2 + st) / st) * ((ny - 2 + st) / st); };
    EXPECT_LE(tris(s), (long long)iaco3d::ros1::kMaxSeabedTriangles) << nx << " x " << ny;
    if (s > 1) EXPECT_GT(tris(s - 1), (long long)iaco3d::ros1::kMaxSeabedTriangles);
  }
}

TEST(MapMarkers, ALargeGridGivesABoundedMeshThatStillReachesTheGridsEdges) {
  const BathymetryGrid g = slope(2000, 1500);
  const Marker m = iaco3d::ros1::seabedMesh(g, localView(1));
  EXPECT_EQ(m.type, Marker::TRIANGLE_LIST);
  ASSERT_EQ(m.points.size() % 3, 0u);
  EXPECT_EQ(m.colors.size(), m.points.size());
  EXPECT_LE(m.points.size() / 3, iaco3d::ros1::kMaxSeabedTriangles);
  EXPECT_GE(m.points.size() / 3, iaco3d::ros1::kMaxSeabedTriangles / 2);  // not over-decimated
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for (const auto& p : m.points)
    xmin = std::min(xmin, p.x), xmax = std::max(xmax, p.x), ymin = std::min(ymin, p.y),
    ymax = std::max(ymax, p.y);
  // Local frame: the first and last cell centres, relative to the grid's lower-left corner.
  EXPECT_DOUBLE_EQ(xmin, 50);
  EXPECT_DOUBLE_EQ(ymin, 50);
  EXPECT_DOUBLE_EQ(xmax, 2000 * 100 - 50);
  EXPECT_DOUBLE_EQ(ymax, 1500 * 100 - 50);
}

TEST(MapMarkers, VerticesAreLocalExaggeratedAndLandAndNodataHaveTheirOwnColours) {
  const BathymetryGrid g = slope(40, 30, /*land*/ 5);
  const double e = 7;
  const Marker m = iaco3d::ros1::seabedMesh(g, localView(e));
  ASSERT_EQ(m.points.size(), std::size_t(2 * 39 * 29 * 3));  // no decimation: every quad
  int noData = 0, land = 0, water = 0;
  for (std::size_t n = 0; n < m.points.size(); ++n) {
    const auto& p = m.points[n];
    const int i = int(std::floor(p.x / g.cell)), j = int(std::floor(p.y / g.cell));
    ASSERT_TRUE(i >= 0 && i < 40 && j >= 0 && j < 30) << p.x << ", " << p.y;
    const double z = g.elevation(i, j);
    const auto& c = m.colors[n];
    if (sameColour(c, iaco3d::ros1::noDataColour())) {
      ++noData;
      EXPECT_EQ(p.z, 0.0);  // a NODATA quad is flat at the sea surface
    } else {
      ASSERT_TRUE(std::isfinite(z));
      EXPECT_DOUBLE_EQ(p.z, e * z);
      if (z > 0) {
        ++land;
        EXPECT_LT(c.b, 0.7f * c.r);  // land: green-brown
      } else {
        ++water;
        EXPECT_GT(c.b, 0.78f * c.r);  // water: light yellow (shallowest) to navy
      }
    }
  }
  EXPECT_GT(noData, 0);
  EXPECT_GT(land, 0);
  EXPECT_GT(water, 0);
  // The depth colour map runs light to dark.
  const auto lum = [](const std_msgs::ColorRGBA& c) { return c.r + c.g + c.b; };
  EXPECT_GT(lum(iaco3d::ros1::depthColour(0)), lum(iaco3d::ros1::depthColour(0.5)));
  EXPECT_GT(lum(iaco3d::ros1::depthColour(0.5)), lum(iaco3d::ros1::depthColour(1)));
}

TEST(MapMarkers, TheLegendNamesLandAndNodataOnlyWhenTheGridHasThem) {
  using iaco3d::ros1::seabedLegend;
  BathymetryGrid sea = slope(20, 20);
  sea.elevation.block(0, 0, 3, 3).setConstant(-500);  // no NODATA block, no land: the open slope
  const std::string open = seabedLegend(sea, 4);
  EXPECT_NE(open.find("seabed depth 100 m (light yellow) .. 1000 m (dark blue)"), std::string::npos)
      << open;
  EXPECT_EQ(open.find("land"), std::string::npos) << open;
  EXPECT_EQ(open.find("NODATA"), std::string::npos) << open;
  EXPECT_NE(open.find("exaggeration x4"), std::string::npos) << open;
  const std::string coast = seabedLegend(slope(20, 20, /*land*/ 3), 5);  // land and NODATA
  EXPECT_NE(coast.find("land green-brown"), std::string::npos) << coast;
  EXPECT_NE(coast.find("NODATA"), std::string::npos) << coast;
  BathymetryGrid dry = slope(20, 20, /*land*/ 20);
  dry.elevation.block(0, 0, 3, 3).setConstant(10);  // all land: no depth range to name
  const std::string land = seabedLegend(dry, 1);
  EXPECT_EQ(land.find("seabed depth"), std::string::npos) << land;
  EXPECT_EQ(land.find("NODATA"), std::string::npos) << land;
}

TEST(MapMarkers, TheLatticeBoxAndThePathAreLocalAndExaggeratedLikeTheMesh) {
  iaco3d::LatticeGeometry lg;
  lg.origin = Vec3(300050, 5400050, -950);
  lg.spacing = Vec3(100, 100, 100);
  lg.shape = iaco3d::Index3(40, 30, 10);
  const double e = 3;
  const MarkerView v = localView(e);
  const Marker box = iaco3d::ros1::latticeBox(lg, v);
  ASSERT_EQ(box.points.size(), 24u);
  for (const auto& p : box.points) {
    EXPECT_TRUE(p.x == 0 || p.x == 4000) << p.x;
    EXPECT_TRUE(p.y == 0 || p.y == 3000) << p.y;
    EXPECT_TRUE(p.z == e * -1000 || p.z == e * 0) << p.z;
  }
  nav_msgs::Path path;  // ~plan: already in the output frame
  for (const Vec3& q : {Vec3(100, 200, -300), Vec3(900, 800, -200)}) {
    geometry_msgs::PoseStamped ps;
    ps.pose.position.x = q.x(), ps.pose.position.y = q.y(), ps.pose.position.z = q.z();
    path.poses.push_back(ps);
  }
  const std::vector<Vec3> raw{Vec3(300100, 5400200, -300), Vec3(300900, 5400800, -200)};
  const auto arr = iaco3d::ros1::pathMarkers(&path, raw, {}, Vec3::Ones(), lg, v);
  ASSERT_FALSE(arr.markers.empty());
  EXPECT_EQ(arr.markers.front().action, Marker::DELETEALL);  // the previous plan goes
  std::map<std::string, Marker> byNs;
  for (const auto& m : arr.markers) byNs[m.ns] = m;
  ASSERT_TRUE(byNs.count("path") && byNs.count("raw_path") && byNs.count("start") &&
              byNs.count("goal"));
  EXPECT_FALSE(byNs.count("obstacles"));
  for (const char* ns : {"path", "raw_path"}) {
    const Marker& m = byNs[ns];
    EXPECT_EQ(m.type, Marker::LINE_STRIP);
    ASSERT_EQ(m.points.size(), 2u);
    EXPECT_DOUBLE_EQ(m.points[0].x, 100);
    EXPECT_DOUBLE_EQ(m.points[0].z, e * -300);
    EXPECT_DOUBLE_EQ(m.points[1].y, 800);
  }
  EXPECT_DOUBLE_EQ(byNs["start"].pose.position.z, e * -300);
  EXPECT_DOUBLE_EQ(byNs["goal"].pose.position.x, 900);
}

#ifdef IACO3D_HAVE_OCTOMAP
/// A tree of n x n x 2 occupied voxels (a slab) and some free space above it.
std::shared_ptr<octomap::OcTree> slab(int n, double res) {
  auto t = std::make_shared<octomap::OcTree>(res);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      for (int k = 0; k < 2; ++k)
        t->updateNode(octomap::point3d(float((i + 0.5) * res), float((j + 0.5) * res),
                                       float((k + 0.5) * res)),
                      true);
      t->updateNode(
          octomap::point3d(float((i + 0.5) * res), float((j + 0.5) * res), float(4.5 * res)),
          false);
    }
  t->updateInnerOccupancy();
  return t;
}

TEST(MapMarkers, OctomapVoxelsAreACubeListCoarsenedBeyondTheBoundAndCoverEveryOccupiedVoxel) {
  const double res = 0.5;
  const iaco3d::OctomapMap map(slab(60, res));  // 7200 occupied voxels
  MarkerView v;
  int level = -1;
  const Marker fine = iaco3d::ros1::occupiedVoxels(map, v, 10000, &level);
  EXPECT_EQ(fine.type, Marker::CUBE_LIST);
  EXPECT_EQ(level, 0);
  EXPECT_EQ(fine.points.size(), 7200u);
  for (const auto& p : fine.points) {
    const octomap::OcTreeNode* node = map.tree().search(p.x, p.y, p.z);
    ASSERT_TRUE(node && map.tree().isNodeOccupied(node)) << p.x << ", " << p.y << ", " << p.z;
  }
  const Marker coarse = iaco3d::ros1::occupiedVoxels(map, v, 1000, &level);
  EXPECT_GE(level, 1);
  EXPECT_LE(coarse.points.size(), 1000u);
  const double side = res * (1 << level);
  EXPECT_DOUBLE_EQ(coarse.scale.x, side);
  for (const auto& p : fine.points) {  // every occupied voxel lies in one of the coarse cubes
    bool covered = false;
    for (const auto& c : coarse.points)
      covered = covered || (std::abs(p.x - c.x) < side / 2 && std::abs(p.y - c.y) < side / 2 &&
                            std::abs(p.z - c.z) < side / 2);
    ASSERT_TRUE(covered) << p.x << ", " << p.y << ", " << p.z;
  }
}
#endif

}  // namespace
