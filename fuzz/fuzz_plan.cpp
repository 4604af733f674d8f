// libFuzzer harness: plans on a fuzzed small bathymetry grid with small options and checks the
// invariants of the result. For any input the planner returns either a valid path — every node
// feasible and inside the lattice, one plane per step within the move window, the exact start
// and goal, every segment free under the map's exact check AND under dense sampling of the
// seabed, the stated length equal to the polyline's — or a clean status / tier-1 exception.
// The colony never beats the exact optimum; a path exists for the colony only if the optimum
// finds one. The refined path keeps the exact ends, is free, and is never longer than its input.
#include <fuzzer/FuzzedDataProvider.h>

#include "fuzz_common.hpp"
#include "fuzz_grid.hpp"
#include "iaco3d/iaco3d.hpp"

namespace {
using namespace iaco3d;
using fuzz::fuzzedGrid;
using fuzz::sampledFree;

PlannerOptions fuzzedOptions(FuzzedDataProvider& in) {
  PlannerOptions o;
  o.algorithm = Algorithm(in.ConsumeIntegralInRange(0, 2));
  o.search.window_lateral = in.ConsumeIntegralInRange(0, 3);
  o.search.window_vertical = in.ConsumeIntegralInRange(0, 3);
  o.search.edge_check = true;  // the invariants below hold for edge-checked paths
  o.search.safety_lookahead = in.ConsumeIntegralInRange(1, 3);
  o.colony.seed = in.ConsumeIntegral<std::uint64_t>();
  o.colony.ants = in.ConsumeIntegralInRange(1, 4);
  o.colony.iterations = in.ConsumeIntegralInRange(1, 6);
  return o;
}

Index3 fuzzedIndex(FuzzedDataProvider& in, const Index3& shape) {
  return Index3(in.ConsumeIntegralInRange(0, shape[0] - 1),
                in.ConsumeIntegralInRange(0, shape[1] - 1),
                in.ConsumeIntegralInRange(0, shape[2] - 1));
}

double polyline(const std::vector<Vec3>& p) {
  double L = 0;
  for (std::size_t n = 0; n + 1 < p.size(); ++n) L += (p[n + 1] - p[n]).norm();
  return L;
}

void checkPath(const PlanResult& r, const SearchGraph& graph, const BathymetryMap& map,
               const Lattice& lattice) {
  const auto& idx = r.indices;
  fuzz::check(r.status == Status::kSuccess || r.status == Status::kTimedOut,
              std::string("a path with status ") + toString(r.status));
  fuzz::check(idx.size() == r.positions.size(), "indices and positions differ in length");
  fuzz::check((idx.front() == graph.start()).all(), "path does not begin at the start");
  fuzz::check((idx.back() == graph.goal()).all(), "path does not end at the goal");
  const int main = graph.axis() == Axis::kX ? 0 : 1, lat = 1 - main;
  const SearchOptions& so = graph.options();
  for (std::size_t n = 0; n < idx.size(); ++n) {
    fuzz::check(lattice.feasible(idx[n]), "path node " + detail::str(idx[n]) + " is infeasible");
    fuzz::check(map.isFree(r.positions[n]),
                "path position " + detail::str(r.positions[n]) + " is not free");
    fuzz::check(r.positions[n] == lattice.position(idx[n]), "position differs from its node");
    if (n == 0) continue;
    const Index3 d = idx[n] - idx[n - 1];
    fuzz::check(d[main] == graph.sign(), "a step does not advance one plane");
    fuzz::check(std::abs(d[lat]) <= so.window_lateral && std::abs(d[2]) <= so.window_vertical,
                "a step leaves the move window");
    fuzz::check(sampledFree(map, r.positions[n - 1], r.positions[n]),
                "segment " + detail::str(r.positions[n - 1]) + " -> " +
                    detail::str(r.positions[n]) + " passes through the seabed (dense sampling)");
  }
  const std::string why = whyPathIsInvalid(map, r.positions);
  fuzz::check(why.empty(), "the path is invalid: " + why);
  const double L = polyline(r.positions);
  fuzz::check(std::abs(r.length_m - L) <= 1e-9 * (1 + L),
              "stated length differs from the polyline");
}

void checkRefined(const RefinedPath& rp, const std::vector<Vec3>& input, const BathymetryMap& map,
                  const RefineOptions& ro) {
  if (!rp) return;  // a clean "no path" under the limits
  const auto& p = rp.positions;
  fuzz::check(p.size() >= 2, "refined path with fewer than 2 points");
  fuzz::check(p.front() == input.front() && p.back() == input.back(), "refined ends moved");
  const std::string why = whyPathIsInvalid(map, p, PathLimits::of(ro));
  fuzz::check(why.empty(), "the refined path is invalid: " + why);
  for (std::size_t n = 0; n + 1 < p.size(); ++n) {
    fuzz::check(sampledFree(map, p[n], p[n + 1]),
                "refined segment " + detail::str(p[n]) + " -> " + detail::str(p[n + 1]) +
                    " passes through the seabed (dense sampling)");
  }
  const double Lin = polyline(input), Lout = polyline(p);
  fuzz::check(Lout <= Lin * (1 + 1e-12) + 1e-9, "refined path (" + detail::str(Lout) +
                                                    " m) is longer than its input (" +
                                                    detail::str(Lin) + " m)");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  const BathymetryGrid grid = fuzzedGrid(in);
  BathymetryOptions mo;
  mo.clearance = in.PickValueInArray({0.0, 0.0, 1.0, 25.0});
  mo.min_depth = in.PickValueInArray({0.0, 0.0, 5.0, 50.0});
  const int levels = in.ConsumeIntegralInRange(2, 8);
  PlannerOptions opts = fuzzedOptions(in);
  RefineOptions ro;
  ro.refine_rounds = in.ConsumeIntegralInRange(0, 2);
  ro.lift_levels = in.ConsumeIntegralInRange(0, 3);
  ro.relax_sweeps = in.ConsumeIntegralInRange(0, 2);
  fuzz::cleanly([&] {
    const BathymetryMap map(grid, mo);
    const Lattice lattice = Lattice::fromMap(map, map.defaultGeometry(levels));
    const Index3 start = fuzzedIndex(in, lattice.shape()), goal = fuzzedIndex(in, lattice.shape());
    const SearchGraph graph(lattice, map, start, goal, opts.search);
    const PlanResult r = plan(graph, opts);
    const PlanResult best = planOptimal(graph);
    if (!r) {
      fuzz::check(r.status == Status::kNoPath,
                  std::string("no path but status ") + toString(r.status));
      // IACO/ACO may miss a path in few iterations; the optimum only when none exists.
      if (opts.algorithm == Algorithm::kOptimal)
        fuzz::check(!graph.reachable(), "the optimum found no path to a reachable goal");
      return;
    }
    fuzz::check(graph.reachable(), "a path to a goal the graph calls unreachable");
    checkPath(r, graph, map, lattice);
    fuzz::check(bool(best), "the colony found a path, the exact optimum none");
    // Both lengths are sums of move lengths from the start, the sum the DP minimises, and a
    // rounded sum is monotone in its terms: no path is shorter than the optimum, not by an ulp.
    fuzz::check(best.length_m <= r.length_m, "a colony beat the exact optimum");
    checkRefined(refinePath(map, r.positions, ro), r.positions, map, ro);
  });
  return 0;
}
