// Tests of the refinement's stages one by one (include/iaco3d/refine/*.hpp): the segment test,
// the shortcut DP and its long shortcuts, re-anchoring, corner relaxation, the fillet pieces,
// densification and its bound, the pitch window, and refinePath's termination and never-longer
// guarantees on analytic maps whose exact answers are known.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "fixtures.hpp"
#include "iaco3d/iaco3d.hpp"
#include "iaco3d/refine/refine.hpp"

namespace iaco3d {
namespace {

/// Open water with one obstacle: the slab x0 <= x <= x1, y < yTop (every z). Its segment check
/// is exact: the part of a segment over [x0, x1] is blocked when its lower y is below yTop.
struct SlabMap {
  double x0 = 4.9, x1 = 5.1, yTop = 3;
  mutable long long segmentChecks = 0;

  bool isFree(const Vec3& p) const { return !(p.x() >= x0 && p.x() <= x1 && p.y() < yTop); }
  bool isSegmentFree(const Vec3& a, const Vec3& b) const {
    ++segmentChecks;
    if (!isFree(a) || !isFree(b)) return false;
    const double dx = b.x() - a.x();
    if (dx == 0) return true;  // both ends free and x constant: never inside the slab
    const double ta = std::clamp((x0 - a.x()) / dx, 0.0, 1.0),
                 tb = std::clamp((x1 - a.x()) / dx, 0.0, 1.0);
    const double lo = std::min(ta, tb), hi = std::max(ta, tb);
    if (hi <= lo) return true;  // does not reach the slab's x range
    const double y0 = a.y() + lo * (b.y() - a.y()), y1 = a.y() + hi * (b.y() - a.y());
    return std::min(y0, y1) >= yTop;
  }
  std::string whyNotFree(const Vec3& p) const { return isFree(p) ? "" : "inside the slab"; }
};

/// No obstacle at all.
struct OpenWater {
  bool isFree(const Vec3&) const { return true; }
  bool isSegmentFree(const Vec3&, const Vec3&) const { return true; }
  std::string whyNotFree(const Vec3&) const { return ""; }
};

/// A lattice-like path from (0, 0, 0) to (10, 0, 0) in `n` equal steps along x that climbs to
/// y = 4 around the slab and back, with a deterministic wiggle in y and z of 0.2.
std::vector<Vec3> zigzagAroundTheSlab(int n) {
  std::vector<Vec3> p;
  for (int i = 0; i <= n; ++i) {
    const double x = 10.0 * i / n, s = std::sin(kPi * x / 10);
    const double wiggle = i == 0 || i == n ? 0 : 0.2 * (test::unit(std::uint64_t(i)) - 0.5);
    p.emplace_back(x, 4.2 * std::sqrt(s) + wiggle, i == 0 || i == n ? 0 : wiggle);
  }
  return p;
}

/// The path meets the map and ends exactly where the input does.
template <class Map>
void expectValidOn(const Map& map, const std::vector<Vec3>& input, const RefinedPath& r) {
  ASSERT_TRUE(bool(r)) << r.message;
  EXPECT_EQ(r.positions.front(), input.front());
  EXPECT_EQ(r.positions.back(), input.back());
  for (std::size_t n = 0; n + 1 < r.positions.size(); ++n)
    EXPECT_TRUE(map.isSegmentFree(r.positions[n], r.positions[n + 1])) << "segment " << n;
  EXPECT_LE(r.length_m, polylineLength(input));
}

// --- the segment test --------------------------------------------------------------------------

TEST(RefineSegmentTest, HonoursThePitchLimitAndCountsMapChecks) {
  const OpenWater water;
  const Termination never;
  detail::SegmentTest<OpenWater> test(water, 45, never);
  EXPECT_TRUE(test(Vec3(0, 0, 0), Vec3(1, 0, 0.99)));
  EXPECT_FALSE(test(Vec3(0, 0, 0), Vec3(1, 0, 1.01)));  // 45.3 deg: refused before the map
  EXPECT_EQ(test.checks(), 1);
  EXPECT_FALSE(test.hasStopped());
}

TEST(RefineSegmentTest, AnswersBlockedOnceTheTerminationFires) {
  const OpenWater water;
  int polls = 0;
  const Termination stop([&polls] { return ++polls > 2; }, kInf);
  detail::SegmentTest<OpenWater> test(water, 90, stop);
  int free = 0;
  for (int n = 0; n < 100; ++n) free += test(Vec3(0, 0, 0), Vec3(1, 0, 0)) ? 1 : 0;
  EXPECT_TRUE(test.hasStopped());
  EXPECT_EQ(test.stopStatus(), Status::kCancelled);
  EXPECT_GT(free, 0);
  EXPECT_LT(free, 100);
  EXPECT_FALSE(test(Vec3(0, 0, 0), Vec3(1, 0, 0)));  // latched
}

// --- the shortcut DP ---------------------------------------------------------------------------

/// Exhaustive search: the shortest increasing chain 0 → m−1 over links valid(i, j) with
/// station[j] − station[i] in 1 .. window.
double bruteForceChain(const std::vector<Vec3>& pts, const std::vector<int>& station,
                       const std::function<bool(int, int)>& valid, int window) {
  const int m = int(pts.size());
  double best = std::numeric_limits<double>::infinity();
  for (unsigned mask = 0; mask < (1u << (m - 2)); ++mask) {
    std::vector<int> chain{0};
    for (int k = 1; k + 1 < m; ++k)
      if (mask & (1u << (k - 1))) chain.push_back(k);
    chain.push_back(m - 1);
    double L = 0;
    bool ok = true;
    for (std::size_t n = 1; n < chain.size() && ok; ++n) {
      const int i = chain[n - 1], j = chain[n];
      ok = station[j] > station[i] && station[j] - station[i] <= window && valid(i, j);
      L += (pts[j] - pts[i]).norm();
    }
    if (ok) best = std::min(best, L);
  }
  return best;
}

TEST(RefineVisibility, TheChainIsTheShortestOverTheVisibleLinks) {
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const int m = 11;
    std::vector<Vec3> pts;
    std::vector<int> station;
    for (int k = 0; k < m; ++k) {
      pts.emplace_back(k, 3 * test::unit(seed * 100 + k), 3 * test::unit(seed * 200 + k));
      station.push_back(k == 0 ? 0 : k == m - 1 ? m : k - (k % 3 == 0 ? 1 : 0));
    }
    std::sort(station.begin(), station.end());
    const auto valid = [&](int i, int j) {
      return j == i + 1 || test::unit(seed * 1000 + std::uint64_t(i * m + j)) < 0.4;
    };
    for (int window : {2, 4, 100}) {
      const std::vector<int> chain = detail::shortestVisibleChain(pts, station, valid, window);
      const double best = bruteForceChain(pts, station, valid, window);
      if (!std::isfinite(best)) {
        EXPECT_TRUE(chain.empty()) << "seed " << seed;
        continue;
      }
      ASSERT_FALSE(chain.empty()) << "seed " << seed << " window " << window;
      double L = 0;
      for (std::size_t n = 1; n < chain.size(); ++n) {
        EXPECT_LE(station[chain[n]] - station[chain[n - 1]], window);
        EXPECT_TRUE(valid(chain[n - 1], chain[n]));
        L += (pts[chain[n]] - pts[chain[n - 1]]).norm();
      }
      EXPECT_NEAR(L, best, 1e-12 * best) << "seed " << seed << " window " << window;
    }
  }
}

TEST(RefineVisibility, NoVisibleChainIsAnEmptyChain) {
  const std::vector<Vec3> pts{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)};
  EXPECT_TRUE(detail::shortestVisibleChain(pts, {0, 1, 2}, [](int, int) { return false; }).empty());
}

TEST(RefineVisibility, CoarsenShrinksAFreeStretchOfAnyLengthToOneSegment) {
  const OpenWater water;
  const Termination never;
  detail::SegmentTest<OpenWater> test(water, 90, never);
  std::vector<Vec3> zigzag;
  for (int i = 0; i <= 2000; ++i) zigzag.emplace_back(i, i % 2, 0);  // 60 times the DP's window
  const std::vector<Vec3> out = detail::coarsen(zigzag, test);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out.front(), zigzag.front());
  EXPECT_EQ(out.back(), zigzag.back());
  EXPECT_LT(test.checks(), 20 * 2000) << "coarsening rescans the chain";
}

TEST(RefineVisibility, CoarsenAndReanchorNeverLengthenAndStayFree) {
  const SlabMap slab;
  const Termination never;
  for (int n : {20, 200}) {
    detail::SegmentTest<SlabMap> test(slab, 90, never);
    const std::vector<Vec3> path = zigzagAroundTheSlab(n);
    const std::vector<Vec3> coarse = detail::coarsen(path, test);
    EXPECT_LE(polylineLength(coarse), polylineLength(path));
    int rounds = 0;
    const std::vector<Vec3> anchored = detail::reanchor(coarse, RefineOptions{}, test, rounds);
    EXPECT_LE(polylineLength(anchored), polylineLength(coarse));
    EXPECT_GE(rounds, 1);
    for (const auto* p : {&coarse, &anchored})
      for (std::size_t k = 0; k + 1 < p->size(); ++k)
        EXPECT_TRUE(slab.isSegmentFree((*p)[k], (*p)[k + 1])) << n << " points, segment " << k;
  }
}

// --- corner relaxation ---------------------------------------------------------------------------

TEST(RefineRelax, AFreeCornerSlidesOntoItsChord) {
  const OpenWater water;
  const Termination never;
  detail::SegmentTest<OpenWater> test(water, 90, never);
  const Vec3 a(0, 0, 0), b(10, 0, 0);
  Vec3 v(5, 2, 1);
  ASSERT_TRUE(detail::slideTowardsChord(a, v, b, test));
  EXPECT_NEAR((v - Vec3(5, 0, 0)).norm(), 0, 1e-12);
}

TEST(RefineRelax, ACornerBlockedTowardsItsChordSettlesOnTheObstacleEdge) {
  // The slab's top edge at (5, 3): the shortest path from (0, 0) to (10, 0) bends around it.
  const SlabMap slab;
  const Termination never;
  detail::SegmentTest<SlabMap> test(slab, 90, never);
  const std::vector<Vec3> start{Vec3(0, 0, 0), Vec3(4, 5, 0), Vec3(10, 0, 0)};
  RefineOptions ro;
  ro.relax_sweeps = 50;
  const std::vector<Vec3> out = detail::relaxCorners(start, ro, test);
  ASSERT_EQ(out.size(), 3u);
  const double best = Vec3(4.9, 3, 0).norm() + (Vec3(10, 0, 0) - Vec3(5.1, 3, 0)).norm() + 0.2;
  EXPECT_LT(polylineLength(out), polylineLength(start));
  // A single corner cannot take both edges of the slab's top: within 2 % of the two-corner path.
  EXPECT_LE(polylineLength(out), best * 1.02) << detail::str(out[1]);
  EXPECT_TRUE(slab.isSegmentFree(out[0], out[1]) && slab.isSegmentFree(out[1], out[2]));
}

// --- fillets -----------------------------------------------------------------------------------

TEST(RefineFillet, ARightAngleBecomesAnArcOfTheRadius) {
  const std::vector<Vec3> p{Vec3(0, 0, 0), Vec3(100, 0, 0), Vec3(100, 100, 10)};
  const detail::Fillet f = detail::filletCorners(p, 20, 5 * kPi / 180);
  ASSERT_TRUE(f.ok) << f.why;
  EXPECT_EQ(f.points.front(), p.front());
  EXPECT_EQ(f.points.back(), p.back());
  // Tangent points 20 m before and after the corner, centre at (80, 20).
  EXPECT_NEAR((f.points[1] - Vec3(80, 0, 0)).norm(), 0, 1e-9);
  EXPECT_NEAR((f.points[f.points.size() - 2].head<2>() - Eigen::Vector2d(100, 20)).norm(), 0, 1e-9);
  for (std::size_t k = 1; k + 1 < f.points.size(); ++k) {
    EXPECT_NEAR((f.points[k].head<2>() - Eigen::Vector2d(80, 20)).norm(), 20, 1e-9) << k;
    EXPECT_EQ(f.owner[k], 1);
  }
  EXPECT_EQ(f.points.size(), 2u + 19u);  // 90 deg in steps of 5 deg: 18 pieces, 19 points
}

TEST(RefineFillet, ASegmentTooShortForBothArcsIsNamed) {
  const std::vector<Vec3> p{Vec3(0, 0, 0), Vec3(100, 0, 0), Vec3(100, 10, 0), Vec3(0, 10, 0)};
  const detail::Fillet f = detail::filletCorners(p, 20, 0.1);
  EXPECT_FALSE(f.ok);
  EXPECT_EQ(f.shortSegment, 1);
  EXPECT_NE(f.why.find("too short for turns of radius 20 m"), std::string::npos) << f.why;
  const detail::Fillet back =
      detail::filletCorners({Vec3(0, 0, 0), Vec3(10, 0, 0), Vec3(0, 0, 0)}, 5, 0.1);
  EXPECT_FALSE(back.ok);
  EXPECT_NE(back.why.find("reverses its heading"), std::string::npos) << back.why;
}

TEST(RefineFillet, ArcsThatFitAreKeptWhenTheyMakeATautInputLonger) {
  // Issue 23: the input is already taut, wrapping the slab's two top corners; arcs of 1 m
  // cannot cut those corners, so any path within the turning limit is longer than the input.
  // It used to be dropped ("the turns of radius 1 m make the path longer than the input
  // path") and the request answered limits_unmet although a valid arc path was found.
  const SlabMap slab;
  const std::vector<Vec3> taut{Vec3(0, 0, 0), Vec3(4.9, 3, 0), Vec3(5.1, 3, 0), Vec3(10, 0, 0)};
  RefineOptions ro;
  ro.min_turn_radius_m = 1;
  const RefinedPath r = refinePath(slab, taut, ro);
  ASSERT_TRUE(bool(r)) << r.message;
  EXPECT_EQ(r.status, Status::kSuccess) << r.message;
  EXPECT_EQ(r.positions.front(), taut.front());
  EXPECT_EQ(r.positions.back(), taut.back());
  EXPECT_GT(r.length_m, polylineLength(taut)) << "no path within the limit is shorter";
  EXPECT_LT(r.length_m, polylineLength(taut) + 1) << "but only the arcs' detour longer";
  for (std::size_t n = 0; n + 1 < r.positions.size(); ++n)
    EXPECT_TRUE(slab.isSegmentFree(r.positions[n], r.positions[n + 1])) << "segment " << n;
  for (std::size_t n = 1; n + 1 < r.positions.size(); ++n)
    EXPECT_GE(turnRadius(r.positions[n - 1], r.positions[n], r.positions[n + 1]), 1 - 1e-6)
        << "point " << n;
}

TEST(RefineFillet, TwoCloseCornersTurningTheSameWayMergeWhereTheirOuterEdgesMeet) {
  const OpenWater water;
  const Termination never;
  detail::SegmentTest<OpenWater> test(water, 90, never);
  std::vector<Vec3> p{Vec3(0, 0, 0), Vec3(10, 0, 0), Vec3(12, 2, 2), Vec3(12, 12, 2)};
  ASSERT_TRUE(detail::mergeCloseCorners(p, 1, test));
  ASSERT_EQ(p.size(), 3u);
  EXPECT_NEAR((p[1].head<2>() - Eigen::Vector2d(12, 0)).norm(), 0, 1e-12);
  EXPECT_GT(p[1].z(), 0);  // between the two corners' heights
  EXPECT_LT(p[1].z(), 2);
  // Opposite turns (an S) do not merge.
  std::vector<Vec3> s{Vec3(0, 0, 0), Vec3(10, 0, 0), Vec3(12, 2, 0), Vec3(22, 2, 0)};
  EXPECT_FALSE(detail::mergeCloseCorners(s, 1, test));
}

TEST(RefineFillet, APushMovesTheCornerOutwardsAlongItsBisector) {
  const OpenWater water;
  const Termination never;
  detail::SegmentTest<OpenWater> test(water, 90, never);
  std::vector<Vec3> p{Vec3(0, 0, 0), Vec3(100, 0, 0), Vec3(100, 100, 0)};
  ASSERT_TRUE(detail::pushCornerOutwards(p, 1, 0, 20, test));
  // Away from the turn's inside, by the sagitta 20·(sec 45° − 1) along (1, −1)/√2.
  const double sag = 20 * (std::sqrt(2.0) - 1) + 1e-6;
  EXPECT_NEAR((p[1] - Vec3(100 + sag / std::sqrt(2.0), -sag / std::sqrt(2.0), 0)).norm(), 0, 1e-9);
}

// --- densification and its bound
// ------------------------------------------------------------------

TEST(RefineDensify, PiecesAreEqualAndBounded) {
  EXPECT_EQ(detail::densifyParts(10, 3), 4);
  EXPECT_EQ(detail::densifyParts(9, 3), 3);
  EXPECT_EQ(detail::densifyParts(0, 3), 1);
  const std::vector<Vec3> d = detail::densify({Vec3(0, 0, 0), Vec3(10, 0, 0)}, 3);
  ASSERT_EQ(d.size(), 5u);
  EXPECT_EQ(d.back(), Vec3(10, 0, 0));
  EXPECT_NEAR((d[1] - d[0]).norm(), 2.5, 1e-12);
  try {
    detail::densifyParts(28000, 1e-9);  // once an int overflow (UBSan) and a 28 km segment
    ADD_FAILURE() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("densify_spacing_m = 1e-09"), std::string::npos)
        << e.what();
  }
}

TEST(RefineDensify, ASpacingThatWouldMakeTooManyPointsIsRefusedBeforeAnyWork) {
  const std::vector<Vec3> path{Vec3(0, 0, 0), Vec3(14000, 0, 0), Vec3(28000, 0, 0)};
  const OpenWater water;
  for (double spacing : {1e-9, 0.001, 0.027}) {
    RefineOptions ro;
    ro.densify_spacing_m = spacing;
    try {
      refinePath(water, path, ro);
      ADD_FAILURE() << "expected InvalidInput for " << spacing;
    } catch (const InvalidInput& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("densify_spacing_m = " + detail::str(spacing)), std::string::npos) << m;
      EXPECT_NE(m.find("the 28000 m path"), std::string::npos) << m;
      EXPECT_NE(m.find("at least 0.028 m"), std::string::npos) << m;
    }
  }
  // At the allowed minimum the path gets its (bounded) points.
  RefineOptions ok;
  ok.densify_spacing_m = 0.028;
  const RefinedPath r = refinePath(water, path, ok);
  ASSERT_TRUE(bool(r)) << r.message;
  EXPECT_LE(double(r.positions.size()), kMaxDensifyPoints + 2);
  EXPECT_GE(double(r.positions.size()), kMaxDensifyPoints);
}

// --- the pitch window and the main axis ----------------------------------------------------------

TEST(RefinePitch, ThePitchWindowNeverWidensTheCallersWindow) {
  const BathymetryMap map(readEsriAscii(test::sourcePath("data/a_flat_shelf_21x21.asc")));
  const LatticeGeometry geo = map.defaultGeometry(11);
  const Index3 s(0, 10, 5), g(20, 4, 6);
  RefineOptions ro;
  ro.max_pitch_deg = 45;
  ASSERT_EQ(windowVerticalForPitch(geo, s, g, 45), kMaxWindow);  // the shelf is shallow
  SearchOptions so;
  so.window_vertical = 1;  // --window-vertical 1 --max-pitch-deg 45: once overwritten with 7
  applyPitchWindow(so, geo, s, g, ro);
  EXPECT_EQ(so.window_vertical, 1);
  // A pitch limit tighter than the caller's window narrows it.
  so.window_vertical = kMaxWindow;
  ro.max_pitch_deg = 0.2;
  const int derived = windowVerticalForPitch(geo, s, g, 0.2);
  ASSERT_LT(derived, kMaxWindow);
  applyPitchWindow(so, geo, s, g, ro);
  EXPECT_EQ(so.window_vertical, derived);
  // window_from_pitch off, or no pitch limit: the caller's window stays.
  so.window_vertical = 3;
  ro.window_from_pitch = false;
  applyPitchWindow(so, geo, s, g, ro);
  EXPECT_EQ(so.window_vertical, 3);
}

TEST(RefinePitch, TheMainAxisIsTheLongerOfXAndYAsInTheGraph) {
  EXPECT_EQ(mainAxis(Index3(0, 0, 0), Index3(5, 3, 0)), 0);
  EXPECT_EQ(mainAxis(Index3(0, 0, 0), Index3(3, -5, 0)), 1);
  EXPECT_EQ(mainAxis(Index3(4, 4, 0), Index3(0, 0, 9)), 0);  // a tie goes to x
  const BathymetryMap map(readEsriAscii(test::sourcePath("data/a_flat_shelf_21x21.asc")));
  const Lattice lattice = Lattice::fromMap(map, map.defaultGeometry(11));
  for (const auto& [s, g] : {std::pair{Index3(0, 10, 5), Index3(20, 4, 6)},
                             std::pair{Index3(10, 0, 5), Index3(4, 20, 6)},
                             std::pair{Index3(2, 2, 5), Index3(12, 12, 6)}}) {
    const SearchGraph graph(lattice, map, s, g, SearchOptions{});
    EXPECT_EQ(int(graph.axis()), mainAxis(s, g)) << detail::str(s) << " -> " << detail::str(g);
  }
}

// --- refinePath: termination ---------------------------------------------------------------------

TEST(RefineTermination, AStopThatFiresAtOnceReturnsAValidPathTimedOut) {
  const SlabMap slab;
  const std::vector<Vec3> path = zigzagAroundTheSlab(200);
  const RefinedPath r = refinePath(slab, path, RefineOptions{}, Termination(0.0));
  EXPECT_EQ(r.status, Status::kTimedOut);
  EXPECT_NE(r.message.find("timed out"), std::string::npos) << r.message;
  expectValidOn(slab, path, r);
}

TEST(RefineTermination, AStopMidwayReturnsTheBestValidPathSoFarCancelled) {
  const SlabMap slab;
  const std::vector<Vec3> path = zigzagAroundTheSlab(200);
  const RefinedPath full = refinePath(slab, path);
  ASSERT_EQ(full.status, Status::kSuccess);
  for (int after : {1, 30, 300}) {
    int polls = 0;
    const Termination stop([&polls, after] { return ++polls > after; }, kInf);
    const RefinedPath r = refinePath(slab, path, RefineOptions{}, stop);
    EXPECT_EQ(r.status, Status::kCancelled) << after;
    EXPECT_NE(r.message.find("cancelled"), std::string::npos) << r.message;
    expectValidOn(slab, path, r);
    EXPECT_LT(r.segment_checks, full.segment_checks) << after;
  }
}

TEST(RefineTermination, AStoppedRefinementWithTurnsSaysNoArcsWereFitted) {
  const SlabMap slab;
  const std::vector<Vec3> path = zigzagAroundTheSlab(200);
  RefineOptions ro;
  ro.min_turn_radius_m = 0.5;
  ro.densify_spacing_m = 0.25;
  const RefinedPath r = refinePath(slab, path, ro, Termination(0.0));
  EXPECT_EQ(r.status, Status::kTimedOut);
  EXPECT_NE(r.message.find("no arcs were fitted"), std::string::npos) << r.message;
  expectValidOn(slab, path, r);
  const RefinedPath done = refinePath(slab, path, ro);
  ASSERT_EQ(done.status, Status::kSuccess) << done.message;
  expectValidOn(slab, path, done);
}

// --- refinePath: never longer, near-linear
// ---------------------------------------------------------

TEST(RefineGuarantees, NeverLongerThanTheInputUnderTheSameSummation) {
  const SlabMap slab;
  for (int n : {12, 40, 150, 600}) {
    for (double lift : {0.0, 0.05}) {
      const std::vector<Vec3> path = zigzagAroundTheSlab(n);
      RefineOptions ro;
      ro.lift_step_m = lift;
      const RefinedPath r = refinePath(slab, path, ro);
      expectValidOn(slab, path, r);
      EXPECT_LE(r.length_m, polylineLength(path)) << n;  // exactly: no tolerance
      // Around the slab's top edge (5 ± 0.1, 3) the optimum has two corners; the refinement
      // (and the full visibility graph before it) finds the best one-corner path, over (5, y)
      // with y = 3·5/4.9, 0.3 % longer.
      const double best = Vec3(4.9, 3, 0).norm() + 0.2 + (Vec3(10, 0, 0) - Vec3(5.1, 3, 0)).norm();
      const double oneCorner = 2 * Vec3(5, 3 * 5 / 4.9, 0).norm();
      EXPECT_GE(r.length_m, best - 1e-9) << n;
      EXPECT_LE(r.length_m, oneCorner * 1.0005) << n << " points: " << r.length_m;
    }
  }
}

TEST(RefineGuarantees, SegmentChecksGrowLinearlyWithThePathLength) {
  // Ten times the points, at most ~ten times the checks (a rescan per point would be 100x).
  const SlabMap slab;
  // (The full visibility DP made 18,281 checks for 40 points and 958,219 for 300.)
  const RefinedPath small = refinePath(slab, zigzagAroundTheSlab(200));
  const RefinedPath large = refinePath(slab, zigzagAroundTheSlab(2000));
  ASSERT_TRUE(small && large);
  EXPECT_LE(large.segment_checks, 15 * small.segment_checks)
      << small.segment_checks << " checks for 200 points, " << large.segment_checks << " for 2000";
  EXPECT_NEAR(large.length_m, small.length_m, 1e-3 * small.length_m);
}

}  // namespace
}  // namespace iaco3d
