// iaco3d — one entry point for every planner: choose IACO, ACO or the exact optimum by option
// (the planner table, Algorithm and PlannerOptions: planners/registry.hpp; iaco3d/planner.hpp
// includes this header, for the code that includes it by that name).
#pragma once

#include <string>

#include "iaco3d/core/options.hpp"
#include "iaco3d/core/result.hpp"
#include "iaco3d/core/termination.hpp"
#include "iaco3d/planners/colony.hpp"
#include "iaco3d/planners/optimal.hpp"
#include "iaco3d/planners/registry.hpp"
#include "iaco3d/search/graph.hpp"
#include "iaco3d/search/lattice.hpp"

namespace iaco3d {

/// Runs the chosen planner on a prepared graph until it finishes or `stop` fires (its deadline:
/// kTimedOut, its predicate: kCancelled, each with the best path so far); opts.time_limit_s is
/// not read (the caller folded it into `stop`). `fitness` scores ant paths when colony.fitness
/// is refined (planners/fitness.hpp: refinedFitness); `onIteration` reports each colony
/// iteration (returning false cancels the run).
inline PlanResult plan(const SearchGraph& graph, const PlannerOptions& opts,
                       const Termination& stop, const IterationCallback& onIteration = {},
                       const FitnessFunction& fitness = {}) {
  opts.validate();
  return plannerEntry(opts.algorithm).plan(graph, opts, stop, onIteration, fitness);
}

/// The same, stopped by opts.time_limit_s alone.
inline PlanResult plan(const SearchGraph& graph, const PlannerOptions& opts,
                       const IterationCallback& onIteration = {},
                       const FitnessFunction& fitness = {}) {
  return plan(graph, opts, opts.termination(), onIteration, fitness);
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

/// Convenience: builds the graph and plans in one call (lattice indices); opts.time_limit_s
/// bounds the planner from the end of the graph build (planRequest bounds the build too).
template <class Map>
PlanResult plan(const Lattice& lattice, const Map& map, const Index3& start, const Index3& goal,
                const PlannerOptions& opts, const IterationCallback& onIteration = {}) {
  const SearchGraph graph(lattice, map, start, goal, opts.search);
  return plan(graph, opts, onIteration);
}

}  // namespace iaco3d
