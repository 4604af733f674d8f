// One conformance suite for every map source: the same planner checks run against the
// bathymetry source and (when OctoMap is found) the OctoMap source.
//
//   * the exact optimum and every colony path are valid: one plane per step inside the move
//     window, feasible nodes only, every segment free on the map, start and goal exact;
//   * no colony beats the exact optimum, and seeded colonies stay within a loose bound of it;
//   * the same seed gives the same path, bit for bit;
//   * a goal that cannot be reached is a status (kNoPath), never an exception or a hang;
//   * an infeasible or outside start is a clear InvalidInput;
//   * the lattice's feasibility is exactly the map's isFree() at every node.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "iaco3d/iaco3d.hpp"

#ifdef IACO3D_HAVE_OCTOMAP
#include "iaco3d/maps/octomap.hpp"
#include "octomap_fixtures.hpp"
#endif

namespace {

using namespace iaco3d;

/// One planning problem on a map source.
template <class Map>
struct Case {
  std::string name;
  std::shared_ptr<const Map> map;
  Lattice lattice;
  Index3 start, goal;
};

/// Heightmap scenes built in code, plus the real shelf of data/.
struct BathymetrySource {
  using Map = BathymetryMap;
  static Case<Map> make(std::string name, BathymetryGrid grid, const LatticeGeometry& g, Index3 s,
                        Index3 t) {
    auto map = std::make_shared<const Map>(std::move(grid));
    Lattice lattice = Lattice::fromMap(*map, g);
    return {std::move(name), map, std::move(lattice), s, t};
  }
  static LatticeGeometry voxelCentres(int nx, int ny, int nz, double z0) {
    LatticeGeometry g;
    g.origin = Vec3(0.5, 0.5, z0 + 0.5);
    g.shape = Index3(nx, ny, nz);
    return g;
  }
  /// A ridge across the block at i = 10 with a deep saddle at j = 6.
  static BathymetryGrid ridge() {
    BathymetryGrid g;
    g.elevation = Eigen::ArrayXXd::Constant(21, 9, -10.0);
    for (int j = 0; j < 9; ++j) g.elevation(10, j) = j == 6 ? -8.0 : -1.0;
    return g;
  }
  static BathymetryGrid seamount() {
    BathymetryGrid g;
    g.elevation.resize(21, 21);
    for (int j = 0; j < 21; ++j)
      for (int i = 0; i < 21; ++i)
        g.elevation(i, j) = -10.0 + std::max(1.0, 8.5 - 0.9 * std::hypot(i - 10.0, j - 10.0));
    return g;
  }
  static std::vector<Case<Map>> cases() {
    std::vector<Case<Map>> out;
    out.push_back(make("ridge_saddle", ridge(), voxelCentres(21, 9, 10, -10), Index3(0, 2, 1),
                       Index3(20, 2, 1)));
    out.push_back(make("seamount", seamount(), voxelCentres(21, 21, 10, -10), Index3(0, 10, 2),
                       Index3(20, 10, 2)));
    auto shelf = std::make_shared<const Map>(
        readEsriAscii(std::string(IACO3D_SOURCE_DIR) + "/data/a_flat_shelf_21x21.asc"));
    Lattice l = Lattice::fromMap(*shelf, shelf->defaultGeometry(11));
    out.push_back({"data_a_flat_shelf", shelf, std::move(l), Index3(0, 10, 5), Index3(20, 4, 6)});
    return out;
  }
  /// A ridge that reaches above the surface everywhere: no path.
  static Case<Map> blocked() {
    BathymetryGrid g = ridge();
    for (int j = 0; j < 9; ++j) g.elevation(10, j) = 5.0;
    return make("sealed_ridge", g, voxelCentres(21, 9, 10, -10), Index3(0, 2, 1), Index3(20, 2, 1));
  }
  /// A position inside the seabed of the first case.
  static Vec3 insideObstacle() { return Vec3(10.5, 2.5, -5.0); }
};

#ifdef IACO3D_HAVE_OCTOMAP
/// Occupancy trees built in code (test/octomap_fixtures.hpp).
struct OctomapSource {
  using Map = OctomapMap;
  static Case<Map> make(const fixtures::Scene& s, OctomapOptions o = {}) {
    auto map = std::make_shared<const Map>(fixtures::buildTree(s), o, s.bounds());
    Lattice lattice = map->lattice(s.geometry());
    return {s.name, map, std::move(lattice), s.start, s.goal};
  }
  static std::vector<Case<Map>> cases() {
    return {make(fixtures::wallWithGap()), make(fixtures::tunnel()), make(fixtures::overhang()),
            make(fixtures::seamount()), make(fixtures::gapAndOverhang())};
  }
  static Case<Map> blocked() { return make(fixtures::sealedWall()); }
  /// A position inside the wall of the first case.
  static Vec3 insideObstacle() { return Vec3(10.5, 2.5, 3.5); }
};
#endif

template <class Source>
class Conformance : public ::testing::Test {
 protected:
  using Map = typename Source::Map;

  static PlannerOptions options(Algorithm a, std::uint64_t seed) {
    PlannerOptions o;
    o.algorithm = a;
    o.colony.seed = seed;
    o.colony.ants = 10;
    o.colony.iterations = 60;
    o.time_limit_s = kInf;
    return o;
  }

  /// Asserts that a result is a valid path of the case under the search options.
  static void expectValidPath(const Case<Map>& c, const SearchGraph& g, const PlanResult& r) {
    ASSERT_TRUE(bool(r)) << c.name;
    ASSERT_EQ(r.indices.size(), r.positions.size());
    ASSERT_EQ(int(r.indices.size()), g.planes()) << c.name << ": one node per plane";
    EXPECT_TRUE((r.indices.front() == c.start).all()) << c.name << ": start not exact";
    EXPECT_TRUE((r.indices.back() == c.goal).all()) << c.name << ": goal not exact";
    const int main = g.axis() == Axis::kX ? 0 : 1, lat = 1 - main;
    const SearchOptions& so = g.options();
    double length = 0;
    for (std::size_t n = 0; n < r.indices.size(); ++n) {
      const Index3& a = r.indices[n];
      EXPECT_TRUE(c.lattice.feasible(a)) << c.name << ": node " << detail::str(a);
      EXPECT_TRUE(c.map->isFree(r.positions[n])) << c.name << ": node " << detail::str(a);
      EXPECT_TRUE(r.positions[n].isApprox(c.lattice.position(a)));
      if (n == 0) continue;
      const Index3& p = r.indices[n - 1];
      EXPECT_EQ(a[main] - p[main], g.sign()) << c.name << ": not one plane ahead";
      EXPECT_LE(std::abs(a[lat] - p[lat]), so.window_lateral) << c.name;
      EXPECT_LE(std::abs(a[2] - p[2]), so.window_vertical) << c.name;
      EXPECT_TRUE(c.map->isSegmentFree(r.positions[n - 1], r.positions[n]))
          << c.name << ": segment " << detail::str(p) << " -> " << detail::str(a) << " blocked";
      length += (r.positions[n] - r.positions[n - 1]).norm();
    }
    EXPECT_NEAR(r.length_m, length, 1e-9 * length) << c.name;
  }
};

#ifdef IACO3D_HAVE_OCTOMAP
using Sources = ::testing::Types<BathymetrySource, OctomapSource>;
#else
using Sources = ::testing::Types<BathymetrySource>;
#endif
TYPED_TEST_SUITE(Conformance, Sources);

TYPED_TEST(Conformance, LatticeIsTheMapAtEveryNode) {
  for (const auto& c : TypeParam::cases()) {
    const LatticeGeometry& g = c.lattice.geometry();
    long long feasible = 0;
    for (int k = 0; k < g.shape[2]; ++k)
      for (int j = 0; j < g.shape[1]; ++j)
        for (int i = 0; i < g.shape[0]; ++i) {
          const Index3 n(i, j, k);
          const bool free = c.map->isFree(g.position(n));
          ASSERT_EQ(c.lattice.feasible(n), free) << c.name << " node " << detail::str(n);
          ASSERT_EQ(c.map->whyNotFree(g.position(n)).empty(), free) << c.name;
          feasible += free;
        }
    EXPECT_GT(feasible, 0) << c.name;
    EXPECT_LT(feasible, g.size()) << c.name << ": a fixture with no obstacle tests nothing";
  }
}

TYPED_TEST(Conformance, OptimumIsAValidPath) {
  for (const auto& c : TypeParam::cases()) {
    const SearchGraph g(c.lattice, *c.map, c.start, c.goal, SearchOptions{});
    ASSERT_TRUE(g.reachable()) << c.name;
    const PlanResult r = planOptimal(g);
    EXPECT_EQ(r.status, Status::kSuccess) << c.name;
    this->expectValidPath(c, g, r);
    // The straight line is a lower bound; every fixture has an obstacle on it or a window limit.
    const double straight = (c.lattice.position(c.goal) - c.lattice.position(c.start)).norm();
    EXPECT_GE(r.length_m, straight * (1 - 1e-12)) << c.name;
  }
}

/// Mean length [m] of `walks` uniform random walks over the graph's successors (seeded): what a
/// colony whose heuristic and pheromone carry no information would find.
double randomWalkMean(const SearchGraph& g, int walks) {
  Rng rng(12345);
  double sum = 0;
  for (int w = 0; w < walks; ++w) {
    int node = g.startId();
    std::vector<int> ids{node};
    while (node != g.goalId()) {
      const int n = g.successorCount(node);
      const int pick = std::min(n - 1, int(rng.uniform() * n));
      node = g.target(node, g.moves()[g.successorsBegin(node)[pick]]);
      ids.push_back(node);
    }
    sum += g.length(ids);
  }
  return sum / walks;
}

// Both colonies on every case, 5 seeds each: every path is valid and never shorter than the exact
// optimum of the same graph (which would mean an invalid path or a wrong optimum); the history
// is the best length so far, so it never rises and ends at the returned length. Each colony sees
// 600 paths: its best beats the mean of blind random walks on the same graph, which a colony
// that returned an arbitrary path (not its best) would not. (The mean gap is recorded as a test
// property; it is a figure of the planner, not of the map source.)
TYPED_TEST(Conformance, ColoniesFindValidPathsNotShorterThanTheOptimum) {
  for (const auto& c : TypeParam::cases()) {
    const SearchGraph g(c.lattice, *c.map, c.start, c.goal, SearchOptions{});
    const double opt = planOptimal(g).length_m;
    for (Algorithm a : {Algorithm::kIaco, Algorithm::kAco}) {
      const double blind = randomWalkMean(g, 200);
      double sum = 0, best = kInf;
      const int seeds = 5;
      for (int s = 1; s <= seeds; ++s) {
        const PlanResult r = plan(g, this->options(a, std::uint64_t(s)));
        ASSERT_EQ(r.status, Status::kSuccess) << c.name << " " << toString(a) << " seed " << s;
        this->expectValidPath(c, g, r);
        EXPECT_GE(r.length_m, opt * (1 - 1e-12)) << c.name << " " << toString(a);
        EXPECT_EQ(r.seed, std::uint64_t(s));
        ASSERT_FALSE(r.history.empty());
        for (std::size_t n = 1; n < r.history.size(); ++n)
          EXPECT_LE(r.history[n], r.history[n - 1]) << c.name << " " << toString(a);
        EXPECT_EQ(r.history.back(), r.length_m) << c.name << " " << toString(a);
        sum += r.length_m;
        best = std::min(best, r.length_m);
      }
      EXPECT_LT(best, blind) << c.name << " " << toString(a) << ": optimum " << opt
                             << ", random walk " << blind;
      ::testing::Test::RecordProperty(c.name + "_" + toString(a) + "_mean_gap",
                                      std::to_string(sum / seeds / opt - 1));
    }
  }
}

TYPED_TEST(Conformance, SameSeedSamePathBitForBit) {
  for (const auto& c : TypeParam::cases()) {
    const SearchGraph g(c.lattice, *c.map, c.start, c.goal, SearchOptions{});
    for (Algorithm a : {Algorithm::kIaco, Algorithm::kAco}) {
      const PlanResult r1 = plan(g, this->options(a, 42));
      // A second graph from the same inputs: determinism must not hinge on one object.
      const SearchGraph g2(c.lattice, *c.map, c.start, c.goal, SearchOptions{});
      const PlanResult r2 = plan(g2, this->options(a, 42));
      ASSERT_EQ(r1.indices.size(), r2.indices.size()) << c.name;
      for (std::size_t n = 0; n < r1.indices.size(); ++n)
        EXPECT_TRUE((r1.indices[n] == r2.indices[n]).all()) << c.name << " node " << n;
      EXPECT_EQ(std::memcmp(&r1.length_m, &r2.length_m, sizeof(double)), 0) << c.name;
      EXPECT_EQ(r1.history, r2.history) << c.name;
    }
  }
}

TYPED_TEST(Conformance, UnreachableGoalIsAStatusNotAnError) {
  const auto c = TypeParam::blocked();
  const SearchGraph g(c.lattice, *c.map, c.start, c.goal, SearchOptions{});
  EXPECT_FALSE(g.reachable());
  for (Algorithm a : {Algorithm::kIaco, Algorithm::kAco, Algorithm::kOptimal}) {
    PlanResult r;
    ASSERT_NO_THROW(r = plan(g, this->options(a, 1))) << toString(a);
    EXPECT_EQ(r.status, Status::kNoPath) << toString(a);
    EXPECT_FALSE(bool(r)) << toString(a);
  }
}

TYPED_TEST(Conformance, InfeasibleOrOutsideStartIsAClearError) {
  const auto c = TypeParam::cases().front();
  const Vec3 inside = TypeParam::insideObstacle();
  EXPECT_FALSE(c.map->isFree(inside));
  EXPECT_FALSE(c.map->whyNotFree(inside).empty());
  try {
    snapToLattice(c.lattice, *c.map, inside, "start");
    ADD_FAILURE() << "no exception for a start inside an obstacle";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("infeasible"), std::string::npos) << e.what();
  }
  const Vec3 far = c.lattice.position(c.lattice.shape() - 1) + Vec3(1000, 0, 0);
  EXPECT_THROW(snapToLattice(c.lattice, *c.map, far, "start"), InvalidInput);
  EXPECT_FALSE(c.map->isFree(far));
  EXPECT_THROW(
      SearchGraph(c.lattice, *c.map, c.lattice.geometry().nearest(inside), c.goal, SearchOptions{}),
      InvalidInput);
}

// The traits the front ends read (maps/map_traits.hpp, issue 20 item 6): the ROS node's frame
// name, default origin and map markers come from them alone, so every source has them.
TYPED_TEST(Conformance, TraitsNameTheFrameBoundTheLatticeAndGiveTheCellsThatDrawIt) {
  using Traits = MapTraits<typename TestFixture::Map>;
  EXPECT_GT(std::string(Traits::kFrame).size(), 0u);
  for (const auto& c : TypeParam::cases()) {
    const Box3 b = Traits::bounds(*c.map);
    EXPECT_TRUE(b.solid()) << c.name;
    const LatticeGeometry& g = c.lattice.geometry();
    for (const Index3& n : {Index3(0, 0, 0), Index3(g.shape - 1)}) {  // across: every node
      const Vec3 p = g.position(n);
      EXPECT_TRUE(b.contains(Vec3(p.x(), p.y(), b.min.z())))
          << c.name << ": node " << detail::str(n) << " outside the bounds";
    }
    for (const Index3& n : {c.start, c.goal})  // in depth too: every free node
      EXPECT_TRUE(b.contains(g.position(n)))
          << c.name << ": free node " << detail::str(n) << " outside the bounds";
    const Vec3 corner = lowerLeftCorner(*c.map);
    EXPECT_EQ(corner, Vec3(b.min.x(), b.min.y(), 0)) << c.name;
    EXPECT_STREQ(gridFrameName(*c.map), Traits::kFrame);
    if constexpr (Traits::kCells == MapCells::kSeabedGrid) {
      const BathymetryGrid& grid = Traits::seabed(*c.map);
      EXPECT_GT(grid.elevation.size(), 0) << c.name;
      EXPECT_EQ(corner, Vec3(grid.xll, grid.yll, 0)) << c.name << ": the grid's own corner";
    } else {
      EXPECT_EQ(&Traits::octree(*c.map), c.map.get()) << c.name;
    }
  }
}

}  // namespace
