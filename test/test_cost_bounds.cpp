// Issue 21, the speed of the searches on the time (planners/cost_bounds.hpp, lazy_optimum.hpp,
// cost_route.hpp's TimeToGoal): the ground-speed bound of a gridded field's cells is never
// below the ground speed anywhere in them, so the time bound is never above a segment's
// integrated time; the exact optimum that prices only the edges that can matter is the full
// sweep's bit for bit (labels, path, any thread count) in steady, time-varying and waiting
// cases, pricing fewer edges; the route's heuristic is never above the exact time to the goal.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <queue>
#include <random>
#include <vector>

#include "fixtures.hpp"
#include "iaco3d/planners/cost_bounds.hpp"
#include "iaco3d/planners/cost_route.hpp"
#include "iaco3d/planners/lazy_optimum.hpp"
#include "iaco3d/planners/optimal_cost.hpp"

namespace {
using namespace iaco3d;
using iaco3d::test::TensorMap;

/// A 3D, time-varying gridded field of random velocities (some stronger than the vehicle, some
/// fill values when `fills`), on [0, 100] × [0, 80] × [−20, 0] and t in [0, 600].
GridCurrents randomField(std::uint64_t seed, double peak, bool fills = false) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-peak, peak);
  GridAxis x = regularAxis(0, 100, 12.5), y = regularAxis(0, 80, 10), z = regularAxis(-20, 0, 10),
           t = regularAxis(0, 600, 300);
  const std::size_t n = x.size() * y.size() * z.size() * t.size();
  std::vector<float> a(n), b(n), c(n);
  for (std::size_t i = 0; i < n; ++i) {
    a[i] = float(u(rng)), b[i] = float(u(rng)), c[i] = float(0.2 * u(rng));
    if (fills && i % 97 == 5) a[i] = std::numeric_limits<float>::quiet_NaN();
  }
  return GridCurrents(x, y, z, t, a, b, c);
}

std::vector<Vec3> unitDirections(std::mt19937_64& rng, int count) {
  std::normal_distribution<double> g;
  std::vector<Vec3> d;
  for (int i = 0; i < count; ++i) d.push_back(Vec3(g(rng), g(rng), g(rng)).normalized());
  return d;
}

TEST(CostBounds, TheGroundSpeedBoundHoldsEverywhereInItsCells) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const GridCurrents f = randomField(seed, 1.2, seed == 3);
    std::mt19937_64 rng(seed + 10);
    const std::vector<Vec3> dirs = unitDirections(rng, 12);
    const double V = 1.0;
    const GroundSpeedBound<GridCurrents> bound(f, dirs, V, Vec3(0, 0, -20), Vec3(100, 80, 0));
    std::uniform_real_distribution<double> X(0, 100), Y(0, 80), Z(-20, 0), T(0, 600), W(0, 1);
    int checked = 0;
    for (int trial = 0; trial < 400; ++trial) {
      const Vec3 p(X(rng), Y(rng), Z(rng));
      const Vec3 q = (p + Vec3(15 * (W(rng) - 0.5), 15 * (W(rng) - 0.5), 6 * (W(rng) - 0.5)))
                         .cwiseMax(Vec3(0, 0, -20))
                         .cwiseMin(Vec3(100, 80, 0));
      const Vec3 lo = p.cwiseMin(q), hi = p.cwiseMax(q);
      for (std::size_t m = 0; m < dirs.size(); ++m) {
        const double S = bound.speedMax(m, lo, hi);
        for (int k = 0; k < 20; ++k) {  // points of the box at random times
          const Vec3 r = lo + (hi - lo).cwiseProduct(Vec3(W(rng), W(rng), W(rng)));
          const Vec3 c = f.velocity(r, T(rng));
          if (!knownCurrent(c)) continue;
          const double along = c.dot(dirs[m]);
          const double disc = V * V - c.squaredNorm() + along * along;
          if (disc < 0) continue;  // cannot be held there: nothing to bound
          ++checked;
          ASSERT_LE(along + std::sqrt(disc), S) << "seed " << seed << " trial " << trial;
        }
      }
    }
    EXPECT_GT(checked, 20000);
  }
}

TEST(CostBounds, ACrossCurrentStrongerThanTheVehicleEverywhereBoundsTheSpeedToZero) {
  // 1.5 m/s across x and 0.3 m/s along it, give or take 0.1 m/s from sample to sample
  std::vector<float> u, v;
  for (int i = 0; i < 5 * 5; ++i) u.push_back(0.3f + 0.1f * float(i % 3)), v.push_back(1.5f);
  const GridCurrents f(regularAxis(0, 40, 10), regularAxis(0, 40, 10), GridAxis{{0.0}},
                       GridAxis{{0.0}}, u, v, {});
  const GroundSpeedBound<GridCurrents> bound(f, {Vec3::UnitX(), Vec3::UnitY()}, 1.0, Vec3(0, 0, 0),
                                             Vec3(40, 40, 0));
  EXPECT_EQ(bound.speedMax(0, Vec3(5, 5, 0), Vec3(25, 15, 0)), 0.0);
  EXPECT_EQ(timeBoundOf(20, 0.0, 1.0, 1e-7), kInf);  // so the edge is known unholdable
  // along the current: 1.5 m/s, and at least 0.3 m/s across to cancel
  EXPECT_NEAR(bound.speedMax(1, Vec3(5, 5, 0), Vec3(25, 15, 0)),
              1.5 + std::sqrt(1 - double(0.3f) * double(0.3f)), 1e-6);
  // beyond the table: V + the field's largest speed
  EXPECT_DOUBLE_EQ(bound.speedMax(0, Vec3(-5, 5, 0), Vec3(5, 5, 0)), 1.0 + f.maxSpeed());
}

TEST(CostBounds, TheTimeBoundIsNeverAboveTheIntegratedTime) {
  // a random field, and a smooth one (a vortex sampled on the same box), where it is tight
  for (const bool smooth : {false, true}) {
    const GridCurrents f =
        smooth ? sampleCurrents(RankineVortex{Vec3(50, 40, 0), 20, 0.7}, regularAxis(0, 100, 10),
                                regularAxis(0, 80, 10), regularAxis(0, 600, 300))
               : randomField(7, 0.9);
    const Vec3 top(100, 80, smooth ? 0 : 0), bottom(0, 0, smooth ? 0 : -20);
    VehicleOptions o;
    o.speed_mps = 1.0;
    o.objective = Objective::kTime;
    const TravelCost<GridCurrents> cost(f, o);
    std::mt19937_64 rng(8);
    std::uniform_real_distribution<double> X(0, 100), Y(0, 80), Z(bottom.z() - 1e-9, top.z()),
        T(0, 500);
    int feasible = 0;
    double tightest = 0;
    for (int trial = 0; trial < 3000; ++trial) {
      const Vec3 a(X(rng), Y(rng), Z(rng));
      const Vec3 b =
          (a + Vec3(X(rng) - 50, Y(rng) - 40, Z(rng) + 10) * 0.2).cwiseMax(bottom).cwiseMin(top);
      const double L = (b - a).norm();
      if (L == 0) continue;
      const GroundSpeedBound<GridCurrents> bound(f, {(b - a) / L}, o.speed_mps, bottom, top);
      const double lb = timeBoundOf(L, bound.speedMax(0, a.cwiseMin(b), a.cwiseMax(b)), o.speed_mps,
                                    o.time_tolerance);
      const SegmentCost c = cost.fastest(a, b, T(rng));
      if (!c.feasible()) continue;
      ++feasible;
      ASSERT_LE(lb, c.time_s) << "trial " << trial;
      tightest = std::max(tightest, lb / c.time_s);
    }
    EXPECT_GT(feasible, 500);
    if (smooth) {
      EXPECT_GT(tightest, 0.97);  // not vacuous where the field is smooth
    }
  }
}

/// A plane-lattice problem on the random field's box.
struct Problem {
  LatticeGeometry geo;
  TensorMap map;
  Lattice lattice;
  SearchGraph graph;
  /// `wide`: planes of 41 × 3 nodes (y every 2 m), which two threads sweep by chunks of heads
  /// (forHeadChunks: at least 64 nodes and twice the moves' reach); else 17 × 3 (one chunk).
  Problem(std::uint64_t salt, int threads, bool wide = false)
      : geo(test::geometry(shape(wide), Vec3(5, wide ? 2 : 5, 10), Vec3(0, 0, -20))),
        map(geo, feasibility(salt, wide), 0.1, salt),
        lattice(map.lattice()),
        graph(lattice, map, Index3(0, wide ? 20 : 8, 1), Index3(20, wide ? 12 : 5, 2),
              options(threads)) {}
  static Index3 shape(bool wide) { return Index3(21, wide ? 41 : 17, 3); }
  static FeasibilityTensor feasibility(std::uint64_t salt, bool wide) {
    FeasibilityTensor f = test::randomFeasibility(shape(wide), 0.85, salt);
    f(0, wide ? 20 : 8, 1) = f(20, wide ? 12 : 5, 2) = 1;
    return f;
  }
  static SearchOptions options(int threads) {
    SearchOptions o;
    o.window_lateral = 2;
    o.window_vertical = 1;
    o.threads = threads;
    return o;
  }
};

void expectSameOptimum(const LabelPlanResult& full, const LabelPlanResult& lazy) {
  ASSERT_EQ(full.plan.status, lazy.plan.status);
  EXPECT_EQ(full.label, lazy.label);  // bit for bit
  EXPECT_EQ(full.labels, lazy.labels);
  EXPECT_EQ(full.plan.positions, lazy.plan.positions);
}

TEST(LazyOptimum, TheSameOptimumAsTheFullSweepBitForBitPricingFewerEdges) {
  // steady: the random field at one time; time-varying; time-varying with waiting
  const GridCurrents unsteady = randomField(11, 0.8);
  const GridCurrents steady = sampleCurrents(RankineVortex{Vec3(50, 40, 0), 20, 0.7},
                                             regularAxis(-10, 110, 10), regularAxis(-10, 90, 10));
  for (std::uint64_t salt : {1u, 2u, 3u}) {
    for (int threads : {1, 2}) {
      const Problem p(salt, threads);
      ASSERT_TRUE(p.graph.reachable());
      VehicleOptions o;
      o.speed_mps = 1.0;
      o.objective = Objective::kTime;
      long long priced = 0;
      {
        const TravelCost<GridCurrents> cost(steady, o);
        const LabelPlanResult lazy = planOptimalTimeLazy(p.graph, cost, {}, &priced);
        expectSameOptimum(planOptimalTravel(p.graph, cost), lazy);
        EXPECT_LT(priced, p.graph.edgeCount() / 2) << "salt " << salt;
        ASSERT_TRUE(lazy.plan);
      }
      for (double wait : {0.0, 600.0}) {
        o.max_wait_s = wait;
        o.depart_s = 100.0 * double(salt);
        const TravelCost<GridCurrents> cost(unsteady, o);
        const LabelPlanResult lazy = planOptimalTimeLazy(p.graph, cost, {}, &priced);
        expectSameOptimum(planOptimalTravel(p.graph, cost), lazy);
        EXPECT_LT(priced, p.graph.edgeCount()) << "salt " << salt << " wait " << wait;
      }
    }
  }
}

TEST(LazyOptimum, PlanesSweptByChunksOnTwoThreadsGiveTheOneThreadOptimum) {
  const GridCurrents unsteady = randomField(12, 0.8);
  const GridCurrents steady = sampleCurrents(RankineVortex{Vec3(50, 40, 0), 20, 0.7},
                                             regularAxis(-10, 110, 10), regularAxis(-10, 90, 10));
  for (std::uint64_t salt : {5u, 6u}) {
    const Problem one(salt, 1, true), two(salt, 2, true);
    ASSERT_TRUE(one.graph.reachable());
    ASSERT_GE(two.graph.nu() * two.graph.nv(), 64);  // chunked on two threads
    VehicleOptions o;
    o.speed_mps = 1.0;
    o.objective = Objective::kTime;
    for (const GridCurrents* field : {&steady, &unsteady}) {
      const TravelCost<GridCurrents> cost(*field, o);
      long long pricedOne = 0, pricedTwo = 0;
      const LabelPlanResult a = planOptimalTimeLazy(one.graph, cost, {}, &pricedOne);
      const LabelPlanResult b = planOptimalTimeLazy(two.graph, cost, {}, &pricedTwo);
      ASSERT_TRUE(a.plan) << a.plan.message;
      expectSameOptimum(a, b);
      expectSameOptimum(planOptimalTravel(two.graph, cost), b);
      EXPECT_EQ(a.infeasible_edges, b.infeasible_edges);
      EXPECT_EQ(pricedOne, pricedTwo);
      EXPECT_LT(pricedTwo, two.graph.edgeCount());
    }
  }
}

TEST(LazyOptimum, AnAnalyticFieldFallsBackToItsPeakAndStaysExact) {
  const Problem p(4, 1);
  VehicleOptions o;
  o.speed_mps = 1.0;
  o.objective = Objective::kTime;
  TidalCurrent tide;
  tide.amplitude_mps = 0.6;
  tide.period_s = 900;
  const TravelCost<TidalCurrent> cost(tide, o);
  expectSameOptimum(planOptimalTravel(p.graph, cost), planOptimalTimeLazy(p.graph, cost));
}

TEST(RouteHeuristic, NeverAboveTheExactTimeToTheGoal) {
  const GridCurrents steady = sampleCurrents(RankineVortex{Vec3(50, 40, 0), 20, 0.7},
                                             regularAxis(-10, 110, 10), regularAxis(-10, 90, 10));
  VehicleOptions o;
  o.speed_mps = 1.0;
  o.objective = Objective::kTime;
  const TravelCost<GridCurrents> cost(steady, o);
  const Problem p(5, 1);
  const LatticeGeometry& g = p.lattice.geometry();
  const Index3 goal(20, 5, 2);
  const detail::TimeToGoal<GridCurrents> h(p.lattice, cost, goal, {});
  ASSERT_TRUE(h.ready());
  // the exact time to the goal over the 26 moves (steady: a move's time does not depend on when)
  const detail::Neighbourhood nb(g);
  std::vector<double> exact(std::size_t(g.size()), kInf);
  using Entry = std::pair<double, long long>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  const long long gid = detail::linearId(g, goal);
  exact[std::size_t(gid)] = 0;
  open.push({0, gid});
  while (!open.empty()) {
    const auto [d, vid] = open.top();
    open.pop();
    if (d > exact[std::size_t(vid)]) continue;
    const Index3 v = detail::fromLinearId(g, vid);
    for (int m = 0; m < 26; ++m) {
      const Index3 u = v - nb.offset[m];
      if (!p.lattice.feasible(u)) continue;
      const SegmentCost c = cost.fastest(p.lattice.position(u), p.lattice.position(v), 0);
      if (!c.feasible()) continue;
      const long long uid = vid - nb.delta[m];
      if (d + c.time_s < exact[std::size_t(uid)])
        exact[std::size_t(uid)] = d + c.time_s, open.push({d + c.time_s, uid});
    }
  }
  int compared = 0;
  double tightest = 0;
  for (long long id = 0; id < g.size(); ++id) {
    if (!(exact[std::size_t(id)] < kInf) || exact[std::size_t(id)] == 0) continue;
    ++compared;
    ASSERT_LE(h.at(id), exact[std::size_t(id)]) << "node " << id;
    tightest = std::max(tightest, h.at(id) / exact[std::size_t(id)]);
  }
  EXPECT_GT(compared, 500);
  EXPECT_GT(tightest, 0.9);  // it sees the current: not the straight-line bound's slack
}

}  // namespace
