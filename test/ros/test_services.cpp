// rostest client (services.test) for the planner's run-time interfaces: /diagnostics
// (diagnostics.hpp), ~load_map and ~map_bounds (map_loading.hpp), dynamic_reconfigure's
// ~set_parameters, ~parameter_descriptions and ~parameter_updates (reconfigure.hpp).
//
// Private parameters: ~planner (the planner's namespace), ~data_dir (the bundled maps).
// The cases run in the order written (gtest keeps it): the reconfigure cases leave the node with
// the options they set, the map cases leave it on the map they loaded.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <diagnostic_msgs/DiagnosticStatus.h>
#include <dynamic_reconfigure/Config.h>
#include <dynamic_reconfigure/ConfigDescription.h>
#include <dynamic_reconfigure/Reconfigure.h>
#include <gtest/gtest.h>
#include <nav_msgs/GetPlan.h>
#include <ros/ros.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>

#include "../../src/ros/reconfigure.hpp"
#include "iaco3d/LoadMap.h"
#include "iaco3d/MapBounds.h"

namespace {

namespace dr = dynamic_reconfigure;
using iaco3d::Vec3;

std::string value(const diagnostic_msgs::DiagnosticStatus& st, const std::string& key) {
  for (const auto& kv : st.values)
    if (kv.key == key) return kv.value;
  return "<missing " + key + ">";
}

bool waitFor(const std::function<bool()>& pred, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end && ros::ok()) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return pred();
}

geometry_msgs::PoseStamped pose(const Vec3& p) {
  geometry_msgs::PoseStamped s;
  s.header.frame_id = "utm";  // services.test runs the node with one frame (frame_id = utm)
  s.pose.position.x = p.x(), s.pose.position.y = p.y(), s.pose.position.z = p.z();
  s.pose.orientation.w = 1;
  return s;
}

// Lattice nodes (0, 10, 5) and (20, 4, 6) of the flat shelf (docs/ros.md), and the README's pair
// on the steep slope; neither pair lies inside the other map's lattice.
const Vec3 kShelfStart(283200, 5416800, -47.6), kShelfGoal(303200, 5410800, -38.08);
const Vec3 kSlopeStart(280300, 5344800, -600), kSlopeGoal(300300, 5342800, -250);

/// The planner's outputs this test reads, collected as they arrive.
class Services : public ::testing::Test {
 protected:
  void SetUp() override {
    ros::NodeHandle pnh("~");
    pnh.param<std::string>("planner", ns_, "/iaco3d_planner");
    pnh.param<std::string>("data_dir", data_, "");
    ASSERT_TRUE(ros::service::waitForService(ns_ + "/make_plan", ros::Duration(30)));
    ASSERT_TRUE(ros::service::waitForService(ns_ + "/load_map", ros::Duration(10)));
    ASSERT_TRUE(ros::service::waitForService(ns_ + "/set_parameters", ros::Duration(10)));
    statusSub_ = nh_.subscribe<diagnostic_msgs::DiagnosticStatus>(
        ns_ + "/status", 20, [this](const diagnostic_msgs::DiagnosticStatus::ConstPtr& m) {
          std::lock_guard<std::mutex> lk(mutex_);
          statuses_.push_back(*m);
        });
    diagSub_ = nh_.subscribe<diagnostic_msgs::DiagnosticArray>(
        "/diagnostics", 50, [this](const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
          std::lock_guard<std::mutex> lk(mutex_);
          for (const auto& s : m->status) diagnostics_.push_back(s);
        });
    boundsSub_ = nh_.subscribe<iaco3d::MapBounds>(ns_ + "/map_bounds", 5,
                                                  [this](const iaco3d::MapBounds::ConstPtr& m) {
                                                    std::lock_guard<std::mutex> lk(mutex_);
                                                    bounds_.push_back(*m);
                                                  });
    updatesSub_ = nh_.subscribe<dr::Config>(ns_ + "/parameter_updates", 5,
                                            [this](const dr::Config::ConstPtr& m) {
                                              std::lock_guard<std::mutex> lk(mutex_);
                                              updates_.push_back(*m);
                                            });
    // ~status is latched: a case must not take the previous case's last status for its own.
    waitFor([this] { return count(statuses_) > 0; }, 2);
    {
      std::lock_guard<std::mutex> lk(mutex_);
      for (const auto& st : statuses_) seqFloor_ = std::max(seqFloor_, seqOf(st));
    }
    descriptionSub_ = nh_.subscribe<dr::ConfigDescription>(
        ns_ + "/parameter_descriptions", 1, [this](const dr::ConfigDescription::ConstPtr& m) {
          std::lock_guard<std::mutex> lk(mutex_);
          description_ = *m;
        });
  }

  static long seqOf(const diagnostic_msgs::DiagnosticStatus& st) {
    const std::string v = value(st, "seq");
    return v.empty() || v[0] == '<' ? -1 : std::stol(v);
  }

  /// make_plan, then the ~status it published (nullopt when none arrives).
  std::optional<diagnostic_msgs::DiagnosticStatus> makePlan(const Vec3& s, const Vec3& g,
                                                            nav_msgs::Path* path = nullptr) {
    const std::size_t before = count(statuses_);
    nav_msgs::GetPlan srv;
    srv.request.start = pose(s), srv.request.goal = pose(g);
    if (!ros::service::call(ns_ + "/make_plan", srv)) return std::nullopt;
    if (path) *path = srv.response.plan;
    return newStatus(before, "make_plan");
  }

  /// The first ~status after the first `before` ones from request `origin`.
  std::optional<diagnostic_msgs::DiagnosticStatus> newStatus(std::size_t before,
                                                             const std::string& origin) {
    std::optional<diagnostic_msgs::DiagnosticStatus> found;
    waitFor(
        [&] {
          std::lock_guard<std::mutex> lk(mutex_);
          for (std::size_t n = before; n < statuses_.size(); ++n)
            if (value(statuses_[n], "request") == origin && seqOf(statuses_[n]) > seqFloor_)
              return found = statuses_[n], true;
          return false;
        },
        10);
    return found;
  }

  /// ~set_parameters with the given changes; false when the call failed (a refused change
  /// answers true, with the reason as the string "refused" in *applied).
  bool reconfigure(const dr::Config& changes, dr::Config* applied = nullptr) {
    dr::Reconfigure srv;
    srv.request.config = changes;
    const bool ok = ros::service::call(ns_ + "/set_parameters", srv);
    if (ok && applied) *applied = srv.response.config;
    return ok;
  }

  /// A change of one parameter of the given list (ints, doubles, bools, strs).
  template <class Param, class Value>
  static dr::Config one(std::vector<Param> dr::Config::*list, const std::string& name, Value v) {
    dr::Config c;
    Param p;
    p.name = name, p.value = v;
    (c.*list).push_back(p);
    return c;
  }
  static dr::Config ints(const std::string& name, int v) { return one(&dr::Config::ints, name, v); }
  static dr::Config doubles(const std::string& name, double v) {
    return one(&dr::Config::doubles, name, v);
  }
  static dr::Config bools(const std::string& name, bool v) {
    return one(&dr::Config::bools, name, v);
  }
  static dr::Config strs(const std::string& name, const std::string& v) {
    return one(&dr::Config::strs, name, v);
  }
  static std::optional<std::string> strIn(const dr::Config& c, const std::string& name) {
    for (const auto& p : c.strs)
      if (p.name == name) return p.value;
    return std::nullopt;
  }
  static std::optional<int> intIn(const dr::Config& c, const std::string& name) {
    for (const auto& p : c.ints)
      if (p.name == name) return p.value;
    return std::nullopt;
  }

  template <class T>
  std::size_t count(const std::vector<T>& v) {
    std::lock_guard<std::mutex> lk(mutex_);
    return v.size();
  }

  iaco3d::LoadMap::Response loadMap(const std::string& file) {
    iaco3d::LoadMap srv;
    srv.request.map_file = file;
    EXPECT_TRUE(ros::service::call(ns_ + "/load_map", srv)) << "~load_map call failed";
    return srv.response;
  }

  /// A copy of the latest ~map_bounds (the default when none arrived).
  iaco3d::MapBounds lastBounds(bool first = false) {
    std::lock_guard<std::mutex> lk(mutex_);
    if (bounds_.empty()) return {};
    return first ? bounds_.front() : bounds_.back();
  }

  ros::NodeHandle nh_;
  std::string ns_, data_;
  std::mutex mutex_;
  std::vector<diagnostic_msgs::DiagnosticStatus> statuses_, diagnostics_;
  std::vector<iaco3d::MapBounds> bounds_;
  std::vector<dr::Config> updates_;
  std::optional<dr::ConfigDescription> description_;
  long seqFloor_ = -1;  ///< the latched ~status's seq at SetUp
  // Last: they go first, so that no callback runs into a destroyed member.
  ros::Subscriber statusSub_, diagSub_, boundsSub_, updatesSub_, descriptionSub_;
};

// --- /diagnostics ------------------------------------------------------------------------------

TEST_F(Services, DiagnosticsCarryTheNodeNameAndTheLastRequest) {
  const std::string name = ns_.substr(1) + ": planner";
  ASSERT_TRUE(waitFor(
      [&] {
        std::lock_guard<std::mutex> lk(mutex_);
        return std::any_of(diagnostics_.begin(), diagnostics_.end(),
                           [&](const auto& s) { return s.name == name; });
      },
      10))
      << "no status named '" << name << "' on /diagnostics";
  const auto st = makePlan(kShelfStart, kShelfGoal);
  ASSERT_TRUE(st);
  ASSERT_EQ(value(*st, "status"), "success") << st->message;
  // The next /diagnostics update reports that request: its level, message and key/values.
  const std::size_t before = count(diagnostics_);
  diagnostic_msgs::DiagnosticStatus d;
  ASSERT_TRUE(waitFor(
      [&] {
        std::lock_guard<std::mutex> lk(mutex_);
        for (std::size_t n = before; n < diagnostics_.size(); ++n)
          if (diagnostics_[n].name == name && value(diagnostics_[n], "seq") == value(*st, "seq"))
            return d = diagnostics_[n], true;
        return false;
      },
      10))
      << "/diagnostics never reported the make_plan request";
  EXPECT_EQ(d.level, st->level);
  EXPECT_EQ(d.message, st->message);
  EXPECT_EQ(d.hardware_id, "iaco3d");
  EXPECT_EQ(value(d, "state"), "idle");
  EXPECT_EQ(value(d, "length_m"), value(*st, "length_m"));
}

// --- dynamic_reconfigure ------------------------------------------------------------------------

TEST_F(Services, ReconfigureDescriptionComesFromTheTables) {
  ASSERT_TRUE(waitFor(
      [&] {
        std::lock_guard<std::mutex> lk(mutex_);
        return description_.has_value();
      },
      10));
  std::lock_guard<std::mutex> lk(mutex_);
  ASSERT_EQ(description_->groups.size(), 1u);
  const auto& params = description_->groups[0].parameters;
  std::vector<std::string> names;
  iaco3d::ros1::LiveOptions().visit([&](const auto&, const iaco3d::FieldInfo& f) {
    names.push_back(iaco3d::ros1::parameterName(f.name));
  });
  ASSERT_EQ(params.size(), names.size());
  for (std::size_t n = 0; n < names.size(); ++n) EXPECT_EQ(params[n].name, names[n]);
  const auto type = [&](const std::string& n) {
    for (const auto& p : params)
      if (p.name == n) return p.type;
    return std::string("<missing>");
  };
  EXPECT_EQ(type("iterations"), "int");
  EXPECT_EQ(type("time_limit"), "double");
  EXPECT_EQ(type("algorithm"), "str");
  EXPECT_EQ(type("seed"), "str");  // 64 bits: a string of digits
  EXPECT_EQ(type("shortcut"), "bool");
  EXPECT_EQ(intIn(description_->min, "iterations"), 1);
  EXPECT_EQ(intIn(description_->max, "iterations"), 100000000);
  EXPECT_EQ(intIn(description_->dflt, "iterations"), 100);  // config/iaco3d.yaml
}

TEST_F(Services, ReconfigureChangesTheNextPlan) {
  // The status's iterations are those run: no stop at the optimum (issue 23 item 5), so that they
  // are the configured ones.
  ASSERT_TRUE(reconfigure(bools("stop_at_optimum", false)));
  const auto before = makePlan(kShelfStart, kShelfGoal);
  ASSERT_TRUE(before);
  ASSERT_EQ(value(*before, "status"), "success") << before->message;
  ASSERT_EQ(value(*before, "iterations"), "100");
  dr::Config applied;
  ASSERT_TRUE(reconfigure(ints("iterations", 7), &applied));
  EXPECT_EQ(intIn(applied, "iterations"), 7);
  EXPECT_TRUE(waitFor(
      [&] {
        std::lock_guard<std::mutex> lk(mutex_);
        return !updates_.empty() && intIn(updates_.back(), "iterations") == 7;
      },
      5))
      << "~parameter_updates does not show iterations 7";
  const auto after = makePlan(kShelfStart, kShelfGoal);
  ASSERT_TRUE(after);
  EXPECT_EQ(value(*after, "status"), "success") << after->message;
  EXPECT_EQ(value(*after, "iterations"), "7");
}

TEST_F(Services, ReconfigureRefusesABadValueAndKeepsTheOldOne) {
  dr::Config nine = ints("iterations", 9);
  nine.bools = bools("stop_at_optimum", false).bools;  // the iterations run are the configured
  ASSERT_TRUE(reconfigure(nine));
  struct Bad {
    dr::Config change;
    std::vector<std::string> named;  // what the refusal must name
  };
  const std::vector<Bad> bad = {
      {ints("iterations", 0), {"iterations", "0", "1 .. 100000000"}},
      {doubles("rho", 1.5), {"rho", "1.5", "out of range"}},
      {strs("algorithm", "dijkstra"), {"algorithm", "dijkstra", "iaco, aco, optimal"}},
      {strs("seed", "-3"), {"seed", "-3", "decimal digits"}},
      {ints("levels", 5), {"levels", "cannot be reconfigured"}},
      {doubles("iterations", 5.0), {"iterations", "wrong type"}},
      {ints("ants", 1), {"ants"}},  // IACO needs two ants: the cross-field rule
  };
  for (const Bad& b : bad) {
    const std::size_t n = count(statuses_);
    // The reply: the values in force (the old ones) and the reason as the string "refused".
    dr::Config reply;
    ASSERT_TRUE(reconfigure(b.change, &reply)) << b.named[0] << ": the call failed";
    const std::optional<std::string> why = strIn(reply, "refused");
    ASSERT_TRUE(why) << b.named[0] << ": accepted (no 'refused' in the reply)";
    for (const std::string& s : b.named)
      EXPECT_NE(why->find(s), std::string::npos) << "'" << s << "' not in the reply: " << *why;
    EXPECT_EQ(intIn(reply, "iterations"), 9);
    const auto st = newStatus(n, "set_parameters");
    ASSERT_TRUE(st) << b.named[0] << ": no ~status for the refusal";
    EXPECT_EQ(value(*st, "status"), "invalid_parameter");
    for (const std::string& s : b.named)
      EXPECT_NE(st->message.find(s), std::string::npos) << "'" << s << "' not in: " << st->message;
  }
  // The old value stays: an empty change answers the configuration in effect, and plans use it.
  dr::Config now;
  ASSERT_TRUE(reconfigure(dr::Config(), &now));
  EXPECT_EQ(intIn(now, "iterations"), 9);
  const auto st = makePlan(kShelfStart, kShelfGoal);
  ASSERT_TRUE(st);
  EXPECT_EQ(value(*st, "iterations"), "9");
}

// --- /diagnostics during a long request ----------------------------------------------------------

TEST_F(Services, DiagnosticsShowTheStageWhileARequestRuns) {
  // An iteration cap the 3 s budget cannot reach, and no stop at the optimum (issue 23 item 5):
  // the colony runs for 3 s, then times out.
  dr::Config c = ints("iterations", 100000000);
  c.doubles = doubles("time_limit", 3.0).doubles;
  c.bools = bools("stop_at_optimum", false).bools;
  ASSERT_TRUE(reconfigure(c));
  const std::size_t before = count(diagnostics_);
  std::optional<diagnostic_msgs::DiagnosticStatus> result;
  std::thread request([&] { result = makePlan(kShelfStart, kShelfGoal); });
  diagnostic_msgs::DiagnosticStatus during;
  const bool seen = waitFor(
      [&] {
        std::lock_guard<std::mutex> lk(mutex_);
        for (std::size_t n = before; n < diagnostics_.size(); ++n)
          if (value(diagnostics_[n], "state") == "planning" &&
              value(diagnostics_[n], "stage") == "colony")
            return during = diagnostics_[n], true;
        return false;
      },
      10);
  request.join();
  ASSERT_TRUE(seen) << "no /diagnostics status in the colony stage during a 3 s request";
  EXPECT_EQ(value(during, "request"), "make_plan");
  EXPECT_EQ(value(during, "iterations"), "100000000");
  EXPECT_GT(std::stol(value(during, "iteration")), 0);
  EXPECT_GT(std::stod(value(during, "best_m")), 0);
  EXPECT_NE(during.message.find("colony run 1 of 1, iteration"), std::string::npos)
      << during.message;
  ASSERT_TRUE(result);
  EXPECT_EQ(value(*result, "status"), "timed_out") << result->message;
  dr::Config back = ints("iterations", 100);
  back.doubles = doubles("time_limit", iaco3d::kInf).doubles;
  back.bools = bools("stop_at_optimum", true).bools;
  ASSERT_TRUE(reconfigure(back));
}

// --- ~load_map and ~map_bounds -------------------------------------------------------------------

TEST_F(Services, LoadMapRefusesABadFileAndKeepsTheMap) {
  ASSERT_TRUE(waitFor([&] { return count(bounds_) > 0; }, 10)) << "~map_bounds is not latched";
  const iaco3d::MapBounds first = lastBounds(true);
  EXPECT_NE(first.map_file.find("a_flat_shelf_21x21.asc"), std::string::npos);
  EXPECT_EQ(first.shape[0], 21u);
  const std::string missing = data_ + "/no_such_map.asc";
  iaco3d::LoadMap::Response r = loadMap(missing);
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.message.find(missing), std::string::npos) << r.message;
  EXPECT_EQ(r.bounds.map_file, first.map_file);
  const std::string garbage = "/tmp/iaco3d_services_test_" + std::to_string(getpid()) + ".asc";
  std::ofstream(garbage) << "ncols 3\nnrows banana\n";
  r = loadMap(garbage);
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.message.find("nrows"), std::string::npos) << r.message;
  std::remove(garbage.c_str());
  iaco3d::LoadMap bad;  // a good file with a bad raster option
  bad.request.map_file = data_ + "/b_steep_slope_21x21.asc";
  bad.request.target_epsg = -4;
  ASSERT_TRUE(ros::service::call(ns_ + "/load_map", bad));
  EXPECT_FALSE(bad.response.success);
  EXPECT_NE(bad.response.message.find("target_epsg"), std::string::npos) << bad.response.message;
  // ... and plans still run on the shelf.
  const auto st = makePlan(kShelfStart, kShelfGoal);
  ASSERT_TRUE(st);
  EXPECT_EQ(value(*st, "status"), "success") << st->message;
}

/// Calls make_plan on the shelf pair in a thread; the seconds it took to answer, or nullopt when
/// no answer came within `bound` seconds (the call is then left to finish in the background).
std::optional<double> timedMakePlan(const std::string& ns, double bound) {
  auto done = std::make_shared<std::atomic<bool>>(false);
  auto ok = std::make_shared<std::atomic<bool>>(false);
  const auto t0 = std::chrono::steady_clock::now();
  std::thread([ns, done, ok] {
    nav_msgs::GetPlan srv;
    srv.request.start = pose(kShelfStart), srv.request.goal = pose(kShelfGoal);
    *ok = ros::service::call(ns + "/make_plan", srv) && srv.response.plan.poses.size() >= 2;
    *done = true;
  }).detach();
  if (!waitFor([&] { return done->load(); }, bound)) return std::nullopt;
  if (!*ok) return std::nullopt;
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Issue 25: a FIFO blocked ~load_map in open() for ever, and with it make_plan (one service
// queue); /dev/zero fed the ESRI header reader an endless token (2.9 GB in 12 s). Each is
// refused at once, and a make_plan issued at the same time is answered within its normal time.
TEST_F(Services, LoadMapRefusesSpecialFilesWhileMakePlanAnswers) {
  double normal = 0;  // the slowest of three make_plan calls with nothing else going on
  for (int n = 0; n < 3; ++n) {
    const std::optional<double> t = timedMakePlan(ns_, 10);
    ASSERT_TRUE(t) << "make_plan does not answer on the shelf";
    normal = std::max(normal, *t);
  }
  const double bound = std::max(0.5, 3 * normal);
  // The latched bounds reach this fixture's fresh subscriber at some point: wait for them (the
  // test had read an empty map_file under load).
  ASSERT_TRUE(waitFor([&] { return count(bounds_) > 0; }, 10)) << "~map_bounds is not latched";
  const iaco3d::MapBounds before = lastBounds();
  const std::string dir = "/tmp/iaco3d_services_special_" + std::to_string(getpid());
  ASSERT_EQ(mkdir(dir.c_str(), 0700), 0) << dir;
  const std::string fifo = dir + "/fifo.asc", zeroAsc = dir + "/zero.asc",
                    zeroBt = dir + "/zero.bt";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  ASSERT_EQ(symlink("/dev/zero", zeroAsc.c_str()), 0);
  ASSERT_EQ(symlink("/dev/zero", zeroBt.c_str()), 0);
  struct Special {
    std::string file, named;  // what the refusal must name
  };
  for (const Special& f : {Special{fifo, "FIFO"}, Special{zeroAsc, "character device"},
                           Special{zeroBt, "character device"}, Special{dir, "directory"}}) {
    auto answered = std::make_shared<std::atomic<bool>>(false);
    auto reply = std::make_shared<iaco3d::LoadMap::Response>();
    std::thread load([this, f, answered, reply] {
      iaco3d::LoadMap srv;
      srv.request.map_file = f.file;
      if (ros::service::call(ns_ + "/load_map", srv)) *reply = srv.response;
      *answered = true;
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // the load is under way
    const std::optional<double> t = timedMakePlan(ns_, bound);
    EXPECT_TRUE(t) << "make_plan unanswered for " << bound << " s (normal " << normal
                   << " s) while ~load_map reads " << f.file;
    const bool refused = waitFor([&] { return answered->load(); }, 5);
    if (!refused && f.named == "FIFO") {  // a reader blocked in open(): let it go
      const int fd = open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
      if (fd >= 0) close(fd);
    }
    if (refused || waitFor([&] { return answered->load(); }, 5))
      load.join();
    else
      load.detach();  // still reading (/dev/zero without the check): the node's memory grows
    ASSERT_TRUE(refused) << "~load_map of " << f.file << " not answered within 5 s";
    EXPECT_FALSE(reply->success) << f.file;
    EXPECT_NE(reply->message.find(f.file), std::string::npos) << reply->message;
    EXPECT_NE(reply->message.find(f.named), std::string::npos) << reply->message;
    EXPECT_EQ(reply->bounds.map_file, before.map_file) << "the current map must stay";
  }
  std::remove(fifo.c_str()), std::remove(zeroAsc.c_str()), std::remove(zeroBt.c_str());
  rmdir(dir.c_str());
  // The map in place is the one before: the shelf still plans.
  const auto st = makePlan(kShelfStart, kShelfGoal);
  ASSERT_TRUE(st);
  EXPECT_EQ(value(*st, "status"), "success") << st->message;
  EXPECT_EQ(lastBounds().map_file, before.map_file);
}

TEST_F(Services, LoadMapReplacesTheMapAndPlansOnIt) {
  const auto outside = makePlan(kSlopeStart, kSlopeGoal);
  ASSERT_TRUE(outside);
  EXPECT_EQ(value(*outside, "status"), "invalid_start") << outside->message;
  const std::size_t boundsBefore = count(bounds_);
  const iaco3d::LoadMap::Response r = loadMap(data_ + "/b_steep_slope_21x21.asc");
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.bounds.source, "bathymetry");
  EXPECT_NE(r.bounds.map_file.find("b_steep_slope_21x21.asc"), std::string::npos);
  // The slope's start and goal are inside the new bounds.
  for (const Vec3& p : {kSlopeStart, kSlopeGoal}) {
    EXPECT_GE(p.x(), r.bounds.min.x);
    EXPECT_LE(p.x(), r.bounds.max.x);
    EXPECT_GE(p.y(), r.bounds.min.y);
    EXPECT_LE(p.y(), r.bounds.max.y);
  }
  ASSERT_TRUE(waitFor([&] { return count(bounds_) > boundsBefore; }, 5))
      << "~map_bounds was not republished";
  EXPECT_EQ(lastBounds().map_file, r.bounds.map_file);
  nav_msgs::Path path;
  const auto st = makePlan(kSlopeStart, kSlopeGoal, &path);
  ASSERT_TRUE(st);
  EXPECT_EQ(value(*st, "status"), "success") << st->message;
  ASSERT_GE(path.poses.size(), 2u);
  EXPECT_NEAR(path.poses.back().pose.position.x, kSlopeGoal.x(), 1000);
  // The shelf is gone: its pair is outside the new map.
  const auto old = makePlan(kShelfStart, kShelfGoal);
  ASSERT_TRUE(old);
  EXPECT_EQ(value(*old, "status"), "invalid_start") << old->message;
}

#ifdef IACO3D_HAVE_OCTOMAP
TEST_F(Services, LoadMapTakesAnOctomapTree) {
  const iaco3d::LoadMap::Response r = loadMap(data_ + "/octomap_gap_and_overhang.bt");
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.bounds.source, "octomap");
  const auto st = makePlan(Vec3(0.5, 6.5, 3.5), Vec3(40.5, 6.5, 6.5));
  ASSERT_TRUE(st);
  EXPECT_EQ(value(*st, "status"), "success") << st->message;
}
#endif

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "iaco3d_services_test");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  return RUN_ALL_TESTS();
}
