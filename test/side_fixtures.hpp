// iaco3d tests and benchmarks — near-tie scenes for the best side of every obstacle (issue 23
// item 3): test/test_sides.cpp and bench/peers_sides.cpp. No gtest here.
#pragma once

#include <cmath>
#include <vector>

#include "iaco3d/iaco3d.hpp"

namespace iaco3d::side_fixtures {

/// A held-out near tie: a flat seabed at −150 m, 100 × 60 cells of 200 m (20 km × 12 km), with a
/// round bank (a Gaussian of height kAmp, σ = kSigma) centred `offset` metres north of the
/// crossing's midpoint (x = 10 km, y = kY); at 50 m clearance its top is a wall from the seabed to
/// the surface, narrower near the surface. Start and goal at −60 m, 19 km apart in x and `rise`
/// in y. With the bank north of the crossing the south side is the shorter; with a rise of
/// kTieRise the lattice's shortest paths on both sides have the same length (the lattice favours
/// headings of 0° and 45°, and the crossing's is 19°), and its tie-break takes the north side.
struct NearTieBank {
  static constexpr double kCell = 200, kSigma = 1500, kAmp = 140, kY = 6100, kX = 10000;
  BathymetryMap map;
  Lattice lattice;
  Vec3 start, goal;
  double offset;

  /// `riseM`: the goal lies that much north of the start (the crossing's midpoint stays at kY).
  explicit NearTieBank(double offsetM, double riseM = 0)
      : map(grid(offsetM), options()),
        lattice(Lattice::fromMap(map, map.defaultGeometry(11))),
        start(2.5 * kCell, kY - riseM / 2, -60),
        goal(97.5 * kCell, kY + riseM / 2, -60),
        offset(offsetM) {}
  static BathymetryGrid grid(double offsetM) {
    BathymetryGrid g;
    g.elevation = Eigen::ArrayXXd(100, 60);
    g.cell = kCell;
    for (int i = 0; i < 100; ++i)
      for (int j = 0; j < 60; ++j) {
        const double dx = (i + 0.5) * kCell - kX, dy = (j + 0.5) * kCell - (kY + offsetM);
        g.elevation(i, j) = -150 + kAmp * std::exp(-(dx * dx + dy * dy) / (2 * kSigma * kSigma));
      }
    return g;
  }
  static BathymetryOptions options() {
    BathymetryOptions o;
    o.clearance = 50;
    return o;
  }
  PlanRequest request(int runs = 1) const {
    return PlanRequest{Endpoint::at(start), Endpoint::at(goal), runs, nullptr};
  }
  /// The side a path passes the bank's centre on: +1 north, −1 south (y where it crosses x = kX).
  static int side(const std::vector<Vec3>& p, double centreY) {
    for (std::size_t n = 1; n < p.size(); ++n)
      if ((p[n - 1].x() - kX) * (p[n].x() - kX) <= 0) {
        const double t = (kX - p[n - 1].x()) / (p[n].x() - p[n - 1].x());
        return p[n - 1].y() + t * (p[n].y() - p[n - 1].y()) > centreY ? 1 : -1;
      }
    return 0;
  }
};

/// The crossing's rise [m] at which both sides tie on the lattice, and the test's bank offset.
constexpr double kTieRise = 6500, kTieOffset = 300;

/// The near-tie scenes of bench/peers_sides.cpp: (offset, rise) [m].
constexpr double kBankScenes[][2] = {{0, 0},          {300, 0},        {0, kTieRise},
                                     {300, kTieRise}, {700, kTieRise}, {1100, kTieRise}};

}  // namespace iaco3d::side_fixtures
