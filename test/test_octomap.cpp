// OctoMap adapter: known feasible sets and optima of the fixture trees, both unknown-space
// policies, the clearance, spacing independent of the resolution, exact segment distances, the
// heightmap equivalence of the seamount, bad trees, and the CLI on a .bt file.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include <octomap/ColorOcTree.h>

#include "iaco3d/iaco3d.hpp"
#include "iaco3d/maps/octomap.hpp"
#include "octomap_fixtures.hpp"
#include "special_files.hpp"

namespace {

using namespace iaco3d;
namespace fx = iaco3d::fixtures;

OctomapMap mapOf(const fx::Scene& s, OctomapOptions o = {}) {
  return OctomapMap(fx::buildTree(s), o, s.bounds());
}

long long countFeasible(const Lattice& l) {
  long long n = 0;
  const auto& f = l.feasibility();
  for (Eigen::Index c = 0; c < f.size(); ++c) n += f.data()[c] != 0;
  return n;
}

/// Brute force, independent of the tree: a node is feasible when it is inside the bounds and no
/// obstacle voxel of the scene is at distance 0 or closer than the clearance.
Lattice bruteForce(const fx::Scene& s, const LatticeGeometry& g, double clearance,
                   bool unknownIsObstacle) {
  std::vector<Box3> obstacles;
  for (int c = 0; c < s.shape[2]; ++c)
    for (int b = 0; b < s.shape[1]; ++b)
      for (int a = 0; a < s.shape[0]; ++a) {
        const Occupancy o = s.voxel(a, b, c);
        if (o == Occupancy::kOccupied || (o == Occupancy::kUnknown && unknownIsObstacle))
          obstacles.push_back(s.voxelBox(a, b, c));
      }
  FeasibilityTensor f(g.shape[0], g.shape[1], g.shape[2]);
  const Box3 bounds = s.bounds();
  for (int k = 0; k < g.shape[2]; ++k)
    for (int j = 0; j < g.shape[1]; ++j)
      for (int i = 0; i < g.shape[0]; ++i) {
        const Vec3 p = g.position(Index3(i, j, k));
        bool ok = bounds.contains(p);
        for (std::size_t n = 0; ok && n < obstacles.size(); ++n) {
          const double d2 = detail::pointBoxDist2(p, obstacles[n]);
          if (d2 == 0 || d2 < clearance * clearance) ok = false;
        }
        f(i, j, k) = ok;
      }
  return Lattice(g, f);
}

void expectSameFeasibility(const Lattice& a, const Lattice& b, const std::string& what) {
  ASSERT_TRUE((a.shape() == b.shape()).all()) << what;
  const auto& fa = a.feasibility();
  const auto& fb = b.feasibility();
  long long diff = 0;
  for (Eigen::Index c = 0; c < fa.size(); ++c) diff += (fa.data()[c] != 0) != (fb.data()[c] != 0);
  EXPECT_EQ(diff, 0) << what << ": nodes that differ";
}

PlanResult optimum(const Lattice& l, const OctomapMap& m, const fx::Scene& s,
                   SearchOptions so = {}) {
  const SearchGraph g(l, m, s.start, s.goal, so);
  return planOptimal(g);
}

// --- the fixture scenes: feasible set and optimum known by construction -------------------------

TEST(OctomapScenes, WallWithOneGap) {
  const fx::Scene s = fx::wallWithGap();
  const OctomapMap m = mapOf(s);
  const Lattice l = m.lattice(s.geometry());
  EXPECT_EQ(countFeasible(l), 21 * 9 * 7 - 9 * 7 + 1);  // everything but the wall, gap included
  EXPECT_TRUE(l.feasible(Index3(10, 6, 5)));
  EXPECT_FALSE(l.feasible(Index3(10, 4, 3)));
  for (bool edges : {true, false}) {
    SearchOptions so;
    so.edge_check = edges;
    const PlanResult r = optimum(l, m, s, so);
    ASSERT_EQ(r.status, Status::kSuccess);
    EXPECT_NEAR(r.length_m, s.optimum, 1e-9) << "edge_check " << edges;
    EXPECT_TRUE((r.indices[10] == Index3(10, 6, 5)).all()) << "the path must use the gap";
  }
}

TEST(OctomapScenes, Tunnel) {
  const fx::Scene s = fx::tunnel();
  const OctomapMap m = mapOf(s);
  const Lattice l = m.lattice(s.geometry());
  EXPECT_EQ(countFeasible(l), 21 * 9 * 9 - 11 * (9 * 9 - 1));
  const PlanResult r = optimum(l, m, s);
  ASSERT_EQ(r.status, Status::kSuccess);
  EXPECT_NEAR(r.length_m, s.optimum, 1e-9);
  for (int i = 5; i <= 15; ++i) EXPECT_TRUE((r.indices[i] == Index3(i, 2, 2)).all()) << i;
}

TEST(OctomapScenes, OverhangThatAHeightmapCannotExpress) {
  const fx::Scene s = fx::overhang();
  const OctomapMap m = mapOf(s);
  const Lattice l = m.lattice(s.geometry());
  // Free water under occupied space in the same column: no seabed elevation z(x, y) gives this.
  EXPECT_TRUE(l.feasible(Index3(10, 2, 2)));
  EXPECT_FALSE(l.feasible(Index3(10, 2, 6)));
  EXPECT_FALSE(l.feasible(Index3(10, 2, 0)));
  EXPECT_EQ(countFeasible(l), 21 * 5 * 8 - 6 * 5 * 5);
  const PlanResult r = optimum(l, m, s);
  ASSERT_EQ(r.status, Status::kSuccess);
  EXPECT_NEAR(r.length_m, s.optimum, 1e-9);
  for (int i = 8; i <= 13; ++i) EXPECT_LE(r.indices[i][2], 3) << "under the slab at i = " << i;
}

TEST(OctomapScenes, SeamountEqualsItsHeightmap) {
  const fx::Scene s = fx::seamount();
  const OctomapMap m = mapOf(s);
  const Lattice tree = m.lattice(s.geometry());
  const BathymetryMap bathy(fx::seamountGrid());
  const Lattice grid = Lattice::fromMap(bathy, s.geometry());
  expectSameFeasibility(tree, grid, "seamount tree vs heightmap");
  // Same feasible nodes: same graph without edge checks, so the same optimum and the same S.
  SearchOptions so;
  so.edge_check = false;
  const SearchGraph gt(tree, m, s.start, s.goal, so), gb(grid, bathy, s.start, s.goal, so);
  EXPECT_EQ(planOptimal(gt).length_m, planOptimal(gb).length_m);
  const FieldTensor& st = gt.safetyField();
  const FieldTensor& sb = gb.safetyField();
  for (Eigen::Index c = 0; c < st.size(); ++c) ASSERT_EQ(st.data()[c], sb.data()[c]);
  // With edge checks each source checks segments against its own geometry.
  EXPECT_EQ(planOptimal(SearchGraph(tree, m, s.start, s.goal, {})).status, Status::kSuccess);
}

TEST(OctomapScenes, SafetyGradeComesFromOccupancy) {
  const fx::Scene s = fx::wallWithGap();
  const OctomapMap m = mapOf(s);
  const Lattice l = m.lattice(s.geometry());
  const SearchGraph g(l, m, s.start, s.goal, {});
  const FieldTensor& S = g.safetyField();
  EXPECT_EQ(S(4, 4, 3), 1.f);   // open water ahead
  EXPECT_LT(S(9, 4, 3), 0.1f);  // the wall fills the next plane but for the gap
  EXPECT_EQ(S(10, 4, 3), 0.f);  // inside the wall
}

TEST(OctomapScenes, FastLatticeEqualsNodeByNodeQueries) {
  for (const fx::Scene& s : {fx::wallWithGap(), fx::tunnel(), fx::overhang(), fx::seamount(),
                             fx::wallWithGap(fx::kUnknown)})
    for (double c : {0.0, 0.5, 1.3})
      for (UnknownSpace u : {UnknownSpace::kOccupied, UnknownSpace::kFree}) {
        const OctomapMap m = mapOf(s, {c, u});
        expectSameFeasibility(m.lattice(s.geometry()), Lattice::fromMap(m, s.geometry()),
                              s.name + " clearance " + std::to_string(c));
      }
}

// --- unknown space -------------------------------------------------------------------------------

TEST(OctomapUnknown, BothPolicies) {
  const fx::Scene s = fx::wallWithGap(fx::kUnknown);  // the wall is unknown, not occupied
  const OctomapMap safe = mapOf(s, {0.0, UnknownSpace::kOccupied});
  const Lattice ls = safe.lattice(s.geometry());
  EXPECT_EQ(countFeasible(ls), 21 * 9 * 7 - 9 * 7 + 1);
  EXPECT_NEAR(optimum(ls, safe, s).length_m, s.optimum, 1e-9);
  EXPECT_NE(safe.whyNotFree(ls.position(Index3(10, 0, 0))).find("unknown"), std::string::npos);

  const OctomapMap bold = mapOf(s, {0.0, UnknownSpace::kFree});
  const Lattice lb = bold.lattice(s.geometry());
  EXPECT_EQ(countFeasible(lb), 21 * 9 * 7);
  EXPECT_NEAR(optimum(lb, bold, s).length_m, 20.0, 1e-12);  // straight through
}

TEST(OctomapUnknown, OutsideTheBoundsIsIgnored) {
  // Everything around the block is unknown; with a clearance larger than the half voxel the
  // boundary nodes must stay feasible (unknown space counts only inside the bounds).
  const fx::Scene s = fx::wallWithGap();
  const OctomapMap m = mapOf(s, {0.7, UnknownSpace::kOccupied});
  const Lattice l = m.lattice(s.geometry());
  EXPECT_TRUE(l.feasible(Index3(0, 0, 0)));
  EXPECT_TRUE(l.feasible(Index3(20, 8, 6)));
  // Inside smaller bounds the block is known, so the result is the same there.
  Box3 inner = s.bounds();
  inner.max.x() = 9;
  const OctomapMap mi(fx::buildTree(s), {0.7, UnknownSpace::kOccupied}, inner);
  EXPECT_TRUE(mi.isFree(Vec3(0.5, 0.5, 0.5)));
  EXPECT_FALSE(mi.isFree(Vec3(9.5, 0.5, 0.5))) << "outside the bounds";
}

TEST(OctomapUnknown, UnknownHoleInsideTheBoundsBlocksUnderTheSafePolicy) {
  fx::Scene s = fx::tunnel();
  s.voxel = [](int i, int j, int k) {
    return i == 10 && j == 4 && k == 4 ? fx::kUnknown : fx::kFree;  // one unknown voxel
  };
  const OctomapMap safe = mapOf(s, {0.0, UnknownSpace::kOccupied});
  EXPECT_FALSE(safe.isFree(Vec3(10.5, 4.5, 4.5)));
  EXPECT_TRUE(safe.isFree(Vec3(11.5, 4.5, 4.5)));
  EXPECT_FALSE(mapOf(s, {0.6, UnknownSpace::kOccupied}).isFree(Vec3(11.5, 4.5, 4.5)));
  EXPECT_TRUE(mapOf(s, {0.0, UnknownSpace::kFree}).isFree(Vec3(10.5, 4.5, 4.5)));
}

// --- clearance -----------------------------------------------------------------------------------

TEST(OctomapClearance, GapWideEnoughOrNot) {
  const fx::Scene s = fx::wallWithGap();
  // The gap is 1 m wide: a clearance of 0.5 m fits exactly (distance 0.5 is allowed) ...
  const OctomapMap fits = mapOf(s, {0.5, UnknownSpace::kOccupied});
  const Lattice lf = fits.lattice(s.geometry());
  EXPECT_EQ(countFeasible(lf), 21 * 9 * 7 - 9 * 7 + 1);
  EXPECT_NEAR(optimum(lf, fits, s).length_m, s.optimum, 1e-9);
  // ... 0.6 m does not: the planes either side of the wall go too, except in front of the gap.
  const OctomapMap tight = mapOf(s, {0.6, UnknownSpace::kOccupied});
  const Lattice lt = tight.lattice(s.geometry());
  EXPECT_EQ(countFeasible(lt), 21 * 9 * 7 - 3 * 9 * 7 + 2);
  EXPECT_TRUE(lt.feasible(Index3(9, 6, 5)));
  EXPECT_FALSE(lt.feasible(Index3(10, 6, 5)));
  EXPECT_NE(tight.whyNotFree(lt.position(Index3(10, 6, 5))).find("less than the clearance"),
            std::string::npos);
  const PlanResult none = optimum(lt, tight, s);
  EXPECT_EQ(none.status, Status::kNoPath);
}

TEST(OctomapClearance, MatchesBruteForceAtAnySpacing) {
  // Lattice spacing finer and coarser than the 1 m voxels, off the voxel grid.
  const fx::Scene s = fx::seamount();
  for (double c : {0.0, 0.8, 1.7})
    for (const Vec3& sp : {Vec3(0.7, 0.7, 0.7), Vec3(2.0, 1.5, 0.6), Vec3(3.0, 3.0, 2.5)}) {
      const OctomapMap m = mapOf(s, {c, UnknownSpace::kOccupied});
      const LatticeGeometry g = m.geometryWithSpacing(sp);
      expectSameFeasibility(m.lattice(g), bruteForce(s, g, c, true),
                            "clearance " + std::to_string(c) + " spacing " + detail::str(sp));
    }
}

TEST(OctomapClearance, MatchesBruteForceAtAnOddResolution) {
  // 0.3 m voxels (not a binary fraction), the block below z = 0, negative coordinates.
  fx::Scene s = fx::tunnel();
  s.res = 0.3;
  s.z0 = -2.7;
  for (double c : {0.0, 0.4})
    for (UnknownSpace u : {UnknownSpace::kOccupied, UnknownSpace::kFree}) {
      const OctomapMap m = mapOf(s, {c, u});
      for (const LatticeGeometry& g :
           {s.geometry(), m.geometryWithSpacing(Vec3(0.45, 0.5, 0.35))}) {
        const Lattice l = m.lattice(g);
        expectSameFeasibility(l, bruteForce(s, g, c, u == UnknownSpace::kOccupied),
                              "res 0.3, clearance " + std::to_string(c));
        expectSameFeasibility(l, Lattice::fromMap(m, g), "res 0.3 node by node");
      }
    }
  const OctomapMap m = mapOf(s);
  EXPECT_NEAR(optimum(m.lattice(s.geometry()), m, s).length_m, 0.3 * s.optimum, 1e-9);
}

TEST(OctomapClearance, SegmentsKeepTheClearance) {
  const fx::Scene s = fx::seamount();
  const double c = 1.2;
  const OctomapMap m = mapOf(s, {c, UnknownSpace::kOccupied});
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> x(0, 21), z(-10, 0);
  int free = 0, blocked = 0;
  for (int n = 0; n < 3000; ++n) {
    const Vec3 a(x(gen), x(gen), z(gen)), b = a + Vec3(x(gen) - 10.5, x(gen) - 10.5, 0) * 0.3;
    bool expect = s.bounds().contains(a) && s.bounds().contains(b);
    for (int k = 0; expect && k < 10; ++k)
      for (int j = 0; expect && j < 21; ++j)
        for (int i = 0; expect && i < 21; ++i) {
          if (s.voxel(i, j, k) != fx::kOcc) continue;
          const double d2 = detail::segmentBoxDist2(a, b, s.voxelBox(i, j, k));
          if (d2 == 0 || d2 < c * c) expect = false;
        }
    ASSERT_EQ(m.isSegmentFree(a, b), expect) << detail::str(a) << " -> " << detail::str(b);
    (expect ? free : blocked)++;
  }
  EXPECT_GT(free, 100);
  EXPECT_GT(blocked, 100);
}

TEST(OctomapGeometry, SegmentBoxDistanceIsExact) {
  // Against dense sampling of the segment (distance is 1-Lipschitz in the sample point).
  std::mt19937_64 gen(3);
  std::uniform_real_distribution<double> u(-3, 3);
  const Box3 box{Vec3(-1, -0.5, 0), Vec3(1, 0.5, 2)};
  for (int n = 0; n < 2000; ++n) {
    const Vec3 a(u(gen), u(gen), u(gen)), b(u(gen), u(gen), u(gen));
    const int samples = 4000;
    double sampled = kInf;
    for (int t = 0; t <= samples; ++t)
      sampled = std::min(sampled, detail::pointBoxDist2(a + (b - a) * (double(t) / samples), box));
    const double exact = detail::segmentBoxDist2(a, b, box);
    EXPECT_LE(exact, sampled + 1e-12);
    EXPECT_GE(std::sqrt(exact), std::sqrt(sampled) - (b - a).norm() / samples - 1e-12);
  }
  EXPECT_EQ(detail::segmentBoxDist2(Vec3(-2, 0, 1), Vec3(2, 0, 1), box), 0.0);  // through it
  EXPECT_DOUBLE_EQ(detail::segmentBoxDist2(Vec3(-2, 1.5, 3), Vec3(2, 1.5, 3), box), 2.0);
}

// Issue 10 item 1: a long segment through a thick wall was reported free at clearance 0 (491 of
// 10,001 evenly spaced points on it lie in occupied voxels): the distance of a piece of the
// segment inside a box was evaluated at the piece's end, a point on a face that rounding moves
// just outside, giving a tiny positive distance instead of 0.
TEST(OctomapGeometry, LongSegmentThroughAWallIsBlocked) {
  const fx::Scene s = fx::thickWall();
  const OctomapMap m = mapOf(s);
  const Vec3 a(2.5, 10.5, 5.5), b(43.24791183348605, 31.36106173426197, 2.5592642675220283);
  EXPECT_FALSE(m.isSegmentFree(a, b));
  EXPECT_FALSE(m.isSegmentFree(b, a));
  // Every voxel of the wall that the segment passes through is at distance exactly 0.
  EXPECT_EQ(detail::segmentBoxDist2(a, b, s.voxelBox(20, 19, 4)), 0.0);
  // Random long segments from one side of the wall to the other: never free.
  std::mt19937_64 gen(11);
  std::uniform_real_distribution<double> xl(0, 20), xr(22, 44), y(0, 32), z(0, 8);
  int wronglyFree = 0;
  for (int n = 0; n < 10000; ++n) {
    const Vec3 p(xl(gen), y(gen), z(gen)), q(xr(gen), y(gen), z(gen));
    wronglyFree += m.isSegmentFree(p, q);
  }
  EXPECT_EQ(wronglyFree, 0);
}

// Found by the property tests: a point exactly on a face of an occupied voxel, where OctoMap's key
// (floor(x / res)) selects the free voxel on the other side, was free at clearance 0 although it
// lies on the obstacle's boundary. Both voxels that touch a face are now visited.
TEST(OctomapGeometry, APointOnAnObstacleFaceIsNotFree) {
  const fx::Scene s = fx::thickWall();
  const OctomapMap m = mapOf(s);
  EXPECT_FALSE(m.isFree(Vec3(22, 8.5, 2.25)));  // the wall's face x = 22, free voxel beyond
  EXPECT_FALSE(m.isFree(Vec3(21.5, 32, 5.5)));  // the bounds' edge y = 32, unknown beyond
  EXPECT_FALSE(m.isFree(Vec3(20, 8.5, 2.25)));  // the face x = 20 (key of the wall voxel)
  EXPECT_TRUE(m.isFree(Vec3(22.000000001, 8.5, 2.25)));
  EXPECT_FALSE(m.isSegmentFree(Vec3(22, 1.5, 1.5), Vec3(22, 30.5, 6.5)));  // along the face
  EXPECT_NE(m.whyNotFree(Vec3(22, 8.5, 2.25)).find("boundary"), std::string::npos);
}

// Issue 13 item 8: the library's messages named a CLI flag (--unknown free), wrong for ROS and
// library users, and the node limit (2e9) disagreed with the lattice's (kMaxNodes = 2e8).
TEST(OctomapGeometry, MessagesNameTheOptionAndTheLatticeNodeLimitHolds) {
  const fx::Scene s = fx::wallWithGap();
  const OctomapMap m = mapOf(s);
  const std::string why = m.whyNotFree(Vec3(10.5, 2.5, 2.5));  // inside the wall
  const OctomapMap holes = mapOf(fx::wallWithGap(fx::kUnknown));
  const std::string unknown = holes.whyNotFree(Vec3(10.5, 2.5, 2.5));
  EXPECT_NE(unknown.find("unknown = free"), std::string::npos) << unknown;
  EXPECT_EQ(unknown.find("--"), std::string::npos) << unknown;
  EXPECT_NE(why.find("occupied voxel"), std::string::npos) << why;
  // 21 x 9 x 7 m at 0.005 m: 4200 x 1800 x 1400 = 1.06e10 nodes; at 0.01 m 1.3e9 (was
  // accepted up to 2e9 here, then refused by the lattice).
  for (const double spacing : {0.005, 0.01}) {
    try {
      m.geometryWithSpacing(Vec3::Constant(spacing));
      ADD_FAILURE() << "spacing " << spacing << " accepted";
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find("at most " + detail::str(LatticeGeometry::kMaxNodes)),
                std::string::npos)
          << e.what();
    }
  }
  EXPECT_NO_THROW(m.geometryWithSpacing(Vec3::Constant(0.05)).validate());  // 1.06e7 nodes
}

// The distance field's quick "free" (issue 12 item 4) never changes an answer: on random short
// and long segments over every scene, with and without clearance, isSegmentFree equals the exact
// test alone, and the field decides a good share of them.
TEST(OctomapGeometry, DistanceFieldAnswersEqualTheExactTest) {
  std::mt19937_64 gen(5);
  long long quick = 0, total = 0;
  for (const fx::Scene& s :
       {fx::wallWithGap(), fx::tunnel(), fx::overhang(), fx::seamount(), fx::thickWall()})
    for (const double c : {0.0, 0.7})
      for (const UnknownSpace u : {UnknownSpace::kOccupied, UnknownSpace::kFree}) {
        const OctomapMap m = mapOf(s, {c, u});
        const Box3 b = s.bounds();
        std::uniform_real_distribution<double> x(b.min.x(), b.max.x()), y(b.min.y(), b.max.y()),
            z(b.min.z(), b.max.z()), step(-1.5, 1.5);
        for (int n = 0; n < 1500; ++n) {
          const Vec3 p(x(gen), y(gen), z(gen));
          const Vec3 q =
              n % 3 ? p + Vec3(step(gen), step(gen), step(gen)) : Vec3(x(gen), y(gen), z(gen));
          if (!m.isFree(p) || !m.isFree(q)) continue;
          const bool exact = m.isSegmentFreeExactly(p, q);
          ASSERT_EQ(m.isSegmentFree(p, q), exact)
              << s.name << " " << detail::str(p) << " -> " << detail::str(q);
          ++total;
          quick += m.provenFreeByField(p, q);
        }
      }
  EXPECT_GT(total, 5000);
  EXPECT_GT(quick, total / 5) << "the field decides too few segments to be worth it";
}

TEST(OctomapGeometry, DefaultLatticeAndBounds) {
  const fx::Scene s = fx::wallWithGap();
  const OctomapMap m(fx::buildTree(s));  // bounds from the tree's known box
  EXPECT_TRUE(m.bounds().min.isApprox(s.bounds().min));
  EXPECT_TRUE(m.bounds().max.isApprox(s.bounds().max));
  const LatticeGeometry g = m.defaultGeometry();
  EXPECT_TRUE((g.shape == s.shape).all());  // one node per voxel centre
  EXPECT_TRUE(g.origin.isApprox(s.geometry().origin));
  // At most 200 nodes: 1 m gives 21·9·7 = 1323, 2 m gives 10·4·3 = 120.
  const LatticeGeometry coarse = m.defaultGeometry(200);
  EXPECT_EQ(coarse.size(), 120);
  EXPECT_DOUBLE_EQ(coarse.spacing.x(), 2.0);
  EXPECT_THROW(m.geometryWithSpacing(Vec3(0, 1, 1)), InvalidInput);
  // A region far too large for a lattice at the resolution still gets a default lattice.
  const OctomapMap wide(fx::buildTree(s), {},
                        Box3{Vec3(-3000, -3000, -3000), Vec3(3000, 3000, 3000)});
  const LatticeGeometry big = wide.defaultGeometry(1000000);
  EXPECT_LE(big.size(), 1000000);
  EXPECT_DOUBLE_EQ(big.spacing.x(), 60.0);  // 6000 m / 60 m: 100³ = 10⁶; 59 m: 101³ > 10⁶
  EXPECT_EQ(big.shape[0], 100);
  EXPECT_THROW(OctomapMap(fx::buildTree(s), {}, Box3{Vec3(0, 0, 0), Vec3(0, 1, 1)}), InvalidInput);
  EXPECT_THROW(OctomapMap(fx::buildTree(s), {}, Box3{Vec3(0, 0, 0), Vec3(1e9, 1, 1)}),
               InvalidInput);
  EXPECT_THROW(OctomapMap(fx::buildTree(s), {-1.0, UnknownSpace::kOccupied}), InvalidInput);
}

// --- bad trees -----------------------------------------------------------------------------------

class OctomapFiles : public ::testing::Test {
 protected:
  std::string dir_ = std::string(IACO3D_BINARY_DIR) + "/test_octomap_files";
  void SetUp() override { std::filesystem::create_directories(dir_); }
  std::string write(const std::string& name, const std::string& bytes) {
    const std::string p = dir_ + "/" + name;
    std::ofstream(p, std::ios::binary) << bytes;
    return p;
  }
  static std::string errorOf(const std::string& path) {
    try {
      readOcTree(path);
    } catch (const MapError& e) {
      return e.what();
    }
    return "";
  }
};

TEST_F(OctomapFiles, RoundTripBinaryAndFull) {
  const fx::Scene s = fx::tunnel();
  auto tree = fx::buildTree(s);
  ASSERT_TRUE(tree->writeBinary(dir_ + "/tunnel.bt"));
  ASSERT_TRUE(tree->write(dir_ + "/tunnel.ot"));
  const Lattice ref = OctomapMap(tree, {}, s.bounds()).lattice(s.geometry());
  for (const char* f : {"/tunnel.bt", "/tunnel.ot"}) {
    const OctomapMap m(readOcTree(dir_ + f), {}, s.bounds());
    expectSameFeasibility(m.lattice(s.geometry()), ref, f);
  }
}

TEST_F(OctomapFiles, SpecialFilesAreRefusedByNameAtOnce) {
  // Issue 25: /dev/zero behind a .bt link was read as one endless magic line (GBs of RSS); a
  // FIFO blocked in open(). Each is refused by kind before a byte is read, .bt and .ot alike.
  const std::string dir = dir_ + "/special";
  std::filesystem::remove_all(dir);
  for (const char* ext : {".bt", ".ot"})
    for (const iaco3d::test::SpecialFile& f : iaco3d::test::makeSpecialFiles(dir, ext)) {
      const std::string m = errorOf(f.path);
      EXPECT_NE(m.find(f.kind), std::string::npos) << f.path << ": " << m;
      EXPECT_NE(m.find("allowed a regular file"), std::string::npos) << m;
    }
  std::filesystem::remove_all(dir);
}

TEST_F(OctomapFiles, HeaderLinesAndTokensAreBounded) {
  // No newline after the magic text, a keyword or a value of 100,000 characters: refused, not
  // read into one string.
  const std::string magic = "# Octomap OcTree binary file";
  const std::string big(100000, 'x');
  EXPECT_NE(errorOf(write("long_line.bt", magic + big)).find("header line is longer than 4096"),
            std::string::npos);
  EXPECT_NE(errorOf(write("long_key.bt", magic + "\n" + big + " 1\n"))
                .find("header token is longer than 64"),
            std::string::npos);
  EXPECT_NE(errorOf(write("long_value.bt",
                          magic + "\nid OcTree\nsize " + std::string(100000, '9') + "\n"))
                .find("header token is longer than 64"),
            std::string::npos);
  EXPECT_NE(errorOf(write("bad_size.bt", magic + "\nid OcTree\nsize 12abc\nres 0.1\ndata\n"))
                .find("header keyword 'size' has no valid value"),
            std::string::npos);
}

TEST_F(OctomapFiles, BadFilesGiveClearErrors) {
  EXPECT_NE(errorOf(dir_ + "/missing.bt").find("cannot open"), std::string::npos);
  EXPECT_NE(errorOf(write("text.bt", "hello\nworld\n")).find("not an OctoMap .bt"),
            std::string::npos);
  EXPECT_NE(errorOf(write("tree.txt", "x")).find("must end in .bt"), std::string::npos);
  // Truncated: a valid file cut in the middle of its node data.
  auto tree = fx::buildTree(fx::tunnel());
  std::ostringstream os;
  tree->writeBinaryConst(os);
  const std::string full = os.str();
  EXPECT_NE(errorOf(write("cut.bt", full.substr(0, full.size() - 7))).find("truncated"),
            std::string::npos);
  // Damaged: every node claims an inner child, down past the 16 levels (OctoMap's own reader
  // would recurse without end).
  const std::string header = full.substr(0, full.find("data\n") + 5);
  std::string deep = header;
  for (int n = 0; n < 40; ++n) deep += std::string("\x03\x00", 2);
  EXPECT_NE(errorOf(write("deep.bt", deep)).find("depth 16"), std::string::npos);
  // Empty tree: a valid file with no node.
  octomap::OcTree empty(0.5);
  ASSERT_TRUE(empty.writeBinary(dir_ + "/empty.bt"));
  EXPECT_NE(errorOf(dir_ + "/empty.bt").find("empty"), std::string::npos);
  EXPECT_THROW(OctomapMap(std::make_shared<octomap::OcTree>(0.5)), MapError);
  // Another tree type in a .ot file.
  octomap::ColorOcTree color(0.5);
  color.updateNode(octomap::point3d(1, 1, 1), true);
  ASSERT_TRUE(color.write(dir_ + "/color.ot"));
  EXPECT_NE(errorOf(dir_ + "/color.ot").find("ColorOcTree"), std::string::npos);
  // Declared size disagrees with the data.
  std::string lying = full;
  lying.replace(lying.find("size "), std::string("size ").size(), "size 1");
  EXPECT_NE(errorOf(write("lying.bt", lying)).find("declares"), std::string::npos);
}

TEST_F(OctomapFiles, StartInsideOccupiedOrOutsideIsAClearError) {
  const fx::Scene s = fx::wallWithGap();
  const OctomapMap m = mapOf(s);
  const Lattice l = m.lattice(s.geometry());
  try {
    snapToLattice(l, m, Vec3(10.4, 3.3, 2.2), "start");
    ADD_FAILURE();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("occupied voxel"), std::string::npos) << e.what();
  }
  try {
    snapToLattice(l, m, Vec3(30, 3, 2), "goal");
    ADD_FAILURE();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("outside the lattice"), std::string::npos) << e.what();
  }
  EXPECT_NE(m.whyNotFree(Vec3(30, 3, 2)).find("outside the bounds"), std::string::npos);
  // On the lattice's outer boundary (half a spacing beyond the first node): kept, not rejected.
  const Lattice coarse = m.lattice(m.geometryWithSpacing(Vec3(2, 2, 2)));
  const Vec3 edge = coarse.geometry().origin - coarse.geometry().spacing / 2 + Vec3(0, 1, 1);
  EXPECT_EQ(snapToLattice(coarse, m, edge, "start")[0], 0);
}

// --- the CLI on a tree ---------------------------------------------------------------------------

int runCli(const std::string& args) {
  const std::string cmd = std::string(IACO3D_BINARY_DIR) + "/iaco3d_plan " + args + " >" +
                          IACO3D_BINARY_DIR + "/test_octomap_cli.log 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST_F(OctomapFiles, CliPlansOnABtFile) {
  const fx::Scene s = fx::wallWithGap();
  ASSERT_TRUE(fx::buildTree(s)->writeBinary(dir_ + "/wall.bt"));
  const std::string json = dir_ + "/wall.json";
  ASSERT_EQ(runCli("--map " + dir_ +
                   "/wall.bt --start 0.5,4.5,3.5 --goal 20.5,4.5,3.5 "
                   "--algorithm optimal --json " +
                   json),
            0);
  const auto doc = nlohmann::json::parse(std::ifstream(json));
  EXPECT_NEAR(doc["optimum_length_m"].get<double>(), s.optimum, 1e-9);
  EXPECT_EQ(doc["lattice"]["shape"], nlohmann::json({21, 9, 7}));
  EXPECT_EQ(doc["runs"][0]["path"][10]["index"], nlohmann::json({10, 6, 5}));
  // The unknown policy and the clearance reach the map: 0.6 m does not fit the gap.
  EXPECT_EQ(runCli("--map " + dir_ +
                   "/wall.bt --start-index 0,4,3 --goal-index 20,4,3 "
                   "--clearance 0.6"),
            3);
  EXPECT_EQ(runCli("--map " + dir_ +
                   "/wall.bt --start-index 0,4,3 --goal-index 20,4,3 "
                   "--unknown free --algorithm optimal"),
            0);
  EXPECT_EQ(runCli("--map " + dir_ + "/wall.bt --start 10.5,1.5,1.5 --goal 20.5,4.5,3.5"), 2);
  EXPECT_EQ(runCli("--map " + write("junk.bt", "junk") +
                   " --start-index 0,4,3 --goal-index "
                   "20,4,3"),
            2);
  EXPECT_EQ(runCli("--map " + dir_ +
                   "/wall.bt --start-index 0,4,3 --goal-index 20,4,3 "
                   "--min-depth 5"),
            2);
  EXPECT_EQ(runCli("--map " + dir_ +
                   "/wall.bt --start-index 0,4,3 --goal-index 20,4,3 "
                   "--bounds-min 0,0,0 --bounds-max 21,9,7 --spacing 1,1,1 --algorithm optimal"),
            0);
}

}  // namespace

namespace {
TEST(OctomapExample, BundledTreeIsTheFixture) {
  // data/octomap_gap_and_overhang.bt is written by scripts/make_octomap_examples.sh from the
  // fixture; it must not drift from it.
  const iaco3d::fixtures::Scene s = iaco3d::fixtures::gapAndOverhang();
  const iaco3d::OctomapMap file(
      iaco3d::readOcTree(std::string(IACO3D_SOURCE_DIR) + "/data/octomap_gap_and_overhang.bt"));
  const iaco3d::OctomapMap code(iaco3d::fixtures::buildTree(s));
  EXPECT_TRUE(file.bounds().min.isApprox(s.bounds().min));
  EXPECT_TRUE(file.bounds().max.isApprox(s.bounds().max));
  expectSameFeasibility(file.lattice(s.geometry()), code.lattice(s.geometry()), "bundled .bt");
}
}  // namespace
