// bench_refine — how refinePath's time grows with the length of the path it refines.
//
// The bundled steep-slope grid (21 x 21 km, 1 km cells) is resampled bilinearly to square cells
// of 21 km / P, so that a west→east lattice with P planes has one plane per cell and the map's
// segment check walks as many cells as a real fine grid would. min_depth 480 m turns the shelf
// into a wall that the path must bend around. The lattice path is the exact optimum (fast and
// deterministic), refined with the default options and with vehicle limits.
// Reports only; the tests assert. Usage: bench_refine [P ...]  (default: 100 300 1000 3000)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "iaco3d/iaco3d.hpp"

namespace {

/// Grid B resampled to `cells` x `cells` square cells over the same extent.
iaco3d::BathymetryGrid resampled(const iaco3d::BathymetryGrid& g, int cells) {
  iaco3d::BathymetryGrid out;
  out.xll = g.xll;
  out.yll = g.yll;
  out.cell = (g.xmax() - g.xll) / cells;
  out.elevation.resize(cells, cells);
  for (int i = 0; i < cells; ++i)
    for (int j = 0; j < cells; ++j)
      out.elevation(i, j) =
          g.seabed(out.xll + (i + 0.5) * out.cell, out.yll + (j + 0.5) * out.cell);
  return out;
}

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// The feasible level of column (n[0], n[1]) nearest to k (k itself when none is feasible).
int nearestFeasibleLevel(const iaco3d::Lattice& l, iaco3d::Index3 n, int k) {
  for (int d = 0; d < l.shape()[2]; ++d)
    for (int kk : {k - d, k + d})
      if (kk >= 0 && kk < l.shape()[2] && l.feasible(iaco3d::Index3(n[0], n[1], kk))) return kk;
  return k;
}

/// The map with the time spent in its segment checks measured: what the refinement costs itself
/// is the rest.
struct TimedMap {
  const iaco3d::BathymetryMap* map;
  mutable double checkSeconds = 0;
  bool isFree(const iaco3d::Vec3& p) const { return map->isFree(p); }
  bool isSegmentFree(const iaco3d::Vec3& a, const iaco3d::Vec3& b) const {
    const auto t0 = std::chrono::steady_clock::now();
    const bool free = map->isSegmentFree(a, b);
    checkSeconds += seconds(t0);
    return free;
  }
  std::string whyNotFree(const iaco3d::Vec3& p) const { return map->whyNotFree(p); }
};

struct Row {
  int planes = 0;
  double latticeLength = 0, refinedLength = 0, time = 0, checkTime = 0;
  long long checks = 0;
  std::size_t points = 0;
  std::string status;
};

Row refineOnce(const iaco3d::BathymetryMap& map, const std::vector<iaco3d::Vec3>& path,
               const iaco3d::RefineOptions& ro) {
  Row r;
  r.planes = int(path.size());
  r.latticeLength = iaco3d::polylineLength(path);
  const auto t0 = std::chrono::steady_clock::now();
  const TimedMap timed{&map};
  const iaco3d::RefinedPath rp = iaco3d::refinePath(timed, path, ro);
  r.time = seconds(t0);
  r.checkTime = timed.checkSeconds;
  r.refinedLength = rp.length_m;
  r.checks = rp.segment_checks;
  r.points = rp.positions.size();
  r.status = iaco3d::toString(rp.status);
  return r;
}

void print(const char* what, const Row& r) {
  std::printf("| %-22s | %6d | %11.1f | %11.1f | %9.4f | %9.4f | %10lld | %7zu | %-9s |\n", what,
              r.planes, r.latticeLength, r.refinedLength, r.time, r.time - r.checkTime, r.checks,
              r.points, r.status.c_str());
  std::fflush(stdout);
}

/// A crossing: planes along `axis` (0: x, 1: y) in the lattice column `across`, from level k0 to
/// level k1 (the nearest feasible ones).
struct Scenario {
  const char* name;
  int axis, across, k0, k1;
  double minDepth;  ///< [m]
};

/// The lattice of a scenario: P planes along the main axis over the grid's 21 km, 100 columns of
/// 210 m across it, 11 levels.
iaco3d::LatticeGeometry scenarioGeometry(const iaco3d::BathymetryMap& map, const Scenario& sc,
                                         const iaco3d::BathymetryGrid& base, int P) {
  iaco3d::LatticeGeometry geo = map.defaultGeometry(11);
  const double extent = base.xmax() - base.xll;  // square grid
  for (int axis : {0, 1}) {
    const int n = axis == sc.axis ? P : 100;
    geo.spacing[axis] = extent / n;
    geo.origin[axis] = (axis == 0 ? base.xll : base.yll) + extent / n / 2;
    geo.shape[axis] = n;
  }
  return geo;
}

/// Both refinements (taut; turns of 200 m densified every 100 m) of the exact lattice optimum of
/// one scenario with P planes.
void runScenario(const iaco3d::BathymetryGrid& base, const Scenario& sc, int P, bool resample) {
  const iaco3d::BathymetryMap map(resample ? resampled(base, P) : base, {5.0, sc.minDepth});
  const iaco3d::Lattice lattice = iaco3d::Lattice::fromMap(map, scenarioGeometry(map, sc, base, P));
  iaco3d::Index3 a, b;
  a[sc.axis] = 0, b[sc.axis] = P - 1;
  a[1 - sc.axis] = b[1 - sc.axis] = sc.across;
  a[2] = nearestFeasibleLevel(lattice, a, sc.k0);
  b[2] = nearestFeasibleLevel(lattice, b, sc.k1);
  if (!lattice.feasible(a) || !lattice.feasible(b)) {
    std::printf("| %s: end points infeasible at P = %d |\n", sc.name, P);
    return;
  }
  const iaco3d::PlanResult res =
      iaco3d::planOptimal(iaco3d::SearchGraph(lattice, map, a, b, iaco3d::SearchOptions{}));
  if (!res) {
    std::printf("| %s: no lattice path at P = %d |\n", sc.name, P);
    return;
  }
  print((std::string(sc.name) + ", taut").c_str(), refineOnce(map, res.positions, {}));
  iaco3d::RefineOptions lim;
  lim.min_turn_radius_m = 200;
  lim.densify_spacing_m = 100;
  print((std::string(sc.name) + ", R 200 m").c_str(), refineOnce(map, res.positions, lim));
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> sizes;
  for (int a = 1; a < argc; ++a) sizes.push_back(std::atoi(argv[a]));
  if (sizes.empty()) sizes = {100, 300, 1000, 3000};
  const iaco3d::BathymetryGrid base =
      iaco3d::readEsriAscii(std::string(IACO3D_SOURCE_DIR) + "/data/b_steep_slope_21x21.asc");
  // South→north at x = 18.4 km around the shelf bank (min_depth 480 m makes it a wall), and
  // west→east at y = 10.6 km up the slope (clearance only: the straight line is free).
  const Scenario scenarios[] = {{"around bank", 1, 87, 6, 6, 480.0},
                                {"up slope", 0, 50, 2, 8, 0.0}};
  for (bool resample : {false, true}) {
    std::printf("\n%s\n\n",
                resample ? "### Grid resampled to P x P cells (a segment check walks ~P cells)"
                         : "### Grid at its own 1 km cells (a segment check walks <= 42 cells)");
    std::printf("| %-22s | %6s | %11s | %11s | %9s | %9s | %10s | %7s | %-9s |\n", "refinement",
                "points", "lattice m", "refined m", "time s", "own s", "checks", "out pts",
                "status");
    std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---|\n");
    for (int P : sizes)
      for (const Scenario& sc : scenarios) runScenario(base, sc, P, resample);
  }
  return 0;
}
