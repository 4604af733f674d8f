// iaco3d ROS front end — the planner nodelet (see planner_nodelet.hpp for the interface).
#include "planner_nodelet.hpp"

#include <diagnostic_msgs/KeyValue.h>
#include <tf2/exceptions.h>
#include <tf2_eigen/tf2_eigen.h>
#include <visualization_msgs/MarkerArray.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cassert>
#include <cstdio>
#include <pluginlib/class_list_macros.hpp>
#include <regex>

#include "../map_sources.hpp"
#include "cloud_conversion.hpp"
#include "elevation_message.hpp"
#include "iaco3d/request.hpp"
#include "map_loading.hpp"
#include "map_markers.hpp"
#ifdef IACO3D_HAVE_OCTOMAP_MSGS
#include "octomap_message.hpp"
#endif

namespace iaco3d::ros1 {
namespace {

/// Loads ~map_file through the map-source registry (map_loading.hpp) as the static map.
BaseMap loadStaticMap(const Config& c) {
  if (c.map_file.empty())
    throw InvalidInput(
        "parameter ~map_file is not set: give a bathymetry grid (.asc, or a raster "
        "GDAL reads) or an OctoMap (.bt/.ot)");
  return loadBaseMap(c, c.map_file);
}

/// The frames of REP 105 from the parameters: map_origin as given, else the map's corner;
/// ~grid_frame "auto" is the frame named for what the map's coordinates are (its source's
/// MapTraits::kFrame: "octomap" for a tree, its own frame; "utm" for a bathymetry grid, UTM
/// metres: GDAL reprojects a non-metric raster to UTM; see docs/ros.md for another CRS).
/// @throw InvalidInput for a non-zero ~map_origin when frame_id is the grid frame ~grid_frame
///        "auto" chose (parameters.cpp refuses it when both are given).
Frames framesOf(const NodeOptions& n, const BaseMap& m) {
  const std::string& source = m.source;
  const Vec3& corner = m.corner;
  Frames f;
  f.grid_frame = n.grid_frame == "auto" ? m.grid_frame : n.grid_frame;
  if (f.grid_frame == n.frame_id && !n.map_origin.empty() &&
      Vec3(n.map_origin[0], n.map_origin[1], n.map_origin[2]) != Vec3::Zero())
    throw InvalidInput("parameter ~map_origin must be [] or [0, 0, 0] when frame_id is '" +
                       n.frame_id + "', the grid frame ~grid_frame 'auto' chose for this " +
                       source + " map (the two frames are then one)");
  f.frame_id = n.frame_id;
  f.map_origin =
      n.map_origin.empty() ? corner : Vec3(n.map_origin[0], n.map_origin[1], n.map_origin[2]);
  if (f.grid_frame == f.frame_id) f.map_origin = Vec3::Zero();  // one frame (parameters.cpp)
  return f;
}

/// Why the segment a -> b may not be part of a delivered path, or "" when it may: the library's
/// one path validator (refine/validate.hpp: free under the map's check, within ~max_pitch_deg,
/// not turning tighter at a than min_turn_radius_m after `before`, the point ahead of a on the
/// path, if any). Positions in the message are in frame_id.
template <class Map>
std::string whySegmentRefused(const Map& map, const RefineOptions& ro, const Frames& f,
                              const Vec3* before, const Vec3& a, const Vec3& b) {
  const PathViolation v = PathValidator<Map>(map, PathLimits::of(ro)).whySegment(before, a, b);
  if (!v) return "";
  return "the segment " + detail::str(f.toOutput(a)) + " -> " + detail::str(f.toOutput(b)) +
         " (frame '" + f.frame_id + "') " + v.reason;
}

/// A request of the topics' worker: from `start` to `goal`, no tolerance, no overrides.
Request topicRequest(const Vec3& start, const GridPose& goal, const char* origin) {
  Request r;
  r.start = start, r.goal = goal.position, r.goal_orientation = goal.orientation;
  r.origin = origin;
  return r;
}

/// The length of the box the lattice's nodes span [m]: the largest useful snap tolerance.
double latticeDiagonal(const LatticeGeometry& g) {
  return (g.spacing.array() * (g.shape - 1).cast<double>().array()).matrix().norm();
}

/// make_plan's or plan_path's tolerance [m], checked: finite, >= 0 and at most the lattice's
/// diagonal. @throw InvalidInput naming the value and the allowed range.
double checkTolerance(double tolerance, const LatticeGeometry& g) {
  const double diag = latticeDiagonal(g);
  if (!(tolerance >= 0) || !(tolerance <= diag))
    throw InvalidInput("tolerance " + detail::str(tolerance) + " m is not allowed: allowed 0 .. " +
                       detail::str(diag) + " m (the diagonal of the lattice)");
  return tolerance;
}

/// An input pose's orientation as move_base checks it: refused when a component is NaN or
/// infinite or its length is below 1e-6 (e.g. the all-zero default of a message), normalised
/// otherwise (a non-unit quaternion is accepted as the rotation it stands for).
/// @throw InvalidInput naming the quaternion.
Eigen::Quaterniond checkedOrientation(const geometry_msgs::Quaternion& q, const char* what) {
  const Eigen::Quaterniond e(q.w, q.x, q.y, q.z);
  const auto text = [&] {
    return std::string(what) + " orientation (x, y, z, w) = (" + detail::str(q.x) + ", " +
           detail::str(q.y) + ", " + detail::str(q.z) + ", " + detail::str(q.w) + ")";
  };
  if (!e.coeffs().allFinite()) throw InvalidInput(text() + " is not finite");
  if (!(e.norm() >= 1e-6))
    throw InvalidInput(text() + " has length " + detail::str(e.norm()) +
                       ", below 1e-6: give a unit quaternion (w = 1 for no rotation)");
  return e.normalized();
}

geometry_msgs::Quaternion toMessage(const Eigen::Quaterniond& e) {
  geometry_msgs::Quaternion q;
  q.x = e.x(), q.y = e.y(), q.z = e.z(), q.w = e.w();
  return q;
}

geometry_msgs::Quaternion alongDirection(const Vec3& d) {
  geometry_msgs::Quaternion q;
  q.w = 1;
  if (!(d.norm() > 0)) return q;
  // yaw about z, then pitch about the new y (positive pitch = nose down, REP 103): x → d.
  const double yaw = std::atan2(d.y(), d.x()), pitch = -std::atan2(d.z(), std::hypot(d.x(), d.y()));
  const Eigen::Quaterniond e = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY());
  q.x = e.x(), q.y = e.y(), q.z = e.z(), q.w = e.w();
  return q;
}

/// plan_path's per-request overrides, checked, into r: "" when allowed (a time limit > 0, an
/// objective, a speed > 0), else why not, naming the field, its value and what is allowed.
std::string checkOverrides(const iaco3d::PlanPathGoal& g, Request& r) {
  if (!(g.time_limit_s >= 0))
    return "time_limit_s = " + detail::str(g.time_limit_s) +
           " is not allowed: allowed 0 (the node's time_limit) or seconds > 0 (inf: no limit)";
  r.time_limit_s = g.time_limit_s;
  std::string names;
  FieldInfo speed{};
  VehicleOptions().visit([&](const auto& value, const FieldInfo& f) {
    using T = std::decay_t<decltype(value)>;
    if constexpr (std::is_same_v<T, Objective>) {
      for (std::size_t i = 0; i < f.choices.size(); ++i) {
        names += std::string(i ? ", " : "") + f.choices[i];
        if (g.objective == f.choices[i]) r.objective = Objective(i);
      }
    }
    if (std::string(f.name) == "speed_mps") speed = f;
  });
  if (!g.objective.empty() && !r.objective)
    return "objective '" + detail::printable(g.objective) +
           "' is not allowed: allowed '' (the node's ~objective), " + names;
  if (g.speed_mps != 0 && !(g.speed_mps >= speed.min && g.speed_mps <= speed.max))
    return "speed_mps = " + detail::str(g.speed_mps) + " is not allowed: allowed 0 (the node's " +
           "~speed_mps) or " + yamlNumber(speed.min) + " .. " + yamlNumber(speed.max) + " m/s";
  r.speed_mps = g.speed_mps;
  return "";
}

/// A stamp `s` seconds after t (to the nanosecond: an ETA of 0 is t itself), or t when that is
/// not a ros::Time (negative, or beyond its 32-bit seconds).
ros::Time after(const ros::Time& t, double s) {
  if (!(s >= 0 && s < 2147483647.0 && t.toSec() + s < 4294967295.0)) return t;
  try {
    return t + ros::Duration(s);
  } catch (const std::exception&) {  // ros::Time arithmetic out of range
    return t;
  }
}

/// The map's CRS ("" for a tree or a grid that states none): lon/lat currents go into it.
std::string crsOf(const AnySourceMap& m) {
  if (const auto* b = std::get_if<BathymetryMap>(&m)) return b->grid().crs;
  return "";
}

/// The box the lattice's nodes span [m].
std::pair<Vec3, Vec3> nodeBox(const LatticeGeometry& g) {
  return {g.origin, g.position(g.shape - 1)};
}

/// One line on a current field for the log, ~load_currents and ~status.
std::string describeCurrents(const CurrentsFile& f, const std::string& file) {
  const GridCurrents& c = f.field;
  return "currents '" + file + "': " + std::to_string(c.sampleCount()) + " samples (" +
         std::to_string(f.fill_values) + " fill values: no information), up to " +
         detail::str(c.maxSpeed()) + " m/s, " +
         (c.steady() ? std::string("steady")
                     : "time-varying over " + detail::str(c.bounds().t_hi - c.bounds().t_lo) +
                           " s from " + f.time_origin) +
         (f.crs.empty() ? "" : ", CRS " + f.crs);
}

/// The PlanPath result's outcome code of a status name (Outcome::status).
std::uint32_t outcomeCode(const std::string& status) {
  using R = iaco3d::PlanPathResult;
  static const std::pair<RequestStatus, std::uint32_t> kCodes[] = {
      {RequestStatus::kSuccess, R::SUCCESS},
      {RequestStatus::kTimedOut, R::TIMED_OUT},
      {RequestStatus::kCancelled, R::CANCELLED},
      {RequestStatus::kNoPath, R::NO_PATH},
      {RequestStatus::kLimitsUnmet, R::LIMITS_UNMET},
      {RequestStatus::kInvalidStart, R::INVALID_START},
      {RequestStatus::kInvalidGoal, R::INVALID_GOAL},
      {RequestStatus::kInvalidRequest, R::INVALID_REQUEST}};
  for (const auto& [s, code] : kCodes)
    if (status == toString(s)) return code;
  return R::INTERNAL_ERROR;  // "error": an exception inside the planner (e.g. out of memory)
}

diagnostic_msgs::KeyValue kv(const std::string& k, const std::string& v) {
  diagnostic_msgs::KeyValue x;
  x.key = k;
  x.value = v;
  return x;
}

geometry_msgs::Point point(const Vec3& v) {
  geometry_msgs::Point p;
  p.x = v.x(), p.y = v.y(), p.z = v.z();
  return p;
}

}  // namespace

PlannerNodelet::~PlannerNodelet() {
  stop_ = true;  // first: a running plan (worker, service, action) stops at its next iteration
  ++generation_;
  wake_.notify_all();
  if (planPath_) planPath_->shutdown();  // joins the action's execute thread
  if (topicSpinner_) topicSpinner_->stop();
  if (serviceSpinner_) serviceSpinner_->stop();
  if (loadMapSpinner_) loadMapSpinner_->stop();
  if (actionSpinner_) actionSpinner_->stop();
  if (worker_.joinable()) worker_.join();
}

void PlannerNodelet::onInit() {
  nh_ = getNodeHandle();
  pnh_ = getPrivateNodeHandle();
  try {
    cfg_ = readParameters(pnh_);
    BaseMap m = loadStaticMap(cfg_);
    base_ = m.map, baseLattice_ = std::move(m.lattice), mapFile_ = m.file, mapSource_ = m.source;
    source_ = m.typed;
    // The frames are fixed at start-up: a map loaded later (~load_map) keeps this map_origin,
    // so the local frame never jumps under a running vehicle.
    frames_ = framesOf(cfg_.node, m);
    world_ = buildWorld({});
    if (!cfg_.currents_file.empty()) {  // a bad file stops the node, as a bad map does
      currents_ = readCurrentsFile(cfg_.currents_file);
      currentsFile_ = cfg_.currents_file;
      NODELET_INFO("%s", describeCurrents(*currents_, currentsFile_).c_str());
      // ~depart (ISO 8601 or seconds) with this field's time origin: a bad one stops the node
      if (const std::optional<double> t = departOf(*currents_, currentsFile_)) {
        cfg_.vehicle.depart_s = *t;
        NODELET_INFO("~depart: leaving %s s after the field's time origin", yamlNumber(*t).c_str());
      }
    }
  } catch (const std::exception& e) {
    // A bad parameter or map stops the node at start-up (the loader reports the failure).
    NODELET_FATAL("iaco3d planner cannot start: %s", e.what());
    throw;
  }
  for (const std::string& p : unknownParameters(pnh_))
    NODELET_WARN("unknown parameter %s is ignored (see config/iaco3d.yaml for the known ones)",
                 p.c_str());

  tf_ = std::make_unique<tf2_ros::Buffer>();
  tfListener_ = std::make_unique<tf2_ros::TransformListener>(*tf_, nh_, true);
  publishFrames();
  planPub_ = pnh_.advertise<nav_msgs::Path>("plan", 1, true);
  markerPub_ = pnh_.advertise<visualization_msgs::MarkerArray>("markers", 1, true);
  mapMarkerPub_ = pnh_.advertise<visualization_msgs::MarkerArray>("map_markers", 1, true);
  currentMarkerPub_ = pnh_.advertise<visualization_msgs::MarkerArray>("current_markers", 1, true);
  statusPub_ = pnh_.advertise<diagnostic_msgs::DiagnosticStatus>("status", 20, true);
  boundsPub_ = pnh_.advertise<iaco3d::MapBounds>("map_bounds", 1, true);
  boundsPub_.publish(currentBounds());
  diagnostics_ = std::make_unique<PlannerDiagnostics>(nh_, pnh_, getName());
  reconfigure_ = std::make_unique<ReconfigureServer>(
      pnh_, LiveOptions{cfg_.planner, cfg_.refine, cfg_.vehicle},
      [this](const LiveOptions& o) { applyLiveOptions(o); },
      [this](const std::string& m) {
        publishRejection("invalid_parameter", m, "set_parameters", false);
      });

  publishMapMarkers();  // the seabed (or voxels) and the lattice box, at once
  publishCurrentMarkers();
  publishMarkers(*world_, nullptr);
  worker_ = std::thread([this] {
    while (!stop_) guarded("the planning worker", [this] { workerLoop(); });
  });

  servicePnh_ = pnh_;
  servicePnh_.setCallbackQueue(&serviceQueue_);
  planSrv_ = servicePnh_.advertiseService<nav_msgs::GetPlan::Request, nav_msgs::GetPlan::Response>(
      "make_plan", [this](nav_msgs::GetPlan::Request& req, nav_msgs::GetPlan::Response& res) {
        res.plan = toPath({}, ros::Time::now());  // an empty plan unless onMakePlan completes
        guarded("~make_plan", [&] { onMakePlan(req, res); });
        return true;
      });
  serviceSpinner_ = std::make_unique<ros::AsyncSpinner>(1, &serviceQueue_);
  serviceSpinner_->start();

  // ~load_map on a queue and thread of its own: make_plan answers while a map loads.
  loadMapPnh_ = pnh_;
  loadMapPnh_.setCallbackQueue(&loadMapQueue_);
  loadMapSrv_ = loadMapPnh_.advertiseService<iaco3d::LoadMap::Request, iaco3d::LoadMap::Response>(
      "load_map", [this](iaco3d::LoadMap::Request& req, iaco3d::LoadMap::Response& res) {
        res.success = false;
        guarded("~load_map", [&] { onLoadMap(req, res); });
        return true;
      });
  // ~load_currents on the same queue: a large field is read beside planning; it and the maps
  // are installed one at a time.
  loadCurrentsSrv_ =
      loadMapPnh_.advertiseService<iaco3d::LoadCurrents::Request, iaco3d::LoadCurrents::Response>(
          "load_currents",
          [this](iaco3d::LoadCurrents::Request& req, iaco3d::LoadCurrents::Response& res) {
            res.success = false;
            res.message = "~load_currents failed: see ~status";
            guarded("~load_currents", [&] { onLoadCurrents(req, res); });
            return true;
          });
#ifdef IACO3D_HAVE_OCTOMAP_MSGS
  // Maps from topics go through load_map's queue: built beside planning, swapped in whole.
  octomapSub_ = loadMapPnh_.subscribe<octomap_msgs::Octomap>(
      "octomap", 1, [this](const octomap_msgs::Octomap::ConstPtr& m) {
        guarded("~octomap", [&] { onOctomap(m); });
      });
#endif
  elevationSub_ = loadMapPnh_.subscribe<sensor_msgs::Image>(
      "elevation", 1, [this](const sensor_msgs::Image::ConstPtr& m) {
        guarded("~elevation", [&] { onElevation(m); });
      });
  elevationInfoSub_ = loadMapPnh_.subscribe<nav_msgs::MapMetaData>(
      "elevation_info", 1,
      [this](const nav_msgs::MapMetaData::ConstPtr& m) { elevationInfo_ = *m; });
  loadMapSpinner_ = std::make_unique<ros::AsyncSpinner>(1, &loadMapQueue_);
  loadMapSpinner_->start();

  // ~plan_path: the action server plans in its own execute thread; its goal and cancel topics
  // go through a queue of their own, so a cancel reaches the running plan at once.
  actionPnh_ = pnh_;
  actionPnh_.setCallbackQueue(&actionQueue_);
  planPath_ = std::make_unique<actionlib::SimpleActionServer<iaco3d::PlanPathAction>>(
      actionPnh_, "plan_path",
      [this](const iaco3d::PlanPathGoalConstPtr& g) {
        guarded("~plan_path", [&] { onPlanPath(g); });
        if (planPath_->isActive()) {  // onPlanPath threw before it could answer
          iaco3d::PlanPathResult res;
          res.outcome = iaco3d::PlanPathResult::INTERNAL_ERROR;
          res.status = "error";
          res.message = "~plan_path failed: see ~status";
          planPath_->setAborted(res, res.message);
        }
      },
      false);
  planPath_->registerPreemptCallback([this] { planPathCancel_ = true; });
  planPath_->start();
  actionSpinner_ = std::make_unique<ros::AsyncSpinner>(1, &actionQueue_);
  actionSpinner_->start();

  topicPnh_ = pnh_;
  topicPnh_.setCallbackQueue(&topicQueue_);
  // Every callback runs under guarded(): one odd message never takes the manager down.
  using Pose = geometry_msgs::PoseStamped;
  startSub_ = topicPnh_.subscribe<Pose>(
      "start", 1, [this](const Pose::ConstPtr& m) { guarded("~start", [&] { onStart(m); }); });
  goalSub_ = topicPnh_.subscribe<Pose>(
      "goal", 1, [this](const Pose::ConstPtr& m) { guarded("~goal", [&] { onGoal(m); }); });
  cloudSub_ = topicPnh_.subscribe<sensor_msgs::PointCloud2>(
      "cloud_in", 1, [this](const sensor_msgs::PointCloud2::ConstPtr& m) {
        guarded("~cloud_in", [&] { onCloud(m); });
      });
  const StartSource source = cfg_.node.start_source;
  if (source == StartSource::kAuto || source == StartSource::kOdom)
    odomSub_ = topicPnh_.subscribe<nav_msgs::Odometry>(
        "odom", 1,
        [this](const nav_msgs::Odometry::ConstPtr& m) { guarded("~odom", [&] { onOdom(m); }); });
  if (cfg_.node.replan_period_s > 0)
    replanTimer_ = topicPnh_.createTimer(
        ros::Duration(cfg_.node.replan_period_s),
        [this](const ros::TimerEvent&) { guarded("~replan_period_s", [&] { onReplanTimer(); }); });
  topicSpinner_ = std::make_unique<ros::AsyncSpinner>(1, &topicQueue_);
  topicSpinner_->start();

  const auto& g = baseLattice_.geometry();
  const std::string tfStart = "tf " + cfg_.node.robot_frame + " -> " + frames().grid_frame;
  const std::string from =
      source == StartSource::kTopic  ? startSub_.getTopic()
      : source == StartSource::kOdom ? odomSub_.getTopic()
      : source == StartSource::kTf
          ? tfStart
          : startSub_.getTopic() + ", else " + odomSub_.getTopic() + ", else " + tfStart;
  NODELET_INFO(
      "iaco3d planner ready: %s, %s lattice %dx%dx%d (spacing %.6g x %.6g x %.6g m) in "
      "grid frame '%s', outputs in frame '%s' (origin %s in '%s'), goals on %s, start from %s",
      toString(cfg_.planner.algorithm), cfg_.map_file.c_str(), g.shape[0], g.shape[1], g.shape[2],
      g.spacing.x(), g.spacing.y(), g.spacing.z(), frames().grid_frame.c_str(),
      frames().frame_id.c_str(), detail::str(frames().map_origin).c_str(),
      frames().grid_frame.c_str(), goalSub_.getTopic().c_str(), from.c_str());
}

void PlannerNodelet::publishFrames() {
  const Frames f = frames();
  if (f.grid_frame == f.frame_id) return;  // one frame: nothing to publish
  if (!staticTf_) staticTf_ = std::make_unique<tf2_ros::StaticTransformBroadcaster>();
  geometry_msgs::TransformStamped t;
  t.header.stamp = ros::Time::now();
  t.header.frame_id = f.grid_frame;
  t.child_frame_id = f.frame_id;
  t.transform.translation.x = f.map_origin.x();
  t.transform.translation.y = f.map_origin.y();
  t.transform.translation.z = f.map_origin.z();
  t.transform.rotation.w = 1;  // frame_id's axes are grid_frame's
  staticTf_->sendTransform(t);
}

std::shared_ptr<const World> PlannerNodelet::buildWorld(std::vector<Vec3> obstacles) const {
  auto w = std::make_shared<World>();
  w->base = base_;
  const LatticeGeometry& g = baseLattice_.geometry();
  const Vec3 half = g.spacing / 2 + Vec3::Constant(cfg_.node.cloud_clearance);
  w->map = std::make_shared<const ObstacleMap<AnyMap>>(base_, std::move(obstacles), half);
  // The static map's feasibility, minus the nodes inside an obstacle box: only the nodes near
  // each point are asked, and they get exactly w->map->isFree (as Lattice::fromMap would).
  w->lattice = baseLattice_;
  FeasibilityTensor& F = w->lattice.feasibility();
  for (const Vec3& o : w->map->points()) {
    Index3 lo, hi;
    for (int a = 0; a < 3; ++a) {
      const double f0 = (o[a] - half[a] - g.origin[a]) / g.spacing[a];
      const double f1 = (o[a] + half[a] - g.origin[a]) / g.spacing[a];
      if (f1 < -1 || f0 > g.shape[a])
        lo[a] = 1, hi[a] = 0;  // no node near this point
      else
        lo[a] = int(std::max(0.0, std::floor(f0) - 1)),
        hi[a] = int(std::min(double(g.shape[a] - 1), std::ceil(f1) + 1));
    }
    for (int k = lo[2]; k <= hi[2]; ++k)
      for (int j = lo[1]; j <= hi[1]; ++j)
        for (int i = lo[0]; i <= hi[0]; ++i)
          if (F(i, j, k) && !w->map->isFree(g.position(Index3(i, j, k)))) F(i, j, k) = 0;
  }
  return w;
}

void PlannerNodelet::guarded(const char* callback, const std::function<void()>& body) noexcept {
  std::string what;
  try {
    body();
    return;
  } catch (const std::exception& e) {
    what = e.what();
  } catch (...) {
    what = "an unknown exception";
  }
  try {
    publishRejection("error", std::string(callback) + " failed: " + what, callback, false);
  } catch (...) {  // even the report failed (e.g. out of memory): the log is all that is left
    NODELET_ERROR("%s failed: %s (and its status could not be published)", callback, what.c_str());
  }
}

// --- inputs -------------------------------------------------------------------------------------

Eigen::Isometry3d PlannerNodelet::lookup(const std::string& frameIn, const ros::Time& stamp,
                                         const char* what) const {
  std::string frame = frameIn;
  if (!frame.empty() && frame[0] == '/') frame.erase(0, 1);
  if (frame == frames().grid_frame) return Eigen::Isometry3d::Identity();
  if (frame.empty() || frame == frames().frame_id)  // exact, without a round trip through tf2
    return Eigen::Isometry3d(Eigen::Translation3d(frames().map_origin));
  try {
    const auto t = tf_->lookupTransform(frames().grid_frame, frame, stamp,
                                        ros::Duration(cfg_.node.transform_timeout));
    return tf2::transformToEigen(t);
  } catch (const std::exception& e) {
    // tf2::TransformException, and std::runtime_error from ros::Time/Duration arithmetic on a
    // stamp far from now (e.g. "Duration is out of dual 32-bit range" for secs = 4294967295).
    throw InvalidInput(std::string(what) + " is in frame '" + frame + "' at stamp " +
                       std::to_string(stamp.sec) + "." + std::to_string(stamp.nsec) +
                       ", which cannot be transformed into the grid frame '" + frames().grid_frame +
                       "' (the planner's; the output frame is '" + frames().frame_id +
                       "'): " + e.what());
  }
}

GridPose PlannerNodelet::toPlanningFrame(const std::string& frame, const ros::Time& stamp,
                                         const geometry_msgs::Pose& pose, const char* what) const {
  const Eigen::Quaterniond q = checkedOrientation(pose.orientation, what);
  const Vec3 v(pose.position.x, pose.position.y, pose.position.z);
  if (!v.allFinite())
    throw InvalidInput(std::string(what) + " " + detail::str(v) + " is not a finite position");
  const Eigen::Isometry3d T = lookup(frame, stamp, what);
  return GridPose{T * v, Eigen::Quaterniond(T.linear() * q.toRotationMatrix()).normalized()};
}

GridPose PlannerNodelet::robotPose(const char* what) const {
  const std::string& robot = cfg_.node.robot_frame;
  try {
    const auto t = tf_->lookupTransform(frames().grid_frame, robot, ros::Time(0),
                                        ros::Duration(cfg_.node.transform_timeout));
    const Eigen::Isometry3d T = tf2::transformToEigen(t);
    return GridPose{T.translation(), Eigen::Quaterniond(T.linear()).normalized()};
  } catch (const std::exception& e) {
    throw InvalidInput(std::string(what) + " from tf: the robot's pose, robot_frame '" + robot +
                       "' -> grid_frame '" + frames().grid_frame + "' at the latest time (waited " +
                       detail::str(cfg_.node.transform_timeout) +
                       " s), is not available: " + e.what());
  }
}

std::optional<Vec3> PlannerNodelet::currentStart(std::string& why) const {
  const StartSource source = cfg_.node.start_source;
  std::optional<Vec3> start, odom;
  {
    std::lock_guard<std::mutex> lk(mutex_);
    start = start_, odom = odomStart_;
  }
  const bool topic = source == StartSource::kAuto || source == StartSource::kTopic;
  const bool odometry = source == StartSource::kAuto || source == StartSource::kOdom;
  if (topic && start) return start;
  if (odometry && odom) return odom;
  std::string none;
  if (topic) none = "no start received yet on " + startSub_.getTopic();
  if (odometry)
    none += (none.empty() ? "no" : " nor") + std::string(" odometry on ") + odomSub_.getTopic();
  if (source == StartSource::kAuto || source == StartSource::kTf) {
    try {
      return robotPose("the start").position;
    } catch (const InvalidInput& e) {
      why = none.empty() ? e.what() : none + ", and " + e.what();
      return std::nullopt;
    }
  }
  why = none;
  return std::nullopt;
}

void PlannerNodelet::onStart(const geometry_msgs::PoseStamped::ConstPtr& msg) {
  Vec3 s;
  try {
    s = toPlanningFrame(msg->header.frame_id, msg->header.stamp, msg->pose, "start").position;
  } catch (const InvalidInput& e) {  // the last good start stays
    publishRejection("invalid_start", e.what() + std::string("; the last good start is kept"),
                     "start");
    return;
  }
  std::optional<GridPose> goal;
  {
    std::lock_guard<std::mutex> lk(mutex_);
    start_ = s;
    goal = goal_;
  }
  // A new start replans the current goal (a start published after its goal is not lost).
  const StartSource source = cfg_.node.start_source;
  if (goal && (source == StartSource::kAuto || source == StartSource::kTopic))
    submit(topicRequest(s, *goal, "start"));
}

void PlannerNodelet::onOdom(const nav_msgs::Odometry::ConstPtr& msg) {
  try {
    const Vec3 s =
        toPlanningFrame(msg->header.frame_id, msg->header.stamp, msg->pose.pose, "odom").position;
    std::lock_guard<std::mutex> lk(mutex_);
    odomStart_ = s;
  } catch (const InvalidInput& e) {
    NODELET_WARN_THROTTLE(5, "ignoring ~odom: %s", e.what());
  }
}

void PlannerNodelet::onGoal(const geometry_msgs::PoseStamped::ConstPtr& msg) {
  GridPose g;
  try {
    g = toPlanningFrame(msg->header.frame_id, msg->header.stamp, msg->pose, "goal");
  } catch (const InvalidInput& e) {
    {
      std::lock_guard<std::mutex> lk(mutex_);
      goal_.reset();
    }
    publishRejection("invalid_goal", e.what(), "goal");
    return;
  }
  {
    std::lock_guard<std::mutex> lk(mutex_);
    goal_ = g;
  }
  std::string why;
  const std::optional<Vec3> s = currentStart(why);
  if (!s) {
    publishRejection("invalid_start", why, "goal");
    return;
  }
  Request r = topicRequest(*s, g, "goal");
  r.goal_seq = std::to_string(msg->header.seq);
  submit(r);
}

void PlannerNodelet::onCloud(const sensor_msgs::PointCloud2::ConstPtr& msg) {
  std::vector<Vec3> pts;
  try {
    pts = cloudToPoints(*msg, lookup(msg->header.frame_id, msg->header.stamp, "cloud"));
  } catch (const std::exception& e) {  // a bad layout, or no transform
    publishRejection("invalid_cloud", e.what(), "cloud", false);
    return;
  }
  NODELET_INFO("~cloud_in: %zu obstacle points; rebuilding the lattice", pts.size());
  std::lock_guard<std::mutex> lk(mutex_);
  pendingCloud_ = std::move(pts);
  // The running plan's map is stale. With replan_on_every_cloud it is cancelled at once; else it
  // finishes, and the worker then checks its path against the new obstacles.
  if (cfg_.node.replan_on_every_cloud) ++generation_;
  wake_.notify_one();
}

// --- the worker ---------------------------------------------------------------------------------

void PlannerNodelet::submit(const Request& r) {
  std::lock_guard<std::mutex> lk(mutex_);
  pending_ = r;   // replaces an unstarted request: the mailbox holds one
  ++generation_;  // and cancels the running plan at its next iteration
  wake_.notify_one();
}

std::string PlannerNodelet::whyPathBlocked(const World& w, const std::vector<Vec3>& p,
                                           const Vec3& from) const {
  if (p.size() < 2) return p.empty() || w.map->isFree(p[0]) ? "" : w.map->whyNotFree(p[0]);
  // The segment nearest `from`: the vehicle is on it (or near it); check from there on.
  std::size_t first = 0;
  double best = kInf;
  for (std::size_t n = 0; n + 1 < p.size(); ++n) {
    const Vec3 d = p[n + 1] - p[n];
    const double t =
        d.squaredNorm() > 0 ? std::clamp((from - p[n]).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0;
    const double dist = (p[n] + t * d - from).norm();
    if (dist < best) best = dist, first = n;
  }
  RefineOptions ro;  // the map's check only: the pitch and the turns of the path did not change
  const Frames f = frames();
  for (std::size_t n = first; n + 1 < p.size(); ++n) {
    const std::string why = whySegmentRefused(*w.map, ro, f, nullptr, p[n], p[n + 1]);
    if (!why.empty()) return why;
  }
  return "";
}

void PlannerNodelet::onReplanTimer() {
  std::optional<GridPose> goal;
  {
    std::lock_guard<std::mutex> lk(mutex_);
    if (pending_ || busy_) return;  // a plan is on its way: this period is skipped
    goal = goal_;
  }
  if (!goal) return;
  std::string why;
  const std::optional<Vec3> s = currentStart(why);  // tf may wait
  if (!s) return;
  Request r = topicRequest(*s, *goal, "replan");
  r.reason = "replanned: replan_period_s " + detail::str(cfg_.node.replan_period_s) +
             " s from the current start " + detail::str(frames().toOutput(*s));
  std::lock_guard<std::mutex> lk(mutex_);
  if (pending_ || busy_) return;
  pending_ = r;  // no generation bump: nothing runs to cancel
  wake_.notify_one();
}

void PlannerNodelet::cancelAll() {
  std::lock_guard<std::mutex> lk(mutex_);
  pending_.reset();
  ++generation_;
}

void PlannerNodelet::workerLoop() {
  for (;;) {
    std::unique_lock<std::mutex> lk(mutex_);
    wake_.wait(lk, [this] { return stop_ || pending_ || pendingCloud_; });
    if (stop_) return;
    if (pendingCloud_) {
      std::vector<Vec3> pts = std::move(*pendingCloud_);
      pendingCloud_.reset();
      lk.unlock();
      std::shared_ptr<const World> w;
      try {
        std::lock_guard<std::mutex> ml(mapMutex_);  // ~load_map may replace the map meanwhile
        w = buildWorld(std::move(pts));
      } catch (const std::exception& e) {
        NODELET_ERROR("cannot apply ~cloud_in: %s", e.what());
        continue;
      }
      lk.lock();
      world_ = w;
      const std::optional<GridPose> goal = goal_;
      lk.unlock();
      std::string why;
      const std::optional<Vec3> s = goal ? currentStart(why) : std::nullopt;  // tf may wait
      std::vector<Vec3> path;
      {
        std::lock_guard<std::mutex> pl(publishMutex_);
        path = lastGridPath_;
      }
      // Replan when asked to on every cloud, when there is no path to keep, or when the cloud
      // blocks the rest of it (from the start's nearest point on); else the path stays.
      std::string reason;
      if (goal && s) {
        if (cfg_.node.replan_on_every_cloud)
          reason = "replanned: a new ~cloud_in (replan_on_every_cloud)";
        else if (path.empty())
          reason = "replanned: a new ~cloud_in, and no path was published";
        else if (const std::string blocked = whyPathBlocked(*w, path, *s); !blocked.empty())
          reason = "replanned: the new ~cloud_in blocks the path: " + blocked;
      }
      lk.lock();
      if (!reason.empty() && !pending_) {
        pending_ = topicRequest(*s, *goal, "cloud");
        pending_->reason = reason;
        ++generation_;  // a plan on the old obstacles is stale
      }
      lk.unlock();
      if (reason.empty() && goal) NODELET_DEBUG("~cloud_in leaves the path valid: no replan");
      std::lock_guard<std::mutex> pl(publishMutex_);
      publishMarkers(*w, &lastPath_);
      continue;
    }
    const Request r = *pending_;
    pending_.reset();
    const std::uint64_t gen = generation_;
    const std::shared_ptr<const World> w = world_;
    busy_ = true;  // with the world taken: installMap sees a plan on the old map as running
    lk.unlock();
    Outcome o = solveSafely(*w, r, [this, gen] { return !stop_ && generation_ == gen; });
    busy_ = false;
    if (!r.reason.empty()) o.message = o.message.empty() ? r.reason : r.reason + "; " + o.message;
    std::lock_guard<std::mutex> pl(publishMutex_);
    if (stop_ || generation_ != gen) continue;  // superseded: the newer request will publish
    // A replan that gives the path already published leaves ~plan alone (no republication).
    const bool same =
        (r.origin == "replan" || r.origin == "cloud") && !o.path.empty() && o.path == lastGridPath_;
    if (same) o.message += o.message.empty() ? "path unchanged" : "; path unchanged";
    publish(o, r, !same);
    if (!same) publishMarkers(*w, &lastPath_);
  }
}

namespace {

/// A delivered path's motion (RunOutcome::motion) as the travel the node stamps and colours the
/// poses by: time, energy, the ETA and the wait of each pose, each segment's water speed.
PathTravel travelOf(const PathMotion& m) {
  PathTravel t;
  t.feasible = m.feasible;
  t.time_s = m.travel_time_s;
  t.energy_j = m.energy_j;
  t.eta_s = m.eta_s;
  t.wait_s = m.wait_s;
  if (!m.water_speed_mps.empty())
    t.water_speed_mps.assign(m.water_speed_mps.begin(), m.water_speed_mps.end() - 1);
  return t;
}

}  // namespace

Outcome PlannerNodelet::solve(const World& w, const Request& r,
                              const std::function<bool()>& keepGoing,
                              const ProgressCallback& progress) const {
  // make_plan's tolerance applies to both ends (checkTolerance bounds it by the lattice).
  PlanRequest request{Endpoint::at(r.start, r.tolerance), Endpoint::at(r.goal, r.tolerance), 1,
                      nullptr};
  Outcome o;
  RequestOptions options;
  std::shared_ptr<const CurrentsFile> currents;
  bool fault;
  {
    std::lock_guard<std::mutex> lk(mutex_);  // dynamic_reconfigure may change them
    options = RequestOptions{cfg_.planner, cfg_.refine, cfg_.vehicle};
    currents = currents_;
    fault = cfg_.test_inject_fault;
  }
  if (r.time_limit_s > 0) options.planner.time_limit_s = r.time_limit_s;  // plan_path
  if (r.objective) options.vehicle.objective = *r.objective;
  if (r.speed_mps > 0) {  // ~speed_min_mps is capped at the requested speed
    options.vehicle.speed_mps = r.speed_mps;
    options.vehicle.speed_min_mps = std::min(options.vehicle.speed_min_mps, r.speed_mps);
  }
  if (fault)  // tests only: the planner's fault path (status "error", INTERNAL_ERROR)
    throw std::runtime_error(
        "a fault injected inside the planner: ~test_inject_fault is true (tests only)");
  try {  // the overrides against the node's other vehicle options (e.g. energy with no power)
    VehicleOptions v = options.vehicle;
    v.validate();
  } catch (const InvalidInput& e) {
    o.status = toString(RequestStatus::kInvalidRequest);
    o.message = e.what();
    return o;
  }
  const Objective objective = options.vehicle.effective(bool(currents));
  if (!currents && objective != Objective::kLength) {
    o.status = toString(RequestStatus::kInvalidRequest);
    o.message = std::string("objective '") + toString(objective) +
                "' needs an ocean current field, and none is loaded: load one with "
                "~currents_file or ~load_currents, or plan for auto or length";
    return o;
  }
  if (currents) {
    const auto [lo, hi] = nodeBox(w.lattice.geometry());
    try {  // a map loaded after the field may reach beyond it
      const double t0 = options.vehicle.depart_s;  // and the departure sweep's window
      const double t1 = t0 + (options.vehicle.depart_window_s > 0 &&
                                      options.vehicle.effective(true) != Objective::kLength
                                  ? options.vehicle.depart_window_s
                                  : 0);
      requireCurrentCoverage(currents->field, lo, hi, t0, t1, currents->field.outside(),
                             "current field");
    } catch (const InvalidInput& e) {
      o.status = toString(RequestStatus::kInvalidRequest);
      o.message = e.what();
      return o;
    }
    request.currents = std::shared_ptr<const GridCurrents>(currents, &currents->field);
  }
  const PlannerDiagnostics::Scope running(diagnostics_.get(), r.origin);
  o.plan = planRequest(*w.map, w.lattice, request, options,
                       Termination([keepGoing] { return !keepGoing(); }, kInf),
                       [this, &progress](const Progress& p) {
                         diagnostics_->progress(p);
                         if (progress) progress(p);
                       });
  o.status = toString(o.plan.status);
  o.message = o.plan.message;
  // The core's messages give positions in grid_frame, the coordinates it plans in: say so.
  static const std::regex kPosition(R"(\(-?[0-9][^,()]*, -?[0-9][^,()]*, -?[0-9][^,()]*\))");
  if (std::regex_search(o.message, kPosition) && frames().grid_frame != frames().frame_id)
    o.message += " [positions in grid frame '" + frames().grid_frame + "' = frame '" +
                 frames().frame_id + "' + " + detail::str(frames().map_origin) + "]";
  choosePath(o);  // the core joined the exact ends (refine/ends.hpp) or says why not
  if (currents && o.plan.currents) {  // issue 21: with a departure sweep, the chosen departure
    o.depart_shift_s = o.plan.currents->depart_s - options.vehicle.depart_s;
    options.vehicle.depart_s = o.plan.currents->depart_s;
  }
  if (currents && !o.path.empty()) {  // the ETA of every pose through the field
    o.currents = currents, o.vehicle = options.vehicle;
    const RunOutcome* run = o.run();
    // the delivered path's motion, as the request computed it (RunOutcome::motion, waits and
    // all); the raw lattice path (publish_raw_path) is travelled here
    const std::vector<Vec3>* delivered = run ? o.plan.deliveredPath(*run) : nullptr;
    if (delivered && *delivered == o.path && run->motion)
      o.travel = travelOf(*run->motion);
    else
      o.travel = travelAlong(TravelCost<GridCurrents>(currents->field, options.vehicle), o.path,
                             options.vehicle.depart_s);
    if (!o.travel->feasible)
      o.message += std::string(o.message.empty() ? "" : "; ") +
                   "the path cannot be held against the current field somewhere: no ETA";
  }
  return o;
}

void PlannerNodelet::choosePath(Outcome& o) const {
  const RunOutcome* run = o.run();
  if (!run || !run->raw) return;
  const auto note = [&o](const std::string& m) {
    o.message = o.message.empty() ? m : o.message + "; " + m;
  };
  if (cfg_.node.publish_raw_path) {  // asked for: the lattice path, whatever the refinement got
    o.path = run->raw.positions, o.path_kind = "raw";
    if (!run->refined) note("the refinement failed: " + run->refined.message);
    return;
  }
  const std::vector<Vec3>* delivered = o.plan.deliveredPath(*run);
  if (!delivered) return;  // vehicle limits unmet: the status says so, nothing is published
  o.path = *delivered;
  if (delivered == &run->refined.positions) {
    o.path_kind = "refined";
    if (!run->refined.message.empty()) note("refinement: " + run->refined.message);
  } else {
    o.path_kind = "raw";
    note("the refinement failed (" + run->refined.message + "): publishing the raw lattice path");
  }
}

Outcome PlannerNodelet::solveSafely(const World& w, const Request& r,
                                    const std::function<bool()>& keepGoing,
                                    const ProgressCallback& progress) const {
  try {
    return solve(w, r, keepGoing, progress);
  } catch (const std::exception& e) {  // e.g. out of memory on a huge lattice: report, go on
    Outcome o;
    o.status = "error";
    o.message = e.what();
    return o;
  }
}

// --- outputs ------------------------------------------------------------------------------------

nav_msgs::Path PlannerNodelet::pathOf(const Outcome& o, const Request& r) const {
  const bool eta = o.travel && o.travel->feasible && o.travel->eta_s.size() == o.path.size();
  // now stands for ~depart_s; a departure sweep's best leaves depart_shift_s later
  return toPath(o.path, after(ros::Time::now(), o.depart_shift_s), r.goal_orientation,
                eta ? &o.travel->eta_s : nullptr);
}

nav_msgs::Path PlannerNodelet::toPath(const std::vector<Vec3>& p, const ros::Time& stamp,
                                      const Eigen::Quaterniond& goal,
                                      const std::vector<double>* eta) const {
  const Frames f = frames();
  nav_msgs::Path path;
  path.header.frame_id = f.frame_id;
  path.header.stamp = stamp;
  for (std::size_t n = 0; n < p.size(); ++n) {
    geometry_msgs::PoseStamped ps;
    ps.header = path.header;
    ps.pose.position = point(f.toOutput(p[n]));
    // Along the segment ahead (the direction of travel); the last pose is the goal's.
    ps.pose.orientation = n + 1 < p.size() ? alongDirection(p[n + 1] - p[n]) : toMessage(goal);
    if (eta) ps.header.stamp = after(stamp, (*eta)[n]);  // the departure (now) + the ETA
    path.poses.push_back(ps);
  }
  return path;
}

diagnostic_msgs::DiagnosticStatus PlannerNodelet::publish(const Outcome& o, const Request& r,
                                                          bool planTopic) {
  if (planTopic) {
    lastPath_ = pathOf(o, r);
    lastGridPath_ = o.path;
    lastRaw_ = o.path_kind == "refined" ? o.run()->raw.positions : std::vector<Vec3>{};
    lastSpeeds_ = o.travel ? groundSpeedAlong(o.currents->field, o.vehicle, o.path, *o.travel)
                           : std::vector<SpeedSample>{};
    planPub_.publish(lastPath_);
  }
  diagnostic_msgs::DiagnosticStatus st;
  st.name = getName();
  st.hardware_id = "iaco3d";
  // OK for a success; WARN for everything a request or an input brings on itself (refused,
  // no path, limits unmet, timed out, cancelled, and the raw path in place of a failed
  // refinement unless asked for with publish_raw_path); ERROR only for a fault of the planner
  // itself: status "error", an exception inside it (issue 24: a bad goal had put /diagnostics
  // at ERROR).
  const bool fallback = o.path_kind == "raw" && !cfg_.node.publish_raw_path;
  const bool ok = o.status == toString(RequestStatus::kSuccess);
  st.level = ok && !fallback       ? diagnostic_msgs::DiagnosticStatus::OK
             : o.status == "error" ? diagnostic_msgs::DiagnosticStatus::ERROR
                                   : diagnostic_msgs::DiagnosticStatus::WARN;
  static const PlanResult kNoRaw;
  static const RefinedPath kNoRefined;
  const RunOutcome* run = o.run();
  const PlanResult& raw = run ? run->raw : kNoRaw;
  const RefinedPath& refined = run ? run->refined : kNoRefined;
  const double optimum = o.plan.optimum ? o.plan.optimum.length_m : std::nan("");
  const bool hasRaw = bool(raw), hasPath = !o.path.empty();
  const double gap = hasRaw ? raw.length_m / optimum - 1 : std::nan("");
  const double length = hasPath ? polylineLength(o.path) : std::nan("");
  const bool travel = o.travel && o.travel->feasible;
  st.message = o.status + (o.message.empty() ? "" : ": " + o.message);
  if (hasRaw) {
    char buf[320];
    char refinedText[64] = "no refined path";
    if (refined) std::snprintf(refinedText, sizeof refinedText, "refined %.1f m", refined.length_m);
    std::snprintf(buf, sizeof buf,
                  "%s path of %zu poses (%s): %s, raw lattice path %.1f m, %+.2f %% from the "
                  "exact optimum %.1f m, %.1f ms + refinement %.1f ms",
                  toString(cfg_.planner.algorithm), o.path.size(),
                  hasPath ? o.path_kind.c_str() : "nothing published", refinedText, raw.length_m,
                  100 * gap, optimum, 1000 * raw.time_s, 1000 * refined.time_s);
    st.message = o.status + ": " + buf + (o.message.empty() ? "" : " (" + o.message + ")");
    if (travel) {
      std::snprintf(buf, sizeof buf, "; through the current: %.1f s, %.0f J (%s)", o.travel->time_s,
                    o.travel->energy_j, toString(o.vehicle.effective(true)));
      st.message += buf;
    }
  }
  const CurrentsOutcome* cur = o.plan.currents ? &*o.plan.currents : nullptr;
  const DepartureSweep* sweep = cur && cur->sweep ? &*cur->sweep : nullptr;
  const bool swept = sweep && sweep->best_index >= 0;
  const std::string bestIso =
      swept && o.currents ? isoTimeAfter(o.currents->time_origin, sweep->best_depart_s) : "";
  if (sweep) {  // issue 21: the departure sweep's best, at which the path leaves
    char buf[200];
    if (swept)
      std::snprintf(buf, sizeof buf,
                    "; departure sweep: the best of %zu departures leaves at %.1f s (%+.1f s), "
                    "%.1f s on the lattice",
                    sweep->depart_s.size(), sweep->best_depart_s, o.depart_shift_s,
                    sweep->best_travel_time_s);
    else
      std::snprintf(buf, sizeof buf, "; departure sweep: no departure of %zu has a path",
                    sweep->depart_s.size());
    st.message += buf;
    if (!sweep->message.empty()) st.message += " (" + sweep->message + ")";
  }
  // issue 21: planned_on (lattice | route), the departure planned and the departure sweep's
  // best (empty without a field / a sweep)
  st.values = {kv("status", o.status),
               kv("request", r.origin),
               kv("goal_seq", r.goal_seq),
               kv("seq", std::to_string(++statusSeq_)),
               kv("algorithm", toString(cfg_.planner.algorithm)),
               kv("path", o.path_kind),
               kv("poses", std::to_string(o.path.size())),
               kv("length_m", hasPath ? yamlNumber(length) : ""),
               kv("raw_length_m", hasRaw ? yamlNumber(raw.length_m) : ""),
               kv("refined_length_m", refined ? yamlNumber(refined.length_m) : ""),
               kv("optimum_m", std::isfinite(optimum) ? yamlNumber(optimum) : ""),
               kv("gap", hasRaw ? yamlNumber(gap) : ""),
               kv("iterations", std::to_string(raw.iterations)),
               kv("plan_time_s", yamlNumber(raw.time_s)),
               kv("refine_time_s", yamlNumber(refined.time_s)),
               kv("request_time_s", yamlNumber(o.plan.time_s)),
               kv("travel_time_s", travel ? yamlNumber(o.travel->time_s) : ""),
               kv("energy_j", travel ? yamlNumber(o.travel->energy_j) : ""),
               kv("planned_on", cur ? cur->planned_on : ""),
               kv("depart_s", cur ? yamlNumber(cur->depart_s) : ""),
               kv("sweep_departures", sweep ? std::to_string(sweep->depart_s.size()) : ""),
               kv("sweep_best_depart_s", swept ? yamlNumber(sweep->best_depart_s) : ""),
               kv("sweep_best_travel_time_s", swept ? yamlNumber(sweep->best_travel_time_s) : ""),
               kv("sweep_best_depart", bestIso),
               kv("reason", o.message)};
  statusPub_.publish(st);
  if (diagnostics_) diagnostics_->setLast(st);
  if (st.level == diagnostic_msgs::DiagnosticStatus::OK)
    NODELET_INFO("%s (%s)", st.message.c_str(), r.origin.c_str());
  else
    NODELET_WARN("%s (%s)", st.message.c_str(), r.origin.c_str());
  return st;
}

void PlannerNodelet::publishRejection(const std::string& status, const std::string& message,
                                      const std::string& origin, bool replaces) {
  std::lock_guard<std::mutex> pl(publishMutex_);
  if (replaces) cancelAll();  // a new (bad) goal also stops the plan of the previous one
  Outcome o;
  o.status = status;
  o.message = message;
  Request r;
  r.origin = origin;
  publish(o, r, replaces);
}

bool PlannerNodelet::readEnds(const geometry_msgs::PoseStamped* start,
                              const geometry_msgs::PoseStamped& goal, double tolerance,
                              const char* toleranceStatus, const World& w, Request& r,
                              Outcome& o) const {
  r.goal_seq = std::to_string(goal.header.seq);  // echoed on ~status (goal_seq)
  try {
    r.tolerance = checkTolerance(tolerance, w.lattice.geometry());
  } catch (const InvalidInput& e) {
    o.status = toleranceStatus, o.message = r.origin + " " + e.what();
    return false;
  }
  try {
    r.start =
        start ? toPlanningFrame(start->header.frame_id, start->header.stamp, start->pose, "start")
                    .position
              : robotPose((r.origin + "'s start").c_str()).position;
  } catch (const InvalidInput& e) {
    o.status = "invalid_start", o.message = e.what();
    return false;
  }
  try {
    const GridPose g = toPlanningFrame(goal.header.frame_id, goal.header.stamp, goal.pose, "goal");
    r.goal = g.position, r.goal_orientation = g.orientation;
  } catch (const InvalidInput& e) {
    o.status = "invalid_goal", o.message = e.what();
    return false;
  }
  return true;
}

bool PlannerNodelet::onMakePlan(nav_msgs::GetPlan::Request& req, nav_msgs::GetPlan::Response& res) {
  Request r;
  r.origin = "make_plan";
  Outcome o;
  std::shared_ptr<const World> w;
  {
    std::lock_guard<std::mutex> lk(mutex_);
    w = world_;
  }
  // move_base's convention: a start with an empty frame is no start; the robot's pose from tf.
  const bool robot = req.start.header.frame_id.empty();
  if (readEnds(robot ? nullptr : &req.start, req.goal, req.tolerance, "invalid_goal", *w, r, o))
    o = solveSafely(*w, r, [this] { return !stop_; });
  res.plan = pathOf(o, r);  // what ~plan would carry
  std::lock_guard<std::mutex> pl(publishMutex_);
  publish(o, r, false);  // the service answers the path; ~plan keeps the topics' path
  return true;
}

void PlannerNodelet::onPlanPath(const iaco3d::PlanPathGoalConstPtr& goal) {
  planPathCancel_ = false;  // then a preempt that came before this call still counts:
  if (planPath_->isPreemptRequested()) planPathCancel_ = true;
  Request r;
  r.origin = "plan_path";
  Outcome o;
  std::shared_ptr<const World> w;
  double nodeTimeLimit;
  {
    std::lock_guard<std::mutex> lk(mutex_);
    w = world_;
    nodeTimeLimit = cfg_.planner.time_limit_s;
  }
  const std::string bad = checkOverrides(*goal, r);
  if (!bad.empty())
    o.status = toString(RequestStatus::kInvalidRequest), o.message = bad;
  else if (readEnds(goal->use_start_pose ? &goal->start_pose : nullptr, goal->target_pose,
                    goal->tolerance, toString(RequestStatus::kInvalidRequest), *w, r, o)) {
    // Feedback at every stage change and at most every 50 ms within a stage.
    const double limit = r.time_limit_s > 0 ? r.time_limit_s : nodeTimeLimit;
    std::optional<Stage> lastStage;
    double lastSent = -1;
    const auto feedback = [&](const Progress& p) {
      if (lastStage == p.stage && p.elapsed_s - lastSent < 0.05) return;
      lastStage = p.stage, lastSent = p.elapsed_s;
      iaco3d::PlanPathFeedback f;
      f.stage = toString(p.stage);
      f.iteration = p.iteration, f.iterations = p.iterations;
      f.best_length_m = p.best_m, f.elapsed_s = p.elapsed_s;
      double colony = p.iterations > 0 ? double(p.iteration) / p.iterations : 0;
      if (std::isfinite(limit) && limit > 0) colony = std::max(colony, p.elapsed_s / limit);
      f.progress = float(p.stage == Stage::kGraph     ? 0.0
                         : p.stage == Stage::kOptimum ? 0.05
                         : p.stage == Stage::kColony  ? 0.1 + 0.8 * std::min(1.0, colony)
                                                      : 0.9);
      planPath_->publishFeedback(f);
    };
    o = solveSafely(
        *w, r, [this] { return !stop_ && !planPathCancel_; }, feedback);
    // A refinement that is stopped keeps its best valid path so far, and the request may then
    // count as a success: a preempted goal is CANCELLED all the same (with that path).
    const bool stopped = o.status == toString(RequestStatus::kCancelled) ||
                         (planPathCancel_ && (o.status == toString(RequestStatus::kSuccess) ||
                                              o.status == toString(RequestStatus::kTimedOut)));
    if (stopped) {
      o.status = toString(RequestStatus::kCancelled);
      o.message = "the goal was preempted (a cancel, or a newer goal)" +
                  std::string(o.path.empty() ? "" : ": the result has the path so far");
    }
  }
  iaco3d::PlanPathResult res;
  res.path = pathOf(o, r);
  res.cost = o.path.empty() ? 0 : polylineLength(o.path);
  if (o.travel && o.travel->feasible)
    res.travel_time_s = o.travel->time_s, res.energy_j = o.travel->energy_j;
  res.outcome = outcomeCode(o.status);
  res.status = o.status;
  {
    std::lock_guard<std::mutex> pl(publishMutex_);
    res.message = publish(o, r, false).message;  // ~status and /diagnostics tell it too
  }
  if (res.outcome == iaco3d::PlanPathResult::SUCCESS)
    planPath_->setSucceeded(res, res.message);
  else if (res.outcome == iaco3d::PlanPathResult::CANCELLED)
    planPath_->setPreempted(res, res.message);
  else
    planPath_->setAborted(res, res.message);
}

bool PlannerNodelet::onLoadMap(iaco3d::LoadMap::Request& req, iaco3d::LoadMap::Response& res) {
  RasterOptions raster;
  raster.depth_positive_down = req.depth_positive_down;
  raster.target_epsg = req.target_epsg;
  BaseMap m;
  try {
    m = loadBaseMap(cfg_, req.map_file, raster);  // outside every lock: plans go on meanwhile
  } catch (const std::exception& e) {  // InvalidInput, MapError, bad_alloc: the map stays
    std::lock_guard<std::mutex> ml(mapMutex_);
    res.success = false;
    res.message = "map file '" + req.map_file + "' refused: " + e.what() + "; the current map (" +
                  mapFile_ + ") stays";
    res.bounds = currentBounds();
    NODELET_WARN("~load_map: %s", res.message.c_str());
    return true;
  }
  res.bounds = installMap(m, req.reorigin, "load_map", res.message);
  res.success = true;
  NODELET_INFO("~load_map: %s", res.message.c_str());
  return true;
}

iaco3d::MapBounds PlannerNodelet::installMap(BaseMap m, bool reorigin, const char* origin,
                                             std::string& message) {
  iaco3d::MapBounds bounds;
  std::shared_ptr<const World> w;
  std::string reason, kept;  // why the goal is replanned, or why the path is kept
  {
    std::lock_guard<std::mutex> ml(mapMutex_);
    std::vector<Vec3> points;  // the live ~cloud_in obstacles carry over
    {
      std::lock_guard<std::mutex> lk(mutex_);
      points = world_->map->points();
    }
    base_ = m.map, baseLattice_ = std::move(m.lattice), mapFile_ = m.file, mapSource_ = m.source;
    source_ = m.typed;
    if (reorigin && frames().grid_frame != frames().frame_id) {
      // frame_id's origin moves to the new map's lower-left corner at z 0 (the default rule of
      // ~map_origin); requests in flight convert their outputs with the new origin.
      std::lock_guard<std::mutex> fl(framesMutex_);
      frames_.map_origin = m.corner;
    }
    w = buildWorld(std::move(points));
    bounds = currentBounds();
    std::unique_lock<std::mutex> lk(mutex_);
    world_ = w;
    const bool running = busy_;
    if (running) ++generation_;  // the running plan's map is stale
    const std::optional<GridPose> goal = goal_;
    lk.unlock();  // currentStart takes mutex_ itself (and tf may wait)
    std::string why;
    const std::optional<Vec3> s = goal ? currentStart(why) : std::nullopt;
    std::vector<Vec3> path;
    {
      std::lock_guard<std::mutex> pl(publishMutex_);
      path = lastGridPath_;
    }
    // Like a cloud (issue 24): replan at once only when the new map invalidates the rest of the
    // published path (from the start's nearest point on), when there is none, or when a plan on
    // the old map was running; else the path stays and ~status says why.
    const std::string what = std::string("the new map (") + origin + ")";
    if (goal && s) {
      if (running)
        reason = "replanned: " + what + " arrived while a plan on the old one ran";
      else if (path.empty())
        reason = "replanned: " + what + ", and no path was published";
      else if (const std::string blocked = whyPathBlocked(*w, path, *s); !blocked.empty())
        reason = "replanned: " + what + " blocks the path: " + blocked;
      else
        kept = what + " leaves the published path valid from the current start " +
               detail::str(frames().toOutput(*s)) + " on: no replan, ~plan unchanged";
    }
    lk.lock();
    if (!reason.empty() && !pending_) {
      pending_ = topicRequest(*s, *goal, origin);
      pending_->reason = reason;
    }
    wake_.notify_one();
  }
  const Frames f = frames();
  message = "loaded " + describe(w->lattice, m.file, m.source);
  if (f.grid_frame != f.frame_id)
    message += std::string("; frame '") + f.frame_id + "' " +
               (reorigin ? "re-origined at " : "keeps its origin ") + detail::str(f.map_origin) +
               " in '" + f.grid_frame + "'";
  if (reorigin) publishFrames();  // the new grid_frame -> frame_id on /tf_static
  publishCurrentMarkers();        // the arrows on the new lattice
  std::lock_guard<std::mutex> pl(publishMutex_);
  boundsPub_.publish(bounds);
  publishMapMarkers();  // the new seabed (or voxels); only this thread writes source_
  publishMarkers(*w, &lastPath_);
  if (!kept.empty()) {
    Outcome o;
    o.status = toString(RequestStatus::kSuccess);
    o.message = kept;
    Request r;
    r.origin = origin;
    publish(o, r, false);
  }
  return bounds;
}

void PlannerNodelet::installFromTopic(const std::string& what, const char* origin,
                                      const std::string& frame,
                                      const std::function<BaseMap()>& build) {
  BaseMap m;
  try {
    const std::string grid = frames().grid_frame;
    if (!frame.empty() && frame != grid)
      throw InvalidInput(what + ": the map is in frame '" + detail::printable(frame) +
                         "', not in grid_frame '" + grid +
                         "' (a map is planned in its own coordinates: set ~grid_frame)");
    m = build();                       // outside every lock: plans go on meanwhile
  } catch (const std::exception& e) {  // InvalidInput, MapError, bad_alloc: the map stays
    std::string current;
    {
      std::lock_guard<std::mutex> ml(mapMutex_);
      current = mapFile_;
    }
    publishRejection("invalid_map",
                     std::string(e.what()) + "; the current map (" + current + ") stays", origin,
                     false);
    return;
  }
  std::string message;
  installMap(std::move(m), false, origin, message);
  NODELET_INFO("%s", message.c_str());
}

#ifdef IACO3D_HAVE_OCTOMAP_MSGS
void PlannerNodelet::onOctomap(const octomap_msgs::Octomap::ConstPtr& msg) {
  const std::string what = "~octomap (" + std::string(msg->binary ? "binary" : "full") +
                           ", frame '" + detail::printable(msg->header.frame_id) + "')";
  installFromTopic(what, "octomap", msg->header.frame_id,
                   [&] { return octomapMessageToMap(cfg_, *msg, what); });
}
#endif

void PlannerNodelet::onElevation(const sensor_msgs::Image::ConstPtr& msg) {
  const std::string what = "~elevation (frame '" + detail::printable(msg->header.frame_id) + "')";
  installFromTopic(what, "elevation", msg->header.frame_id, [&] {
    if (!elevationInfo_)
      throw InvalidInput(what +
                         ": no ~elevation_info (nav_msgs/MapMetaData) received yet: it "
                         "georeferences the image (publish it latched, before the image)");
    return elevationMessageToMap(cfg_, *msg, *elevationInfo_, what);
  });
}

iaco3d::MapBounds PlannerNodelet::currentBounds() const {
  return boundsMessage(baseLattice_, mapFile_, mapSource_, frames(), ros::Time::now());
}

void PlannerNodelet::applyLiveOptions(const LiveOptions& o) {
  bool departs;
  {
    std::lock_guard<std::mutex> pl(publishMutex_);  // publish() reads the algorithm
    std::lock_guard<std::mutex> lk(mutex_);
    departs = cfg_.vehicle.depart_s != o.vehicle.depart_s && currents_;
    cfg_.planner = o.planner;
    cfg_.refine = o.refine;
    cfg_.vehicle = o.vehicle;
  }
  NODELET_INFO(
      "dynamic_reconfigure: the next plan uses the new options (%s, %d ants, %d iterations, "
      "%.3g m/s, objective %s)",
      toString(o.planner.algorithm), o.planner.colony.ants, o.planner.colony.iterations,
      o.vehicle.speed_mps, toString(o.vehicle.objective));
  if (departs) publishCurrentMarkers();  // the arrows at the new departure time
}

std::optional<double> PlannerNodelet::departOf(const CurrentsFile& f,
                                               const std::string& file) const {
  XmlRpc::XmlRpcValue x;
  if (!pnh_.getParam("depart", x)) return std::nullopt;
  std::string text;
  if (x.getType() == XmlRpc::XmlRpcValue::TypeString)
    text = static_cast<std::string>(x);
  else if (x.getType() == XmlRpc::XmlRpcValue::TypeInt)
    text = std::to_string(static_cast<int>(x));
  else if (x.getType() == XmlRpc::XmlRpcValue::TypeDouble)
    text = yamlNumber(static_cast<double>(x));
  else
    throw InvalidInput("parameter " + pnh_.resolveName("depart") +
                       " is not a string: allowed an ISO 8601 time (2020-01-01T06:00:00Z) or "
                       "seconds after the current field's time origin");
  if (text.empty()) return std::nullopt;
  return departSeconds(text, f, file, f.field.outside(), "~depart", "~depart_s");
}

std::shared_ptr<const CurrentsFile> PlannerNodelet::readCurrentsFile(
    const std::string& path) const {
  std::shared_ptr<const World> w;
  double depart;
  {
    std::lock_guard<std::mutex> lk(mutex_);
    w = world_;
    depart = cfg_.vehicle.depart_s;
  }
  const auto [lo, hi] = nodeBox(w->lattice.geometry());
  // source_ is written by load_map's thread only, which is this one (or onInit)
  return std::make_shared<const CurrentsFile>(
      readCurrentsFor(path, cfg_.currents, crsOf(*source_), lo, hi, depart));
}

bool PlannerNodelet::onLoadCurrents(iaco3d::LoadCurrents::Request& req,
                                    iaco3d::LoadCurrents::Response& res) {
  std::shared_ptr<const CurrentsFile> f;
  if (!req.path.empty()) {
    try {
      f = readCurrentsFile(req.path);    // outside every lock: plans go on meanwhile
    } catch (const std::exception& e) {  // InvalidInput, MapError, bad_alloc: the field stays
      std::string kept;
      {
        std::lock_guard<std::mutex> lk(mutex_);
        kept = currents_ ? "'" + currentsFile_ + "'" : "none: still water";
      }
      res.success = false;
      res.message = "currents file '" + req.path + "' refused: " + e.what() +
                    "; the current field (" + kept + ") stays";
      NODELET_WARN("~load_currents: %s", res.message.c_str());
      return true;
    }
  }
  std::optional<double> depart;  // ~depart with the new field's time origin
  try {
    if (f) depart = departOf(*f, req.path);
  } catch (const InvalidInput& e) {  // the field and the departure stay
    std::string kept;
    double was;
    {
      std::lock_guard<std::mutex> lk(mutex_);
      kept = currents_ ? "'" + currentsFile_ + "'" : "none: still water";
      was = cfg_.vehicle.depart_s;
    }
    res.success = false;
    res.message = "currents file '" + req.path + "' refused: " + e.what() +
                  "; the current field (" + kept + ") and ~depart_s = " + yamlNumber(was) +
                  " s stay";
    NODELET_WARN("~load_currents: %s", res.message.c_str());
    return true;
  }
  std::optional<LiveOptions> live;
  {
    std::lock_guard<std::mutex> pl(publishMutex_);
    std::lock_guard<std::mutex> lk(mutex_);
    currents_ = f;
    currentsFile_ = req.path;
    if (depart) {
      cfg_.vehicle.depart_s = *depart;
      live = LiveOptions{cfg_.planner, cfg_.refine, cfg_.vehicle};
    }
  }
  if (live && reconfigure_) reconfigure_->update(*live);  // ~depart_s shows the new departure
  res.success = true;
  res.message = f ? "loaded " + describeCurrents(*f, req.path)
                  : std::string("currents cleared: the planner plans in still water");
  if (depart) res.message += "; ~depart: leaving " + yamlNumber(*depart) + " s after its origin";
  NODELET_INFO("~load_currents: %s", res.message.c_str());
  publishCurrentMarkers();
  replanGoal("load_currents", "replanned: " + res.message);
  return true;
}

void PlannerNodelet::replanGoal(const char* origin, const std::string& reason) {
  std::optional<GridPose> goal;
  {
    std::lock_guard<std::mutex> lk(mutex_);
    ++generation_;  // the running plan's costs are stale
    goal = goal_;
  }
  std::string why;
  const std::optional<Vec3> s = goal ? currentStart(why) : std::nullopt;  // tf may wait
  std::lock_guard<std::mutex> lk(mutex_);
  if (goal && s && !pending_) {
    pending_ = topicRequest(*s, *goal, origin);
    pending_->reason = reason;
  }
  wake_.notify_one();
}

void PlannerNodelet::publishCurrentMarkers() {
  std::shared_ptr<const World> w;
  std::shared_ptr<const CurrentsFile> f;
  double depart;
  {
    std::lock_guard<std::mutex> lk(mutex_);
    w = world_, f = currents_, depart = cfg_.vehicle.depart_s;
  }
  const MarkerView view{frames(), cfg_.node.marker_exaggeration, ros::Time::now()};
  currentMarkerPub_.publish(
      currentMarkers(f ? &f->field : nullptr, depart, w->lattice.geometry(), view));
}

void PlannerNodelet::publishMarkers(const World& w, const nav_msgs::Path* path) {
  const MarkerView view{frames(), cfg_.node.marker_exaggeration, ros::Time::now()};
  markerPub_.publish(pathMarkers(path, lastRaw_, w.map->points(), w.map->halfExtent(),
                                 w.lattice.geometry(), view,
                                 path ? lastSpeeds_ : std::vector<SpeedSample>{}));
}

void PlannerNodelet::publishMapMarkers() {
  const MarkerView view{frames(), cfg_.node.marker_exaggeration, ros::Time::now()};
  mapMarkerPub_.publish(mapMarkers(*source_, baseLattice_.geometry(), view));
}

}  // namespace iaco3d::ros1

PLUGINLIB_EXPORT_CLASS(iaco3d::ros1::PlannerNodelet, nodelet::Nodelet)
