// iaco3d ROS front end — the planner nodelet iaco3d/PlannerNodelet: all the ROS logic.
//
// Subscribes  ~start, ~goal (geometry_msgs/PoseStamped), ~odom (nav_msgs/Odometry, when
//             ~start_source is auto or odom), ~cloud_in (sensor_msgs/PointCloud2: occupied
//             points); inputs in frame_id, grid_frame or any frame tf2 reaches; ~octomap
//             (octomap_msgs/Octomap in grid_frame, when built with octomap_msgs: a new map, like
//             ~load_map, octomap_message.hpp), ~elevation (sensor_msgs/Image 32FC1) with
//             ~elevation_info (nav_msgs/MapMetaData): a bathymetry grid (elevation_message.hpp)
// Publishes   ~plan (nav_msgs/Path, latched: the refined path, or the raw lattice path with
//             ~publish_raw_path), ~markers (visualization_msgs/MarkerArray, latched: the plan),
//             ~map_markers (visualization_msgs/MarkerArray, latched: the map, once per map),
//             ~current_markers (visualization_msgs/MarkerArray, latched: the current field as
//             arrows coloured by speed, once per field, map or departure),
//             ~status (diagnostic_msgs/DiagnosticStatus, latched: what the last request got),
//             /diagnostics (diagnostics.hpp), ~map_bounds (iaco3d/MapBounds, latched),
//             all in frame_id; the static transform grid_frame -> frame_id on /tf_static
// Action      ~plan_path (iaco3d/PlanPath: outcome codes, feedback, cancel; action/PlanPath.action)
// Service     ~make_plan (nav_msgs/GetPlan; an empty start frame: the robot's pose from tf),
//             ~load_map (iaco3d/LoadMap: map_loading.hpp),
//             ~load_currents (iaco3d/LoadCurrents: an ocean current field, issue 21),
//             ~set_parameters (dynamic_reconfigure: reconfigure.hpp)
// tf          reads robot_frame -> grid_frame for the start from tf (~start_source, make_plan)
//
// Frames (REP 105, frames.hpp): the planner runs in grid_frame, the map source's own
// coordinates; every output is in the local frame_id (origin ~map_origin in grid_frame).
// Paths begin at the start pose and end at the goal pose themselves when the segments to the
// lattice path's end nodes are free and within the vehicle limits (else the nodes stay and the
// status says why); each pose faces along the path, the last one as the goal.
//
// Threads: topic callbacks only store inputs and hand a request to the worker through a
// one-slot mailbox (a newer request replaces an unstarted one and cancels the running one), so
// they never wait for a plan. The worker also rebuilds the lattice when a cloud arrives. The
// topics, make_plan and load_map each have their own callback queue and spinner thread: make_plan
// plans synchronously in its thread, and load_map reads and builds the new map in its own, beside
// planning, swapping it in only when it is complete (a refused file leaves the map in place).
#pragma once

#include <actionlib/server/simple_action_server.h>
#include <diagnostic_msgs/DiagnosticStatus.h>
#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/GetPlan.h>
#include <nav_msgs/MapMetaData.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <nodelet/nodelet.h>
#ifdef IACO3D_HAVE_OCTOMAP_MSGS
#include <octomap_msgs/Octomap.h>
#endif
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include <atomic>
#include <condition_variable>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include <Eigen/Geometry>

#include "../currents_netcdf.hpp"
#include "../map_sources.hpp"
#include "diagnostics.hpp"
#include "frames.hpp"
#include "iaco3d/LoadCurrents.h"
#include "iaco3d/LoadMap.h"
#include "iaco3d/PlanPathAction.h"
#include "iaco3d/maps/any_map.hpp"
#include "iaco3d/maps/obstacle_map.hpp"
#include "iaco3d/planners/optimal_cost.hpp"
#include "iaco3d/request.hpp"
#include "map_loading.hpp"
#include "map_markers.hpp"
#include "parameters.hpp"
#include "reconfigure.hpp"

namespace iaco3d::ros1 {

/// The map and lattice a plan runs on; replaced as a whole when a cloud arrives.
struct World {
  std::shared_ptr<const AnyMap> base;
  std::shared_ptr<const ObstacleMap<AnyMap>> map;  ///< base + the latest cloud's points
  Lattice lattice;
};

/// A pose in grid_frame: the position [m] and the orientation.
struct GridPose {
  Vec3 position = Vec3::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};

/// One planning request, positions in grid_frame [m].
struct Request {
  Vec3 start = Vec3::Zero(), goal = Vec3::Zero();
  Eigen::Quaterniond goal_orientation = Eigen::Quaterniond::Identity();  ///< the last pose's
  double tolerance = 0;  ///< [m] snap to the nearest feasible node within it (make_plan)
  std::string origin;  ///< "goal", "start", "cloud", "replan", "load_map", "make_plan", "plan_path"
  std::string reason;  ///< why a replan was made (added to the status message), or ""
  double time_limit_s = 0;  ///< > 0: this request's time limit, not the node's (plan_path)
  std::optional<Objective> objective;  ///< this request's objective, not the node's (plan_path)
  double speed_mps = 0;                ///< > 0: this request's speed through the water (plan_path)
  /// The goal pose's header.seq (make_plan, plan_path: as the caller set it; the goal topic: the
  /// publisher's count), echoed as "goal_seq" on ~status so a caller can tell which request a
  /// status answers; empty for requests of the node's own (replan, cloud, load_map, start).
  std::string goal_seq;
};

/// What a request got: published on ~status, and the path on ~plan.
struct Outcome {
  /// toString(plan.status) for a planning request (success, timed_out, cancelled, no_path,
  /// limits_unmet, invalid_start, invalid_goal, invalid_request); for an input refused before
  /// any request, invalid_start, invalid_goal, invalid_cloud, invalid_map or error.
  std::string status;
  std::string message;
  PlanOutcome plan;        ///< what planRequest returned (one run)
  std::vector<Vec3> path;  ///< what ~plan and make_plan give (grid_frame): refined, raw, or nothing
  std::string path_kind;   ///< "refined", "raw" or "" (no path)
  /// With a current field: the field planned through, the vehicle options used, and the travel
  /// of `path` through it (the delivered path's RunOutcome::motion, else travelAlong: time,
  /// energy, the ETA and the wait of each pose); else null / nullopt.
  std::shared_ptr<const CurrentsFile> currents;
  VehicleOptions vehicle;  ///< its depart_s: the departure the path leaves at (a sweep's best)
  std::optional<PathTravel> travel;
  /// Issue 21: the departure sweep's best minus ~depart_s (0 without a sweep): the Path's stamp
  /// (now stands for ~depart_s) is this much later.
  double depart_shift_s = 0;

  /// The request's run (nullptr before the colony stage).
  const RunOutcome* run() const { return plan.runs.empty() ? nullptr : &plan.runs.front(); }
};

class PlannerNodelet : public nodelet::Nodelet {
 public:
  PlannerNodelet() = default;
  ~PlannerNodelet() override;

 private:
  void onInit() override;
  std::shared_ptr<const World> buildWorld(std::vector<Vec3> obstacles) const;

  // callbacks (never block on planning)
  void onStart(const geometry_msgs::PoseStamped::ConstPtr& msg);
  void onGoal(const geometry_msgs::PoseStamped::ConstPtr& msg);
  void onOdom(const nav_msgs::Odometry::ConstPtr& msg);
  void onCloud(const sensor_msgs::PointCloud2::ConstPtr& msg);
  bool onMakePlan(nav_msgs::GetPlan::Request& req, nav_msgs::GetPlan::Response& res);
  /// ~plan_path's execute callback (the action server's own thread): plans synchronously,
  /// sending feedback, until done or preempted.
  void onPlanPath(const iaco3d::PlanPathGoalConstPtr& goal);
  /// The ends of make_plan or plan_path into r (grid_frame): `start` nullptr means the robot's
  /// pose from tf. false when one is refused: o.status (invalid_start, invalid_goal, or
  /// `toleranceStatus` for a bad tolerance) and o.message say why.
  bool readEnds(const geometry_msgs::PoseStamped* start, const geometry_msgs::PoseStamped& goal,
                double tolerance, const char* toleranceStatus, const World& w, Request& r,
                Outcome& o) const;
  /// ~load_map: loads the file, then plans on it (the current goal is replanned); a refused file
  /// leaves the current map in place and the reply names the problem.
  bool onLoadMap(iaco3d::LoadMap::Request& req, iaco3d::LoadMap::Response& res);
  /// Makes `m` the base map (the live ~cloud_in obstacles carry over), replans the current goal
  /// (a request from `origin`), publishes ~map_bounds and ~map_markers; `message` says what was
  /// loaded. With `reorigin` frame_id's origin moves to m's lower-left corner. Returns the bounds.
  iaco3d::MapBounds installMap(BaseMap m, bool reorigin, const char* origin, std::string& message);
  /// A map from a topic (load_map's queue): refused with `what` when `frame` is neither empty nor
  /// grid_frame, else build() (outside every lock) and installMap; a refusal (or a throw of
  /// build) leaves the map in place and ~status (invalid_map, request `origin`) says why.
  void installFromTopic(const std::string& what, const char* origin, const std::string& frame,
                        const std::function<BaseMap()>& build);
  /// ~load_currents (load_map's queue): reads the file (empty: clears the field), then replans
  /// the current goal; a refused file keeps the current field and the reply names the error.
  bool onLoadCurrents(iaco3d::LoadCurrents::Request& req, iaco3d::LoadCurrents::Response& res);
  /// Reads a currents file for the current map (its CRS, its lattice box, ~depart_s).
  /// @throw InvalidInput / MapError naming the file and the problem.
  std::shared_ptr<const CurrentsFile> readCurrentsFile(const std::string& path) const;
  /// ~depart (an ISO 8601 time, or seconds) in seconds after field f's time origin
  /// (departSeconds); nullopt when ~depart is not set or empty.
  /// @throw InvalidInput naming ~depart, its value and what is allowed.
  std::optional<double> departOf(const CurrentsFile& f, const std::string& file) const;
  /// Replans the current goal from the current start (a request from `origin`, `reason` in its
  /// status), cancelling the running plan; nothing without a goal or a start.
  void replanGoal(const char* origin, const std::string& reason);
  /// ~current_markers (map_markers.hpp currentMarkers): the field's arrows on the lattice at
  /// ~depart_s, or only a DELETEALL without a field.
  void publishCurrentMarkers();
  /// ~elevation (with the latest ~elevation_info): a bathymetry grid, like ~load_map of a file.
  void onElevation(const sensor_msgs::Image::ConstPtr& msg);
#ifdef IACO3D_HAVE_OCTOMAP_MSGS
  /// ~octomap (load_map's queue): the tree replaces the map like ~load_map; a refused message
  /// leaves the map in place and ~status (invalid_map) says why.
  void onOctomap(const octomap_msgs::Octomap::ConstPtr& msg);
#endif
  /// ~map_bounds of the current map. Call with mapMutex_ held.
  iaco3d::MapBounds currentBounds() const;
  /// dynamic_reconfigure accepted a change: the next plan uses it.
  void applyLiveOptions(const LiveOptions& o);

  /// The transform frame -> grid_frame at stamp: the identity for grid_frame, map_origin for
  /// frame_id or an empty frame, else tf2's. Throws InvalidInput naming the frames and the stamp
  /// for any failure of tf2 (unknown frame, extrapolation, a stamp out of range).
  Eigen::Isometry3d lookup(const std::string& frame, const ros::Time& stamp,
                           const char* what) const;
  /// Transforms a pose into grid_frame after checking its orientation (see
  /// checkedOrientation); throws InvalidInput naming the problem.
  GridPose toPlanningFrame(const std::string& frame, const ros::Time& stamp,
                           const geometry_msgs::Pose& p, const char* what) const;
  /// The robot's pose from tf: robot_frame -> grid_frame at the latest time, waiting up to
  /// ~transform_timeout. Throws InvalidInput naming both frames and what tf2 said.
  GridPose robotPose(const char* what) const;
  /// Publishes grid_frame -> frame_id (translation map_origin) on /tf_static.
  void publishFrames();
  /// Runs a callback body; any exception becomes status "error" naming the callback, never a
  /// crash (a nodelet's exception would take the whole manager down).
  void guarded(const char* callback, const std::function<void()>& body) noexcept;
  /// The start to plan from, by ~start_source (auto: the latest ~start, else the latest ~odom,
  /// else the robot's pose from tf). Takes mutex_ itself: call without it (tf may wait).
  std::optional<Vec3> currentStart(std::string& why) const;
  /// Drops the unstarted request and cancels the running one.
  void cancelAll();
  void submit(const Request& r);
  /// Why `path` (grid_frame) is no longer valid on `world` from the point nearest `from` on (the
  /// segment checks of the path's ends, whySegmentRefused), or "" when it still is.
  std::string whyPathBlocked(const World& world, const std::vector<Vec3>& path,
                             const Vec3& from) const;
  /// ~replan_period_s: replans the current goal from the current start, unless a plan runs.
  void onReplanTimer();
  void workerLoop();
  /// planRequest (request.hpp) on the world's map and lattice: snap, pitch window, graph,
  /// optimum, colony, refinement. keepGoing false cancels it; `progress` hears every report
  /// (besides /diagnostics).
  Outcome solve(const World& world, const Request& r, const std::function<bool()>& keepGoing,
                const ProgressCallback& progress = {}) const;
  /// What o.path is: the refined path by default, the raw one with ~publish_raw_path or when the
  /// refinement fails without vehicle limits (PlanOutcome::deliveredPath), else nothing.
  void choosePath(Outcome& o) const;
  /// solve(), with any unexpected exception turned into status "error" (never a crash).
  Outcome solveSafely(const World& world, const Request& r, const std::function<bool()>& keepGoing,
                      const ProgressCallback& progress = {}) const;
  /// Publishes ~status (and the path on ~plan when planTopic) and returns it. Call with
  /// publishMutex_ held.
  diagnostic_msgs::DiagnosticStatus publish(const Outcome& o, const Request& r,
                                            bool planTopic = true);
  /// Publishes a refused input's status. With `replaces` (a goal or a start) it also cancels the
  /// current request and clears ~plan; a refused cloud leaves both alone.
  void publishRejection(const std::string& status, const std::string& message,
                        const std::string& origin, bool replaces = true);
  /// The path in frame_id: each pose faces along the path, the last one takes `goal`.
  /// With `eta` (seconds after `stamp`, one per position) each pose's stamp is stamp + eta.
  nav_msgs::Path toPath(const std::vector<Vec3>& positions, const ros::Time& stamp,
                        const Eigen::Quaterniond& goal = Eigen::Quaterniond::Identity(),
                        const std::vector<double>* eta = nullptr) const;
  /// o's path as toPath gives it, stamped now: with a current field, the departure (now) plus
  /// each pose's ETA through it.
  nav_msgs::Path pathOf(const Outcome& o, const Request& r) const;
  /// ~markers (map_markers.hpp pathMarkers): the path, and lastRaw_ (the raw lattice path) when
  /// the path shown is the refined one, its ends, the live obstacles.
  void publishMarkers(const World& world, const nav_msgs::Path* path);
  /// ~map_markers, latched, once per map (map_markers.hpp mapMarkers): seabed or voxels, box.
  void publishMapMarkers();

  /// A copy of the frames (map_origin may move on a ~load_map with reorigin).
  Frames frames() const {
    std::lock_guard<std::mutex> lk(framesMutex_);
    return frames_;
  }

  Config cfg_;
  mutable std::mutex framesMutex_;              // guards frames_ (a leaf: taken alone)
  Frames frames_;                               // grid_frame, frame_id, map_origin (frames.hpp)
  std::shared_ptr<const AnyMap> base_;          // the static map from ~map_file
  Lattice baseLattice_;                         // its lattice, before any ~cloud_in obstacles
  std::shared_ptr<const AnySourceMap> source_;  // the same map by type, for ~map_markers
  ros::NodeHandle nh_, pnh_, topicPnh_, servicePnh_, loadMapPnh_, actionPnh_;
  // Own callback queues and spinners for the topics, make_plan and load_map: make_plan may plan
  // for a while without delaying goals, a map that takes long to load never delays make_plan or
  // the topics (issue 25), and nothing goes through the nodelet's queue, which (nodelet 1.10,
  // ros/nodelet_core#106/#108) can lose a subscriber for good when a message arrives before
  // onInit() has returned.
  ros::CallbackQueue topicQueue_, serviceQueue_, loadMapQueue_, actionQueue_;
  std::unique_ptr<ros::AsyncSpinner> topicSpinner_, serviceSpinner_, loadMapSpinner_,
      actionSpinner_;
  ros::Subscriber startSub_, goalSub_, odomSub_, cloudSub_, octomapSub_, elevationSub_,
      elevationInfoSub_;
  std::optional<nav_msgs::MapMetaData> elevationInfo_;  // the latest; load_map's thread only
  ros::Publisher planPub_, markerPub_, mapMarkerPub_, currentMarkerPub_, statusPub_, boundsPub_;
  ros::ServiceServer planSrv_, loadMapSrv_, loadCurrentsSrv_;
  std::unique_ptr<tf2_ros::Buffer> tf_;
  std::unique_ptr<tf2_ros::TransformListener> tfListener_;
  std::unique_ptr<tf2_ros::StaticTransformBroadcaster> staticTf_;

  mutable std::mutex mutex_;  // guards everything below
  std::condition_variable wake_;
  std::shared_ptr<const World> world_;
  std::shared_ptr<const CurrentsFile> currents_;   // the current field (null: still water)
  std::string currentsFile_;                       // the file it came from
  std::optional<Request> pending_;                 // the one-slot mailbox
  std::optional<std::vector<Vec3>> pendingCloud_;  // the latest unprocessed cloud
  std::optional<Vec3> start_, odomStart_;          // latest inputs in grid_frame
  std::optional<GridPose> goal_;
  std::atomic<std::uint64_t> generation_{0};  // bumped by every submit: cancels older plans
  std::atomic<bool> stop_{false};
  std::uint64_t statusSeq_ = 0;
  std::mutex publishMutex_;  // orders ~plan/~status output; guards lastPath_ and lastRaw_
  nav_msgs::Path lastPath_;
  std::vector<Vec3> lastGridPath_;       // lastPath_'s positions in grid_frame
  std::vector<Vec3> lastRaw_;            // the raw lattice path behind lastPath_, for the markers
  std::vector<SpeedSample> lastSpeeds_;  // lastPath_'s ground speed through the current field
  std::thread worker_;
  std::atomic<bool> busy_{false};  // the worker is planning
  ros::Timer replanTimer_;
  // ~load_map: guards base_, baseLattice_, mapFile_, mapSource_ and buildWorld(); taken before
  // mutex_ and publishMutex_, never while holding them.
  mutable std::mutex mapMutex_;
  std::string mapFile_, mapSource_;
  std::atomic<bool> planPathCancel_{false};  // ~plan_path's goal was preempted (cancel, newer goal)
  // Last, so that they go first: their threads call into the members above.
  std::unique_ptr<PlannerDiagnostics> diagnostics_;
  std::unique_ptr<ReconfigureServer> reconfigure_;
  std::unique_ptr<actionlib::SimpleActionServer<iaco3d::PlanPathAction>> planPath_;
};

}  // namespace iaco3d::ros1
