// The vehicle in a current (issue 21 item 2): Zermelo's closed form in uniform currents, the
// unholdable cross current, the stated integration error on the Rankine vortex against an
// independent fine quadrature, time-varying fields evaluated when the vehicle is there, and the
// energy-optimal water speed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "iaco3d/planners/travel_cost.hpp"

namespace {
using namespace iaco3d;

constexpr double kPi = 3.14159265358979323846;

/// Zermelo's time across displacement d in uniform current w at speed V (written here, apart
/// from the header's, as the test's reference).
double zermelo(const Vec3& d, const Vec3& w, double V) {
  const double a = V * V - w.dot(w);
  return (-d.dot(w) + std::sqrt(d.dot(w) * d.dot(w) + a * d.dot(d))) / a;
}

TEST(TravelCost, GroundSpeedCancelsTheCrossCurrent) {
  const Vec3 d = Vec3::UnitX();
  EXPECT_NEAR(groundSpeed(Vec3(0, 0.6, 0), d, 1.0), 0.8, 1e-15);
  EXPECT_NEAR(groundSpeed(Vec3(0.5, 0, 0), d, 1.0), 1.5, 1e-15);
  EXPECT_NEAR(groundSpeed(Vec3(-0.5, 0, 0), d, 1.0), 0.5, 1e-15);
  EXPECT_TRUE(std::isnan(groundSpeed(Vec3(0, 1.2, 0), d, 1.0)));   // the cross current wins
  EXPECT_TRUE(std::isnan(groundSpeed(Vec3(-1.5, 0, 0), d, 1.0)));  // pushed back
  // the heading through the water has the water speed and gives the ground velocity
  const Vec3 c(0.3, -0.4, 0.1);
  const Vec3 dir = Vec3(1, 2, -0.5).normalized();
  const double s = groundSpeed(c, dir, 1.2);
  const Vec3 h = waterHeading(c, dir, s, 1.2);
  EXPECT_NEAR(h.norm(), 1, 1e-12);
  EXPECT_NEAR((c + 1.2 * h - s * dir).norm(), 0, 1e-12);
}

TEST(TravelCost, UniformCurrentMatchesZermelosClosedFormInEveryDirectionAndStrength) {
  const double V = 1.5;
  int cases = 0;
  for (int dir = 0; dir < 10; ++dir) {
    const double angle = 2 * kPi * dir / 10 + 0.1;  // the current against the track
    for (double ratio = 0.2; ratio <= 0.9 + 1e-9; ratio += 0.1) {
      const Vec3 w = ratio * V * Vec3(std::cos(angle), std::sin(angle), 0);
      UniformCurrent f{w};
      VehicleOptions o;
      o.speed_mps = V;
      o.objective = Objective::kTime;
      const TravelCost<UniformCurrent> cost(f, o);
      const Vec3 a(10, -20, -5), b(1210, 480, -35);
      const SegmentCost c = cost.segment(a, b, 0);
      ASSERT_TRUE(c.feasible()) << dir << " " << ratio;
      const double T = zermelo(b - a, w, V);
      EXPECT_LE(std::abs(c.time_s - T), 1e-3 * T) << dir << " " << ratio;  // the 0.1 %
      EXPECT_NEAR(c.time_s, T, 1e-9 * T);                                  // in fact exact
      EXPECT_DOUBLE_EQ(cost(a, b, 0), c.time_s);
      EXPECT_NEAR(zermeloTime(b - a, w, V), T, 1e-12 * T);
      ++cases;
    }
  }
  EXPECT_EQ(cases, 80);
}

TEST(TravelCost, AnUnholdableCrossCurrentIsDetected) {
  VehicleOptions o;
  o.speed_mps = 1.0;
  const UniformCurrent across{Vec3(0, 1.1, 0)};
  const SegmentCost c =
      TravelCost<UniformCurrent>(across, o).segment(Vec3::Zero(), Vec3(100, 0, 0), 0);
  EXPECT_EQ(c.fault, SegmentFault::kUnholdable);
  EXPECT_FALSE(
      std::isfinite(TravelCost<UniformCurrent>(across, o)(Vec3::Zero(), Vec3(100, 0, 0), 0)));
  // a vortex stronger than the vehicle: a track through its ring of peak speed is not holdable,
  // one far outside is
  const RankineVortex vortex{Vec3::Zero(), 100, 2.0};
  const TravelCost<RankineVortex> cv(vortex, o);
  EXPECT_EQ(cv.segment(Vec3(-300, 100, 0), Vec3(300, 100, 0), 0).fault, SegmentFault::kUnholdable);
  EXPECT_TRUE(cv.segment(Vec3(-300, 600, 0), Vec3(300, 600, 0), 0).feasible());
  // with the vortex: counter-clockwise, so y = +600 runs against it (westward current at the
  // top), y = -600 with it
  const double against = cv.segment(Vec3(-300, 600, 0), Vec3(300, 600, 0), 0).time_s;
  const double with = cv.segment(Vec3(-300, -600, 0), Vec3(300, -600, 0), 0).time_s;
  EXPECT_GT(against, 600 / 1.0);
  EXPECT_LT(with, 600 / 1.0);
}

/// Reference time of a straight segment through a Rankine vortex: composite Simpson on 1/s with
/// n intervals on each piece between the crossings of the core's edge (where the speed has a
/// kink), so that every piece is smooth (shares no code with TravelCost; the ground speed's
/// formula is written out here).
double simpsonTime(const RankineVortex& f, const Vec3& a, const Vec3& b, double V, int n) {
  const Vec3 d = (b - a).normalized();
  const double L = (b - a).norm();
  auto g = [&](double l) {
    const Vec3 c = f.velocity(a + l * d, 0);
    return 1 / (c.dot(d) + std::sqrt(V * V - c.dot(c) + c.dot(d) * c.dot(d)));
  };
  // |a + l d - centre| = R: l² + 2 l (d·q) + |q|² - R² = 0, q = a - centre (horizontal)
  Vec3 q = a - f.centre;
  q.z() = 0;
  Vec3 dh = d;
  dh.z() = 0;
  std::vector<double> cuts = {0.0, L};
  const double A = dh.dot(dh), B = 2 * dh.dot(q), C = q.dot(q) - f.core_radius_m * f.core_radius_m;
  const double disc = B * B - 4 * A * C;
  if (A > 0 && disc > 0)
    for (double s : {-1.0, 1.0}) {
      const double l = (-B + s * std::sqrt(disc)) / (2 * A);
      if (l > 0 && l < L) cuts.push_back(l);
    }
  std::sort(cuts.begin(), cuts.end());
  double total = 0;
  for (std::size_t p = 1; p < cuts.size(); ++p) {
    const double l0 = cuts[p - 1], h = (cuts[p] - l0) / n;
    double s = g(l0) + g(cuts[p]);
    for (int i = 1; i < n; ++i) s += (i % 2 ? 4 : 2) * g(l0 + i * h);
    total += s * h / 3;
  }
  return total;
}

TEST(TravelCost, TheIntegrationErrorBoundHoldsOnTheRankineVortex) {
  const RankineVortex vortex{Vec3(50, -30, 0), 150, 0.9};
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-600, 600);
  for (double tol : {1e-5, 1e-7, 1e-9}) {
    VehicleOptions o;
    o.speed_mps = 1.2;
    o.time_tolerance = tol;
    const TravelCost<RankineVortex> cost(vortex, o);
    double worst = 0;
    int feasible = 0;
    for (int n = 0; n < 40; ++n) {
      const Vec3 a(u(rng), u(rng), 0), b(u(rng), u(rng), 0);
      const SegmentCost c = cost.segment(a, b, 0);
      if (!c.feasible()) continue;
      ++feasible;
      // the reference converged: two resolutions agree far below the tolerance tested
      const double ref = simpsonTime(vortex, a, b, 1.2, 20000);
      const double ref2 = simpsonTime(vortex, a, b, 1.2, 10000);
      ASSERT_LT(std::abs(ref - ref2), 1e-2 * tol * ref);
      EXPECT_LE(std::abs(c.time_s - ref), tol * ref) << "tol " << tol << " segment " << n;
      worst = std::max(worst, std::abs(c.time_s - ref) / ref);
    }
    EXPECT_GE(feasible, 30);
    std::printf("tolerance %.0e: worst relative error %.2e over %d segments\n", tol, worst,
                feasible);
  }
}

/// A field that counts its samples; `steady` false makes TravelCost integrate it as a
/// time-varying one (the RK4 path) although its velocities do not depend on time.
template <class F>
struct Counted {
  const F* f;
  bool is_steady;
  long long* samples;
  Vec3 velocity(const Vec3& p, double t) const {
    ++*samples;
    return f->velocity(p, t);
  }
  bool steady() const { return is_steady; }
  CurrentBounds bounds() const { return f->bounds(); }
  double maxSpeed() const { return f->maxSpeed(); }
  double cellSize() const { return f->cellSize(); }
};

TEST(TravelCost, SteadyQuadratureMatchesRk4AtFewerSamples) {
  // a steady field's time is a plain quadrature (adaptive Simpson with Richardson): the same
  // error estimate and step control as RK4's step doubling, at 4 samples a step instead of 10
  const RankineVortex vortex{Vec3(50, -30, 0), 150, 0.9};
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-600, 600);
  for (double tol : {1e-5, 1e-7, 1e-9}) {
    VehicleOptions o;
    o.speed_mps = 1.2;
    o.time_tolerance = tol;
    long long quadSamples = 0, rkSamples = 0, steps = 0;
    const Counted<RankineVortex> steadyField{&vortex, true, &quadSamples};
    const Counted<RankineVortex> asUnsteady{&vortex, false, &rkSamples};
    const TravelCost<Counted<RankineVortex>> quad(steadyField, o), rk(asUnsteady, o);
    int feasible = 0;
    for (int n = 0; n < 40; ++n) {
      const Vec3 a(u(rng), u(rng), 0), b(u(rng), u(rng), 0);
      const SegmentCost q = quad.fastest(a, b, 0), r = rk.fastest(a, b, 0);
      ASSERT_EQ(q.fault, r.fault) << "segment " << n;
      if (!q.feasible()) continue;
      ++feasible;
      steps += q.steps;
      // two error-controlled discretisations (their step sequences part where rounding moves a
      // sample): they agree within the sum of their estimates, far inside the tolerance
      EXPECT_LE(std::abs(q.time_s - r.time_s), q.error_s + r.error_s) << "segment " << n;
      EXPECT_LE(std::abs(q.time_s - r.time_s), 1e-2 * tol * r.time_s) << "segment " << n;
      EXPECT_LE(q.error_s, tol * q.time_s);
      // with the ends' samples given, the same segment bit for bit
      const long long counted = quadSamples;
      const SegmentCost g =
          quad.steadyAtSpeed(a, b, 0, o.speed_mps, vortex.velocity(a, 0), vortex.velocity(b, 0));
      EXPECT_EQ(g.time_s, q.time_s);
      EXPECT_EQ(g.steps, q.steps);
      quadSamples = counted;
    }
    EXPECT_GE(feasible, 30);
    // rejected steps cost samples too; kept steps alone bound the count from below
    EXPECT_LT(2 * quadSamples, rkSamples) << "tol " << tol;
    std::printf("tolerance %.0e: %lld steps, %lld samples (quadrature) vs %lld (RK4)\n", tol, steps,
                quadSamples, rkSamples);
  }
}

/// A gridded vortex with three depth levels and a vertical current: 100 m cells in x and y,
/// 50 m in z, the Rankine vortex's horizontal velocity scaled by depth and w = 0.1 sin(x / 300).
GridCurrents gridVortex(CurrentsOutside outside) {
  const RankineVortex vortex{Vec3(40, -20, 0), 180, 0.8};
  GridAxis x, y, z{{-100, -50, 0}}, t{{0}};
  for (double v = -600; v <= 600; v += 100) x.values.push_back(v), y.values.push_back(v);
  std::vector<float> u, v, w;
  for (double zz : z.values)
    for (double yy : y.values)
      for (double xx : x.values) {
        const Vec3 c = vortex.velocity(Vec3(xx, yy, 0), 0) * (1 + zz / 400);
        u.push_back(float(c.x()));
        v.push_back(float(c.y()));
        w.push_back(float(0.1 * std::sin(xx / 300)));
      }
  return GridCurrents(x, y, z, t, u, v, w, outside);
}

/// The time along a -> b through a gridded field, written apart from the planner's: the
/// segment cut wherever it crosses a grid value of any axis (found by scanning every value),
/// composite Simpson with n intervals on each part, field.velocity at every point.
double gridSimpsonTime(const GridCurrents& f, const Vec3& a, const Vec3& b, double V, int n) {
  const double L = (b - a).norm();
  const Vec3 d = (b - a) / L;
  std::vector<double> cuts = {0.0, L};
  const GridAxis* axes[3] = {&f.xAxis(), &f.yAxis(), &f.zAxis()};
  for (int k = 0; k < 3; ++k)
    for (double g : axes[k]->values)
      if (d[k] != 0) {
        const double l = (g - a[k]) / d[k];
        if (l > 0 && l < L) cuts.push_back(l);
      }
  std::sort(cuts.begin(), cuts.end());
  auto g = [&](double l) {
    Vec3 c = f.velocity(a + l * d, 0);
    if (!c.allFinite()) c = Vec3::Zero();
    return 1 / (c.dot(d) + std::sqrt(V * V - c.dot(c) + c.dot(d) * c.dot(d)));
  };
  // 3-point Gauss–Legendre on n intervals of each part: no sample on a cut, where rounding
  // could put it across the grid's edge (outside = zero is a jump there)
  const double r = std::sqrt(0.6);
  double total = 0;
  for (std::size_t p = 1; p < cuts.size(); ++p) {
    const double l0 = cuts[p - 1], h = (cuts[p] - l0) / n;
    for (int i = 0; i < n; ++i) {
      const double m = l0 + (i + 0.5) * h, q = 0.5 * h * r;
      total += h * (5 * g(m - q) + 8 * g(m) + 5 * g(m + q)) / 18;
    }
  }
  return total;
}

/// A gridded field hidden behind the plain field concept: its segments are not cut at its
/// cells (no CellLine), the quarter-cell steps of any field.
struct Uncut {
  const GridCurrents* f;
  Vec3 velocity(const Vec3& p, double t) const { return f->velocity(p, t); }
  bool steady() const { return f->steady(); }
  CurrentBounds bounds() const { return f->bounds(); }
  double maxSpeed() const { return f->maxSpeed(); }
  double cellSize() const { return f->cellSize(); }
};

TEST(TravelCost, AGriddedFieldIsIntegratedCellByCellWithinTheStatedBound) {
  // GridCurrents cuts a segment at its cells (CellLine: inside a cell the trilinear field is a
  // polynomial along the segment, so no step straddles the interpolation's kink): the stated
  // bound holds on segments across many cells, along grid lines, from grid lines, through
  // corners and out of the grid (outside = zero), against an independent fine quadrature
  const GridCurrents field = gridVortex(CurrentsOutside::kZero);
  static_assert(HasCellLines<GridCurrents>::value && !HasCellLines<Uncut>::value, "the hook");
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-650, 650), zz(-100, 0);
  std::vector<std::pair<Vec3, Vec3>> segs = {
      {Vec3(-300, 0, -50), Vec3(300, 0, -50)},       // along grid lines (x, and z)
      {Vec3(-300, 0, -50), Vec3(300, 300, -50)},     // from a grid line, through corners
      {Vec3(-250, -250, -75), Vec3(250, 250, -75)},  // through cell corners
      {Vec3(-500, 100, -100), Vec3(-500, 500, 0)},   // along x = -500, up
      {Vec3(-700, 50, -20), Vec3(700, 80, -30)},     // leaves the grid at both ends (zero)
      {Vec3(100, 100, 0), Vec3(100, 100, -100)}};    // vertical, on a grid corner
  for (int n = 0; n < 40; ++n)
    segs.push_back({Vec3(u(rng), u(rng), zz(rng)), Vec3(u(rng), u(rng), zz(rng))});
  for (double tol : {1e-5, 1e-7, 1e-9}) {
    VehicleOptions o;
    o.speed_mps = 1.3;
    o.time_tolerance = tol;
    o.unknown_current = UnknownCurrent::kZero;
    const TravelCost<GridCurrents> cost(field, o);
    double worst = 0;
    int feasible = 0;
    for (std::size_t n = 0; n < segs.size(); ++n) {
      const auto& [a, b] = segs[n];
      const SegmentCost c = cost.segment(a, b, 0);
      if (!c.feasible()) continue;
      ++feasible;
      const double ref = gridSimpsonTime(field, a, b, 1.3, 2000);
      ASSERT_LT(std::abs(ref - gridSimpsonTime(field, a, b, 1.3, 1000)), 1e-2 * tol * ref)
          << "segment " << n;
      EXPECT_LE(std::abs(c.time_s - ref), tol * ref) << "tol " << tol << " segment " << n;
      // the ends' samples given (the lattice's shared node samples): the same time
      const SegmentCost s =
          cost.steadyAtSpeed(a, b, 0, 1.3, field.velocity(a, 0), field.velocity(b, 0));
      EXPECT_NEAR(s.time_s, c.time_s, 1e-12 * c.time_s);
      worst = std::max(worst, std::abs(c.time_s - ref) / ref);
    }
    EXPECT_GE(feasible, 40);
    std::printf("tolerance %.0e: worst relative error %.2e over %d segments\n", tol, worst,
                feasible);
  }
}

TEST(TravelCost, CellByCellTakesFewerStepsThanQuarterCellsAcrossTheKinks) {
  // the same segments through the same grid without the cut (Uncut): a step that straddles a
  // cell's edge meets the integrand's kink, where the step-doubling estimate converges slowly
  // and is not a bound: the plain path takes more steps and errs more
  const GridCurrents field = gridVortex(CurrentsOutside::kError);
  const Uncut plain{&field};
  VehicleOptions o;
  o.speed_mps = 1.3;
  const TravelCost<GridCurrents> cut(field, o);
  const TravelCost<Uncut> uncut(plain, o);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-590, 590), zz(-100, 0);
  long long cutSteps = 0, uncutSteps = 0;
  double cutWorst = 0, uncutWorst = 0;
  for (int n = 0; n < 100; ++n) {
    const Vec3 a(u(rng), u(rng), zz(rng)), b(u(rng), u(rng), zz(rng));
    const SegmentCost x = cut.segment(a, b, 0), y = uncut.segment(a, b, 0);
    ASSERT_TRUE(x.feasible() && y.feasible());
    const double ref = gridSimpsonTime(field, a, b, 1.3, 1000);
    cutWorst = std::max(cutWorst, std::abs(x.time_s - ref) / ref);
    uncutWorst = std::max(uncutWorst, std::abs(y.time_s - ref) / ref);
    cutSteps += x.steps;
    uncutSteps += y.steps;
  }
  EXPECT_LE(cutWorst, o.time_tolerance);
  EXPECT_LT(2 * cutSteps, uncutSteps);
  std::printf("steps: %lld cut at cells, %lld not; worst relative error %.1e and %.1e\n", cutSteps,
              uncutSteps, cutWorst, uncutWorst);
}

TEST(TravelCost, CellByCellKeepsTheFillValueRules) {
  // a cell with a fill value is sampled as velocity() samples it: a segment along the grid line
  // whose other side is a fill cell (weights 0 there) is known, one into the cell is not
  GridAxis x{{0, 100, 200}}, y{{0, 100, 200}}, z{{0}}, t{{0}};
  std::vector<float> u(9, 0.2f), v(9, 0.f);
  u[8] = NAN;  // (i 2, j 2): the cell (1, 1) has no information
  const GridCurrents g(x, y, z, t, u, v, {});
  VehicleOptions o;
  const TravelCost<GridCurrents> cost(g, o);
  const SegmentCost along = cost.segment(Vec3(10, 100, 0), Vec3(190, 100, 0), 0);
  ASSERT_TRUE(along.feasible());
  EXPECT_NEAR(along.time_s, 180 / (1.5 + double(0.2f)), 1e-9);
  EXPECT_EQ(cost.segment(Vec3(10, 100, 0), Vec3(190, 150, 0), 0).fault, SegmentFault::kUnknown);
  EXPECT_EQ(cost.segment(Vec3(150, 150, 0), Vec3(190, 190, 0), 0).fault, SegmentFault::kUnknown);
}

TEST(TravelCost, SteadyQuadratureIsZermeloInAUniformCurrentAtOneStep) {
  // the integrand is constant: one step, its estimate 0, the closed form to rounding
  const double V = 1.5;
  for (double k : {0.2, 0.6, 0.95}) {
    const UniformCurrent w{Vec3(k * V * 0.6, -k * V * 0.8, 0)};
    long long samples = 0;
    const Counted<UniformCurrent> f{&w, true, &samples};
    VehicleOptions o;
    o.speed_mps = V;
    const TravelCost<Counted<UniformCurrent>> cost(f, o);
    for (const Vec3& b : {Vec3(300, 0, 0), Vec3(-120, 250, 40), Vec3(0, -400, 0)}) {
      samples = 0;
      const SegmentCost c = cost.fastest(Vec3::Zero(), b, 0);
      ASSERT_TRUE(c.feasible());
      const double T = zermelo(b, w.velocity(Vec3::Zero(), 0), V);
      EXPECT_NEAR(c.time_s, T, 1e-13 * T);
      EXPECT_EQ(c.steps, 1);
      EXPECT_EQ(samples, 5);  // ends, midpoint, quarters
    }
  }
}

TEST(TravelCost, TimeVaryingFieldsAreEvaluatedWhenTheVehicleIsThere) {
  // along the axis of a tidal current, x(t) = V t - (A/w)(cos(w t) - 1): the arrival time solves
  // x(T) = L, found here by bisection
  TidalCurrent tide;
  tide.amplitude_mps = 0.8;
  tide.period_s = 1800;  // short, so that the current turns on the way
  const double V = 1.0, A = 0.8, w = 2 * kPi / 1800, L = 2500;
  for (double t0 : {0.0, 300.0, 1111.0}) {
    auto x = [&](double t) {
      return V * (t - t0) - (A / w) * (std::cos(w * t) - std::cos(w * t0));
    };
    double lo = 0, hi = 1e5;
    for (int i = 0; i < 200; ++i) (x(t0 + 0.5 * (lo + hi)) < L ? lo : hi) = 0.5 * (lo + hi);
    VehicleOptions o;
    o.speed_mps = V;
    const SegmentCost c =
        TravelCost<TidalCurrent>(tide, o).segment(Vec3::Zero(), Vec3(L, 0, 0), t0);
    ASSERT_TRUE(c.feasible());
    EXPECT_NEAR(c.time_s, lo, 1e-6 * lo) << t0;
    EXPECT_GT(std::abs(c.time_s - L / V), 10);  // the current mattered
  }
}

TEST(TravelCost, EnergyPicksTheWaterSpeedOfLeastEnergy) {
  VehicleOptions o;
  o.speed_mps = 1.5;
  o.speed_min_mps = 0.5;
  o.objective = Objective::kEnergy;
  o.hotel_power_w = 20;
  o.drag_coefficient = 10;
  // still water: E(v) = (H + k v^3) L / v, least at v = (H / 2k)^(1/3) = 1 m/s
  const UniformCurrent still;
  const TravelCost<UniformCurrent> cost(still, o);
  const SegmentCost c = cost.segment(Vec3::Zero(), Vec3(1000, 0, 0), 0);
  EXPECT_NEAR(c.water_speed_mps, 1.0, 2e-4);
  EXPECT_NEAR(c.energy_j, 30 * 1000, 1e-3);
  // against a current: a dense scan of the speeds finds nothing better
  for (const Vec3& w : {Vec3(-0.4, 0.2, 0), Vec3(0.6, 0, 0), Vec3(0, 0.45, 0)}) {
    const UniformCurrent f{w};
    const TravelCost<UniformCurrent> cw(f, o);
    const SegmentCost best = cw.segment(Vec3::Zero(), Vec3(800, 300, 0), 0);
    ASSERT_TRUE(best.feasible());
    double scan = INFINITY;
    for (int i = 0; i <= 2000; ++i) {
      const SegmentCost s = cw.atSpeed(Vec3::Zero(), Vec3(800, 300, 0), 0, 0.5 + i * 1e-3 / 2);
      if (s.feasible()) scan = std::min(scan, s.energy_j);
    }
    EXPECT_LE(best.energy_j, scan * (1 + 1e-7));  // the speed to 1e-4 V: E to ~1e-8
    EXPECT_LE(best.energy_j, cw.atSpeed(Vec3::Zero(), Vec3(800, 300, 0), 0, 1.5).energy_j);
  }
  // a cross current the slowest speed cannot hold: the search stays among holdable speeds
  const UniformCurrent cross{Vec3(0, 0.9, 0)};
  const SegmentCost x =
      TravelCost<UniformCurrent>(cross, o).segment(Vec3::Zero(), Vec3(500, 0, 0), 0);
  ASSERT_TRUE(x.feasible());
  EXPECT_GT(x.water_speed_mps, 0.9);
}

TEST(TravelCost, UnknownCurrentIsInfeasibleUnlessTakenAsStillWater) {
  GridAxis x{{0, 100, 200}}, y{{0, 100}}, z{{0}}, t{{0}};
  std::vector<float> u(6, 0.1f), v(6, 0.f);
  u[4] = NAN;  // (i 1, j 1)
  const GridCurrents g(x, y, z, t, u, v, {});
  VehicleOptions o;
  const Vec3 a(10, 90, 0), b(190, 90, 0), c(10, 5, 0), d(190, 5, 0);
  EXPECT_EQ(TravelCost<GridCurrents>(g, o).segment(a, b, 0).fault, SegmentFault::kUnknown);
  o.unknown_current = UnknownCurrent::kZero;
  const SegmentCost z0 = TravelCost<GridCurrents>(g, o).segment(a, b, 0);
  EXPECT_TRUE(z0.feasible());
  EXPECT_TRUE(z0.zeroed_unknown);
  // and a segment that never meets it is untouched
  const SegmentCost far =
      TravelCost<GridCurrents>(g, o).segment(Vec3(10, 0, 0), Vec3(190, 0, 0), 0);
  EXPECT_FALSE(far.zeroed_unknown);
  EXPECT_NEAR(far.time_s, 180 / 1.6, 1e-4);
  (void)c;
  (void)d;
}

TEST(TravelCost, OptionsAreValidatedNamingTheField) {
  VehicleOptions o;
  o.speed_min_mps = 2;
  try {
    o.validate();
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("speed_min_mps = 2"), std::string::npos) << e.what();
  }
  VehicleOptions z;
  z.speed_mps = 0;
  EXPECT_THROW(z.validate(), InvalidInput);
  VehicleOptions a;
  EXPECT_EQ(a.effective(false), Objective::kLength);
  EXPECT_EQ(a.effective(true), Objective::kTime);
  a.objective = Objective::kLength;
  EXPECT_EQ(a.effective(true), Objective::kLength);
}

}  // namespace
