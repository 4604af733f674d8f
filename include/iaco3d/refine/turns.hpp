// iaco3d — the turning-limit stage: fits arcs on a candidate path (merging corners that are too
// close, pushing corners outwards until the arcs are free), and picks the tautest candidate whose
// arcs fit and that is not longer than the input, else the shortest whose arcs fit.
//
// Core header: standard library and Eigen only.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "iaco3d/refine/checks.hpp"
#include "iaco3d/refine/fillet.hpp"
#include "iaco3d/refine/geometry.hpp"
#include "iaco3d/refine/options.hpp"

namespace iaco3d {
namespace detail {

/// Why the points of the arc segment a→b are not free (the map's reason), for messages.
template <class Map>
std::string whyArcIsBlocked(const Vec3& a, const Vec3& b, const SegmentTest<Map>& test) {
  std::string w = test.map().whyNotFree(b);
  if (w.empty()) w = test.map().whyNotFree(a);
  return w.empty() ? std::string(" (between its points)") : " (" + w + ")";
}

/// The message when the arc segment `bad` of `arcs` stays blocked.
template <class Map>
std::string blockedTurnMessage(const std::vector<Vec3>& arcs, std::size_t bad, double R,
                               const SegmentTest<Map>& test, const std::string& more) {
  const Vec3 &a = arcs[bad], &b = arcs[bad + 1];
  return "no path meets min_turn_radius_m = " + str(R) + " m: the turn near " + str(a) + " " +
         (test.pitchOk(a, b) ? "leaves the free space" + whyArcIsBlocked(a, b, test)
                             : "would be steeper than max_pitch_deg = " + str(test.maxPitchDeg())) +
         more;
}

/// Arcs of radius R at the corners of cur, all of whose segments pass the test: corners too
/// close for their arcs are merged, corners whose arcs are blocked pushed outwards (at most 6
/// times each; no push after 64 attempts, no merge after 4·points + 64). cur becomes the arc path;
/// false with a reason in err.
template <class Map>
bool fitArcs(std::vector<Vec3>& cur, double R, double arcStepDeg, SegmentTest<Map>& test,
             std::string& err) {
  const double step = arcStepDeg * kPi / 180.0;
  std::vector<int> pushes(cur.size(), 0);
  FreeSegmentMemo memo;
  for (int attempt = 0;; ++attempt) {
    Fillet f = filletCorners(cur, R, step);
    if (!f.ok) {
      if (attempt < 4 * int(cur.size()) + 64 && mergeCloseCorners(cur, f.shortSegment, test)) {
        pushes.erase(pushes.begin() + f.shortSegment + 1);
        continue;
      }
      err = "no path meets min_turn_radius_m = " + str(R) + " m: " + f.why;
      return false;
    }
    const std::size_t bad = firstBlockedSegment(f.points, memo, test);
    if (bad == f.points.size()) {
      cur = std::move(f.points);
      return true;
    }
    const int n = int(cur.size());
    const int i =
        f.owner[bad + 1] > 0 && f.owner[bad + 1] + 1 < n ? f.owner[bad + 1] : f.owner[bad];
    if (i <= 0 || i + 1 >= n || pushes[i] >= 6 || attempt >= 64) {
      err = blockedTurnMessage(
          f.points, bad, R, test,
          i > 0 && i + 1 < n ? " (moving the corner outwards did not help)" : "");
      return false;
    }
    if (!pushCornerOutwards(cur, i, pushes[i]++, R, test)) {
      err = blockedTurnMessage(f.points, bad, R, test,
                               " (there is no room to move the corner outwards)");
      return false;
    }
  }
}

/// The tautest candidate whose arcs fit and whose arc path is not longer than maxLength [m];
/// when the arcs of none fit within that length, the shortest arc path that fits at all (issue
/// 23: the turning limit makes paths longer, and a path within the limits is never dropped for
/// being longer than the path it came from). The candidates get less taut (fewer shortcuts)
/// down to the input path itself. nullopt with the first reason in err when no arcs fit.
template <class Map>
std::optional<std::vector<Vec3>> fitTurns(std::vector<std::vector<Vec3>> candidates, double R,
                                          double arcStepDeg, double maxLength,
                                          SegmentTest<Map>& test, std::string& err) {
  std::optional<std::vector<Vec3>> shortest;
  for (std::vector<Vec3>& c : candidates) {
    std::string why;
    if (!fitArcs(c, R, arcStepDeg, test, why)) {
      if (err.empty()) err = why;
    } else if (polylineLength(c) <= maxLength) {
      return std::move(c);
    } else if (!shortest || polylineLength(c) < polylineLength(*shortest)) {
      shortest = std::move(c);
    }
  }
  return shortest;
}

}  // namespace detail
}  // namespace iaco3d
