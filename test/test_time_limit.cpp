// Issue 23 item 5: time_limit_s bounds the whole request. Every stage polls the request's
// Termination (the graph build pass by pass, the global route's search and its legs, the optimum,
// the colonies, the refinement), so a request returns within a little work of its deadline.
//
// The deadlines here are on the process's CPU clock (Termination's injected clock) and the
// requests run on one thread: the work a request does after its deadline then does not depend on
// how loaded the machine is, so neither do these tests. Each sweeps the deadline across the whole
// unlimited request (fractions of its CPU time), so that it falls inside every stage, and bounds
// the CPU time spent past it. One wall-clock test, with a generous bound, stands for the front
// ends.
#include <gtest/gtest.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "fixtures.hpp"
#include "iaco3d/iaco3d.hpp"

namespace iaco3d {
namespace {

/// CPU seconds of the process (every thread; the tests plan on one).
double cpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

/// A termination on the CPU clock that fires `seconds` of CPU time from now (inf: only the
/// request's time_limit_s, which within() then measures on the same clock).
Termination cpuDeadline(double seconds = kInf) {
  return Termination(std::function<bool()>(), seconds, &cpuSeconds);
}

/// A map, its lattice and a crossing.
struct Scene {
  std::string name;
  BathymetryMap map;
  Lattice lattice;
  Index3 start = Index3::Zero(), goal = Index3::Zero();

  Scene(std::string n, const std::string& file, BathymetryOptions o, int levels)
      : name(std::move(n)),
        map(readEsriAscii(test::sourcePath("data/" + file)), o),
        lattice(Lattice::fromMap(map, map.defaultGeometry(levels))) {}

  /// The feasible node of p's column nearest to p's level.
  Index3 feasibleNear(const Vec3& p) const {
    const Index3 n = lattice.geometry().nearest(p);
    for (int d = 0; d < lattice.shape()[2]; ++d)
      for (int k : {n[2] - d, n[2] + d})
        if (lattice.feasible(Index3(n[0], n[1], k))) return Index3(n[0], n[1], k);
    ADD_FAILURE() << name << ": no feasible node in the column of " << detail::str(p);
    return n;
  }
  /// The node one level above the lowest feasible node of column (i, j).
  Index3 overSeabed(int i, int j) const {
    for (int k = 0; k + 1 < lattice.shape()[2]; ++k)
      if (lattice.feasible(Index3(i, j, k))) return Index3(i, j, k + 1);
    return Index3(i, j, lattice.shape()[2] - 1);
  }
};

/// The held-out canyon crossed diagonally on one plane lattice (312 × 291 × 4 nodes).
const Scene& canyon() {
  static const Scene s = [] {
    Scene c("canyon", "f_juan_de_fuca_canyon_312x291.asc", {}, 4);
    c.start = c.overSeabed(0, 240);
    c.goal = c.overSeabed(311, 20);
    return c;
  }();
  return s;
}

/// From inside the Strait of Juan de Fuca round Cape Flattery, the crossing of bench_time_limit on
/// the real coast at 53 levels (179 × 106 × 53 = 1,005,622 nodes): no plane lattice joins the
/// ends, so the request plans along the global route and its legs.
const Scene& coast() {
  static const Scene s = [] {
    Scene c("coast", "e_juan_de_fuca_coast_179x106.asc", {20.0, 0.0}, 53);
    c.start = c.feasibleNear(Vec3(424200, 5346300, -100));
    c.goal = c.feasibleNear(Vec3(363200, 5333300, -50));
    return c;
  }();
  return s;
}

/// The request of `s` with `limit` (on the clock of `stop`), one thread; `refineAt`: when the
/// refinement began (the clock of `now`), unchanged when it never did.
PlanOutcome request(const Scene& s, double limit, const Termination& stop = {},
                    double* refineAt = nullptr, double (*now)() = nullptr) {
  RequestOptions o;
  o.planner.search.threads = 1;
  o.planner.time_limit_s = limit;
  const ProgressCallback progress = [&](const Progress& p) {
    if (refineAt && p.stage == Stage::kRefine && *refineAt == kInf) *refineAt = now();
  };
  return planRequest(s.map, s.lattice,
                     PlanRequest{Endpoint::node(s.start), Endpoint::node(s.goal), 1, nullptr}, o,
                     stop, progress);
}

/// The deadlines of the sweeps: these fractions of the unlimited CPU time.
const std::vector<double>& fractions() {
  static const std::vector<double> f{0.02, 0.05, 0.1,  0.15, 0.2,  0.25, 0.3,  0.35, 0.4,
                                     0.45, 0.5,  0.55, 0.6,  0.65, 0.7,  0.75, 0.8,  0.9};
  return f;
}

/// The CPU time a stopped stage may still take: 2 ms and 3 % of the unlimited CPU time. Before
/// the stages polled their Termination throughout, the tail of the graph build (compaction,
/// safety grade, heuristic terms) overran its deadline by up to 30 ms of a 180 ms build here.
double margin(double whole) { return 0.002 + 0.03 * whole; }

/// Up to three tries of `attempt` (which returns the CPU seconds it ran past its bound, and
/// records what it needs), until one is within `bound`; returns the least. On a virtual machine
/// the CPU clock also counts the time the hypervisor takes the CPU away, which can inflate one
/// measurement by a few ms; work done past a deadline inflates every try.
template <class F>
double leastOfThree(double bound, F&& attempt) {
  double least = kInf;
  for (int k = 0; k < 3 && least > bound; ++k) least = std::min(least, attempt());
  return least;
}

double fakeNow = 0;  // the injected clock of the test below [s]
double fakeClock() { return fakeNow; }

TEST(TimeLimit, AnInjectedClockDrivesTheDeadlineAndEveryDeadlineWithinIt) {
  fakeNow = 100;
  const Termination t(std::function<bool()>(), 1.0, &fakeClock);
  EXPECT_FALSE(t());
  EXPECT_DOUBLE_EQ(t.remainingSeconds(), 1.0);
  fakeNow = 100.5;
  const Termination sooner = t.within(0.25);  // fires at 100.75, on the same clock
  const Termination later = t.within(5.0);    // no later than t's own deadline
  fakeNow = 100.7;
  EXPECT_FALSE(sooner());
  fakeNow = 100.75;
  EXPECT_TRUE(sooner.expired());
  EXPECT_FALSE(later());
  fakeNow = 101;
  EXPECT_TRUE(t.expired());
  EXPECT_TRUE(later.expired());
  EXPECT_FALSE(t.cancelled());
  EXPECT_FALSE(Termination(std::function<bool()>(), kInf, &fakeClock).within(kInf)());
}

TEST(TimeLimit, ASharedPollCallsThePredicateUntilItFiresAndNeverAfter) {
  int calls = 0;
  const Termination t([&calls] { return ++calls >= 3; }, kInf);
  SharedPoll poll(t);
  EXPECT_FALSE(poll());
  EXPECT_FALSE(poll());
  EXPECT_FALSE(poll.fired());
  EXPECT_TRUE(poll());  // the third call fires
  EXPECT_TRUE(poll.fired());
  EXPECT_TRUE(poll.cancelled()) << "through the predicate, not the deadline";
  const int after = calls;
  for (int k = 0; k < 10; ++k) EXPECT_TRUE(poll());
  EXPECT_EQ(calls, after) << "a fired poll answers without calling the predicate again";
}

TEST(TimeLimit, EveryPassOfTheGraphBuildStopsWithinALittleWorkOfItsDeadline) {
  const Scene& s = canyon();
  SearchOptions so;
  so.threads = 1;
  const double c0 = cpuSeconds();
  const SearchGraph full(s.lattice, s.map, s.start, s.goal, so);
  const double whole = cpuSeconds() - c0;
  ASSERT_TRUE(full.reachable());
  ASSERT_GT(whole, 0.02) << "a build too small to sweep";
  for (double f : fractions()) {
    const double limit = f * whole;
    std::optional<SearchGraph> stopped;
    const double over = leastOfThree(margin(whole), [&] {
      stopped.reset();
      const double t0 = cpuSeconds();
      stopped.emplace(s.lattice, s.map, s.start, s.goal, so, cpuDeadline(limit));
      return cpuSeconds() - t0 - limit;
    });
    EXPECT_LE(over, margin(whole))
        << "deadline at " << f << " of the build's " << whole << " s CPU: " << over << " s past it";
    const SearchGraph& g = *stopped;
    if (g.status() != Status::kSuccess) {
      EXPECT_EQ(g.status(), Status::kTimedOut);
      EXPECT_FALSE(g.reachable()) << "a stopped build leaves an empty graph";
      EXPECT_EQ(g.edgeCount(), 0);
      EXPECT_EQ(g.liveNodeCount(), 0);
      EXPECT_EQ(planOptimal(g).status, Status::kTimedOut);
    } else {
      EXPECT_EQ(g.edgeCount(), full.edgeCount()) << "a build that finished is the whole graph";
    }
  }
}

/// Sweeps time_limit_s (on the CPU clock) over the unlimited request of `s`: the search stages
/// end by their share of the limit ((1 − kRefineShare) · limit) and the request by the limit,
/// each within margin(); a path delivered is a refined one; a stopped request says so, and one
/// stopped before any path names the stage.
void expectTheRequestStopsInTime(const Scene& s) {
  const double c0 = cpuSeconds();
  const PlanOutcome full = request(s, kInf);
  const double whole = cpuSeconds() - c0;
  ASSERT_EQ(full.status, RequestStatus::kSuccess) << s.name << ": " << full.message;
  ASSERT_GT(whole, 0.03) << s.name << ": a request too small to sweep";
  for (double f : fractions()) {
    const double limit = f * whole;
    PlanOutcome o;
    double searchOver = 0, over = 0;  // past the search stages' share, past the limit [s CPU]
    leastOfThree(margin(whole), [&] {
      double refineAt = kInf;
      const double t0 = cpuSeconds();
      o = request(s, limit, cpuDeadline(), &refineAt, &cpuSeconds);
      const double end = cpuSeconds();
      searchOver = std::min(refineAt, end) - t0 - (1 - kRefineShare) * limit;
      over = end - t0 - limit;
      return std::max(searchOver, over);
    });
    const std::string what = s.name + ", limit " + std::to_string(f) + " of the request's " +
                             std::to_string(whole) + " s CPU (" + toString(o.status) + ": " +
                             o.message + "): ";
    EXPECT_LE(searchOver, margin(whole))
        << what << "the search stages ran " << searchOver << " s past their share";
    EXPECT_LE(over, margin(whole)) << what << over << " s past it";
    if (const RunOutcome* best = o.best()) {
      EXPECT_EQ(o.deliveredPath(*best), &best->refined.positions)
          << what << "the refinement runs inside the limit: a path delivered is refined";
    }
    if (o.status == RequestStatus::kSuccess) continue;
    EXPECT_EQ(o.status, RequestStatus::kTimedOut) << what;
    if (!o) {
      EXPECT_NE(o.message.find("time limit"), std::string::npos)
          << what << "a request stopped before any path says where";
    }
  }
}

TEST(TimeLimit, ARequestOnOnePlaneLatticeStopsWithinALittleWorkOfItsLimit) {
  expectTheRequestStopsInTime(canyon());
}

TEST(TimeLimit, ARequestAlongTheGlobalRouteStopsWithinALittleWorkOfItsLimit) {
  const Scene& s = coast();
  ASSERT_TRUE(request(s, kInf).route.has_value()) << "the crossing must need the route";
  expectTheRequestStopsInTime(s);
}

TEST(TimeLimit, TheRouteStoppedBeforeItsGoalNamesTheRouteSearch) {
  const Scene& s = coast();
  // The graph build is polled plane by plane, the route search every 256 expansions: a limit
  // that ends inside the A* search stops it there.
  const double c0 = cpuSeconds();
  const PlanOutcome full = request(s, kInf);
  const double whole = cpuSeconds() - c0;
  ASSERT_TRUE(full.route.has_value());
  bool namedTheRoute = false;
  for (double f : fractions()) {
    const PlanOutcome o = request(s, f * whole, cpuDeadline());
    if (o.route && !o.route->route) {
      EXPECT_EQ(o.status, RequestStatus::kTimedOut) << o.message;
      EXPECT_NE(o.message.find("global route search"), std::string::npos) << o.message;
      namedTheRoute = true;
    }
  }
  EXPECT_TRUE(namedTheRoute) << "no limit of the sweep ended inside the route search";
}

TEST(TimeLimit, FiftyMillisecondsOnAMillionNodeCoastReturnWithinHalfASecond) {
  // The one wall-clock test, generous (the machine may be shared): the coast crossing above on
  // two threads, as a front end plans it. It guards against a gross regression; the CPU-clock
  // tests above are the ones that fail without the polls.
  const Scene& s = coast();
  ASSERT_GT(s.lattice.geometry().size(), 1000000);
  RequestOptions o;
  o.planner.search.threads = 2;
  o.planner.time_limit_s = 0.05;
  const auto t0 = std::chrono::steady_clock::now();
  const PlanOutcome out =
      planRequest(s.map, s.lattice,
                  PlanRequest{Endpoint::node(s.start), Endpoint::node(s.goal), 1, nullptr}, o);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(wall, 0.05 + 0.45) << toString(out.status) << ": " << out.message;
  EXPECT_TRUE(out.status == RequestStatus::kTimedOut || out.status == RequestStatus::kSuccess)
      << out.message;
}

}  // namespace
}  // namespace iaco3d
