// bench_time_limit — time_limit_s bounds the whole request (issue 23 item 5): for limits from
// 0.05 s to 3 s on a paper-sized lattice and on five ~1e6-node lattices (bench_scale's steep,
// coast and canyon grids, and the coast crossing round Cape Flattery that needs the global
// route), whether the request delivers a refined path (one exists on every scene: the request
// without a limit, the first row of each table, delivers it), its status, the delivered length,
// the wall time and the overrun beyond the limit (wall − limit), and when the refinement began.
// The requests run as the front ends run them (library defaults, every core, freed memory kept
// for the next request: keepFreedMemoryForReuse).
// Reports only; the tests assert (test/test_time_limit.cpp: every stage polls its termination).
// Usage: bench_time_limit [REPEATS]     (default 3; prints Markdown, one table per scene, and
//        a last line "max_overrun_s=…" for scripts/time_limit.sh)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "iaco3d/iaco3d.hpp"

namespace {
using namespace iaco3d;

struct Scene {
  std::string name;
  std::unique_ptr<BathymetryMap> map;
  Lattice lattice;
  Endpoint start, goal;
};

/// The node one level above the lowest feasible node of column (i, j).
Vec3 overSeabed(const Lattice& l, int i, int j) {
  for (int k = 0; k + 1 < l.shape()[2]; ++k)
    if (l.feasible(Index3(i, j, k))) return l.position(Index3(i, j, k + 1));
  return l.position(Index3(i, j, l.shape()[2] - 1));
}

/// The feasible node of column (i, j) nearest to level k (bench_scale's crossing ends).
Index3 feasibleNear(const Lattice& lat, int i, int j, int k) {
  for (int d = 0; d < lat.shape()[2]; ++d)
    for (int kk : {k - d, k + d})
      if (lat.feasible(Index3(i, j, kk))) return Index3(i, j, kk);
  return Index3(i, j, k);
}

/// What the delivered path is: the refinement finished, stopped with its best valid path so
/// far, or no refined path (the lattice path, or nothing).
const char* kindOf(const PlanOutcome& o) {
  const RunOutcome* b = o.best();
  if (!b) return "none";
  if (o.deliveredPath(*b) != &b->refined.positions) return "lattice";
  return b->refined.status == Status::kSuccess ? "refined" : "refined (stopped)";
}

std::vector<Scene> scenes() {
  const std::string data = std::string(IACO3D_SOURCE_DIR) + "/data/";
  const auto grid = [&](const char* file, BathymetryOptions o = {}) {
    return std::make_unique<BathymetryMap>(readEsriAscii(data + file), o);
  };
  std::vector<Scene> out;
  {
    Scene s{"shelf, seabed ridge (paper-sized)", grid("a_flat_shelf_21x21.asc"), {}, {}, {}};
    s.lattice = Lattice::fromMap(*s.map, s.map->defaultGeometry(11));
    s.start = Endpoint::node(Index3(0, 10, 4));
    s.goal = Endpoint::node(Index3(20, 2, 4));
    out.push_back(std::move(s));
  }
  {  // bench_scale steep 1e6: q × q nodes a level, q / 4 levels, (0,17,4) -> (20,4,8) scaled
    Scene s{"steep slope (bench_scale's steep grid)", grid("b_steep_slope_21x21.asc"), {}, {}, {}};
    const int q = int(std::lround(std::cbrt(4e6))), nz = q / 4;
    const double width = 21 * 1000.0;
    s.lattice = Lattice::fromMap(
        *s.map, s.map->geometryWithSpacing(
                    Vec3(width / q, width / q, s.map->defaultGeometry(nz).spacing.z())));
    const Index3 e = s.lattice.shape() - 1;
    s.start =
        Endpoint::node(feasibleNear(s.lattice, 0, int(std::lround(e[1] * 0.85)), int(e[2] * 0.4)));
    s.goal = Endpoint::node(
        feasibleNear(s.lattice, e[0], int(std::lround(e[1] * 0.2)), int(e[2] * 0.8)));
    out.push_back(std::move(s));
  }
  {  // bench_scale coast 1e6: README's lattice scaled, the strait out to its mouth
    Scene s{"coast, strait to its mouth (bench_scale's coast grid)",
            grid("e_juan_de_fuca_coast_179x106.asc", {20.0, 0.0}),
            {},
            {},
            {}};
    const LatticeGeometry base = s.map->defaultGeometry(31);
    s.lattice = Lattice::fromMap(
        *s.map, s.map->geometryWithSpacing(base.spacing / std::cbrt(1e6 / double(base.size()))));
    const Index3 e = s.lattice.shape() - 1;
    const auto near = [&](const Vec3& p) {
      const Index3 n = s.lattice.geometry().nearest(p).cwiseMax(0).cwiseMin(e);
      return Endpoint::node(feasibleNear(s.lattice, n[0], n[1], n[2]));
    };
    s.start = near(Vec3(424200, 5346300, -100));
    s.goal = near(Vec3(330000, 5370000, -100));
    out.push_back(std::move(s));
  }
  {
    Scene s{"coast round Cape Flattery (the global route)",
            grid("e_juan_de_fuca_coast_179x106.asc", {20.0, 0.0}),
            {},
            {},
            {}};
    s.lattice = Lattice::fromMap(*s.map, s.map->defaultGeometry(53));
    s.start = Endpoint::at(Vec3(424200, 5346300, -100));
    s.goal = Endpoint::at(Vec3(363200, 5333300, -50));
    out.push_back(std::move(s));
  }
  {
    Scene s{"canyon diagonal (bench_scale's canyon_a grid)",
            grid("f_juan_de_fuca_canyon_312x291.asc"),
            {},
            {},
            {}};
    s.lattice = Lattice::fromMap(*s.map, s.map->defaultGeometry(11));
    s.start = Endpoint::at(overSeabed(s.lattice, 0, 240));
    s.goal = Endpoint::at(overSeabed(s.lattice, 311, 20));
    out.push_back(std::move(s));
  }
  return out;
}

/// Why a request delivered no path, from where its message says the time ran out.
std::string whyNone(const PlanOutcome& o) {
  const std::string m = o.message.substr(0, o.message.find(';'));
  const std::size_t at = m.find("ran out");
  return at == std::string::npos ? m : m.substr(at);
}

}  // namespace

int main(int argc, char** argv) {
  keepFreedMemoryForReuse();  // as iaco3d_plan and planner_node do
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
  double maxOverrun = -kInf;
  std::string maxAt;
  for (const Scene& sc : scenes()) {
    const Index3 sh = sc.lattice.shape();
    std::printf(
        "### %s: %d × %d × %d = %lld nodes\n\n"
        "| time_limit_s | status | refined (of %d) | delivered length [m] (longest) | wall [s] "
        "(max) | wall − limit [s] (max) | refinement began at [s] (max) | no path: why |\n"
        "|---|---|---|---|---|---|---|---|\n",
        sc.name.c_str(), sh[0], sh[1], sh[2], sc.lattice.geometry().size(), repeats);
    for (double limit : {kInf, 0.05, 0.1, 0.25, 0.5, 1.0, 1.5, 3.0}) {
      double wallMax = 0, refineAt = 0, lengthMax = 0;
      int refined = 0;
      std::string status, kinds, why;
      for (int k = 0; k < repeats; ++k) {
        RequestOptions ro;
        ro.planner.time_limit_s = limit;
        ro.planner.colony.seed = 1 + std::uint64_t(k);
        if (std::isfinite(limit))
          ro.planner.colony.iterations = 100000;  // the limit, not the iterations, ends the colony
        double at = 0;
        const ProgressCallback progress = [&](const Progress& p) {
          if (p.stage == Stage::kRefine && at == 0) at = p.elapsed_s;
        };
        const auto t0 = std::chrono::steady_clock::now();
        const PlanOutcome o = planRequest(
            *sc.map, sc.lattice, PlanRequest{sc.start, sc.goal, 1, nullptr}, ro, {}, progress);
        const double wall =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        wallMax = std::max(wallMax, wall);
        refineAt = std::max(refineAt, at);
        const std::string kind = kindOf(o);
        refined += kind.rfind("refined", 0) == 0;
        if (const RunOutcome* b = o.best())
          lengthMax = std::max(lengthMax, polylineLength(*o.deliveredPath(*b)));
        else if (why.find(whyNone(o)) == std::string::npos)
          why += (why.empty() ? "" : "; ") + whyNone(o);
        if (kinds.find(kind) == std::string::npos) kinds += (kinds.empty() ? "" : ", ") + kind;
        if (status.find(toString(o.status)) == std::string::npos)
          status += (status.empty() ? "" : ", ") + std::string(toString(o.status));
      }
      const bool limited = std::isfinite(limit);
      if (limited && wallMax - limit > maxOverrun) {
        maxOverrun = wallMax - limit;
        maxAt = sc.name + ", time_limit_s " + std::to_string(limit).substr(0, 4);
      }
      char lim[32], over[32], len[32];
      std::snprintf(lim, sizeof lim, limited ? "%.2f" : "none", limit);
      std::snprintf(over, sizeof over, limited ? "%+.3f" : "", wallMax - limit);
      std::snprintf(len, sizeof len, lengthMax > 0 ? "%.1f" : "", lengthMax);
      std::printf("| %s | %s | %d (%s) | %s | %.3f | %s | %.3f | %s |\n", lim, status.c_str(),
                  refined, kinds.c_str(), len, wallMax, over, refineAt, why.c_str());
      std::fflush(stdout);
    }
    std::printf("\n");
  }
  std::printf("max_overrun_s=%.4f at %s\n", maxOverrun, maxAt.c_str());
  return 0;
}
