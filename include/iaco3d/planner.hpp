// iaco3d — one entry point for every planner: choose IACO, ACO or the exact optimum by option.
#pragma once

#include <string>

#include "iaco3d/planners/colony.hpp"
#include "iaco3d/search/graph.hpp"
#include "iaco3d/search/lattice.hpp"
#include "iaco3d/planners/optimal.hpp"
#include "iaco3d/core/options.hpp"
#include "iaco3d/core/result.hpp"

namespace iaco3d {

enum class Algorithm : std::uint8_t { kIaco = 0, kAco = 1, kOptimal = 2 };

inline const char* toString(Algorithm a) {
  switch (a) {
    case Algorithm::kIaco: return "iaco";
    case Algorithm::kAco: return "aco";
    case Algorithm::kOptimal: return "optimal";
  }
  return "unknown";
}

/// Parses "iaco", "aco" or "optimal"; throws InvalidInput otherwise.
inline Algorithm parseAlgorithm(const std::string& s) {
  if (s == "iaco") return Algorithm::kIaco;
  if (s == "aco") return Algorithm::kAco;
  if (s == "optimal") return Algorithm::kOptimal;
  throw InvalidInput("algorithm '" + s + "' is unknown: allowed iaco, aco, optimal");
}

/// Everything a planning request needs besides the map, the lattice and the endpoints.
struct PlannerOptions {
  Algorithm algorithm = Algorithm::kIaco;
  SearchOptions search;
  IacoOptions iaco;
  AcoOptions aco;

  /// Sets the options common to both colonies on both (seed, ants, iterations, time budget).
  void setColony(std::uint64_t seed, int ants, int iterations, double timeLimit) {
    iaco.seed = aco.seed = seed;
    iaco.ants = aco.ants = ants;
    iaco.iterations = aco.iterations = iterations;
    iaco.time_limit_s = aco.time_limit_s = timeLimit;
  }
  /// Visits every option once, for table-driven front ends (CLI, ROS parameters, YAML, docs):
  /// the algorithm, the search options, the colony options (set on iaco; call syncColony()
  /// afterwards to copy them to aco), then the IACO-only and the ACO-only options.
  template <class V>
  void visit(V&& v) {
    v(algorithm, FieldInfo{"algorithm", "", 0, 2, "planner", {"iaco", "aco", "optimal"}});
    search.visit(v);
    iaco.visitColony(v);
    iaco.visitOwn(v);
    aco.visitOwn(v);
  }
  /// Copies the colony options shared by both colonies from iaco to aco.
  void syncColony() { static_cast<ColonyOptions&>(aco) = static_cast<const ColonyOptions&>(iaco); }

  void validate() {
    search.validate();
    if (algorithm == Algorithm::kIaco) iaco.validate();
    if (algorithm == Algorithm::kAco) aco.validate();
  }
};

/// Runs the chosen planner on a prepared graph.
inline PlanResult plan(const SearchGraph& graph, PlannerOptions opts,
                       const IterationCallback& onIteration = {}) {
  opts.validate();
  switch (opts.algorithm) {
    case Algorithm::kIaco: return Iaco(graph, opts.iaco).run(onIteration);
    case Algorithm::kAco: return Aco(graph, opts.aco).run(onIteration);
    case Algorithm::kOptimal: break;
  }
  return planOptimal(graph);
}

/// Snaps a world position [m] to its nearest lattice node and checks it: throws InvalidInput
/// naming the position, the node and the reason when it is outside the lattice or infeasible.
template <class Map>
Index3 snapToLattice(const Lattice& lattice, const Map& map, const Vec3& p, const char* what) {
  if (!p.allFinite())
    throw InvalidInput(std::string(what) + " " + detail::str(p) + " is not a finite position");
  const LatticeGeometry& g = lattice.geometry();
  Index3 n = g.nearest(p);
  const Vec3 lo = g.origin - g.spacing / 2, hi = g.position(g.shape - 1) + g.spacing / 2;
  // A position exactly on the outer half-spacing boundary rounds away from the lattice; the
  // message below allows it, so keep it on the boundary node.
  if (!lattice.contains(n) && (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all())
    n = n.max(0).min(g.shape - 1);
  if (!lattice.contains(n)) {
    throw InvalidInput(
        std::string(what) + " " + detail::str(p) + " is outside the lattice: allowed x " +
        detail::str(lo.x()) + " .. " + detail::str(hi.x()) + ", y " + detail::str(lo.y()) + " .. " +
        detail::str(hi.y()) + ", z " + detail::str(lo.z()) + " .. " + detail::str(hi.z()) + " m");
  }
  if (!lattice.feasible(n)) {
    std::string why = map.whyNotFree(lattice.position(n));
    if (why.empty()) why = "the node is marked infeasible";
    throw InvalidInput(std::string(what) + " " + detail::str(p) + " snaps to node " +
                       detail::str(n) + " at " + detail::str(lattice.position(n)) +
                       ", which is infeasible: " + why);
  }
  return n;
}

/// Convenience: builds the graph and plans in one call (lattice indices).
template <class Map>
PlanResult plan(const Lattice& lattice, const Map& map, const Index3& start, const Index3& goal,
                const PlannerOptions& opts, const IterationCallback& onIteration = {}) {
  const SearchGraph graph(lattice, map, start, goal, opts.search);
  return plan(graph, opts, onIteration);
}

}  // namespace iaco3d
