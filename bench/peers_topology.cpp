// iaco3d_peers_topology — planning in any topology (issue 9) beside a 26-connected A* (the
// resolution-complete reference on the same lattice) and OMPL on the same maps, validity rule,
// start and goal. Prints the Markdown section "Planning in any topology" of docs/peers.md
// (scripts/peers.sh adds the header and runs it after iaco3d_peers).
//
// Scenes: the topology fixtures of test/route_fixtures.hpp (OctoMap trees: harbour basin,
// breakwater with a far gap, goal behind a block; a bathymetry fjord with two arms) and the real
// coast data/e_juan_de_fuca_coast_179x106.asc on two lattices (31 levels, and 53 levels =
// ~1e6 nodes). iaco3d runs the request pipeline (planRequest, one thread as OMPL): the single
// axis-aligned plane lattice first, the route when it cannot join start and goal; then
// refinePath. Its time is the whole request, judged against issue 9's targets.
//
// Usage: iaco3d_peers_topology [--seeds N] [--budget S]
//        iaco3d_peers_topology --picture OUT.json   (the data of docs/img/route_planes_fjord.png)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <functional>
#include <string>
#include <vector>

#include "iaco3d/iaco3d.hpp"
#include "iaco3d/planners/route_planner.hpp"
#include "iaco3d/request.hpp"
#include "ompl_peer.hpp"
#include "peer_flags.hpp"
#include "route_fixtures.hpp"

using namespace iaco3d;
using Clock = std::chrono::steady_clock;

namespace {

/// CPU time of this process [s] (every thread; the requests here run on one).
double cpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
using bench::Peer;
using bench::validPath;

/// One OMPL run's length [m] (NaN when it found none).
template <class Map>
double omplLength(const Map& map, const Vec3& lo, const Vec3& hi, const Vec3& s, const Vec3& g,
                  Peer peer, double budget) {
  const std::vector<Vec3> p = bench::omplPath(map, lo, hi, s, g, peer, budget);
  return p.empty() ? NAN : polylineLength(p);
}

/// What one iaco3d request delivers.
struct Delivered {
  bool routed = false;  ///< along the route (false: the single plane lattice joined the ends)
  double raw = NAN, refined = NAN, optimum = NAN, time_s = NAN, cpu_s = NAN;
  std::size_t legs = 1;
  bool valid = false;
};

/// One request through the pipeline every front end uses (planRequest: graph, optimum, route
/// when the plane lattice cannot join the ends, colony, refinement), on one thread.
template <class Map>
Delivered request(const Map& map, const Lattice& l, const Index3& s, const Index3& g,
                  std::uint64_t seed, Fitness fitness = Fitness::kLattice) {
  RequestOptions ro;
  ro.planner.colony.seed = seed;
  ro.planner.colony.fitness = fitness;
  ro.planner.search.threads = 1;
  Delivered d;
  const double c0 = cpuSeconds();
  const PlanOutcome o =
      planRequest(map, l, PlanRequest{Endpoint::node(s), Endpoint::node(g), 1}, ro);
  d.cpu_s = cpuSeconds() - c0;
  d.time_s = o.time_s;
  d.routed = o.route.has_value();
  if (o.route) d.legs = o.route->legs.size();
  d.optimum = o.optimum.length_m;
  if (o.runs.empty() || !o.runs[0].raw) return d;
  const RunOutcome& r = o.runs[0];
  d.raw = polylineLength(r.raw.positions);
  d.refined = r.refined ? r.refined.length_m : NAN;
  d.valid = r.refined &&
            validPath(map, r.refined.positions, l.geometry().spacing.minCoeff() / 20) &&
            validPath(map, r.raw.positions, l.geometry().spacing.minCoeff() / 20);
  return d;
}

/// One scene's figures for the targets table.
struct SceneSummary {
  std::string name;
  long long nodes = 0;
  bool routed = false;
  double deliveredOverAstar = NAN, deliveredOverOmpl = NAN;
  double wallMedian = NAN, wallMax = NAN, cpuMedian = NAN;
};
std::vector<SceneSummary> gSummaries;

double median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return std::isnan(x); }), v.end());
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Scene {
  std::string name, unit;  // unit: "m" or "km"
  std::function<void(int seeds, double budget)> run;
};

double mean(const std::vector<double>& v) {
  double s = 0;
  int n = 0;
  for (double x : v)
    if (!std::isnan(x)) s += x, ++n;
  return n ? s / n : NAN;
}
double maxOf(const std::vector<double>& v) {
  double m = NAN;
  for (double x : v)
    if (!std::isnan(x) && !(x <= m)) m = x;
  return m;
}
double minOf(const std::vector<double>& v) {
  double m = NAN;
  for (double x : v)
    if (!std::isnan(x) && !(x >= m)) m = x;
  return m;
}

/// Runs one scene and prints its table rows.
template <class Map>
void runScene(const std::string& title, const Map& map, const Lattice& l, const Index3& s,
              const Index3& g, const Vec3& lo, const Vec3& hi, int seeds, double budget) {
  const double unit = l.geometry().spacing.x() >= 100 ? 1000 : 1;
  const char* u = unit == 1000 ? "km" : "m";
  const Vec3 ps = l.position(s), pg = l.position(g);
  const auto t0 = Clock::now();
  const GlobalRoute astar = findRoute(l, map, s, g);
  const double astarTime = since(t0);
  std::vector<double> raw, ref, time, cpu;
  Delivered d;
  int valid = 0;
  for (int k = 0; k < seeds; ++k) {
    d = request(map, l, s, g, 1 + std::uint64_t(k));
    raw.push_back(d.raw);
    ref.push_back(d.refined);
    time.push_back(d.time_s);
    cpu.push_back(d.cpu_s);
    valid += d.valid;
  }
  std::printf("### %s\n\n", title.c_str());
  std::printf("Lattice %d × %d × %d = %lld nodes, start %s, goal %s. iaco3d: %s (%zu leg(s)).\n\n",
              l.shape()[0], l.shape()[1], l.shape()[2], l.geometry().size(), detail::str(s).c_str(),
              detail::str(g).c_str(),
              d.routed ? "the plane lattice cannot join them: planAlongRoute"
                       : "the single axis-aligned plane lattice joins them",
              d.legs);
  std::printf("| method | length [%s] mean (min .. max) | vs A* | time [s], mean | valid |\n", u);
  std::printf("|---|---|---|---|---|\n");
  const double A = astar.length_m;
  std::printf("| straight line (lower bound) | %.3f | %.3f | | |\n", (pg - ps).norm() / unit,
              (pg - ps).norm() / A);
  std::printf("| 26-connected A* (exact on the lattice graph) | %.3f | 1 | %.3f | yes |\n",
              A / unit, astarTime);
  std::printf("| iaco3d exact optimum over what the colonies search | %.3f | %.4f | | |\n",
              d.optimum / unit, d.optimum / A);
  std::printf("| iaco3d IACO raw, %d seeds | %.3f (%.3f .. %.3f) | %.4f max | %.3f | %d/%d |\n",
              seeds, mean(raw) / unit, minOf(raw) / unit, maxOf(raw) / unit, maxOf(raw) / A,
              mean(time), valid, seeds);
  std::printf(
      "| iaco3d IACO refined (delivered) | %.3f (%.3f .. %.3f) | %.4f max | (incl.) | %d/%d |\n",
      mean(ref) / unit, minOf(ref) / unit, maxOf(ref) / unit, maxOf(ref) / A, valid, seeds);
  if (!d.routed) {  // the refined fitness applies on the plane lattice (route legs: lattice)
    std::vector<double> fit, fitTime;
    int fitValid = 0;
    for (int k = 0; k < seeds; ++k) {
      const Delivered f = request(map, l, s, g, 1 + std::uint64_t(k), Fitness::kRefined);
      fit.push_back(f.refined);
      fitTime.push_back(f.time_s);
      fitValid += f.valid;
    }
    std::printf(
        "| iaco3d IACO refined, colony.fitness = refined | %.3f (%.3f .. %.3f) | %.4f max | %.3f "
        "| %d/%d |\n",
        mean(fit) / unit, minOf(fit) / unit, maxOf(fit) / unit, maxOf(fit) / A, mean(fitTime),
        fitValid, seeds);
  }
  double bestOmpl = NAN;
  const double own = mean(time);
  for (Peer p : {Peer::kRrtConnect, Peer::kRrtStar, Peer::kBitStar})
    for (double b : {budget, own}) {
      std::vector<double> len;
      int found = 0;
      for (int k = 0; k < seeds; ++k) {
        ompl::RNG::setSeed(1 + k);
        len.push_back(omplLength(map, lo, hi, ps, pg, p, b));
        found += !std::isnan(len.back());
      }
      if (b == budget)
        bestOmpl = std::isnan(bestOmpl) ? minOf(len) : std::min(bestOmpl, minOf(len));
      std::printf("| OMPL %s, %.3f s%s | %.3f (%.3f .. %.3f) | %.4f min | %.3f | found %d/%d |\n",
                  bench::name(p), b, b == budget ? "" : " (iaco3d's time)", mean(len) / unit,
                  minOf(len) / unit, maxOf(len) / unit, minOf(len) / A, b, found, seeds);
    }
  std::printf(
      "\niaco3d delivered / A*: max %.4f; mean delivered / best OMPL path in %.3g s: %.4f; "
      "request time mean %.3f s (CPU %.3f s).\n\n",
      maxOf(ref) / A, budget, mean(ref) / bestOmpl, own, mean(cpu));
  gSummaries.push_back(SceneSummary{title, l.geometry().size(), d.routed, maxOf(ref) / A,
                                    mean(ref) / bestOmpl, median(time), maxOf(time), median(cpu)});
}

/// The targets of issue 9 ("What must be shown"), judged on the numbers above: delivered path
/// <= 1.02 x A* and within 2 % of the best OMPL path in the budget; the whole request under 1 s
/// on paper-sized lattices (<= 1e5 nodes) and under 5 s up to 1e6 nodes.
void printTargets(double budget) {
  std::printf("### Targets of issue 9\n\n");
  std::printf(
      "| scene | nodes | delivered / A* (max) | <= 1.02? | mean delivered / best OMPL in %.3g s | "
      "within 2 %%? | request [s] wall median (max) | CPU median | target | met (wall / CPU)? "
      "|\n|---|---|---|---|---|---|---|---|---|---|\n",
      budget);
  for (const SceneSummary& s : gSummaries) {
    const double target = s.nodes <= 100000 ? 1.0 : 5.0;
    const bool astarOk = s.deliveredOverAstar <= 1.02, omplOk = s.deliveredOverOmpl <= 1.02;
    std::printf("| %s | %lld | %.4f | %s | %.4f | %s | %.3f (%.3f) | %.3f | < %.0f s | %s / %s |\n",
                s.name.c_str(), s.nodes, s.deliveredOverAstar, astarOk ? "yes" : "**no**",
                s.deliveredOverOmpl, omplOk ? "yes" : "**no**", s.wallMedian, s.wallMax,
                s.cpuMedian, target, s.wallMedian < target ? "yes" : "**no**",
                s.cpuMedian < target ? "yes" : "**no**");
  }
  std::printf("\n");
}

/// Writes what docs/img/route_planes_fjord.png shows (scripts/plot_route.py draws it): the fjord
/// grid, the A* route, each leg's junctions and lattice shape, the raw and the refined path.
void writePicture(const std::string& file) {
  const route_fixtures::GridCase c = route_fixtures::fjord();
  const BathymetryMap map(c.grid, c.options);
  const Lattice l = Lattice::fromMap(map, map.defaultGeometry(c.levels));
  const RouteResult r = planAlongRoute(map, l, c.start, c.goal, PlannerOptions{});
  const RefinedPath ref = refinePath(map, r.positions, RefineOptions{});
  FILE* f = std::fopen(file.c_str(), "w");
  if (!f) throw InvalidInput("cannot write --picture '" + file + "'");
  const auto points = [f](const char* key, const std::vector<Vec3>& p) {
    std::fprintf(f, "\"%s\": [", key);
    for (std::size_t n = 0; n < p.size(); ++n)
      std::fprintf(f, "%s[%.6f, %.6f, %.6f]", n ? ", " : "", p[n].x(), p[n].y(), p[n].z());
    std::fprintf(f, "],\n");
  };
  const BathymetryGrid& g = map.grid();
  std::fprintf(f, "{\"cell\": %g, \"xll\": %g, \"yll\": %g, \"elevation\": [", g.cell, g.xll,
               g.yll);
  for (int j = 0; j < g.nrows(); ++j) {
    std::fprintf(f, "%s[", j ? ", " : "");
    for (int i = 0; i < g.ncols(); ++i) std::fprintf(f, "%s%g", i ? ", " : "", g.elevation(i, j));
    std::fprintf(f, "]");
  }
  std::fprintf(f, "],\n\"spacing\": %g,\n", l.geometry().spacing.x());
  points("route", r.route.positions);
  points("raw", r.positions);
  points("refined", ref.positions);
  std::fprintf(
      f, "\"lengths\": {\"route\": %.3f, \"optimum\": %.3f, \"raw\": %.3f, \"refined\": %.3f},\n",
      r.route.length_m, r.optimum_length_m, r.length_m, ref.length_m);
  std::fprintf(f, "\"legs\": [");
  for (std::size_t n = 0; n < r.legs.size(); ++n) {
    const RouteLeg& leg = r.legs[n];
    std::fprintf(f,
                 "%s{\"from\": [%.6f, %.6f], \"to\": [%.6f, %.6f], \"planes\": %d, \"across\": %d}",
                 n ? ", " : "", leg.from.x(), leg.from.y(), leg.to.x(), leg.to.y(), leg.shape[0],
                 leg.shape[1]);
  }
  std::fprintf(f, "]}\n");
  std::fclose(f);
}

}  // namespace

int main(int argc, char** argv) {
  int seeds = 3;
  double budget = 1.0;
  std::string picture;
  if (!bench::parsePeerFlags(argc, argv, seeds, budget, [&](const std::string& k, const char* v) {
        if (k != "--picture") return false;
        picture = v;
        return true;
      })) {
    std::fprintf(stderr, "usage: iaco3d_peers_topology [--seeds N] [--budget S] | --picture F\n");
    return 2;
  }
  if (!picture.empty()) {
    writePicture(picture);
    return 0;
  }
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  namespace rf = route_fixtures;
#ifdef IACO3D_HAVE_OCTOMAP
  for (const rf::OctoCase& c : {rf::harbourBasin(), rf::breakwater(), rf::behindBlock()}) {
    const OctomapMap map(fixtures::buildTree(c.scene), {}, c.scene.bounds());
    const Lattice l = map.lattice(c.scene.geometry());
    runScene("OctoMap: " + c.scene.name, map, l, c.scene.start, c.scene.goal, map.bounds().min,
             map.bounds().max, seeds, budget);
  }
#endif
  const auto grid = [&](const std::string& title, const BathymetryMap& map, const Lattice& l,
                        const Index3& s, const Index3& g) {
    const BathymetryGrid& gr = map.grid();
    runScene(title, map, l, s, g, Vec3(gr.xll, gr.yll, l.geometry().origin.z()),
             Vec3(gr.xmax(), gr.ymax(), -map.options().min_depth), seeds, budget);
  };
  {
    const rf::GridCase c = rf::fjord();
    const BathymetryMap map(c.grid, c.options);
    grid("bathymetry: fjord with two arms", map,
         Lattice::fromMap(map, map.defaultGeometry(c.levels)), c.start, c.goal);
  }
  const BathymetryMap coast(
      readEsriAscii(std::string(IACO3D_SOURCE_DIR) + "/data/e_juan_de_fuca_coast_179x106.asc"),
      {20.0, 0.0});
  for (int levels : {31, 53}) {
    const Lattice l = Lattice::fromMap(coast, coast.defaultGeometry(levels));
    const Index3 s = snapToLattice(l, coast, Vec3(424200, 5346300, -100), "start");
    const Index3 g = snapToLattice(l, coast, Vec3(363200, 5333300, -50), "goal");
    grid("real coast: the strait round Cape Flattery to off the Olympic coast, " +
             std::to_string(levels) + " levels",
         coast, l, s, g);
  }
  for (int levels : {31, 53}) {
    const Lattice l = Lattice::fromMap(coast, coast.defaultGeometry(levels));
    const Index3 s = snapToLattice(l, coast, Vec3(427200, 5347300, -120), "start");
    const Index3 g = snapToLattice(l, coast, Vec3(297200, 5417300, -40), "goal");
    grid("real coast: Strait of Juan de Fuca to off Barkley Sound, " + std::to_string(levels) +
             " levels",
         coast, l, s, g);
  }
  printTargets(budget);
  return 0;
}
