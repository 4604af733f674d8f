// bench_octomap — building the lattice's feasibility from an occupancy tree of about one million
// occupied leaves (issue 4: target under 1 s), and the per-query costs of the map concept.
// Reports only; the tests assert. Usage: bench_octomap [Google Benchmark flags]
//
// The tree: a 100 m × 100 m seabed at 0.1 m resolution, one occupied voxel per column
// (1000 × 1000 = 1 000 000 occupied leaves) on a smooth wavy surface 0.5 .. 3.6 m high — what a
// sonar sees of the bottom. Everything else is unknown, so the runs with --unknown occupied also
// turn the unknown cubes above and below the surface into obstacles.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "harbour_tree.hpp"
#include "iaco3d/maps/octomap.hpp"
#include "iaco3d/search/graph.hpp"

namespace {

using namespace iaco3d;

const std::shared_ptr<octomap::OcTree>& seabedTree() {
  static const std::shared_ptr<octomap::OcTree> tree = [] {
    auto t = std::make_shared<octomap::OcTree>(0.1);
    for (int j = 0; j < 1000; ++j)
      for (int i = 0; i < 1000; ++i) {
        const double x = 0.1 * i + 0.05, y = 0.1 * j + 0.05;
        const double h =
            2.0 + 0.8 * std::sin(x / 7.0) * std::cos(y / 5.0) + 0.6 * std::sin(x / 3.1 + y / 4.3);
        t->updateNode(octomap::point3d(float(x), float(y), float(h)), true, true);
      }
    t->updateInnerOccupancy();
    std::size_t occupied = 0;
    for (auto it = t->begin_leafs(); it != t->end_leafs(); ++it) occupied += t->isNodeOccupied(*it);
    double x0, y0, z0, x1, y1, z1;
    t->getMetricMin(x0, y0, z0);
    t->getMetricMax(x1, y1, z1);
    std::printf(
        "seabed tree: %zu nodes, %zu leaves, %zu occupied, box (%.1f, %.1f, %.1f) .. "
        "(%.1f, %.1f, %.1f) m\n",
        t->size(), t->getNumLeafNodes(), occupied, x0, y0, z0, x1, y1, z1);
    return t;
  }();
  return tree;
}

// Args: lattice spacing [cm], clearance [cm], unknown policy (0 occupied, 1 free).
void BM_LatticeFromTree(benchmark::State& state) {
  const double spacing = state.range(0) / 100.0, clearance = state.range(1) / 100.0;
  const auto unknown = UnknownSpace(state.range(2));
  const OctomapMap map(seabedTree(), {clearance, unknown});
  const LatticeGeometry g = map.geometryWithSpacing(Vec3::Constant(spacing));
  long long feasible = 0;
  for (auto _ : state) {
    const Lattice l = map.lattice(g);
    benchmark::DoNotOptimize(l.feasibility().data());
    feasible = 0;
    for (Eigen::Index c = 0; c < l.feasibility().size(); ++c) feasible += l.feasibility().data()[c];
  }
  state.counters["nodes"] = double(g.size());
  state.counters["feasible"] = double(feasible);
}
BENCHMARK(BM_LatticeFromTree)
    ->ArgNames({"spacing_cm", "clearance_cm", "unknown_free"})
    ->Args({10, 0, 1})
    ->Args({10, 0, 0})
    ->Args({20, 0, 1})
    ->Args({20, 30, 1})
    ->Args({20, 30, 0})
    ->Args({50, 0, 1})
    ->Args({50, 50, 0})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

// The same lattice node by node through isFree() (Lattice::fromMap), for comparison.
void BM_LatticeNodeByNode(benchmark::State& state) {
  const double spacing = state.range(0) / 100.0, clearance = state.range(1) / 100.0;
  const OctomapMap map(seabedTree(), {clearance, UnknownSpace::kFree});
  const LatticeGeometry g = map.geometryWithSpacing(Vec3::Constant(spacing));
  for (auto _ : state) {
    const Lattice l = Lattice::fromMap(map, g);
    benchmark::DoNotOptimize(l.feasibility().data());
  }
  state.counters["nodes"] = double(g.size());
}
BENCHMARK(BM_LatticeNodeByNode)
    ->ArgNames({"spacing_cm", "clearance_cm"})
    ->Args({50, 0})
    ->Args({50, 50})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// One segment check of a diagonal lattice move (0.5 m along x and y, 0.25 m up) just above the
// seabed, as SearchGraph does for every candidate edge; about half of them hit the surface.
void BM_SegmentCheck(benchmark::State& state) {
  const double clearance = state.range(0) / 100.0;
  const OctomapMap map(seabedTree(), {clearance, UnknownSpace::kFree});
  double x = 0.25;
  long long free = 0, total = 0;
  for (auto _ : state) {
    const Vec3 a(x, 50.25, 2.6), b(x + 0.5, 50.75, 2.85);
    const bool ok = map.isSegmentFree(a, b);
    benchmark::DoNotOptimize(ok);
    free += ok;
    ++total;
    x += 0.5;
    if (x > 99) x = 0.25;
  }
  state.counters["free_fraction"] = double(free) / double(total);
}
BENCHMARK(BM_SegmentCheck)->ArgName("clearance_cm")->Arg(0)->Arg(50);

// The search graph on a tree (edge checks against the tree for every candidate move), on a
// 50 m × 50 m part of the seabed: lattice spacing 0.5 m, start and goal 0.3 m under the top.
void BM_SearchGraph(benchmark::State& state) {
  const bool edges = state.range(0) != 0;
  const Box3 part{Vec3(0, 0, 0.6), Vec3(50, 50, 3.4)};
  const OctomapMap map(seabedTree(), {0.0, UnknownSpace::kFree}, part);
  const Lattice l = map.lattice(map.geometryWithSpacing(Vec3::Constant(0.5)));
  const Index3 s(0, 50, l.shape()[2] - 1), g(l.shape()[0] - 1, 50, l.shape()[2] - 1);
  SearchOptions so;
  so.edge_check = edges;
  long long edgeCount = 0;
  for (auto _ : state) {
    const SearchGraph graph(l, map, s, g, so);
    edgeCount = graph.edgeCount();
    benchmark::DoNotOptimize(edgeCount);
  }
  state.counters["nodes"] = double(l.geometry().size());
  state.counters["edges"] = double(edgeCount);
}
BENCHMARK(BM_SearchGraph)
    ->ArgName("edge_check")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// --- a harbour (issue 12 item 4) --------------------------------------------------------------

using bench::harbourTree;

// The lattice at the tree's resolution (10^6 nodes) and the search graph with an edge check for
// every candidate move, from the west edge to the east edge. Arg: clearance [cm]; arg 2: 1 for
// the exact test alone (the distance field off), as before it.
void BM_HarbourLatticeAndGraph(benchmark::State& state) {
  const double clearance = state.range(0) / 100.0;
  const bool exactOnly = state.range(1) != 0;
  struct ExactOnly : OctomapMap {
    using OctomapMap::OctomapMap;
    bool isSegmentFree(const Vec3& a, const Vec3& b) const { return isSegmentFreeExactly(a, b); }
  };
  /// The map with its field, counting the checks and those the field decided.
  struct Counting : OctomapMap {
    using OctomapMap::OctomapMap;
    mutable long long checks = 0, byField = 0;
    bool isSegmentFree(const Vec3& a, const Vec3& b) const {
      ++checks;
      if (provenFreeByField(a, b)) return ++byField, true;
      return isSegmentFreeExactly(a, b);
    }
  };
  long long checks = 0, byField = 0;
  const ExactOnly map(harbourTree(), {clearance, UnknownSpace::kOccupied});
  long long edges = 0, nodes = 0;
  for (auto _ : state) {
    const Counting fresh(harbourTree(), {clearance, UnknownSpace::kOccupied});  // field unbuilt
    const Lattice l = fresh.lattice(fresh.geometryWithSpacing(Vec3::Constant(0.5)));
    nodes = l.geometry().size();
    const Index3 s = l.geometry().nearest(Vec3(0.25, 38.25, -12.25));
    const Index3 g = l.geometry().nearest(Vec3(99.75, 38.25, -12.25));
    if (exactOnly) {
      const SearchGraph graph(l, map, s, g, SearchOptions{});
      edges = graph.edgeCount();
    } else {
      const SearchGraph graph(l, fresh, s, g, SearchOptions{});
      edges = graph.edgeCount();
      checks = fresh.checks, byField = fresh.byField;
    }
    benchmark::DoNotOptimize(edges);
  }
  state.counters["nodes"] = double(nodes);
  state.counters["edges"] = double(edges);
  state.counters["checks"] = double(checks);
  state.counters["field_share"] = checks ? double(byField) / double(checks) : 0.0;
}
BENCHMARK(BM_HarbourLatticeAndGraph)
    ->ArgNames({"clearance_cm", "exact_only"})
    ->Args({0, 0})
    ->Args({100, 0})
    ->Args({100, 1})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
