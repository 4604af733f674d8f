// rostest client for the iaco3d planner, run against planner_node (planner_node.test: the refined
// path under a pitch limit) and the nodelet in a manager (planner_nodelet.test: the raw lattice
// path); bad_parameter.test runs the Parameters.* cases, planner_octomap.test the Octomap.* ones.
//
// Private parameters of this test node:
//   ~planner          namespace of the planner under test (default /iaco3d_planner)
//   ~goal_topic       where the goal is published (default <planner>/goal; a launch may remap it)
#include <diagnostic_msgs/DiagnosticStatus.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <gtest/gtest.h>
#include <nav_msgs/GetPlan.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <functional>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "../../src/map_io.hpp"
#include "../../src/ros/parameters.hpp"
#include "iaco3d/LoadMap.h"
#include "iaco3d/maps/obstacle_map.hpp"
#include "iaco3d/refine/geometry.hpp"
#ifdef IACO3D_HAVE_OCTOMAP
#include "../route_fixtures.hpp"
#include "iaco3d/maps/octomap.hpp"
#endif

#include <signal.h>

namespace {

int run(const std::string& cmd, std::string& output);

using iaco3d::Index3;
using iaco3d::Vec3;

Vec3 vec(const geometry_msgs::Point& p) { return Vec3(p.x, p.y, p.z); }

geometry_msgs::PoseStamped pose(const Vec3& p, const std::string& frame = "map") {
  geometry_msgs::PoseStamped s;
  s.header.frame_id = frame;
  s.header.stamp = ros::Time(0);
  s.pose.position.x = p.x(), s.pose.position.y = p.y(), s.pose.position.z = p.z();
  s.pose.orientation.w = 1;
  return s;
}

geometry_msgs::PoseStamped withOrientation(geometry_msgs::PoseStamped p, double x, double y,
                                           double z, double w) {
  p.pose.orientation.x = x, p.pose.orientation.y = y, p.pose.orientation.z = z;
  p.pose.orientation.w = w;
  return p;
}

std::string value(const diagnostic_msgs::DiagnosticStatus& st, const std::string& key) {
  for (const auto& kv : st.values)
    if (kv.key == key) return kv.value;
  return "<missing " + key + ">";
}

/// Polls pred every 10 ms until it holds or `seconds` pass.
bool waitFor(const std::function<bool()>& pred, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end && ros::ok()) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return pred();
}

/// The planner's topics, and the same map and lattice the planner built (from its parameters).
class Planner : public ::testing::Test {
 protected:
  void SetUp() override {
    ros::NodeHandle pnh("~");
    pnh.param<std::string>("planner", ns_, "/iaco3d_planner");
    ros::NodeHandle planner(ns_);
    // The planner has read its parameters once it advertises make_plan.
    ASSERT_TRUE(ros::service::waitForService(ns_ + "/make_plan", ros::Duration(20)))
        << "the planner under test never advertised " << ns_ << "/make_plan";
    cfg_ = iaco3d::ros1::readParameters(planner);
    map_ = std::make_shared<iaco3d::BathymetryMap>(iaco3d::readBathymetry(cfg_.map_file), cfg_.map);
    // frame map's origin in utm: ~map_origin, by default the grid's xllcorner, yllcorner, z 0.
    origin_ = cfg_.node.map_origin.empty()
                  ? Vec3(map_->grid().xll, map_->grid().yll, 0)
                  : Vec3(cfg_.node.map_origin[0], cfg_.node.map_origin[1], cfg_.node.map_origin[2]);
    lattice_ = iaco3d::Lattice::fromMap(*map_, map_->defaultGeometry(cfg_.node.levels));
    startPub_ = nh_.advertise<geometry_msgs::PoseStamped>(ns_ + "/start", 1, true);
    odomPub_ = nh_.advertise<nav_msgs::Odometry>(ns_ + "/odom", 1, true);
    goalPub_ = nh_.advertise<geometry_msgs::PoseStamped>(goalTopic(planner), 1);
    cloudPub_ = nh_.advertise<sensor_msgs::PointCloud2>(ns_ + "/cloud_in", 1, true);
    pathSub_ =
        nh_.subscribe<nav_msgs::Path>(ns_ + "/plan", 10, [this](const nav_msgs::Path::ConstPtr& m) {
          std::lock_guard<std::mutex> lk(mutex_);
          paths_.push_back(*m);
        });
    statusSub_ = nh_.subscribe<diagnostic_msgs::DiagnosticStatus>(
        ns_ + "/status", 10, [this](const diagnostic_msgs::DiagnosticStatus::ConstPtr& m) {
          std::lock_guard<std::mutex> lk(mutex_);
          statuses_.push_back(*m);
        });
    ASSERT_TRUE(waitFor(
        [this] {
          return (cfg_.node.start_from_odom ? odomPub_ : startPub_).getNumSubscribers() > 0 &&
                 goalPub_.getNumSubscribers() > 0 && cloudPub_.getNumSubscribers() > 0;
        },
        10))
        << "the planner does not subscribe to start, goal and cloud_in under " << ns_;
    start_ = lattice_.position(Index3(0, 10, 5));
    goal_ = lattice_.position(Index3(20, 4, 6));
    ASSERT_TRUE(lattice_.feasible(Index3(0, 10, 5)) && lattice_.feasible(Index3(20, 4, 6)));
  }

  /// A pose at the grid position `g` (utm) given in the local frame map (or in `frame`).
  geometry_msgs::PoseStamped mapPose(const Vec3& g, const std::string& frame = "map") const {
    return pose(g - origin_, frame);
  }
  /// One tf2 buffer and listener for the whole test process: destroying a listener while the
  /// spinner may still run its callback crashed the test process (exit -11) now and then.
  static tf2_ros::Buffer& tfBuffer() {
    static tf2_ros::Buffer buffer;
    static tf2_ros::TransformListener listener(buffer);
    return buffer;
  }
  /// True when tf2 can transform `frame` into utm within 1 s.
  static bool tf2Knows(const std::string& frame) {
    return tfBuffer().canTransform("utm", frame, ros::Time(0), ros::Duration(1));
  }
  /// The grid position (utm) of a position the planner gave in frame map.
  Vec3 gridOf(const geometry_msgs::Point& p) const { return vec(p) + origin_; }

  /// The goal topic: ~goal, or where the launch file remapped it (~goal_topic of this test).
  std::string goalTopic(const ros::NodeHandle&) const {
    std::string t;
    ros::NodeHandle("~").param<std::string>("goal_topic", t, ns_ + "/goal");
    return t;
  }

  std::size_t statusCount() {
    std::lock_guard<std::mutex> lk(mutex_);
    return statuses_.size();
  }
  /// A goal number no other request of this process used: set it as the goal's header.seq, and
  /// waitMakePlan waits for the status of exactly that request (~status echoes it as goal_seq),
  /// not a late status of an earlier test's request.
  static std::uint32_t nextGoalSeq() {
    static std::uint32_t seq = 1000;
    return ++seq;
  }
  std::optional<diagnostic_msgs::DiagnosticStatus> waitMakePlan(std::size_t from,
                                                                std::uint32_t goalSeq) {
    const std::string key = std::to_string(goalSeq);
    return waitStatus(from, [&key](const auto& s) {
      return value(s, "request") == "make_plan" && value(s, "goal_seq") == key;
    });
  }
  /// Waits for a status message, arrived after index `from`, that satisfies pred.
  std::optional<diagnostic_msgs::DiagnosticStatus> waitStatus(
      std::size_t from, const std::function<bool(const diagnostic_msgs::DiagnosticStatus&)>& pred,
      double seconds = 10) {
    std::optional<diagnostic_msgs::DiagnosticStatus> found;
    waitFor(
        [&] {
          std::lock_guard<std::mutex> lk(mutex_);
          for (std::size_t n = from; n < statuses_.size(); ++n)
            if (pred(statuses_[n])) {
              found = statuses_[n];
              return true;
            }
          return false;
        },
        seconds);
    return found;
  }
  nav_msgs::Path lastPath() {
    std::lock_guard<std::mutex> lk(mutex_);
    return paths_.empty() ? nav_msgs::Path() : paths_.back();
  }
  bool endsAt(const nav_msgs::Path& p, const Vec3& s, const Vec3& g) const {
    return !p.poses.empty() && (gridOf(p.poses.front().pose.position) - s).norm() < 1e-6 &&
           (gridOf(p.poses.back().pose.position) - g).norm() < 1e-6;
  }
  /// Publishes start and goal and waits until ~plan holds a path between them.
  nav_msgs::Path planByTopics(const Vec3& s, const Vec3& g, const std::string& goalFrame = "map",
                              const Vec3& goalInFrame = Vec3::Constant(NAN)) {
    const std::size_t n0 = pathCount();
    publishStart(s);
    nav_msgs::Path out;
    // The goal is sent again every 2 s: it may overtake the start (another topic) or a transform.
    for (int attempt = 0; attempt < 7 && out.poses.empty(); ++attempt) {
      goalPub_.publish(goalFrame == "map" ? mapPose(g) : pose(goalInFrame, goalFrame));
      waitFor(
          [&] {
            std::lock_guard<std::mutex> lk(mutex_);
            for (std::size_t n = n0; n < paths_.size(); ++n)
              if (endsAt(paths_[n], s, g)) {
                out = paths_[n];
                return true;
              }
            return false;
          },
          2);
    }
    return out;
  }
  /// The start: on ~start, or as odometry on ~odom when the planner has ~start_from_odom.
  void publishStart(const Vec3& s) {
    if (!cfg_.node.start_from_odom) {
      startPub_.publish(mapPose(s));
      return;
    }
    nav_msgs::Odometry o;
    o.header = mapPose(s).header;
    o.child_frame_id = "auv";
    o.pose.pose = mapPose(s).pose;
    odomPub_.publish(o);
  }
  std::size_t pathCount() {
    std::lock_guard<std::mutex> lk(mutex_);
    return paths_.size();
  }
  /// Publishes obstacle points given in utm, as FLOAT32 in the local frame map.
  void publishCloud(const std::vector<Vec3>& utm) {
    std::vector<Vec3> pts;
    for (const Vec3& p : utm) pts.push_back(p - origin_);
    sensor_msgs::PointCloud2 c;
    c.header.frame_id = "map";
    c.header.stamp = ros::Time::now();
    sensor_msgs::PointCloud2Modifier mod(c);
    mod.setPointCloud2FieldsByString(1, "xyz");
    mod.resize(pts.size());
    sensor_msgs::PointCloud2Iterator<float> x(c, "x"), y(c, "y"), z(c, "z");
    for (const Vec3& p : pts)
      *x = float(p.x()), *y = float(p.y()), *z = float(p.z()), ++x, ++y, ++z;
    cloudPub_.publish(c);
  }
  /// The path is collision-free against `map` (nodes and the segments between them), is in
  /// frame map, stamped, each pose's x axis points along the segment ahead, and the last pose has
  /// the goal's orientation `goal` (the tests' goals have w = 1).
  template <class Map>
  void expectValidPath(const nav_msgs::Path& p, const Map& map,
                       const Eigen::Quaterniond& goal = Eigen::Quaterniond::Identity()) {
    ASSERT_GE(p.poses.size(), 2u);
    EXPECT_EQ(p.header.frame_id, "map");
    EXPECT_FALSE(p.header.stamp.isZero());
    for (std::size_t n = 0; n < p.poses.size(); ++n) {
      const Vec3 a = gridOf(p.poses[n].pose.position);
      EXPECT_TRUE(map.isFree(a)) << "pose " << n << ": " << map.whyNotFree(a);
      const auto& o = p.poses[n].pose.orientation;
      const Eigen::Quaterniond q(o.w, o.x, o.y, o.z);
      EXPECT_NEAR(q.norm(), 1.0, 1e-9);
      if (n + 1 == p.poses.size()) {
        EXPECT_GT(std::abs(q.dot(goal)), 1 - 1e-9) << "the last pose does not face as the goal";
        break;
      }
      const Vec3 d = gridOf(p.poses[n + 1].pose.position) - a;
      EXPECT_GT((q * Vec3::UnitX()).dot(d.normalized()), 1 - 1e-9)
          << "pose " << n << " is not oriented along the path";
      if (n + 1 < p.poses.size())
        EXPECT_TRUE(map.isSegmentFree(a, gridOf(p.poses[n + 1].pose.position))) << "segment " << n;
    }
  }
  /// The path ~plan carries under this planner's parameters: one pose per lattice plane (x here:
  /// 21 planes) with ~publish_raw_path, else the refined path, no longer than the raw lattice
  /// path of the status `st`, within the pitch limit; its length is the status' length_m.
  void expectPublishedKind(const nav_msgs::Path& p, const diagnostic_msgs::DiagnosticStatus& st) {
    ASSERT_GE(p.poses.size(), 2u);
    double length = 0;
    for (std::size_t n = 0; n + 1 < p.poses.size(); ++n) {
      const Vec3 a = gridOf(p.poses[n].pose.position), b = gridOf(p.poses[n + 1].pose.position);
      length += (b - a).norm();
      if (cfg_.refine.limitsPitch())
        EXPECT_LE(std::abs(iaco3d::pitchDeg(a, b)), cfg_.refine.max_pitch_deg + 1e-9)
            << "segment " << n << " is steeper than ~max_pitch_deg";
    }
    EXPECT_NEAR(std::stod(value(st, "length_m")), length, 1e-6 * length);
    const double raw = std::stod(value(st, "raw_length_m"));
    if (cfg_.node.publish_raw_path) {
      EXPECT_EQ(value(st, "path"), "raw");
      EXPECT_EQ(p.poses.size(), 21u);
      EXPECT_NEAR(length, raw, 1e-6 * raw);
    } else {
      EXPECT_EQ(value(st, "path"), "refined") << st.message;
      EXPECT_LE(length, raw * (1 + 1e-12)) << "the refined path is longer than the lattice path";
      EXPECT_NEAR(std::stod(value(st, "refined_length_m")), length, 1e-6 * length);
      // The message reports both lengths.
      EXPECT_NE(st.message.find("refined "), std::string::npos) << st.message;
      EXPECT_NE(st.message.find("raw lattice path"), std::string::npos) << st.message;
    }
  }
  /// An infeasible node inside the seabed, in the goal's column, with a free node right above.
  Index3 seabedNode() const {
    for (int k = lattice_.shape()[2] - 2; k >= 0; --k)
      if (!lattice_.feasible(Index3(20, 4, k)) && lattice_.feasible(Index3(20, 4, k + 1)))
        return Index3(20, 4, k);
    ADD_FAILURE() << "no seabed node under the goal";
    return Index3(20, 4, 0);
  }

  ros::NodeHandle nh_;
  std::string ns_;
  iaco3d::ros1::Config cfg_;
  std::shared_ptr<iaco3d::BathymetryMap> map_;
  iaco3d::Lattice lattice_;
  ros::Publisher startPub_, odomPub_, goalPub_, cloudPub_;
  std::mutex mutex_;
  std::vector<nav_msgs::Path> paths_;
  std::vector<diagnostic_msgs::DiagnosticStatus> statuses_;
  // After the data their callbacks fill, so that they are destroyed (unsubscribed) first: a
  // message arriving while the fixture is torn down crashed the client now and then (SIGSEGV
  // after the last test, no result file).
  ros::Subscriber pathSub_, statusSub_;
  Vec3 start_, goal_;
  Vec3 origin_;  ///< frame map's origin in utm
};

TEST_F(Planner, StartAndGoalGiveACollisionFreePath) {
  const std::size_t n0 = statusCount();
  const nav_msgs::Path p = planByTopics(start_, goal_);
  ASSERT_TRUE(endsAt(p, start_, goal_))
      << "no path from the start to the goal on " << ns_ << "/plan";
  expectValidPath(p, *map_);
  const auto st = waitStatus(n0, [&p](const auto& s) {
    return (value(s, "status") == "success" || value(s, "status") == "timed_out") &&
           value(s, "poses") == std::to_string(p.poses.size());
  });
  ASSERT_TRUE(st);
  expectPublishedKind(p, *st);
  EXPECT_EQ(value(*st, "algorithm"), iaco3d::toString(cfg_.planner.algorithm));
  const double gap = std::stod(value(*st, "gap"));
  EXPECT_GE(gap, -1e-9) << "a path shorter than the exact optimum on the same graph";
  if (cfg_.planner.algorithm == iaco3d::Algorithm::kOptimal) EXPECT_NEAR(gap, 0, 1e-12);
  if (std::isfinite(cfg_.planner.time_limit_s)) {  // ~time_limit bounds the plan
    EXPECT_LT(std::stod(value(*st, "plan_time_s")), cfg_.planner.time_limit_s + 0.5);
  }
}

TEST_F(Planner, TimeLimitReturnsTheBestPathSoFar) {
  if (!std::isfinite(cfg_.planner.time_limit_s) ||
      cfg_.planner.algorithm == iaco3d::Algorithm::kOptimal)
    GTEST_SKIP() << "this launch sets no ~time_limit";
  const std::size_t n0 = statusCount();
  const auto t0 = std::chrono::steady_clock::now();
  const nav_msgs::Path p = planByTopics(start_, goal_);
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_FALSE(p.poses.empty());
  expectValidPath(p, *map_);
  const auto st = waitStatus(n0, [](const auto& s) { return value(s, "status") == "timed_out"; });
  ASSERT_TRUE(st) << "with iterations " << cfg_.planner.colony.iterations << " and time_limit "
                  << cfg_.planner.time_limit_s << " s the plan should time out";
  EXPECT_GT(std::stoi(value(*st, "iterations")), 0);
  EXPECT_LT(waited, cfg_.planner.time_limit_s + 5);
}

TEST_F(Planner, BadGoalsGiveAWarningAndAnEmptyPlanThenTheNextGoalWorks) {
  publishStart(start_);
  const Vec3 nan(std::nan(""), goal_.y(), goal_.z());
  const Vec3 outside = goal_ + Vec3(100 * lattice_.geometry().spacing.x(), 0, 0);
  struct Case {
    const char* what;
    geometry_msgs::PoseStamped goal;
    std::vector<std::string> mention;
  };
  const std::vector<Case> cases = {
      {"in the seabed", mapPose(lattice_.position(seabedNode())), {"seabed"}},
      {"outside the map", mapPose(outside), {"outside"}},
      {"NaN", mapPose(nan), {"not a finite"}},
      {"in an unknown frame", mapPose(goal_, "nowhere"), {"'nowhere'", "'map'"}},
      {"with a NaN orientation", withOrientation(mapPose(goal_), NAN, 0, 0, 1), {"not finite"}},
      {"with a zero orientation", withOrientation(mapPose(goal_), 0, 0, 0, 0), {"below 1e-6"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    const std::size_t n0 = statusCount();
    goalPub_.publish(c.goal);
    const auto st =
        waitStatus(n0, [](const auto& s) { return value(s, "status") == "invalid_goal"; });
    ASSERT_TRUE(st) << "no invalid_goal status for a goal " << c.what;
    // A rejected request is a WARN: ERROR is for a fault of the planner itself (issue 24).
    EXPECT_EQ(st->level, diagnostic_msgs::DiagnosticStatus::WARN);
    for (const std::string& m : c.mention)
      EXPECT_NE(st->message.find(m), std::string::npos) << st->message;
    EXPECT_TRUE(waitFor([this] { return lastPath().poses.empty(); }, 5)) << "the plan is not empty";
  }
  const nav_msgs::Path p = planByTopics(start_, goal_);
  ASSERT_TRUE(endsAt(p, start_, goal_))
      << "the planner did not answer a good goal after the bad ones";
  expectValidPath(p, *map_);
}

TEST_F(Planner, GoalInAnotherFrameIsTransformed) {
  tf2_ros::StaticTransformBroadcaster tfb;
  geometry_msgs::TransformStamped t;
  t.header.frame_id = "map";
  t.header.stamp = ros::Time::now();
  t.child_frame_id = "survey";
  const Vec3 offset(1000, -2000, -10);
  t.transform.translation.x = offset.x(), t.transform.translation.y = offset.y(),
  t.transform.translation.z = offset.z();
  t.transform.rotation.w = 1;
  tfb.sendTransform(t);
  // The same point as goal_, in the survey frame: utm - map_origin - offset (planByTopics resends
  // the goal until the static transform has arrived).
  const nav_msgs::Path p = planByTopics(start_, goal_, "survey", goal_ - origin_ - offset);
  EXPECT_TRUE(endsAt(p, start_, goal_))
      << "a goal in frame 'survey' did not give a path to the same point in 'map'";
}

TEST_F(Planner, CloudThatBlocksThePathGivesAPathAroundIt) {
  publishCloud({});
  const nav_msgs::Path before = planByTopics(start_, goal_);
  ASSERT_TRUE(endsAt(before, start_, goal_));
  // An obstacle point on the lattice node nearest the middle of the current path (a refined
  // path may be a single segment: its middle pose would be the goal).
  double along = 0;  // half the path's length
  for (std::size_t n = 0; n + 1 < before.poses.size(); ++n)
    along +=
        0.5 *
        (gridOf(before.poses[n + 1].pose.position) - gridOf(before.poses[n].pose.position)).norm();
  Vec3 mid = start_;
  for (std::size_t n = 0; n + 1 < before.poses.size() && along >= 0; ++n) {
    const Vec3 a = gridOf(before.poses[n].pose.position),
               b = gridOf(before.poses[n + 1].pose.position);
    const double L = (b - a).norm();
    if (along <= L) mid = a + (b - a) * (along / L);
    along -= L;
  }
  const Vec3 o = lattice_.position(lattice_.geometry().nearest(mid));
  ASSERT_GT((o - start_).norm(), 0);
  ASSERT_GT((o - goal_).norm(), 0);
  const std::size_t n0 = statusCount();
  publishCloud({o});
  const auto st = waitStatus(
      n0, [](const auto& s) { return value(s, "request") == "cloud"; }, 15);
  ASSERT_TRUE(st) << "a cloud update did not trigger a replan of the current goal";
  EXPECT_TRUE(value(*st, "status") == "success" || value(*st, "status") == "timed_out")
      << st->message;
  // It says why (issue 24 item 3: a cloud replans only when it blocks the path).
  EXPECT_NE(st->message.find("blocks the path"), std::string::npos) << st->message;
  nav_msgs::Path after;
  ASSERT_TRUE(waitFor(
      [&] {
        after = lastPath();
        return endsAt(after, start_, goal_) && after.header.stamp > before.header.stamp;
      },
      10));
  const Vec3 half = lattice_.geometry().spacing / 2 + Vec3::Constant(cfg_.node.cloud_clearance);
  const iaco3d::ObstacleMap<iaco3d::BathymetryMap> withObstacle(map_, {o}, half);
  EXPECT_FALSE(withObstacle.isFree(o));
  expectValidPath(after, withObstacle);
  // Clearing the cloud restores the map for the other tests; the path stays valid, so it is not
  // replanned.
  const std::size_t n1 = statusCount();
  publishCloud({});
  EXPECT_FALSE(waitStatus(
      n1, [](const auto& s) { return value(s, "request") == "cloud"; }, 2))
      << "a cloud that leaves the path valid replanned it";
}

// Issue 24 item 3: obstacle clouds that leave the rest of the path free cost no replan: 100
// clouds at 10 Hz on a lattice corner far from the path give no status and no new ~plan.
TEST_F(Planner, CloudsAwayFromThePathTriggerNoReplan) {
  publishCloud({});
  ASSERT_TRUE(endsAt(planByTopics(start_, goal_), start_, goal_));
  // A plan still under way (the start and the goal each ask for one) may publish once more, 2 ms
  // later (seen once in a full run): the path the clouds must leave alone is the last one after
  // the publishing settles.
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const nav_msgs::Path before = lastPath();
  ASSERT_TRUE(endsAt(before, start_, goal_));
  // The lattice corner farthest from the path's poses (at least 3 spacings away).
  const auto& g = lattice_.geometry();
  Vec3 far = start_;
  double farthest = 0;
  for (int i : {0, g.shape[0] - 1})
    for (int j : {0, g.shape[1] - 1})
      for (int k : {0, g.shape[2] - 1}) {
        const Vec3 c = lattice_.position(Index3(i, j, k));
        double d = iaco3d::kInf;
        for (const auto& p : before.poses) d = std::min(d, (gridOf(p.pose.position) - c).norm());
        if (d > farthest) farthest = d, far = c;
      }
  ASSERT_GT(farthest, 3 * g.spacing.maxCoeff());
  const std::size_t n0 = statusCount();
  for (int n = 0; n < 100; ++n) {
    publishCloud({far + Vec3(0, 0, 0.001 * n)});
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  EXPECT_FALSE(waitStatus(
      n0, [](const auto& s) { return value(s, "request") == "cloud"; }, 1))
      << "a cloud away from the path replanned it";
  EXPECT_EQ(lastPath().header.stamp, before.header.stamp) << "~plan was republished";
  publishCloud({});
}

TEST_F(Planner, MakePlanServiceHonoursTolerance) {
  ros::ServiceClient client = nh_.serviceClient<nav_msgs::GetPlan>(ns_ + "/make_plan");
  nav_msgs::GetPlan srv;
  srv.request.start = mapPose(start_);
  srv.request.goal = mapPose(goal_);
  srv.request.tolerance = 0;
  ASSERT_TRUE(client.call(srv));
  ASSERT_TRUE(endsAt(srv.response.plan, start_, goal_));
  expectValidPath(srv.response.plan, *map_);

  // A goal in the seabed: no plan without tolerance, ...
  const Index3 bad = seabedNode();
  const Vec3 seabedGoal = lattice_.position(bad);
  srv.request.goal = mapPose(seabedGoal);
  ASSERT_TRUE(client.call(srv));
  EXPECT_TRUE(srv.response.plan.poses.empty());
  // ... the nearest feasible node within it with a tolerance of one level.
  const double dz = lattice_.geometry().spacing.z();
  srv.request.tolerance = float(1.01 * dz);
  ASSERT_TRUE(client.call(srv));
  ASSERT_FALSE(srv.response.plan.poses.empty())
      << "tolerance " << srv.request.tolerance << " m ignored";
  expectValidPath(srv.response.plan, *map_);
  const Vec3 end = gridOf(srv.response.plan.poses.back().pose.position);
  EXPECT_LE((end - seabedGoal).norm(), 1.01 * dz + 1e-6);
  EXPECT_NEAR((end - lattice_.position(bad + Index3(0, 0, 1))).norm(), 0, 1e-6);

  // An unknown frame is refused, and the next good request is answered.
  srv.request.tolerance = 0;
  srv.request.goal = mapPose(goal_, "nowhere");
  ASSERT_TRUE(client.call(srv));
  EXPECT_TRUE(srv.response.plan.poses.empty());
  srv.request.goal = mapPose(goal_);
  ASSERT_TRUE(client.call(srv));
  EXPECT_TRUE(endsAt(srv.response.plan, start_, goal_));
}

TEST_F(Planner, AClimbSteeperThanThePitchLimitGivesNoPathAndAnEmptyPlan) {
  if (!cfg_.refine.limitsPitch()) GTEST_SKIP() << "this launch sets no ~max_pitch_deg";
  // Two planes ahead, five levels up: steeper than the window the pitch limit allows.
  const Index3 s(0, 10, 5), g(2, 10, 10);
  ASSERT_TRUE(lattice_.feasible(s) && lattice_.feasible(g));
  const int window =
      iaco3d::windowVerticalForPitch(lattice_.geometry(), s, g, cfg_.refine.max_pitch_deg);
  ASSERT_GT(g[2] - s[2], 2 * window) << "the climb would be allowed: the test would test nothing";
  const std::size_t n0 = statusCount();
  publishStart(lattice_.position(s));
  std::optional<diagnostic_msgs::DiagnosticStatus> st;
  for (int attempt = 0; attempt < 5 && !st; ++attempt) {  // the goal may overtake the start
    goalPub_.publish(mapPose(lattice_.position(g)));
    st = waitStatus(
        n0,
        [](const auto& x) {
          // no_path on the plane lattice, or limits_unmet when the global route finds a path
          // that no refinement brings within the pitch limit
          return (value(x, "status") == "no_path" || value(x, "status") == "limits_unmet") &&
                 x.message.find("vehicle limits cannot be met") != std::string::npos;
        },
        2);
  }
  ASSERT_TRUE(st) << "no 'vehicle limits cannot be met' status";
  EXPECT_NE(st->message.find("max_pitch_deg"), std::string::npos) << st->message;
  EXPECT_TRUE(waitFor([this] { return lastPath().poses.empty(); }, 5)) << "the plan is not empty";
}

/// Broadcasts map -> `child` (identity) at 20 Hz until destroyed: a live, non-static transform.
class LiveTransform {
 public:
  explicit LiveTransform(const std::string& child)
      : thread_([this, child, &tfb = broadcaster()] {
          while (!stop_ && ros::ok()) {
            geometry_msgs::TransformStamped t;
            t.header.frame_id = "map", t.header.stamp = ros::Time::now();
            t.child_frame_id = child;
            t.transform.rotation.w = 1;
            tfb.sendTransform(t);
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
          }
        }) {}
  ~LiveTransform() {
    stop_ = true;
    thread_.join();
  }
  /// One broadcaster for the whole test process: destroying a publisher while roscpp still sets
  /// up its connections aborted the test process now and then.
  static tf2_ros::TransformBroadcaster& broadcaster() {
    static tf2_ros::TransformBroadcaster b;
    return b;
  }

 private:
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// Issue 10 item 2(a): a stamp of 4294967295 s in a frame with a live transform made tf2 throw
// std::runtime_error ("Duration is out of dual 32-bit range") out of the callback: the node
// aborted (and a nodelet took its manager down).
TEST_F(Planner, AFarFutureStampInALiveFrameIsRefusedAndTheNodeLives) {
  LiveTransform live("live");
  ros::Duration(0.3).sleep();
  geometry_msgs::PoseStamped far = mapPose(goal_, "live");
  far.header.stamp = ros::Time(4294967295u, 0);
  std::size_t n0 = statusCount();
  goalPub_.publish(far);
  auto st = waitStatus(n0, [](const auto& s) { return value(s, "status") == "invalid_goal"; });
  ASSERT_TRUE(st) << "no invalid_goal status for a goal stamped 4294967295 s";
  EXPECT_NE(st->message.find("4294967295"), std::string::npos) << st->message;
  EXPECT_NE(st->message.find("'live'"), std::string::npos) << st->message;

  if (!cfg_.node.start_from_odom) {
    n0 = statusCount();
    startPub_.publish(far);
    st = waitStatus(n0, [](const auto& s) { return value(s, "status") == "invalid_start"; });
    ASSERT_TRUE(st) << "no invalid_start status for a start stamped 4294967295 s";
  } else {
    nav_msgs::Odometry o;
    o.header = far.header, o.pose.pose = far.pose;
    odomPub_.publish(o);  // refused with a warning in the log only: the node must live on
  }
  sensor_msgs::PointCloud2 c;
  sensor_msgs::PointCloud2Modifier(c).setPointCloud2FieldsByString(1, "xyz");
  c.header = far.header;
  n0 = statusCount();
  cloudPub_.publish(c);
  st = waitStatus(n0, [](const auto& s) { return value(s, "status") == "invalid_cloud"; });
  ASSERT_TRUE(st) << "no invalid_cloud status for a cloud stamped 4294967295 s";
  EXPECT_NE(st->message.find("4294967295"), std::string::npos) << st->message;

  ros::ServiceClient client = nh_.serviceClient<nav_msgs::GetPlan>(ns_ + "/make_plan");
  nav_msgs::GetPlan srv;
  srv.request.start = mapPose(start_), srv.request.goal = far;
  ASSERT_TRUE(client.call(srv)) << "make_plan failed on a far-future stamp";
  EXPECT_TRUE(srv.response.plan.poses.empty());

  const nav_msgs::Path p = planByTopics(start_, goal_);
  EXPECT_TRUE(endsAt(p, start_, goal_)) << "the planner did not answer a good goal afterwards";
}

// Issue 10 item 2(b, c): malformed clouds crashed the node (13 bytes for a 12-byte point) or
// made it loop and allocate (point_step 0); now each is refused, naming the problem, and the
// map is kept.
TEST_F(Planner, MalformedCloudsAreRefusedAndTheNodeLives) {
  sensor_msgs::PointCloud2 good;
  sensor_msgs::PointCloud2Modifier mod(good);
  mod.setPointCloud2FieldsByString(1, "xyz");
  mod.resize(1);
  good.header.frame_id = "map";
  sensor_msgs::PointCloud2 thirteen = good, stepZero = good;
  thirteen.data.resize(13);
  stepZero.point_step = 0;
  for (const auto& [cloud, mention] :
       {std::pair{thirteen, "13 bytes"}, std::pair{stepZero, "point_step is 0"}}) {
    SCOPED_TRACE(mention);
    const std::size_t n0 = statusCount();
    cloudPub_.publish(cloud);
    const auto st =
        waitStatus(n0, [](const auto& s) { return value(s, "status") == "invalid_cloud"; });
    ASSERT_TRUE(st) << "no invalid_cloud status";
    EXPECT_NE(st->message.find(mention), std::string::npos) << st->message;
  }
  const nav_msgs::Path p = planByTopics(start_, goal_);
  EXPECT_TRUE(endsAt(p, start_, goal_)) << "the planner did not answer a good goal afterwards";
}

// Issue 10 item 6: one bad ~start cleared the stored start.
TEST_F(Planner, ABadStartKeepsTheLastGoodStart) {
  if (cfg_.node.start_from_odom) GTEST_SKIP() << "this launch plans from ~odom";
  const nav_msgs::Path first = planByTopics(start_, goal_);
  ASSERT_TRUE(endsAt(first, start_, goal_));
  std::size_t n0 = statusCount();
  startPub_.publish(mapPose(Vec3(NAN, 0, 0)));
  const auto st =
      waitStatus(n0, [](const auto& s) { return value(s, "status") == "invalid_start"; });
  ASSERT_TRUE(st);
  EXPECT_NE(st->message.find("last good start is kept"), std::string::npos) << st->message;
  // A goal alone now plans from the last good start.
  const Vec3 goal2 = lattice_.position(Index3(20, 6, 6));
  ASSERT_TRUE(lattice_.feasible(Index3(20, 6, 6)));
  nav_msgs::Path p;
  for (int attempt = 0; attempt < 5 && !endsAt(p, start_, goal2); ++attempt) {
    goalPub_.publish(mapPose(goal2));
    waitFor([&] { return endsAt(p = lastPath(), start_, goal2); }, 2);
  }
  EXPECT_TRUE(endsAt(p, start_, goal2)) << "no path from the last good start";
}

// Issue 10 item 6: a tolerance of 3.4e38 snapped a goal at (1e9, 1e9, 1e9) onto the lattice.
TEST_F(Planner, MakePlanRefusesAnAbsurdTolerance) {
  ros::ServiceClient client = nh_.serviceClient<nav_msgs::GetPlan>(ns_ + "/make_plan");
  nav_msgs::GetPlan srv;
  srv.request.start = mapPose(start_);
  srv.request.goal = mapPose(Vec3(1e9, 1e9, 1e9));
  for (float tol : {3.4e38f, -1.0f, NAN}) {
    SCOPED_TRACE(tol);
    srv.request.tolerance = tol;
    srv.request.goal.header.seq = nextGoalSeq();
    const std::size_t n0 = statusCount();
    ASSERT_TRUE(client.call(srv));
    EXPECT_TRUE(srv.response.plan.poses.empty()) << "a goal at 1e9 m was snapped onto the lattice";
    const auto st = waitMakePlan(n0, srv.request.goal.header.seq);
    ASSERT_TRUE(st);
    EXPECT_EQ(value(*st, "status"), "invalid_goal");
    EXPECT_NE(st->message.find("tolerance"), std::string::npos) << st->message;
    EXPECT_NE(st->message.find("diagonal of the lattice"), std::string::npos) << st->message;
  }
  // The largest tolerance allowed still refuses a goal that far away.
  const auto& g = lattice_.geometry();
  srv.request.tolerance =
      float(0.999 * (g.spacing.array() * (g.shape - 1).cast<double>()).matrix().norm());
  ASSERT_TRUE(client.call(srv));
  EXPECT_TRUE(srv.response.plan.poses.empty());
}

// --- frames and ends (issue 11 part A) ----------------------------------------------------------

/// The rotation by `deg` degrees about z (a heading).
Eigen::Quaterniond yaw(double deg) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(deg * M_PI / 180, Vec3::UnitZ()));
}

// The ends: a goal 3 m above its lattice node. The core joins the exact ends (refine/ends.hpp):
// the path ends at the goal itself, with its orientation, with or without a pitch limit; under
// ~max_pitch_deg 1 (planner_node.test) the vertical join to that node is refused, so the goal
// is joined from a node one cell away, within the pitch limit (no vertical stub).
TEST_F(Planner, ThePathEndsAtTheGoalPoseWithinThePitchLimit) {
  ros::ServiceClient client = nh_.serviceClient<nav_msgs::GetPlan>(ns_ + "/make_plan");
  nav_msgs::GetPlan srv;
  const Vec3 goal = goal_ + Vec3(0, 0, 3);
  ASSERT_TRUE(map_->isFree(goal));
  ASSERT_TRUE((lattice_.geometry().nearest(goal) == Index3(20, 4, 6)).all())
      << "the goal would snap elsewhere";
  const Eigen::Quaterniond q = yaw(30);
  srv.request.start = mapPose(start_);
  srv.request.goal = withOrientation(mapPose(goal), q.x(), q.y(), q.z(), q.w());
  srv.request.goal.header.seq = nextGoalSeq();
  const std::size_t n0 = statusCount();
  ASSERT_TRUE(client.call(srv));
  const nav_msgs::Path& p = srv.response.plan;
  ASSERT_GE(p.poses.size(), 2u);
  const auto st = waitMakePlan(n0, srv.request.goal.header.seq);
  ASSERT_TRUE(st);
  if (cfg_.node.publish_raw_path) {  // the lattice path itself, node to node (planner_nodelet)
    EXPECT_LT((gridOf(p.poses.back().pose.position) - goal_).norm(), 1e-6) << "not the node";
    expectValidPath(p, *map_, q);
    return;
  }
  EXPECT_LT((vec(p.poses.back().pose.position) - (goal - origin_)).norm(), 1e-6)
      << "not the goal pose itself";
  EXPECT_LT((vec(p.poses.front().pose.position) - (start_ - origin_)).norm(), 1e-6)
      << "not the start pose itself";
  EXPECT_EQ(st->message.find("from the requested goal"), std::string::npos) << st->message;
  if (cfg_.refine.limitsPitch()) {
    const Vec3 a = vec(p.poses[p.poses.size() - 2].pose.position);
    const Vec3 b = vec(p.poses.back().pose.position);
    EXPECT_LE(std::abs(iaco3d::pitchDeg(a, b)), cfg_.refine.max_pitch_deg + 1e-6)
        << "a steep last join";
  }
  expectValidPath(p, *map_, q);  // the last pose faces as the goal
}

TEST_F(Planner, MakePlanWithAnEmptyStartFrameAndNoRobotInTfNamesTheFrames) {
  if (tf2Knows(cfg_.node.robot_frame)) GTEST_SKIP() << "this launch has the robot in tf";
  ros::ServiceClient client = nh_.serviceClient<nav_msgs::GetPlan>(ns_ + "/make_plan");
  nav_msgs::GetPlan srv;
  srv.request.start = mapPose(start_);
  srv.request.start.header.frame_id = "";  // move_base: no start, the robot's pose
  srv.request.goal = mapPose(goal_);
  srv.request.goal.header.seq = nextGoalSeq();
  const std::size_t n0 = statusCount();
  ASSERT_TRUE(client.call(srv));
  EXPECT_TRUE(srv.response.plan.poses.empty());
  const auto st = waitMakePlan(n0, srv.request.goal.header.seq);
  ASSERT_TRUE(st);
  EXPECT_EQ(value(*st, "status"), "invalid_start");
  for (const std::string m :
       {"'" + cfg_.node.robot_frame + "'", std::string("'utm'"), std::string("from tf")})
    EXPECT_NE(st->message.find(m), std::string::npos) << st->message;
}

/// The frames launch (planner_frames.test): the robot in tf at a known pose, no ~start.
class Frames : public Planner {
 protected:
  // static_transform_publisher map -> base_link in planner_frames.test.
  const Vec3 robot_ = Vec3(700, 10400, -45);  // frame map
  // The flat shelf's xllcorner, yllcorner (data/a_flat_shelf_21x21.asc): the default origin.
  const Vec3 corner_ = Vec3(282700, 5406300, 0);
  // A goal off its node (20, 4, 6), facing 30 deg left of x: frame map.
  const Vec3 goalLocal_ = Vec3(20700, 4300, -40);
  const Eigen::Quaterniond goalQ_ = yaw(30);

  geometry_msgs::PoseStamped goalPose(const std::string& frame = "map") const {
    const Vec3 p = frame == "map" ? goalLocal_ : Vec3(goalLocal_ + corner_);
    return withOrientation(pose(p, frame), goalQ_.x(), goalQ_.y(), goalQ_.z(), goalQ_.w());
  }
  void expectFromRobotToGoal(const nav_msgs::Path& p) {
    ASSERT_GE(p.poses.size(), 2u);
    EXPECT_EQ(p.header.frame_id, "map");
    EXPECT_LT((vec(p.poses.front().pose.position) - robot_).norm(), 1e-9)
        << "the path does not begin at the robot's pose from tf";
    EXPECT_LT((vec(p.poses.back().pose.position) - goalLocal_).norm(), 1e-9)
        << "the path does not end at the goal pose itself";
    expectValidPath(p, *map_, goalQ_);
  }
};

// Runs first in its launch: no ~start and no ~odom were ever published.
TEST_F(Frames, AGoalWithNoStartPlansFromTheRobotPoseInTf) {
  ASSERT_EQ(origin_, corner_) << "the default map_origin is the grid's lower-left corner";
  ASSERT_EQ(cfg_.node.start_source, iaco3d::ros1::StartSource::kAuto);
  nav_msgs::Path p;
  for (int attempt = 0; attempt < 7 && p.poses.empty(); ++attempt) {  // tf may come late
    goalPub_.publish(goalPose());
    waitFor([&] { return !(p = lastPath()).poses.empty(); }, 2);
  }
  expectFromRobotToGoal(p);
}

TEST_F(Frames, MakePlanWithAnEmptyStartFrameStartsAtTheRobotPoseInTf) {
  ros::ServiceClient client = nh_.serviceClient<nav_msgs::GetPlan>(ns_ + "/make_plan");
  nav_msgs::GetPlan srv;
  srv.request.start.header.frame_id = "";  // and a zero pose: ignored, the robot's pose is used
  srv.request.goal = goalPose("utm");      // the goal in grid_frame, with its orientation
  ASSERT_TRUE(client.call(srv));
  expectFromRobotToGoal(srv.response.plan);
}

TEST_F(Frames, TheStaticTransformUtmToMapIsPublished) {
  geometry_msgs::TransformStamped t;
  ASSERT_NO_THROW(t = tfBuffer().lookupTransform("utm", "map", ros::Time(0), ros::Duration(5)));
  EXPECT_EQ(Vec3(t.transform.translation.x, t.transform.translation.y, t.transform.translation.z),
            corner_);
  EXPECT_EQ(t.transform.rotation.w, 1);
  EXPECT_EQ(t.transform.rotation.x, 0);
  EXPECT_EQ(t.transform.rotation.y, 0);
  EXPECT_EQ(t.transform.rotation.z, 0);
}

TEST_F(Frames, AnInputInUtmAndTheSameInMapGiveTheSamePathInMap) {
  ros::ServiceClient client = nh_.serviceClient<nav_msgs::GetPlan>(ns_ + "/make_plan");
  nav_msgs::GetPlan inUtm, inMap;
  inUtm.request.start = pose(start_, "utm"), inUtm.request.goal = pose(goal_, "utm");
  inMap.request.start = pose(start_ - corner_), inMap.request.goal = pose(goal_ - corner_);
  ASSERT_TRUE(client.call(inUtm));
  ASSERT_TRUE(client.call(inMap));
  const auto& a = inUtm.response.plan.poses;
  const auto& b = inMap.response.plan.poses;
  ASSERT_GE(a.size(), 2u);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(inUtm.response.plan.header.frame_id, "map");
  // A known pose: the start node (283200, 5416800, z) in utm is (500, 10500, z) in map.
  EXPECT_EQ(vec(a.front().pose.position), start_ - corner_);
  EXPECT_EQ(vec(a.front().pose.position).head<2>(), Eigen::Vector2d(500, 10500));
  for (std::size_t n = 0; n < a.size(); ++n) {
    EXPECT_LT((vec(a[n].pose.position) - vec(b[n].pose.position)).norm(), 1e-9) << "pose " << n;
    EXPECT_LT(std::abs(vec(a[n].pose.position).x()), 1e5) << "pose " << n << " is not local";
  }
  expectValidPath(inUtm.response.plan, *map_);
}

// Issue 24: ~load_map keeps frame map's origin unless the request sets reorigin; with it, the
// origin moves to the new map's lower-left corner at z 0, and tf and the outputs follow. Leaves
// the node on the shelf, re-origined where it started.
TEST_F(Frames, LoadMapKeepsTheLocalOriginUnlessReoriginIsSet) {
  ros::ServiceClient load = nh_.serviceClient<iaco3d::LoadMap>(ns_ + "/load_map");
  const std::string dir = cfg_.map_file.substr(0, cfg_.map_file.rfind('/'));
  const auto origin = [] {
    const auto t = tfBuffer().lookupTransform("utm", "map", ros::Time(0), ros::Duration(5));
    return Vec3(t.transform.translation.x, t.transform.translation.y, t.transform.translation.z);
  };
  const Vec3 slopeCorner(279800, 5326300, 0);  // xllcorner, yllcorner of the steep slope
  iaco3d::LoadMap srv;
  srv.request.map_file = dir + "/b_steep_slope_21x21.asc";
  ASSERT_TRUE(load.call(srv));
  ASSERT_TRUE(srv.response.success) << srv.response.message;
  EXPECT_NE(srv.response.message.find("keeps its origin"), std::string::npos)
      << srv.response.message;
  EXPECT_EQ(origin(), corner_);
  EXPECT_DOUBLE_EQ(srv.response.bounds.min.x, slopeCorner.x() - corner_.x());
  srv.request.reorigin = true;
  ASSERT_TRUE(load.call(srv));
  ASSERT_TRUE(srv.response.success) << srv.response.message;
  EXPECT_NE(srv.response.message.find("re-origined at"), std::string::npos) << srv.response.message;
  EXPECT_TRUE(waitFor([&] { return origin() == slopeCorner; }, 5))
      << "tf utm -> map is at " << iaco3d::detail::str(origin());
  EXPECT_DOUBLE_EQ(srv.response.bounds.min.x, 0);  // the new map's corner is map's origin
  EXPECT_DOUBLE_EQ(srv.response.bounds.min.y, 0);
  // make_plan answers in the new local frame: the slope's corner cell centre is (500, 500, z).
  ros::ServiceClient client = nh_.serviceClient<nav_msgs::GetPlan>(ns_ + "/make_plan");
  nav_msgs::GetPlan plan;
  plan.request.start = pose(Vec3(280300, 5344800, -600), "utm");
  plan.request.goal = pose(Vec3(300300, 5342800, -250), "utm");
  ASSERT_TRUE(client.call(plan));
  ASSERT_GE(plan.response.plan.poses.size(), 2u);
  EXPECT_LT((vec(plan.response.plan.poses.front().pose.position) -
             (Vec3(280300, 5344800, -600) - slopeCorner))
                .norm(),
            1e-6);
  srv.request.map_file = cfg_.map_file;  // back to the shelf, its origin as at start-up
  ASSERT_TRUE(load.call(srv));
  ASSERT_TRUE(srv.response.success) << srv.response.message;
  EXPECT_TRUE(waitFor([&] { return origin() == corner_; }, 5));
}

/// The command-line flags of iaco3d_plan that give the planner options of `c` (the same tables).
std::string cliFlags(const iaco3d::ros1::Config& c) {
  std::string out = " --preset " + c.preset + " --levels " + std::to_string(c.node.levels);
  const auto flag = [&out](const auto& v, const iaco3d::FieldInfo& f) {
    using T = std::decay_t<decltype(v)>;
    std::string name = iaco3d::ros1::parameterName(f.name);
    std::replace(name.begin(), name.end(), '_', '-');
    if constexpr (std::is_same_v<T, bool>) {
      if (!v) out += " --no-" + name;  // the tables' booleans are all on by default
    } else if constexpr (std::is_enum_v<T>) {
      out += " --" + name + " " + f.choices[std::size_t(v)];
    } else if constexpr (std::is_integral_v<T>) {
      out += " --" + name + " " + std::to_string(v);
    } else {
      out += " --" + name + " " + (std::isinf(double(v)) ? "inf" : iaco3d::ros1::yamlNumber(v));
    }
  };
  iaco3d::ros1::Config copy = c;
  copy.planner.visit(flag);
  copy.map.visit(flag);
  copy.refine.visit(flag);
  return out;
}

std::string csv(const Vec3& v) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g", v.x(), v.y(), v.z());
  return buf;
}

// Issue 13: the CLI and the ROS node give the same path for the same request (map, start, goal
// and options), bit for bit.
TEST_F(Planner, MakePlanGivesThePathTheCliGives) {
  if (std::isfinite(cfg_.planner.time_limit_s))
    GTEST_SKIP() << "with a ~time_limit two runs may differ";
  ros::ServiceClient client = nh_.serviceClient<nav_msgs::GetPlan>(ns_ + "/make_plan");
  nav_msgs::GetPlan srv;
  srv.request.start = mapPose(start_);
  srv.request.goal = mapPose(goal_);
  ASSERT_TRUE(client.call(srv));
  ASSERT_TRUE(endsAt(srv.response.plan, start_, goal_));

  const std::string json = "/tmp/iaco3d_cli_vs_ros_" + std::to_string(getpid()) + ".json";
  std::string output;
  const std::string cmd = std::string(IACO3D_PLAN_EXE) + " --map " + cfg_.map_file + " --start " +
                          csv(start_) + " --goal " + csv(goal_) + cliFlags(cfg_) + " --json " +
                          json;
  ASSERT_EQ(run(cmd, output), 0) << cmd << "\n" << output;
  std::ifstream in(json);
  const nlohmann::json doc = nlohmann::json::parse(in);
  std::remove(json.c_str());
  const nlohmann::json& r = doc.at("runs").at(0);
  const nlohmann::json& cli = r.at(cfg_.node.publish_raw_path ? "path" : "refined_path");
  const auto& ros = srv.response.plan.poses;
  ASSERT_EQ(cli.size(), ros.size()) << cmd;
  for (std::size_t n = 0; n < ros.size(); ++n) {
    const auto& p = cli[n].at("position");
    // The CLI answers in grid coordinates, the node in frame map: grid - map_origin, exactly.
    EXPECT_EQ(Vec3(p[0].get<double>(), p[1].get<double>(), p[2].get<double>()) - origin_,
              vec(ros[n].pose.position))
        << "pose " << n << " (" << cmd << ")";
  }
}

TEST_F(Planner, MakePlanGivesThePathThePlanTopicGives) {
  if (std::isfinite(cfg_.planner.time_limit_s))
    GTEST_SKIP() << "with a ~time_limit two runs may differ";
  const nav_msgs::Path topic = planByTopics(start_, goal_);
  ASSERT_TRUE(endsAt(topic, start_, goal_));
  ros::ServiceClient client = nh_.serviceClient<nav_msgs::GetPlan>(ns_ + "/make_plan");
  nav_msgs::GetPlan srv;
  srv.request.start = mapPose(start_);
  srv.request.goal = mapPose(goal_);
  ASSERT_TRUE(client.call(srv));
  const auto& a = topic.poses;
  const auto& b = srv.response.plan.poses;
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t n = 0; n < a.size(); ++n)  // same seed, same path: bit for bit
    EXPECT_EQ(vec(a[n].pose.position), vec(b[n].pose.position)) << "pose " << n;
}

#ifdef IACO3D_HAVE_OCTOMAP
// --- an OctoMap tree as ~map_file (planner_octomap.test) ---------------------------------------

TEST(Octomap, MakePlanThroughTheTreeIsCollisionFreeAndAnObstacleGoalIsRefused) {
  const std::string ns = "/iaco3d_planner";
  ASSERT_TRUE(ros::service::waitForService(ns + "/make_plan", ros::Duration(20)));
  const iaco3d::ros1::Config cfg = iaco3d::ros1::readParameters(ros::NodeHandle(ns));
  ASSERT_EQ(iaco3d::lowerExtension(cfg.map_file), "bt");
  const iaco3d::OctomapMap map(iaco3d::readOcTree(cfg.map_file), cfg.octomap);
  const iaco3d::Lattice lattice = map.lattice(map.defaultGeometry());
  // Outputs are in frame map, whose origin is the tree's min corner (x, y) at z = 0.
  const Vec3 origin(map.bounds().min.x(), map.bounds().min.y(), 0);
  const auto local = [&](const Index3& n) { return pose(lattice.position(n) - origin); };
  const auto grid = [&](const geometry_msgs::PoseStamped& p) -> Vec3 {
    return vec(p.pose.position) + origin;
  };
  const Index3 s(0, 2, 2), g(lattice.shape()[0] - 1, 6, 2);
  ASSERT_TRUE(lattice.feasible(s) && lattice.feasible(g));
  ros::NodeHandle nh;
  ros::ServiceClient client = nh.serviceClient<nav_msgs::GetPlan>(ns + "/make_plan");
  nav_msgs::GetPlan srv;
  srv.request.start = local(s);
  srv.request.goal = local(g);
  ASSERT_TRUE(client.call(srv));
  const auto& poses = srv.response.plan.poses;
  {  // Issue 24: a tree's coordinates are the frame "octomap" (~grid_frame auto), not "utm".
    tf2_ros::Buffer buf;
    tf2_ros::TransformListener listener(buf);
    geometry_msgs::TransformStamped t;
    ASSERT_NO_THROW(t = buf.lookupTransform("octomap", "map", ros::Time(0), ros::Duration(5)));
    EXPECT_EQ(Vec3(t.transform.translation.x, t.transform.translation.y, t.transform.translation.z),
              origin);
    EXPECT_FALSE(buf._frameExists("utm")) << "the tree's frame is still called utm";
  }
  // planner_octomap.test starts the node with ~preset paper through planner.launch.
  EXPECT_EQ(cfg.preset, "paper");
  EXPECT_EQ(cfg.planner.colony.q0, iaco3d::paperPreset().colony.q0);
  EXPECT_EQ(cfg.planner.iaco.local_factor, iaco3d::paperPreset().iaco.local_factor);
  // The refined path by default: fewer poses than planes, no longer than the lattice path.
  ASSERT_GE(poses.size(), 2u);
  if (cfg.node.publish_raw_path)
    EXPECT_EQ(poses.size(), std::size_t(lattice.shape()[0]));
  else
    EXPECT_LE(poses.size(), std::size_t(lattice.shape()[0]));
  EXPECT_NEAR((grid(poses.front()) - lattice.position(s)).norm(), 0, 1e-9);
  EXPECT_NEAR((grid(poses.back()) - lattice.position(g)).norm(), 0, 1e-9);
  for (std::size_t n = 0; n + 1 < poses.size(); ++n)
    EXPECT_TRUE(map.isSegmentFree(grid(poses[n]), grid(poses[n + 1])))
        << "segment " << n << " hits the tree";
  // A goal on an occupied node: an empty plan.
  std::optional<Index3> blocked;
  for (int i = 1; i < lattice.shape()[0] && !blocked; ++i)
    for (int j = 0; j < lattice.shape()[1] && !blocked; ++j)
      for (int k = 0; k < lattice.shape()[2] && !blocked; ++k)
        if (!lattice.feasible(Index3(i, j, k))) blocked = Index3(i, j, k);
  ASSERT_TRUE(blocked) << "the tree has no obstacle: the test would test nothing";
  srv.request.goal = local(*blocked);
  ASSERT_TRUE(client.call(srv));
  EXPECT_TRUE(srv.response.plan.poses.empty());
}

// Issue 9 item 8: a goal round a corner of a tree gets a path. The tree is route_fixtures'
// behindBlock (a goal one metre behind a 6 x 24 m block), which no plane lattice along x or y
// holds, so the node plans along the global route. A second planner node runs on it here.
TEST(Octomap, AGoalRoundACornerOfATreeGetsAPath) {
  const iaco3d::fixtures::Scene scene = iaco3d::route_fixtures::behindBlock().scene;
  const std::string tree = "/tmp/iaco3d_behind_block_" + std::to_string(getpid()) + ".bt";
  ASSERT_TRUE(iaco3d::fixtures::buildTree(scene)->writeBinary(tree));
  const std::string ns = "/corner_planner", pidFile = tree + ".pid";
  ros::param::del(ns);
  // `timeout` bounds the node's life even if this test dies; its pid stops it below.
  const std::string cmd =
      "timeout 120 rosrun iaco3d planner_node __name:=corner_planner _map_file:=" + tree + " > " +
      tree + ".log 2>&1 & echo $! > " + pidFile;
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  int pid = 0;
  std::ifstream(pidFile) >> pid;
  ASSERT_GT(pid, 0);
  const bool up = ros::service::waitForService(ns + "/make_plan", ros::Duration(60));
  nav_msgs::GetPlan srv;
  if (up) {
    const iaco3d::LatticeGeometry g = scene.geometry();
    srv.request.start = pose(g.position(scene.start));  // the tree's min corner is (0, 0, 0)
    srv.request.goal = pose(g.position(scene.goal));
    EXPECT_TRUE(ros::NodeHandle().serviceClient<nav_msgs::GetPlan>(ns + "/make_plan").call(srv));
  }
  kill(pid, SIGTERM);  // timeout passes it on to the node
  ros::param::del(ns);
  ASSERT_TRUE(up) << "the planner on " << tree << " never advertised make_plan";
  const iaco3d::OctomapMap map(iaco3d::readOcTree(tree), iaco3d::OctomapOptions{});
  std::remove(tree.c_str()), std::remove(pidFile.c_str());
  const auto& poses = srv.response.plan.poses;
  ASSERT_GE(poses.size(), 2u) << "no path round the block";
  const iaco3d::LatticeGeometry g = scene.geometry();
  EXPECT_LT((vec(poses.front().pose.position) - g.position(scene.start)).norm(), 1e-9);
  EXPECT_LT((vec(poses.back().pose.position) - g.position(scene.goal)).norm(), 1e-9);
  bool rounds = false;  // the block spans y 8 .. 32: the path passes beyond one of its ends
  for (std::size_t n = 0; n < poses.size(); ++n) {
    const Vec3 a = vec(poses[n].pose.position);
    EXPECT_TRUE(map.isFree(a)) << "pose " << n << ": " << map.whyNotFree(a);
    rounds = rounds || a.y() > 32 || a.y() < 8;
    if (n + 1 == poses.size()) break;
    const Vec3 b = vec(poses[n + 1].pose.position);
    EXPECT_TRUE(map.isSegmentFree(a, b)) << "segment " << n << " hits the tree";
    for (int t = 1; t < 100; ++t)  // and under dense sampling, independent of the segment check
      EXPECT_TRUE(map.isFree(a + (b - a) * (t / 100.0))) << "segment " << n << " at " << t;
  }
  EXPECT_TRUE(rounds) << "the path does not go round the block";
}
#endif

// --- parameters (bad_parameter.test: no planner runs; this process sets the parameters) --------

std::vector<std::string> flatten(iaco3d::ros1::Config c) {
  std::vector<std::string> out{c.map_file, c.node.frame_id, c.preset};
  const auto add = [&out](const auto& v, const iaco3d::FieldInfo& f) {
    using T = std::decay_t<decltype(v)>;
    if constexpr (std::is_floating_point_v<T>)
      out.push_back(std::string(f.name) + "=" + iaco3d::ros1::yamlNumber(v));
    else
      out.push_back(std::string(f.name) + "=" + std::to_string(static_cast<long long>(v)));
  };
  c.node.visit(add);
  c.map.visit(add);
  c.planner.visit(add);
  c.refine.visit(add);
  return out;
}

TEST(Parameters, TheYamlLoadsAsTheLibraryDefaults) {
  // bad_parameter.test loads config/iaco3d.yaml into /yaml_defaults.
  ASSERT_TRUE(ros::param::has("/yaml_defaults/alpha"));
  const iaco3d::ros1::Config fromYaml =
      iaco3d::ros1::readParameters(ros::NodeHandle("/yaml_defaults"));
  iaco3d::ros1::Config defaults;
  EXPECT_EQ(flatten(fromYaml), flatten(defaults));
  EXPECT_TRUE(std::isinf(fromYaml.planner.time_limit_s));  // .inf survives the parameter server
  EXPECT_TRUE(iaco3d::ros1::unknownParameters(ros::NodeHandle("/yaml_defaults")).empty());
}

TEST(Parameters, ABadValueNamesTheParameterItsValueAndTheRange) {
  struct Case {
    const char* name;
    XmlRpc::XmlRpcValue value;
    std::vector<std::string> mention;
  };
  const std::vector<Case> cases = {
      {"alpha", XmlRpc::XmlRpcValue(-1.0), {"/bad/alpha", "-1", "0 .. 100"}},
      {"window_lateral", XmlRpc::XmlRpcValue(9), {"/bad/window_lateral", "9", "0 .. 7"}},
      {"ants", XmlRpc::XmlRpcValue("ten"), {"/bad/ants", "'ten'", "whole number"}},
      {"algorithm",
       XmlRpc::XmlRpcValue("dijkstra"),
       {"/bad/algorithm", "dijkstra", "iaco, aco, optimal"}},
      {"time_limit", XmlRpc::XmlRpcValue(-0.5), {"/bad/time_limit", "-0.5", "0 .. .inf s"}},
      {"clearance", XmlRpc::XmlRpcValue(-3), {"/bad/clearance", "-3", "0 .. 100000 m"}},
      {"edge_check", XmlRpc::XmlRpcValue(1), {"/bad/edge_check", "true or false"}},
      {"spacing",
       [] {
         XmlRpc::XmlRpcValue v;
         v[0] = 1.0, v[1] = 2.0;
         return v;
       }(),
       {"/bad/spacing", "three numbers"}},
      {"preset", XmlRpc::XmlRpcValue("fancy"), {"/bad/preset", "'fancy'", "paper, default"}},
      {"preset", XmlRpc::XmlRpcValue(1), {"/bad/preset", "expected a string"}},
      {"max_pitch_deg", XmlRpc::XmlRpcValue(0.0), {"/bad/max_pitch_deg", "0", "0.1 .. 90 deg"}},
      {"min_turn_radius_m", XmlRpc::XmlRpcValue(-5.0), {"/bad/min_turn_radius_m", "-5", "0 .. "}},
      {"publish_raw_path", XmlRpc::XmlRpcValue("yes"), {"/bad/publish_raw_path", "true or false"}},
      {"seed", XmlRpc::XmlRpcValue(-1), {"/bad/seed", "-1", "out of range"}},
      {"seed", XmlRpc::XmlRpcValue("-1"), {"/bad/seed", "'-1'", "decimal digits"}},
      {"seed", XmlRpc::XmlRpcValue("12abc"), {"/bad/seed", "'12abc'", "decimal digits"}},
      {"seed", XmlRpc::XmlRpcValue(1.5), {"/bad/seed", "quoted string of digits"}},
      // 2^64, which does not fit 64 bits (2^64 - 1 is allowed: issue 25).
      {"seed", XmlRpc::XmlRpcValue("18446744073709551616"), {"/bad/seed", "out of range"}},
      {"ants", XmlRpc::XmlRpcValue("12"), {"/bad/ants", "'12'", "whole number"}},
      {"map_origin",
       [] {
         XmlRpc::XmlRpcValue v;
         v[0] = 1.0, v[1] = 2.0;
         return v;
       }(),
       {"/bad/map_origin", "three finite numbers"}},
      {"start_source", XmlRpc::XmlRpcValue("gps"), {"/bad/start_source", "auto, topic, odom, tf"}},
      {"grid_frame", XmlRpc::XmlRpcValue(""), {"/bad/grid_frame", "expected a frame name"}},
      {"robot_frame", XmlRpc::XmlRpcValue(3), {"/bad/robot_frame", "expected a frame name"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    ros::param::del("/bad");
    ros::NodeHandle bad("/bad");
    bad.setParam(c.name, c.value);
    try {
      iaco3d::ros1::readParameters(bad);
      ADD_FAILURE() << c.name << " was accepted";
    } catch (const iaco3d::InvalidInput& e) {
      for (const std::string& m : c.mention)
        EXPECT_NE(std::string(e.what()).find(m), std::string::npos) << e.what();
    }
  }
  // The old ~start_from_odom is start_source odom; with another source it is a conflict.
  ros::param::del("/bad");
  ros::NodeHandle("/bad").setParam("start_from_odom", true);
  EXPECT_EQ(iaco3d::ros1::readParameters(ros::NodeHandle("/bad")).node.start_source,
            iaco3d::ros1::StartSource::kOdom);
  ros::NodeHandle("/bad").setParam("start_source", "tf");
  try {
    iaco3d::ros1::readParameters(ros::NodeHandle("/bad"));
    ADD_FAILURE() << "start_from_odom true with start_source tf was accepted";
  } catch (const iaco3d::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("conflicts with /bad/start_source = 'tf'"),
              std::string::npos)
        << e.what();
  }
  // One frame: frame_id = grid_frame allows no origin but zero.
  ros::param::del("/bad");
  ros::NodeHandle one("/bad");
  one.setParam("grid_frame", "map");
  XmlRpc::XmlRpcValue origin;
  origin[0] = 1.0, origin[1] = 0.0, origin[2] = 0.0;
  one.setParam("map_origin", origin);
  EXPECT_THROW(iaco3d::ros1::readParameters(one), iaco3d::InvalidInput);
  ros::param::del("/bad");
  ros::NodeHandle("/bad").setParam("ants", 1);  // valid alone, but IACO's exclusion needs two ants
  EXPECT_THROW(iaco3d::ros1::readParameters(ros::NodeHandle("/bad")), iaco3d::InvalidInput);
  ros::param::del("/bad");
}

// Issue 10 item 6: XmlRpc integers have 32 bits; the seed takes all 64 as a string of digits.
TEST(Parameters, TheSeedTakesAll64BitsAsAString) {
  ros::param::del("/seed_test");
  ros::NodeHandle nh("/seed_test");
  nh.setParam("seed", "18446744073709551615");  // 2^64 - 1, the largest allowed (issue 25)
  EXPECT_EQ(iaco3d::ros1::readParameters(nh).planner.colony.seed, 18446744073709551615ull);
  nh.setParam("seed", "4294967296");  // 2^32: beyond any XmlRpc integer
  EXPECT_EQ(iaco3d::ros1::readParameters(nh).planner.colony.seed, 4294967296ull);
  nh.setParam("seed", 42);  // a plain integer still works
  EXPECT_EQ(iaco3d::ros1::readParameters(nh).planner.colony.seed, 42u);
  ros::param::del("/seed_test");
}

TEST(Parameters, ThePresetComesFirstAndSingleParametersOverrideIt) {
  ros::param::del("/preset_test");
  ros::NodeHandle nh("/preset_test");
  nh.setParam("preset", "paper");
  iaco3d::ros1::Config c = iaco3d::ros1::readParameters(nh);
  iaco3d::PlannerOptions paper = iaco3d::paperPreset();

  iaco3d::ros1::Config expected;
  expected.preset = "paper";
  expected.planner = paper;
  EXPECT_EQ(flatten(c), flatten(expected));
  ASSERT_NE(paper.colony.q0, iaco3d::PlannerOptions().colony.q0)
      << "the presets do not differ in q0";
  // A single parameter overrides its option of the preset and leaves the others.
  nh.setParam("ants", 20);
  nh.setParam("max_pitch_deg", 30.0);
  c = iaco3d::ros1::readParameters(nh);
  EXPECT_EQ(c.planner.colony.ants, 20);
  EXPECT_EQ(c.planner.colony.q0, paper.colony.q0);
  EXPECT_EQ(c.planner.iaco.local_factor, paper.iaco.local_factor);
  EXPECT_EQ(c.refine.max_pitch_deg, 30.0);
  EXPECT_TRUE(iaco3d::ros1::unknownParameters(nh).empty());
  ros::param::del("/preset_test");
}

/// Runs a command, returns its exit status and its output (stdout and stderr).
int run(const std::string& cmd, std::string& output) {
  FILE* f = popen((cmd + " 2>&1").c_str(), "r");
  if (!f) return -1;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, f)) output.append(buf, n);
  const int rc = pclose(f);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(Parameters, TheNodeAndTheNodeletStopAtStartUpOnABadValue) {
  const std::string map = std::string(IACO3D_SOURCE_DIR) + "/data/a_flat_shelf_21x21.asc";
  for (const std::string& launcher :
       {std::string("rosrun iaco3d planner_node"),
        std::string("rosrun nodelet nodelet standalone iaco3d/PlannerNodelet")}) {
    SCOPED_TRACE(launcher);
    // A bad planner option, a bad preset and a bad refinement option.
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"_rho:=1.5", "/bad_planner/rho = 1.5 is out of range"},
        {"_preset:=fancy", "/bad_planner/preset = 'fancy' is not allowed: allowed paper, default"},
        {"_refine_rounds:=-1", "/bad_planner/refine_rounds = -1 is out of range"},
    };
    for (const auto& [arg, message] : cases) {
      SCOPED_TRACE(arg);
      ros::param::del("/bad_planner");  // rosrun's _name:= parameters outlive the node
      std::string out;
      const int rc =
          run("timeout 20 " + launcher + " __name:=bad_planner _map_file:=" + map + " " + arg, out);
      EXPECT_NE(rc, 0) << out;
      EXPECT_NE(rc, 124) << "still running after 20 s: " << out;
      EXPECT_NE(out.find(message), std::string::npos) << out;
      EXPECT_FALSE(ros::service::exists("/bad_planner/make_plan", false));
    }
    ros::param::del("/bad_planner");
  }
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "iaco3d_ros_tests");
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int rc = RUN_ALL_TESTS();
  spinner.stop();
  return rc;
}
