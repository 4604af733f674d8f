// iaco3d — one entry point for every planner: choose IACO, ACO or the exact optimum by option
// (iaco3d/planner.hpp includes this header, for the code that includes it by that name).
#pragma once

#include <string>

#include "iaco3d/core/options.hpp"
#include "iaco3d/core/result.hpp"
#include "iaco3d/core/termination.hpp"
#include "iaco3d/planners/colony.hpp"
#include "iaco3d/planners/optimal.hpp"
#include "iaco3d/search/graph.hpp"
#include "iaco3d/search/lattice.hpp"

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

/// Everything a planning request needs besides the map, the lattice and the endpoints. The
/// options both colonies share (ants, iterations, seed, ...) are held once, in `colony`; `iaco`
/// and `aco` hold only what is particular to each.
struct PlannerOptions {
  Algorithm algorithm = Algorithm::kIaco;
  /// The request's wall-clock budget [s]: read once, by the entry point (planRequest, plan()
  /// without a Termination, planAlongRoute), into the one Termination its stages then poll
  /// (graph build, route, colony, optimum, refinement). When it runs out the best path so far is
  /// returned with status timed_out. A stage handed a Termination never reads it again.
  double time_limit_s = kInf;
  SearchOptions search;
  ColonyOptions colony;   ///< shared by IACO and the classic ACO
  ExclusionOptions iaco;  ///< IACO only (eq. 11, 15)
  SharedOptions aco;      ///< classic ACO only (eq. 10, 14)

  /// The full option set of IACO (the shared colony options plus the IACO-only ones).
  IacoOptions iacoOptions() const {
    IacoOptions o;
    static_cast<ColonyOptions&>(o) = colony;
    static_cast<ExclusionOptions&>(o) = iaco;
    return o;
  }
  /// The full option set of the classic ACO.
  AcoOptions acoOptions() const {
    AcoOptions o;
    static_cast<ColonyOptions&>(o) = colony;
    static_cast<SharedOptions&>(o) = aco;
    return o;
  }
  /// Visits every option once, for table-driven front ends (CLI, ROS parameters, YAML, docs).
  template <class V>
  void visit(V&& v) {
    v(algorithm, FieldInfo{"algorithm", "", 0, 2, "planner", {"iaco", "aco", "optimal"}});
    v(time_limit_s, timeLimitField());
    search.visit(v);
    colony.visitColony(v);
    iaco.visit(v);
    aco.visit(v);
  }
  /// Throws InvalidInput naming the first option out of range (those of the chosen algorithm).
  void validate() const {
    detail::checkField("planner", time_limit_s, timeLimitField());
    SearchOptions s = search;
    s.validate();
    if (algorithm == Algorithm::kOptimal) return;  // the optimum has no colony options
    ColonyOptions c = colony;
    detail::validateFields("colony", c);
    if (algorithm == Algorithm::kIaco) iacoOptions().validate();
    if (algorithm == Algorithm::kAco) acoOptions().validate();
  }
  /// The one Termination of a run from this option: `stop`, with a deadline no later than
  /// time_limit_s from now.
  Termination termination(const Termination& stop = {}) const { return stop.within(time_limit_s); }

 private:
  static FieldInfo timeLimitField() {
    return {"time_limit_s", "s", 0, kInf, "wall-clock budget of the whole request (inf: none)"};
  }
};

/// Runs the chosen planner on a prepared graph until it finishes or `stop` fires (its deadline:
/// kTimedOut, its predicate: kCancelled, each with the best path so far); opts.time_limit_s is
/// not read (the caller folded it into `stop`). `fitness` scores ant paths when colony.fitness
/// is refined (planners/fitness.hpp: refinedFitness); `onIteration` reports each colony
/// iteration (returning false cancels the run).
inline PlanResult plan(const SearchGraph& graph, const PlannerOptions& opts,
                       const Termination& stop, const IterationCallback& onIteration = {},
                       const FitnessFunction& fitness = {}) {
  opts.validate();
  switch (opts.algorithm) {
    case Algorithm::kIaco:
      return Iaco(graph, opts.iacoOptions(), opts.search.threads).run(stop, onIteration, fitness);
    case Algorithm::kAco:
      return Aco(graph, opts.acoOptions(), opts.search.threads).run(stop, onIteration, fitness);
    case Algorithm::kOptimal: break;
  }
  return planOptimal(graph, stop);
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
