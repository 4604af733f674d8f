// The request through a current (issue 21 items 3–4): with PlanRequest::currents the exact
// optimum is the objective's, the refinement minimises the objective (the delivered path's travel
// time is never above its lattice path's), the outcome carries each delivered path's motion (ETA,
// crab angle, water and ground speed per point), no holdable path is no_path naming the current;
// without a field every result is as before.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <vector>

#include "fixtures.hpp"
#include "iaco3d/iaco3d.hpp"
#include "iaco3d/planners/cost_model.hpp"
#include "iaco3d/refine/cost_refine.hpp"

namespace iaco3d {
namespace {

const test::BundledProblem& shelf() {
  static const test::BundledProblem p("a_flat_shelf_21x21.asc");
  return p;
}

PlanRequest crossing(int runs = 1) {
  return PlanRequest{Endpoint::node(Index3(0, 10, 5)), Endpoint::node(Index3(20, 4, 6)), runs,
                     nullptr};
}

/// A steady field on a 1 km grid over the shelf (x 280 .. 306 km, y 5404 .. 5430 km), the
/// velocity f(x, y) at each sample; `times` > 1 samples it at t = 0, 3600, ... with f(x, y, t).
template <class F>
std::shared_ptr<const GridCurrents> shelfField(F&& f, int times = 1,
                                               CurrentsOutside outside = CurrentsOutside::kError,
                                               double x0 = 280000, double x1 = 306000) {
  return std::make_shared<const GridCurrents>(sampleCurrents(
      [&](const Vec3& p, double t) { return f(p.x(), p.y(), t); }, regularAxis(x0, x1, 1000),
      regularAxis(5404000, 5430000, 1000), regularAxis(0, 3600.0 * (times - 1), 3600), outside));
}

/// The eastward jet of test/data/currents/shelf_jet.nc: u = 0.8 exp(-((y - 5418 km)/4 km)^2).
std::shared_ptr<const GridCurrents> jet() {
  return shelfField([](double, double y, double) {
    const double q = (y - 5418000.0) / 4000.0;
    return Vec3(0.8 * std::exp(-q * q), 0, 0);
  });
}

/// The travel time of a path through `field` with the request's vehicle.
PathMotion through(const std::shared_ptr<const GridCurrents>& field, const VehicleOptions& v,
                   const std::vector<Vec3>& path) {
  return motionAlong(TravelCost<GridCurrents>(*field, v), path);
}

std::vector<Vec3> latticePath(const PlanOutcome& o, const RunOutcome& r) {
  return joinEnds(r.raw.positions, o.start_join, o.goal_join);
}

TEST(RequestCurrents, TheDeliveredPathIsPlannedOnTimeNeverSlowerThanItsLatticePath) {
  const auto& p = shelf();
  RequestOptions o;
  o.planner.algorithm = Algorithm::kOptimal;
  const PlanOutcome plain = planRequest(p.map, p.lattice, crossing(), o);
  PlanRequest req = crossing();
  req.currents = jet();
  const PlanOutcome out = planRequest(p.map, p.lattice, req, o);
  ASSERT_EQ(out.status, RequestStatus::kSuccess) << out.message;
  ASSERT_TRUE(out.currents);
  const CurrentsOutcome& c = *out.currents;
  EXPECT_EQ(c.objective, Objective::kTime);
  ASSERT_TRUE(c.optimum.feasible && c.shortest.feasible);
  EXPECT_LT(c.optimum.travel_time_s, 0.95 * c.shortest.travel_time_s);  // the jet: ~7 % saved
  // the request's exact optimum is the time optimum, the optimum's lattice path
  EXPECT_DOUBLE_EQ(through(req.currents, o.vehicle, out.optimum.positions).travel_time_s,
                   c.optimum.travel_time_s);
  ASSERT_EQ(out.runs.size(), 1u);
  const RunOutcome& run = out.runs[0];
  ASSERT_TRUE(run.refined) << run.refined.message;
  ASSERT_TRUE(run.motion && run.motion->feasible) << (run.motion ? run.motion->message : "");
  const PathMotion& m = *run.motion;
  // never slower than its lattice path (here the time optimum), and faster than the
  // length-refined path of the same request without the field (11732 s against 11395 s before)
  const double lattice = through(req.currents, o.vehicle, latticePath(out, run)).travel_time_s;
  EXPECT_LE(m.travel_time_s, lattice);
  ASSERT_TRUE(plain.runs[0].refined);
  const double byLength =
      through(req.currents, o.vehicle, plain.runs[0].refined.positions).travel_time_s;
  EXPECT_LT(m.travel_time_s, byLength);
  std::printf(
      "shelf jet: delivered %.1f s, its lattice path %.1f s, shortest lattice path %.1f s, "
      "length-refined path %.1f s\n",
      m.travel_time_s, lattice, c.shortest.travel_time_s, byLength);
  // the motion per point
  const std::size_t n = run.refined.positions.size();
  ASSERT_EQ(m.eta_s.size(), n);
  ASSERT_EQ(m.crab_deg.size(), n);
  ASSERT_EQ(m.water_speed_mps.size(), n);
  ASSERT_EQ(m.ground_speed_mps.size(), n);
  EXPECT_EQ(m.eta_s.front(), 0);
  EXPECT_DOUBLE_EQ(m.eta_s.back(), m.travel_time_s);
  for (std::size_t k = 0; k < n; ++k) {
    if (k > 0) {
      EXPECT_GT(m.eta_s[k], m.eta_s[k - 1]);
    }
    EXPECT_EQ(m.water_speed_mps[k], o.vehicle.speed_mps);
    EXPECT_GT(m.ground_speed_mps[k], 0);
    EXPECT_TRUE(std::isfinite(m.crab_deg[k]));
    EXPECT_LT(std::abs(m.crab_deg[k]), 90);
  }
  EXPECT_EQ(out.best(), &out.runs[0]);
}

TEST(RequestCurrents, TheMotionMatchesTheVehicleModelPointByPoint) {
  // a uniform current across an eastward track: ground speed and crab angle in closed form
  const auto& p = shelf();
  const double V = 1.5, w = 0.6;
  PlanRequest req{Endpoint::node(Index3(0, 10, 5)), Endpoint::node(Index3(20, 10, 5)), 1, nullptr};
  req.currents = shelfField([&](double, double, double) { return Vec3(0, w, 0); });
  RequestOptions o;
  o.planner.algorithm = Algorithm::kOptimal;
  o.vehicle.speed_mps = V;
  const PlanOutcome out = planRequest(p.map, p.lattice, req, o);
  ASSERT_EQ(out.status, RequestStatus::kSuccess) << out.message;
  const PathMotion& m = *out.runs[0].motion;
  ASSERT_EQ(out.runs[0].refined.positions.size(), 2u) << "a straight line east";
  const double s = std::sqrt(V * V - w * w);  // the cross current cancelled
  EXPECT_NEAR(m.ground_speed_mps[0], s, 1e-6);
  EXPECT_NEAR(m.crab_deg[0], -std::asin(w / V) * 180 / kPi, 1e-6);  // heading to starboard
  EXPECT_NEAR(m.travel_time_s, 20000 / s, 1e-6 * 20000 / s);
}

TEST(RequestCurrents, ColoniesDeliverPathsNeverSlowerThanTheirLatticePaths) {
  const auto& p = shelf();
  PlanRequest req = crossing(4);
  req.currents = jet();
  RequestOptions o;
  o.planner.colony.iterations = 20;
  const PlanOutcome out = planRequest(p.map, p.lattice, req, o);
  ASSERT_EQ(out.status, RequestStatus::kSuccess) << out.message;
  double fastest = kInf;
  for (const RunOutcome& run : out.runs) {
    ASSERT_TRUE(run.motion && run.motion->feasible);
    const PathMotion lattice = through(req.currents, o.vehicle, latticePath(out, run));
    EXPECT_LE(run.motion->travel_time_s, lattice.travel_time_s);
    EXPECT_EQ(run.motion->eta_s.size(), run.refined.positions.size());
    fastest = std::min(fastest, run.motion->travel_time_s);
  }
  ASSERT_NE(out.best(), nullptr);
  EXPECT_EQ(out.best()->motion->travel_time_s, fastest) << "the best run is the fastest";
}

TEST(RequestCurrents, NoHoldablePathIsNoPathNamingTheCurrent) {
  const auto& p = shelf();
  for (Algorithm a : {Algorithm::kOptimal, Algorithm::kIaco}) {
    PlanRequest req = crossing(2);
    req.currents = shelfField([](double, double, double) { return Vec3(-2.0, 0, 0); });
    RequestOptions o;
    o.planner.algorithm = a;
    o.planner.colony.iterations = 5;
    const PlanOutcome out = planRequest(p.map, p.lattice, req, o);
    EXPECT_EQ(out.status, RequestStatus::kNoPath) << toString(out.status) << ": " << out.message;
    EXPECT_NE(out.message.find("current"), std::string::npos) << out.message;
    EXPECT_FALSE(out);
  }
}

TEST(RequestCurrents, TheEnergyObjectiveLowersTheEnergy) {
  const auto& p = shelf();
  PlanRequest req = crossing();
  req.currents = jet();
  RequestOptions o;
  o.planner.algorithm = Algorithm::kOptimal;
  o.vehicle.objective = Objective::kEnergy;
  o.vehicle.time_tolerance = 1e-5;  // energy prices each edge at ~20 speeds: fewer RK4 steps
  const PlanOutcome out = planRequest(p.map, p.lattice, req, o);
  ASSERT_EQ(out.status, RequestStatus::kSuccess) << out.message;
  const PathMotion& m = *out.runs[0].motion;
  ASSERT_TRUE(m.feasible);
  EXPECT_EQ(m.objective, Objective::kEnergy);
  EXPECT_EQ(m.value, m.energy_j);
  EXPECT_LE(m.energy_j, through(req.currents, o.vehicle, latticePath(out, out.runs[0])).energy_j);
  EXPECT_LE(out.currents->optimum.energy_j, out.currents->shortest.energy_j);
  for (double v : m.water_speed_mps) {
    EXPECT_GE(v, o.vehicle.speed_min_mps);
    EXPECT_LE(v, o.vehicle.speed_mps);
  }
}

TEST(RequestCurrents, ATimeVaryingFieldIsPlannedAtTheTimeTheVehicleIsThere) {
  const auto& p = shelf();
  // a tide along x: flood east 0.9 m/s for the first hours, then ebb
  const auto tide = shelfField(
      [](double, double, double t) { return Vec3(0.9 * std::cos(2 * kPi * t / 44712), 0, 0); }, 14);
  PlanRequest req = crossing();
  req.currents = tide;
  RequestOptions o;
  o.planner.algorithm = Algorithm::kOptimal;
  const PlanOutcome out = planRequest(p.map, p.lattice, req, o);
  ASSERT_EQ(out.status, RequestStatus::kSuccess) << out.message;
  const PathMotion& m = *out.runs[0].motion;
  ASSERT_TRUE(m.feasible);
  EXPECT_LE(m.travel_time_s, through(tide, o.vehicle, latticePath(out, out.runs[0])).travel_time_s);
  // leaving at the ebb takes longer
  o.vehicle.depart_s = 22356;
  const PlanOutcome ebb = planRequest(p.map, p.lattice, req, o);
  ASSERT_TRUE(ebb.runs[0].motion && ebb.runs[0].motion->feasible);
  EXPECT_GT(ebb.runs[0].motion->travel_time_s, m.travel_time_s);
  // the energy objective plans on (time, energy) labels: below the time optimum's energy, every
  // segment flown at its times (the delivered motion is the path flown from the departure)
  o.vehicle.depart_s = 0;
  o.vehicle.objective = Objective::kEnergy;
  o.vehicle.time_tolerance = 1e-5;
  o.vehicle.energy_labels = 4;  // a test's time: the fronts' cap bites
  const PlanOutcome e = planRequest(p.map, p.lattice, req, o);
  ASSERT_EQ(e.status, RequestStatus::kSuccess) << e.message;
  const PathMotion& em = *e.runs[0].motion;
  ASSERT_TRUE(em.feasible);
  EXPECT_EQ(em.objective, Objective::kEnergy);
  ASSERT_TRUE(e.deliveredPath(e.runs[0]));
  EXPECT_EQ(em.energy_j, through(tide, o.vehicle, *e.deliveredPath(e.runs[0])).energy_j);
  EXPECT_LE(em.energy_j, through(tide, o.vehicle, latticePath(e, e.runs[0])).energy_j);
  EXPECT_LT(em.energy_j, m.energy_j);  // m: the time objective's delivered path at cruise speed
  EXPECT_LE(e.currents->optimum.energy_j, e.currents->shortest.energy_j);
  // the 26-connected route is found on arrival times there and judged on its energy flown
  ASSERT_TRUE(e.currents->route.feasible) << e.currents->route_message;
  EXPECT_LE(em.energy_j, e.currents->route.energy_j);
  EXPECT_TRUE(std::isfinite(e.currents->route_raw_value));
  // the colonies on energy there: their fitness the energy flown at its times
  o.planner.algorithm = Algorithm::kIaco;
  o.planner.colony.iterations = 3;
  const PlanOutcome ants = planRequest(p.map, p.lattice, req, o);
  ASSERT_EQ(ants.status, RequestStatus::kSuccess) << ants.message;
  ASSERT_TRUE(ants.deliveredPath(ants.runs[0]) && ants.runs[0].motion);
  EXPECT_EQ(ants.runs[0].motion->energy_j,
            through(tide, o.vehicle, *ants.deliveredPath(ants.runs[0])).energy_j);
}

TEST(RequestCurrents, TheDepartureSweepPlansTheWholeRequestAtTheBestDeparture) {
  const auto& p = shelf();
  const auto tide = shelfField(
      [](double, double, double t) { return Vec3(0.9 * std::cos(2 * kPi * t / 44712), 0, 0); }, 14);
  PlanRequest req = crossing(2);
  req.currents = tide;
  RequestOptions o;
  o.planner.colony.iterations = 10;
  o.vehicle.depart_s = 3000;
  o.vehicle.depart_window_s = 30000;
  o.vehicle.depart_count = 7;
  const PlanOutcome out = planRequest(p.map, p.lattice, req, o);
  ASSERT_EQ(out.status, RequestStatus::kSuccess) << out.message;
  ASSERT_TRUE(out.currents && out.currents->sweep);
  const DepartureSweep& s = *out.currents->sweep;
  ASSERT_EQ(s.depart_s.size(), 7u);
  EXPECT_EQ(s.depart_s.front(), 3000);
  EXPECT_EQ(s.depart_s.back(), 33000);
  // the best departure's travel time is the least of the sweep, and the sweep's spread is wide:
  // the flood runs east (along the crossing) until t = 11178 s, the ebb against it after
  const double worst = *std::max_element(s.travel_time_s.begin(), s.travel_time_s.end());
  EXPECT_EQ(s.best_travel_time_s,
            *std::min_element(s.travel_time_s.begin(), s.travel_time_s.end()));
  EXPECT_EQ(s.travel_time_s[std::size_t(s.best_index)], s.best_travel_time_s);
  EXPECT_GT(worst, 1.1 * s.best_travel_time_s);
  // each departure's value is that departure's exact optimum
  for (std::size_t n = 0; n < s.depart_s.size(); ++n) {
    RequestOptions one = o;
    one.vehicle.depart_s = s.depart_s[n];
    one.vehicle.depart_window_s = 0;
    one.planner.algorithm = Algorithm::kOptimal;
    const PlanOutcome single = planRequest(p.map, p.lattice, req, one);
    ASSERT_TRUE(single.currents);
    EXPECT_EQ(single.currents->optimum.travel_time_s, s.travel_time_s[n]) << n;
  }
  // the whole request (optimum, colonies, refinement, the route on the objective, the motion)
  // ran at the best departure: bit for bit the request asked for that departure without a sweep
  EXPECT_EQ(out.currents->depart_s, s.best_depart_s);
  EXPECT_EQ(out.optimum.positions, s.best.plan.positions);
  RequestOptions best = o;
  best.vehicle.depart_s = s.best_depart_s;
  best.vehicle.depart_window_s = 0;
  const PlanOutcome direct = planRequest(p.map, p.lattice, req, best);
  ASSERT_EQ(direct.runs.size(), out.runs.size());
  EXPECT_EQ(direct.optimum.positions, out.optimum.positions);
  EXPECT_EQ(direct.currents->planned_on, out.currents->planned_on);
  for (std::size_t r = 0; r < out.runs.size(); ++r) {
    EXPECT_EQ(direct.runs[r].refined.positions, out.runs[r].refined.positions) << r;
    ASSERT_TRUE(out.runs[r].motion && direct.runs[r].motion);
    EXPECT_EQ(direct.runs[r].motion->travel_time_s, out.runs[r].motion->travel_time_s) << r;
  }
  EXPECT_FALSE(direct.currents->sweep);  // no window: no sweep, as before
  std::printf("shelf tide: departures 3000 .. 33000 s, best %.0f s takes %.1f s (worst %.1f s)\n",
              s.best_depart_s, s.best_travel_time_s, worst);
}

TEST(RequestCurrents, TheDepartureSweepsNamedErrorsAndASteadyFieldPlannedOnce) {
  const auto& p = shelf();
  const auto tideOf = [](CurrentsOutside outside) {
    return shelfField(
        [](double, double, double t) { return Vec3(0.9 * std::cos(2 * kPi * t / 44712), 0, 0); },
        14, outside);
  };
  PlanRequest req = crossing();
  req.currents = tideOf(CurrentsOutside::kError);
  RequestOptions o;
  o.planner.algorithm = Algorithm::kOptimal;
  o.vehicle.depart_s = 20000;
  o.vehicle.depart_window_s = 30000;  // ends at 50000 s, the field's time axis at 46800 s
  try {
    planRequest(p.map, p.lattice, req, o);
    ADD_FAILURE() << "a window beyond the time axis was planned";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("vehicle.depart_window_s = 30000"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("allowed depart_window_s <= 26800"), std::string::npos)
        << e.what();
  }
  // still water outside the field's time: planned (the late departures in still water)
  req.currents = tideOf(CurrentsOutside::kZero);
  o.vehicle.depart_count = 4;
  const PlanOutcome zero = planRequest(p.map, p.lattice, req, o);
  EXPECT_EQ(zero.status, RequestStatus::kSuccess) << zero.message;
  ASSERT_TRUE(zero.currents && zero.currents->sweep);
  EXPECT_EQ(zero.currents->sweep->depart_s.size(), 4u);
  // the departure count's bounds
  req.currents = tideOf(CurrentsOutside::kError);
  o.vehicle.depart_window_s = 3600;
  for (int count : {1, 10001}) {
    o.vehicle.depart_count = count;
    try {
      planRequest(p.map, p.lattice, req, o);
      ADD_FAILURE() << "depart_count " << count;
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find("depart_count"), std::string::npos) << e.what();
    }
  }
  // along the global route (one vertical column: no plane lattice joins the ends) the departures
  // are not swept: planned once at depart_s, the sweep says so
  o.vehicle.depart_count = 5;
  PlanRequest column{Endpoint::node(Index3(10, 10, 5)), Endpoint::node(Index3(10, 10, 9)), 1,
                     tideOf(CurrentsOutside::kError)};
  const PlanOutcome up = planRequest(p.map, p.lattice, column, o);
  ASSERT_EQ(up.status, RequestStatus::kSuccess) << up.message;
  ASSERT_TRUE(up.route && up.currents && up.currents->sweep);
  EXPECT_EQ(up.currents->sweep->depart_s, std::vector<double>{20000});
  EXPECT_NE(up.currents->sweep->message.find("global route"), std::string::npos)
      << up.currents->sweep->message;
  // a request that ends before the sweep (a bad start) says so
  column.start = Endpoint::node(Index3(10, 10, 30));
  const PlanOutcome bad = planRequest(p.map, p.lattice, column, o);
  EXPECT_EQ(bad.status, RequestStatus::kInvalidStart);
  ASSERT_TRUE(bad.currents && bad.currents->sweep);
  EXPECT_NE(bad.currents->sweep->message.find("not swept"), std::string::npos);
  // a steady field: every departure gives the same optimum; planned once at depart_s, the
  // sweep says so, and the paths are those without a window
  req.currents = jet();
  o.vehicle.depart_count = 5;
  const PlanOutcome steady = planRequest(p.map, p.lattice, req, o);
  ASSERT_EQ(steady.status, RequestStatus::kSuccess) << steady.message;
  ASSERT_TRUE(steady.currents->sweep);
  const DepartureSweep& s = *steady.currents->sweep;
  ASSERT_EQ(s.depart_s.size(), 1u);
  EXPECT_EQ(s.best_depart_s, 20000);
  EXPECT_EQ(s.best_travel_time_s, steady.currents->optimum.travel_time_s);
  EXPECT_NE(s.message.find("steady"), std::string::npos) << s.message;
  RequestOptions none = o;
  none.vehicle.depart_window_s = 0;
  const PlanOutcome plain = planRequest(p.map, p.lattice, req, none);
  EXPECT_EQ(plain.runs[0].refined.positions, steady.runs[0].refined.positions);
  EXPECT_FALSE(plain.currents->sweep);
  // without a field the window is unused, as depart_s is: the outcome is as before
  req.currents = nullptr;
  const PlanOutcome still = planRequest(p.map, p.lattice, req, o);
  EXPECT_FALSE(still.currents);
  EXPECT_EQ(still.runs[0].refined.positions,
            planRequest(p.map, p.lattice, req, none).runs[0].refined.positions);
}

TEST(RequestCurrents, TheTimeLimitStopsTheDepartureSweep) {
  // 10,000 departures of a time-varying crossing, each an exact optimum, under a 0.5 s limit:
  // every departure polls the limit, the request ends timed out in about the limit
  const auto& p = shelf();
  PlanRequest req = crossing();
  req.currents = shelfField(
      [](double, double, double t) { return Vec3(0.9 * std::cos(2 * kPi * t / 44712), 0, 0); }, 14);
  RequestOptions o;
  o.planner.algorithm = Algorithm::kOptimal;
  o.planner.time_limit_s = 0.5;
  o.vehicle.depart_window_s = 40000;
  o.vehicle.depart_count = 10000;
  const auto t0 = std::chrono::steady_clock::now();
  const PlanOutcome out = planRequest(p.map, p.lattice, req, o);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(out.status, RequestStatus::kTimedOut) << out.message;
  EXPECT_LT(took, 3.0);
  ASSERT_TRUE(out.currents && out.currents->sweep);
  EXPECT_TRUE(out.currents->sweep->stopped);
  EXPECT_LT(out.currents->sweep->depart_s.size(), 10000u);
  EXPECT_NE(out.currents->sweep->message.find("stopped after"), std::string::npos);
}

TEST(RequestCurrents, AFieldThatDoesNotCoverTheLatticeIsRefusedUnlessOutsideIsZero) {
  const auto& p = shelf();
  PlanRequest req = crossing();
  auto still = [](double, double, double) { return Vec3(0.3, 0, 0); };
  req.currents = shelfField(still, 1, CurrentsOutside::kError, 290000, 306000);
  RequestOptions o;
  o.planner.algorithm = Algorithm::kOptimal;
  try {
    planRequest(p.map, p.lattice, req, o);
    ADD_FAILURE() << "a lattice beyond the field was planned";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("currents_outside = zero"), std::string::npos) << e.what();
  }
  req.currents = shelfField(still, 1, CurrentsOutside::kZero, 290000, 306000);
  EXPECT_EQ(planRequest(p.map, p.lattice, req, o).status, RequestStatus::kSuccess);
}

TEST(RequestCurrents, WithoutAFieldTheOutcomeIsAsBefore) {
  const auto& p = shelf();
  RequestOptions o;
  o.planner.colony.seed = 3;
  const PlanOutcome a = planRequest(p.map, p.lattice, crossing(3), o);
  o.vehicle.speed_mps = 0.7;  // vehicle options do nothing in still water
  o.vehicle.objective = Objective::kTime;
  const PlanOutcome b = planRequest(p.map, p.lattice, crossing(3), o);
  EXPECT_FALSE(b.currents);
  EXPECT_FALSE(b.holds_track);
  ASSERT_EQ(a.runs.size(), b.runs.size());
  for (std::size_t r = 0; r < a.runs.size(); ++r) {
    EXPECT_FALSE(b.runs[r].motion);
    EXPECT_EQ(a.runs[r].raw.length_m, b.runs[r].raw.length_m);
    EXPECT_EQ(a.runs[r].refined.positions, b.runs[r].refined.positions);
  }
  EXPECT_EQ(a.optimum.length_m, b.optimum.length_m);
}

/// A Rankine vortex over the middle of the shelf: R = 3 km, 1.2 m/s, counter-clockwise.
std::shared_ptr<const GridCurrents> vortex() {
  const RankineVortex v{Vec3(293200, 5416800, 0), 3000, 1.2};
  return shelfField([v](double x, double y, double) { return v.velocity(Vec3(x, y, 0), 0); });
}

TEST(RequestCurrents, SeededColoniesPlanOnTheTimeNearTheExactOptimum) {
  // straight across the vortex's centre, west to east: the fast path rides its southern side
  const auto& p = shelf();
  PlanRequest req{Endpoint::node(Index3(0, 10, 5)), Endpoint::node(Index3(20, 10, 5)), 8, nullptr};
  req.currents = vortex();
  RequestOptions o;
  o.planner.algorithm = Algorithm::kOptimal;
  const PlanOutcome exact = planRequest(p.map, p.lattice, req, o);
  ASSERT_EQ(exact.status, RequestStatus::kSuccess) << exact.message;
  const double optimum = exact.currents->optimum.travel_time_s;
  const double shortest = exact.currents->shortest.travel_time_s;
  o.planner.algorithm = Algorithm::kIaco;
  o.planner.colony.seed = 11;
  const PlanOutcome colonies = planRequest(p.map, p.lattice, req, o);
  ASSERT_EQ(colonies.status, RequestStatus::kSuccess) << colonies.message;
  // the same seeds planned by length (objective = length), travelled through the same current
  o.vehicle.objective = Objective::kLength;
  const PlanOutcome byLength = planRequest(p.map, p.lattice, req, o);
  ASSERT_EQ(byLength.status, RequestStatus::kSuccess) << byLength.message;
  o.vehicle.objective = Objective::kAuto;
  double lattice = 0, delivered = 0, lengthLattice = 0;
  for (std::size_t r = 0; r < 8; ++r) {
    lattice += through(req.currents, o.vehicle, colonies.runs[r].raw.positions).travel_time_s / 8;
    delivered += colonies.runs[r].motion->travel_time_s / 8;
    lengthLattice +=
        through(req.currents, o.vehicle, byLength.runs[r].raw.positions).travel_time_s / 8;
  }
  std::printf(
      "vortex on the shelf: exact lattice optimum %.1f s, shortest %.1f s; colonies' "
      "lattice paths %.1f s (by length: %.1f s), delivered %.1f s (means of 8 seeds)\n",
      optimum, shortest, lattice, lengthLattice, delivered);
  EXPECT_LT(optimum, 0.97 * shortest);
  // planned on the time the colonies' lattice paths come within 10 % of the exact time optimum
  // (measured: +5.9 %, D the edges' time bounds); planned by length they stay near the shortest
  // path's time
  EXPECT_LT(lattice, optimum * 1.10) << "the colonies' lattice paths, planned on the time";
  EXPECT_LT(lattice, 0.9 * lengthLattice);
  EXPECT_LE(delivered, lattice);
}

TEST(RequestCurrents, TheColoniesDOnTheTimeDeliversFasterPathsThanTheLengthsD) {
  // the vortex crossing above, the colonies (IACO, 8 seeds) run as a request runs them (fitness
  // on the time) on the one graph, D of eq. 1–2 from the edges' times (priceGraph) against D
  // from their lengths (no edge heuristic): each delivered path refined on the time
  const auto& p = shelf();
  const RequestCost cost(vortex(), VehicleOptions{});
  SearchGraph g(p.lattice, p.map, Index3(0, 10, 5), Index3(20, 10, 5), SearchOptions{});
  ASSERT_TRUE(g.reachable());
  priceGraph(g, cost, true, {});
  ASSERT_EQ(g.edgeLogHeuristic().size(), std::size_t(g.edgeCount()));
  const LargeVector<double> onTime = g.edgeLogHeuristic();
  auto mean = [&](double& latticeMean) {
    double delivered = 0;
    latticeMean = 0;
    for (int r = 0; r < 8; ++r) {
      PlannerOptions one;
      one.colony.seed = 11 + std::uint64_t(r);
      const PlanResult run =
          plan(g, onObjective(one), Termination(), {}, travelFitness(g, cost.travel()));
      EXPECT_TRUE(run);
      latticeMean += motionAlong(cost.travel(), run.positions).travel_time_s / 8;
      const RefinedPath refined =
          refineOnCost(p.map, run.positions, RefineOptions{}, cost.travel());
      delivered += motionAlong(cost.travel(), refined.positions).travel_time_s / 8;
    }
    return delivered;
  };
  double latticeTime = 0, latticeLength = 0;
  const double deliveredTime = mean(latticeTime);
  g.setEdgeLogHeuristic({});  // D from the moves' lengths, as without a current
  const double deliveredLength = mean(latticeLength);
  g.setEdgeLogHeuristic(onTime);
  std::printf(
      "colonies' D on the time: lattice paths %.1f s, delivered %.1f s; on the length: %.1f s, "
      "%.1f s (means of 8 seeds)\n",
      latticeTime, deliveredTime, latticeLength, deliveredLength);
  // measured: delivered 0.75 % faster (D the edges' time bounds, priceGraph); the lattice paths
  // alone within 0.5 % of each other either way
  EXPECT_LT(deliveredTime, deliveredLength);
  EXPECT_LT(std::abs(latticeTime - latticeLength), 0.03 * latticeLength);
}

TEST(RequestCurrents, TheColoniesStopAtTheExactTimeOptimumWithTheFullRunsPaths) {
  // a uniform current across the shelf crossing: the colonies reach the exact time optimum
  const auto& p = shelf();
  PlanRequest req = crossing(4);
  req.currents = shelfField([](double, double, double) { return Vec3(0.3, -0.4, 0); });
  RequestOptions o;
  o.planner.algorithm = Algorithm::kIaco;
  const PlanOutcome stopped = planRequest(p.map, p.lattice, req, o);
  o.planner.colony.stop_at_optimum = false;
  const PlanOutcome full = planRequest(p.map, p.lattice, req, o);
  ASSERT_EQ(stopped.status, RequestStatus::kSuccess) << stopped.message;
  ASSERT_EQ(full.status, RequestStatus::kSuccess) << full.message;
  int early = 0;
  for (std::size_t r = 0; r < 4; ++r) {
    EXPECT_EQ(stopped.runs[r].raw.positions, full.runs[r].raw.positions) << "run " << r;
    EXPECT_FALSE(full.runs[r].raw.stopped_at_optimum);
    if (stopped.runs[r].raw.stopped_at_optimum) {
      ++early;
      EXPECT_LT(stopped.runs[r].raw.iterations, full.runs[r].raw.iterations);
      EXPECT_NEAR(stopped.runs[r].motion->travel_time_s, full.runs[r].motion->travel_time_s, 1e-6);
    }
  }
  EXPECT_GE(early, 1) << "a colony that reaches the time optimum stops there";
}

TEST(RequestCurrents, TheTimeLimitBoundsARequestThroughACurrent) {
  // 1e6 nodes (1000 x 1000 on one level over a flat seabed) through a steady current: the full
  // request takes 6.6 s on the shared development machine (a 1 km sampled gyre); the
  // exact optimum's sweep polls the limit once per plane
  const BathymetryMap map(test::flatGrid(1000, 1000, -200.0));
  const Lattice lat = Lattice::fromMap(
      map, test::geometry(Index3(1000, 1000, 1), Vec3(100, 100, 50), Vec3(50, 50, -100)));
  const GridAxis axis = regularAxis(0, 100000, 1000);
  PlanRequest req{Endpoint::node(Index3(0, 500, 0)), Endpoint::node(Index3(999, 250, 0)), 1,
                  std::make_shared<const GridCurrents>(
                      sampleCurrents(DoubleGyre::shadden2005(50000, 0.5, false), axis, axis))};
  RequestOptions o;
  o.planner.algorithm = Algorithm::kOptimal;
  o.planner.time_limit_s = 0.5;
  const auto t0 = std::chrono::steady_clock::now();
  const PlanOutcome out = planRequest(map, lat, req, o);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(out.status, RequestStatus::kTimedOut) << out.message;
  EXPECT_LT(took, 3.0);  // the whole request: 6.6 s there
}

// --- the refinement on its own: a Rankine vortex in open water --------------------------------

struct OpenWater {
  bool isFree(const Vec3& p) const { return p.allFinite(); }
  bool isSegmentFree(const Vec3& a, const Vec3& b) const { return isFree(a) && isFree(b); }
  std::string whyNotFree(const Vec3& p) const { return isFree(p) ? "" : "not finite"; }
};

TEST(CostRefine, TheVortexLatticePathIsRefinedTowardsTheContinuousOptimum) {
  // docs/currents.md: R = 150 m, 0.7 m/s at (700, 300), V = 1 m/s, (0, 300) -> (1400, 300); the
  // continuous optimum (bench/currents_reference.py) takes 1223.293 s; the lattice of 100 m with
  // 5 headings 1325.4 s (+8.35 %)
  const RankineVortex vortex{Vec3(700, 300, 0), 150, 0.7};
  LatticeGeometry geo;
  geo.origin = Vec3(0, 0, 0);
  geo.spacing = Vec3(100, 100, 10);
  geo.shape = Index3(15, 7, 1);
  const Lattice lat = Lattice::fromMap(OpenWater{}, geo);
  SearchOptions so;
  so.window_lateral = 2;
  so.window_vertical = 0;
  const SearchGraph g(lat, OpenWater{}, Index3(0, 3, 0), Index3(14, 3, 0), so);
  VehicleOptions v;
  v.speed_mps = 1.0;
  const TravelCost<RankineVortex> cost(vortex, v);
  const LabelPlanResult best = planOptimalTravel(g, cost);
  ASSERT_TRUE(best.plan);
  const double lattice = best.label;
  const RefinedPath r = refineOnCost(OpenWater{}, best.plan.positions, RefineOptions{}, cost);
  ASSERT_TRUE(r) << r.message;
  const PathMotion m = motionAlong(cost, r.positions);
  ASSERT_TRUE(m.feasible);
  const double reference = 1223.293277;
  std::printf("vortex: lattice %.3f s (%+.2f %%), refined %.3f s (%+.3f %%), %zu points\n", lattice,
              100 * (lattice / reference - 1), m.travel_time_s,
              100 * (m.travel_time_s / reference - 1), r.positions.size());
  EXPECT_LT(m.travel_time_s, lattice);
  EXPECT_GE(m.travel_time_s, reference * (1 - 1e-6)) << "below the continuous optimum";
  EXPECT_LT(m.travel_time_s, reference * 1.02);
  EXPECT_EQ(r.positions.front(), best.plan.positions.front());
  EXPECT_EQ(r.positions.back(), best.plan.positions.back());
  // the length refinement is the straight line through the vortex's core: slower
  const RefinedPath straight = refinePath(OpenWater{}, best.plan.positions, RefineOptions{});
  EXPECT_GT(motionAlong(cost, straight.positions).travel_time_s, m.travel_time_s);
}

TEST(CostRefine, TheSamePathOnOneAndOnTwoThreads) {
  // In a steady field the shortcuts' links are priced ahead on the threads (LinkPrices); in a
  // time-varying one they are not: either way the refined path is the one thread's, bit for bit.
  const GridAxis x = regularAxis(0, 100000, 2000), y = regularAxis(0, 50000, 2000);
  LatticeGeometry geo;
  geo.origin = Vec3(500, 500, 0);
  geo.spacing = Vec3(1000, 1000, 10);
  geo.shape = Index3(99, 49, 1);
  const Lattice lat = Lattice::fromMap(OpenWater{}, geo);
  const SearchGraph g(lat, OpenWater{}, Index3(0, 24, 0), Index3(98, 12, 0), SearchOptions{});
  for (bool unsteady : {false, true})
    for (Objective objective : {Objective::kTime, Objective::kEnergy}) {
      if (unsteady && objective == Objective::kEnergy) continue;  // the fronts' own test
      const GridCurrents field =
          sampleCurrents(DoubleGyre::shadden2005(50000, 0.5, unsteady), x, y,
                         unsteady ? regularAxis(0, 400000, 20000) : GridAxis{{0.0}});
      VehicleOptions v;
      v.speed_mps = 1.0;
      v.objective = objective;
      const TravelCost<GridCurrents> cost(field, v);
      const LabelPlanResult best = planOptimalTravel(g, cost);
      ASSERT_TRUE(best.plan);
      ASSERT_GE(best.plan.positions.size(), 64u);  // enough points to price ahead
      const RefinedPath one = refineOnCost(OpenWater{}, best.plan.positions, RefineOptions{}, cost);
      const RefinedPath two =
          refineOnCost(OpenWater{}, best.plan.positions, RefineOptions{}, cost, {}, 2);
      ASSERT_TRUE(one) << one.message;
      EXPECT_EQ(one.positions, two.positions) << "unsteady " << unsteady;
      EXPECT_EQ(one.rounds, two.rounds);
      EXPECT_EQ(one.segment_checks, two.segment_checks);
      EXPECT_LE(motionAlong(cost, one.positions).value,
                motionAlong(cost, best.plan.positions).value);  // never above its input
    }
}

}  // namespace
}  // namespace iaco3d
