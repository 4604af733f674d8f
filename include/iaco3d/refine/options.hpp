// iaco3d — the options of the path refinement (with the vehicle limits it enforces) and its
// result.
//
// Core header: standard library and Eigen only.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "iaco3d/core/options.hpp"
#include "iaco3d/core/types.hpp"

namespace iaco3d {

/// Options of the path refinement and the vehicle limits it enforces.
struct RefineOptions {
  /// Pull the path taut: shortest chain over mutually visible path points (visibility DP).
  bool shortcut = true;
  /// Re-anchoring rounds after the first shortcut: each subdivides every segment and shortcuts
  /// again, so corners slide along the edges towards the taut path.
  int refine_rounds = 4;
  /// Points per segment in each re-anchoring round.
  int refine_subdivisions = 6;
  /// Vertical alternatives of every interior path point tried by the first shortcut: the points
  /// lift_step_m·m above and below it (m = 1 .. lift_levels, where free), so the taut path may
  /// pass over an obstacle the input went around. 0 = none.
  int lift_levels = 10;
  /// Spacing of those alternatives [m]; 0 = the smallest non-zero height change between
  /// consecutive input points (for a lattice path: the level spacing dz).
  double lift_step_m = 0;
  /// Sweeps that slide every corner towards the chord of its neighbours (0 = none).
  int relax_sweeps = 4;
  /// Stop the rounds when one shortens the path by less than this [m].
  double refine_tolerance_m = 0.01;
  /// Replace horizontal corners by arcs of radius min_turn_radius_m (no effect when it is 0).
  bool smoothing = true;
  /// Maximum climb/dive angle of every segment [deg]; 90 = no limit.
  double max_pitch_deg = 90;
  /// Minimum horizontal turning radius [m]; 0 = no limit (the path keeps its corners).
  double min_turn_radius_m = 0;
  /// Front ends (CLI, ROS) set window_vertical = windowVerticalForPitch(...) when the pitch
  /// limit is active, so that every lattice step respects it.
  bool window_from_pitch = true;
  /// Insert points so that no segment of the result is longer than this [m]; 0 = corners only.
  double densify_spacing_m = 0;
  /// Largest heading change between two consecutive points of an arc [deg].
  double arc_step_deg = 5;

  template <class V>
  void visit(V&& v) {
    v(shortcut,
      FieldInfo{"shortcut", "", 0, 1, "pull the refined path taut (visibility shortcuts)"});
    v(refine_rounds,
      FieldInfo{"refine_rounds", "", 0, 100, "re-anchoring rounds (subdivide + shortcut)"});
    v(refine_subdivisions,
      FieldInfo{"refine_subdivisions", "", 2, 64, "points per segment in a re-anchoring round"});
    v(lift_levels,
      FieldInfo{"lift_levels", "", 0, 1000, "vertical alternatives per path point, each way"});
    v(lift_step_m,
      FieldInfo{"lift_step_m", "m", 0, 1e6, "spacing of the vertical alternatives (0: auto)"});
    v(relax_sweeps,
      FieldInfo{"relax_sweeps", "", 0, 1000, "corner-sliding sweeps after re-anchoring"});
    v(refine_tolerance_m,
      FieldInfo{"refine_tolerance_m", "m", 0, 1e9, "stop re-anchoring when a round gains less"});
    v(smoothing,
      FieldInfo{"smoothing", "", 0, 1, "round horizontal corners with min_turn_radius_m arcs"});
    v(max_pitch_deg,
      FieldInfo{"max_pitch_deg", "deg", 0.1, 90, "maximum climb/dive angle (90: none)"});
    v(min_turn_radius_m,
      FieldInfo{"min_turn_radius_m", "m", 0, 1e7, "minimum horizontal turning radius (0: none)"});
    v(window_from_pitch, FieldInfo{"window_from_pitch", "", 0, 1,
                                   "derive window_vertical from max_pitch_deg when it is < 90"});
    v(densify_spacing_m, FieldInfo{"densify_spacing_m", "m", 0, 1e9,
                                   "longest segment of the refined path (0: corners only)"});
    v(arc_step_deg, FieldInfo{"arc_step_deg", "deg", 0.1, 45, "heading change between arc points"});
  }
  void validate() { detail::validateFields("refine", *this); }

  /// True when the pitch limit is active.
  bool limitsPitch() const { return max_pitch_deg < 90; }
  /// The horizontal turning radius the refinement enforces [m] (0: none).
  double turnRadiusLimit() const { return smoothing ? min_turn_radius_m : 0.0; }
  /// A vehicle limit is active: a path that breaks it is never delivered.
  bool limitsVehicle() const { return limitsPitch() || turnRadiusLimit() > 0; }
};

/// A refined path: the continuous-space counterpart of a lattice path.
struct RefinedPath {
  /// kSuccess; kTimedOut or kCancelled when the termination stopped it (the path is then the
  /// best valid one so far); kNoPath when no path meets the map and the limits (message says
  /// why, and there are no positions).
  Status status = Status::kNoPath;
  std::string message;
  std::vector<Vec3> positions;  ///< start first, goal last (exactly the input's end points) [m]
  double length_m = std::numeric_limits<double>::infinity();  ///< [m]
  double time_s = 0;                                          ///< refinement time [s]
  long long segment_checks = 0;                               ///< calls of map.isSegmentFree
  int rounds = 0;                                             ///< re-anchoring rounds done

  /// True when the result carries a path (finished, or the best so far when stopped early).
  explicit operator bool() const { return status != Status::kNoPath && !positions.empty(); }
};

}  // namespace iaco3d
