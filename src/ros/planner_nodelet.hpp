// iaco3d ROS front end — the planner nodelet iaco3d/PlannerNodelet: all the ROS logic.
//
// Subscribes  ~start, ~goal (geometry_msgs/PoseStamped), ~odom (nav_msgs/Odometry, when
//             ~start_from_odom), ~cloud_in (sensor_msgs/PointCloud2: occupied points)
// Publishes   ~plan (nav_msgs/Path, latched: the refined path, or the raw lattice path with
//             ~publish_raw_path), ~markers (visualization_msgs/MarkerArray, latched: the plan),
//             ~map_markers (visualization_msgs/MarkerArray, latched: the map, once per map),
//             ~status (diagnostic_msgs/DiagnosticStatus, latched: what the last request got)
// Service     ~make_plan (nav_msgs/GetPlan)
//
// Threads: topic callbacks only store inputs and hand a request to the worker through a
// one-slot mailbox (a newer request replaces an unstarted one and cancels the running one), so
// they never wait for a plan. The worker also rebuilds the lattice when a cloud arrives. Topics
// and the service each have their own callback queue and spinner thread; the service plans
// synchronously in its thread.
#pragma once

#include <diagnostic_msgs/DiagnosticStatus.h>
#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/GetPlan.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <nodelet/nodelet.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/buffer.h>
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

#include "../map_sources.hpp"
#include "frames.hpp"
#include "iaco3d/maps/any_map.hpp"
#include "iaco3d/maps/obstacle_map.hpp"
#include "iaco3d/request.hpp"
#include "parameters.hpp"

namespace iaco3d::ros1 {

/// The map and lattice a plan runs on; replaced as a whole when a cloud arrives.
struct World {
  std::shared_ptr<const AnyMap> base;
  std::shared_ptr<const ObstacleMap<AnyMap>> map;  ///< base + the latest cloud's points
  Lattice lattice;
};

/// One planning request, positions in frame_id [m].
struct Request {
  Vec3 start = Vec3::Zero(), goal = Vec3::Zero();
  double tolerance = 0;  ///< [m] snap to the nearest feasible node within it (make_plan)
  std::string origin;    ///< "goal", "start", "cloud" or "make_plan"
};

/// What a request got: published on ~status, and the path on ~plan.
struct Outcome {
  /// toString(plan.status) for a planning request (success, timed_out, cancelled, no_path,
  /// limits_unmet, invalid_start, invalid_goal, invalid_request); for an input refused before
  /// any request, invalid_start, invalid_goal, invalid_cloud or error.
  std::string status;
  std::string message;
  PlanOutcome plan;        ///< what planRequest returned (one run)
  std::vector<Vec3> path;  ///< what ~plan and make_plan give: refined, raw, or nothing
  std::string path_kind;   ///< "refined", "raw" or "" (no path)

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

  /// The transform frame -> frame_id at stamp; throws InvalidInput naming both frames and the
  /// stamp for any failure of tf2 (unknown frame, extrapolation, a stamp out of range).
  Eigen::Isometry3d lookup(const std::string& frame, const ros::Time& stamp,
                           const char* what) const;
  /// Transforms a pose's position into frame_id after checking its orientation (see
  /// checkedOrientation); throws InvalidInput naming the problem.
  Vec3 toPlanningFrame(const std::string& frame, const ros::Time& stamp,
                       const geometry_msgs::Pose& p, const char* what) const;
  /// Runs a callback body; any exception becomes status "error" naming the callback, never a
  /// crash (a nodelet's exception would take the whole manager down).
  void guarded(const char* callback, const std::function<void()>& body) noexcept;
  /// The start to plan from: the latest ~odom when start_from_odom, else the latest ~start.
  /// Call with mutex_ held.
  std::optional<Vec3> currentStart(std::string& why) const;
  /// Drops the unstarted request and cancels the running one.
  void cancelAll();
  void submit(const Request& r);
  void workerLoop();
  /// planRequest (request.hpp) on the world's map and lattice: snap, pitch window, graph,
  /// optimum, colony, refinement. keepGoing false cancels it.
  Outcome solve(const World& world, const Request& r, const std::function<bool()>& keepGoing) const;
  /// What o.path is: the refined path by default, the raw one with ~publish_raw_path or when the
  /// refinement fails without vehicle limits (PlanOutcome::deliveredPath), else nothing.
  void choosePath(Outcome& o) const;
  /// solve(), with any unexpected exception turned into status "error" (never a crash).
  Outcome solveSafely(const World& world, const Request& r,
                      const std::function<bool()>& keepGoing) const;
  /// Publishes ~status (and the path on ~plan when planTopic). Call with publishMutex_ held.
  void publish(const Outcome& o, const Request& r, bool planTopic = true);
  /// Publishes a refused input's status. With `replaces` (a goal or a start) it also cancels the
  /// current request and clears ~plan; a refused cloud leaves both alone.
  void publishRejection(const std::string& status, const std::string& message,
                        const std::string& origin, bool replaces = true);
  nav_msgs::Path toPath(const std::vector<Vec3>& positions, const ros::Time& stamp) const;
  /// ~markers (map_markers.hpp pathMarkers): the path, and lastRaw_ (the raw lattice path) when
  /// the path shown is the refined one, its ends, the live obstacles.
  void publishMarkers(const World& world, const nav_msgs::Path* path);
  /// ~map_markers, latched, once per map (map_markers.hpp mapMarkers): seabed or voxels, box.
  void publishMapMarkers();

  Config cfg_;
  std::shared_ptr<const AnyMap> base_;          // the static map from ~map_file
  Lattice baseLattice_;                         // its lattice, before any ~cloud_in obstacles
  std::shared_ptr<const AnySourceMap> source_;  // the same map by type, for ~map_markers
  Frames frames_;                               // grid_frame -> frame_id (every output)
  ros::NodeHandle nh_, pnh_, topicPnh_, servicePnh_;
  // Own callback queues and spinners for the topics and the service: the service may plan for a
  // while without delaying goals, and nothing goes through the nodelet's queue, which (nodelet
  // 1.10, ros/nodelet_core#106/#108) can lose a subscriber for good when a message arrives
  // before onInit() has returned.
  ros::CallbackQueue topicQueue_, serviceQueue_;
  std::unique_ptr<ros::AsyncSpinner> topicSpinner_, serviceSpinner_;
  ros::Subscriber startSub_, goalSub_, odomSub_, cloudSub_;
  ros::Publisher planPub_, markerPub_, mapMarkerPub_, statusPub_;
  ros::ServiceServer planSrv_;
  std::unique_ptr<tf2_ros::Buffer> tf_;
  std::unique_ptr<tf2_ros::TransformListener> tfListener_;

  mutable std::mutex mutex_;  // guards everything below
  std::condition_variable wake_;
  std::shared_ptr<const World> world_;
  std::optional<Request> pending_;                 // the one-slot mailbox
  std::optional<std::vector<Vec3>> pendingCloud_;  // the latest unprocessed cloud
  std::optional<Vec3> start_, odomStart_, goal_;   // latest inputs in frame_id
  std::atomic<std::uint64_t> generation_{0};       // bumped by every submit: cancels older plans
  std::atomic<bool> stop_{false};
  std::uint64_t statusSeq_ = 0;
  std::mutex publishMutex_;  // orders ~plan/~status output; guards lastPath_ and lastRaw_
  nav_msgs::Path lastPath_;
  std::vector<Vec3> lastRaw_;  // the raw lattice path behind lastPath_, for the markers
  std::thread worker_;
};

}  // namespace iaco3d::ros1
