// iaco3d — turning a lattice path into the shortest safe path in continuous space, within the
// vehicle limits (maximum pitch, minimum turning radius).
//
// A lattice path zig-zags node to node, plane by plane. refinePath() pulls it taut against the
// map's own continuous check (map.isSegmentFree, exact for BathymetryMap), then optionally
// replaces its horizontal corners by arcs of the minimum turning radius, and densifies it.
//
// Usage (any map type of the IsMap concept):
//
//   iaco3d::PlanResult lattice = iaco3d::plan(graph, plannerOptions);
//   iaco3d::RefineOptions ro;          // defaults: taut path, no vehicle limits, corners only
//   ro.max_pitch_deg = 30;             // climb/dive limit [deg]
//   ro.min_turn_radius_m = 50;         // horizontal turning radius [m]
//   ro.densify_spacing_m = 25;         // one point every 25 m
//   iaco3d::RefinedPath r = iaco3d::refinePath(map, lattice.positions, ro);
//   if (r) use(r.positions);           // else r.message says which limit or segment failed
//
// Before planning, applyPitchWindow(search, geometry, start, goal, ro) narrows the lattice move
// window to the one that keeps every lattice step within the pitch limit
// (windowVerticalForPitch), and pitchConflict() explains why a start/goal pair is out of reach.
//
// The stages, each in its own header under refine/:
//   checks.hpp      input checks, the segment test every stage uses (pitch + map + termination)
//   taut.hpp        shortcut over lifted points, long shortcuts, re-anchoring  (visibility.hpp)
//   relax.hpp       corners slid towards their chords or along their obstacles
//   turns.hpp       arcs of the turning radius, corner merges and outward pushes  (fillet.hpp)
//   densify.hpp     points every densify_spacing_m, bounded in number
//   pitch.hpp       the pitch limit on the lattice (window, conflicts)
//
// Core header: standard library and Eigen only.
#pragma once

#include <chrono>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "iaco3d/core/termination.hpp"
#include "iaco3d/core/types.hpp"
#include "iaco3d/refine/checks.hpp"
#include "iaco3d/refine/densify.hpp"
#include "iaco3d/refine/geometry.hpp"
#include "iaco3d/refine/options.hpp"
#include "iaco3d/refine/pitch.hpp"
#include "iaco3d/refine/taut.hpp"
#include "iaco3d/refine/turns.hpp"
#include "iaco3d/search/lattice.hpp"

namespace iaco3d {
namespace detail {

/// Sets status, message, length and time of a refinement result; a result without a path
/// (kNoPath) carries no positions.
inline RefinedPath& finishRefined(RefinedPath& r, Status s, std::string msg,
                                  std::chrono::steady_clock::time_point t0) {
  r.status = s;
  r.message = std::move(msg);
  if (s == Status::kNoPath) r.positions.clear();
  r.length_m =
      r.positions.empty() ? std::numeric_limits<double>::infinity() : polylineLength(r.positions);
  r.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

/// What a stopped refinement says about the stages it cut short.
inline std::string stoppedMessage(Status s, bool turnsSkipped, double R, int notDensified) {
  std::string m = std::string("the refinement was ") +
                  (s == Status::kTimedOut ? "timed out" : "cancelled") +
                  ": the path is the best valid one found so far";
  if (turnsSkipped)
    m += "; its corners do not meet min_turn_radius_m = " + str(R) + " m (no arcs were fitted)";
  if (notDensified > 0) m += "; " + str(notDensified) + " segment(s) were not densified";
  return m;
}

}  // namespace detail

/// Refines a path (e.g. PlanResult::positions) against the map: taut shortcuts that pass the
/// map's continuous segment check and the pitch limit, horizontal arcs of the minimum turning
/// radius, densification.
///
/// Guarantees: the result starts and ends exactly at path.front() and path.back(); every
/// segment is map.isSegmentFree and within the pitch limit; without turning arcs the path is
/// never longer than the input (polylineLength, compared exactly; the input itself is the
/// fallback); with them, the tautest arc path not longer than the input, else the shortest arc
/// path that fits (the turning limit may make a taut input longer); densified points lie on those
/// segments, so they change the measured length only by rounding; the same input gives the same
/// path, bit for bit.
///
/// `stop` is polled during the stages; when it fires the result is the best valid path so far
/// (at worst the input) with status kTimedOut or kCancelled, and a message saying so.
/// @throw InvalidInput for bad options, a path with fewer than two points or a non-finite one,
/// or a densify_spacing_m that would add more than kMaxDensifyPoints points. A path that the
/// limits or the map rule out is a status (kNoPath) with a message, never an exception.
template <class Map>
RefinedPath refinePath(const Map& map, const std::vector<Vec3>& path, RefineOptions opts = {},
                       const Termination& stop = {}) {
  static_assert(IsMap<Map>::value,
                "iaco3d::refinePath: the map type needs isFree(Vec3), isSegmentFree(Vec3, Vec3) "
                "and whyNotFree(Vec3) const members");
  const auto t0 = std::chrono::steady_clock::now();
  opts.validate();
  detail::checkInputShape(path, opts);
  detail::SegmentTest<Map> test(map, opts.max_pitch_deg, stop);
  RefinedPath r;
  const auto done = [&](Status s, std::string msg) {
    r.segment_checks = test.checks();
    return detail::finishRefined(r, s, std::move(msg), t0);
  };
  if (std::string why = detail::whyInputIsInvalid(path, test); !why.empty())
    return done(Status::kNoPath, why);

  const double inputLength = polylineLength(path);
  detail::TautPath taut = detail::tautPath(path, opts, test);
  r.rounds = taut.rounds;
  std::vector<Vec3> corners = std::move(taut.path);
  if (!(polylineLength(corners) <= inputLength)) corners = path;  // never longer (rounding)
  const double R = opts.turnRadiusLimit();
  bool turnsSkipped = false;
  if (R > 0) {
    std::string err;
    std::optional<std::vector<Vec3>> arcs =
        detail::fitTurns(std::move(taut.candidates), R, opts.arc_step_deg, inputLength, test, err);
    turnsSkipped = !arcs && test.hasStopped();
    if (!arcs && !turnsSkipped) return done(Status::kNoPath, err);
    if (arcs) corners = std::move(*arcs);
  }

  int whole = 0;
  r.positions = detail::densifyChecked(corners, opts.densify_spacing_m, test, whole);
  r.positions.front() = path.front();
  r.positions.back() = path.back();
  if (test.hasStopped())
    return done(test.stopStatus(),
                detail::stoppedMessage(test.stopStatus(), turnsSkipped, R, whole));
  if (whole > 0)
    return done(Status::kSuccess,
                detail::str(whole) + " segment(s) graze an obstacle and were not densified");
  return done(Status::kSuccess, "");
}

}  // namespace iaco3d
