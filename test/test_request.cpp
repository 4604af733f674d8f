// The one request pipeline (include/iaco3d/request.hpp): statuses, runs, determinism across
// thread counts, the whole-request time limit, cancellation, vehicle limits.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <limits>

#include "fixtures.hpp"
#include "iaco3d/iaco3d.hpp"

namespace iaco3d {
namespace {

const test::BundledProblem& shelf() {
  static const test::BundledProblem p("a_flat_shelf_21x21.asc");
  return p;
}

bool sameIndices(const std::vector<Index3>& a, const std::vector<Index3>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t n = 0; n < a.size(); ++n)
    if ((a[n] != b[n]).any()) return false;
  return true;
}

PlanRequest crossing(int runs = 1) {
  return PlanRequest{Endpoint::node(Index3(0, 10, 5)), Endpoint::node(Index3(20, 4, 6)), runs};
}

TEST(Request, PlansEveryStageAndReportsTheOptimumBesideTheRuns) {
  const auto& p = shelf();
  RequestOptions o;
  o.planner.colony.seed = 7;
  const PlanOutcome out = planRequest(p.map, p.lattice, crossing(3), o);
  ASSERT_EQ(out.status, RequestStatus::kSuccess) << out.message;
  ASSERT_TRUE(out);
  ASSERT_EQ(out.runs.size(), 3u);
  EXPECT_TRUE(out.optimum);
  for (std::size_t r = 0; r < out.runs.size(); ++r) {
    const RunOutcome& run = out.runs[r];
    EXPECT_EQ(run.raw.seed, 7 + r) << "run r uses seed colony.seed + r";
    EXPECT_GE(run.raw.length_m, out.optimum.length_m - 1e-9);
    ASSERT_TRUE(run.refined);
    EXPECT_LE(run.refined.length_m, run.raw.length_m + 1e-9);
    EXPECT_EQ(run.refined.positions.front(), run.raw.positions.front());
    EXPECT_EQ(run.refined.positions.back(), run.raw.positions.back());
  }
  EXPECT_GT(out.graph.live_nodes, 0);
  EXPECT_NE(out.best(), nullptr);
}

TEST(Request, TheSameSeedGivesTheSameOutcomeForAnyThreadCount) {
  const auto& p = shelf();
  std::vector<PlanOutcome> outs;
  for (int threads : {1, 2, 3}) {
    RequestOptions o;
    o.planner.search.threads = threads;
    outs.push_back(planRequest(p.map, p.lattice, crossing(4), o));
  }
  for (std::size_t t = 1; t < outs.size(); ++t)
    for (std::size_t r = 0; r < outs[0].runs.size(); ++r) {
      EXPECT_TRUE(sameIndices(outs[t].runs[r].raw.indices, outs[0].runs[r].raw.indices));
      EXPECT_EQ(outs[t].runs[r].raw.history, outs[0].runs[r].raw.history);
      EXPECT_EQ(outs[t].runs[r].refined.positions, outs[0].runs[r].refined.positions);
    }
}

TEST(Request, TheSameRequestAsTheOneCallPlannerGivesTheSamePath) {
  // planRequest's run 0 is exactly plan() on the same graph with the same options, and the
  // exact optimum's length it knows (issue 23 item 5: it stops there).
  const auto& p = shelf();
  RequestOptions o;
  o.planner.algorithm = Algorithm::kAco;
  o.planner.colony.ants = 3;  // held once: the ACO gets it (it used to need syncColony())
  const PlanOutcome out = planRequest(p.map, p.lattice, crossing(), o);
  const SearchGraph graph(p.lattice, p.map, Index3(0, 10, 5), Index3(20, 4, 6), o.planner.search);
  AcoOptions aco;
  aco.ants = 3;
  aco.known_optimum_m = planOptimal(graph).length_m;
  const PlanResult direct = Aco(graph, aco).run();
  ASSERT_TRUE(out);
  EXPECT_TRUE(sameIndices(out.runs[0].raw.indices, direct.indices));
  EXPECT_EQ(out.runs[0].raw.ant_steps, direct.ant_steps);
}

TEST(Request, BadEndsAreStatusesThatNameTheValue) {
  const auto& p = shelf();
  PlanRequest r = crossing();
  r.start = Endpoint::at(Vec3(0, 0, 0));
  PlanOutcome out = planRequest(p.map, p.lattice, r, RequestOptions{});
  EXPECT_EQ(out.status, RequestStatus::kInvalidStart);
  EXPECT_NE(out.message.find("outside the lattice"), std::string::npos) << out.message;
  EXPECT_FALSE(out);
  r = crossing();
  r.goal = Endpoint::node(Index3(20, 4, 0));  // in the seabed
  out = planRequest(p.map, p.lattice, r, RequestOptions{});
  EXPECT_EQ(out.status, RequestStatus::kInvalidGoal);
  EXPECT_NE(out.message.find("goal index"), std::string::npos) << out.message;
  r = crossing();
  r.goal = Endpoint::node(Index3(0, 10, 5));  // the start itself: nothing to plan
  out = planRequest(p.map, p.lattice, r, RequestOptions{});
  EXPECT_EQ(out.status, RequestStatus::kInvalidRequest) << out.message;
}

TEST(Request, APositionInTheSeabedSnapsWithinTheTolerance) {
  const auto& p = shelf();
  const Vec3 inSeabed = p.lattice.position(Index3(20, 4, 0));
  PlanRequest r = crossing();
  r.goal = Endpoint::at(inSeabed);
  EXPECT_EQ(planRequest(p.map, p.lattice, r, RequestOptions{}).status, RequestStatus::kInvalidGoal);
  r.goal = Endpoint::at(inSeabed, 6 * p.lattice.geometry().spacing.z());
  const PlanOutcome out = planRequest(p.map, p.lattice, r, RequestOptions{});
  ASSERT_EQ(out.status, RequestStatus::kSuccess) << out.message;
  EXPECT_TRUE(p.lattice.feasible(out.goal));
  EXPECT_LE((p.lattice.position(out.goal) - inSeabed).norm(),
            6 * p.lattice.geometry().spacing.z() + 1e-9);
}

TEST(Request, ANegativeOrInfiniteToleranceIsRefusedNamingIt) {
  const auto& p = shelf();
  for (const double t :
       {-1.0, std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()}) {
    PlanRequest r = crossing();
    r.goal = Endpoint::at(p.lattice.position(Index3(20, 4, 6)), t);
    const PlanOutcome out = planRequest(p.map, p.lattice, r, RequestOptions{});
    EXPECT_EQ(out.status, RequestStatus::kInvalidGoal) << t;
    EXPECT_NE(out.message.find("goal tolerance"), std::string::npos) << out.message;
  }
}

TEST(Request, BadOptionsThrowBeforeAnyWork) {
  const auto& p = shelf();
  RequestOptions o;
  o.planner.colony.rho = 2;
  EXPECT_THROW(planRequest(p.map, p.lattice, crossing(), o), InvalidInput);
  EXPECT_THROW(planRequest(p.map, p.lattice, crossing(0), RequestOptions{}), InvalidInput);
}

TEST(Request, TheTimeLimitBoundsTheWholeRequestAndKeepsTheBestPathSoFar) {
  const auto& p = shelf();
  RequestOptions o;
  o.planner.colony.iterations = 100000000;   // would run for hours
  o.planner.colony.stop_at_optimum = false;  // and not stop at the optimum
  o.planner.time_limit_s = 0.2;
  const PlanOutcome out = planRequest(p.map, p.lattice, crossing(2), o);
  EXPECT_EQ(out.status, RequestStatus::kTimedOut) << out.message;
  EXPECT_TRUE(out) << "a timed-out request keeps its best path so far";
  for (const RunOutcome& run : out.runs)
    EXPECT_LT(run.raw.iterations, o.planner.colony.iterations) << "the deadline stopped every run";
}

TEST(Request, TheTimeLimitBoundsTheRequestWhateverRunsIs) {
  // Issue 25: --runs 100000 --time-limit 3 ran 58 s and took 2.6 GB: every run past the
  // deadline still set up its colony. Runs not begun when the budget ends are never begun, and
  // the outcome says how many were skipped; the begun ones keep their seeds.
  const auto& p = shelf();
  RequestOptions o;
  o.planner.time_limit_s = 0.5;
  o.planner.colony.seed = 40;
  const auto t0 = std::chrono::steady_clock::now();
  const PlanOutcome out = planRequest(p.map, p.lattice, crossing(100000), o);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(took, 0.5 + 1.0) << "the deadline bounds the request";
  EXPECT_EQ(out.status, RequestStatus::kTimedOut) << out.message;
  EXPECT_TRUE(out) << "the runs that finished in time give the best path so far";
  EXPECT_GT(out.runs_skipped, 0);
  EXPECT_GE(out.runs.size(), 1u);
  EXPECT_EQ(out.runs.size() + std::size_t(out.runs_skipped), 100000u);
  std::uint64_t last = 0;
  for (const RunOutcome& r : out.runs) {  // seeds of the begun runs, in order, all distinct
    EXPECT_GE(r.raw.seed, 40u);
    EXPECT_GT(r.raw.seed + 1, last);
    last = r.raw.seed + 1;
  }
  // Without a limit every run is begun and none is skipped.
  o.planner.time_limit_s = kInf;
  o.planner.colony.iterations = 3;
  const PlanOutcome all = planRequest(p.map, p.lattice, crossing(5), o);
  EXPECT_EQ(all.runs.size(), 5u);
  EXPECT_EQ(all.runs_skipped, 0);
  EXPECT_EQ(all.status, RequestStatus::kSuccess) << all.message;
}

TEST(Request, ABudgetEndedBeforeAnyRunIsTimedOutNotLimitsUnmet) {
  // Every run skipped (the stop fires after the graph build): the status says why, never
  // "no path meets the vehicle limits".
  const auto& p = shelf();
  RequestOptions o;
  o.planner.search.threads = 1;  // the optimum is reported between the graph and the runs
  std::atomic<bool> graphDone{false};
  const Termination stop([&graphDone] { return graphDone.load(); }, kInf);
  const PlanOutcome out =
      planRequest(p.map, p.lattice, crossing(3), o, stop, [&graphDone](const Progress& pr) {
        if (pr.stage != Stage::kGraph) graphDone = true;
      });
  EXPECT_EQ(out.status, RequestStatus::kCancelled) << out.message;
  EXPECT_FALSE(out);
}

TEST(Request, TheTimeLimitAlsoBoundsTheGraphBuild) {
  const auto& p = shelf();
  RequestOptions o;
  o.planner.time_limit_s = 0;  // expired before the first plane's edge checks
  const PlanOutcome out = planRequest(p.map, p.lattice, crossing(), o);
  EXPECT_EQ(out.status, RequestStatus::kTimedOut) << out.message;
  EXPECT_NE(out.message.find("graph build"), std::string::npos) << out.message;
  EXPECT_FALSE(out);
}

TEST(Request, AGraphBeyondTheEdgeCheckBoundIsAnInvalidRequestBeforeAnyWork) {
  const auto& p = shelf();
  RequestOptions o;
  o.planner.search.max_edge_checks = 1e3;
  const PlanOutcome out = planRequest(p.map, p.lattice, crossing(), o);
  EXPECT_EQ(out.status, RequestStatus::kInvalidRequest) << out.message;
  EXPECT_NE(out.message.find("search.max_edge_checks allows 1000"), std::string::npos)
      << out.message;
  EXPECT_EQ(out.graph.live_nodes, 0) << "refused before the build";
}

TEST(Request, OneVerticalColumnIsPlannedAlongTheRouteAndIsExact) {
  const auto& p = shelf();
  const Index3 low = p.over(3, 10, 1), high = p.over(3, 10, 4);
  const PlanOutcome out =
      planRequest(p.map, p.lattice, PlanRequest{Endpoint::node(low), Endpoint::node(high), 2},
                  RequestOptions{});
  ASSERT_EQ(out.status, RequestStatus::kSuccess) << out.message;
  ASSERT_TRUE(out.route.has_value());
  const double straight = (p.lattice.position(high) - p.lattice.position(low)).norm();
  EXPECT_NEAR(out.optimum.length_m, straight, 1e-9);
  for (const RunOutcome& run : out.runs) {
    ASSERT_TRUE(run.raw);
    EXPECT_NEAR(run.raw.length_m, straight, 1e-9);
    EXPECT_EQ(run.raw.positions.front(), p.lattice.position(low));
    EXPECT_EQ(run.raw.positions.back(), p.lattice.position(high));
  }
}

TEST(Request, TheStopPredicateCancels) {
  const auto& p = shelf();
  RequestOptions o;
  o.planner.colony.iterations = 100000000;
  o.planner.colony.stop_at_optimum = false;  // a colony that would run for ever
  std::atomic<int> polls{0};
  const Termination stop([&polls] { return ++polls > 50; }, kInf);
  const PlanOutcome out = planRequest(p.map, p.lattice, crossing(), o, stop);
  EXPECT_EQ(out.status, RequestStatus::kCancelled) << out.message;
}

TEST(Request, LimitsThatNoRefinementMeetsAreLimitsUnmetNotARawPath) {
  // 480 m below the surface the steep slope's ridge is a wall between the ends: every path bends
  // round it, and no corner can be rounded with a 10,000 km radius.
  const BathymetryMap map(readEsriAscii(test::sourcePath("data/b_steep_slope_21x21.asc")),
                          {0, 480});
  const Lattice lattice = Lattice::fromMap(map, map.defaultGeometry(11));
  const Vec3 s = lattice.position(Index3(18, 0, 6)), g = lattice.position(Index3(18, 20, 6));
  ASSERT_FALSE(map.isSegmentFree(s, g)) << "the straight line must be blocked";
  RequestOptions o;
  o.refine.min_turn_radius_m = 1e7;
  const PlanRequest r{Endpoint::node(Index3(18, 0, 6)), Endpoint::node(Index3(18, 20, 6)), 2};
  const PlanOutcome out = planRequest(map, lattice, r, o);
  EXPECT_EQ(out.status, RequestStatus::kLimitsUnmet) << out.message;
  EXPECT_NE(out.message.find("no path meets the vehicle limits"), std::string::npos) << out.message;
  EXPECT_FALSE(out);
  ASSERT_EQ(out.runs.size(), 2u);
  for (const RunOutcome& run : out.runs) {
    EXPECT_TRUE(run.raw) << "lattice paths exist";
    EXPECT_EQ(out.deliveredPath(run), nullptr) << "never a path that breaks the limits";
  }
}

TEST(Request, ARefinementStoppedBeforeItsArcsDeliversNoPathThatBreaksTheRadius) {
  // The stop fires as the refinement begins: it keeps its best valid path so far, the taut
  // corners without their arcs, which the turning radius rules out (found by fuzz_request).
  const auto& p = shelf();
  RequestOptions o;
  o.refine.min_turn_radius_m = 3000;
  std::atomic<bool> refining{false};
  const Termination stop([&refining] { return refining.load(); }, kInf);
  const PlanOutcome out =
      planRequest(p.map, p.lattice, crossing(2), o, stop, [&refining](const Progress& pr) {
        if (pr.stage == Stage::kRefine) refining = true;
      });
  EXPECT_EQ(out.status, RequestStatus::kCancelled) << out.message;
  for (const RunOutcome& run : out.runs) {
    EXPECT_EQ(run.refined.status, Status::kCancelled) << run.refined.message;
    if (const std::vector<Vec3>* path = out.deliveredPath(run)) {
      EXPECT_TRUE(test::validDelivered(p.map, *path, PathLimits::of(o.refine)));
    }
  }
}

TEST(Request, EveryStatusIsReached) {
  // One request per RequestStatus, each asserting it; kLimitsUnmet has the test above, kNoPath
  // RouteRequest.EnclosedLakeIsNoPathWithTheDiagnostic (the shelf's water is all connected).
  const auto& p = shelf();
  const RequestOptions o;
  auto status = [&](const PlanRequest& r, const RequestOptions& ro) {
    const PlanOutcome out = planRequest(p.map, p.lattice, r, ro);
    EXPECT_FALSE(out.message.empty() && out.status != RequestStatus::kSuccess)
        << toString(out.status) << " without a message";
    return out.status;
  };
  const Endpoint good = Endpoint::node(Index3(0, 10, 5)), other = Endpoint::node(Index3(20, 4, 6));
  EXPECT_EQ(status({good, other, 1}, o), RequestStatus::kSuccess);
  EXPECT_EQ(status({Endpoint::node(Index3(99, 0, 0)), other, 1}, o), RequestStatus::kInvalidStart);
  EXPECT_EQ(status({good, Endpoint::at(Vec3(1e9, 0, 0)), 1}, o), RequestStatus::kInvalidGoal);
  RequestOptions bound = o;
  bound.planner.search.max_edge_checks = 1e3;
  EXPECT_EQ(status({good, other, 1}, bound), RequestStatus::kInvalidRequest);
  RequestOptions zero = o;
  zero.planner.time_limit_s = 0;
  EXPECT_EQ(status({good, other, 1}, zero), RequestStatus::kTimedOut);
  EXPECT_EQ(
      planRequest(p.map, p.lattice, {good, other, 1}, o, Termination([] { return true; }, kInf))
          .status,
      RequestStatus::kCancelled);
}

TEST(Request, ProgressIsReportedStageByStageInTheOrderTheStagesRun) {
  const auto& p = shelf();
  auto stagesWith = [&](int threads) {
    RequestOptions o;
    o.planner.search.threads = threads;
    std::vector<Stage> stages;
    planRequest(p.map, p.lattice, crossing(), o, Termination(), [&stages](const Progress& pr) {
      if (stages.empty() || stages.back() != pr.stage) stages.push_back(pr.stage);
    });
    return stages;
  };
  // The optimum first for any thread count (issue 23 item 5: the colonies stop at its length;
  // until then two threads computed it beside the refinement and never reported kOptimum).
  const std::vector<Stage> order{Stage::kGraph, Stage::kOptimum, Stage::kColony, Stage::kRefine};
  EXPECT_EQ(stagesWith(1), order);
  EXPECT_EQ(stagesWith(2), order);
}

// Issue 23 item 5: the colonies stop once their best equals the exact optimum, computed before
// them for any thread count: fewer iterations than configured, the full runs' paths (where the
// full run does not go on to another order of the same moves), the same for 1, 2 and 3 threads.
TEST(Request, TheColoniesStopAtTheOptimumWithTheSamePathsForAnyThreadCount) {
  static const test::BundledProblem p("b_steep_slope_21x21.asc");
  const PlanRequest r{Endpoint::node(Index3(0, 17, 4)), Endpoint::node(Index3(20, 4, 8)), 8,
                      nullptr};
  auto outcome = [&](bool stop, int threads) {
    RequestOptions o;
    o.planner.colony.stop_at_optimum = stop;
    o.planner.search.threads = threads;
    return planRequest(p.map, p.lattice, r, o);
  };
  const PlanOutcome full = outcome(false, 1);
  ASSERT_EQ(full.status, RequestStatus::kSuccess) << full.message;
  const double within = full.optimum.length_m * (1 + kOptimumTolerance);
  int reached = 0;  // runs whose full run holds the optimum before its last iteration
  for (const RunOutcome& run : full.runs) {
    EXPECT_EQ(run.raw.iterations, 100);
    EXPECT_FALSE(run.raw.stopped_at_optimum);
    reached += run.raw.history[98] <= within;
  }
  ASSERT_GE(reached, 4) << "the crossing must let default colonies find the optimum early";
  std::vector<PlanOutcome> outs;
  for (int threads : {1, 2, 3}) outs.push_back(outcome(true, threads));
  for (const PlanOutcome& out : outs) {
    ASSERT_EQ(out.status, RequestStatus::kSuccess) << out.message;
    ASSERT_EQ(out.runs.size(), full.runs.size());
    for (std::size_t k = 0; k < out.runs.size(); ++k) {
      const PlanResult &a = out.runs[k].raw, &b = full.runs[k].raw;
      EXPECT_EQ(a.positions, outs[0].runs[k].raw.positions) << "any thread count: run " << k;
      EXPECT_EQ(out.runs[k].refined.positions, outs[0].runs[k].refined.positions);
      const auto at =
          std::find_if(b.history.begin(), b.history.end(), [&](double h) { return h <= within; });
      EXPECT_EQ(a.stopped_at_optimum, at != b.history.end()) << "run " << k;
      if (at == b.history.end()) {
        EXPECT_EQ(a.positions, b.positions) << "no stop: the full run, run " << k;
        continue;
      }
      EXPECT_EQ(a.iterations, int(at - b.history.begin()) + 1) << "run " << k;
      EXPECT_LT(a.iterations, b.iterations);
      EXPECT_EQ(a.length_m, *at);
      if (a.length_m == b.length_m) {  // else a tie the full run beat by a few ulps
        EXPECT_EQ(a.positions, b.positions) << "run " << k;
        EXPECT_EQ(out.runs[k].refined.positions, full.runs[k].refined.positions);
      }
    }
  }
}

TEST(Request, ThePaperPresetAndTheRefinedFitnessRunEveryIteration) {
  const auto& p = shelf();
  RequestOptions paper;
  paper.planner = paperPreset();
  EXPECT_FALSE(paper.planner.colony.stop_at_optimum) << "the paper's rows stay as printed";
  RequestOptions refined;
  refined.planner.colony.fitness = Fitness::kRefined;
  refined.planner.colony.iterations = 20;
  for (const RequestOptions& o : {paper, refined}) {
    const PlanOutcome out = planRequest(p.map, p.lattice, crossing(2), o);
    ASSERT_TRUE(out) << out.message;
    for (const RunOutcome& run : out.runs) {
      EXPECT_EQ(run.raw.iterations, o.planner.colony.iterations);
      EXPECT_FALSE(run.raw.stopped_at_optimum);
    }
  }
}

}  // namespace
}  // namespace iaco3d
