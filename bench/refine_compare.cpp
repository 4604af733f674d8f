// refine_compare — refined lengths, checks and times of refinePath on a fixed set of lattice
// paths, one line per case, so that two versions of the refinement can be compared
// (bench/refine_compare.sh builds this file against two revisions' include/ and joins the
// outputs). Uses only the API that every revision since the refine/ layout has.
//
// Cases: the peer benchmark's six bathymetry scenarios and 24 seeded random crossings of the
// paper lattice; for each the exact lattice optimum, refined with the default options and with
// pitch 8 deg + turns of 150 m + densify 250 m. (Long paths: bench_refine.)
#include <chrono>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "iaco3d/iaco3d.hpp"

namespace {

using iaco3d::Index3;

void report(const std::string& name, const iaco3d::BathymetryMap& map, const Index3& s,
            const Index3& g, const iaco3d::Lattice& lattice, const iaco3d::RefineOptions& ro) {
  iaco3d::SearchOptions so;
  if (ro.limitsPitch())
    so.window_vertical = iaco3d::windowVerticalForPitch(lattice.geometry(), s, g, ro.max_pitch_deg);
  const iaco3d::SearchGraph graph(lattice, map, s, g, so);
  if (!graph.reachable()) return;
  const iaco3d::PlanResult res = iaco3d::planOptimal(graph);
  const auto t0 = std::chrono::steady_clock::now();
  const iaco3d::RefinedPath r = iaco3d::refinePath(map, res.positions, ro);
  const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%s\t%.6f\t%.6f\t%s\t%lld\t%.6f\n", name.c_str(), res.length_m, r ? r.length_m : -1.0,
              iaco3d::toString(r.status), r.segment_checks, t);
}

iaco3d::RefineOptions vehicleLimits() {
  iaco3d::RefineOptions ro;
  ro.max_pitch_deg = 8;
  ro.min_turn_radius_m = 150;
  ro.densify_spacing_m = 250;
  return ro;
}

void peerScenarios(const std::string& data) {
  struct Sc {
    const char* name;
    const char* file;
    double minDepth, clearance;
    Index3 s, g;
  };
  const Sc scenarios[] = {
      {"A open", "a_flat_shelf_21x21.asc", 0, 0, {0, 10, 5}, {20, 4, 6}},
      {"B open", "b_steep_slope_21x21.asc", 0, 0, {0, 10, 5}, {20, 10, 9}},
      {"A ridge", "a_flat_shelf_21x21.asc", 0, 0, {0, 10, 4}, {20, 2, 4}},
      {"A banks", "a_flat_shelf_21x21.asc", 57, 0, {0, 18, 4}, {20, 2, 4}},
      {"B wall", "b_steep_slope_21x21.asc", 480, 0, {18, 0, 6}, {18, 20, 6}},
      {"A clearance", "a_flat_shelf_21x21.asc", 0, 10, {0, 10, 5}, {20, 2, 5}},
  };
  for (const Sc& sc : scenarios) {
    const iaco3d::BathymetryMap map(iaco3d::readEsriAscii(data + sc.file),
                                    {sc.clearance, sc.minDepth});
    const iaco3d::Lattice lattice = iaco3d::Lattice::fromMap(map, map.defaultGeometry(11));
    report(std::string("peers ") + sc.name, map, sc.s, sc.g, lattice, {});
    report(std::string("peers ") + sc.name + " limits", map, sc.s, sc.g, lattice, vehicleLimits());
  }
}

void randomCrossings(const std::string& data) {
  int n = 0;
  for (const char* file : {"a_flat_shelf_21x21.asc", "b_steep_slope_21x21.asc"}) {
    for (double minDepth : {0.0, 20.0}) {
      const iaco3d::BathymetryMap map(iaco3d::readEsriAscii(data + file), {5.0, minDepth});
      const iaco3d::Lattice lattice = iaco3d::Lattice::fromMap(map, map.defaultGeometry(11));
      std::mt19937_64 gen(42);
      auto pick = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(gen); };
      for (int tries = 0, accepted = 0; accepted < 6 && tries < 200; ++tries) {
        const bool alongX = pick(0, 1) == 0;
        Index3 s, g;
        s[0] = pick(0, 3);
        s[1] = pick(0, 20);
        g[0] = pick(17, 20);
        g[1] = pick(0, 20);
        if (!alongX) std::swap(s[0], s[1]), std::swap(g[0], g[1]);
        s[2] = pick(0, 10);
        g[2] = pick(0, 10);
        if (!lattice.feasible(s) || !lattice.feasible(g)) continue;
        ++accepted;
        const std::string name = "random " + std::to_string(++n);
        report(name, map, s, g, lattice, {});
        report(name + " limits", map, s, g, lattice, vehicleLimits());
      }
    }
  }
}

}  // namespace

int main() {
  const std::string data = std::string(IACO3D_SOURCE_DIR) + "/data/";
  std::printf("case\tlattice_m\trefined_m\tstatus\tchecks\ttime_s\n");
  peerScenarios(data);
  randomCrossings(data);
  return 0;
}
