// The exact optimum for edge costs (issue 21 item 3): the label DP equals planOptimal on lengths
// bit for bit, equals brute force over every lattice path for travel times in steady and
// time-varying (unsteady double gyre) fields and for energy, the FIFO assumption holds on the
// gyre's edges, and the fastest path beats the shortest one's time through a vortex; with
// vehicle.max_wait_s, a tidal cross current stronger than the vehicle at peak is crossed by
// waiting for slack water, as early as a brute force over every path and departure arrives.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

#include "fixtures.hpp"
#include "iaco3d/planners/lazy_optimum.hpp"
#include "iaco3d/planners/optimal.hpp"
#include "iaco3d/planners/optimal_cost.hpp"

namespace {
using namespace iaco3d;
using iaco3d::test::TensorMap;

struct Problem {
  LatticeGeometry geo;
  TensorMap map;
  Lattice lattice;
  SearchGraph graph;
  Problem(const Index3& shape, const Vec3& spacing, const Index3& s, const Index3& t, int wl,
          double blocked = 0, std::uint64_t salt = 0, int threads = 1)
      : geo(test::geometry(shape, spacing, Vec3(0, 0, -5))),
        map(geo, feasibility(shape, blocked > 0 ? 0.9 : 1.01, salt + 1, s, t), blocked, salt),
        lattice(map.lattice()),
        graph(lattice, map, s, t, options(wl, shape[2] > 1 ? 2 : 0, threads)) {}
  static FeasibilityTensor feasibility(const Index3& shape, double density, std::uint64_t seed,
                                       const Index3& s, const Index3& t) {
    FeasibilityTensor f = test::randomFeasibility(shape, density, seed);
    f(s[0], s[1], s[2]) = f(t[0], t[1], t[2]) = 1;
    return f;
  }
  static SearchOptions options(int wl, int wv, int threads) {
    SearchOptions o;
    o.window_lateral = wl;
    o.window_vertical = wv;
    o.threads = threads;
    return o;
  }
};

/// The least goal label over every start-goal path of g (depth first), with relax as the DP's.
template <class Relax>
double bruteForce(const SearchGraph& g, Relax&& relax, double start, long long& paths) {
  double best = std::numeric_limits<double>::infinity();
  std::function<void(int, double)> walk = [&](int a, double la) {
    if (!(la < std::numeric_limits<double>::infinity())) return;
    if (a == g.goalId()) {
      ++paths;
      best = std::min(best, la);
      return;
    }
    for (const MoveIndex* e = g.successorsBegin(a); e != g.successorsEnd(a); ++e) {
      const int b = g.target(a, g.moves()[*e]);
      walk(b, relax(a, b, la));
    }
  };
  walk(g.startId(), start);
  return best;
}

/// The arrival-time relaxation of planOptimalTravel, written here for the brute force.
template <class Field>
auto arrival(const SearchGraph& g, const TravelCost<Field>& cost) {
  return [&g, &cost](int a, int b, double t) {
    const SegmentCost c = cost.fastest(g.position(a), g.position(b), t);
    return c.feasible() ? t + c.time_s : INFINITY;
  };
}

TEST(OptimalCost, LengthLabelsReproducePlanOptimalBitForBit) {
  for (std::uint64_t salt : {1u, 2u, 3u}) {
    Problem p(Index3(30, 17, 6), Vec3(10, 8, 3), Index3(0, 3, 1), Index3(29, 12, 4), 2, 0.1, salt);
    ASSERT_TRUE(p.graph.reachable());
    const PlanResult ref = planOptimal(p.graph);
    const LabelPlanResult lab = planOptimalLabels(
        p.graph, [&](int a, int b, double l) { return l + p.graph.stepLength(a, b); });
    ASSERT_EQ(lab.plan.status, Status::kSuccess);
    EXPECT_EQ(lab.plan.length_m, ref.length_m);  // bit for bit
    EXPECT_EQ(lab.label, ref.length_m);
    EXPECT_EQ(lab.plan.positions.size(), ref.positions.size());
  }
}

TEST(OptimalCost, SteadyTravelTimesEqualBruteForceAndBeatTheShortestPathsTime) {
  // a vortex centred on the straight line: the fastest path rides its favourable side
  const RankineVortex vortex{Vec3(700, 300, 0), 150, 0.7};
  VehicleOptions o;
  o.speed_mps = 1.0;
  o.objective = Objective::kTime;
  const TravelCost<RankineVortex> cost(vortex, o);
  Problem p(Index3(8, 7, 1), Vec3(200, 100, 10), Index3(0, 3, 0), Index3(7, 3, 0), 1);
  const LabelPlanResult fast = planOptimalTravel(p.graph, cost);
  ASSERT_EQ(fast.plan.status, Status::kSuccess);
  long long paths = 0;
  const double brute = bruteForce(p.graph, arrival(p.graph, cost), 0.0, paths);
  EXPECT_GT(paths, 300);
  EXPECT_EQ(fast.label, brute);
  // its labels are the ETAs of travelAlong
  const PathTravel along = travelAlong(cost, fast.plan.positions, 0);
  EXPECT_EQ(along.time_s, fast.label);
  ASSERT_EQ(along.eta_s.size(), fast.labels.size());
  for (std::size_t n = 0; n < along.eta_s.size(); ++n) EXPECT_EQ(along.eta_s[n], fast.labels[n]);
  // the shortest path (straight through the vortex's centre) takes longer
  const PlanResult shortest = planOptimal(p.graph);
  const double shortestTime = travelAlong(cost, shortest.positions, 0).time_s;
  EXPECT_LT(fast.label, shortestTime * 0.97) << fast.label << " vs " << shortestTime;
  EXPECT_GT(fast.plan.length_m, shortest.length_m);
  std::printf("vortex: fastest %.1f s (%.0f m), shortest path %.1f s (%.0f m), %lld paths\n",
              fast.label, fast.plan.length_m, shortestTime, shortest.length_m, paths);
}

/// A steady field presented as time-varying: TravelCost integrates it by RK4 (the reference).
template <class F>
struct AsUnsteady {
  const F* f;
  Vec3 velocity(const Vec3& p, double t) const { return f->velocity(p, t); }
  bool steady() const { return false; }
  CurrentBounds bounds() const { return f->bounds(); }
  double maxSpeed() const { return f->maxSpeed(); }
  double cellSize() const { return f->cellSize(); }
};

TEST(OptimalCost, SteadyQuadratureOptimumIsRk4sPathAndTheSameForAnyThreadCount) {
  // the steady optimum reads each node's current once and integrates its edges by quadrature:
  // the RK4 optimum's path and time up to rounding, and bit for bit the same on 1 or 2 threads
  const RankineVortex vortex{Vec3(700, 300, 0), 150, 0.7};
  VehicleOptions o;
  o.speed_mps = 1.0;
  o.objective = Objective::kTime;
  const AsUnsteady<RankineVortex> slow{&vortex};
  const TravelCost<RankineVortex> cost(vortex, o);
  const TravelCost<AsUnsteady<RankineVortex>> rk(slow, o);
  LabelPlanResult one;
  for (int threads : {1, 2}) {
    Problem p(Index3(15, 13, 1), Vec3(100, 50, 10), Index3(0, 6, 0), Index3(14, 6, 0), 2, 0, 0,
              threads);
    const LabelPlanResult fast = planOptimalTravel(p.graph, cost);
    ASSERT_EQ(fast.plan.status, Status::kSuccess);
    if (threads == 1) {
      one = fast;
      const LabelPlanResult ref = planOptimalTravel(p.graph, rk);
      ASSERT_EQ(ref.plan.status, Status::kSuccess);
      EXPECT_EQ(fast.plan.positions, ref.plan.positions);
      EXPECT_NEAR(fast.label, ref.label, 1e-12 * ref.label);
      EXPECT_EQ(fast.infeasible_edges, ref.infeasible_edges);
    } else {
      EXPECT_EQ(fast.plan.positions, one.plan.positions);
      EXPECT_EQ(fast.label, one.label);
      EXPECT_EQ(fast.labels, one.labels);
    }
  }
}

/// A time-varying field frozen at one instant (steady).
struct Frozen {
  const DoubleGyre* g;
  double at;
  Vec3 velocity(const Vec3& p, double) const { return g->velocity(p, at); }
  bool steady() const { return true; }
  CurrentBounds bounds() const { return g->bounds(); }
  double maxSpeed() const { return g->maxSpeed(); }
  double cellSize() const { return g->cellSize(); }
};

TEST(OptimalCost, ArrivalTimesInTheUnsteadyDoubleGyreEqualBruteForce) {
  const DoubleGyre gyre = DoubleGyre::shadden2005(600, 0.5, true);
  ASSERT_FALSE(gyre.steady());
  VehicleOptions o;
  o.speed_mps = 1.0;
  const double period = 2 * M_PI / gyre.omega_rad_s;
  int cases = 0, worse = 0;
  for (double depart : {0.0, 0.3 * period, 0.71 * period})
    for (int sy : {0, 2, 3})
      for (int gy : {1, 3}) {
        o.depart_s = depart;
        const TravelCost<DoubleGyre> cost(gyre, o);
        Problem p(Index3(7, 4, 1), Vec3(200, 200, 10), Index3(0, sy, 0), Index3(6, gy, 0), 1);
        const LabelPlanResult dp = planOptimalTravel(p.graph, cost);
        long long paths = 0;
        const double brute = bruteForce(p.graph, arrival(p.graph, cost), depart, paths);
        ASSERT_GT(paths, 20);
        ASSERT_EQ(dp.plan.status, Status::kSuccess);
        EXPECT_EQ(dp.label, brute) << depart << " " << sy << " " << gy;
        // the control: planning on the field frozen at departure is worse somewhere, so the
        // test tells time-aware labels from a steady plan
        const Frozen frozen{&gyre, depart};
        const TravelCost<Frozen> fc(frozen, o);
        const LabelPlanResult stale = planOptimalTravel(p.graph, fc);
        if (stale.plan.status == Status::kSuccess) {
          const double real = travelAlong(cost, stale.plan.positions, depart).time_s + depart;
          EXPECT_GE(real, brute);
          worse += real > brute * (1 + 1e-9);
        }
        ++cases;
      }
  EXPECT_EQ(cases, 18);
  EXPECT_GE(worse, 3);
}

TEST(OptimalCost, TheGyresEdgesAreFifo) {
  // FIFO: leaving later never arrives earlier (up to the integration tolerance)
  const DoubleGyre gyre = DoubleGyre::shadden2005(600, 0.5, true);
  VehicleOptions o;
  o.speed_mps = 1.0;
  const TravelCost<DoubleGyre> cost(gyre, o);
  const double period = 2 * M_PI / gyre.omega_rad_s;
  long long checked = 0;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 4; ++j)
      for (int dj = -1; dj <= 1; ++dj) {
        if (j + dj < 0 || j + dj > 3) continue;
        const Vec3 a(200 * i, 200 * j, 0), b(200 * (i + 1), 200 * (j + dj), 0);
        double last = -INFINITY;
        for (int n = 0; n <= 200; ++n) {
          const double t = period * n / 200;
          const SegmentCost c = cost.fastest(a, b, t);
          if (!c.feasible()) {
            last = -INFINITY;
            continue;
          }
          EXPECT_GE(t + c.time_s, last - 1e-9 * c.time_s) << i << " " << j << " " << n;
          last = t + c.time_s;
          ++checked;
        }
      }
  EXPECT_GT(checked, 3000);
}

TEST(OptimalCost, EnergyLabelsEqualBruteForceAndTheSamePathForAnyThreadCount) {
  const UniformCurrent f{Vec3(0.2, -0.5, 0)};
  VehicleOptions o;
  o.objective = Objective::kEnergy;
  const TravelCost<UniformCurrent> cost(f, o);
  Problem p(Index3(7, 5, 1), Vec3(150, 100, 10), Index3(0, 1, 0), Index3(6, 3, 0), 1);
  const LabelPlanResult e = planOptimalTravel(p.graph, cost);
  long long paths = 0;
  const double brute = bruteForce(
      p.graph,
      [&](int a, int b, double x) {
        return x + cost.value(cost.segment(p.graph.position(a), p.graph.position(b), 0));
      },
      0.0, paths);
  EXPECT_EQ(e.label, brute);
  // threads
  Problem big1(Index3(40, 30, 5), Vec3(50, 40, 5), Index3(0, 4, 1), Index3(39, 25, 3), 2, 0.1, 7,
               1);
  Problem big2(Index3(40, 30, 5), Vec3(50, 40, 5), Index3(0, 4, 1), Index3(39, 25, 3), 2, 0.1, 7,
               2);
  const RankineVortex vortex{Vec3(1000, 600, 0), 300, 0.6};
  VehicleOptions t;
  const TravelCost<RankineVortex> cv(vortex, t);
  const LabelPlanResult r1 = planOptimalTravel(big1.graph, cv),
                        r2 = planOptimalTravel(big2.graph, cv);
  ASSERT_EQ(r1.plan.status, Status::kSuccess);
  EXPECT_EQ(r1.label, r2.label);
  EXPECT_EQ(r1.plan.positions, r2.plan.positions);
}

TEST(OptimalCost, UniformCurrentLatticeOptimumIsZermelosStraightTrack) {
  // issue 21's uniform-current check on the lattice: current at 10 directions to the track,
  // 0.2 .. 0.9 V; the straight track is on the lattice, and in a uniform current no other path
  // is faster, so the optimum is it and takes Zermelo's closed-form time
  Problem p(Index3(21, 11, 1), Vec3(100, 100, 10), Index3(0, 5, 0), Index3(20, 5, 0), 2);
  VehicleOptions o;
  o.speed_mps = 1.0;
  o.objective = Objective::kTime;
  const Vec3 d(2000, 0, 0);
  int cases = 0;
  for (int k = 0; k < 10; ++k)
    for (int r = 2; r <= 9; ++r) {
      const double ang = 2 * M_PI * k / 10, c = 0.1 * r;
      const UniformCurrent f{Vec3(c * std::cos(ang), c * std::sin(ang), 0)};
      const LabelPlanResult fast = planOptimalTravel(p.graph, TravelCost<UniformCurrent>(f, o));
      ASSERT_EQ(fast.plan.status, Status::kSuccess);
      const double dw = d.dot(f.c), q = 1 - f.c.squaredNorm();
      const double zermelo = (-dw + std::sqrt(dw * dw + q * d.squaredNorm())) / q;
      EXPECT_NEAR(fast.label, zermelo, 1e-3 * zermelo) << k << " " << r;  // the 0.1 %
      EXPECT_NEAR(fast.label, zermelo, 1e-9 * zermelo) << k << " " << r;
      EXPECT_NEAR(fast.plan.length_m, 2000, 1e-9);  // the straight track
      ++cases;
    }
  EXPECT_EQ(cases, 80);
}

TEST(OptimalCost, MoreHeadingsNeverArriveLaterInTheSteadyGyre) {
  // a lattice with half the lateral spacing and twice the window holds every path of the coarser
  // one (the same segments), so its exact optimum is never slower; in the gyre it is faster (the
  // gap to the continuous optimum is the heading set's, docs/currents.md)
  const DoubleGyre gyre = DoubleGyre::shadden2005(600, 0.5, false);
  VehicleOptions o;
  o.speed_mps = 1.0;
  const TravelCost<DoubleGyre> cost(gyre, o);
  Problem coarse(Index3(13, 7, 1), Vec3(100, 100, 10), Index3(1, 3, 0), Index3(11, 3, 0), 2);
  Problem fine(Index3(13, 13, 1), Vec3(100, 50, 10), Index3(1, 6, 0), Index3(11, 6, 0), 4);
  const LabelPlanResult c = planOptimalTravel(coarse.graph, cost),
                        f = planOptimalTravel(fine.graph, cost);
  ASSERT_EQ(c.plan.status, Status::kSuccess);
  ASSERT_EQ(f.plan.status, Status::kSuccess);
  EXPECT_LE(f.label, c.label * (1 + 1e-12));
  EXPECT_LT(f.label, c.label * 0.99) << f.label << " vs " << c.label;
}

TEST(OptimalCost, NoHoldablePathIsNoPathNamingTheCurrent) {
  const UniformCurrent f{Vec3(0, 2.0, 0)};  // a cross current twice the vehicle's speed
  VehicleOptions o;
  o.speed_mps = 1.0;
  const TravelCost<UniformCurrent> cost(f, o);
  Problem p(Index3(6, 5, 1), Vec3(100, 100, 10), Index3(0, 1, 0), Index3(5, 3, 0), 1);
  const LabelPlanResult r = planOptimalTravel(p.graph, cost);
  EXPECT_EQ(r.plan.status, Status::kNoPath);
  EXPECT_NE(r.plan.message.find("current"), std::string::npos) << r.plan.message;
  EXPECT_GT(r.infeasible_edges, 0);
  // energy in a time-varying field: (time, energy) labels, no path naming the current too
  VehicleOptions e = o;
  e.objective = Objective::kEnergy;
  TidalCurrent tide;
  tide.axis = Vec3::UnitY();
  tide.mean_mps = 2.0;
  tide.amplitude_mps = 0.1;
  const LabelPlanResult te = planOptimalTravel(p.graph, TravelCost<TidalCurrent>(tide, e));
  EXPECT_EQ(te.plan.status, Status::kNoPath);
  EXPECT_NE(te.plan.message.find("current"), std::string::npos) << te.plan.message;
}

/// The least energy over every start-goal path of g flown at its times (depth first), both ways
/// (TravelCost::segmentAs: every segment at its least-energy speed, or every one at cruise speed),
/// from the time the vehicle reaches a segment's start.
template <class Field>
double bruteEnergy(const SearchGraph& g, const TravelCost<Field>& cost, long long& paths) {
  double best = std::numeric_limits<double>::infinity();
  bool cruise = false;
  std::function<void(int, double, double)> walk = [&](int a, double t, double e) {
    if (a == g.goalId()) {
      ++paths;
      best = std::min(best, e);
      return;
    }
    for (const MoveIndex* m = g.successorsBegin(a); m != g.successorsEnd(a); ++m) {
      const int b = g.target(a, g.moves()[*m]);
      const SegmentCost c = cost.segmentAs(g.position(a), g.position(b), t, cruise);
      if (c.feasible()) walk(b, t + c.time_s, e + c.energy_j);
    }
  };
  for (bool way : {false, true}) {
    cruise = way;
    walk(g.startId(), cost.options().depart_s, 0);
  }
  return best;
}

/// A head current that grows in time and is sheared across the track: c = −x̂ · (0.2 + 0.5 y / 800)
/// · min(t / 4000, 1) m/s. Leaving later never arrives earlier nor costs less energy on any edge
/// (every edge has a +x component): the case where (time, energy) dominance is exact.
struct GrowingHeadCurrent {
  Vec3 velocity(const Vec3& p, double t) const {
    const double ramp = std::clamp(t / 4000, 0.0, 1.0);
    return Vec3(-(0.2 + 0.5 * std::clamp(p.y() / 800, 0.0, 1.0)) * ramp, 0, 0);
  }
  bool steady() const { return false; }
  CurrentBounds bounds() const { return {}; }
  double maxSpeed() const { return 0.7; }
  double cellSize() const { return std::numeric_limits<double>::infinity(); }
};

/// The energy optimum's checks on one problem against brute force: its path flown (travelAlong,
/// the cheaper way) spends at most the label, never less than the brute force, and no more than
/// the time optimum's path at cruise speed; the relative gap of the flown energy returned.
template <class Field>
double energyGap(const SearchGraph& g, const TravelCost<Field>& cost, double brute) {
  const LabelPlanResult dp = planOptimalTravel(g, cost);
  EXPECT_EQ(dp.plan.status, Status::kSuccess);
  if (dp.plan.status != Status::kSuccess) return INFINITY;
  const double depart = cost.options().depart_s;
  const PathTravel flown = travelAlong(cost, dp.plan.positions, depart);
  EXPECT_LE(flown.energy_j, dp.label);
  EXPECT_EQ(dp.labels.size(), dp.plan.positions.size());
  EXPECT_GE(flown.energy_j, brute);
  VehicleOptions t = cost.options();
  t.objective = Objective::kTime;
  const TravelCost<Field> timed(cost.field(), t);
  const LabelPlanResult fastest = planOptimalTravel(g, timed);
  if (fastest.plan.status == Status::kSuccess) {
    EXPECT_LE(flown.energy_j, travelAlong(timed, fastest.plan.positions, depart).energy_j);
  }
  return (flown.energy_j - brute) / brute;
}

TEST(OptimalCost, EnergyInAGrowingHeadCurrentEqualsBruteForce) {
  // dominance is safe here (GrowingHeadCurrent): the front's least energy is the optimum
  const GrowingHeadCurrent head;
  VehicleOptions o;
  o.objective = Objective::kEnergy;
  o.speed_mps = 1.2;
  o.speed_min_mps = 0.4;
  o.time_tolerance = 1e-6;
  o.energy_labels = 1024;  // the cap never bites on this lattice
  Problem p(Index3(6, 5, 1), Vec3(250, 200, 10), Index3(0, 3, 0), Index3(5, 3, 0), 1);
  int detours = 0;
  for (double depart : {0.0, 1500.0, 3000.0}) {
    o.depart_s = depart;
    const TravelCost<GrowingHeadCurrent> cost(head, o);
    long long paths = 0;
    EXPECT_EQ(energyGap(p.graph, cost, bruteEnergy(p.graph, cost, paths)), 0.0) << depart;
    EXPECT_GT(paths, 40);
    // the optimum leaves the straight line for the weaker current at low y
    detours += planOptimalTravel(p.graph, cost).plan.length_m > 1250 + 1e-9;
  }
  EXPECT_GE(detours, 1);
}

TEST(OptimalCost, EnergyInTheUnsteadyGyreAndATideIsWithinItsMeasuredGapOfBruteForce) {
  // dominance is not safe in a turning current (arriving later, dearer, can meet a kinder tide):
  // a heuristic. The gap to brute force over every path and both ways of flying it, six
  // departures over a period each: 0.195 % (gyre) and 0.015 % (tide) with 16 or 1024 labels,
  // 0.195 % and 0 with one label (a heuristic's gap need not fall with more labels)
  DoubleGyre gyre = DoubleGyre::shadden2005(600, 0.4, true);
  gyre.omega_rad_s = 2 * M_PI / 900;
  gyre.epsilon = 0.4;
  TidalCurrent tide;  // across the track, turning twice over the trip
  tide.axis = Vec3(1, 1, 0);
  tide.amplitude_mps = 0.7;
  tide.period_s = 900;
  VehicleOptions o;
  o.objective = Objective::kEnergy;
  o.speed_mps = 1.0;
  o.speed_min_mps = 0.3;
  o.time_tolerance = 1e-6;
  o.max_wait_s = 1500;
  o.wait_step_s = 100;
  Problem p(Index3(8, 5, 1), Vec3(200, 200, 10), Index3(0, 1, 0), Index3(7, 3, 0), 1);
  // the brute force once per field and departure (the labels' cap does not change it)
  const std::vector<double> departs{0.0, 0.13 * 900, 0.3 * 900, 0.52 * 900, 0.71 * 900, 0.9 * 900};
  std::vector<double> bruteGyre, bruteTide;
  for (double d : departs) {
    long long paths = 0;
    o.depart_s = d;
    bruteGyre.push_back(bruteEnergy(p.graph, TravelCost<DoubleGyre>(gyre, o), paths));
    bruteTide.push_back(bruteEnergy(p.graph, TravelCost<TidalCurrent>(tide, o), paths));
    EXPECT_GT(paths, 400);  // in both fields
  }
  for (int k : {1, 16, 1024}) {
    o.energy_labels = k;
    double worstGyre = 0, worstTide = 0;
    for (std::size_t n = 0; n < departs.size(); ++n) {
      o.depart_s = departs[n];
      worstGyre =
          std::max(worstGyre, energyGap(p.graph, TravelCost<DoubleGyre>(gyre, o), bruteGyre[n]));
      worstTide =
          std::max(worstTide, energyGap(p.graph, TravelCost<TidalCurrent>(tide, o), bruteTide[n]));
    }
    std::printf("energy_labels %d: worst gap to brute force %.3g (gyre), %.3g (tide)\n", k,
                worstGyre, worstTide);
    EXPECT_LE(worstGyre, 5e-3);
    EXPECT_LE(worstTide, 5e-3);
  }
}

TEST(OptimalCost, EnergyLabelsInAnUnsteadyFieldAreTheSameForAnyThreadCount) {
  const DoubleGyre gyre = DoubleGyre::shadden2005(600, 0.5, true);
  VehicleOptions o;
  o.objective = Objective::kEnergy;
  o.speed_mps = 1.0;
  o.energy_labels = 4;  // the cap bites
  o.depart_s = 700;
  const TravelCost<DoubleGyre> cost(gyre, o);
  LabelPlanResult one;
  for (int threads : {1, 2}) {
    Problem p(Index3(14, 9, 1), Vec3(100, 100, 10), Index3(0, 2, 0), Index3(13, 6, 0), 2, 0, 0,
              threads);
    const LabelPlanResult r = planOptimalTravel(p.graph, cost);
    ASSERT_EQ(r.plan.status, Status::kSuccess);
    if (threads == 1) {
      one = r;
      continue;
    }
    EXPECT_EQ(r.plan.positions, one.plan.positions);
    EXPECT_EQ(r.label, one.label);
    EXPECT_EQ(r.labels, one.labels);
  }
}

TEST(OptimalCost, ParetoFrontsKeepTheNonDominatedAndTheCapKeepsBothEnds) {
  std::vector<EnergyLabel> f;
  for (const auto& [t, e] : std::vector<std::pair<double, double>>{
           {5, 5}, {3, 7}, {4, 6}, {6, 6}, {3, 8}, {7, 1}, {4, 6}, {2, 9}, {1, 10}, {8, 0.5}})
    detail::insertPareto(f, EnergyLabel{t, e, int(f.size()), 0});
  std::vector<std::pair<double, double>> kept;
  for (const EnergyLabel& l : f) kept.emplace_back(l.t, l.e);
  const std::vector<std::pair<double, double>> want{{1, 10}, {2, 9}, {3, 7},  {4, 6},
                                                    {5, 5},  {7, 1}, {8, 0.5}};
  EXPECT_EQ(kept, want);
  EXPECT_EQ(f[3].prev, 2);  // of two equal labels the first inserted stays
  detail::capPareto(f, 3);
  ASSERT_EQ(f.size(), 3u);
  EXPECT_EQ(f.front().t, 1);
  EXPECT_EQ(f[1].t, 4);
  EXPECT_EQ(f.back().e, 0.5);
  detail::capPareto(f, 1);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].e, 0.5);
}

TEST(OptimalCost, DepartureSweepFollowsTheTide) {
  // a tidal current along the track (1.2 m/s amplitude, period 7200 s) at 1.5 m/s through the
  // water: the best departure rides the flood, the curve repeats with the tide
  TidalCurrent tide;
  tide.amplitude_mps = 1.2;
  tide.period_s = 7200;
  VehicleOptions o;
  Problem p(Index3(9, 5, 1), Vec3(500, 200, 10), Index3(0, 2, 0), Index3(8, 2, 0), 1);
  const DepartureSweep s = sweepDepartures(p.graph, tide, o, 0, 14400, 49);
  ASSERT_EQ(s.depart_s.size(), 49u);
  double worst = 0;
  for (std::size_t n = 0; n < 49; ++n) {
    ASSERT_TRUE(std::isfinite(s.travel_time_s[n]));
    EXPECT_LE(s.best_travel_time_s, s.travel_time_s[n]);
    worst = std::max(worst, s.travel_time_s[n]);
    if (n + 24 < 49) {  // one period later: the same time
      EXPECT_NEAR(s.travel_time_s[n], s.travel_time_s[n + 24], 1e-6 * s.travel_time_s[n]);
    }
    // each point is the exact optimum of its departure
    o.depart_s = s.depart_s[n];
    EXPECT_EQ(planOptimalTravel(p.graph, TravelCost<TidalCurrent>(tide, o)).label - o.depart_s,
              s.travel_time_s[n]);
  }
  EXPECT_LT(s.best_travel_time_s, 0.8 * worst);
  std::printf("tide: best departure %.0f s takes %.1f s; the worst departure takes %.1f s\n",
              s.best_depart_s, s.best_travel_time_s, worst);
  EXPECT_EQ(s.best.label - s.best_depart_s, s.best_travel_time_s);
  // the best departure leaves before the peak of the flood (t = 1800 s), so that the trip's
  // middle rides it: the 4 km take ~1700 s at a mean ~2.3 m/s
  EXPECT_GT(s.best_depart_s, 0);
  EXPECT_LT(s.best_depart_s, 1800);
  EXPECT_THROW(sweepDepartures(p.graph, tide, o, 10, 0, 5), InvalidInput);
  // energy in the tide (its (time, energy) fronts): the sweep keeps the least energy
  VehicleOptions e = o;
  e.objective = Objective::kEnergy;
  const DepartureSweep se = sweepDepartures(p.graph, tide, e, 0, 1800, 4);
  ASSERT_EQ(se.value.size(), 4u);
  EXPECT_EQ(se.best_value, *std::min_element(se.value.begin(), se.value.end()));
  EXPECT_EQ(se.objective, Objective::kEnergy);
}

TEST(OptimalCost, DepartureSweepPicksTheLeastObjectiveAndStopsWithTheTermination) {
  Problem p(Index3(9, 5, 1), Vec3(500, 200, 10), Index3(0, 2, 0), Index3(8, 2, 0), 1);
  // a steady field: every departure has the same optimum, the first is the best (a tie)
  const UniformCurrent steady{Vec3(0.4, 0.3, 0)};
  VehicleOptions e;
  e.objective = Objective::kEnergy;
  const DepartureSweep s = sweepDepartures(p.graph, steady, e, 100, 900, 5);
  ASSERT_EQ(s.value.size(), 5u);
  EXPECT_EQ(s.objective, Objective::kEnergy);
  const LabelPlanResult once = planOptimalTravel(p.graph, TravelCost<UniformCurrent>(steady, e));
  for (std::size_t n = 0; n < 5; ++n) {
    EXPECT_EQ(s.value[n], once.label) << n;  // the energy, not the time
    EXPECT_EQ(s.travel_time_s[n], s.travel_time_s[0]);
  }
  EXPECT_GT(s.travel_time_s[0], 0);
  EXPECT_LT(s.travel_time_s[0], once.label);  // J well above s here (hotel power 20 W)
  EXPECT_EQ(s.best_index, 0);
  EXPECT_EQ(s.best_depart_s, 100);
  EXPECT_EQ(s.best_value, once.label);
  EXPECT_NE(s.message.find("steady"), std::string::npos);
  // the length objective does not depend on the departure: refused
  VehicleOptions len;
  len.objective = Objective::kLength;
  EXPECT_THROW(sweepDepartures(p.graph, steady, len, 0, 10, 2), InvalidInput);
  // every departure polls the Termination: one already ended does no departure
  TidalCurrent tide;
  constexpr double kNever = std::numeric_limits<double>::infinity();
  const Termination ended([] { return true; }, kNever);
  const DepartureSweep none = sweepDepartures(p.graph, tide, VehicleOptions{}, 0, 3600, 7, ended);
  EXPECT_TRUE(none.stopped);
  EXPECT_TRUE(none.depart_s.empty());
  EXPECT_EQ(none.best_index, -1);
  // one that ends inside the third departure: the best of the two done
  int polls = 0;
  const Termination count([&] { return ++polls < 0; }, kNever);
  const DepartureSweep all = sweepDepartures(p.graph, tide, VehicleOptions{}, 0, 3600, 7, count);
  ASSERT_EQ(all.depart_s.size(), 7u);
  const int perDeparture = polls / 7;
  ASSERT_GT(perDeparture, 1);
  polls = 0;
  const Termination third([&] { return ++polls > 2 * perDeparture + 1; }, kNever);
  const DepartureSweep some = sweepDepartures(p.graph, tide, VehicleOptions{}, 0, 3600, 7, third);
  EXPECT_TRUE(some.stopped);
  ASSERT_EQ(some.depart_s.size(), 2u);
  EXPECT_EQ(some.travel_time_s[1], all.travel_time_s[1]);
  EXPECT_EQ(some.best_travel_time_s, std::min(all.travel_time_s[0], all.travel_time_s[1]));
  EXPECT_NE(some.message.find("stopped after"), std::string::npos) << some.message;
}

/// The least arrival at the goal over every start-goal path of g and every departure from each
/// of its nodes at t, t + step, ..., t + max_wait (the arrival there t): the segments priced by
/// fastest (no wait of the planner's own), so the waits are the brute force's.
template <class Field>
double bruteForceOverDepartures(const SearchGraph& g, const TravelCost<Field>& cost, double step,
                                double maxWait, long long& tried) {
  double best = std::numeric_limits<double>::infinity();
  const int waits = int(std::floor(maxWait / step + 1e-9));
  std::function<void(int, double)> walk = [&](int a, double t) {
    if (a == g.goalId()) {
      best = std::min(best, t);
      return;
    }
    for (const MoveIndex* e = g.successorsBegin(a); e != g.successorsEnd(a); ++e) {
      const int b = g.target(a, g.moves()[*e]);
      for (int k = 0; k <= waits; ++k) {
        ++tried;
        const SegmentCost c = cost.fastest(g.position(a), g.position(b), t + k * step);
        if (c.feasible()) walk(b, t + k * step + c.time_s);
      }
    }
  };
  walk(g.startId(), cost.options().depart_s);
  return best;
}

TEST(OptimalCost, WaitingForSlackWaterCrossesATideStrongerThanTheVehicle) {
  // a tidal current across the track (along y), 3 m/s at peak, period 3600 s, against a
  // vehicle of 1 m/s: at peak no edge can be held (not even the diagonals with the current:
  // 3 sin 45° > 1); near slack water (|c| < 1 m/s, ~390 s around each turn of the tide) every one
  TidalCurrent tide;
  tide.axis = Vec3::UnitY();
  tide.amplitude_mps = 3;
  tide.period_s = 3600;
  VehicleOptions o;
  o.speed_mps = 1;
  o.depart_s = 900;  // the peak of the flood
  Problem p(Index3(4, 3, 1), Vec3(100, 100, 10), Index3(0, 1, 0), Index3(3, 1, 0), 1);
  ASSERT_TRUE(p.graph.reachable());
  // without waiting: no path, the message names the current and the missing wait
  const LabelPlanResult none = planOptimalTravel(p.graph, TravelCost<TidalCurrent>(tide, o));
  EXPECT_EQ(none.plan.status, Status::kNoPath);
  EXPECT_NE(none.plan.message.find("current"), std::string::npos) << none.plan.message;
  EXPECT_NE(none.plan.message.find("max_wait_s = 0"), std::string::npos) << none.plan.message;
  // waiting up to 1800 s (longer than the ~1410 s the edges cannot be held): a path
  o.max_wait_s = 1800;
  o.wait_step_s = 60;
  const TravelCost<TidalCurrent> cost(tide, o);
  const LabelPlanResult dp = planOptimalTravel(p.graph, cost);
  ASSERT_EQ(dp.plan.status, Status::kSuccess) << dp.plan.message;
  // its arrival is the brute force's over every path and every departure on a 60 s grid (the
  // planner's waits are continuous: never later than the grid's best, and within a step of it)
  long long tried = 0;
  const double brute = bruteForceOverDepartures(p.graph, cost, 60, o.max_wait_s, tried);
  ASSERT_TRUE(std::isfinite(brute));
  EXPECT_LE(dp.label, brute * (1 + 1e-9)) << dp.label << " vs " << brute;
  EXPECT_GE(dp.label, brute - 60) << dp.label << " vs " << brute;
  // and the least arrival over every path, each waiting only where an edge cannot be held yet
  // (the planner's rule): the label sweep is exact with waits too (its relax stays monotone)
  long long paths = 0;
  EXPECT_EQ(dp.label, bruteForce(
                          p.graph,
                          [&](int a, int b, double t) {
                            const SegmentCost c =
                                cost.departing(p.graph.position(a), p.graph.position(b), t);
                            return c.feasible() ? t + c.time_s : INFINITY;
                          },
                          o.depart_s, paths));
  // the path's motion: the waits, the arrival the label's, each segment held when it is flown
  const PathTravel along = travelAlong(cost, dp.plan.positions, o.depart_s);
  ASSERT_TRUE(along.feasible);
  EXPECT_NEAR(o.depart_s + along.time_s, dp.label, 1e-9 * dp.label);
  ASSERT_EQ(along.wait_s.size(), dp.plan.positions.size());
  double waited = 0;
  for (std::size_t n = 0; n + 1 < dp.plan.positions.size(); ++n) {
    waited += along.wait_s[n];
    const double leave = o.depart_s + along.eta_s[n] + along.wait_s[n];
    EXPECT_TRUE(cost.fastest(dp.plan.positions[n], dp.plan.positions[n + 1], leave).feasible())
        << n;
    if (along.wait_s[n] > 0) {  // it waited because it could not leave a little earlier
      EXPECT_FALSE(
          cost.fastest(dp.plan.positions[n], dp.plan.positions[n + 1], leave - 1e-3).feasible())
          << n;
    }
  }
  // the first edge, a diagonal with the current, can be held once 3 sin(2π t / 3600) <= √2
  // (the cross component c sin 45° within the vehicle's 1 m/s): the wait from the peak, exactly
  const double slack = 3600 * (kPi - std::asin(std::sqrt(2.0) / 3)) / (2 * kPi);
  EXPECT_NEAR(along.wait_s[0], slack - o.depart_s, 1e-3);
  EXPECT_EQ(along.wait_s.back(), 0);
  std::printf(
      "tidal cross current: arrival %.3f s after %.3f s of waits (the first %.3f s; brute force "
      "over departures on a 60 s grid %.3f s, %lld segments tried)\n",
      dp.label - o.depart_s, waited, along.wait_s[0], brute - o.depart_s, tried);
  // a wait cut off by max_wait_s shorter than the spell the edges cannot be held: no path
  o.max_wait_s = 600;
  const LabelPlanResult cut = planOptimalTravel(p.graph, TravelCost<TidalCurrent>(tide, o));
  EXPECT_EQ(cut.plan.status, Status::kNoPath);
  EXPECT_NE(cut.plan.message.find("max_wait_s = 600"), std::string::npos) << cut.plan.message;
  // more than 10,000 steps of the wait search is refused, naming both options
  o.wait_step_s = 1;
  o.max_wait_s = 10000;
  EXPECT_NO_THROW(TravelCost<TidalCurrent>(tide, o));
  o.max_wait_s = 10001;
  try {
    TravelCost<TidalCurrent> refused(tide, o);
    ADD_FAILURE() << "max_wait_s 10001 in steps of 1 s accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("wait_step_s"), std::string::npos) << e.what();
  }
}

}  // namespace

namespace {

TEST(OptimalCost, EdgePricesAreEachEdgesCostTheSameForAnyThreadCount) {
  // a gridded gyre (cell by cell): every edge priced once (priceEdges) is the segment's own time,
  // bit for bit on 1 and 3 threads; the sweep over the prices is the brute-force optimum
  const GridCurrents field = sampleCurrents(DoubleGyre::shadden2005(300, 0.4, false),
                                            regularAxis(-100, 800, 50), regularAxis(-100, 400, 50));
  VehicleOptions o;
  o.speed_mps = 1.0;
  const TravelCost<GridCurrents> cost(field, o);
  Problem one(Index3(9, 6, 1), Vec3(80, 60, 10), Index3(0, 2, 0), Index3(8, 3, 0), 2, 0, 0, 1);
  Problem three(Index3(9, 6, 1), Vec3(80, 60, 10), Index3(0, 2, 0), Index3(8, 3, 0), 2, 0, 0, 3);
  const LargeVector<double> p1 = priceEdges(one.graph, cost), p3 = priceEdges(three.graph, cost);
  ASSERT_EQ(p1.size(), std::size_t(one.graph.edgeCount()));
  ASSERT_EQ(p1, p3);
  const SearchGraph& g = one.graph;
  int checked = 0;
  for (int a = 0; a < g.nodeCount(); ++a) {
    if (g.liveIndex(a) < 0) continue;
    for (const MoveIndex* e = g.successorsBegin(a); e != g.successorsEnd(a); ++e, ++checked) {
      const int b = g.target(a, g.moves()[*e]);
      EXPECT_EQ(p1[g.edgeIndex(e)], cost.value(cost.fastest(g.position(a), g.position(b), 0)));
    }
  }
  EXPECT_GT(checked, 50);
  const LabelPlanResult fast = planOptimalOnEdgeCosts(g, p1);
  long long paths = 0;
  const double brute = bruteForce(g, arrival(g, cost), 0.0, paths);
  EXPECT_GT(paths, 100);
  EXPECT_EQ(fast.label, brute);
  EXPECT_EQ(planOptimalTravel(g, cost).label, brute);
  // a stop before the pricing: no path, the stop's status
  const LabelPlanResult stopped =
      planOptimalTravel(g, cost, Termination([] { return true; }, kInf));
  EXPECT_EQ(stopped.plan.status, Status::kCancelled);
}

}  // namespace
