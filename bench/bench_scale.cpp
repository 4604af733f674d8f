// bench_scale — one lattice size of the scale series (issues 12, 22) on one of four crossings:
//   steep     the steep-slope grid resampled to about NODES lattice nodes (q × q nodes a level,
//             q / 4 levels), crossed from the west edge to the east edge along the paper's
//             crossing (0,17,4) -> (20,4,8) scaled to the lattice (the grid the defaults were
//             first tuned on);
//   coast     the Juan de Fuca coast grid (20 m clearance) resampled by the same factor in x, y
//             and z from 179 × 106 × 31 nodes, from README's start in the strait
//             (424200, 5346300, -100) out to its mouth (330000, 5370000, -100), round the cape
//             that blocks the straight line;
//   canyon_a, canyon_b   the held-out Juan de Fuca canyon grid (100 m cells, 312 × 291 columns,
//             NODES / (312 · 291) levels), crossed diagonally (0,240) -> (311,20) and
//             (0,20) -> (311,270), each end at the lowest feasible level of its column.
// Prints one line of key=value pairs: per-stage seconds with 1 and 2 threads, live nodes,
// edges, the colonies' mean and worst gaps to the exact optimum over SEEDS seeds, the whole
// request (planRequest: graph, optimum, one default IACO run — stopped at the optimum once it
// finds it, issue 23 item 5: its iterations are printed — refinement) with its refined
// length beside the straight line (and whether that is free), with 1 and 2 threads (on steep:
// alternating, the median of up to 5 repetitions; the 1-thread ones pinned to the faster core;
// elsewhere one request each) and its stages, the peak RSS, and the speed of the two cores
// around the requests (a fixed compute loop pinned to each: on a shared VM one core can run much
// slower than the other), what the second core adds to memory-bound loops after them, and the
// page faults of each request.
// Reports only; the tests assert.
// Usage: bench_scale NODES [SEEDS [LOCAL_SEARCH [GRID [LOCAL_SEARCH_ROUNDS]]]]
//        (LOCAL_SEARCH and LOCAL_SEARCH_ROUNDS -1: the defaults; GRID default steep)
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bench_clock.hpp"
#include "iaco3d/iaco3d.hpp"

namespace {
using namespace iaco3d;
using bench::coreLoopTimes;
using bench::CoreTimes;
using bench::cpuSeconds;
using bench::MemoryGains;
using bench::memoryGains;
using bench::minorFaults;
using bench::peakRssMiB;
using bench::pinnedTo;
using bench::seconds;

/// The feasible node of column (i, j) nearest to level k (the crossing's end points).
Index3 feasibleNear(const Lattice& lat, int i, int j, int k) {
  for (int d = 0; d < lat.shape()[2]; ++d)
    for (int kk : {k - d, k + d})
      if (lat.feasible(Index3(i, j, kk))) return Index3(i, j, kk);
  return Index3(i, j, k);
}

/// One whole request through the pipeline every front end uses (request.hpp), timed per stage.
struct RequestTiming {
  double total = 0, graph = 0, optimum = 0, colony = 0, refine = 0, length = 0;
  double cpu = 0;        ///< CPU seconds of the process during the request (every thread)
  long faults = 0;       ///< page faults during the request (fresh pages faulted in: huge or small)
  int iterations = 0;    ///< the colony's iterations run (issue 23 item 5: it stops at the optimum)
  bool stopped = false;  ///< the colony stopped at the exact optimum
};

/// CPU seconds of the process so far (user + system, every thread): unlike wall time, it
/// hardly changes when other processes share the cores.
RequestTiming timeRequest(const BathymetryMap& map, const Lattice& lat, const Index3& start,
                          const Index3& goal, int threads, const PlannerOptions& planner) {
  RequestOptions ro;
  ro.planner = planner;
  ro.planner.colony.seed = 1;
  ro.planner.search.threads = threads;
  PlanRequest req;
  req.start = Endpoint::node(start);
  req.goal = Endpoint::node(goal);
  double refineAt = 0;  // when the refinement began (the progress report of Stage::kRefine)
  const ProgressCallback progress = [&](const Progress& p) {
    if (p.stage == Stage::kRefine) refineAt = p.elapsed_s;
  };
  const double cpu0 = cpuSeconds();
  const long faults0 = minorFaults();
  const PlanOutcome o = planRequest(map, lat, req, ro, Termination(), progress);
  RequestTiming t;
  t.cpu = cpuSeconds() - cpu0;
  t.faults = minorFaults() - faults0;
  t.total = o.time_s;
  t.graph = o.graph.build_time_s;
  t.optimum = o.optimum.time_s;
  if (!o.runs.empty()) {
    t.colony = o.runs[0].raw.time_s;
    t.iterations = o.runs[0].raw.iterations;
    t.stopped = o.runs[0].raw.stopped_at_optimum;
  }
  if (refineAt > 0) t.refine = o.time_s - refineAt;
  if (const RunOutcome* b = o.best()) t.length = polylineLength(*o.deliveredPath(*b));
  if (o.status != RequestStatus::kSuccess)
    std::fprintf(stderr, "bench_scale: the request ended %s: %s\n", toString(o.status),
                 o.message.c_str());
  return t;
}

/// The repetition whose total time is the median (the lower middle one of an even count).
RequestTiming medianByTotal(std::vector<RequestTiming> t) {
  std::sort(t.begin(), t.end(),
            [](const RequestTiming& a, const RequestTiming& b) { return a.total < b.total; });
  return t[(t.size() - 1) / 2];
}

}  // namespace

int main(int argc, char** argv) {
  keepFreedMemoryForReuse();  // as iaco3d_plan and planner_node do
  const double target = argc > 1 ? std::atof(argv[1]) : 1e5;
  const int seeds = argc > 2 ? std::max(1, std::atoi(argv[2])) : 1;
  const int ls = argc > 3 ? std::atoi(argv[3]) : -1;  // local_search (-1: the default)
  const std::string grid = argc > 4 ? argv[4] : "steep";
  const int rounds = argc > 5 ? std::atoi(argv[5]) : -1;  // local_search_rounds (-1: default)
  const std::string data = std::string(IACO3D_SOURCE_DIR) + "/data/";
  BathymetryOptions mapOptions;
  std::string file;
  if (grid == "steep") {
    file = "b_steep_slope_21x21.asc";
  } else if (grid == "coast") {
    file = "e_juan_de_fuca_coast_179x106.asc";
    mapOptions.clearance = 20;  // README's coast crossing
  } else if (grid == "canyon_a" || grid == "canyon_b") {
    file = "f_juan_de_fuca_canyon_312x291.asc";
  } else {
    std::fprintf(stderr,
                 "bench_scale: grid '%s' is unknown: allowed steep, coast, canyon_a, canyon_b\n",
                 grid.c_str());
    return 2;
  }
  const BathymetryMap map(readEsriAscii(data + file), mapOptions);
  LatticeGeometry geo;
  if (grid == "steep") {
    const int q = std::max(8, int(std::lround(std::cbrt(4 * target))));
    const int nz = std::max(3, q / 4);
    const LatticeGeometry base = map.defaultGeometry(nz);
    const double width = 21 * 1000.0;  // the grid's extent [m]
    geo = map.geometryWithSpacing(Vec3(width / q, width / q, base.spacing.z()));
  } else if (grid == "coast") {  // 179 × 106 × 31 nodes (README's lattice) scaled by f each way
    const LatticeGeometry base = map.defaultGeometry(31);
    const double f = std::cbrt(target / double(base.size()));
    geo = map.geometryWithSpacing(base.spacing / f);
  } else {  // the canyon's own columns, NODES / columns levels
    const double columns = 312.0 * 291.0;
    geo = map.defaultGeometry(std::max(3, int(std::lround(target / columns))));
  }
  Lattice lat;
  // Every 1-thread figure is taken on the faster core (pinned): the speed-ups are against the best
  // one thread can do, and a second thread can gain at most 1 + fast / slow (core_*_s below).
  const CoreTimes start0 = coreLoopTimes();
  const double lat1 = pinnedTo(
      start0.fastCpu, [&] { return seconds([&] { lat = Lattice::fromMap(map, geo, 1); }); });
  const double lat2 = seconds([&] { lat = Lattice::fromMap(map, geo, 2); });
  const Index3 s = lat.shape() - 1;
  Index3 start, goal;
  if (grid == "steep") {
    start = feasibleNear(lat, 0, int(std::lround(s[1] * 0.85)), int(s[2] * 0.4));
    goal = feasibleNear(lat, s[0], int(std::lround(s[1] * 0.2)), int(s[2] * 0.8));
  } else if (grid == "coast") {  // README's start in the strait, out to its mouth past the cape
    const auto near = [&](const Vec3& p) {
      const Index3 n = geo.nearest(p).cwiseMax(0).cwiseMin(s);
      return feasibleNear(lat, n[0], n[1], n[2]);
    };
    start = near(Vec3(424200, 5346300, -100));
    goal = near(Vec3(330000, 5370000, -100));
  } else {  // the lowest feasible level of each end's column
    const bool a = grid == "canyon_a";
    start = feasibleNear(lat, 0, a ? 240 : 20, 0);
    goal = feasibleNear(lat, s[0], a ? 20 : 270, 0);
  }
  const Vec3 startAt = lat.position(start), goalAt = lat.position(goal);
  const double straight = (goalAt - startAt).norm();
  const bool straightFree = map.isSegmentFree(startAt, goalAt);
  PlannerOptions o;
  if (ls >= 0) o.colony.local_search = ls;
  if (rounds >= 1) o.colony.local_search_rounds = rounds;
  o.search.threads = 1;
  double graph1 = 0, graph2 = 0;
  {
    graph1 = pinnedTo(start0.fastCpu, [&] {
      return seconds([&] { SearchGraph g(lat, map, start, goal, o.search); });
    });
  }
  o.search.threads = 2;
  const GraphFootprint fp = SearchGraph::footprint(lat, start, goal, o.search);
  SearchGraph* gp = nullptr;
  graph2 = seconds([&] { gp = new SearchGraph(lat, map, start, goal, o.search); });
  const SearchGraph& g = *gp;
  PlanResult opt;
  const double optT = seconds([&] { opt = planOptimal(g); });
  double iacoT = 0, acoT = 0, iacoGap = 0, acoGap = 0, iacoWorst = -kInf, acoWorst = -kInf;
  for (int seed = 1; seed <= seeds; ++seed) {
    o.colony.seed = std::uint64_t(seed);
    PlanResult r;
    o.algorithm = Algorithm::kIaco;
    iacoT += seconds([&] { r = plan(g, o); });
    const double gi = 100 * (r.length_m / opt.length_m - 1);
    iacoGap += gi;
    iacoWorst = std::max(iacoWorst, gi);
    o.algorithm = Algorithm::kAco;
    acoT += seconds([&] { r = plan(g, o); });
    const double ga = 100 * (r.length_m / opt.length_m - 1);
    acoGap += ga;
    acoWorst = std::max(acoWorst, ga);
  }
  const long long nodes = g.nodeCount(), live = g.liveNodeCount(), edges = g.edgeCount();
  const int planes = g.planes();
  delete gp;  // the request below builds its own graph
  // The request runs the default colony, IACO: the seed loop above leaves o.algorithm at the
  // classic ACO, with which the whole request was timed until 2026-12-22 (its colony took the
  // ACO run's 0.048 s at 1e6 nodes instead of IACO's 0.017 s).
  o.algorithm = Algorithm::kIaco;
  // The request runs the defaults: only in the default row. 1 and 2 threads alternate, each
  // kRequests times, and the repetition of median time stands for each (one request's time
  // varies by tens of percent on a shared machine, and whichever ran first would pay for the
  // process's fresh memory).
  RequestTiming req1, req2;
  CoreTimes cores;     // the core loop's times around the requests: the faster and the slower core
  MemoryGains memory;  // what the second core adds to memory-bound loops, after the requests
  if (ls < 0) {
    const CoreTimes before = coreLoopTimes();  // the 1-thread requests on the faster core
    const int reps = grid != "steep" ? 1 : nodes <= 2e6 ? 5 : nodes <= 2e7 ? 3 : 1;
    std::vector<RequestTiming> t1, t2;
    for (int r = 0; r < reps; ++r) {
      t1.push_back(
          pinnedTo(before.fastCpu, [&] { return timeRequest(map, lat, start, goal, 1, o); }));
      t2.push_back(timeRequest(map, lat, start, goal, 2, o));
    }
    req1 = medianByTotal(t1);
    req2 = medianByTotal(t2);
    const CoreTimes after = coreLoopTimes();
    cores = {std::min(before.fast, after.fast), std::max(before.slow, after.slow), before.fastCpu};
  } else {
    cores = start0;
  }
  const double rss = peakRssMiB();  // the planner's: before the memory loops' 128 MiB array
  if (ls < 0) memory = memoryGains(cores);
  std::printf(
      "grid=%s target=%.0f nodes=%lld shape=%dx%dx%d planes=%d live=%lld edges=%lld "
      "footprint_mib=%.1f lattice_1t=%.4f lattice_2t=%.4f graph_1t=%.4f graph_2t=%.4f "
      "optimum=%.4f optimum_length=%.1f iaco=%.4f aco=%.4f iaco_gap=%.2f iaco_worst=%.2f "
      "aco_gap=%.2f aco_worst=%.2f seeds=%d local_search=%d local_search_rounds=%d "
      "straight_length=%.1f straight_free=%d request_algorithm=%s request_1t=%.4f request_2t=%.4f "
      "request_graph=%.4f "
      "request_optimum=%.4f "
      "request_colony=%.4f request_refine=%.4f request_graph_1t=%.4f request_optimum_1t=%.4f "
      "request_colony_1t=%.4f request_refine_1t=%.4f request_length=%.1f request_cpu_1t=%.4f "
      "request_cpu_2t=%.4f request_faults_1t=%ld request_faults_2t=%ld core_fast_s=%.4f "
      "core_slow_s=%.4f memory_stream_gain=%.2f memory_random_gain=%.2f rss_mib=%.1f "
      "request_iterations=%d request_stopped_at_optimum=%d\n",
      grid.c_str(), target, nodes, lat.shape()[0], lat.shape()[1], lat.shape()[2], planes, live,
      edges, fp.bytes / (1 << 20), lat1, lat2, graph1, graph2, optT, opt.length_m, iacoT / seeds,
      acoT / seeds, iacoGap / seeds, iacoWorst, acoGap / seeds, acoWorst, seeds,
      o.colony.local_search, o.colony.local_search_rounds, straight, int(straightFree),
      toString(o.algorithm), req1.total, req2.total, req2.graph, req2.optimum, req2.colony,
      req2.refine, req1.graph, req1.optimum, req1.colony, req1.refine, req2.length, req1.cpu,
      req2.cpu, req1.faults, req2.faults, cores.fast, cores.slow, memory.stream, memory.random, rss,
      req2.iterations, int(req2.stopped));
  return 0;
}
