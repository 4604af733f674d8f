// The global route on a current's objective (issue 21 item 3, planners/cost_route.hpp): the A*
// route's time (energy) equals a brute-force Dijkstra's on the same 26-connected graph with the
// same edge values, its heuristic never overestimates, a time-optimal route that curves back
// against the main axis (riding a vortex) beats the plane lattice's exact time optimum and the
// request delivers it, and without a field the route is the one by length.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "fixtures.hpp"
#include "iaco3d/iaco3d.hpp"
#include "iaco3d/planners/cost_model.hpp"
#include "iaco3d/planners/cost_route.hpp"
#include "route_fixtures.hpp"

namespace iaco3d {
namespace {

/// Open water with a box of land [lo, hi] (none when lo > hi).
struct BoxWater {
  Vec3 lo = Vec3::Constant(1), hi = Vec3::Constant(-1);
  bool isFree(const Vec3& p) const {
    return p.allFinite() && !((p.array() >= lo.array()).all() && (p.array() <= hi.array()).all());
  }
  bool isSegmentFree(const Vec3& a, const Vec3& b) const {
    const int n = 64;
    for (int s = 0; s <= n; ++s)
      if (!isFree(a + (b - a) * (double(s) / n))) return false;
    return true;
  }
  std::string whyNotFree(const Vec3& p) const { return isFree(p) ? "" : "land"; }
};

LatticeGeometry grid(int nx, int ny, int nz, double h = 100, double dz = 20) {
  LatticeGeometry g;
  g.origin = Vec3(0, 0, -100);
  g.spacing = Vec3(h, h, dz);
  g.shape = Index3(nx, ny, nz);
  return g;
}

/// The least value at `goal` from `start` by brute force (route_fixtures' O(N²) Dijkstra, no
/// heap, no heuristic), every edge relaxed with the same labels (CostLabels) the route search
/// prices its moves by.
template <class Map, class Field>
double bruteForce(const Lattice& lat, const Map& map, const Index3& start, const Index3& goal,
                  const TravelCost<Field>& cost) {
  const detail::CostLabels<Field> labels(cost);
  const auto relax = [&](const Vec3& a, const Vec3& b, double l) { return labels.relax(a, b, l); };
  return route_fixtures::bruteForceLabel(lat, map, start, goal, labels.start(), relax) -
         labels.start();
}

VehicleOptions vehicle(double speed, Objective objective = Objective::kAuto) {
  VehicleOptions v;
  v.speed_mps = speed;
  v.speed_min_mps = std::min(0.5, speed);
  v.objective = objective;
  return v;
}

/// The route's value against the brute force, and its path's own value.
template <class Map, class Field>
void expectExact(const Lattice& lat, const Map& map, const Index3& s, const Index3& g,
                 const TravelCost<Field>& cost, const char* what) {
  const GlobalRoute r = findRouteOnCost(lat, map, s, g, cost);
  const double brute = bruteForce(lat, map, s, g, cost);
  ASSERT_TRUE(std::isfinite(brute)) << what;
  ASSERT_TRUE(r) << what << ": " << r.message;
  EXPECT_NEAR(r.cost, brute, 1e-9 * brute) << what;
  EXPECT_NEAR(detail::CostLabels<Field>(cost).value(r.positions), r.cost, 1e-9 * brute) << what;
  EXPECT_EQ(r.positions.front(), lat.position(s));
  EXPECT_EQ(r.positions.back(), lat.position(g));
  std::printf("%s: route %.6f, brute force %.6f, %lld expanded of %lld nodes\n", what, r.cost,
              brute, r.expanded, (long long)lat.shape().prod());
}

TEST(RouteOnCost, TheRouteEqualsABruteForceDijkstraOnTheSameGraph) {
  const BoxWater map{Vec3(350, 250, -100), Vec3(450, 650, 1000)};  // a wall with water around
  const Lattice lat = Lattice::fromMap(map, grid(11, 9, 3));
  const Index3 s(0, 4, 1), g(10, 4, 1);
  // a steady vortex (peak 0.8 m/s against 1 m/s), on time and on energy
  const RankineVortex vortex{Vec3(500, 450, 0), 150, 0.8};
  expectExact(lat, map, s, g, TravelCost<RankineVortex>(vortex, vehicle(1.0)), "vortex, time");
  expectExact(lat, map, s, g, TravelCost<RankineVortex>(vortex, vehicle(1.0, Objective::kEnergy)),
              "vortex, energy");
  // a uniform current against the track, and the unsteady double gyre (arrival-time labels)
  const UniformCurrent against{Vec3(-0.6, 0.2, 0)};
  expectExact(lat, map, s, g, TravelCost<UniformCurrent>(against, vehicle(1.0)), "uniform, time");
  const DoubleGyre gyre = DoubleGyre::shadden2005(800, 0.6, true);
  for (double depart : {0.0, 900.0, 2000.0}) {
    VehicleOptions v = vehicle(1.0);
    v.depart_s = depart;
    expectExact(lat, map, s, g, TravelCost<DoubleGyre>(gyre, v), "unsteady gyre, time");
  }
}

TEST(RouteOnCost, TheHeuristicNeverOverestimates) {
  const BoxWater map{Vec3(350, 250, -100), Vec3(450, 650, 1000)};
  const Lattice lat = Lattice::fromMap(map, grid(11, 9, 3));
  const Index3 g(10, 4, 1);
  const Vec3 pg = lat.position(g);
  const RankineVortex vortex{Vec3(500, 450, 0), 150, 0.8};
  const DoubleGyre gyre = DoubleGyre::shadden2005(800, 0.6, true);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> ui(0, 10), uj(0, 8), uk(0, 2);
  int checked = 0;
  const auto sample = [&](const auto& cost) {
    const double perMetre = objectivePerMetreBound(cost);
    ASSERT_GT(perMetre, 0);
    for (int n = 0; n < 25; ++n) {
      const Index3 s(ui(rng), uj(rng), uk(rng));
      if (!lat.feasible(s) || (s == g).all()) continue;
      // the exact value from s to the goal (brute force) is never below the heuristic
      const double exact = bruteForce(lat, map, s, g, cost);
      ASSERT_TRUE(std::isfinite(exact));
      EXPECT_LE((lat.position(s) - pg).norm() * perMetre, exact) << "from " << s.transpose();
      ++checked;
    }
    // and no straight segment anywhere costs less than its length times the bound
    std::uniform_real_distribution<double> ux(0, 1000), uy(0, 800);
    const detail::CostLabels<std::decay_t<decltype(cost.field())>> labels(cost);
    for (int n = 0; n < 400; ++n) {
      const Vec3 a(ux(rng), uy(rng), -60), b(ux(rng), uy(rng), -60);
      const double t0 = labels.start() + 37.0 * n;
      const double v = labels.relax(a, b, t0) - t0;
      if (std::isfinite(v)) {
        EXPECT_GE(v, (b - a).norm() * perMetre);
      }
    }
  };
  sample(TravelCost<RankineVortex>(vortex, vehicle(1.0)));
  sample(TravelCost<RankineVortex>(vortex, vehicle(1.0, Objective::kEnergy)));
  sample(TravelCost<DoubleGyre>(gyre, vehicle(1.0)));
  EXPECT_GT(checked, 40);
  // the energy bound is the least of (H + k u^3) / (u + C) over the speeds (dense sampling)
  const TravelCost<RankineVortex> energy(vortex, vehicle(1.0, Objective::kEnergy));
  const VehicleOptions& v = energy.options();
  double least = kInf;
  for (int n = 0; n <= 10000; ++n) {
    const double u = v.speed_min_mps + (v.speed_mps - v.speed_min_mps) * n / 10000.0;
    least = std::min(least, (v.hotel_power_w + v.drag_coefficient * u * u * u) / (u + 0.8));
  }
  EXPECT_LE(objectivePerMetreBound(energy), least);
  EXPECT_GT(objectivePerMetreBound(energy), least * (1 - 1e-6));
}

// --- the request: the better of the plane lattice and the route ----------------------------

const test::BundledProblem& shelf() {
  static const test::BundledProblem p("a_flat_shelf_21x21.asc");
  return p;
}

/// A Rankine vortex 4 km south and west of the shelf's node (10, 14), counter-clockwise, R = 3 km,
/// peak 1.2 m/s (the vehicle: 1.5 m/s), sampled every 500 m.
std::shared_ptr<const GridCurrents> shelfVortex() {
  const RankineVortex v{Vec3(293200, 5416800, 0), 3000, 1.2};
  return std::make_shared<const GridCurrents>(
      sampleCurrents([v](const Vec3& q, double) { return v.velocity(Vec3(q.x(), q.y(), 0), 0); },
                     regularAxis(280000, 306000, 500), regularAxis(5404000, 5430000, 500),
                     regularAxis(0, 0, 1), CurrentsOutside::kError));
}

/// From 4 km north of the vortex's centre to 4 km east of it: against the current on the short
/// way (it flows west there), with it the long way round (west, south, east, then north).
PlanRequest aroundTheVortex(int runs = 1) {
  const auto& p = shelf();
  return PlanRequest{Endpoint::node(p.over(10, 14, 4)), Endpoint::node(p.over(14, 10, 4)), runs,
                     shelfVortex()};
}

/// How far a path goes back against the plane lattice's main axis (its largest retreat) [m].
double retreat(const PlanOutcome& o, const std::vector<Vec3>& path) {
  const int a = int(o.graph.axis);
  double ahead = -kInf, back = 0;
  for (const Vec3& q : path) {
    const double s = o.graph.sign * q[a];
    ahead = std::max(ahead, s);
    back = std::max(back, ahead - s);
  }
  return back;
}

/// The plane lattice's exact time optimum refined on the time, as the request refines a run.
double latticeRefined(const PlanOutcome& o, const RequestOptions& opts, const GridCurrents& f) {
  const TravelCost<GridCurrents> cost(f, opts.vehicle);
  const std::vector<Vec3> joined = joinEnds(o.optimum.positions, o.start_join, o.goal_join);
  const RefinedPath r = refineOnCost(shelf().map, joined, opts.refine, cost);
  EXPECT_TRUE(r) << r.message;
  return motionAlong(cost, r.positions).travel_time_s;
}

TEST(RouteOnCost, TheRouteRidesTheVortexAndTheRequestDeliversItOverThePlaneLattice) {
  const PlanRequest req = aroundTheVortex();
  RequestOptions opts;
  opts.planner.algorithm = Algorithm::kOptimal;
  const PlanOutcome o = planRequest(shelf().map, shelf().lattice, req, opts);
  ASSERT_EQ(o.status, RequestStatus::kSuccess) << o.message;
  ASSERT_FALSE(o.route) << "the plane lattice joins the ends";
  ASSERT_TRUE(o.currents && o.best());
  const CurrentsOutcome& c = *o.currents;
  const double lattice = latticeRefined(o, opts, *req.currents);
  const double delivered = o.best()->motion->travel_time_s;
  std::printf(
      "around the vortex: plane lattice optimum %.1f s, refined %.1f s; route %.1f s (%lld "
      "nodes expanded), refined %.1f s; delivered %.1f s (%s); shortest %.1f s\n",
      c.optimum.travel_time_s, lattice, c.route_raw_value, c.route_expanded, c.route.travel_time_s,
      delivered, c.planned_on.c_str(), c.shortest.travel_time_s);
  EXPECT_EQ(c.planned_on, "route");
  EXPECT_LT(delivered, 0.9 * lattice) << "the route beats the plane lattice's refined optimum";
  EXPECT_LT(c.route_raw_value, c.optimum.travel_time_s) << "already unrefined";
  EXPECT_DOUBLE_EQ(delivered, c.route.travel_time_s);
  // the route goes back against the main axis (riding the vortex), which no plane path can
  EXPECT_GT(retreat(o, *o.deliveredPath(*o.best())), 1000.0);
  EXPECT_LT(retreat(o, o.optimum.positions), 1e-6);
  EXPECT_TRUE(test::validDelivered(shelf().map, *o.deliveredPath(*o.best())));
  EXPECT_EQ(o.best()->motion->eta_s.size(), o.deliveredPath(*o.best())->size());
}

TEST(RouteOnCost, SeededColoniesDeliverTheBetterOfTheirPathsAndTheRoute) {
  const PlanRequest req = aroundTheVortex(3);
  RequestOptions opts;
  opts.planner.colony.seed = 5;
  const PlanOutcome o = planRequest(shelf().map, shelf().lattice, req, opts);
  ASSERT_EQ(o.status, RequestStatus::kSuccess) << o.message;
  ASSERT_EQ(o.runs.size(), 3u);
  const CurrentsOutcome& c = *o.currents;
  EXPECT_EQ(c.planned_on, "route");
  for (const RunOutcome& r : o.runs) {
    ASSERT_TRUE(r.motion);
    EXPECT_LE(r.motion->travel_time_s, c.route.travel_time_s) << "seed " << r.raw.seed;
    // each run's delivered path is never slower than its own lattice path
    EXPECT_LE(r.motion->travel_time_s,
              motionAlong(TravelCost<GridCurrents>(*req.currents, opts.vehicle),
                          joinEnds(r.raw.positions, o.start_join, o.goal_join))
                  .travel_time_s);
  }
  // the same delivered paths on 1 and on 2 threads
  for (int threads : {1, 2}) {
    RequestOptions t = opts;
    t.planner.search.threads = threads;
    const PlanOutcome u = planRequest(shelf().map, shelf().lattice, req, t);
    ASSERT_EQ(u.runs.size(), o.runs.size());
    EXPECT_EQ(u.currents->planned_on, c.planned_on);
    for (std::size_t r = 0; r < u.runs.size(); ++r)
      EXPECT_EQ(*u.deliveredPath(u.runs[r]), *o.deliveredPath(o.runs[r])) << threads;
  }
  // with a current that does not favour going round, the plane lattice's paths stay
  PlanRequest plain = req;
  plain.currents = std::make_shared<const GridCurrents>(sampleCurrents(
      [](const Vec3&, double) { return Vec3(0.3, -0.3, 0); }, regularAxis(280000, 306000, 2000),
      regularAxis(5404000, 5430000, 2000), regularAxis(0, 0, 1), CurrentsOutside::kError));
  const PlanOutcome q = planRequest(shelf().map, shelf().lattice, plain, opts);
  ASSERT_EQ(q.status, RequestStatus::kSuccess) << q.message;
  EXPECT_EQ(q.currents->planned_on, "lattice");
  EXPECT_TRUE(q.currents->route.feasible) << q.currents->route_message;
  for (const RunOutcome& r : q.runs) EXPECT_LE(r.motion->value, q.currents->route.value);
}

TEST(RouteOnCost, AlongTheRouteTheOptimumIsTheObjectives) {
  // one vertical column: no plane lattice joins the ends, the route does (issue 9)
  const auto& p = shelf();
  PlanRequest req{Endpoint::node(p.over(10, 14, 1)), Endpoint::node(p.over(10, 14, 8)), 1,
                  shelfVortex()};
  RequestOptions opts;
  opts.planner.algorithm = Algorithm::kOptimal;
  const PlanOutcome o = planRequest(p.map, p.lattice, req, opts);
  ASSERT_EQ(o.status, RequestStatus::kSuccess) << o.message;
  ASSERT_TRUE(o.route && o.currents);
  const CurrentsOutcome& c = *o.currents;
  EXPECT_EQ(c.planned_on, "route");
  ASSERT_TRUE(c.optimum.feasible && c.shortest.feasible);
  EXPECT_NEAR(c.optimum.travel_time_s, o.route->route.cost, 1e-6 * o.route->route.cost);
  EXPECT_LE(c.optimum.travel_time_s, c.shortest.travel_time_s);
  EXPECT_LE(o.best()->motion->travel_time_s, c.optimum.travel_time_s);
  EXPECT_TRUE(o.route->shortest);
  EXPECT_NEAR(o.route->shortest.length_m, o.route->shortest.cost, 1e-9);
}

TEST(RouteOnCost, NoHoldableRouteIsNoPathNamingTheCurrent) {
  // a 2 m/s current everywhere against a 1.5 m/s vehicle: no move but with the current can be
  // held, and the column's vertical moves cannot (the cross current beats the vehicle)
  const auto& p = shelf();
  PlanRequest req{Endpoint::node(p.over(10, 14, 1)), Endpoint::node(p.over(10, 14, 8)), 1, nullptr};
  req.currents = std::make_shared<const GridCurrents>(sampleCurrents(
      [](const Vec3&, double) { return Vec3(2.0, 0, 0); }, regularAxis(280000, 306000, 2000),
      regularAxis(5404000, 5430000, 2000), regularAxis(0, 0, 1), CurrentsOutside::kError));
  RequestOptions opts;
  opts.planner.algorithm = Algorithm::kOptimal;
  const PlanOutcome o = planRequest(p.map, p.lattice, req, opts);
  std::printf("%s\n", o.message.c_str());
  EXPECT_EQ(o.status, RequestStatus::kNoPath);
  EXPECT_NE(o.message.find("against the current"), std::string::npos) << o.message;
  EXPECT_NE(o.message.find("a collision-free route of"), std::string::npos) << o.message;
  // in still water the same column is planned
  req.currents = nullptr;
  EXPECT_EQ(planRequest(p.map, p.lattice, req, opts).status, RequestStatus::kSuccess);
}

TEST(RouteOnCost, WithoutAFieldTheRouteIsTheOneByLength) {
  // the length pricing is findRoute's: the brute force by length gives its length, and a route
  // on the length objective through a current is the same path
  const BoxWater map{Vec3(350, 250, -100), Vec3(450, 650, 1000)};
  const Lattice lat = Lattice::fromMap(map, grid(11, 9, 3));
  const Index3 s(0, 4, 1), g(10, 4, 1);
  const GlobalRoute byLength = findRoute(lat, map, s, g);
  ASSERT_TRUE(byLength);
  const RankineVortex vortex{Vec3(500, 450, 0), 150, 0.8};
  const GlobalRoute onLength = findRouteOnCost(
      lat, map, s, g, TravelCost<RankineVortex>(vortex, vehicle(1.0, Objective::kLength)));
  EXPECT_EQ(onLength.positions, byLength.positions);
  EXPECT_EQ(byLength.length_m, byLength.cost);
  double brute = kInf;  // Dijkstra by length: a still-water vehicle at 1 m/s takes metres seconds
  const UniformCurrent still{Vec3::Zero()};
  brute = bruteForce(lat, map, s, g, TravelCost<UniformCurrent>(still, vehicle(1.0)));
  EXPECT_NEAR(byLength.length_m, brute, 1e-9 * brute);
  // and a request without a field reports no currents and plans by length along the route
  PlanRequest req{Endpoint::node(shelf().over(10, 14, 1)), Endpoint::node(shelf().over(10, 14, 8)),
                  1, nullptr};
  RequestOptions opts;
  opts.planner.algorithm = Algorithm::kOptimal;
  const PlanOutcome o = planRequest(shelf().map, shelf().lattice, req, opts);
  ASSERT_EQ(o.status, RequestStatus::kSuccess) << o.message;
  EXPECT_FALSE(o.currents);
  ASSERT_TRUE(o.route);
  EXPECT_FALSE(o.route->shortest);
  EXPECT_EQ(o.route->route.positions,
            findRoute(shelf().lattice, shelf().map, o.start, o.goal).positions);
}

}  // namespace
}  // namespace iaco3d
