// bench_core — the paper-sized lattice (21x21x11, 10 ants, 100 iterations) timed on the bundled
// grids with the library defaults and with the paper preset: median, min and max over many runs,
// single-threaded, pinned to the faster of the first two cores (on a shared VM one core can run
// tens of percent slower than the other for minutes).
// Reports only; the tests assert. Usage: bench_core [RUNS]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bench_clock.hpp"
#include "iaco3d/iaco3d.hpp"

namespace {
struct Stats {
  double median, min, max;
};
Stats stats(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return {n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]), v.front(), v.back()};
}
template <class F>
Stats timeIt(int runs, F&& f) {
  std::vector<double> t;
  for (int r = 0; r < runs; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    f(r);
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return stats(t);
}
void row(const char* what, const Stats& s) {
  std::printf("| %-38s | %9.3f | %9.3f | %9.3f |\n", what, 1e3 * s.median, 1e3 * s.min,
              1e3 * s.max);
}
}  // namespace

int main(int argc, char** argv) {
  iaco3d::keepFreedMemoryForReuse();  // as iaco3d_plan and planner_node do
  const int runs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 50;
  struct Case {
    const char* name;
    const char* file;
    iaco3d::Index3 start, goal;
  };
  const Case cases[] = {
      {"flat shelf", "data/a_flat_shelf_21x21.asc", {0, 10, 5}, {20, 4, 6}},
      {"steep slope", "data/b_steep_slope_21x21.asc", {0, 18, 5}, {20, 16, 8}},
  };
  const iaco3d::bench::CoreTimes cores = iaco3d::bench::coreLoopTimes();
  iaco3d::bench::pinTo(cores.fastCpu);
  std::printf("runs per row: %d (times in ms)", runs);
  if (cores.fastCpu >= 0)
    std::printf(
        "; pinned to CPU %d, the faster core (a fixed compute loop: %.3f s there, %.3f s on "
        "the other)",
        cores.fastCpu, cores.fast, cores.slow);
  std::printf("\n\n");
  for (const Case& c : cases) {
    const iaco3d::BathymetryMap map(
        iaco3d::readEsriAscii(std::string(IACO3D_SOURCE_DIR) + "/" + c.file));
    const iaco3d::LatticeGeometry geo = map.defaultGeometry(11);
    std::printf("### %s (%s), start %s -> goal %s\n\n", c.name, c.file,
                iaco3d::detail::str(c.start).c_str(), iaco3d::detail::str(c.goal).c_str());
    std::printf("| %-38s | %9s | %9s | %9s |\n|---|---:|---:|---:|\n", "step", "median", "min",
                "max");
    iaco3d::Lattice lattice;
    row("lattice (feasibility of 4851 nodes)",
        timeIt(runs, [&](int) { lattice = iaco3d::Lattice::fromMap(map, geo, 1); }));
    iaco3d::SearchOptions so;
    so.threads = 1;
    row("search graph (edge checks, pruning, S)",
        timeIt(runs, [&](int) { iaco3d::SearchGraph g(lattice, map, c.start, c.goal, so); }));
    const iaco3d::SearchGraph graph(lattice, map, c.start, c.goal, so);
    row("exact optimum (DP)", timeIt(runs, [&](int) { iaco3d::planOptimal(graph); }));
    double sumI = 0, sumA = 0;
    row("IACO, 10 ants x 100 iterations", timeIt(runs, [&](int r) {
          iaco3d::IacoOptions o;
          o.seed = 1 + r;
          sumI += iaco3d::Iaco(graph, o).run().length_m;
        }));
    double sumP = 0;
    row("IACO, paper preset (Table 1)", timeIt(runs, [&](int r) {
          iaco3d::IacoOptions o = iaco3d::paperPreset().iacoOptions();
          o.seed = 1 + r;
          sumP += iaco3d::Iaco(graph, o).run().length_m;
        }));
    row("classic ACO, 10 ants x 100 iterations", timeIt(runs, [&](int r) {
          iaco3d::AcoOptions o;
          o.seed = 1 + r;
          sumA += iaco3d::Aco(graph, o).run().length_m;
        }));
    std::printf(
        "\nmean length over the runs: IACO %.1f m, IACO paper preset %.1f m, ACO %.1f m, "
        "optimum %.1f m\n\n",
        sumI / runs, sumP / runs, sumA / runs, iaco3d::planOptimal(graph).length_m);
  }
  return 0;
}
