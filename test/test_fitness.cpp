// colony.fitness (issue 12 item 6): an ant path scored by the length of its refined path. The
// lattice fitness must stay what it was; the refined one must be what the request delivers,
// the same for any thread count, cached by path and bounded by the termination.
#include <gtest/gtest.h>

#include <set>

#include "fixtures.hpp"
#include "iaco3d/iaco3d.hpp"
#include "iaco3d/planners/fitness.hpp"
#include "iaco3d/request.hpp"

namespace iaco3d {
namespace {

const test::BundledProblem& shelf() {
  static const test::BundledProblem p("a_flat_shelf_21x21.asc");
  return p;
}

/// The shelf with banks shallower than 57 m as walls (docs/peers.md "A shelf, banks as walls"):
/// the refined IACO path beats the refined lattice optimum there.
struct Banks {
  BathymetryMap map;
  Lattice lattice;
  Banks()
      : map(readEsriAscii(test::sourcePath("data/a_flat_shelf_21x21.asc")), options()),
        lattice(Lattice::fromMap(map, map.defaultGeometry(11))) {}
  static BathymetryOptions options() {
    BathymetryOptions o;
    o.min_depth = 57;
    return o;
  }
};
const Banks& banks() {
  static const Banks b;
  return b;
}
const Index3 kBanksStart(0, 18, 4), kBanksGoal(20, 2, 4);

const Index3 kStart(0, 10, 5), kGoal(20, 4, 6);

bool sameIndices(const std::vector<Index3>& a, const std::vector<Index3>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t n = 0; n < a.size(); ++n)
    if ((a[n] != b[n]).any()) return false;
  return true;
}

void expectSameRun(const PlanResult& a, const PlanResult& b, const char* what) {
  EXPECT_TRUE(sameIndices(a.indices, b.indices)) << what;
  EXPECT_EQ(a.history, b.history) << what;
  EXPECT_EQ(a.ant_steps, b.ant_steps) << what;
  EXPECT_EQ(a.length_m, b.length_m) << what;
}

TEST(Fitness, TheDefaultAndThePaperPresetScoreLatticeLengths) {
  EXPECT_EQ(ColonyOptions{}.fitness, Fitness::kLattice);
  EXPECT_EQ(paperPreset().colony.fitness, Fitness::kLattice);
}

TEST(Fitness, LatticeFitnessNeverCallsTheScorer) {
  const auto& p = shelf();
  const SearchGraph g(p.lattice, p.map, kStart, kGoal, SearchOptions{});
  int calls = 0;
  const FitnessFunction counting = [&](const std::vector<int>& ids) {
    ++calls;
    return FitnessValue{g.length(ids), false};
  };
  IacoOptions o;
  const PlanResult with = Iaco(g, o).run({}, counting), without = Iaco(g, o).run();
  EXPECT_EQ(calls, 0);
  expectSameRun(with, without, "lattice fitness with a scorer");
}

// The refined-fitness loop, scoring paths by their lattice length, must reproduce the lattice
// fitness bit for bit (IACO and ACO, iteration- and global-best update, with and without local
// search, one candidate or every ant): what "lattice" does is unchanged by the hook.
TEST(Fitness, ScoringByLatticeLengthReproducesTheLatticeFitnessBitForBit) {
  const auto& p = shelf();
  const SearchGraph g(p.lattice, p.map, kStart, kGoal, SearchOptions{});
  const FitnessFunction latticeLength = [&](const std::vector<int>& ids) {
    return FitnessValue{g.length(ids), false};
  };
  for (int seed : {1, 2, 3})
    for (BestPath bp : {BestPath::kIterationBest, BestPath::kGlobalBest})
      for (int ls : {0, 1})
        for (int candidates : {1, 10}) {
          IacoOptions io;
          io.seed = std::uint64_t(seed), io.best_path = bp, io.local_search = ls;
          io.iterations = 40;
          IacoOptions ir = io;
          ir.fitness = Fitness::kRefined, ir.fitness_ants = candidates;
          expectSameRun(Iaco(g, ir).run({}, latticeLength), Iaco(g, io).run(), "IACO");
          AcoOptions ao;
          ao.seed = std::uint64_t(seed), ao.best_path = bp, ao.local_search = ls;
          ao.iterations = 40;
          AcoOptions ar = ao;
          ar.fitness = Fitness::kRefined, ar.fitness_ants = candidates;
          expectSameRun(Aco(g, ar).run({}, latticeLength), Aco(g, ao).run(), "ACO");
        }
}

TEST(Fitness, RefinedFitnessWithoutAScorerIsAnErrorNamingTheOption) {
  const auto& p = shelf();
  const SearchGraph g(p.lattice, p.map, kStart, kGoal, SearchOptions{});
  IacoOptions o;
  o.fitness = Fitness::kRefined;
  try {
    Iaco(g, o).run();
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("colony.fitness = refined"), std::string::npos)
        << e.what();
  }
}

TEST(Fitness, EveryDistinctPathIsRefinedOnceAndAtMostFitnessAntsAnIteration) {
  const auto& b = banks();
  const SearchGraph g(b.lattice, b.map, kBanksStart, kBanksGoal, SearchOptions{});
  const FitnessFunction refined = refinedFitness(b.map, g, RefineOptions{});
  std::set<std::vector<int>> seen;
  int calls = 0, repeats = 0;
  const FitnessFunction counting = [&](const std::vector<int>& ids) {
    ++calls;
    repeats += !seen.insert(ids).second;
    return refined(ids);
  };
  IacoOptions o;
  o.fitness = Fitness::kRefined;
  o.fitness_ants = 3;
  const PlanResult r = Iaco(g, o).run({}, counting);
  ASSERT_TRUE(r);
  EXPECT_EQ(repeats, 0) << "the cache scores each path once";
  EXPECT_GT(calls, 0);
  EXPECT_LE(calls, o.iterations * o.fitness_ants);
  // the best-so-far is the lowest refined length, and it is the returned path's
  for (std::size_t n = 1; n < r.history.size(); ++n) EXPECT_LE(r.history[n], r.history[n - 1]);
  std::vector<Vec3> pos = r.positions;
  EXPECT_EQ(refinePath(b.map, pos, RefineOptions{}).length_m, r.history.back());
}

TEST(Fitness, TheRequestDeliversThePathTheColonyScored) {
  const auto& b = banks();
  RequestOptions o;
  o.planner.colony.fitness = Fitness::kRefined;
  for (Algorithm a : {Algorithm::kIaco, Algorithm::kAco}) {
    o.planner.algorithm = a;
    const PlanOutcome out =
        planRequest(b.map, b.lattice,
                    PlanRequest{Endpoint::node(kBanksStart), Endpoint::node(kBanksGoal), 3}, o);
    ASSERT_EQ(out.status, RequestStatus::kSuccess) << out.message;
    for (const RunOutcome& run : out.runs) {
      ASSERT_TRUE(run.refined);
      EXPECT_EQ(run.refined.length_m, run.raw.history.back())
          << "the colony's fitness is the length the vehicle gets";
      EXPECT_LE(run.refined.length_m, run.raw.length_m);
      for (std::size_t n = 1; n < run.refined.positions.size(); ++n)
        EXPECT_TRUE(b.map.isSegmentFree(run.refined.positions[n - 1], run.refined.positions[n]));
    }
  }
}

TEST(Fitness, RefinedFitnessGivesTheSameOutcomeForAnyThreadCount) {
  const auto& b = banks();
  std::vector<PlanOutcome> outs;
  for (int threads : {1, 2, 3}) {
    RequestOptions o;
    o.planner.colony.fitness = Fitness::kRefined;
    o.planner.search.threads = threads;
    outs.push_back(
        planRequest(b.map, b.lattice,
                    PlanRequest{Endpoint::node(kBanksStart), Endpoint::node(kBanksGoal), 4}, o));
  }
  for (std::size_t t = 1; t < outs.size(); ++t)
    for (std::size_t r = 0; r < outs[0].runs.size(); ++r) {
      EXPECT_TRUE(sameIndices(outs[t].runs[r].raw.indices, outs[0].runs[r].raw.indices));
      EXPECT_EQ(outs[t].runs[r].raw.history, outs[0].runs[r].raw.history);
      EXPECT_EQ(outs[t].runs[r].refined.positions, outs[0].runs[r].refined.positions);
    }
}

// docs/peers.md, "B slope, ridge as wall" (min_depth 480 m: the shelf edge is a wall): the
// lattice optimum's corridor is not the one that refines shortest. Measured (scripts/peers.sh,
// seeds 1..5): the refined fitness delivers 0.07–0.09 % less than DP then refine on every seed,
// the lattice fitness +0.00 %. Bound: every seed shorter, the mean by at least 0.04 %.
TEST(Fitness, RefinedFitnessBeatsDpThenRefineWhereTheOptimumsCorridorIsNotTheBest) {
  BathymetryOptions bo;
  bo.min_depth = 480;
  const BathymetryMap map(readEsriAscii(test::sourcePath("data/b_steep_slope_21x21.asc")), bo);
  const Lattice lattice = Lattice::fromMap(map, map.defaultGeometry(11));
  const PlanRequest req{Endpoint::node(Index3(18, 0, 6)), Endpoint::node(Index3(18, 20, 6)), 3};
  RequestOptions dp;
  dp.planner.algorithm = Algorithm::kOptimal;
  const PlanOutcome exact = planRequest(map, lattice, req, dp);
  ASSERT_TRUE(exact.runs.at(0).refined) << exact.message;
  // The optimum's own lattice path refined alone (since issue 23 the request also refines every
  // corridor's best path and delivers the shortest, which reaches the other corridor too).
  const RefinedPath alone = refinePath(map, exact.runs[0].raw.positions, dp.refine);
  ASSERT_TRUE(alone);
  const double dpThenRefine = alone.length_m;
  const double delivered = exact.runs[0].refined.length_m;
  EXPECT_LT(delivered, dpThenRefine) << "the corridors' refinement finds the better corridor";
  RequestOptions o;
  o.planner.colony.fitness = Fitness::kRefined;
  const PlanOutcome out = planRequest(map, lattice, req, o);
  ASSERT_EQ(out.status, RequestStatus::kSuccess) << out.message;
  double sum = 0;
  for (const RunOutcome& run : out.runs) {
    ASSERT_TRUE(run.refined);
    EXPECT_LT(run.refined.length_m, dpThenRefine) << "seed " << run.raw.seed;
    EXPECT_LE(run.refined.length_m, delivered + 1e-6) << "seed " << run.raw.seed;
    sum += run.refined.length_m;
  }
  EXPECT_LE(sum / double(out.runs.size()), dpThenRefine * (1 - 4e-4));
}

TEST(Fitness, WithoutAnyFiniteScoreTheLatticeShortestPathIsReturned) {
  const auto& p = shelf();
  const SearchGraph g(p.lattice, p.map, kStart, kGoal, SearchOptions{});
  const FitnessFunction none = [](const std::vector<int>&) { return FitnessValue{}; };
  IacoOptions o;
  o.iterations = 20;
  IacoOptions r = o;
  r.fitness = Fitness::kRefined;
  const PlanResult scored = Iaco(g, r).run({}, none);
  ASSERT_TRUE(scored);
  EXPECT_EQ(scored.status, Status::kSuccess);
  EXPECT_TRUE(std::isinf(scored.history.back()));
  // no pheromone deposit ever (Q/f = 0): still a valid path, the shortest the ants built
  EXPECT_GE(scored.length_m, planOptimal(g).length_m - 1e-9);
}

TEST(Fitness, AStoppedRefinementStopsTheColonyWithItsBestPathSoFar) {
  const auto& p = shelf();
  const SearchGraph g(p.lattice, p.map, kStart, kGoal, SearchOptions{});
  int calls = 0;
  const FitnessFunction stopped = [&](const std::vector<int>& ids) {
    ++calls;
    return FitnessValue{g.length(ids), true};
  };
  IacoOptions o;
  o.fitness = Fitness::kRefined;
  o.fitness_ants = 3;
  const PlanResult r = Iaco(g, o).run({}, stopped);
  EXPECT_EQ(r.status, Status::kTimedOut);
  EXPECT_TRUE(r) << "the path scored before the stop";
  EXPECT_EQ(r.iterations, 1);
  EXPECT_EQ(calls, 1) << "no further refinement once one was stopped";
}

TEST(Fitness, TheRequestTimeLimitBoundsTheRefinedFitness) {
  const auto& b = banks();
  RequestOptions o;
  o.planner.colony.fitness = Fitness::kRefined;
  o.planner.colony.iterations = 100000000;
  o.planner.colony.fitness_ants = 10;
  o.planner.time_limit_s = 0.3;
  const PlanOutcome out = planRequest(
      b.map, b.lattice, PlanRequest{Endpoint::node(kBanksStart), Endpoint::node(kBanksGoal), 1}, o);
  EXPECT_EQ(out.status, RequestStatus::kTimedOut) << out.message;
  EXPECT_TRUE(out);
  ASSERT_EQ(out.runs.size(), 1u);
  EXPECT_LT(out.runs[0].raw.iterations, o.planner.colony.iterations) << "stopped, not finished";
}

}  // namespace
}  // namespace iaco3d
