// The RViz markers of src/ros/map_markers.hpp without a ROS master: the seabed mesh is bounded,
// land and NODATA are told apart, positions are local and exaggerated, an OctoMap's voxels are
// coarsened beyond their bound and still cover every occupied voxel; the current field's arrows
// are bounded and coloured by speed, and the ground speed along a path is Zermelo's.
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

/// A field over x, y 0 .. 10 km (11 × 11 samples), one depth, steady: an eastward current growing
/// from 0 in the west to 1 m/s in the east, and no information (fill values) where y > 8 km.
iaco3d::GridCurrents eastwardRamp() {
  using iaco3d::GridAxis;
  GridAxis x, y, z{{0}}, t{{0}};
  for (int i = 0; i <= 10; ++i) x.values.push_back(1000.0 * i), y.values.push_back(1000.0 * i);
  std::vector<float> u, v;
  for (double yy : y.values)
    for (double xx : x.values) {
      u.push_back(yy > 8000 ? NAN : float(xx / 10000));
      v.push_back(0);
    }
  return iaco3d::GridCurrents(x, y, z, t, u, v, {});
}

TEST(CurrentMarkers, ArrowsAreBoundedAndColouredBySpeedAndOnlyWhereTheFieldKnows) {
  const iaco3d::GridCurrents field = eastwardRamp();
  iaco3d::LatticeGeometry g;
  g.origin = Vec3(0, 0, -100);
  g.spacing = Vec3(50, 50, 10);
  g.shape = iaco3d::Index3(201, 201, 11);  // 444,411 nodes
  MarkerView v = localView(1);
  v.frames.map_origin = Vec3::Zero();
  std::size_t arrows = 0;
  const auto arr = iaco3d::ros1::currentMarkers(&field, 0, g, v, 4000, &arrows);
  ASSERT_GE(arr.markers.size(), 3u);
  EXPECT_EQ(arr.markers[0].action, Marker::DELETEALL);
  const Marker& m = arr.markers[1];
  EXPECT_EQ(m.ns, "currents");
  EXPECT_EQ(m.type, Marker::LINE_LIST);
  EXPECT_EQ(m.points.size(), 6 * arrows);
  EXPECT_EQ(m.colors.size(), m.points.size());
  EXPECT_LE(arrows, 4000u);
  EXPECT_GE(arrows, 1000u);  // the bound is used, not a handful of arrows
  const int s = iaco3d::ros1::currentStride(g.shape, 4000);
  EXPECT_GT(s, 1);
  double lo = 1e9, hi = -1e9;
  for (std::size_t a = 0; a < arrows; ++a) {
    const auto& p = m.points[6 * a];
    EXPECT_LE(p.y, 8000 + 1e-6) << "an arrow where the field has no information";
    const double len = std::hypot(m.points[6 * a + 1].x - p.x, m.points[6 * a + 1].y - p.y);
    EXPECT_NEAR(len, 0.9 * s * 50 * (p.x / 10000), 1e-4);  // the longest: 0.9 of the spacing
    lo = std::min(lo, double(m.colors[6 * a].b)), hi = std::max(hi, double(m.colors[6 * a].b));
  }
  EXPECT_GT(hi - lo, 0.5) << "slow (blue) and fast (red) arrows differ";
  EXPECT_NE(arr.markers[2].text.find("every " + std::to_string(s) + " nodes"), std::string::npos);
  // a small lattice gets an arrow on every node with a current (x = 0 has none)
  g.shape = iaco3d::Index3(11, 9, 2);
  g.spacing = Vec3(1000, 1000, 10);
  iaco3d::ros1::currentMarkers(&field, 0, g, v, 4000, &arrows);
  EXPECT_EQ(arrows, std::size_t(10 * 9 * 2));
  // no field: only the DELETEALL
  const auto none = iaco3d::ros1::currentMarkers(nullptr, 0, g, v);
  ASSERT_EQ(none.markers.size(), 1u);
  EXPECT_EQ(none.markers[0].action, Marker::DELETEALL);
}

TEST(CurrentMarkers, GroundSpeedAlongAPathIsZermelosAndBounded) {
  using iaco3d::GridAxis;
  // a uniform 0.5 m/s eastward current as a grid
  GridAxis x{{-1e5, 1e5}}, y{{-1e5, 1e5}}, z{{0}}, t{{0}};
  const iaco3d::GridCurrents field(x, y, z, t, std::vector<float>(4, 0.5f),
                                   std::vector<float>(4, 0.f), {});
  iaco3d::VehicleOptions vehicle;  // 1.5 m/s
  const iaco3d::TravelCost<iaco3d::GridCurrents> cost(field, vehicle);
  const std::vector<Vec3> path{Vec3(0, 0, -10), Vec3(3000, 0, -10), Vec3(3000, 4000, -10),
                               Vec3(0, 4000, -10)};
  const iaco3d::PathTravel travel = iaco3d::travelAlong(cost, path, vehicle.depart_s);
  ASSERT_TRUE(travel.feasible);
  const auto samples = iaco3d::ros1::groundSpeedAlong(field, vehicle, path, travel, 100);
  ASSERT_GE(samples.size(), 100u);
  EXPECT_LE(samples.size(), 100u + path.size());
  const double across = std::sqrt(1.5 * 1.5 - 0.5 * 0.5);
  for (const auto& s : samples) {
    const double want = s.position.y() == 0      ? 2.0            // with the current
                        : s.position.y() == 4000 ? 1.0            // against it
                                                 : across;        // across: crabbing
    if (s.position.y() == 0 && s.position.x() == 3000) continue;  // the corner: either
    if (s.position.y() == 4000 && s.position.x() == 3000) continue;
    EXPECT_NEAR(s.speed_mps, want, 1e-9) << iaco3d::detail::str(s.position);
  }
  EXPECT_TRUE(iaco3d::ros1::groundSpeedAlong(field, vehicle, {path[0]}, travel).empty());
}

}  // namespace
