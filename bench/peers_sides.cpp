// iaco3d_peers_sides — the delivered path against the best dense-valid OMPL path (issue 23 item 3,
// the best side of every obstacle). Prints the Markdown body of docs/sides.md (scripts/sides.sh
// adds the header).
//
// Scenes: the scenarios of docs/peers.md (the paper's maps, open and obstructed, and the OctoMap
// gap when built with OctoMap), the topology scenes (test/route_fixtures.hpp and the real coast),
// and near-tie banks (test/side_fixtures.hpp: a round bank off the straight crossing, both sides
// nearly the same length). iaco3d: planRequest with the library defaults (IACO, one thread),
// seeds 1..N; the delivered path is the best run's (PlanOutcome::best). *Before*: the runs' own
// lattice paths refined, as the request delivered them before the corridors were compared.
// OMPL: RRT-Connect + simplify, RRT* and BIT*, seeds 1..N, with a budget each; a peer's path
// counts only when it passes the map's path validator AND dense sampling (a point every 1/20 of
// the lattice's smallest spacing): a path that crosses the seabed does not count.
//
// Usage: iaco3d_peers_sides [--seeds N] [--budget S]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "iaco3d/iaco3d.hpp"
#include "iaco3d/planners/route_planner.hpp"
#include "iaco3d/request.hpp"
#ifdef IACO3D_HAVE_OCTOMAP
#include "iaco3d/maps/octomap.hpp"
#endif
#include "ompl_peer.hpp"
#include "paper_scenes.hpp"
#include "peer_flags.hpp"
#include "route_fixtures.hpp"
#include "side_fixtures.hpp"

using namespace iaco3d;

namespace {

struct Row {
  std::string name;
  long long nodes = 0;
  bool straightFree = false;
  double straight = NAN, before = NAN, delivered = NAN, ompl = NAN;
  std::string omplBy;
  int omplFound = 0, omplRefused = 0, deliveredValid = 0, corridorWins = 0, seeds = 0;
};
std::vector<Row> gRows;

/// What the runs' own lattice paths refine to (the request before issue 23 item 3).
template <class Map>
double ownRefined(const Map& map, const PlanOutcome& o, const RequestOptions& ro) {
  double best = NAN;
  for (const RunOutcome& r : o.runs) {
    if (!r.raw) continue;
    const std::vector<Vec3> path =
        o.route ? r.raw.positions : joinEnds(r.raw.positions, o.start_join, o.goal_join);
    const RefinedPath own = refinePath(map, path, ro.refine);
    if (own && !(own.length_m >= best)) best = own.length_m;
  }
  return best;
}

template <class Map>
void runScene(const std::string& title, const Map& map, const Lattice& l, const Endpoint& s,
              const Endpoint& g, const Vec3& ps, const Vec3& pg, const Vec3& lo, const Vec3& hi,
              int seeds, double budget) {
  Row row;
  row.name = title;
  row.nodes = l.geometry().size();
  row.seeds = seeds;
  row.straight = (pg - ps).norm();
  row.straightFree = map.isSegmentFree(ps, pg);
  const double step = l.geometry().spacing.minCoeff() / 20;
  for (int k = 0; k < seeds; ++k) {
    RequestOptions ro;
    ro.planner.colony.seed = 1 + std::uint64_t(k);
    ro.planner.search.threads = 1;
    const PlanOutcome o = planRequest(map, l, PlanRequest{s, g, 1, nullptr}, ro);
    const RunOutcome* b = o.best();
    if (!b) continue;
    const std::vector<Vec3>& p = *o.deliveredPath(*b);
    const double len = polylineLength(p);
    if (!(len <= row.delivered)) row.delivered = len;  // the worst seed (NaN first)
    row.deliveredValid += bench::validPath(map, p, step);
    row.corridorWins += b->corridor >= 0;
    const double own = ownRefined(map, o, ro);
    if (!(own <= row.before)) row.before = own;
  }
  for (bench::Peer peer : {bench::Peer::kRrtConnect, bench::Peer::kRrtStar, bench::Peer::kBitStar})
    for (int k = 0; k < seeds; ++k) {
      ompl::RNG::setSeed(1 + k);
      const std::vector<Vec3> p = bench::omplPath(map, lo, hi, ps, pg, peer, budget);
      if (p.empty()) continue;
      ++row.omplFound;
      if (!bench::validPath(map, p, step)) {
        ++row.omplRefused;
        continue;
      }
      const double len = polylineLength(p);
      if (!(len >= row.ompl)) row.ompl = len, row.omplBy = bench::name(peer);
    }
  gRows.push_back(row);
  std::fprintf(stderr, "%s: delivered %.1f, before %.1f, OMPL %.1f\n", title.c_str(), row.delivered,
               row.before, row.ompl);
}

template <class Map>
void nodeScene(const std::string& title, const Map& map, const Lattice& l, const Index3& s,
               const Index3& g, const Vec3& lo, const Vec3& hi, int seeds, double budget) {
  runScene(title, map, l, Endpoint::node(s), Endpoint::node(g), l.position(s), l.position(g), lo,
           hi, seeds, budget);
}

/// The box OMPL samples on a bathymetry map: the grid × [the lattice's deepest level, −min_depth].
Vec3 gridLow(const BathymetryMap& m, const Lattice& l) {
  return Vec3(m.grid().xll, m.grid().yll, l.geometry().origin.z());
}
Vec3 gridHigh(const BathymetryMap& m) {
  return Vec3(m.grid().xmax(), m.grid().ymax(), -m.options().min_depth);
}

std::string fmt(double m) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", m);
  return std::isnan(m) ? "—" : b;
}

std::string ratioText(double r) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4f", r);
  return std::isnan(r) ? "—" : b;
}

void printTable(int seeds, double budget) {
  std::printf(
      "| scene | lattice nodes | straight line [m] | before: own paths refined, worst seed [m] | "
      "delivered, worst seed [m] | dense-valid | a corridor delivered | best dense-valid OMPL "
      "[m] (by) | OMPL paths refused by the dense check | delivered / best OMPL | ≤ 1.005? |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  int met = 0, compared = 0;
  double worst = 0;
  for (const Row& r : gRows) {
    const double ratio = r.delivered / r.ompl;
    const bool ok = !(ratio > 1.005);
    if (!std::isnan(ratio)) ++compared, met += ok, worst = std::max(worst, ratio);
    std::printf("| %s | %lld | %s%s | %s | %s | %d/%d | %d/%d | %s (%s) | %d of %d | %s | %s |\n",
                r.name.c_str(), r.nodes, fmt(r.straight).c_str(),
                r.straightFree ? " (free)" : " (blocked)", fmt(r.before).c_str(),
                fmt(r.delivered).c_str(), r.deliveredValid, r.seeds, r.corridorWins, r.seeds,
                fmt(r.ompl).c_str(), r.omplBy.empty() ? "none valid" : r.omplBy.c_str(),
                r.omplRefused, r.omplFound, ratioText(ratio).c_str(),
                std::isnan(ratio) ? "—"
                : ok              ? "yes"
                                  : "**no**");
  }
  std::printf(
      "\nDelivered ≤ 1.005 × the best dense-valid OMPL path (%d seeds × 3 planners, %.3g s "
      "each) on %d of %d scenes compared; worst ratio %.4f.\n",
      seeds, budget, met, compared, worst);
}

}  // namespace

int main(int argc, char** argv) {
  int seeds = 3;
  double budget = 1.0;
  if (!bench::parsePeerFlags(argc, argv, seeds, budget,
                             [](const std::string&, const char*) { return false; })) {
    std::fprintf(stderr, "usage: iaco3d_peers_sides [--seeds N] [--budget S]\n");
    return 2;
  }
  if (!bench::peerFlagsValid("iaco3d_peers_sides", seeds, budget)) return 2;
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  const std::string data = std::string(IACO3D_SOURCE_DIR) + "/data";
  for (const bench::Scenario& sc : bench::paperScenarios(data)) {
    BathymetryOptions bo;
    bo.min_depth = sc.min_depth;
    bo.clearance = sc.clearance;
    const BathymetryMap map(readEsriAscii(sc.file), bo);
    const Lattice l = Lattice::fromMap(map, map.defaultGeometry(11));
    nodeScene("peers: " + sc.name, map, l, sc.start, sc.goal, gridLow(map, l), gridHigh(map), seeds,
              budget);
  }
  namespace rf = route_fixtures;
#ifdef IACO3D_HAVE_OCTOMAP
  {
    const OctomapMap map(readOcTree(data + "/octomap_gap_and_overhang.bt"));
    const Lattice l = map.lattice(map.defaultGeometry());
    nodeScene("peers: OctoMap gap and overhang", map, l,
              snapToLattice(l, map, Vec3(0.5, 6.5, 3.5), "start"),
              snapToLattice(l, map, Vec3(40.5, 6.5, 6.5), "goal"), map.bounds().min,
              map.bounds().max, seeds, budget);
  }
  for (const rf::OctoCase& c : {rf::harbourBasin(), rf::breakwater(), rf::behindBlock()}) {
    const OctomapMap map(fixtures::buildTree(c.scene), {}, c.scene.bounds());
    const Lattice l = map.lattice(c.scene.geometry());
    nodeScene("topology: " + c.scene.name, map, l, c.scene.start, c.scene.goal, map.bounds().min,
              map.bounds().max, seeds, budget);
  }
#endif
  {
    const rf::GridCase c = rf::fjord();
    const BathymetryMap map(c.grid, c.options);
    const Lattice l = Lattice::fromMap(map, map.defaultGeometry(c.levels));
    nodeScene("topology: fjord with two arms", map, l, c.start, c.goal, gridLow(map, l),
              gridHigh(map), seeds, budget);
  }
  const BathymetryMap coast(readEsriAscii(data + "/e_juan_de_fuca_coast_179x106.asc"), {20.0, 0.0});
  for (int levels : {31, 53}) {
    const Lattice l = Lattice::fromMap(coast, coast.defaultGeometry(levels));
    const std::string lv = std::to_string(levels) + " levels";
    nodeScene("topology: coast round Cape Flattery, " + lv, coast, l,
              snapToLattice(l, coast, Vec3(424200, 5346300, -100), "start"),
              snapToLattice(l, coast, Vec3(363200, 5333300, -50), "goal"), gridLow(coast, l),
              gridHigh(coast), seeds, budget);
    nodeScene("topology: coast, strait to off Barkley Sound, " + lv, coast, l,
              snapToLattice(l, coast, Vec3(427200, 5347300, -120), "start"),
              snapToLattice(l, coast, Vec3(297200, 5417300, -40), "goal"), gridLow(coast, l),
              gridHigh(coast), seeds, budget);
  }
  for (const auto& [offset, rise] : side_fixtures::kBankScenes) {
    const side_fixtures::NearTieBank b(offset, rise);
    runScene("near tie: bank " + std::to_string(int(offset)) + " m north of a crossing rising " +
                 std::to_string(int(rise)) + " m",
             b.map, b.lattice, Endpoint::at(b.start), Endpoint::at(b.goal), b.start, b.goal,
             gridLow(b.map, b.lattice), gridHigh(b.map), seeds, budget);
  }
  printTable(seeds, budget);
  return 0;
}
