// Property tests of every map source's checks (issue 10): thousands of random points and segments
// (short and long, endpoints with full double precision and on cell faces, clearance 0 and > 0)
// against references written from each map's definition of free space, independent of its code:
//   - isFree(p) agrees with the definition at every point;
//   - a segment with a densely sampled point forbidden by more than kTol is never reported free;
//   - a segment reported blocked comes within half a sample spacing of forbidden space (so the
//     check is not merely conservative).
// One harness (expectPointsAgree, expectSegmentsSound) runs against every map: the bathymetry
// source, the OctoMap source (when built) and ObstacleMap over the bathymetry source.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <utility>
#include <vector>

#include "fixtures.hpp"
#include "iaco3d/maps/distance_field.hpp"
#include "iaco3d/maps/obstacle_map.hpp"

#ifdef IACO3D_HAVE_OCTOMAP
#include "octomap_fixtures.hpp"
#endif

namespace iaco3d::test {
namespace {

/// A sampled point counts as inside an obstacle when it is forbidden by more than this [m]: the
/// sample a + t·(b − a) is itself rounded (~1e-14 m here), so an exact check may differ from it
/// within that distance of a face.
constexpr double kTol = 1e-9;

using Segment = std::pair<Vec3, Vec3>;

struct Tally {
  int free = 0, blocked = 0;
};

/// isFree of the map against the definition at every point; reports the first few that differ.
template <class Map, class Ref>
void expectPointsAgree(const Map& map, const Ref& ref, const std::vector<Vec3>& points) {
  int wrong = 0, free = 0;
  for (const Vec3& p : points) {
    const bool expect = ref.isFree(p);
    free += expect;
    if (map.isFree(p) != expect && ++wrong <= 5)
      ADD_FAILURE() << "isFree" << detail::str(p) << " = " << !expect << ", definition " << expect;
  }
  EXPECT_EQ(wrong, 0);
  EXPECT_GT(free, int(points.size() / 10)) << "too few free points to test anything";
  EXPECT_LT(free, int(points.size() * 9 / 10)) << "too few blocked points to test anything";
}

/// The sampled evidence along one segment: any sample forbidden beyond kTol (deep), and any
/// sample within `slack` of forbidden space (near).
template <class Ref>
void sampleSegment(const Ref& ref, const Segment& s, double step, bool& deep, bool& near) {
  const double len = (s.second - s.first).norm();
  const int n = std::max(2, int(std::ceil(len / step)));
  const double slack = 0.5 * len / n + kTol;
  deep = near = false;
  for (int i = 0; i <= n && !deep; ++i) {
    const Vec3 q = s.first + (double(i) / n) * (s.second - s.first);
    deep = ref.deeplyBlocked(q, kTol);
    near = near || deep || ref.nearlyBlocked(q, slack);
  }
}

/// isSegmentFree of the map against dense sampling of the definition along each segment.
template <class Map, class Ref>
Tally expectSegmentsSound(const Map& map, const Ref& ref, const std::vector<Segment>& segments,
                          double step) {
  Tally t;
  int falseFree = 0, unexplained = 0;
  for (const Segment& s : segments) {
    const bool free = map.isSegmentFree(s.first, s.second);
    (free ? t.free : t.blocked)++;
    if (!ref.isFree(s.first) || !ref.isFree(s.second)) {
      if (free && ++falseFree <= 5) ADD_FAILURE() << "free with a blocked end";
      continue;
    }
    bool deep = false, near = false;
    sampleSegment(ref, s, step, deep, near);
    if (free && deep && ++falseFree <= 5)
      ADD_FAILURE() << "reported free through an obstacle: " << detail::str(s.first) << " -> "
                    << detail::str(s.second);
    if (!free && !near && ++unexplained <= 5)
      ADD_FAILURE() << "reported blocked far from any obstacle: " << detail::str(s.first) << " -> "
                    << detail::str(s.second);
  }
  EXPECT_EQ(falseFree, 0) << "segments reported free through forbidden space";
  EXPECT_EQ(unexplained, 0) << "segments reported blocked with no obstacle near them";
  EXPECT_GT(t.free, int(segments.size() / 20));
  EXPECT_GT(t.blocked, int(segments.size() / 20));
  return t;
}

/// Random points in `box` grown by `margin`; every third one has coordinates snapped to a
/// multiple of `snap` (cell faces, centres), where rounding matters most.
std::vector<Vec3> randomPoints(std::mt19937_64& gen, const Vec3& lo, const Vec3& hi, double snap,
                               int n) {
  std::vector<Vec3> pts;
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < n; ++i) {
    Vec3 p;
    for (int a = 0; a < 3; ++a) p[a] = lo[a] + u(gen) * (hi[a] - lo[a]);
    if (i % 3 == 0)
      for (int a = 0; a < 3; ++a)
        if (u(gen) < 0.6) p[a] = std::round(p[a] / snap) * snap;
    pts.push_back(p);
  }
  return pts;
}

/// Random segments between free points of `pool`: half short (up to `shortLen`), half long (any
/// two points, across the whole region).
template <class Ref>
std::vector<Segment> randomSegments(std::mt19937_64& gen, const Ref& ref,
                                    const std::vector<Vec3>& pool, double shortLen, int n) {
  std::vector<Vec3> free;
  for (const Vec3& p : pool)
    if (ref.isFree(p)) free.push_back(p);
  std::uniform_int_distribution<std::size_t> pick(0, free.size() - 1);
  std::normal_distribution<double> dir(0, 1);
  std::vector<Segment> segs;
  for (int i = 0; i < n; ++i) {
    const Vec3 a = free[pick(gen)];
    if (i % 2) {
      segs.emplace_back(a, free[pick(gen)]);
    } else {
      const Vec3 d(dir(gen), dir(gen), dir(gen));
      segs.emplace_back(
          a, a + d.normalized() * shortLen * std::uniform_real_distribution<>(0, 1)(gen));
    }
  }
  return segs;
}

// --- the bathymetry source ----------------------------------------------------------------------

/// The bathymetry source's definition: over the grid with data, strictly above the bilinear
/// seabed, at least `clearance` above it and at least `min_depth` below the surface.
struct BathymetryReference {
  const BathymetryGrid& g;
  BathymetryOptions o;
  double lipschitz;  ///< bound on |∇(z − seabed)| over the grid [m/m]

  BathymetryReference(const BathymetryGrid& grid, BathymetryOptions opts)
      : g(grid), o(opts), lipschitz(1 + std::sqrt(2.0) * maxStep(grid) / grid.cell) {}

  static double maxStep(const BathymetryGrid& g) {
    double m = 0;
    for (int j = 0; j < g.nrows(); ++j)
      for (int i = 0; i < g.ncols(); ++i) {
        if (i + 1 < g.ncols()) m = std::max(m, std::abs(g.elevation(i + 1, j) - g.elevation(i, j)));
        if (j + 1 < g.nrows()) m = std::max(m, std::abs(g.elevation(i, j + 1) - g.elevation(i, j)));
      }
    return m;
  }
  bool isFree(const Vec3& p) const {
    if (!p.allFinite()) return false;
    const double gap = p.z() - g.seabed(p.x(), p.y());
    return gap > 0 && gap >= o.clearance && p.z() <= -o.min_depth;  // NaN: false
  }
  bool deeplyBlocked(const Vec3& q, double tol) const {
    const double gap = q.z() - g.seabed(q.x(), q.y());
    if (std::isnan(gap)) return false;  // the grids here have no NODATA inside their extent
    return gap < std::max(o.clearance, 0.0) - tol || q.z() > -o.min_depth + tol;
  }
  bool nearlyBlocked(const Vec3& q, double slack) const {
    const double gap = q.z() - g.seabed(q.x(), q.y());
    return !(gap - o.clearance > lipschitz * slack) || q.z() > -o.min_depth - slack;
  }
};

/// Points in the water column and around the grid: x, y over the grid ± 5 %, z from the deepest
/// seabed − 50 m to + 20 m.
std::vector<Vec3> waterPoints(std::mt19937_64& gen, const BathymetryGrid& g, int n) {
  const double wx = 0.05 * (g.xmax() - g.xll), wy = 0.05 * (g.ymax() - g.yll);
  return randomPoints(gen, Vec3(g.xll - wx, g.yll - wy, g.minElevation() - 50),
                      Vec3(g.xmax() + wx, g.ymax() + wy, 20), g.cell / 2, n);
}

TEST(MapProperties, Bathymetry) {
  const BathymetryGrid grid = readEsriAscii(sourcePath("data/b_steep_slope_21x21.asc"));
  std::mt19937_64 gen(2015);
  for (const auto& [clearance, minDepth] : {std::pair{0.0, 0.0}, std::pair{30.0, 40.0}}) {
    SCOPED_TRACE("clearance " + detail::str(clearance) + ", min_depth " + detail::str(minDepth));
    const BathymetryOptions o{clearance, minDepth};
    const BathymetryMap map(grid, o);
    const BathymetryReference ref(grid, o);
    const std::vector<Vec3> pts = waterPoints(gen, grid, 20000);
    expectPointsAgree(map, ref, pts);
    expectSegmentsSound(map, ref, randomSegments(gen, ref, pts, 3 * grid.cell, 2500), 10.0);
  }
}

// --- ObstacleMap over the bathymetry source ------------------------------------------------------

/// ObstacleMap's definition: free for the base map and outside every closed obstacle box.
struct ObstacleReference {
  BathymetryReference base;
  std::vector<Vec3> points;
  Vec3 half;

  bool inBox(const Vec3& p, const Vec3& grow) const {
    for (const Vec3& o : points)
      if (((p - o).cwiseAbs().array() <= (half + grow).array()).all()) return true;
    return false;
  }
  bool isFree(const Vec3& p) const { return base.isFree(p) && !inBox(p, Vec3::Zero()); }
  bool deeplyBlocked(const Vec3& q, double tol) const {
    return base.deeplyBlocked(q, tol) || inBox(q, Vec3::Constant(-tol));
  }
  bool nearlyBlocked(const Vec3& q, double slack) const {
    return base.nearlyBlocked(q, slack) || inBox(q, Vec3::Constant(slack));
  }
};

TEST(MapProperties, ObstacleMapOverBathymetry) {
  const BathymetryGrid grid = readEsriAscii(sourcePath("data/b_steep_slope_21x21.asc"));
  std::mt19937_64 gen(7);
  for (const double clearance : {0.0, 25.0}) {
    SCOPED_TRACE("clearance " + detail::str(clearance));
    const BathymetryOptions o{clearance, 0.0};
    const auto base = std::make_shared<const BathymetryMap>(grid, o);
    std::vector<Vec3> obstacles = waterPoints(gen, grid, 600);
    obstacles.erase(std::remove_if(obstacles.begin(), obstacles.end(),
                                   [&](const Vec3& p) { return !base->isFree(p); }),
                    obstacles.end());
    const Vec3 half(400, 300, 25);
    const ObstacleMap<BathymetryMap> map(base, obstacles, half);
    const ObstacleReference ref{BathymetryReference(grid, o), obstacles, half};
    const std::vector<Vec3> pts = waterPoints(gen, grid, 8000);
    expectPointsAgree(map, ref, pts);
    expectSegmentsSound(map, ref, randomSegments(gen, ref, pts, 3 * grid.cell, 2000), 10.0);
  }
}

// --- the distance field under the OctoMap source's quick answers

/// Exact distance [m] from p to the closed box [lo, hi].
double boxDistance(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  return (p.cwiseMax(lo).cwiseMin(hi) - p).norm();
}

// The field's bound never exceeds the true distance to a marked box (nor to the grid's outside),
// and it is not vacuous: far from every box it is within two cell diagonals of the truth.
TEST(MapProperties, DistanceFieldIsALowerBound) {
  std::mt19937_64 gen(42);
  std::uniform_real_distribution<double> u(0, 1);
  const Vec3 origin(-3.3, 1.1, -7.0);
  const double cell = 0.37;
  detail::DistanceField field(origin, cell, Eigen::Array3i(40, 30, 20));
  const Vec3 extent = Vec3(40, 30, 20) * cell;
  std::vector<std::pair<Vec3, Vec3>> boxes;
  for (int n = 0; n < 25; ++n) {
    const Vec3 lo = origin + Vec3(u(gen), u(gen), u(gen)).cwiseProduct(extent);
    const Vec3 hi = lo + Vec3(u(gen), u(gen), u(gen)) * 1.5;
    boxes.emplace_back(lo, hi);
    field.mark(lo, hi);
  }
  field.finish();
  int tight = 0, far = 0;
  for (int n = 0; n < 20000; ++n) {
    const Vec3 p = origin + Vec3(u(gen), u(gen), u(gen)).cwiseProduct(extent);
    double truth = kInf;
    for (const auto& [lo, hi] : boxes) truth = std::min(truth, boxDistance(p, lo, hi));
    const Vec3 toEdge = (p - origin).cwiseMin(origin + extent - p);
    truth = std::min(truth, toEdge.minCoeff());
    const double bound = field.lowerBound(p);
    ASSERT_LE(bound, truth) << detail::str(p);
    if (truth > 3 * cell) ++far, tight += bound >= truth - 2 * std::sqrt(3.0) * cell;
  }
  EXPECT_GT(far, 1000);
  EXPECT_EQ(tight, far);
}

// --- the OctoMap source
// ---------------------------------------------------------------------------
#ifdef IACO3D_HAVE_OCTOMAP
namespace fx = iaco3d::fixtures;

/// The OctoMap source's definition over a fixture scene: inside the closed bounds, and no
/// obstacle voxel (occupied, or unknown under the safe policy) at distance 0 or closer than the
/// clearance. Voxel boxes are integer multiples of the resolution, as OctoMap's keys make them.
struct VoxelReference {
  const fx::Scene& s;
  double c;
  bool unknownIsObstacle;
  int k0;  ///< z0 / res: the scene's bottom layer in whole voxels

  VoxelReference(const fx::Scene& scene, double clearance, bool unknownBlocks)
      : s(scene),
        c(clearance),
        unknownIsObstacle(unknownBlocks),
        k0(int(std::lround(scene.z0 / scene.res))) {}

  bool obstacle(int i, int j, int k) const {
    const Occupancy o = s.voxel(i, j, k);
    return o == Occupancy::kOccupied || (o == Occupancy::kUnknown && unknownIsObstacle);
  }
  /// Squared distance [m²] from p to voxel (i, j, k).
  double dist2(const Vec3& p, int i, int j, int k) const {
    const Eigen::Array3i idx(i, j, k + k0);
    double d2 = 0;
    for (int a = 0; a < 3; ++a) {
      const double lo = double(idx[a]) * s.res, hi = double(idx[a] + 1) * s.res;
      const double d = p[a] < lo ? lo - p[a] : p[a] > hi ? p[a] - hi : 0.0;
      d2 += d * d;
    }
    return d2;
  }
  /// Calls f(i, j, k) for every obstacle voxel within `reach` [m] of p (a superset).
  template <class F>
  bool anyObstacleNear(const Vec3& p, double reach, F&& f) const {
    const Vec3 base(0, 0, s.z0);
    Eigen::Array3i lo, hi;
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::max(0, int(std::floor((p[a] - base[a] - reach) / s.res)) - 1);
      hi[a] = std::min(s.shape[a] - 1, int(std::floor((p[a] - base[a] + reach) / s.res)) + 1);
    }
    for (int k = lo[2]; k <= hi[2]; ++k)
      for (int j = lo[1]; j <= hi[1]; ++j)
        for (int i = lo[0]; i <= hi[0]; ++i)
          if (obstacle(i, j, k) && f(i, j, k)) return true;
    return false;
  }
  bool isFree(const Vec3& p) const {
    if (!p.allFinite() || !s.bounds().contains(p)) return false;
    return !anyObstacleNear(p, c, [&](int i, int j, int k) {
      const double d2 = dist2(p, i, j, k);
      return d2 == 0 || d2 < c * c;
    });
  }
  bool deeplyBlocked(const Vec3& q, double tol) const {
    const Box3 b = s.bounds();
    if (((q - b.min).array() < -tol).any() || ((q - b.max).array() > tol).any()) return true;
    return anyObstacleNear(q, c, [&](int i, int j, int k) {
      if (c > 0) return std::sqrt(dist2(q, i, j, k)) < c - tol;
      const Eigen::Array3i idx(i, j, k + k0);  // inside the voxel shrunk by tol
      for (int a = 0; a < 3; ++a)
        if (!(q[a] > idx[a] * s.res + tol && q[a] < (idx[a] + 1) * s.res - tol)) return false;
      return true;
    });
  }
  bool nearlyBlocked(const Vec3& q, double slack) const {
    return anyObstacleNear(q, c + slack, [&](int i, int j, int k) {
      return std::sqrt(dist2(q, i, j, k)) <= c + slack;
    });
  }
};

/// 16 × 12 × 8 voxels of 0.37 m from z = −8 voxels: 8 % occupied, 6 % unknown, the rest free.
fx::Scene randomVoxels() {
  fx::Scene s;
  s.name = "random_voxels";
  s.shape = Index3(16, 12, 8);
  s.res = 0.37;
  s.z0 = -8 * s.res;
  s.voxel = [](int i, int j, int k) {
    const double u = unit(std::uint64_t(((k * 12) + j) * 16 + i) + 99);
    return u < 0.08 ? fx::kOcc : u < 0.14 ? fx::kUnknown : fx::kFree;
  };
  return s;
}

void checkOctomapScene(const fx::Scene& s, double clearance, UnknownSpace unknown,
                       std::uint64_t seed) {
  SCOPED_TRACE(s.name + ", clearance " + detail::str(clearance) + ", unknown " +
               (unknown == UnknownSpace::kFree ? "free" : "occupied"));
  const OctomapMap map(fx::buildTree(s), {clearance, unknown}, s.bounds());
  const VoxelReference ref(s, clearance, unknown == UnknownSpace::kOccupied);
  std::mt19937_64 gen(seed);
  const Box3 b = s.bounds();
  const Vec3 grow = 0.03 * (b.max - b.min);
  const std::vector<Vec3> pts = randomPoints(gen, b.min - grow, b.max + grow, s.res / 2, 12000);
  expectPointsAgree(map, ref, pts);
  expectSegmentsSound(map, ref, randomSegments(gen, ref, pts, 3 * s.res, 2500), s.res / 8);
}

TEST(MapProperties, OctomapThickWall) {
  const fx::Scene s = fx::thickWall();
  checkOctomapScene(s, 0.0, UnknownSpace::kOccupied, 1);
  checkOctomapScene(s, 1.2, UnknownSpace::kOccupied, 2);
}

TEST(MapProperties, OctomapRandomVoxelsAtAnOddResolution) {
  const fx::Scene s = randomVoxels();
  checkOctomapScene(s, 0.0, UnknownSpace::kOccupied, 3);
  checkOctomapScene(s, 0.0, UnknownSpace::kFree, 4);
  checkOctomapScene(s, 0.3, UnknownSpace::kOccupied, 5);
  checkOctomapScene(s, 0.3, UnknownSpace::kFree, 6);
}
#endif

}  // namespace
}  // namespace iaco3d::test
