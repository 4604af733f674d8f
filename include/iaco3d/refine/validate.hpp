// iaco3d — the one path validator: what every delivered path must satisfy, segment by segment
// (points and segments free under the map's own checks, the pitch limit, the horizontal turning
// radius). The refinement checks its input with it, the tests, the fuzzers and the benches check
// every path with it, and a front end that joins a segment to a path (the ROS node's end joins,
// src/ros/planner_nodelet.cpp whySegmentRefused) asks it about that one segment.
//
// Extending it (the vehicle envelope of issue 23: max depth, max altitude): add the limit to
// PathLimits (and to PathLimits::of), a Violation kind, and one check in
// PathValidator::whySegment; every caller then checks it.
//
// Core header: standard library and Eigen only.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "iaco3d/core/types.hpp"
#include "iaco3d/refine/geometry.hpp"
#include "iaco3d/refine/options.hpp"

namespace iaco3d {

/// The limits a path is validated against (the map's checks always apply).
struct PathLimits {
  double max_pitch_deg = 90;     ///< |pitch| of every segment [deg]; 90: none
  double min_turn_radius_m = 0;  ///< horizontal turning radius at every corner [m]; 0: none

  /// The vehicle limits a refinement with these options delivers.
  static PathLimits of(const RefineOptions& ro) { return {ro.max_pitch_deg, ro.turnRadiusLimit()}; }
};

/// What is wrong with a path, the first thing found (segment by segment, from the start).
struct PathViolation {
  enum class Kind : std::uint8_t {
    kNone,            ///< the path is valid
    kTooFewPoints,    ///< fewer than two points
    kNotFinite,       ///< a point is not finite
    kPointNotFree,    ///< a point the map's isFree rejects
    kSegmentNotFree,  ///< a segment the map's isSegmentFree rejects
    kPitch,           ///< a segment beyond max_pitch_deg
    kTurnRadius,      ///< a corner tighter than min_turn_radius_m
  };
  Kind kind = Kind::kNone;
  std::size_t segment = 0;  ///< the segment path[segment] -> path[segment + 1] (or the point)
  std::string reason;       ///< e.g. "has a pitch of 35 deg, beyond max_pitch_deg = 30"

  explicit operator bool() const { return kind != Kind::kNone; }  ///< true: invalid
};

template <class Map>
class PathValidator {
 public:
  /// Relative tolerance of the turning-radius check (arcs are sampled; coordinates may be UTM).
  static constexpr double kRadiusTolerance = 1e-6;

  PathValidator(const Map& map, const PathLimits& limits)
      : map_(&map), limits_(limits), tanPitch_(std::tan(limits.max_pitch_deg * kPi / 180.0)) {}

  /// |climb| <= tan(max_pitch)·horizontal run, with a relative tolerance of 1e-9.
  bool pitchOk(const Vec3& a, const Vec3& b) const {
    if (!(limits_.max_pitch_deg < 90)) return true;
    const Vec3 d = b - a;
    return std::abs(d.z()) <= tanPitch_ * std::hypot(d.x(), d.y()) + 1e-9 * d.norm();
  }

  /// Why the segment a -> b (after `before`, the previous corner; nullptr at the start) is
  /// invalid, phrased to follow "the segment a -> b ", or "". Checks: b free, the segment free,
  /// the pitch, the turning radius at a.
  PathViolation whySegment(const Vec3* before, const Vec3& a, const Vec3& b) const {
    using K = PathViolation::Kind;
    if (!b.allFinite()) return {K::kNotFinite, 0, "ends at a point that is not finite"};
    if (!map_->isFree(b))
      return {K::kPointNotFree, 0, "ends where the map is not free: " + map_->whyNotFree(b)};
    ++checks_;
    if (!map_->isSegmentFree(a, b))
      return {K::kSegmentNotFree, 0, "is not free under the map's check"};
    if (!pitchOk(a, b))
      return {K::kPitch, 0,
              "has a pitch of " + detail::str(pitchDeg(a, b)) +
                  " deg, beyond max_pitch_deg = " + detail::str(limits_.max_pitch_deg)};
    return before ? whyTurn(*before, a, b) : PathViolation{};
  }

  /// Why the corner at a (from `before`, towards b) is tighter than min_turn_radius_m, or "".
  PathViolation whyTurn(const Vec3& before, const Vec3& a, const Vec3& b) const {
    const double R = limits_.min_turn_radius_m;
    if (!(R > 0)) return {};
    const Eigen::Vector2d u = (a - before).head<2>(), w = (b - a).head<2>();
    const double r = u.dot(w) < 0 ? 0.0 : turnRadius(before, a, b);
    if (r >= R * (1 - kRadiusTolerance)) return {};
    return {PathViolation::Kind::kTurnRadius, 0,
            "turns at its start with a radius of " + detail::str(r) +
                " m, below min_turn_radius_m = " + detail::str(R)};
  }

  /// The first violation of the path, or none: its points and segments from the start, then
  /// its corners. Points that lie on the segment between their neighbours (densified points)
  /// are no corners: the turning radius is measured at the corners alone.
  PathViolation whyPath(const std::vector<Vec3>& path) const {
    using K = PathViolation::Kind;
    if (path.size() < 2)
      return {K::kTooFewPoints, 0,
              "has " + detail::str(path.size()) + " point(s); at least 2 are needed"};
    if (!path.front().allFinite())
      return {K::kNotFinite, 0, "starts at a point that is not finite"};
    if (!map_->isFree(path.front()))
      return {K::kPointNotFree, 0,
              "starts where the map is not free: " + map_->whyNotFree(path.front())};
    for (std::size_t n = 0; n + 1 < path.size(); ++n)
      if (PathViolation v = whySegment(nullptr, path[n], path[n + 1])) {
        v.segment = n;
        return v;
      }
    if (!(limits_.min_turn_radius_m > 0)) return {};
    std::vector<std::size_t> corners{0};
    for (std::size_t n = 1; n + 1 < path.size(); ++n)
      if (!onSegment(path[corners.back()], path[n], path[n + 1])) corners.push_back(n);
    corners.push_back(path.size() - 1);
    for (std::size_t c = 1; c + 1 < corners.size(); ++c)
      if (PathViolation v = whyTurn(path[corners[c - 1]], path[corners[c]], path[corners[c + 1]])) {
        v.segment = corners[c];
        return v;
      }
    return {};
  }

  /// Segment checks made (map.isSegmentFree calls).
  long long checks() const { return checks_; }
  const PathLimits& limits() const { return limits_; }

 private:
  /// True when b lies on the segment a -> c (to rounding): a point densification added.
  static bool onSegment(const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 ac = c - a, ab = b - a;
    const double L = ac.norm();
    if (!(L > 0)) return false;
    const double t = ab.dot(ac) / (L * L);
    if (t < 0 || t > 1) return false;
    return (ab - t * ac).norm() <= 1e-9 * L + 1e-6;
  }
  const Map* map_;
  PathLimits limits_;
  double tanPitch_;
  mutable long long checks_ = 0;
};

/// Why the path breaks the map or the limits ("" when valid): "segment n, a -> b, <reason>".
template <class Map>
std::string whyPathIsInvalid(const Map& map, const std::vector<Vec3>& path,
                             const PathLimits& limits = {}) {
  const PathViolation v = PathValidator<Map>(map, limits).whyPath(path);
  if (!v) return "";
  if (path.size() < 2 || v.kind == PathViolation::Kind::kTooFewPoints)
    return "the path " + v.reason;
  return "segment " + detail::str(v.segment) + ", " + detail::str(path[v.segment]) + " -> " +
         detail::str(path[v.segment + 1]) + ", " + v.reason;
}

}  // namespace iaco3d
