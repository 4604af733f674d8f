// rostest client for the planner's RViz markers (map_markers.test: a bathymetry grid with land and
// NODATA; map_markers_octomap.test: an OctoMap tree). ~map_markers arrives latched, with the
// expected marker types, a bounded count and every position in the local output frame (the grid
// shifted by the grid_frame -> frame_id transform when the node publishes one, z times
// ~marker_exaggeration); after a plan, ~markers holds the path and its ends, exaggerated alike.
#include <geometry_msgs/PoseStamped.h>
#include <gtest/gtest.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "../../src/map_sources.hpp"
#include "../../src/ros/map_markers.hpp"
#include "../../src/ros/parameters.hpp"

namespace {

using iaco3d::Vec3;
using visualization_msgs::Marker;
using visualization_msgs::MarkerArray;
const std::string kNs = "/iaco3d_planner";

bool waitFor(const std::function<bool()>& pred, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end && ros::ok()) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return pred();
}

/// The first message on `topic` and whether its publisher latches it.
struct Received {
  MarkerArray msg;
  bool latched = false;
};
std::optional<Received> receive(const std::string& topic, double seconds) {
  std::mutex m;
  std::optional<Received> got;
  ros::NodeHandle nh;
  // The full event carries the connection header, which says whether the topic is latched.
  const boost::function<void(const ros::MessageEvent<MarkerArray const>&)> cb =
      [&](const ros::MessageEvent<MarkerArray const>& ev) {
        std::lock_guard<std::mutex> lk(m);
        if (got) return;
        const auto& h = ev.getConnectionHeader();
        const auto it = h.find("latching");
        got = Received{*ev.getMessage(), it != h.end() && it->second == "1"};
      };
  ros::SubscribeOptions ops;
  ops.initByFullCallbackType<const ros::MessageEvent<MarkerArray const>&>(topic, 1, cb);
  ros::Subscriber sub = nh.subscribe(ops);
  waitFor(
      [&] {
        std::lock_guard<std::mutex> lk(m);
        return got.has_value();
      },
      seconds);
  std::lock_guard<std::mutex> lk(m);
  return got;
}

/// grid_frame -> frame_id as the node publishes it (a pure translation), or zero when it does not
/// publish one: then the two frames coincide. ~grid_frame "auto" is "octomap" for a tree, "utm"
/// for a grid (the frame named for what the map's coordinates are).
Vec3 gridToOutput(const iaco3d::ros1::Config& cfg, const std::string& source) {
  const std::string grid = cfg.node.grid_frame != "auto" ? cfg.node.grid_frame
                           : source == "octomap"         ? "octomap"
                                                         : "utm";
  tf2_ros::Buffer buf;
  tf2_ros::TransformListener listener(buf);
  try {
    const auto t = buf.lookupTransform(cfg.node.frame_id, grid, ros::Time(0), ros::Duration(2));
    return Vec3(t.transform.translation.x, t.transform.translation.y, t.transform.translation.z);
  } catch (const std::exception&) {
    return Vec3::Zero();
  }
}

/// The planner's map and lattice, loaded from its own parameters as the node does.
struct Fixture {
  iaco3d::ros1::Config cfg;
  std::shared_ptr<iaco3d::LoadedMap> map;
  Vec3 shift;
  MarkerArray markers;
  std::map<std::string, Marker> byNs;

  static Fixture make() {
    Fixture f{};
    EXPECT_TRUE(ros::service::waitForService(kNs + "/make_plan", ros::Duration(30)));
    f.cfg = iaco3d::ros1::readParameters(ros::NodeHandle(kNs));
    iaco3d::MapSourceOptions o;
    o.file = f.cfg.map_file;
    o.clearance = f.cfg.map.clearance;
    o.min_depth = f.cfg.map.min_depth;
    o.levels = f.cfg.node.levels;
#ifdef IACO3D_HAVE_OCTOMAP
    o.unknown = f.cfg.octomap.unknown;
#endif
    f.map = std::make_shared<iaco3d::LoadedMap>(iaco3d::loadMap(o));
    f.shift = gridToOutput(f.cfg, f.map->source);
    const auto got = receive(kNs + "/map_markers", 20);
    EXPECT_TRUE(got) << "no message on " << kNs << "/map_markers";
    if (got) {
      EXPECT_TRUE(got->latched) << "~map_markers must be latched (RViz may start after the node)";
      f.markers = got->msg;
      for (const Marker& m : f.markers.markers) f.byNs[m.ns] = m;
    }
    return f;
  }
  /// A grid position as the markers should show it.
  Vec3 shown(const Vec3& grid) const {
    const Vec3 local = grid + shift;
    return Vec3(local.x(), local.y(), cfg.node.marker_exaggeration * local.z());
  }
};

/// Every marker is in frame_id, and the lattice box is the lattice's, local and exaggerated.
void expectLocalFrameAndBox(const Fixture& f) {
  for (const Marker& m : f.markers.markers) EXPECT_EQ(m.header.frame_id, f.cfg.node.frame_id);
  ASSERT_TRUE(f.byNs.count("bounds"));
  const Marker& box = f.byNs.at("bounds");
  EXPECT_EQ(box.type, Marker::LINE_LIST);
  ASSERT_EQ(box.points.size(), 24u);
  const iaco3d::LatticeGeometry& g = f.map->lattice.geometry();
  const Vec3 lo = f.shown(g.origin - g.spacing / 2),
             hi = f.shown(g.position(g.shape - 1) + g.spacing / 2);
  for (const auto& p : box.points)
    for (int a = 0; a < 3; ++a) {
      const double v = a == 0 ? p.x : a == 1 ? p.y : p.z;
      EXPECT_TRUE(std::abs(v - lo[a]) < 1e-6 * (1 + std::abs(lo[a])) ||
                  std::abs(v - hi[a]) < 1e-6 * (1 + std::abs(hi[a])))
          << "box corner coordinate " << v << " on axis " << a << " is neither " << lo[a] << " nor "
          << hi[a];
    }
  EXPECT_TRUE(f.byNs.count("legend"));
}

TEST(MapMarkers, TheSeabedArrivesLatchedAsABoundedDepthColouredMeshInTheLocalFrame) {
  const Fixture f = Fixture::make();
  ASSERT_EQ(f.map->source, "bathymetry");
  ASSERT_NE(f.cfg.node.marker_exaggeration, 1.0) << "map_markers.test sets an exaggeration";
  ASSERT_FALSE(f.markers.markers.empty());
  EXPECT_EQ(f.markers.markers.front().action, Marker::DELETEALL);  // a new map replaces the old
  expectLocalFrameAndBox(f);
  ASSERT_TRUE(f.byNs.count("seabed"));
  EXPECT_FALSE(f.byNs.count("infeasible"));
  const Marker& mesh = f.byNs.at("seabed");
  EXPECT_EQ(mesh.type, Marker::TRIANGLE_LIST);
  ASSERT_EQ(mesh.points.size() % 3, 0u);
  ASSERT_EQ(mesh.colors.size(), mesh.points.size());
  EXPECT_LE(mesh.points.size() / 3, iaco3d::ros1::kMaxSeabedTriangles);
  const auto& grid = std::get<iaco3d::BathymetryMap>(f.map->map).grid();
  // Each vertex sits on a cell centre, local, with the cell's elevation exaggerated (NODATA: 0).
  std::size_t land = 0, noData = 0;
  for (const auto& p : mesh.points) {
    const Vec3 g = Vec3(p.x, p.y, 0) - f.shift;
    const double fi = (g.x() - grid.xll) / grid.cell - 0.5,
                 fj = (g.y() - grid.yll) / grid.cell - 0.5;
    const int i = int(std::lround(fi)), j = int(std::lround(fj));
    ASSERT_NEAR(fi, i, 1e-6);
    ASSERT_NEAR(fj, j, 1e-6);
    ASSERT_TRUE(i >= 0 && i < grid.ncols() && j >= 0 && j < grid.nrows());
    const double z = grid.elevation(i, j);
    if (p.z == 0 && !(z == 0)) {
      ++noData;
      continue;
    }
    EXPECT_NEAR(p.z, f.shown(Vec3(0, 0, z)).z(), 1e-6 * (1 + std::abs(p.z)));
    land += z > 0;
  }
  EXPECT_GT(land, 0u) << "map_markers.test uses the coast grid: it has land";
  EXPECT_GT(noData, 0u) << "map_markers.test uses the coast grid: it has NODATA";
}

TEST(MapMarkers, APlanPutsThePathAndItsEndsOnTheSameExaggeratedPicture) {
  const Fixture f = Fixture::make();
  ros::NodeHandle nh;
  const auto pose = [&](const Vec3& local) {
    geometry_msgs::PoseStamped p;
    p.header.frame_id = f.cfg.node.frame_id;
    p.pose.position.x = local.x(), p.pose.position.y = local.y(), p.pose.position.z = local.z();
    p.pose.orientation.w = 1;
    return p;
  };
  std::mutex m;
  std::optional<nav_msgs::Path> plan;
  ros::Subscriber sub =
      nh.subscribe<nav_msgs::Path>(kNs + "/plan", 5, [&](const nav_msgs::Path::ConstPtr& p) {
        std::lock_guard<std::mutex> lk(m);
        if (p->poses.size() >= 2) plan = *p;
      });
  ros::Publisher start = nh.advertise<geometry_msgs::PoseStamped>(kNs + "/start", 1, true);
  ros::Publisher goal = nh.advertise<geometry_msgs::PoseStamped>(kNs + "/goal", 1, true);
  ASSERT_TRUE(waitFor([&] { return start.getNumSubscribers() && goal.getNumSubscribers(); }, 10));
  // README's request round Cape Flattery (map_markers.test: the coast, clearance 20, 31 levels).
  start.publish(pose(Vec3(424200, 5346300, -100) + f.shift));
  ros::Duration(0.3).sleep();
  goal.publish(pose(Vec3(363200, 5333300, -50) + f.shift));
  ASSERT_TRUE(waitFor(
      [&] {
        std::lock_guard<std::mutex> lk(m);
        return plan.has_value();
      },
      60))
      << "no path on ~plan";
  // ~markers is latched: a new subscriber gets the markers of that plan.
  std::optional<Received> got;
  ASSERT_TRUE(waitFor(
      [&] {
        got = receive(kNs + "/markers", 2);
        return got && std::any_of(got->msg.markers.begin(), got->msg.markers.end(),
                                  [](const Marker& x) { return x.ns == "path"; });
      },
      20));
  EXPECT_TRUE(got->latched);
  std::map<std::string, Marker> byNs;
  for (const Marker& x : got->msg.markers) byNs[x.ns] = x;
  ASSERT_TRUE(byNs.count("start") && byNs.count("goal"));
  const double e = f.cfg.node.marker_exaggeration;
  std::lock_guard<std::mutex> lk(m);
  const Marker& path = byNs["path"];
  ASSERT_EQ(path.points.size(), plan->poses.size());
  for (std::size_t n = 0; n < path.points.size(); ++n) {
    EXPECT_DOUBLE_EQ(path.points[n].x, plan->poses[n].pose.position.x);
    EXPECT_DOUBLE_EQ(path.points[n].z, e * plan->poses[n].pose.position.z);
  }
  EXPECT_DOUBLE_EQ(byNs["goal"].pose.position.z, e * plan->poses.back().pose.position.z);
}

#ifdef IACO3D_HAVE_OCTOMAP
TEST(MapMarkersOctomap, TheOccupiedVoxelsArriveLatchedAsABoundedCubeListInTheLocalFrame) {
  const Fixture f = Fixture::make();
  ASSERT_EQ(f.map->source, "octomap");
  expectLocalFrameAndBox(f);
  EXPECT_FALSE(f.byNs.count("seabed"));
  ASSERT_TRUE(f.byNs.count("voxels"));
  const Marker& v = f.byNs.at("voxels");
  EXPECT_EQ(v.type, Marker::CUBE_LIST);
  EXPECT_LE(v.points.size(), iaco3d::ros1::kMaxVoxelCubes);
  ASSERT_FALSE(v.points.empty());
  const auto& map = std::get<iaco3d::OctomapMap>(f.map->map);
  const double e = f.cfg.node.marker_exaggeration;
  // The test tree is small: one cube per occupied voxel, each on an occupied voxel of the tree.
  EXPECT_DOUBLE_EQ(v.scale.x, map.resolution());
  for (const auto& p : v.points) {
    const Vec3 g = Vec3(p.x, p.y, p.z / e) - f.shift;
    const octomap::OcTreeNode* node = map.tree().search(g.x(), g.y(), g.z());
    ASSERT_TRUE(node && map.tree().isNodeOccupied(node)) << g.transpose();
  }
}
#endif

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "iaco3d_map_markers_tests");
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int rc = RUN_ALL_TESTS();
  spinner.stop();
  return rc;
}
