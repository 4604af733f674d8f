// ObstacleMap: base map + obstacle boxes. Checked against independent references: the box
// membership by definition, and dense sampling of segments (a sampled point inside a box must
// make the segment blocked; a blocked segment must come within a sample spacing of a box).
#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "iaco3d/maps/obstacle_map.hpp"
#include "iaco3d/planner.hpp"

namespace {

using iaco3d::Index3;
using iaco3d::ObstacleMap;
using iaco3d::Vec3;

/// Water everywhere above z = -100 (a flat seabed), so that the base map matters too.
struct FlatSeabed {
  bool isFree(const Vec3& p) const { return p.allFinite() && p.z() > -100; }
  bool isSegmentFree(const Vec3& a, const Vec3& b) const { return isFree(a) && isFree(b); }
  std::string whyNotFree(const Vec3& p) const { return isFree(p) ? "" : "below the seabed"; }
};

bool inAnyBox(const Vec3& p, const std::vector<Vec3>& pts, const Vec3& h) {
  for (const Vec3& o : pts)
    if (((p - o).cwiseAbs().array() <= h.array()).all()) return true;
  return false;
}

TEST(ObstacleMap, PointsBlockTheirBoxAndTheBaseMapStillApplies) {
  const auto base = std::make_shared<const FlatSeabed>();
  const Vec3 h(50, 50, 5);
  const ObstacleMap<FlatSeabed> m(base, {Vec3(0, 0, -50)}, h);
  EXPECT_FALSE(m.isFree(Vec3(0, 0, -50)));
  EXPECT_FALSE(m.isFree(Vec3(50, -50, -45)));  // the closed box's corner
  EXPECT_TRUE(m.isFree(Vec3(50.01, 0, -50)));
  EXPECT_TRUE(m.isFree(Vec3(0, 0, -44.9)));
  EXPECT_FALSE(m.isFree(Vec3(500, 0, -150)));  // the base map's seabed
  EXPECT_EQ(m.whyNotFree(Vec3(500, 0, -150)), "below the seabed");
  EXPECT_NE(m.whyNotFree(Vec3(0, 0, -50)).find("obstacle point"), std::string::npos);
  EXPECT_EQ(m.whyNotFree(Vec3(0, 0, -20)), "");
}

TEST(ObstacleMap, ASegmentThroughABoxIsBlockedEvenWithFreeEnds) {
  const auto base = std::make_shared<const FlatSeabed>();
  const ObstacleMap<FlatSeabed> m(base, {Vec3(0, 0, -50)}, Vec3(10, 10, 1));
  EXPECT_TRUE(m.isFree(Vec3(-100, 0, -50)) && m.isFree(Vec3(100, 0, -50)));
  EXPECT_FALSE(m.isSegmentFree(Vec3(-100, 0, -50), Vec3(100, 0, -50)));
  EXPECT_TRUE(m.isSegmentFree(Vec3(-100, 0, -48), Vec3(100, 0, -48)));   // passes above
  EXPECT_FALSE(m.isSegmentFree(Vec3(-100, 0, -49), Vec3(100, 0, -49)));  // grazes the top face
  EXPECT_FALSE(
      m.isSegmentFree(Vec3(-100, 20, -60), Vec3(100, -20, -40)));  // diagonal through the centre
  EXPECT_TRUE(m.isSegmentFree(Vec3(-100, 20, -50), Vec3(100, 20, -50)));  // beside the box
}

TEST(ObstacleMap, SegmentsAgreeWithDenseSampling) {
  const auto base = std::make_shared<const FlatSeabed>();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> xy(-1000, 1000), z(-95, 0);
  std::vector<Vec3> pts;
  for (int n = 0; n < 60; ++n) pts.emplace_back(xy(rng), xy(rng), z(rng));
  const Vec3 h(60, 60, 4);
  const ObstacleMap<FlatSeabed> m(base, pts, h);
  int blocked = 0, free = 0;
  for (int trial = 0; trial < 500; ++trial) {
    const Vec3 a(xy(rng), xy(rng), z(rng));
    // Short segments (the planner's moves) and long ones (the scan-all-points branch).
    const double reach = trial % 2 ? 300 : 3000;
    const Vec3 b =
        a + Vec3(reach * (xy(rng) / 1000), reach * (xy(rng) / 1000), 10 * (xy(rng) / 1000));
    if (!base->isFree(b)) continue;
    const bool segFree = m.isSegmentFree(a, b);
    constexpr int kSamples = 1000;
    bool sampledHit = false;
    double closest = iaco3d::kInf;  // Chebyshev distance, scaled by h, from a sample to a box
    for (int s = 0; s <= kSamples; ++s) {
      const Vec3 p = a + (b - a) * (double(s) / kSamples);
      sampledHit = sampledHit || inAnyBox(p, pts, h);
      for (const Vec3& o : pts)
        closest =
            std::min(closest, (((p - o).cwiseAbs().array() - h.array()) / h.array()).maxCoeff());
    }
    if (sampledHit) {
      EXPECT_FALSE(segFree) << "trial " << trial;
    }
    if (!segFree) {
      const double step = ((b - a).cwiseAbs().array() / h.array()).maxCoeff() / kSamples;
      EXPECT_LE(closest, step + 1e-12) << "trial " << trial << ": blocked, but no box near it";
    }
    (segFree ? free : blocked)++;
  }
  EXPECT_GT(blocked, 20);  // both outcomes occur, so the comparison tests something
  EXPECT_GT(free, 20);
}

TEST(ObstacleMap, BadInputIsRefusedAndNonFinitePointsAreDropped) {
  const auto base = std::make_shared<const FlatSeabed>();
  EXPECT_THROW(ObstacleMap<FlatSeabed>(base, {}, Vec3(1, 0, 1)), iaco3d::InvalidInput);
  EXPECT_THROW(ObstacleMap<FlatSeabed>(base, {}, Vec3(1, NAN, 1)), iaco3d::InvalidInput);
  EXPECT_THROW(ObstacleMap<FlatSeabed>(nullptr, {}, Vec3(1, 1, 1)), iaco3d::InvalidInput);
  const ObstacleMap<FlatSeabed> m(base, {Vec3(NAN, 0, 0), Vec3(0, 0, -50)}, Vec3(1, 1, 1));
  EXPECT_EQ(m.points().size(), 1u);
  EXPECT_FALSE(m.isFree(Vec3(NAN, 0, -50)));
}

TEST(ObstacleMap, APlannerRoutesAroundAnObstacleOnTheOptimalPath) {
  const auto base = std::make_shared<const FlatSeabed>();
  iaco3d::LatticeGeometry g;
  g.origin = Vec3(0, 0, -90);
  g.spacing = Vec3(100, 100, 10);
  g.shape = Index3(11, 7, 9);
  const ObstacleMap<FlatSeabed> empty(base, {}, g.spacing / 2);
  const iaco3d::Lattice l0 = iaco3d::Lattice::fromMap(empty, g);
  const Index3 s(0, 3, 4), e(10, 3, 4);
  const iaco3d::PlanResult straight = iaco3d::planOptimal(iaco3d::SearchGraph(l0, empty, s, e, {}));
  ASSERT_TRUE(straight);
  EXPECT_NEAR(straight.length_m, 1000, 1e-9);
  const ObstacleMap<FlatSeabed> blocked(base, {g.position(Index3(5, 3, 4))}, g.spacing / 2);
  const iaco3d::Lattice l1 = iaco3d::Lattice::fromMap(blocked, g);
  EXPECT_FALSE(l1.feasible(Index3(5, 3, 4)));
  const iaco3d::PlanResult around = iaco3d::planOptimal(iaco3d::SearchGraph(l1, blocked, s, e, {}));
  ASSERT_TRUE(around);
  EXPECT_GT(around.length_m, 1000);
  for (std::size_t n = 0; n + 1 < around.positions.size(); ++n)
    EXPECT_TRUE(blocked.isSegmentFree(around.positions[n], around.positions[n + 1]));
}

}  // namespace
