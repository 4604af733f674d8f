// libFuzzer harness of the request pipeline itself (planRequest, include/iaco3d/request.hpp): a
// fuzzed small bathymetry grid, fuzzed options (algorithm, windows, colony, fitness, threads,
// vehicle limits, densification), fuzzed ends (lattice indices, possibly outside, or positions
// with a snap tolerance), a fuzzed time limit and stop predicate, 1-3 runs. So the snapping, the
// pitch window, the route branch, the refined fitness and the stops all see fuzzed input.
//
// For any input planRequest returns an outcome or throws a tier-1 error (bad options), and:
//   - a delivered path is valid under the library's one path validator (PathValidator: points
//     and segments free under the map's checks; the refined path also within the pitch limit and
//     the turning radius) and under dense sampling of the seabed; it starts and ends at the
//     request's lattice nodes, exactly;
//   - the status agrees with the runs: success and limits_unmet carry no stop; success delivers
//     a path, limits_unmet none (and only with vehicle limits); every status but success has a
//     message;
//   - no finished raw run is shorter than the exact optimum on the same graph or route.
#include <fuzzer/FuzzedDataProvider.h>

#include <atomic>
#include <string>

#include "fuzz_common.hpp"
#include "fuzz_grid.hpp"
#include "iaco3d/iaco3d.hpp"
#include "iaco3d/refine/validate.hpp"

namespace {
using namespace iaco3d;

RequestOptions fuzzedOptions(FuzzedDataProvider& in, double cell) {
  RequestOptions o;
  PlannerOptions& p = o.planner;
  p.algorithm = Algorithm(in.ConsumeIntegralInRange(0, 2));
  p.search.window_lateral = in.ConsumeIntegralInRange(0, 3);
  p.search.window_vertical = in.ConsumeIntegralInRange(0, 3);
  p.search.edge_check = true;  // a delivered path is free only over checked edges
  p.search.threads = in.ConsumeIntegralInRange(1, 2);
  p.colony.seed = in.ConsumeIntegral<std::uint64_t>();
  p.colony.ants = in.ConsumeIntegralInRange(1, 4);  // 1: IACO refuses it (tier 1)
  p.colony.iterations = in.ConsumeIntegralInRange(1, 6);
  p.colony.local_search = in.ConsumeIntegralInRange(0, 1);
  p.colony.fitness = in.ConsumeBool() ? Fitness::kRefined : Fitness::kLattice;
  p.colony.fitness_ants = in.ConsumeIntegralInRange(1, 3);
  p.time_limit_s = in.PickValueInArray({kInf, kInf, kInf, 0.0, 1e-4});
  RefineOptions& r = o.refine;
  r.max_pitch_deg = in.PickValueInArray({90.0, 90.0, 45.0, 10.0, 1.0});
  r.min_turn_radius_m = in.PickValueInArray({0.0, 0.0, 0.5 * cell, 3.0 * cell});
  r.densify_spacing_m = in.PickValueInArray({0.0, 0.0, cell});
  r.refine_rounds = in.ConsumeIntegralInRange(0, 2);
  r.lift_levels = in.ConsumeIntegralInRange(0, 3);
  r.relax_sweeps = in.ConsumeIntegralInRange(0, 2);
  return o;
}

/// An end: a lattice index (sometimes outside the lattice) or a position near the lattice's box
/// with a snap tolerance.
Endpoint fuzzedEnd(FuzzedDataProvider& in, const Lattice& lattice) {
  const LatticeGeometry& g = lattice.geometry();
  if (in.ConsumeBool())
    return Endpoint::node(Index3(in.ConsumeIntegralInRange(-1, g.shape[0]),
                                 in.ConsumeIntegralInRange(-1, g.shape[1]),
                                 in.ConsumeIntegralInRange(-1, g.shape[2])));
  Vec3 p;
  for (int a = 0; a < 3; ++a) {
    const double span = g.spacing[a] * (g.shape[a] - 1);
    p[a] = g.origin[a] + in.ConsumeFloatingPointInRange(-0.1, 1.1) * span;
  }
  return Endpoint::at(p, in.PickValueInArray({0.0, 0.0, g.spacing.maxCoeff(), 1e9}));
}

/// Where a delivered path must begin or end (issue 23): a refined path at the requested point
/// when the end was requested as a position and joined (refine/ends.hpp), else at its node.
Vec3 expectedEnd(const EndJoin& e, const Vec3& node, bool refined) {
  return refined && e.joined && e.by_position ? e.requested : node;
}

void checkDelivered(const BathymetryMap& map, const Lattice& lattice, const PlanOutcome& o,
                    const RunOutcome& run, const std::vector<Vec3>& path, const RefineOptions& ro) {
  const bool refined = &path == &run.refined.positions;
  fuzz::check(path.size() >= 2, "a delivered path with fewer than 2 points");
  fuzz::check(path.front() == expectedEnd(o.start_join, lattice.position(o.start), refined),
              "the path does not begin at the start");
  fuzz::check(path.back() == expectedEnd(o.goal_join, lattice.position(o.goal), refined),
              "the path does not end at the goal");
  const std::string why = whyPathIsInvalid(map, path, refined ? PathLimits::of(ro) : PathLimits{});
  fuzz::check(why.empty(), std::string(refined ? "refined" : "raw") + " path invalid: " + why);
  for (std::size_t n = 0; n + 1 < path.size(); ++n)
    fuzz::check(fuzz::sampledFree(map, path[n], path[n + 1]),
                "segment " + detail::str(path[n]) + " -> " + detail::str(path[n + 1]) +
                    " passes through the seabed (dense sampling)");
}

void checkOutcome(const BathymetryMap& map, const Lattice& lattice, const PlanOutcome& o,
                  const RequestOptions& ro) {
  using RS = RequestStatus;
  fuzz::check(o.status == RS::kSuccess || !o.message.empty(),
              std::string("status ") + toString(o.status) + " without a message");
  if (o.status == RS::kSuccess) fuzz::check(bool(o), "success without a delivered path");
  if (o.status == RS::kLimitsUnmet)
    fuzz::check(!o && o.vehicle_limits, "limits_unmet with a path or without vehicle limits");
  bool stopped = false;
  for (const RunOutcome& run : o.runs) {
    for (Status s : {run.raw.status, run.refined.status})
      stopped = stopped || s == Status::kTimedOut || s == Status::kCancelled;
    if (const std::vector<Vec3>* p = o.deliveredPath(run))
      checkDelivered(map, lattice, o, run, *p, ro.refine);
    // On the plane lattice both lengths are the same sums of move lengths: exact. Along the
    // route the legs are measured in the world frame, after a rotation: rounding.
    const double slack = o.route ? 1e-9 : 0.0;
    if (run.raw && o.optimum && run.raw.status == Status::kSuccess)
      fuzz::check(run.raw.length_m >= o.optimum.length_m * (1 - slack),
                  "a run (" + detail::str(run.raw.length_m) + " m) beat the exact optimum (" +
                      detail::str(o.optimum.length_m) + " m)");
  }
  if (o.status == RS::kSuccess || o.status == RS::kLimitsUnmet)
    fuzz::check(!stopped, std::string(toString(o.status)) + " although a run was stopped");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  const BathymetryGrid grid = fuzz::fuzzedGrid(in);
  BathymetryOptions mo;
  mo.clearance = in.PickValueInArray({0.0, 0.0, 1.0, 25.0});
  mo.min_depth = in.PickValueInArray({0.0, 0.0, 5.0, 50.0});
  const int levels = in.ConsumeIntegralInRange(2, 8);
  const RequestOptions ro = fuzzedOptions(in, grid.cell);
  const int runs = in.ConsumeIntegralInRange(1, 3);
  const int stopAfter = in.PickValueInArray({-1, -1, 0, 3, 40});  // polls; -1: never
  fuzz::cleanly([&] {
    const BathymetryMap map(grid, mo);
    const Lattice lattice = Lattice::fromMap(map, map.defaultGeometry(levels));
    const PlanRequest req{fuzzedEnd(in, lattice), fuzzedEnd(in, lattice), runs};
    std::atomic<int> polls{0};
    const Termination stop([&] { return stopAfter >= 0 && polls.fetch_add(1) >= stopAfter; }, kInf);
    checkOutcome(map, lattice, planRequest(map, lattice, req, ro, stop), ro);
  });
  return 0;
}
