// iaco3d — the refined fitness of an ant path (ColonyOptions::fitness = refined, issue 12 item 6):
// the length of the path the vehicle flies, refinePath(map, path, RefineOptions), instead of the
// lattice length. planRequest builds it from the request's map and refine options.
//
// Core header: standard library and Eigen only.
#pragma once

#include <vector>

#include "iaco3d/core/termination.hpp"
#include "iaco3d/planners/colony.hpp"
#include "iaco3d/refine/refine.hpp"
#include "iaco3d/search/graph.hpp"

namespace iaco3d {

/// A FitnessFunction that refines an ant path on `map` with `refine` and returns the refined
/// length (inf when the map or the vehicle limits rule the path out). `stop` bounds every
/// refinement; a stopped one reports `stopped`. The same path always gives the same value
/// (refinePath is deterministic), so the colony may cache it. `map` and `graph` must outlive
/// the function.
template <class Map>
FitnessFunction refinedFitness(const Map& map, const SearchGraph& graph,
                               const RefineOptions& refine, const Termination& stop = {}) {
  return [&map, &graph, refine, stop](const std::vector<int>& ids) {
    std::vector<Vec3> positions;
    positions.reserve(ids.size());
    for (int id : ids) positions.push_back(graph.position(id));
    const RefinedPath r = refinePath(map, positions, refine, stop);
    FitnessValue v;
    v.stopped = r.status == Status::kTimedOut || r.status == Status::kCancelled;
    if (r) v.length_m = r.length_m;
    return v;
  };
}

/// The scorer the colony options ask for: refinedFitness for Fitness::kRefined, none (the
/// lattice length) for Fitness::kLattice.
template <class Map>
FitnessFunction colonyFitness(const Map& map, const SearchGraph& graph, const ColonyOptions& colony,
                              const RefineOptions& refine, const Termination& stop = {}) {
  if (colony.fitness != Fitness::kRefined) return {};
  return refinedFitness(map, graph, refine, stop);
}

}  // namespace iaco3d
