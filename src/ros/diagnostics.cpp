// iaco3d ROS front end — the planner's status on /diagnostics (see diagnostics.hpp).
#include "diagnostics.hpp"

#include <cstdio>

#include "options_table.hpp"

namespace iaco3d::ros1 {

std::string progressMessage(const RunningRequest& r) {
  std::string s = "planning (" + r.origin + ")";
  if (!r.progress) return s + ": starting";
  const Progress& p = *r.progress;
  char buf[256];
  switch (p.stage) {
    case Stage::kColony:
      std::snprintf(buf, sizeof buf, ": colony run %d of %d, iteration %d of %d, best %.1f m",
                    p.run + 1, p.runs, p.iteration, p.iterations, p.best_m);
      break;
    case Stage::kRefine:
      std::snprintf(buf, sizeof buf, ": refinement of run %d of %d", p.run + 1, p.runs);
      break;
    default: std::snprintf(buf, sizeof buf, ": %s", toString(p.stage)); break;
  }
  char elapsed[64];
  std::snprintf(elapsed, sizeof elapsed, ", %.1f s", p.elapsed_s);
  return s + buf + elapsed;
}

PlannerDiagnostics::PlannerDiagnostics(const ros::NodeHandle& nh, const ros::NodeHandle& pnh,
                                       const std::string& node_name)
    : nh_(nh), pnh_(pnh) {
  nh_.setCallbackQueue(&queue_);
  pnh_.setCallbackQueue(&queue_);
  last_.level = diagnostic_msgs::DiagnosticStatus::OK;
  last_.message = "no request yet";
  updater_ = std::make_unique<diagnostic_updater::Updater>(nh_, pnh_, node_name);
  updater_->setHardwareID("iaco3d");
  updater_->add("planner", this, &PlannerDiagnostics::fill);
  // update() publishes once per ~diagnostic_period; poll it a few times per period.
  timer_ =
      nh_.createTimer(ros::Duration(0.1), [this](const ros::TimerEvent&) { updater_->update(); });
  spinner_ = std::make_unique<ros::AsyncSpinner>(1, &queue_);
  spinner_->start();
}

PlannerDiagnostics::~PlannerDiagnostics() {
  timer_.stop();
  if (spinner_) spinner_->stop();
}

void PlannerDiagnostics::setLast(const diagnostic_msgs::DiagnosticStatus& st) {
  std::lock_guard<std::mutex> lk(mutex_);
  last_ = st;
}

void PlannerDiagnostics::begin(const std::string& origin) {
  std::lock_guard<std::mutex> lk(mutex_);
  ++running_;
  current_ = RunningRequest{origin, std::nullopt};
}

void PlannerDiagnostics::progress(const Progress& p) {
  std::lock_guard<std::mutex> lk(mutex_);
  current_.progress = p;
}

void PlannerDiagnostics::end() {
  std::lock_guard<std::mutex> lk(mutex_);
  if (running_ > 0) --running_;
}

void PlannerDiagnostics::fill(diagnostic_updater::DiagnosticStatusWrapper& st) {
  std::lock_guard<std::mutex> lk(mutex_);
  if (running_ == 0) {
    st.summary(last_.level, last_.message);
    st.add("state", "idle");
  } else {
    st.summary(diagnostic_msgs::DiagnosticStatus::OK, progressMessage(current_));
    st.add("state", "planning");
    st.add("request", current_.origin);
    if (const auto& p = current_.progress) {
      st.add("stage", toString(p->stage));
      st.add("run", p->run + 1);
      st.add("runs", p->runs);
      st.add("iteration", p->iteration);
      st.add("iterations", p->iterations);
      st.add("best_m", yamlNumber(p->best_m));
      st.add("elapsed_s", yamlNumber(p->elapsed_s));
    }
  }
  // While planning, the last request's keys carry a "last_" prefix (its "request", "status", ...).
  const std::string prefix = running_ ? "last_" : "";
  for (const diagnostic_msgs::KeyValue& kv : last_.values) st.add(prefix + kv.key, kv.value);
}

}  // namespace iaco3d::ros1
