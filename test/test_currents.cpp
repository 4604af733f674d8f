// Current fields (issue 21 item 1): the analytic fields' defining properties, the gridded field's
// interpolation, fill values and bounds, and the coverage check of a lattice.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "iaco3d/maps/currents.hpp"

namespace {
using namespace iaco3d;

constexpr double kPi = 3.14159265358979323846;

TEST(Currents, UniformIsTheSameEverywhereAndAlways) {
  const UniformCurrent f{Vec3(0.3, -0.4, 0)};
  EXPECT_EQ(f.velocity(Vec3(1e5, -3, -40), 1e6), Vec3(0.3, -0.4, 0));
  EXPECT_TRUE(f.steady());
  EXPECT_DOUBLE_EQ(f.maxSpeed(), 0.5);
  EXPECT_TRUE(f.bounds().containsPoint(Vec3(1e30, -1e30, 0)));
}

TEST(Currents, RankineVortexIsSolidBodyInsideAndIrrotationalOutside) {
  const RankineVortex f{Vec3(100, 200, 0), 50, 0.8};
  for (double r : {10.0, 25.0, 50.0, 100.0, 400.0})
    for (double a : {0.0, 1.0, 2.5, 4.0}) {
      const Vec3 off(r * std::cos(a), r * std::sin(a), 0);
      const Vec3 c = f.velocity(Vec3(100, 200, -7) + off, 0);
      const double expect = r <= 50 ? 0.8 * r / 50 : 0.8 * 50 / r;
      EXPECT_NEAR(c.norm(), expect, 1e-12) << r;
      EXPECT_NEAR(c.dot(off), 0, 1e-9);                 // tangential
      EXPECT_GT(off.x() * c.y() - off.y() * c.x(), 0);  // counter-clockwise for peak > 0
      EXPECT_LE(c.norm(), f.maxSpeed() + 1e-15);        // the bound holds
    }
  EXPECT_EQ(f.velocity(Vec3(100, 200, 0), 0), Vec3::Zero());
}

/// Divergence by central differences.
template <class F>
double divergence(const F& f, const Vec3& p, double t, double h) {
  const Vec3 ex = Vec3::UnitX() * h, ey = Vec3::UnitY() * h;
  return (f.velocity(p + ex, t).x() - f.velocity(p - ex, t).x() + f.velocity(p + ey, t).y() -
          f.velocity(p - ey, t).y()) /
         (2 * h);
}

TEST(Currents, DoubleGyreIsDivergenceFreeWithNoFlowThroughItsWalls) {
  for (const bool unsteady : {false, true}) {
    const DoubleGyre g = DoubleGyre::shadden2005(1000, 0.5, unsteady);
    EXPECT_EQ(g.steady(), !unsteady);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> ux(0, 2000), uy(0, 1000), ut(0, 2e4);
    double peak = 0;
    for (int n = 0; n < 500; ++n) {
      const Vec3 p(ux(rng), uy(rng), -5);
      const double t = ut(rng);
      EXPECT_NEAR(divergence(g, p, t, 1e-2), 0, 1e-7);
      peak = std::max(peak, g.velocity(p, t).norm());
      // walls: u = 0 on x = 0 and x = 2L, v = 0 on y = 0 and y = L
      EXPECT_NEAR(g.velocity(Vec3(0, p.y(), 0), t).x(), 0, 1e-12);
      EXPECT_NEAR(g.velocity(Vec3(2000, p.y(), 0), t).x(), 0, 1e-12);
      EXPECT_NEAR(g.velocity(Vec3(p.x(), 0, 0), t).y(), 0, 1e-12);
      EXPECT_NEAR(g.velocity(Vec3(p.x(), 1000, 0), t).y(), 0, 1e-12);
    }
    EXPECT_LE(peak, g.maxSpeed());
    EXPECT_GT(peak, 0.4);
  }
  // the steady gyres: clockwise-in-left / counter-clockwise-in-right cells, peak U at the centre
  // line's ends; the paper's period is 10 units of πA L / U seconds
  const DoubleGyre s = DoubleGyre::shadden2005(1000, 0.5, false);
  EXPECT_NEAR(s.velocity(Vec3(500, 0, 0), 0).x(), -0.5, 1e-12);
  EXPECT_NEAR(s.velocity(Vec3(500, 1000, 0), 0).x(), 0.5, 1e-12);
  const DoubleGyre u = DoubleGyre::shadden2005(1000, 0.5, true);
  EXPECT_NEAR(2 * kPi / u.omega_rad_s, 10 * kPi * 0.1 * 1000 / 0.5, 1e-9);
  // periodic in time
  const Vec3 p(700, 300, 0);
  EXPECT_NEAR((u.velocity(p, 1234) - u.velocity(p, 1234 + 2 * kPi / u.omega_rad_s)).norm(), 0,
              1e-12);
}

TEST(Currents, TidalCurrentIsSinusoidalAlongItsAxis) {
  TidalCurrent f;
  f.axis = Vec3(3, 4, 0);
  f.amplitude_mps = 1.5;
  f.mean_mps = 0.1;
  EXPECT_FALSE(f.steady());
  EXPECT_NEAR((f.velocity(Vec3::Zero(), 44712 / 4.0) - Vec3(0.6, 0.8, 0) * 1.6).norm(), 0, 1e-12);
  EXPECT_NEAR((f.velocity(Vec3(9, 9, 9), 3 * 44712 / 4.0) - Vec3(0.6, 0.8, 0) * -1.4).norm(), 0,
              1e-12);
  EXPECT_NEAR(f.velocity(Vec3::Zero(), 44712).norm(), 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(f.maxSpeed(), 1.6);
}

/// A grid over x 0..400 (5 nodes), y 0..200 (3, irregular), z -30..0 (2), t 0, 3600, holding the
/// linear field c(p, t) = (a·p + α t, b·p, 0).
GridCurrents linearGrid(std::vector<std::size_t> fills = {}, CurrentsOutside o = {}) {
  GridAxis x{{0, 100, 200, 300, 400}}, y{{0, 50, 200}}, z{{-30, 0}}, t{{0, 3600}};
  std::vector<float> u, v, w;
  for (double tt : t.values)
    for (double zz : z.values)
      for (double yy : y.values)
        for (double xx : x.values) {
          u.push_back(float(1e-3 * xx - 2e-3 * yy + 1e-2 * zz + 1e-4 * tt));
          v.push_back(float(5e-4 * yy + 1e-3 * zz));
          w.push_back(0);
        }
  for (std::size_t i : fills) u[i] = NAN;
  return GridCurrents(x, y, z, t, u, v, w, o);
}

TEST(Currents, GridIsTrilinearInSpaceAndLinearInTime) {
  const GridCurrents g = linearGrid();
  EXPECT_FALSE(g.steady());
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ux(0, 400), uy(0, 200), uz(-30, 0), ut(0, 3600);
  for (int n = 0; n < 200; ++n) {
    const Vec3 p(ux(rng), uy(rng), uz(rng));
    const double t = ut(rng);
    const Vec3 c = g.velocity(p, t);
    // float samples: ~1e-7 relative
    EXPECT_NEAR(c.x(), 1e-3 * p.x() - 2e-3 * p.y() + 1e-2 * p.z() + 1e-4 * t, 2e-6);
    EXPECT_NEAR(c.y(), 5e-4 * p.y() + 1e-3 * p.z(), 2e-6);
  }
  EXPECT_NEAR(g.maxSpeed(), 0.4 + 0.36, 1e-6);  // u at (400, 0, 0, 3600), v = 0 there
  EXPECT_EQ(g.fillCount(), 0u);
  EXPECT_DOUBLE_EQ(g.cellSize(), 30);
}

TEST(Currents, FillValuesAreUnknownCurrentNotZero) {
  // sample (i 1, j 0, k 0, t 0) is a fill value
  const GridCurrents g = linearGrid({1});
  EXPECT_EQ(g.fillCount(), 1u);
  EXPECT_FALSE(knownCurrent(g.velocity(Vec3(50, 20, -20), 0)));     // a cell touching it
  EXPECT_FALSE(knownCurrent(g.velocity(Vec3(150, 20, -20), 100)));  // ... at a later time too
  EXPECT_TRUE(knownCurrent(g.velocity(Vec3(250, 20, -20), 0)));     // a cell beside it
  EXPECT_TRUE(knownCurrent(g.velocity(Vec3(50, 20, -20), 3600)));   // the next frame is known
  EXPECT_TRUE(knownCurrent(g.velocity(Vec3(50, 100, -20), 0)));     // the row above is known
}

TEST(Currents, OutsideTheGridIsUnknownOrStillWater) {
  const GridCurrents e = linearGrid();
  EXPECT_FALSE(knownCurrent(e.velocity(Vec3(401, 20, -20), 0)));
  EXPECT_FALSE(knownCurrent(e.velocity(Vec3(100, 20, -20), 3601)));
  const GridCurrents z = linearGrid({}, CurrentsOutside::kZero);
  EXPECT_EQ(z.velocity(Vec3(401, 20, -20), 0), Vec3::Zero());
  EXPECT_EQ(z.velocity(Vec3(100, 20, -31), 0), Vec3::Zero());
}

TEST(Currents, ALatticeReachingOutsideTheFieldIsRefusedUnlessOutsideIsZero) {
  const GridCurrents g = linearGrid();
  EXPECT_NO_THROW(
      requireCurrentCoverage(g, Vec3(0, 0, -30), Vec3(400, 200, 0), 0, 3600, CurrentsOutside{}));
  try {
    requireCurrentCoverage(g, Vec3(0, -10, -30), Vec3(400, 200, 0), 0, 0, CurrentsOutside{});
    FAIL();
  } catch (const InvalidInput& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("y -10 .. 200 m"), std::string::npos) << m;
    EXPECT_NE(m.find("covers y 0 .. 200 m"), std::string::npos) << m;
    EXPECT_NE(m.find("currents_outside = zero"), std::string::npos) << m;
  }
  EXPECT_THROW(
      requireCurrentCoverage(g, Vec3(0, 0, -30), Vec3(400, 200, 0), 0, 4000, CurrentsOutside{}),
      InvalidInput);
  EXPECT_NO_THROW(requireCurrentCoverage(g, Vec3(0, -10, -90), Vec3(900, 200, 0), 0, 4000,
                                         CurrentsOutside::kZero));
  EXPECT_NO_THROW(requireCurrentCoverage(UniformCurrent{}, Vec3::Constant(-1e9),
                                         Vec3::Constant(1e9), -1e9, 1e9, CurrentsOutside{}));
}

TEST(Currents, AGridWithInconsistentSamplesIsRefused) {
  GridAxis x{{0, 1}}, y{{0, 1}}, z{{0}}, t{{0}};
  EXPECT_THROW(GridCurrents(x, y, z, t, std::vector<float>(4), std::vector<float>(3), {}),
               MapError);
  EXPECT_THROW(
      GridCurrents(GridAxis{{0, 0}}, y, z, t, std::vector<float>(4), std::vector<float>(4), {}),
      MapError);
  std::vector<float> u(4, 0.f);
  u[2] = INFINITY;
  EXPECT_THROW(GridCurrents(x, y, z, t, u, std::vector<float>(4), {}), MapError);
  // a 2D steady field: unbounded in z and time
  const GridCurrents g(x, y, z, t, std::vector<float>(4, 0.5f), std::vector<float>(4), {});
  EXPECT_TRUE(g.steady());
  EXPECT_NEAR(g.velocity(Vec3(0.5, 0.5, -1e4), 1e9).x(), 0.5, 1e-7);
}

TEST(Currents, AxisLocateFindsTheCellOfEveryPoint) {
  // the evenly spaced guess is kept only when it holds x: any axis, the binary search's cell
  std::mt19937 rng(3);
  const std::vector<GridAxis> axes = {regularAxis(0, 100000, 500), regularAxis(-7.3, 11.9, 0.1),
                                      GridAxis{{0, 1, 2, 50, 51, 400, 1e4}},
                                      GridAxis{{-5, -4.999, 3}}};
  for (const GridAxis& a : axes) {
    std::uniform_real_distribution<double> u(a.values.front() - 1, a.values.back() + 1);
    std::vector<double> xs(a.values.begin(), a.values.end());
    for (int n = 0; n < 20000; ++n) xs.push_back(u(rng));
    for (double x : xs) {
      const auto [i, f] = a.locate(x);
      const std::size_t n = a.values.size();
      if (x <= a.values.front()) {
        EXPECT_EQ(i, 0u);
        EXPECT_EQ(f, 0.0);
      } else if (x >= a.values.back()) {
        EXPECT_EQ(i, n - 2);
        EXPECT_EQ(f, 1.0);
      } else {
        ASSERT_LT(i + 1, n);
        EXPECT_LE(a.values[i], x) << x;
        EXPECT_LT(x, a.values[i + 1]) << x;
        EXPECT_EQ(f, (x - a.values[i]) / (a.values[i + 1] - a.values[i]));
      }
    }
  }
}

}  // namespace
