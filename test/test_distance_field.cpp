// The distance field under the OctoMap source's quick "free" answers (issue 12 item 4):
// exact sample distances, the same field for any thread count, segment proofs that hold under
// dense sampling, and (with OctoMap) answers equal to the exact test on random trees.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "iaco3d/core/options.hpp"
#include "iaco3d/maps/distance_field.hpp"
#ifdef IACO3D_HAVE_OCTOMAP
#include <octomap/OcTree.h>

#include "iaco3d/maps/octomap.hpp"
#endif

namespace {
using namespace iaco3d;

struct Box {
  Vec3 lo, hi;
};

/// Exact distance [m] from p to the closed box.
double boxDistance(const Vec3& p, const Box& b) {
  return (p.cwiseMax(b.lo).cwiseMin(b.hi) - p).norm();
}

/// A field over n samples every h from origin with `count` random boxes; faces on the sample
/// grid when `onGrid`.
struct RandomField {
  Vec3 origin{-2.5, 1.0, -6.0};
  double h = 0.25;
  Eigen::Array3i n{41, 33, 27};
  std::vector<Box> boxes;
  detail::DistanceField field{origin, h, n};

  RandomField(std::uint64_t seed, int count, bool onGrid, int threads = 0) {
    std::mt19937_64 gen(seed);
    std::uniform_int_distribution<int> ix(-3, n[0] + 2), iy(-3, n[1] + 2), iz(-3, n[2] + 2),
        size(0, 6);
    std::uniform_real_distribution<double> jitter(-0.49, 0.49);
    for (int c = 0; c < count; ++c) {
      Vec3 lo(ix(gen), iy(gen), iz(gen));
      Vec3 hi = lo + Vec3(size(gen), size(gen), size(gen));
      if (!onGrid) lo += Vec3(jitter(gen), jitter(gen), jitter(gen)), hi += Vec3::Constant(0.3);
      boxes.push_back({origin + lo * h, origin + hi * h});
      field.mark(boxes.back().lo, boxes.back().hi);
    }
    field.finish(threads);
  }
  /// The distance the field bounds: to the nearest box and to the grid's border.
  double truth(const Vec3& p) const {
    const Vec3 far = origin + (n - 1).cast<double>().matrix() * h;
    double d = (p - origin).cwiseMin(far - p).minCoeff();
    for (const Box& b : boxes) d = std::min(d, boxDistance(p, b));
    return d;
  }
  Vec3 sample(int i, int j, int k) const { return origin + Vec3(i, j, k) * h; }
};

// Faces on the sample grid: every sample's distance is the true one (to 1e-12 m); off the grid
// it is never more than the truth.
TEST(DistanceField, SampleDistancesAreExactForBoxesOnTheGrid) {
  for (const bool onGrid : {true, false}) {
    const RandomField r(7, 30, onGrid);
    int checked = 0;
    for (int k = 0; k < r.n[2]; k += 2)
      for (int j = 0; j < r.n[1]; j += 3)
        for (int i = 0; i < r.n[0]; ++i) {
          const double truth = std::min(r.truth(r.sample(i, j, k)), 250 * r.h);  // the cap
          const double d = r.field.sampleDistance(i, j, k);
          if (onGrid)
            ASSERT_NEAR(d, truth, 1e-12) << i << " " << j << " " << k;
          else
            ASSERT_LE(d, truth + 1e-12) << i << " " << j << " " << k;
          ++checked;
        }
    EXPECT_GT(checked, 5000);
  }
}

TEST(DistanceField, SameFieldForAnyThreadCount) {
  const RandomField one(11, 40, true, 1), two(11, 40, true, 2), three(11, 40, true, 3);
  for (int k = 0; k < one.n[2]; ++k)
    for (int j = 0; j < one.n[1]; ++j)
      for (int i = 0; i < one.n[0]; ++i) {
        ASSERT_EQ(one.field.sampleDistance(i, j, k), two.field.sampleDistance(i, j, k));
        ASSERT_EQ(one.field.sampleDistance(i, j, k), three.field.sampleDistance(i, j, k));
      }
}

// lowerBound never exceeds the truth; a segment the field calls clear keeps `need` (and a
// positive distance) at 400 points along it; and the proofs are not vacuous: nearly every
// segment that keeps need + h/2 everywhere is proven (need + 2h when the boxes are off the grid,
// which grows each of their faces by up to h).
TEST(DistanceField, ClearSegmentsKeepTheDistanceEverywhere) {
  for (const bool onGrid : {true, false}) {
    const RandomField r(3, 25, onGrid);
    std::mt19937_64 gen(19);
    const Vec3 ext = (r.n - 1).cast<double>().matrix() * r.h;
    std::uniform_real_distribution<double> u(0, 1), step(-1.5, 1.5);
    long long clearish = 0, proven = 0, provenClearish = 0;
    for (int n = 0; n < 20000; ++n) {
      const Vec3 a = r.origin + Vec3(u(gen), u(gen), u(gen)).cwiseProduct(ext);
      const Vec3 b = n % 4 ? Vec3(a + Vec3(step(gen), step(gen), step(gen)))
                           : Vec3(r.origin + Vec3(u(gen), u(gen), u(gen)).cwiseProduct(ext));
      const double need = n % 3 == 0 ? 0.0 : n % 3 == 1 ? 0.5 : 1.0;
      ASSERT_LE(r.field.lowerBound(a), r.truth(a));
      double least = kInf;
      for (int s = 0; s <= 400; ++s) least = std::min(least, r.truth(a + (s / 400.0) * (b - a)));
      const bool ok = r.field.segmentClears(a, b, need);
      if (ok) {
        ASSERT_GE(least, need) << detail::str(a) << " -> " << detail::str(b);
        ASSERT_GT(least, 0) << detail::str(a) << " -> " << detail::str(b);
      }
      proven += ok;
      const double margin = onGrid ? r.h / 2 : 2 * r.h;
      if (least >= need + margin && (b - a).norm() < 3) ++clearish, provenClearish += ok;
    }
    EXPECT_GT(clearish, 2000);
    EXPECT_GE(double(provenClearish), 0.97 * double(clearish)) << "on grid " << onGrid;
    EXPECT_GT(proven, 0);
  }
}

#ifdef IACO3D_HAVE_OCTOMAP
/// A random tree of `side` voxels a side at `res`: occupied, free or unknown voxels in clusters.
std::shared_ptr<octomap::OcTree> randomTree(std::uint64_t seed, double res, int side,
                                            double unknownShare) {
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> u(0, 1);
  auto t = std::make_shared<octomap::OcTree>(res);
  std::vector<Vec3> blobs;
  for (int b = 0; b < 6; ++b) blobs.emplace_back(u(gen) * side, u(gen) * side, u(gen) * side);
  for (int k = 0; k < side; ++k)
    for (int j = 0; j < side; ++j)
      for (int i = 0; i < side; ++i) {
        const Vec3 v(i + 0.5, j + 0.5, k + 0.5);
        bool occupied = k < 2;  // a floor
        for (const Vec3& c : blobs) occupied = occupied || (v - c).norm() < 2.2;
        if (!occupied && u(gen) < unknownShare) continue;  // left unknown
        const Vec3 p = v * res;
        t->updateNode(octomap::point3d(float(p.x()), float(p.y()), float(p.z())), occupied, true);
      }
  t->updateInnerOccupancy();
  t->prune();
  return t;
}

// On random trees (two resolutions, one of them not a binary fraction), both unknown policies,
// bounds on and off the voxel faces and clearances from 0 to 2.4 voxels: isSegmentFree (the
// field first) equals the exact test alone on lattice moves between voxel centres (where exact
// ties at the clearance are common) and on random segments, and the field decides most of them.
TEST(OctomapDistanceField, RandomTreesAnswerAsTheExactTest) {
  long long total = 0, quick = 0, freeMoves = 0, quickMoves = 0;
  std::mt19937_64 gen(23);
  std::uniform_real_distribution<double> u(0, 1);
  for (const double res : {0.5, 0.3})
    for (const std::uint64_t seed : {1u, 2u}) {
      const int side = 16;
      const auto tree = randomTree(seed, res, side, 0.03);
      for (const bool offGrid : {false, true})
        for (const double c : {0.0, res, 1.0, 2.4 * res})
          for (const UnknownSpace un : {UnknownSpace::kOccupied, UnknownSpace::kFree}) {
            const double inset = offGrid ? 0.37 * res : 0.0;
            const Box3 bounds{Vec3::Constant(inset), Vec3::Constant(side * res - inset)};
            const OctomapMap m(tree, {c, un}, bounds);
            const LatticeGeometry g = m.geometryWithSpacing(Vec3::Constant(res));
            const Lattice l = m.lattice(g);
            for (int n = 0; n < 700; ++n) {
              const Index3 a(int(u(gen) * (g.shape[0] - 1)), int(u(gen) * g.shape[1]),
                             int(u(gen) * g.shape[2]));
              const Index3 b = a + Index3(1, int(u(gen) * 5) - 2, int(u(gen) * 5) - 2);
              Vec3 p, q;
              if (n % 2 && l.contains(b)) {
                p = g.position(a), q = g.position(b);  // a lattice move
              } else {
                p = bounds.min + Vec3(u(gen), u(gen), u(gen)).cwiseProduct(bounds.max - bounds.min);
                q = bounds.min + Vec3(u(gen), u(gen), u(gen)).cwiseProduct(bounds.max - bounds.min);
                if (n % 3) q = p + (q - p) * 0.15;
              }
              const bool exact = m.isSegmentFreeExactly(p, q);
              ASSERT_EQ(m.isSegmentFree(p, q), exact) << "res " << res << " c " << c << " "
                                                      << detail::str(p) << " -> " << detail::str(q);
              ++total;
              const bool byField = m.provenFreeByField(p, q);
              ASSERT_FALSE(byField && !exact);
              quick += byField;
              if (n % 2 && l.contains(b) && exact) ++freeMoves, quickMoves += byField;
            }
          }
    }
  EXPECT_GT(total, 40000);
  EXPECT_GT(freeMoves, 5000);
  // The field proves most free lattice moves, so the exact test runs rarely.
  EXPECT_GE(double(quickMoves), 0.8 * double(freeMoves));
}

// The default lattice over a tree is at the tree's resolution up to 10^6 nodes (the measured
// time budget): a 0.5 m tree of 100 × 50 × 25 m (10^6 voxels) keeps 0.5 m, not 1.5 m as under
// the earlier 10^5 cap; one voxel more along x and it becomes 1 m.
TEST(OctomapDistanceField, DefaultLatticeIsTheResolutionUpToAMillionNodes) {
  const auto tree = randomTree(1, 0.5, 4, 0.0);
  const OctomapMap harbour(tree, {}, Box3{Vec3(0, 0, -25), Vec3(100, 50, 0)});
  const LatticeGeometry g = harbour.defaultGeometry();
  EXPECT_EQ(g.size(), 1000000);
  EXPECT_DOUBLE_EQ(g.spacing.x(), 0.5);
  const OctomapMap wider(tree, {}, Box3{Vec3(0, 0, -25), Vec3(100.5, 50, 0)});
  EXPECT_DOUBLE_EQ(wider.defaultGeometry().spacing.x(), 1.0);
}

// A map asked a few segments never pays for the field (the fuzzer's OctoMap harness timed out
// building a 2^24-sample field for three queries); past kFieldAfterQueries it is built and the
// answers are the same.
TEST(OctomapDistanceField, AFewQueriesDoNotBuildTheFieldManyDo) {
  const auto tree = randomTree(3, 0.5, 16, 0.03);
  const OctomapMap m(tree, {0.5, UnknownSpace::kOccupied}, Box3{Vec3::Zero(), Vec3::Constant(8)});
  std::mt19937_64 gen(5);
  std::uniform_real_distribution<double> u(0.1, 7.9);
  std::vector<std::pair<Vec3, Vec3>> segs;
  for (int n = 0; n < 2 * OctomapMap::kFieldAfterQueries; ++n)
    segs.push_back({Vec3(u(gen), u(gen), u(gen)), Vec3(u(gen), u(gen), u(gen))});
  for (int n = 0; n < 10; ++n) m.isSegmentFree(segs[n].first, segs[n].second);
  EXPECT_FALSE(m.fieldBuilt());
  for (const auto& [a, b] : segs) EXPECT_EQ(m.isSegmentFree(a, b), m.isSegmentFreeExactly(a, b));
  EXPECT_TRUE(m.fieldBuilt());
}
#endif

}  // namespace
