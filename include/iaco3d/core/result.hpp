// iaco3d — what every planner returns.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "iaco3d/core/types.hpp"

namespace iaco3d {

/// The outcome of one planning run.
struct PlanResult {
  Status status = Status::kNoPath;
  std::string message;          ///< why, when there is no path
  std::vector<Index3> indices;  ///< the path as lattice indices, start first
  std::vector<Vec3> positions;  ///< the same path as world positions [m]
  double length_m = std::numeric_limits<double>::infinity();  ///< path length [m]
  std::vector<double> history;  ///< best length so far after each iteration [m]
  int iterations = 0;           ///< iterations completed
  long long ant_steps = 0;      ///< node choices made by all ants
  double time_s = 0;            ///< planning time (graph excluded) [s]
  double graph_time_s = 0;      ///< graph build time (edge checks, pruning, S) [s]
  std::uint64_t seed = 0;       ///< the seed the run used
  /// Issue 23 item 5: the colony stopped after `iterations` because its best equalled the known
  /// exact optimum (ColonyOptions::stop_at_optimum); the path is the one a full run returns.
  bool stopped_at_optimum = false;

  /// True when the result carries a path (finished, or the best so far when stopped early).
  /// A path planned along a route (planAlongRoute) has positions only: its leg lattices'
  /// nodes are no nodes of the map's lattice, so `indices` stays empty.
  explicit operator bool() const { return !positions.empty(); }
};

}  // namespace iaco3d
