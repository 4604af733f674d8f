// iaco3d — the turning limit: horizontal corners replaced by arcs of the minimum turning radius,
// checked against the map. A taut path wraps its obstacles, so an arc that cuts a corner can
// enter them: then the corner is pushed outwards, and two corners too close for their arcs are
// merged into one. The tautest candidate path whose arcs fit wins.
//
// Core header: standard library and Eigen only.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <unordered_set>
#include <utility>
#include <vector>

#include "iaco3d/refine/checks.hpp"
#include "iaco3d/refine/geometry.hpp"
#include "iaco3d/refine/options.hpp"

namespace iaco3d {
namespace detail {

/// Horizontal heading change theta [rad] and tangent length t = R·tan(theta/2) [m] at every
/// corner, and the horizontal length of every segment [m].
struct CornerTurns {
  std::vector<double> hlen, t, theta;
};

/// The turns at the corners of p for radius R; false with a reason when the path reverses.
inline bool cornerTurns(const std::vector<Vec3>& p, double R, CornerTurns& c, std::string& why) {
  const int n = int(p.size());
  c.hlen.assign(n - 1, 0.0);
  c.t.assign(n, 0.0);
  c.theta.assign(n, 0.0);
  for (int s = 0; s + 1 < n; ++s) c.hlen[s] = (p[s + 1] - p[s]).head<2>().norm();
  for (int i = 1; i + 1 < n; ++i) {
    if (c.hlen[i - 1] <= 0 || c.hlen[i] <= 0) continue;  // vertical segment: no heading there
    const Eigen::Vector2d a = (p[i] - p[i - 1]).head<2>() / c.hlen[i - 1];
    const Eigen::Vector2d b = (p[i + 1] - p[i]).head<2>() / c.hlen[i];
    c.theta[i] = std::acos(std::clamp(a.dot(b), -1.0, 1.0));
    if (c.theta[i] < 1e-9) c.theta[i] = 0;
    if (c.theta[i] > kPi - 1e-6) {
      why = "the path reverses its heading at " + str(p[i]) + "; no arc can turn there";
      return false;
    }
    c.t[i] = R * std::tan(c.theta[i] / 2);
  }
  return true;
}

/// The first segment too short for the tangents of the arcs at its two ends, or -1.
inline int tooShortSegment(const CornerTurns& c) {
  for (std::size_t s = 0; s < c.hlen.size(); ++s)
    if (c.t[s] + c.t[s + 1] > c.hlen[s] * (1 + 1e-9)) return int(s);
  return -1;
}

/// Appends the arc of radius R at corner i (z linear in arc length between the tangent points
/// T1 and T2), one point per arcStepRad of heading, each owned by corner i.
inline void appendArc(const std::vector<Vec3>& p, int i, double R, double arcStepRad,
                      const CornerTurns& c, std::vector<Vec3>& out, std::vector<int>& owner) {
  const Vec3 T1 = p[i] + (p[i - 1] - p[i]) * (c.t[i] / c.hlen[i - 1]);
  const Vec3 T2 = p[i] + (p[i + 1] - p[i]) * (c.t[i] / c.hlen[i]);
  const Eigen::Vector2d a = (p[i] - p[i - 1]).head<2>() / c.hlen[i - 1];
  const Eigen::Vector2d b = (p[i + 1] - p[i]).head<2>() / c.hlen[i];
  const double turn = cross2d(a, b) > 0 ? 1.0 : -1.0;         // left (+) or right
  const Eigen::Vector2d normal(-a.y() * turn, a.x() * turn);  // towards the centre
  const Eigen::Vector2d centre = T1.head<2>() + R * normal;
  const Eigen::Vector2d r0 = T1.head<2>() - centre;
  const int steps = std::max(1, int(std::ceil(c.theta[i] / arcStepRad - 1e-9)));
  out.push_back(T1);
  for (int k = 1; k < steps; ++k) {
    const double phi = turn * c.theta[i] * k / steps;
    const Eigen::Vector2d rk(std::cos(phi) * r0.x() - std::sin(phi) * r0.y(),
                             std::sin(phi) * r0.x() + std::cos(phi) * r0.y());
    const Eigen::Vector2d q = centre + rk;
    out.emplace_back(q.x(), q.y(), T1.z() + (T2.z() - T1.z()) * double(k) / steps);
  }
  out.push_back(T2);
  owner.resize(out.size(), i);
}

/// A path with its corners replaced by arcs; owner[k] is the input vertex whose corner
/// points[k] belongs to. ok false with a reason (and the short segment, if that is why) when a
/// segment is too short for the arcs at its ends or the path reverses.
struct Fillet {
  bool ok = false;
  std::vector<Vec3> points;
  std::vector<int> owner;
  std::string why;
  int shortSegment = -1;
};

/// Horizontal corners of p replaced by arcs of radius R (R <= 0 or < 3 points: p unchanged).
inline Fillet filletCorners(const std::vector<Vec3>& p, double R, double arcStepRad) {
  Fillet f;
  const int n = int(p.size());
  f.points.assign(1, p.front());
  f.owner.assign(1, 0);
  CornerTurns c;
  if (n < 3 || R <= 0) {
    f.points = p;
    for (int i = 1; i < n; ++i) f.owner.push_back(i);
  } else if (!cornerTurns(p, R, c, f.why)) {
    return f;
  } else if ((f.shortSegment = tooShortSegment(c)) >= 0) {
    const int s = f.shortSegment;
    f.why = "the segment " + str(p[s]) + " -> " + str(p[s + 1]) + " (" + str(c.hlen[s]) +
            " m horizontally) is too short for turns of radius " + str(R) + " m at both ends (" +
            str(c.t[s] + c.t[s + 1]) + " m needed)";
    return f;
  } else {
    for (int i = 1; i + 1 < n; ++i) {
      if (c.theta[i] == 0) {
        f.points.push_back(p[i]);
        f.owner.push_back(i);
      } else {
        appendArc(p, i, R, arcStepRad, c, f.points, f.owner);
      }
    }
    f.points.push_back(p.back());
    f.owner.push_back(n - 1);
  }
  f.ok = true;
  return f;
}

/// Two corners sh and sh + 1 too close for their arcs, turning the same way (a path wrapping a
/// curved obstacle), become one corner where their outer edges meet, outside the obstacle.
/// True when the merged corner's edges pass the test (cur then has one vertex less).
template <class Map>
bool mergeCloseCorners(std::vector<Vec3>& cur, int sh, SegmentTest<Map>& test) {
  if (sh < 1 || sh + 2 >= int(cur.size())) return false;
  const Eigen::Vector2d p0 = cur[sh - 1].head<2>(), p1 = cur[sh].head<2>(),
                        p2 = cur[sh + 1].head<2>(), p3 = cur[sh + 2].head<2>();
  const Eigen::Vector2d d1 = p1 - p0, d2 = p3 - p2;
  const double turn1 = cross2d(d1, p2 - p1), turn2 = cross2d(p2 - p1, d2), den = cross2d(d1, d2);
  if (!(turn1 * turn2 > 0 && std::abs(den) > 1e-12 * d1.norm() * d2.norm())) return false;
  const double u = cross2d(p2 - p0, d2) / den;  // p0 + u·d1 meets the line p2 + w·d2
  if (u < 1) return false;
  const Eigen::Vector2d q = p0 + u * d1;
  const double f = (q - p1).norm() / std::max((q - p1).norm() + (p2 - q).norm(), 1e-300);
  const Vec3 merged(q.x(), q.y(), cur[sh].z() + f * (cur[sh + 1].z() - cur[sh].z()));
  if (!test(cur[sh - 1], merged) || !test(merged, cur[sh + 2])) return false;
  cur[sh] = merged;
  cur.erase(cur.begin() + sh + 1);
  return true;
}

/// Corner i pushed outwards (horizontally, along its bisector) by the arc's sagitta
/// R·(sec(θ/2) − 1), doubled on each retry, so that the arc passes where the corner was.
/// True when the moved corner's edges pass the test.
template <class Map>
bool pushCornerOutwards(std::vector<Vec3>& cur, int i, int retry, double R,
                        SegmentTest<Map>& test) {
  const Eigen::Vector2d in = (cur[i] - cur[i - 1]).head<2>().normalized(),
                        out = (cur[i + 1] - cur[i]).head<2>().normalized();
  const double theta = std::acos(std::clamp(in.dot(out), -1.0, 1.0));
  const Eigen::Vector2d away = (in - out).normalized();
  const double delta = R * (1 / std::cos(theta / 2) - 1) * std::pow(2.0, retry) + 1e-6;
  const Vec3 moved = cur[i] + Vec3(away.x(), away.y(), 0) * delta;
  if (!test(cur[i - 1], moved) || !test(moved, cur[i + 1])) return false;
  cur[i] = moved;
  return true;
}

/// Segments known to pass the test, keyed by their end points bit for bit: an arc that a push or
/// a merge elsewhere did not change is not checked again.
class FreeSegmentMemo {
 public:
  template <class Map>
  bool check(const Vec3& a, const Vec3& b, SegmentTest<Map>& test) {
    const Key k{a.x(), a.y(), a.z(), b.x(), b.y(), b.z()};
    if (free_.count(k)) return true;
    if (!test(a, b)) return false;
    free_.insert(k);
    return true;
  }

 private:
  using Key = std::array<double, 6>;
  struct Hash {
    std::size_t operator()(const Key& k) const {
      std::uint64_t h = 1469598103934665603ull;
      for (double v : k) {
        std::uint64_t bits;
        std::memcpy(&bits, &v, sizeof bits);
        h = (h ^ bits) * 1099511628211ull;
      }
      return std::size_t(h ^ (h >> 29));
    }
  };
  std::unordered_set<Key, Hash> free_;
};

/// The first arc-path segment that fails the test, or points.size() when all pass.
template <class Map>
std::size_t firstBlockedSegment(const std::vector<Vec3>& points, FreeSegmentMemo& memo,
                                SegmentTest<Map>& test) {
  for (std::size_t n = 0; n + 1 < points.size(); ++n)
    if (!memo.check(points[n], points[n + 1], test)) return n;
  return points.size();
}

}  // namespace detail
}  // namespace iaco3d
