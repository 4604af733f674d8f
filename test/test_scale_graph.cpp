// Scale (issue 12): the fast graph build (the bathymetry map's SegmentFan deciding the segments
// over one footprint at once, and the nodes out of reach of start or goal left unchecked) builds
// exactly the graph of the plain definition: every edge checked with the exact
// BathymetryMap::isSegmentFree, every node, then pruned to the start–goal paths. On random
// grids (NODATA, clearance, depth limit, windows, both axes and signs): the same live nodes, the
// same successors in the same order, the same optimum; and a fan never calls a segment free
// that the exact test calls blocked.
#include <gtest/gtest.h>

#include <limits>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "fixtures.hpp"
#include "iaco3d/iaco3d.hpp"

namespace iaco3d::test {
namespace {

/// The bathymetry map seen through the map concept only (no segmentFan): the graph then asks
/// isSegmentFree of every segment, the plain exact path.
struct ExactOnly {
  const BathymetryMap* map;
  bool isFree(const Vec3& p) const { return map->isFree(p); }
  bool isSegmentFree(const Vec3& a, const Vec3& b) const { return map->isSegmentFree(a, b); }
  std::string whyNotFree(const Vec3& p) const { return map->whyNotFree(p); }
};

/// A rough random seabed: a slope plus cell noise, some NODATA cells.
BathymetryMap randomMap(std::uint64_t seed, BathymetryOptions opts) {
  const int nx = 6 + int(unit(seed * 7 + 1) * 8), ny = 6 + int(unit(seed * 7 + 2) * 8);
  BathymetryGrid g;
  g.cell = 50 + 200 * unit(seed * 7 + 3);
  g.xll = 1000 * unit(seed * 7 + 4);
  g.yll = 5e6 * unit(seed * 7 + 5);
  g.elevation.resize(nx, ny);
  const double nodata = unit(seed * 7 + 6) < 0.5 ? 0.03 : 0.0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const std::uint64_t c = seed * 1000003 + std::uint64_t(j * nx + i);
      g.elevation(i, j) = unit(c * 3 + 1) < nodata ? std::numeric_limits<double>::quiet_NaN()
                                                   : -400 + 15 * (i + j) - 250 * unit(c * 3 + 2);
    }
  g.elevation(0, 0) = -500;  // some water, whatever the noise
  return BathymetryMap(std::move(g), opts);
}

/// The plain definition of the graph's edges: every move of every feasible node whose target is
/// feasible and whose segment the exact test calls free; then only the edges between nodes on
/// some start–goal path. Returns, per plane-frame node, its live flag then its move indices.
std::vector<int> referenceGraph(const SearchGraph& g, const BathymetryMap& map) {
  const Lattice& lat = g.lattice();
  const int N = g.nodeCount(), plane = g.nu() * g.nv();
  std::vector<std::vector<int>> edges{std::size_t(N)};
  for (int a = 0; a + plane < N; ++a) {
    if (!lat.feasible(g.index(a))) continue;
    const int u = (a / g.nv()) % g.nu(), v = a % g.nv();
    for (std::size_t m = 0; m < g.moves().size(); ++m) {
      const Move& mv = g.moves()[m];
      if (u + mv.du < 0 || u + mv.du >= g.nu() || v + mv.dv < 0 || v + mv.dv >= g.nv()) continue;
      const int b = a + mv.delta;
      if (!lat.feasible(g.index(b))) continue;
      if (g.options().edge_check && !map.isSegmentFree(g.position(a), g.position(b))) continue;
      edges[std::size_t(a)].push_back(int(m));
    }
  }
  std::vector<char> toGoal(std::size_t(N), 0), fromStart(std::size_t(N), 0);
  toGoal[std::size_t(g.goalId())] = 1;
  for (int a = N - 1; a >= 0; --a)
    for (int m : edges[std::size_t(a)])
      if (toGoal[std::size_t(a + g.moves()[std::size_t(m)].delta)]) toGoal[std::size_t(a)] = 1;
  fromStart[std::size_t(g.startId())] = 1;
  std::vector<int> out;
  for (int a = 0; a < N; ++a) {
    const bool live = fromStart[std::size_t(a)] && toGoal[std::size_t(a)];
    out.push_back(live ? 1 : 0);
    if (live)
      for (int m : edges[std::size_t(a)]) {
        const int b = a + g.moves()[std::size_t(m)].delta;
        if (!toGoal[std::size_t(b)]) continue;
        out.push_back(m);
        fromStart[std::size_t(b)] = 1;
      }
    out.push_back(-1);
  }
  return out;
}

std::vector<int> graphOf(const SearchGraph& g) {
  std::vector<int> out;
  for (int n = 0; n < g.nodeCount(); ++n) {
    out.push_back(g.liveIndex(n) >= 0 ? 1 : 0);
    for (auto e = g.successorsBegin(n); e != g.successorsEnd(n); ++e) out.push_back(int(*e));
    out.push_back(-1);
  }
  return out;
}

/// A feasible node of column (i, j), searching the levels from a random one; nullopt if none.
std::optional<Index3> feasibleIn(const Lattice& lat, int i, int j, std::uint64_t seed) {
  const int nz = lat.shape()[2], k0 = int(unit(seed) * nz);
  for (int d = 0; d < nz; ++d)
    if (lat.feasible(Index3(i, j, (k0 + d) % nz))) return Index3(i, j, (k0 + d) % nz);
  return std::nullopt;
}

TEST(ScaleGraph, FastBuildEqualsThePlainExactGraphOnRandomGrids) {
  int compared = 0, reachable = 0;
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    BathymetryOptions bo;
    bo.clearance = seed % 3 == 0 ? 0.0 : 40 * unit(seed * 11 + 1);
    bo.min_depth = seed % 4 == 0 ? 30.0 : 0.0;
    const BathymetryMap map = randomMap(seed, bo);
    const LatticeGeometry base = map.defaultGeometry(6 + int(seed % 9));
    const double step = map.grid().cell * (0.3 + unit(seed * 11 + 2));
    const LatticeGeometry geo = map.geometryWithSpacing(Vec3(step, step, base.spacing.z()));
    const Lattice lat = Lattice::fromMap(map, geo, 1);
    const Index3 s = lat.shape() - 1;
    const bool alongY = seed % 2 == 0, reverse = seed % 5 == 0;
    auto column = [&](double f, double across) {
      const int m = int(std::lround(f * s[alongY ? 1 : 0]));
      const int c = int(std::lround(across * s[alongY ? 0 : 1]));
      return alongY ? std::pair<int, int>(c, m) : std::pair<int, int>(m, c);
    };
    const auto [si, sj] = column(reverse ? 1.0 : 0.0, unit(seed * 11 + 3));
    const auto [gi, gj] = column(reverse ? 0.0 : 1.0, unit(seed * 11 + 4));
    const auto start = feasibleIn(lat, si, sj, seed * 11 + 5);
    const auto goal = feasibleIn(lat, gi, gj, seed * 11 + 6);
    if (!start || !goal || (si == gi && sj == gj)) continue;
    SearchOptions so;
    so.window_lateral = int(seed % 4);
    so.window_vertical = int((seed / 4) % 4);
    so.edge_check = seed % 7 != 0;
    for (int threads : {1, 3}) {
      so.threads = threads;
      const std::string what =
          "seed " + std::to_string(seed) + ", threads " + std::to_string(threads);
      const SearchGraph fast(lat, map, *start, *goal, so);
      const SearchGraph exact(lat, ExactOnly{&map}, *start, *goal, so);
      const std::vector<int> ref = referenceGraph(fast, map);
      ASSERT_EQ(graphOf(fast), ref) << what;
      ASSERT_EQ(graphOf(exact), ref) << what;
      ASSERT_EQ(fast.liveNodeCount(), exact.liveNodeCount()) << what;
      const PlanResult a = planOptimal(fast), b = planOptimal(exact);
      ASSERT_EQ(a.status, b.status) << what;
      ASSERT_EQ(a.length_m, b.length_m) << what;  // bit for bit
      reachable += fast.reachable();
      ++compared;
    }
  }
  EXPECT_GE(compared, 60);   // most seeds give a request
  EXPECT_GE(reachable, 20);  // and many of them a path
}

TEST(ScaleGraph, AFanNeverCallsFreeWhatTheExactTestBlocks) {
  long long decided = 0, undecided = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    BathymetryOptions bo;
    bo.clearance = seed % 2 ? 0.0 : 25.0;
    const BathymetryMap map = randomMap(seed, bo);
    const BathymetryGrid& g = map.grid();
    const std::vector<double> climbs{-80, -13.7, 0, 9.25, 120};
    for (int s = 0; s < 200; ++s) {
      const std::uint64_t c = seed * 100000 + std::uint64_t(s) * 10;
      const Vec3 a(g.xll + unit(c + 1) * (g.xmax() - g.xll),
                   g.yll + unit(c + 2) * (g.ymax() - g.yll), 0);
      const Vec3 b(a.x() + (unit(c + 3) - 0.5) * 4 * g.cell,
                   a.y() + (unit(c + 4) - 0.5) * 4 * g.cell, 0);
      if (!(b.x() >= g.xll && b.x() <= g.xmax() && b.y() >= g.yll && b.y() <= g.ymax())) continue;
      const SegmentFan fan = map.segmentFan(a, b, climbs);
      for (int r = 0; r < int(climbs.size()); ++r)
        for (int z = 0; z < 40; ++z) {
          // Heights around the seabed, many of them right at the threshold.
          const double za = -500 + 500 * unit(c + 5 + std::uint64_t(z) * 7 + std::uint64_t(r));
          const Vec3 pa(a.x(), a.y(), za), pb(b.x(), b.y(), za + climbs[std::size_t(r)]);
          if (!map.isFree(pa) || !map.isFree(pb)) continue;
          const int v = fan.verdict(za, r);
          const bool noData = g.elevation.hasNaN();
          if (v == SegmentFan::kUndecided) {
            undecided += !noData;
            continue;
          }
          decided += !noData;
          ASSERT_EQ(v == SegmentFan::kFree, map.isSegmentFree(pa, pb))
              << "seed " << seed << " segment " << s << " climb " << r << " za " << za;
        }
    }
  }
  // Without NODATA the fan decides nearly every segment itself.
  EXPECT_GT(decided, 100 * undecided) << decided << " decided, " << undecided << " undecided";
}

TEST(ScaleGraph, ParallelForKeepsSmallInputsOnTheCallingThread) {
  auto threadsUsed = [](std::size_t n, int threads, std::size_t grain) {
    std::mutex m;
    std::set<std::thread::id> ids;
    std::vector<int> hits(n, 0);
    parallelFor(
        n, threads,
        [&](std::size_t i) {
          ++hits[i];
          const std::lock_guard<std::mutex> lock(m);
          ids.insert(std::this_thread::get_id());
        },
        grain);
    for (int h : hits) EXPECT_EQ(h, 1);  // every item once, whatever the grain
    return std::pair<std::size_t, bool>(ids.size(), ids.count(std::this_thread::get_id()) > 0);
  };
  EXPECT_EQ(threadsUsed(10, 4, 20), (std::pair<std::size_t, bool>(1, true)));  // below one grain
  EXPECT_EQ(threadsUsed(0, 4, 1).first, 0u);
  EXPECT_LE(threadsUsed(10, 4, 4).first, 2u);  // two blocks of at least 4 items
  EXPECT_LE(threadsUsed(1000, 3, 1).first, 3u);
}

TEST(ScaleGraph, ALatticeLargeEnoughForThreadsGivesTheSameGraphAndPathsForAnyCount) {
  // 60 × 60 × 30 nodes: enough candidate moves a plane that the build uses every thread.
  const BathymetryMap map(readEsriAscii(sourcePath("data/b_steep_slope_21x21.asc")));
  const LatticeGeometry base = map.defaultGeometry(30);
  const LatticeGeometry geo = map.geometryWithSpacing(Vec3(350, 350, base.spacing.z()));
  const Lattice lat = Lattice::fromMap(map, geo, 1);
  ASSERT_EQ(lat.shape()[0], 60);
  const Index3 start(0, 48, 12), goal(59, 12, 24);
  ASSERT_TRUE(lat.feasible(start) && lat.feasible(goal));
  PlannerOptions o;
  o.colony.iterations = 30;
  std::vector<int> ref;
  std::vector<PlanResult> refPaths;
  for (int threads : {1, 2, 3}) {
    o.search.threads = threads;
    const SearchGraph g(lat, map, start, goal, o.search);
    ASSERT_TRUE(g.reachable());
    std::vector<PlanResult> paths;
    for (Algorithm a : {Algorithm::kIaco, Algorithm::kAco, Algorithm::kOptimal}) {
      o.algorithm = a;
      paths.push_back(plan(g, o));
    }
    if (threads == 1) {
      ref = graphOf(g);
      ASSERT_EQ(ref, referenceGraph(g, map));
      refPaths = paths;
      continue;
    }
    EXPECT_EQ(graphOf(g), ref) << threads << " threads";
    for (std::size_t i = 0; i < paths.size(); ++i) {
      EXPECT_EQ(paths[i].length_m, refPaths[i].length_m) << threads << " threads, planner " << i;
      EXPECT_EQ(paths[i].history, refPaths[i].history) << threads << " threads, planner " << i;
    }
  }
}

TEST(ScaleGraph, PlanesOfManyWordsGiveThePlainGraphForAnyThreadCount) {
  // 96 × 96 × 64 nodes: 6144 nodes a plane, 96 words of the reachability passes' bit sets, so the
  // moves shift bits across word boundaries both ways (by up to ±2 · 64 + 2 bits), and the planes
  // are compacted on 2 and 3 threads.
  const BathymetryMap map(readEsriAscii(sourcePath("data/b_steep_slope_21x21.asc")));
  const LatticeGeometry base = map.defaultGeometry(64);
  const LatticeGeometry geo =
      map.geometryWithSpacing(Vec3(21000.0 / 96, 21000.0 / 96, base.spacing.z()));
  const Lattice lat = Lattice::fromMap(map, geo, 2);
  ASSERT_EQ(lat.shape()[1] * lat.shape()[2], 6144);
  const Index3 s = lat.shape() - 1;
  Index3 start(0, int(s[1] * 0.85), int(s[2] * 0.4)), goal(s[0], int(s[1] * 0.2), int(s[2] * 0.8));
  for (Index3* n : {&start, &goal})  // the feasible node of its column nearest to its level
    for (int d = 0; !lat.feasible(*n) && d < s[2]; ++d)
      for (int k : {(*n)[2] - d, (*n)[2] + d})
        if (k >= 0 && k <= s[2] && lat.feasible(Index3((*n)[0], (*n)[1], k))) {
          (*n)[2] = k;
          break;
        }
  ASSERT_TRUE(lat.feasible(start) && lat.feasible(goal));
  SearchOptions so;
  so.threads = 1;
  const SearchGraph one(lat, map, start, goal, so);
  ASSERT_TRUE(one.reachable());
  const std::vector<int> ref = graphOf(one);
  ASSERT_EQ(ref, referenceGraph(one, map)) << "the plain definition, every segment checked";
  const PlanResult optimum = planOptimal(one);
  for (int threads : {2, 3}) {
    so.threads = threads;
    const SearchGraph g(lat, map, start, goal, so);
    EXPECT_EQ(g.liveNodeCount(), one.liveNodeCount()) << threads << " threads";
    EXPECT_EQ(g.edgeCount(), one.edgeCount()) << threads << " threads";
    EXPECT_EQ(graphOf(g), ref) << threads << " threads";
    bool sameNumbers = true;  // the live numbering too, node by node
    for (int n = 0; n < g.nodeCount() && sameNumbers; ++n)
      sameNumbers = g.liveIndex(n) == one.liveIndex(n);
    EXPECT_TRUE(sameNumbers) << threads << " threads";
    EXPECT_EQ(planOptimal(g).length_m, optimum.length_m) << threads << " threads";
  }
}

}  // namespace
}  // namespace iaco3d::test
