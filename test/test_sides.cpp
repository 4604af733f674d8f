// The best side of every obstacle (issue 23 item 3, planners/alternatives.hpp): the request
// refines the best lattice path through each distinct corridor of the search graph besides the
// runs' own paths, and delivers the shortest valid refined path.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "fixtures.hpp"
#include "iaco3d/iaco3d.hpp"
#include "side_fixtures.hpp"

namespace iaco3d {
namespace {

using side_fixtures::NearTieBank;

using side_fixtures::kTieOffset;
using side_fixtures::kTieRise;

/// Every segment free under dense sampling too (a tenth of the smallest spacing).
::testing::AssertionResult denselyFree(const BathymetryMap& map, const std::vector<Vec3>& p,
                                       double step) {
  for (std::size_t n = 1; n < p.size(); ++n) {
    const int k = int(std::ceil((p[n] - p[n - 1]).norm() / step));
    for (int t = 0; t <= k; ++t) {
      const Vec3 q = p[n - 1] + (p[n] - p[n - 1]) * (double(t) / std::max(k, 1));
      if (!map.isFree(q))
        return ::testing::AssertionFailure() << detail::str(q) << ": " << map.whyNotFree(q);
    }
  }
  return ::testing::AssertionSuccess();
}

TEST(Sides, ANearTieBankIsPassedOnItsShorterSide) {
  const NearTieBank b(kTieOffset, kTieRise);
  RequestOptions o;
  o.planner.algorithm = Algorithm::kOptimal;
  const PlanOutcome out = planRequest(b.map, b.lattice, b.request(), o);
  ASSERT_TRUE(out) << out.message;
  const std::vector<Vec3>& path = *out.deliveredPath(*out.best());
  // What the lattice optimum alone refines to (the request before issue 23 item 3).
  const RefinedPath own = refinePath(
      b.map, joinEnds(out.runs[0].raw.positions, out.start_join, out.goal_join), o.refine);
  ASSERT_TRUE(own) << own.message;
  const double delivered = polylineLength(path);
  EXPECT_EQ(NearTieBank::side(path, NearTieBank::kY + b.offset), -1)
      << "the bank lies north of the crossing: the south side is the shorter";
  EXPECT_LT(delivered, own.length_m * 0.99)
      << "the optimum's own side refines to " << own.length_m << " m";
  EXPECT_TRUE(test::validDelivered(b.map, path));
  EXPECT_TRUE(denselyFree(b.map, path, 1.0));
  EXPECT_EQ(path.front(), b.start);
  EXPECT_EQ(path.back(), b.goal);
}

TEST(Sides, ColonyRunsDeliverTheShorterSideTheSameForAnyThreadCount) {
  const NearTieBank b(kTieOffset, kTieRise);
  RequestOptions dp;
  dp.planner.algorithm = Algorithm::kOptimal;
  const PlanOutcome best = planRequest(b.map, b.lattice, b.request(), dp);
  ASSERT_TRUE(best) << best.message;
  std::vector<std::vector<Vec3>> paths;
  for (int threads : {1, 2, 3}) {
    RequestOptions o;
    o.planner.colony.seed = 11;
    o.planner.search.threads = threads;
    const PlanOutcome out = planRequest(b.map, b.lattice, b.request(3), o);
    ASSERT_TRUE(out) << out.message;
    ASSERT_EQ(out.runs.size(), 3u);
    for (const RunOutcome& r : out.runs) {
      ASSERT_TRUE(r.refined) << r.refined.message;
      EXPECT_EQ(NearTieBank::side(r.refined.positions, NearTieBank::kY + b.offset), -1);
      EXPECT_LE(r.refined.length_m, best.runs[0].refined.length_m + 1e-6)
          << "the corridors' best paths are refined for every run (a colony's own path through "
             "the same corridor refined to 20,498 m)";
      paths.push_back(r.refined.positions);
    }
  }
  for (std::size_t k = 3; k < paths.size(); ++k)
    EXPECT_EQ(paths[k], paths[k % 3]) << "the same seed gives the same path for any thread count";
}

TEST(Sides, TheBankHasOneCorridorOnEachSideAndTheFirstIsAnOptimum) {
  const NearTieBank b(kTieOffset, kTieRise);
  const Index3 s = b.lattice.geometry().nearest(b.start), g = b.lattice.geometry().nearest(b.goal);
  const SearchGraph graph(b.lattice, b.map, s, g, SearchOptions{});
  const std::vector<PlanResult> c = corridorPaths(graph);
  ASSERT_GE(c.size(), 2u);
  EXPECT_LE(int(c.size()), kCorridorPaths) << "a fixed bound on the extra refinements";
  EXPECT_NEAR(c[0].length_m, planOptimal(graph).length_m, 1e-9 * c[0].length_m);
  int north = 0, south = 0;
  for (const PlanResult& p : c) {
    EXPECT_LE(p.length_m, c[0].length_m * (1 + kCorridorSlack) + 1e-9);
    EXPECT_TRUE(b.map.isFree(p.positions.front()));
    for (std::size_t n = 1; n < p.indices.size(); ++n)
      EXPECT_TRUE(b.map.isSegmentFree(p.positions[n - 1], p.positions[n]));
    const int side = NearTieBank::side(p.positions, NearTieBank::kY + b.offset);
    north += side == 1, south += side == -1;
  }
  EXPECT_GE(north, 1);
  EXPECT_GE(south, 1);
  EXPECT_EQ(corridorPaths(graph)[1].positions, c[1].positions) << "deterministic";
  const std::vector<PlanResult> other = corridorPaths(graph, {c[0].indices});
  ASSERT_GE(other.size(), 1u);
  EXPECT_EQ(other[0].positions, c[1].positions) << "a known path's corridor is not returned";
}

TEST(Sides, OpenWaterHasOneCorridorAndDeliversTheStraightLine) {
  const BathymetryMap map(test::flatGrid(40, 20, -100, 100));
  const Lattice l = Lattice::fromMap(map, map.defaultGeometry(11));
  const Vec3 s(250, 1050, -50), g(3750, 650, -40);
  const SearchGraph graph(l, map, l.geometry().nearest(s), l.geometry().nearest(g), {});
  EXPECT_EQ(corridorPaths(graph).size(), 1u);
  RequestOptions o;
  o.planner.algorithm = Algorithm::kOptimal;
  const PlanOutcome out =
      planRequest(map, l, PlanRequest{Endpoint::at(s), Endpoint::at(g), 1, nullptr}, o);
  ASSERT_TRUE(out) << out.message;
  EXPECT_LE(out.corridors.size(), 1u) << "one corridor: at most its best path besides the run's";
  EXPECT_EQ(out.runs[0].refined.positions.size(), 2u);
  EXPECT_NEAR(out.runs[0].refined.length_m, (g - s).norm(), 1e-9);
}

// Issue 22: the optimum read from the corridors' labels is planOptimal's, bit for bit, and the
// labels (their two sweeps side by side), the regions (plane by plane in parallel) and the
// corridors are the same for 1, 2 and 3 threads, on a lattice large enough to use them.
TEST(Sides, TheLabelsRegionsAndCorridorsAreTheSameForAnyThreadCount) {
  const BathymetryMap map(readEsriAscii(test::sourcePath("data/b_steep_slope_21x21.asc")));
  const LatticeGeometry base = map.defaultGeometry(18);
  const Lattice l = Lattice::fromMap(
      map, map.geometryWithSpacing(Vec3(21000.0 / 74, 21000.0 / 74, base.spacing.z())));
  const Index3 top = l.shape() - 1;
  Index3 s(0, 62, 7), g(top[0], 15, 14);
  while (!l.feasible(s)) ++s[2];
  while (!l.feasible(g)) ++g[2];
  const SearchGraph graph(l, map, s, g, SearchOptions{});
  ASSERT_TRUE(graph.reachable());
  ASSERT_GE(graph.liveNodeCount(), detail::kParallelSweepNodes) << "large enough for threads";
  const PlanResult optimum = planOptimal(graph);
  detail::ViaLabels one;
  ASSERT_TRUE(detail::viaLabels(graph, {}, one, 1).backward);
  const PlanResult read = optimumFromLabels(graph, one);
  EXPECT_EQ(read.positions, optimum.positions);
  EXPECT_EQ(std::memcmp(&read.length_m, &optimum.length_m, sizeof(double)), 0);
  const double limit = optimum.length_m * (1 + kCorridorSlack);
  detail::CorridorRegions regionsOne;
  ASSERT_TRUE(detail::corridorRegions(graph, one, limit, {}, regionsOne, 1));
  const std::vector<PlanResult> corridorsOne = corridorPathsFrom(graph, one, {}, {}, 1);
  ASSERT_GE(corridorsOne.size(), 1u);
  for (int threads : {2, 3}) {
    detail::ViaLabels v;
    const detail::SweepsDone done = detail::viaLabels(graph, {}, v, threads);
    ASSERT_TRUE(done.forward && done.backward);
    EXPECT_TRUE(v.f == one.f && v.b == one.b && v.pred == one.pred && v.next == one.next)
        << threads << " threads";
    detail::CorridorRegions c;
    ASSERT_TRUE(detail::corridorRegions(graph, v, limit, {}, c, threads));
    EXPECT_TRUE(c.region == regionsOne.region) << threads << " threads";
    EXPECT_TRUE(c.best == regionsOne.best) << threads << " threads";
    const std::vector<PlanResult> corridors = corridorPathsFrom(graph, v, {}, {}, threads);
    ASSERT_EQ(corridors.size(), corridorsOne.size());
    for (std::size_t k = 0; k < corridors.size(); ++k)
      EXPECT_EQ(corridors[k].positions, corridorsOne[k].positions) << threads << " threads";
  }
}

TEST(Sides, AStoppedGraphHasNoCorridors) {
  const NearTieBank b(kTieOffset, kTieRise);
  const Index3 s = b.lattice.geometry().nearest(b.start), g = b.lattice.geometry().nearest(b.goal);
  const SearchGraph graph(b.lattice, b.map, s, g, SearchOptions{});
  EXPECT_TRUE(corridorPaths(graph, {}, Termination([] { return true; }, kInf)).empty());
}

}  // namespace
}  // namespace iaco3d

namespace iaco3d {
namespace {

// The polish refines a path's corners, not the points a densification put on its straight
// segments: a 1 m-densified 150 km path (147,650 points) was refined whole, 3.8 s past a 1.5 s
// time limit (rostest plan_path's time-limit test).
TEST(Sides, ThePolishRefinesTheCornersOfADensifiedPath) {
  std::vector<Vec3> path;
  for (int i = 0; i <= 100; ++i) path.push_back(Vec3(i, 0, 0));         // straight, densified
  for (int j = 1; j <= 50; ++j) path.push_back(Vec3(100, j, 0.5 * j));  // a corner, then straight
  const std::vector<Vec3> c = cornersOf(path);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0], path.front());
  EXPECT_EQ(c[1], Vec3(100, 0, 0));
  EXPECT_EQ(c[2], path.back());
  EXPECT_EQ(cornersOf({Vec3(0, 0, 0), Vec3(1, 1, 1)}).size(), 2u);
  EXPECT_NEAR(polylineLength(c), polylineLength(path), 1e-9);
}

}  // namespace
}  // namespace iaco3d
