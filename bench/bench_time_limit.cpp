// bench_time_limit — time_limit_s bounds the whole request (issue 23 item 5): for limits from
// 0.05 s to 3 s on a paper-sized lattice and on ~1e6-node lattices, whether the request delivers
// a refined path (one exists on every scene: the request without a limit finds it), its wall
// time, and the margin beyond the limit (wall − limit), with when the refinement began.
// Reports only; the tests assert (test_request: the stages poll their termination).
// Usage: bench_time_limit [REPEATS]     (default 3; prints a Markdown table)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bench_clock.hpp"
#include "iaco3d/iaco3d.hpp"

namespace {
using namespace iaco3d;

struct Scene {
  std::string name;
  BathymetryMap map;
  Lattice lattice;
  Vec3 start, goal;
};

/// The node one level above the lowest feasible node of column (i, j).
Vec3 overSeabed(const Lattice& l, int i, int j) {
  for (int k = 0; k + 1 < l.shape()[2]; ++k)
    if (l.feasible(Index3(i, j, k))) return l.position(Index3(i, j, k + 1));
  return l.position(Index3(i, j, l.shape()[2] - 1));
}

/// What the delivered path is: the refinement finished, stopped with its best valid path so
/// far, or no refined path (the lattice path, or nothing).
const char* kindOf(const PlanOutcome& o) {
  const RunOutcome* b = o.best();
  if (!b) return "none";
  if (o.deliveredPath(*b) != &b->refined.positions) return "lattice";
  return b->refined.status == Status::kSuccess ? "refined" : "refined (stopped)";
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
  const std::string data = std::string(IACO3D_SOURCE_DIR) + "/data/";
  std::vector<Scene> scenes;
  {
    BathymetryMap m(readEsriAscii(data + "a_flat_shelf_21x21.asc"));
    Lattice l = Lattice::fromMap(m, m.defaultGeometry(11));
    const Vec3 s = l.position(Index3(0, 10, 4)), g = l.position(Index3(20, 2, 4));
    scenes.push_back({"shelf, seabed ridge, 21 × 21 × 11", std::move(m), std::move(l), s, g});
  }
  {
    BathymetryMap m(readEsriAscii(data + "e_juan_de_fuca_coast_179x106.asc"), {20.0, 0.0});
    Lattice l = Lattice::fromMap(m, m.defaultGeometry(53));
    scenes.push_back({"coast round Cape Flattery, 179 × 106 × 53", std::move(m), std::move(l),
                      Vec3(424200, 5346300, -100), Vec3(363200, 5333300, -50)});
  }
  {
    BathymetryMap m(readEsriAscii(data + "f_juan_de_fuca_canyon_312x291.asc"));
    Lattice l = Lattice::fromMap(m, m.defaultGeometry(11));
    const Vec3 s = overSeabed(l, 0, 240), g = overSeabed(l, 311, 20);
    scenes.push_back({"canyon diagonal, 312 × 291 × 11", std::move(m), std::move(l), s, g});
  }
  std::printf(
      "| scene | lattice nodes | time_limit_s | status | delivered (of %d) | wall [s] max | wall − "
      "limit [s] max | refinement began at [s] | search stages' share ends at [s] |\n"
      "|---|---|---|---|---|---|---|---|---|\n",
      repeats);
  for (const Scene& sc : scenes) {
    for (double limit : {0.05, 0.1, 0.25, 0.5, 1.0, 1.5, 3.0}) {
      double wallMax = 0, refineAt = 0;
      int refined = 0;
      std::string status, kinds;
      for (int k = 0; k < repeats; ++k) {
        RequestOptions ro;
        ro.planner.time_limit_s = limit;
        ro.planner.colony.seed = 1 + std::uint64_t(k);
        ro.planner.colony.iterations = 100000;  // the limit, not the iterations, ends the colony
        double at = 0;
        const ProgressCallback progress = [&](const Progress& p) {
          if (p.stage == Stage::kRefine && at == 0) at = p.elapsed_s;
        };
        const auto t0 = std::chrono::steady_clock::now();
        const PlanOutcome o = planRequest(
            sc.map, sc.lattice, PlanRequest{Endpoint::at(sc.start), Endpoint::at(sc.goal), 1}, ro,
            {}, progress);
        const double wall =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        wallMax = std::max(wallMax, wall);
        refineAt = std::max(refineAt, at);
        const std::string kind = kindOf(o);
        refined += kind.rfind("refined", 0) == 0;
        if (kinds.find(kind) == std::string::npos) kinds += (kinds.empty() ? "" : ", ") + kind;
        if (status.find(toString(o.status)) == std::string::npos)
          status += (status.empty() ? "" : ", ") + std::string(toString(o.status));
      }
      std::printf("| %s | %lld | %.2f | %s | %d refined (%s) | %.3f | %+.3f | %.3f | %.3f |\n",
                  sc.name.c_str(), sc.lattice.geometry().size(), limit, status.c_str(), refined,
                  kinds.c_str(), wallMax, wallMax - limit, refineAt, (1 - kRefineShare) * limit);
      std::fflush(stdout);
    }
  }
  return 0;
}
