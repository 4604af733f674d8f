// iaco3d — the pitch limit on the lattice: the vertical move window whose steps respect it, and
// why a start/goal pair is out of reach under it. Front ends call applyPitchWindow() before they
// build the search graph, so that the lattice path already meets the limit the refinement keeps.
//
// Core header: standard library and Eigen only.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

#include "iaco3d/core/options.hpp"
#include "iaco3d/refine/geometry.hpp"
#include "iaco3d/refine/options.hpp"
#include "iaco3d/search/graph.hpp"
#include "iaco3d/search/lattice.hpp"

namespace iaco3d {

/// The largest vertical move window whose lattice steps respect max_pitch_deg: a step of dv
/// levels across one plane climbs dv·dz over at least the main-axis spacing, so
/// window_vertical = floor(tan(pitch)·d_main/dz), capped at kMaxWindow. The main axis is the one
/// the search graph picks for this start/goal pair (mainAxis).
/// @throw InvalidInput when max_pitch_deg is not in (0, 90].
inline int windowVerticalForPitch(const LatticeGeometry& g, const Index3& start, const Index3& goal,
                                  double maxPitchDeg) {
  if (!(maxPitchDeg > 0 && maxPitchDeg <= 90))
    throw InvalidInput("max_pitch_deg = " + detail::str(maxPitchDeg) +
                       " is out of range: allowed 0 .. 90 deg (exclusive of 0)");
  if (maxPitchDeg >= 90) return kMaxWindow;
  const int main = mainAxis(start, goal);
  const double w = std::tan(maxPitchDeg * kPi / 180.0) * g.spacing[main] / g.spacing[2];
  return int(std::min(double(kMaxWindow), std::floor(w + 1e-9)));
}

/// What front ends (CLI, ROS) do before building the search graph: with the pitch limit active
/// and window_from_pitch on, the vertical move window becomes the smaller of the caller's
/// search.window_vertical and windowVerticalForPitch(...); a window the caller narrowed stays.
inline void applyPitchWindow(SearchOptions& search, const LatticeGeometry& g, const Index3& start,
                             const Index3& goal, const RefineOptions& ro) {
  if (ro.limitsPitch() && ro.window_from_pitch)
    search.window_vertical =
        std::min(search.window_vertical, windowVerticalForPitch(g, start, goal, ro.max_pitch_deg));
}

/// Why a plane-to-plane lattice path from start to goal cannot exist under the pitch limit with
/// the given vertical window, or "" when the climb is within reach. The planner advances one
/// plane per step, so it can change level by at most window_vertical levels per plane.
inline std::string pitchConflict(const LatticeGeometry& g, const Index3& start, const Index3& goal,
                                 int windowVertical, double maxPitchDeg) {
  const Index3 d = goal - start;
  const int main = mainAxis(start, goal);
  const int steps = std::abs(d[main]);
  if (std::abs(d[2]) <= windowVertical * steps) return "";
  const double dz = d[2] * g.spacing[2], run = steps * g.spacing[main];
  const double need = std::atan2(std::abs(dz), run) * 180.0 / kPi;
  return "the goal is " + detail::str(std::abs(dz)) + " m " + (dz > 0 ? "above" : "below") +
         " the start over " + detail::str(run) + " m along the main axis: that needs a pitch of " +
         detail::str(need) + " deg, but max_pitch_deg = " + detail::str(maxPitchDeg) +
         " allows window_vertical = " + detail::str(windowVertical) + " level(s) of " +
         detail::str(g.spacing[2]) + " m per plane (at most " +
         detail::str(windowVertical * steps) + " of the " + detail::str(std::abs(d[2])) +
         " levels needed)";
}

}  // namespace iaco3d
