// iaco3d ROS front end — the planner's status on /diagnostics (diagnostic_updater), where the
// diagnostic aggregator and rqt_robot_monitor read it.
//
// One task, "planner", named "<node name>: planner" on /diagnostics, updated every
// ~diagnostic_period seconds (diagnostic_updater's parameter, default 1 s):
//  - idle: the last request's status as ~status has it (level, message, key/values), plus
//    state = idle;
//  - while a request runs: level OK, a message naming the stage and its progress (search graph,
//    exact optimum, colony iteration k of N with the best length so far, refinement; from
//    planRequest's ProgressCallback, request.hpp), and the keys state = planning, request, stage,
//    run, runs, iteration, iterations, best_m, elapsed_s ahead of the last request's key/values.
#pragma once

#include <diagnostic_msgs/DiagnosticStatus.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "iaco3d/request.hpp"

namespace iaco3d::ros1 {

/// What a running request reports: its origin and its latest Progress.
struct RunningRequest {
  std::string origin;  ///< "goal", "start", "cloud", "make_plan"
  std::optional<Progress> progress;
};

/// The one-line summary of a running request ("planning (goal): colony run 1 of 1, iteration 37
/// of 100, best 22485.4 m, 1.2 s").
std::string progressMessage(const RunningRequest& r);

class PlannerDiagnostics {
 public:
  /// Publishes on /diagnostics from its own callback queue and thread. `node_name` is the
  /// nodelet's name (getName()), `pnh` its private node handle.
  PlannerDiagnostics(const ros::NodeHandle& nh, const ros::NodeHandle& pnh,
                     const std::string& node_name);
  ~PlannerDiagnostics();

  /// The status ~status just carried: reported until the next one.
  void setLast(const diagnostic_msgs::DiagnosticStatus& st);
  /// A request starts (several may run: the worker's and make_plan's; the latest one is shown).
  void begin(const std::string& origin);
  /// planRequest's ProgressCallback (any thread).
  void progress(const Progress& p);
  /// The request begun last ends.
  void end();

  /// An RAII scope: begin() now, end() when it goes.
  class Scope {
   public:
    Scope(PlannerDiagnostics* d, const std::string& origin) : d_(d) {
      if (d_) d_->begin(origin);
    }
    ~Scope() {
      if (d_) d_->end();
    }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    PlannerDiagnostics* d_;
  };

 private:
  void fill(diagnostic_updater::DiagnosticStatusWrapper& st);

  ros::NodeHandle nh_, pnh_;
  ros::CallbackQueue queue_;
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  ros::Timer timer_;
  std::unique_ptr<ros::AsyncSpinner> spinner_;

  std::mutex mutex_;  // guards everything below
  diagnostic_msgs::DiagnosticStatus last_;
  int running_ = 0;
  RunningRequest current_;
};

}  // namespace iaco3d::ros1
