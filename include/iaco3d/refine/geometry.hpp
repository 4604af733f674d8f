// iaco3d — measures of a polyline used by the refinement and its callers: length, pitch,
// horizontal turning radius.
//
// Core header: standard library and Eigen only.
#pragma once

#include <cmath>
#include <limits>
#include <vector>

#include "iaco3d/core/types.hpp"

namespace iaco3d {

constexpr double kPi = 3.14159265358979323846;

/// Length of a polyline [m]: the segment lengths summed from the start. Every length the
/// refinement compares ("never longer than the input") is this sum, in this order.
inline double polylineLength(const std::vector<Vec3>& p) {
  double L = 0;
  for (std::size_t n = 1; n < p.size(); ++n) L += (p[n] - p[n - 1]).norm();
  return L;
}

/// Pitch of the segment a→b [deg], positive when climbing; ±90 for a vertical segment.
inline double pitchDeg(const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  return std::atan2(d.z(), std::hypot(d.x(), d.y())) * 180.0 / kPi;
}

/// Horizontal turning radius at b of the points a, b, c [m]: the radius of the circle through
/// their (x, y) projections; infinity when they are collinear or two coincide.
inline double turnRadius(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Eigen::Vector2d p = a.head<2>(), q = b.head<2>(), r = c.head<2>();
  const double A = (q - p).norm(), B = (r - q).norm(), C = (r - p).norm();
  const Eigen::Vector2d u = q - p, w = r - p;
  const double cross2 = std::abs(u.x() * w.y() - u.y() * w.x());  // twice the triangle area
  if (A == 0 || B == 0 || cross2 <= 1e-12 * A * B) return std::numeric_limits<double>::infinity();
  return A * B * C / (2 * cross2);
}

namespace detail {
/// z of the 2D cross product u × w.
inline double cross2d(const Eigen::Vector2d& u, const Eigen::Vector2d& w) {
  return u.x() * w.y() - u.y() * w.x();
}
}  // namespace detail

}  // namespace iaco3d
