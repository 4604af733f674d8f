// bench_octoscale — one size of the OctoMap scale series (issue 12 items 4, 8): the harbour tree
// (bench/harbour_tree.hpp, 0.5 m voxels) cut to a box of about NODES lattice nodes at the tree's
// resolution (the full depth, x and y shrunk about the harbour's centre), crossed west to east at
// mid-width and 12.25 m deep, with edge checks and a clearance. Prints one line of key=value
// pairs: the lattice, the distance field, the graph with 1 and 2 threads, the whole request
// (graph, optimum, default IACO, refinement; default threads), the colonies' gaps to the exact
// optimum, the CPU seconds of the whole request (all threads) and the peak RSS. Reports only; the
// tests assert. Usage: bench_octoscale NODES [CLEARANCE_M [SEEDS]]
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>

#include "bench_clock.hpp"
#include "harbour_tree.hpp"
#include "iaco3d/iaco3d.hpp"
#include "iaco3d/maps/octomap.hpp"

namespace {
using namespace iaco3d;
using bench::cpuSeconds;
using bench::peakRssMiB;
using bench::seconds;

/// The part of the harbour (x 0..100, y 0..50, z -25..0) with about `nodes` voxels: x and y
/// shrunk by the same factor about the centre (50, 25), on whole voxels.
Box3 harbourPart(double nodes) {
  const double f = std::min(1.0, std::sqrt(nodes / 1e6));
  const double hx = std::max(1.0, std::round(100 * f)) * 0.5,
               hy = std::max(1.0, std::round(50 * f)) * 0.5;
  return Box3{Vec3(50 - hx, 25 - hy, -25), Vec3(50 + hx, 25 + hy, 0)};
}

/// The feasible node of column (i, j) nearest to level k.
Index3 feasibleNear(const Lattice& lat, int i, int j, int k) {
  for (int d = 0; d < lat.shape()[2]; ++d)
    for (int kk : {k - d, k + d})
      if (lat.contains(Index3(i, j, kk)) && lat.feasible(Index3(i, j, kk))) return Index3(i, j, kk);
  return Index3(i, j, k);
}
}  // namespace

int main(int argc, char** argv) {
  iaco3d::keepFreedMemoryForReuse();  // as iaco3d_plan and planner_node do
  const double target = argc > 1 ? std::atof(argv[1]) : 1e6;
  const double clearance = argc > 2 ? std::atof(argv[2]) : 1.0;
  const int seeds = argc > 3 ? std::max(1, std::atoi(argv[3])) : 3;
  const auto& tree = bench::harbourTree();
  const Box3 part = harbourPart(target);
  const OctomapOptions oo{clearance, UnknownSpace::kOccupied};
  const OctomapMap map(tree, oo, part);
  const LatticeGeometry geo = map.geometryWithSpacing(Vec3::Constant(map.resolution()));
  Lattice lat;
  const double latT = seconds([&] { lat = map.lattice(geo); });
  const double fieldT = seconds([&] { map.provenFreeByField(part.min, part.min); });
  const Index3 s = lat.shape() - 1;
  const int k = int(std::lround((-12.25 - geo.origin.z()) / geo.spacing.z()));
  const Index3 start = feasibleNear(lat, 0, s[1] / 2, k),
               goal = feasibleNear(lat, s[0], s[1] / 2, k);

  RequestOptions ro;
  SearchOptions so = ro.planner.search;
  so.threads = 1;
  const double graph1 = seconds([&] { SearchGraph g(lat, map, start, goal, so); });
  so.threads = 2;
  const double graph2 = seconds([&] { SearchGraph g(lat, map, start, goal, so); });

  // The whole request on a fresh map (its distance field unbuilt): lattice, then planRequest.
  PlanRequest one{Endpoint::node(start), Endpoint::node(goal), 1};
  PlanOutcome whole;
  const double cpu0 = cpuSeconds();
  const double wholeT = seconds([&] {
    const OctomapMap fresh(tree, oo, part);
    const Lattice l = fresh.lattice(geo);
    whole = planRequest(fresh, l, one, ro);
  });
  const double wholeCpu = cpuSeconds() - cpu0;

  // Gaps over seeded runs, IACO and ACO (runs in parallel inside one request each).
  PlanRequest many{Endpoint::node(start), Endpoint::node(goal), seeds};
  double iacoGap = 0, iacoWorst = 0, acoGap = 0;
  for (const Algorithm a : {Algorithm::kIaco, Algorithm::kAco}) {
    RequestOptions r = ro;
    r.planner.algorithm = a;
    const PlanOutcome o = planRequest(map, lat, many, r);
    for (const RunOutcome& run : o.runs) {
      const double gap = 100 * (run.raw.length_m / o.optimum.length_m - 1);
      (a == Algorithm::kIaco ? iacoGap : acoGap) += gap / seeds;
      if (a == Algorithm::kIaco) iacoWorst = std::max(iacoWorst, gap);
    }
  }
  const RunOutcome* r0 = whole.runs.empty() ? nullptr : &whole.runs[0];
  std::printf(
      "target=%.0f nodes=%lld shape=%dx%dx%d clearance=%.2f status=%s live=%lld edges=%lld "
      "lattice=%.4f field=%.4f graph_1t=%.4f graph_2t=%.4f whole=%.4f whole_cpu=%.4f "
      "whole_graph=%.4f "
      "optimum=%.4f iaco=%.4f refine=%.4f iaco_gap=%.2f iaco_worst=%.2f aco_gap=%.2f seeds=%d "
      "rss_mib=%.1f\n",
      target, (long long)geo.size(), geo.shape[0], geo.shape[1], geo.shape[2], clearance,
      toString(whole.status), whole.graph.live_nodes, whole.graph.edges, latT, fieldT, graph1,
      graph2, wholeT, wholeCpu, whole.graph.build_time_s, whole.optimum.time_s,
      r0 ? r0->raw.time_s : 0.0, r0 ? r0->refined.time_s : 0.0, iacoGap, iacoWorst, acoGap, seeds,
      peakRssMiB());
  return 0;
}
