// The route's legs on a current's objective (issue 21 item 3 along the global route, issue 9): on
// the real coast, round Cape Flattery (no plane lattice joins the ends), through a current that
// makes the shortest legs slow, each leg lattice's exact optimum is the time optimum on that
// leg's graph (planOptimalTravel on it alone, and a brute-force Dijkstra that prices its edges in
// the world frame), the chained optimum's travel time is the sum of the legs' and no more than
// the legs' length optima's through the same field, the legs' colonies plan on the time, and the
// outcome is the same for 1 and 2 threads.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <memory>
#include <queue>
#include <vector>

#include "fixtures.hpp"
#include "iaco3d/iaco3d.hpp"
#include "iaco3d/planners/leg_cost.hpp"
#include "iaco3d/planners/route_planner.hpp"

namespace iaco3d {
namespace {

/// The real coast (20 m clearance, 31 levels), from inside the strait round Cape Flattery to the
/// Pacific off the Olympic coast: no plane lattice joins the ends.
struct Coast : test::BundledProblem {
  Coast() : BundledProblem("e_juan_de_fuca_coast_179x106.asc", 31, {20.0, 0.0}) {}
  Index3 start = snapToLattice(lattice, map, Vec3(424200, 5346300, -100), "start");
  Index3 goal = snapToLattice(lattice, map, Vec3(363200, 5333300, -50), "goal");
};

const Coast& coast() {
  static const Coast c;
  return c;
}

/// An ebb current out of the strait against the vehicle, eastward in bands 6 km apart (0.9 m/s
/// against 1.5 m/s in each band's middle, 0.1 m/s between), on a 1 km grid over the lattice;
/// `tidal`: it turns with the M2 tide (period 44,712 s), sampled hourly over two periods.
std::shared_ptr<const GridCurrents> ebb(bool tidal = false) {
  const LatticeGeometry& g = coast().lattice.geometry();
  const Vec3 hi = g.origin + ((g.shape - 1).cast<double>() * g.spacing.array()).matrix();
  const auto field = [](const Vec3& p, double t) -> Vec3 {
    const double band = 0.5 + 0.5 * std::sin(2 * kPi * p.y() / 6000);
    const double tide = std::cos(2 * kPi * t / 44712);
    return Vec3((0.1 + 0.8 * band) * tide, 0, 0);
  };
  GridAxis time{{0.0}};
  if (tidal) time = regularAxis(0, 44712 * 2 + 3600, 3600);
  return std::make_shared<const GridCurrents>(sampleCurrents(
      field, regularAxis(g.origin.x() - 2000, hi.x() + 2000, 1000),
      regularAxis(g.origin.y() - 2000, hi.y() + 2000, 1000), time, CurrentsOutside::kError));
}

VehicleOptions vehicle(double depart_s = 0, Objective objective = Objective::kAuto) {
  VehicleOptions v;
  v.speed_mps = 1.5;
  v.depart_s = depart_s;
  v.objective = objective;
  return v;
}

/// The least time (energy) from the leg graph's start to its goal by Dijkstra (a heap, no plane
/// order), every edge priced in the WORLD frame (its ends taken back through the leg's frame, the
/// world field's own TravelCost: no FramedCurrents), leaving at depart_s (time labels: arrival
/// times; energy labels: joules spent, a steady field).
double bruteForceLeg(const SearchGraph& g, const LegFrame& frame,
                     const TravelCost<GridCurrents>& world, double depart_s) {
  std::vector<double> label(std::size_t(g.nodeCount()), kInf);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  const bool energy = world.objective() == Objective::kEnergy;
  const double start = energy ? 0 : depart_s;
  label[std::size_t(g.startId())] = start;
  open.push({start, g.startId()});
  const auto& moves = g.moves();
  while (!open.empty()) {
    const auto [t, a] = open.top();
    open.pop();
    if (t > label[std::size_t(a)]) continue;
    if (a == g.goalId()) return t - start;
    for (const MoveIndex* e = g.successorsBegin(a); e != g.successorsEnd(a); ++e) {
      const int b = g.target(a, moves[*e]);
      const SegmentCost c = world.segment(frame.toWorld(g.position(a)),
                                          frame.toWorld(g.position(b)), energy ? depart_s : t);
      const double next = t + world.value(c);
      if (!c.feasible() || !(next < label[std::size_t(b)])) continue;
      label[std::size_t(b)] = next;
      open.push({next, b});
    }
  }
  return kInf;
}

/// The legs' length optima (each leg lattice's shortest path, the straight legs' segments)
/// chained in the world, as the legs were planned before issue 21 reached them.
std::vector<Vec3> lengthLegs(const RoutePlan<BathymetryMap>& plan) {
  std::vector<Vec3> out;
  const std::vector<RouteLeg> legs = plan.legs();
  for (std::size_t l = 0; l < legs.size(); ++l) {
    std::vector<Vec3> pts{legs[l].from, legs[l].to};
    if (const SearchGraph* g = plan.legGraph(l)) {
      const PlanResult r = planOptimal(*g);
      EXPECT_TRUE(r) << "leg " << l;
      pts.clear();
      for (const Vec3& p : r.positions) pts.push_back(plan.legFrame(l)->toWorld(p));
    }
    for (std::size_t n = out.empty() ? 0 : 1; n < pts.size(); ++n) out.push_back(pts[n]);
  }
  return out;
}

/// Each plane leg's optimum on the objective against planOptimalTravel on its graph alone and
/// the world-priced brute force; the chain's time the legs' sum; no slower than the length legs.
void expectLegsExact(const std::shared_ptr<const GridCurrents>& field, const char* what,
                     Objective objective = Objective::kTime) {
  const Coast& c = coast();
  const bool energy = objective == Objective::kEnergy;
  const TravelCost<GridCurrents> world(*field, vehicle(0, objective));
  PlannerOptions opts;
  opts.algorithm = Algorithm::kOptimal;
  const RoutePlan<BathymetryMap> plan(c.map, c.lattice, c.start, c.goal, opts, {}, &world);
  ASSERT_TRUE(plan.reachable()) << plan.message();
  ASSERT_TRUE(plan.onCost());
  const std::vector<RouteLeg> legs = plan.legs();
  ASSERT_GE(legs.size(), 2u) << what;
  int lattices = 0;
  double sum = 0;
  for (std::size_t l = 0; l < legs.size(); ++l) {
    const RouteLeg& leg = legs[l];
    ASSERT_TRUE(std::isfinite(leg.optimum_value)) << what << " leg " << l;
    sum += leg.optimum_value;
    const SearchGraph* g = plan.legGraph(l);
    if (!g) continue;
    ++lattices;
    const FramedCurrents<GridCurrents> framed(*field, *plan.legFrame(l));
    const TravelCost<FramedCurrents<GridCurrents>> local(framed, vehicle(leg.depart_s, objective));
    const LabelPlanResult alone = planOptimalTravel(*g, local);  // prices its own edges
    ASSERT_TRUE(alone.plan) << alone.plan.message;
    const double aloneT = alone.label - (energy ? 0 : leg.depart_s);
    EXPECT_NEAR(leg.optimum_value, aloneT, 1e-9 * aloneT) << what << " leg " << l;
    const double brute = bruteForceLeg(*g, *plan.legFrame(l), world, leg.depart_s);
    EXPECT_NEAR(leg.optimum_value, brute, 1e-6 * brute) << what << " leg " << l;
    // the leg's length optimum is no faster through the same field
    const PlanResult shortest = planOptimal(*g);
    std::vector<Vec3> sw;
    for (const Vec3& p : shortest.positions) sw.push_back(plan.legFrame(l)->toWorld(p));
    const PathTravel along = travelAlong(world, sw, leg.depart_s);
    const double lengthT = energy ? along.energy_j : along.time_s;
    EXPECT_LE(leg.optimum_value, lengthT * (1 + 1e-9)) << what << " leg " << l;
    std::printf(
        "%s leg %zu (%d x %d x %d): optimum %.1f (brute force %.1f), length optimum "
        "%.1f (s or J), departs %.1f s\n",
        what, l, leg.shape[0], leg.shape[1], leg.shape[2], leg.optimum_value, brute, lengthT,
        leg.depart_s);
  }
  EXPECT_GE(lattices, 1) << what;
  EXPECT_NEAR(plan.optimumValue(), sum, 1e-9 * sum);
  // the chained optimum: its travel time is the legs' sum (each leg leaves when the last arrives)
  const RouteResult dp = plan.run(opts);
  ASSERT_EQ(dp.status, Status::kSuccess) << dp.message;
  const double chained = motionAlong(world, dp.positions).value;
  EXPECT_NEAR(chained, plan.optimumValue(), 1e-6 * chained) << what;
  const double byLength = motionAlong(world, lengthLegs(plan)).value;
  EXPECT_LE(chained, byLength * (1 + 1e-9)) << what;
  std::printf(
      "%s: %zu legs, chained optimum %.1f, the legs' length optima %.1f (s or J: %.2f %%)\n", what,
      legs.size(), chained, byLength, 100 * (byLength - chained) / byLength);
}

TEST(RouteLegsOnCost, EachLegsOptimumIsItsGraphsTimeOptimumInASteadyCurrent) {
  expectLegsExact(ebb(), "steady ebb");
}

TEST(RouteLegsOnCost, EachLegsOptimumIsItsGraphsEnergyOptimum) {
  expectLegsExact(ebb(), "steady ebb, energy", Objective::kEnergy);
}

TEST(RouteLegsOnCost, LegsLeaveWhenTheLastArrivesInATidalCurrent) {
  expectLegsExact(ebb(true), "tidal ebb");
}

/// The request along the route through the ebb with `algorithm`, `threads`.
PlanOutcome request(Algorithm algorithm, int threads, int runs = 1, bool field = true) {
  const Coast& c = coast();
  PlanRequest req{Endpoint::node(c.start), Endpoint::node(c.goal), runs, field ? ebb() : nullptr};
  RequestOptions opts;
  opts.planner.algorithm = algorithm;
  opts.planner.colony.seed = 3;
  opts.planner.search.threads = threads;
  opts.vehicle = vehicle();
  return planRequest(c.map, c.lattice, req, opts);
}

TEST(RouteLegsOnCost, TheRequestsOptimumIsTheChainedLegsOnTheTime) {
  const PlanOutcome o = request(Algorithm::kOptimal, 2);
  ASSERT_EQ(o.status, RequestStatus::kSuccess) << o.message;
  ASSERT_TRUE(o.route && o.currents && o.best());
  const CurrentsOutcome& c = *o.currents;
  EXPECT_EQ(c.planned_on, "route");
  ASSERT_TRUE(c.optimum.feasible) << c.optimum.message;
  EXPECT_NEAR(c.optimum.travel_time_s, o.route->optimum_value, 1e-6 * c.optimum.travel_time_s);
  // the legs' optimum is no slower than the shortest route through the same current
  EXPECT_LE(c.optimum.travel_time_s, c.shortest.travel_time_s);
  // delivered: the better of the refined legs' optimum and the refined route on the objective
  const double delivered = o.best()->motion->travel_time_s;
  EXPECT_LE(delivered, c.optimum.travel_time_s * (1 + 1e-9));
  ASSERT_TRUE(c.route.feasible) << c.route_message;
  EXPECT_LE(delivered, c.route.travel_time_s * (1 + 1e-9));
  EXPECT_TRUE(test::validDelivered(coast().map, *o.deliveredPath(*o.best())));
  std::printf(
      "request: legs' optimum %.1f s, route %.1f s raw, %.1f s refined, delivered %.1f s, "
      "shortest %.1f s\n",
      c.optimum.travel_time_s, c.route_raw_value, c.route.travel_time_s, delivered,
      c.shortest.travel_time_s);
}

TEST(RouteLegsOnCost, TheLegsColoniesPlanOnTheTime) {
  const Coast& c = coast();
  const auto field = ebb();
  const TravelCost<GridCurrents> world(*field, vehicle());
  PlannerOptions opts;  // iaco
  const RoutePlan<BathymetryMap> plan(c.map, c.lattice, c.start, c.goal, opts, {}, &world);
  ASSERT_TRUE(plan.reachable()) << plan.message();
  const std::vector<RouteLeg> legs = plan.legs();
  const double optimum = plan.optimumValue();
  double onTime = 0, onLength = 0;
  const int seeds = 4;
  for (int seed = 1; seed <= seeds; ++seed) {
    PlannerOptions one = opts;
    one.colony.seed = std::uint64_t(seed);
    const RouteResult r = plan.run(one);
    ASSERT_EQ(r.status, Status::kSuccess) << r.message;
    const double T = motionAlong(world, r.positions).travel_time_s;
    // no colony beats the legs' exact optimum (each leg's path is a path of its leg graph)
    EXPECT_GE(T, optimum * (1 - 1e-9)) << "seed " << seed;
    onTime += T / seeds;
    // the same colonies (seeds, graphs, D) scored by their length, as the legs were before
    std::vector<Vec3> chain;
    for (std::size_t l = 0; l < legs.size(); ++l) {
      std::vector<Vec3> pts{legs[l].from, legs[l].to};
      if (const SearchGraph* g = plan.legGraph(l)) {
        const PlanResult b = detail::planLeg(*g, one, {}, one.colony.seed + l, {});
        pts.clear();
        for (const Vec3& p : b.positions) pts.push_back(plan.legFrame(l)->toWorld(p));
      }
      for (std::size_t n = chain.empty() ? 0 : 1; n < pts.size(); ++n) chain.push_back(pts[n]);
    }
    onLength += motionAlong(world, chain).travel_time_s / seeds;
  }
  std::printf(
      "colonies: scored by the time %.1f s, by the length %.1f s (means over %d seeds); "
      "legs' optimum %.1f s\n",
      onTime, onLength, seeds, optimum);
  EXPECT_LT(onTime, onLength);
}

TEST(RouteLegsOnCost, TheSameOutcomeOnOneAndTwoThreads) {
  for (Algorithm a : {Algorithm::kOptimal, Algorithm::kIaco}) {
    const PlanOutcome one = request(a, 1, 2), two = request(a, 2, 2);
    ASSERT_EQ(one.status, RequestStatus::kSuccess) << one.message;
    ASSERT_EQ(two.status, one.status);
    EXPECT_EQ(two.optimum.positions, one.optimum.positions);
    ASSERT_EQ(two.runs.size(), one.runs.size());
    for (std::size_t r = 0; r < one.runs.size(); ++r) {
      EXPECT_EQ(two.runs[r].raw.positions, one.runs[r].raw.positions) << r;
      EXPECT_EQ(*two.deliveredPath(two.runs[r]), *one.deliveredPath(one.runs[r])) << r;
    }
    EXPECT_EQ(two.route->optimum_value, one.route->optimum_value);
  }
}

// A stop in any step of the plan on the objective (the route's search, the legs' layout, the
// legs' pricing and optima): the plan says it was cancelled, and a route found before still
// chains its legs into a valid path (a leg not planned on the objective yet: its length optimum).
TEST(RouteLegsOnCost, AStopInAnyStepLeavesAValidChainOrNoPath) {
  const Coast& c = coast();
  const auto field = ebb();
  const TravelCost<GridCurrents> world(*field, vehicle());
  PlannerOptions opts;
  opts.algorithm = Algorithm::kOptimal;
  std::atomic<long> calls{0};
  const RoutePlan<BathymetryMap> whole(c.map, c.lattice, c.start, c.goal, opts,
                                       Termination([&] { return ++calls < 0; }, kInf), &world);
  ASSERT_EQ(whole.status(), Status::kSuccess);
  const long total = calls.load();
  ASSERT_GT(total, 16);
  int cancelledLegs = 0;
  std::vector<long> stops;  // through the whole plan, and densely in its last steps (the legs')
  for (long k = 1; k <= 8; ++k) stops.push_back(total * k / 9);
  for (long m : {400, 200, 100, 50, 20, 10, 5, 2, 1})
    if (m < total) stops.push_back(total - m);
  for (long after : stops) {
    std::atomic<long> n{0};
    const RoutePlan<BathymetryMap> plan(c.map, c.lattice, c.start, c.goal, opts,
                                        Termination([&] { return ++n > after; }, kInf), &world);
    ASSERT_EQ(plan.status(), Status::kCancelled) << "after " << after << " of " << total;
    if (!plan.reachable()) continue;
    EXPECT_NE(plan.message().find("cancelled while"), std::string::npos) << plan.message();
    const RouteResult r = plan.run(opts);
    ASSERT_FALSE(r.positions.empty());
    EXPECT_EQ(r.positions.front(), c.lattice.position(c.start));
    EXPECT_EQ(r.positions.back(), c.lattice.position(c.goal));
    for (std::size_t i = 1; i < r.positions.size(); ++i)
      ASSERT_TRUE(c.map.isSegmentFree(r.positions[i - 1], r.positions[i])) << i;
    EXPECT_FALSE(std::isnan(plan.optimumValue()));
    if (plan.message().find("on the objective") != std::string::npos) ++cancelledLegs;
  }
  EXPECT_GT(cancelledLegs, 0) << "some stop fell in the legs' planning on the objective";
}

TEST(RouteLegsOnCost, WithoutAFieldTheLegsPlanByLength) {
  const PlanOutcome o = request(Algorithm::kOptimal, 2, 1, false);
  ASSERT_EQ(o.status, RequestStatus::kSuccess) << o.message;
  ASSERT_TRUE(o.route);
  EXPECT_FALSE(o.currents);
  EXPECT_FALSE(std::isfinite(o.route->optimum_value));
  EXPECT_NEAR(o.optimum.length_m, o.route->optimum_length_m, 1e-6 * o.optimum.length_m);
  const RouteResult r =
      planAlongRoute(coast().map, coast().lattice, coast().start, coast().goal, [] {
        PlannerOptions p;
        p.algorithm = Algorithm::kOptimal;
        return p;
      }());
  EXPECT_EQ(o.optimum.positions, r.positions);
}

}  // namespace
}  // namespace iaco3d
