// Every planner (IACO, ACO, exact optimum): valid paths on random lattices and on the bundled
// real grids in all four directions, seeded determinism, statistical bounds against the exact
// optimum, numerical stability over thousands of iterations, and the statuses no path, timed out
// and cancelled.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>

#include "fixtures.hpp"
#include "iaco3d/planners/presets.hpp"

namespace iaco3d::test {
namespace {

constexpr Algorithm kAll[] = {Algorithm::kIaco, Algorithm::kAco, Algorithm::kOptimal};

PlannerOptions quick(Algorithm a, std::uint64_t seed = 1, int ants = 6, int iterations = 15) {
  PlannerOptions po;
  po.algorithm = a;
  po.colony.seed = seed;
  po.colony.ants = ants;
  po.colony.iterations = iterations;
  po.time_limit_s = kInf;
  return po;
}

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

/// Bit-for-bit equality of two results' paths, lengths and histories.
::testing::AssertionResult identical(const PlanResult& x, const PlanResult& y) {
  if (x.status != y.status) return ::testing::AssertionFailure() << "statuses differ";
  if (x.indices.size() != y.indices.size()) return ::testing::AssertionFailure() << "sizes differ";
  for (std::size_t n = 0; n < x.indices.size(); ++n)
    if ((x.indices[n] != y.indices[n]).any())
      return ::testing::AssertionFailure() << "node " << n << " differs";
  if (!sameBits(x.length_m, y.length_m))
    return ::testing::AssertionFailure() << "lengths differ: " << x.length_m << " " << y.length_m;
  if (x.history.size() != y.history.size())
    return ::testing::AssertionFailure() << "history sizes differ";
  for (std::size_t n = 0; n < x.history.size(); ++n)
    if (!sameBits(x.history[n], y.history[n]))
      return ::testing::AssertionFailure() << "history " << n << " differs";
  if (x.ant_steps != y.ant_steps) return ::testing::AssertionFailure() << "ant steps differ";
  return ::testing::AssertionSuccess();
}

/// The colony's bookkeeping: a finite, non-increasing history ending at the returned length.
::testing::AssertionResult consistentHistory(const PlanResult& r, int iterations) {
  if (r.iterations != iterations)
    return ::testing::AssertionFailure() << r.iterations << " iterations, expected " << iterations;
  if (int(r.history.size()) != r.iterations)
    return ::testing::AssertionFailure() << "history has " << r.history.size() << " entries";
  for (std::size_t n = 0; n < r.history.size(); ++n) {
    if (!std::isfinite(r.history[n]))
      return ::testing::AssertionFailure() << "history " << n << " = " << r.history[n];
    if (n > 0 && r.history[n] > r.history[n - 1])
      return ::testing::AssertionFailure() << "history increases at " << n;
  }
  if (!r.history.empty() && !sameBits(r.history.back(), r.length_m))
    return ::testing::AssertionFailure()
           << "history ends at " << r.history.back() << ", the result has " << r.length_m;
  if (!std::isfinite(r.length_m)) return ::testing::AssertionFailure() << "length " << r.length_m;
  return ::testing::AssertionSuccess();
}

// --- valid paths -----------------------------------------------------------------------------

TEST(Planners, ValidPathsOnRandomLattices) {
  int planned = 0;
  for (std::uint64_t seed = 1; seed <= 24; ++seed) {
    const Index3 shape(7, 6, 4);
    const LatticeGeometry geo = geometry(shape, Vec3(2, 1.5, 0.7), Vec3(-5, 3, -9));
    const TensorMap map(geo, randomFeasibility(shape, 0.75, seed), 0.25, seed);
    const Lattice lat = map.lattice();
    // Alternate the direction: +x, -x, +y, -y.
    const int dir = int(seed % 4);
    const Index3 s = dir == 0   ? Index3(0, 1, 1)
                     : dir == 1 ? Index3(6, 4, 2)
                     : dir == 2 ? Index3(2, 0, 1)
                                : Index3(4, 5, 2);
    const Index3 g = dir == 0   ? Index3(6, 4, 2)
                     : dir == 1 ? Index3(0, 1, 1)
                     : dir == 2 ? Index3(4, 5, 2)
                                : Index3(2, 0, 1);
    if (!lat.feasible(s) || !lat.feasible(g)) continue;
    for (const bool edgeCheck : {true, false}) {
      PlannerOptions base = quick(Algorithm::kOptimal, seed);
      base.search.window_lateral = 1;
      base.search.window_vertical = 1;
      base.search.edge_check = edgeCheck;
      const SearchGraph graph(lat, map, s, g, base.search);
      if (!graph.reachable()) continue;
      const PlanResult opt = planOptimal(graph);
      for (const Algorithm a : kAll) {
        PlannerOptions po = base;
        po.algorithm = a;
        po.colony.q0 = seed % 3 == 0 ? 0.3 : 0.0;  // the ACS rule too
        po.colony.best_path = seed % 2 ? BestPath::kGlobalBest : BestPath::kIterationBest;
        const PlanResult r = plan(graph, po);
        SCOPED_TRACE(std::string(toString(a)) + " seed " + std::to_string(seed) + " edge check " +
                     std::to_string(edgeCheck));
        ASSERT_EQ(r.status, Status::kSuccess);
        EXPECT_TRUE(validPath(r, lat, map, po.search, s, g));
        EXPECT_GE(r.length_m, opt.length_m * (1 - 1e-12));
        if (a != Algorithm::kOptimal) {
          EXPECT_TRUE(consistentHistory(r, 15));
          EXPECT_GT(r.ant_steps, 0);
          EXPECT_EQ(r.seed, seed);
        }
        ++planned;
      }
    }
  }
  EXPECT_GE(planned, 60);
}

TEST(Planners, ValidPathsOnTheBundledGridsInAllDirections) {
  for (const char* file : {"a_flat_shelf_21x21.asc", "b_steep_slope_21x21.asc"}) {
    const BundledProblem p(file);
    for (const Direction& d : directions()) {
      const Index3 s = p.over(d.si, d.sj), g = p.over(d.gi, d.gj);
      for (const bool edgeCheck : {true, false}) {
        PlannerOptions base = quick(Algorithm::kOptimal, 3, 6, 10);
        base.search.edge_check = edgeCheck;
        const SearchGraph graph(p.lattice, p.map, s, g, base.search);
        ASSERT_TRUE(graph.reachable()) << file << " " << d.name;
        EXPECT_EQ(graph.axis(), d.name[1] == 'x' ? Axis::kX : Axis::kY);
        EXPECT_EQ(graph.sign(), d.name[0] == '+' ? 1 : -1);
        for (const Algorithm a : kAll) {
          PlannerOptions po = base;
          po.algorithm = a;
          const PlanResult r = plan(graph, po);
          SCOPED_TRACE(std::string(file) + " " + d.name + " " + toString(a) + " edge check " +
                       std::to_string(edgeCheck));
          ASSERT_EQ(r.status, Status::kSuccess);
          EXPECT_TRUE(validPath(r, p.lattice, p.map, po.search, s, g));
        }
      }
    }
  }
}

TEST(Planners, TheEdgeCheckKeepsSegmentsOutOfTheSeabed) {
  // A flat seabed at −100 m with a ridge at −20 m along grid column 2 (cells of 100 m). Lattice
  // planes at x = 150, 350, 550 m straddle the ridge (its crest at x = 250 m), levels at −90,
  // −60, −30, 0 m. From (0, 1, 2) to (2, 1, 2), both at −30 m: nodes only (the paper), the
  // straight path of 2 × 200 m is accepted although it runs through the ridge; with the edge
  // check the first segment must climb to the surface (its midpoint then passes at −15 m, above
  // the crest): 2 · √(200² + 30²) m.
  BathymetryGrid grid = flatGrid(7, 3, -100, 100);
  grid.elevation.row(2).setConstant(-20);
  const BathymetryMap map(grid);
  const LatticeGeometry geo = geometry(Index3(3, 3, 4), Vec3(200, 100, 30), Vec3(150, 50, -90));
  const Lattice lat = Lattice::fromMap(map, geo);
  const Index3 s(0, 1, 2), g(2, 1, 2);
  for (const Algorithm a : kAll) {
    PlannerOptions po = quick(a);
    po.search.window_vertical = 1;
    po.search.edge_check = false;
    const PlanResult nodesOnly = plan(lat, map, s, g, po);
    ASSERT_TRUE(nodesOnly) << toString(a);
    EXPECT_NEAR(nodesOnly.length_m, 400.0, 1e-9) << toString(a);
    EXPECT_FALSE(map.isSegmentFree(nodesOnly.positions[0], nodesOnly.positions[1]));
    po.search.edge_check = true;
    const PlanResult checked = plan(lat, map, s, g, po);
    ASSERT_TRUE(checked) << toString(a);
    EXPECT_NEAR(checked.length_m, 2 * std::sqrt(200.0 * 200 + 30 * 30), 1e-9) << toString(a);
    EXPECT_TRUE(validPath(checked, lat, map, po.search, s, g)) << toString(a);
    EXPECT_EQ(checked.indices[1][2], 3) << toString(a);
  }
}

TEST(Planners, LargestWindowRuns) {
  // window 7 × 7: 225 candidates per node, the most the colony's buffers hold.
  const LatticeGeometry geo = geometry(Index3(9, 17, 17));
  const TensorMap map(geo, allFeasible(geo.shape));
  const Lattice lat = map.lattice();
  PlannerOptions po = quick(Algorithm::kIaco, 2, 3, 5);
  po.search.window_lateral = 7;
  po.search.window_vertical = 7;
  const Index3 s(0, 8, 8), g(8, 2, 15);
  const SearchGraph graph(lat, map, s, g, po.search);
  ASSERT_EQ(graph.axis(), Axis::kX);
  EXPECT_EQ(graph.successorCount(graph.startId()), 225);
  for (const Algorithm a : kAll) {
    po.algorithm = a;
    const PlanResult r = plan(graph, po);
    EXPECT_TRUE(validPath(r, lat, map, po.search, s, g)) << toString(a);
  }
}

// --- determinism -----------------------------------------------------------------------------

TEST(Planners, SameSeedSamePathBitForBit) {
  const BundledProblem p("b_steep_slope_21x21.asc");
  const Index3 s = p.over(0, 10), g = p.over(20, 4);
  for (const Algorithm a : {Algorithm::kIaco, Algorithm::kAco}) {
    const PlannerOptions po = quick(a, 42, 8, 30);
    // Two separately built graphs and runs.
    const PlanResult r1 = plan(p.lattice, p.map, s, g, po);
    const PlanResult r2 = plan(p.lattice, p.map, s, g, po);
    EXPECT_TRUE(identical(r1, r2)) << toString(a);
    // Different seeds differ somewhere (path or history) over a few runs.
    int differ = 0;
    for (std::uint64_t seed = 43; seed < 48; ++seed) {
      const PlanResult r = plan(p.lattice, p.map, s, g, quick(a, seed, 8, 30));
      differ += !identical(r, r1);
    }
    EXPECT_GE(differ, 1) << toString(a);
  }
}

// --- statistics against the exact optimum ------------------------------------------------------

struct Bound {
  const char* preset;
  const char* file;
  Algorithm algorithm;
  double maxMeanRatio;  ///< mean length / optimum over kRuns seeded runs, with a margin
};

TEST(Planners, SeededRunsStayWithinAFactorOfTheOptimum) {
  // 20 seeds on the default lattice, start over (0, 10), goal over (20, 4), one level above the
  // seabed; the paper's Table 1 configuration (presets.hpp) and the library defaults.
  // Measured mean / optimum (seeds 1..20, printed as "[ measured ]" by this test; defaults
  // w_goal 10, q0 0.7, local_factor 0) beside each bound; the bound adds a margin for later
  // changes of the colony.
  constexpr int kRuns = 20;
  const Bound bounds[] = {
      {"paper", "a_flat_shelf_21x21.asc", Algorithm::kIaco, 1.32},     // 1.244 (worst run 1.312)
      {"paper", "a_flat_shelf_21x21.asc", Algorithm::kAco, 1.10},      // 1.031 (worst run 1.092)
      {"paper", "b_steep_slope_21x21.asc", Algorithm::kIaco, 1.32},    // 1.242 (worst run 1.314)
      {"paper", "b_steep_slope_21x21.asc", Algorithm::kAco, 1.10},     // 1.038 (worst run 1.079)
      {"default", "a_flat_shelf_21x21.asc", Algorithm::kIaco, 1.05},   // 1.000 (worst run 1.000)
      {"default", "a_flat_shelf_21x21.asc", Algorithm::kAco, 1.05},    // 1.004 (worst run 1.037)
      {"default", "b_steep_slope_21x21.asc", Algorithm::kIaco, 1.05},  // 1.002 (worst run 1.004)
      {"default", "b_steep_slope_21x21.asc", Algorithm::kAco, 1.05},   // 1.003 (worst run 1.005)
  };
  for (const Bound& b : bounds) {
    const BundledProblem p(b.file);
    const Index3 s = p.over(0, 10), g = p.over(20, 4);
    PlannerOptions po = preset(b.preset);
    po.algorithm = b.algorithm;
    const SearchGraph graph(p.lattice, p.map, s, g, po.search);
    const double opt = planOptimal(graph).length_m;
    double sum = 0, worst = 0;
    int success = 0;
    for (int r = 0; r < kRuns; ++r) {
      po.colony.seed = std::uint64_t(r + 1);
      const PlanResult res = plan(graph, po);
      success += res.status == Status::kSuccess;
      EXPECT_GE(res.length_m, opt * (1 - 1e-12)) << b.file << " seed " << r + 1;
      sum += res.length_m;
      worst = std::max(worst, res.length_m);
    }
    const double ratio = sum / kRuns / opt;
    std::printf("[ measured ] %s %s %s: mean/optimum %.4f, worst/optimum %.4f (optimum %.1f m)\n",
                b.preset, b.file, toString(b.algorithm), ratio, worst / opt, opt);
    EXPECT_EQ(success, kRuns);
    EXPECT_LE(ratio, b.maxMeanRatio) << b.preset << " " << b.file << " " << toString(b.algorithm);
  }
}

// --- numerics ----------------------------------------------------------------------------------

TEST(Planners, ThousandsOfIterationsWithStrongEvaporationStayFinite) {
  const BundledProblem p("a_flat_shelf_21x21.asc");
  const Index3 s = p.over(0, 10), g = p.over(20, 4);
  for (const Algorithm a : {Algorithm::kIaco, Algorithm::kAco}) {
    PlannerOptions po = quick(a, 5, 10, 3000);
    po.colony.alpha = 5;
    po.colony.rho = 0.9;
    const PlanResult r = plan(p.lattice, p.map, s, g, po);
    ASSERT_EQ(r.status, Status::kSuccess) << toString(a);
    EXPECT_TRUE(consistentHistory(r, 3000)) << toString(a);
    EXPECT_TRUE(validPath(r, p.lattice, p.map, po.search, s, g)) << toString(a);
  }
}

// --- statuses: no path, timed out, cancelled ----------------------------------------------------

TEST(Planners, NoPathIsAStatusNeverAnException) {
  const LatticeGeometry geo = geometry(Index3(6, 5, 3));
  FeasibilityTensor wall = allFeasible(geo.shape);
  for (int j = 0; j < 5; ++j)
    for (int k = 0; k < 3; ++k) wall(3, j, k) = 0;  // a wall across plane 3
  const TensorMap walled(geo, wall);
  const TensorMap open(geo, allFeasible(geo.shape));
  const Lattice wl = walled.lattice(), ol = open.lattice();
  struct NoPath {
    const char* what;
    const Lattice& lat;
    const TensorMap& map;
    Index3 s, g;
    int lateral, vertical;
  };
  const NoPath cases[] = {
      {"wall across the lattice", wl, walled, {0, 2, 1}, {5, 2, 1}, 2, 2},
      {"lateral offset beyond the window", ol, open, {0, 0, 1}, {5, 4, 1}, 0, 1},
      {"vertical offset beyond the window", ol, open, {0, 2, 0}, {1, 2, 2}, 1, 1},
  };
  for (const NoPath& c : cases)
    for (const Algorithm a : kAll) {
      PlannerOptions po = quick(a, 1, 10, 1000000);  // would take long if it ran at all
      po.search.window_lateral = c.lateral;
      po.search.window_vertical = c.vertical;
      PlanResult r;
      EXPECT_NO_THROW(r = plan(c.lat, c.map, c.s, c.g, po)) << c.what;
      EXPECT_EQ(r.status, Status::kNoPath) << c.what << " " << toString(a);
      EXPECT_FALSE(r);
      EXPECT_TRUE(r.indices.empty());
      EXPECT_FALSE(r.message.empty());
      EXPECT_EQ(r.iterations, 0) << c.what << ": no colony iteration on an unreachable goal";
    }
}

TEST(Planners, TinyTimeBudgetTimesOutWithTheBestPathSoFar) {
  const BundledProblem p("a_flat_shelf_21x21.asc");
  const Index3 s = p.over(0, 10), g = p.over(20, 4);
  for (const Algorithm a : {Algorithm::kIaco, Algorithm::kAco}) {
    for (const double budget : {0.0, 1e-9, 0.05}) {
      // 20000 iterations take about 2 s here: a budget that is not honoured fails the test
      // instead of hanging it.
      PlannerOptions po = quick(a, 1, 10, 20000);
      po.time_limit_s = budget;
      const PlanResult r = plan(p.lattice, p.map, s, g, po);
      EXPECT_EQ(r.status, Status::kTimedOut) << toString(a) << " budget " << budget;
      EXPECT_TRUE(r);
      EXPECT_TRUE(validPath(r, p.lattice, p.map, po.search, s, g));
      EXPECT_LT(r.iterations, 20000);
    }
  }
}

TEST(Planners, CallbackReturningFalseCancels) {
  const BundledProblem p("b_steep_slope_21x21.asc");
  const Index3 s = p.over(0, 10), g = p.over(20, 4);
  for (const Algorithm a : {Algorithm::kIaco, Algorithm::kAco}) {
    std::vector<IterationRecord> seen;
    const PlanResult r =
        plan(p.lattice, p.map, s, g, quick(a, 9, 6, 100), [&seen](const IterationRecord& rec) {
          seen.push_back(rec);
          return rec.iteration < 3;
        });
    EXPECT_EQ(r.status, Status::kCancelled) << toString(a);
    EXPECT_TRUE(validPath(r, p.lattice, p.map, SearchOptions{}, s, g));
    EXPECT_TRUE(consistentHistory(r, 3));
    ASSERT_EQ(seen.size(), 3u);
    for (int n = 0; n < 3; ++n) {
      EXPECT_EQ(seen[n].iteration, n + 1);
      EXPECT_TRUE(sameBits(seen[n].best_length_m, r.history[n]));
      EXPECT_GE(seen[n].iteration_best_m, seen[n].best_length_m);
      EXPECT_GE(seen[n].elapsed_s, 0);
    }
    // A callback that always continues changes nothing: same path as without one.
    const PlanResult with = plan(p.lattice, p.map, s, g, quick(a, 9, 6, 20),
                                 [](const IterationRecord&) { return true; });
    const PlanResult without = plan(p.lattice, p.map, s, g, quick(a, 9, 6, 20));
    EXPECT_TRUE(identical(with, without));
    EXPECT_EQ(with.status, Status::kSuccess);
  }
}

// --- the stop at the known optimum (issue 23 item 5) -------------------------------------------

TEST(Planners, AColonyStopsAtTheKnownOptimumWithThePathOfTheFullRun) {
  const BundledProblem p("b_steep_slope_21x21.asc");
  const Index3 s = p.over(0, 10), g = p.over(20, 4);
  const SearchGraph graph(p.lattice, p.map, s, g, SearchOptions{});
  const double optimum = planOptimal(graph).length_m;
  const double within = optimum * (1 + kOptimumTolerance);
  int stopped = 0, same = 0;
  for (const Algorithm a : {Algorithm::kIaco, Algorithm::kAco})
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      PlannerOptions po = quick(a, seed, 10, 100);
      po.colony.local_search_rounds = 1;  // the optimum found after some iterations, not at once
      const PlanResult full = plan(graph, po);
      EXPECT_FALSE(full.stopped_at_optimum) << "no optimum known: no stop";
      const auto at = std::find_if(full.history.begin(), full.history.end(),
                                   [&](double h) { return h <= within; });
      const bool reaches = at != full.history.end();
      po.colony.known_optimum_m = optimum;
      std::vector<PlanResult> byThreads;
      for (int threads : {1, 2, 3}) {
        po.search.threads = threads;
        std::vector<IterationRecord> seen;
        byThreads.push_back(plan(graph, po, [&seen](const IterationRecord& rec) {
          seen.push_back(rec);
          return true;
        }));
        const PlanResult& r = byThreads.back();
        EXPECT_EQ(r.stopped_at_optimum, reaches) << toString(a) << " seed " << seed;
        EXPECT_EQ(r.iterations, reaches ? int(at - full.history.begin()) + 1 : 100);
        ASSERT_EQ(int(seen.size()), r.iterations);
        EXPECT_EQ(seen.back().at_optimum, reaches);
        EXPECT_TRUE(identical(r, byThreads.front())) << threads << " threads";
      }
      const PlanResult& r = byThreads.front();
      // Its best is the full run's at that iteration: the full run's own path, or (a tie) another
      // order of the same moves whose sum the full run later beat by a few ulps.
      EXPECT_TRUE(sameBits(r.length_m, reaches ? *at : full.length_m));
      EXPECT_LE(r.length_m, full.length_m * (1 + kOptimumTolerance));
      if (sameBits(r.length_m, full.length_m)) {
        EXPECT_EQ(r.positions, full.positions) << "the path of the full run, bit for bit";
        same += reaches;
      }
      stopped += reaches && r.iterations > 1;
    }
  EXPECT_GE(stopped, 2) << "some colonies must reach the optimum after their first iteration";
  EXPECT_GE(same, 2) << "and return the full run's path";
}

TEST(Planners, TheStopAtTheOptimumIsOffForThePaperAndAKnownOptimumMustBeALength) {
  const BundledProblem p("b_steep_slope_21x21.asc");
  const SearchGraph graph(p.lattice, p.map, p.over(0, 10), p.over(20, 4), SearchOptions{});
  PlannerOptions po = paperPreset();
  po.colony.known_optimum_m = planOptimal(graph).length_m;
  po.colony.iterations = 30;
  for (const Algorithm a : {Algorithm::kIaco, Algorithm::kAco}) {
    po.algorithm = a;
    const PlanResult r = plan(graph, po);
    EXPECT_EQ(r.iterations, 30) << toString(a);
    EXPECT_FALSE(r.stopped_at_optimum);
  }
  for (double bad : {-1.0, kInf, std::nan("")}) {
    po.colony.known_optimum_m = bad;
    EXPECT_THROW(plan(graph, po), InvalidInput) << bad;
  }
}

}  // namespace
}  // namespace iaco3d::test
