// iaco3d — corner relaxation: each corner slides towards the chord of its neighbours as far as
// the map allows, or along the obstacle it rests on, so that the corners settle on the
// obstacles the path wraps around. A corner only moves when |a − x| + |x − b| gets smaller.
//
// Core header: standard library and Eigen only.
#pragma once

#include <algorithm>
#include <utility>
#include <vector>

#include "iaco3d/refine/checks.hpp"
#include "iaco3d/refine/options.hpp"

namespace iaco3d {
namespace detail {

/// Sum of the two edges at a corner x between a and b [m].
inline double cornerCost(const Vec3& a, const Vec3& x, const Vec3& b) {
  return (x - a).norm() + (b - x).norm();
}

/// Moves corner v (between a and b) towards its nearest point on the chord a–b, the whole way
/// or 1/2, 1/4, ... 1/64 of it, the first that the test accepts. |a − x| + |x − b| is convex
/// along that move and smaller at its end, so every accepted step shortens the path.
template <class Map>
bool slideTowardsChord(const Vec3& a, Vec3& v, const Vec3& b, SegmentTest<Map>& test) {
  const Vec3 d = b - a;
  const double t = std::clamp((v - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  const Vec3 target = a + t * d;
  const double before = cornerCost(a, v, b);
  for (double lambda = 1; lambda >= 1.0 / 64; lambda /= 2) {
    const Vec3 x = v + lambda * (target - v);
    if (!(cornerCost(a, x, b) < before)) return false;
    if (test(a, x) && test(x, b)) {
      v = x;
      return true;
    }
  }
  return false;
}

/// A corner blocked towards the chord slides along its obstacle instead: a pattern search over
/// the 26 neighbours of a cube whose size shrinks by 4 when no neighbour improves (5 sizes, at
/// most 256 moves). True when it moved.
template <class Map>
bool slideAlongObstacle(const Vec3& a, Vec3& v, const Vec3& b, SegmentTest<Map>& test) {
  double step = 0.02 * std::min((v - a).norm(), (b - v).norm());
  Vec3 x = v;
  double fx = cornerCost(a, v, b);
  const double before = fx;
  int moves = 0;
  for (int level = 0; level < 5 && moves < 256; ++level, step /= 4) {
    bool better = false;
    for (int dir = 0; dir < 27 && !better; ++dir) {
      if (dir == 13) continue;                                             // (0, 0, 0)
      const int dx = dir % 3 - 1, dy = dir / 3 % 3 - 1, dz = dir / 9 - 1;  // a cube's neighbours
      const Vec3 y = x + step * Vec3(dx, dy, dz);
      const double fy = cornerCost(a, y, b);
      if (fy < fx && test(a, y) && test(y, b)) {
        x = y;
        fx = fy;
        better = true;
        ++moves;
      }
    }
    if (better) --level, step *= 4;  // keep the step while it pays
  }
  if (!(fx < before)) return false;
  v = x;
  return true;
}

/// relax_sweeps sweeps over the corners (chord first, then along the obstacle) until a sweep
/// gains less than refine_tolerance_m. A corner whose neighbours did not move in the last
/// sweep would not move again, so it is skipped: a sweep costs time in the corners that move.
template <class Map>
std::vector<Vec3> relaxCorners(std::vector<Vec3> cur, const RefineOptions& opts,
                               SegmentTest<Map>& test) {
  std::vector<char> active(cur.size(), 1), movedNow(cur.size(), 0);
  for (int sweep = 0; sweep < opts.relax_sweeps; ++sweep) {
    double gain = 0;
    std::fill(movedNow.begin(), movedNow.end(), 0);
    for (std::size_t i = 1; i + 1 < cur.size(); ++i) {
      if (!active[i]) continue;
      const double before = cornerCost(cur[i - 1], cur[i], cur[i + 1]);
      if (slideTowardsChord(cur[i - 1], cur[i], cur[i + 1], test) ||
          slideAlongObstacle(cur[i - 1], cur[i], cur[i + 1], test)) {
        gain += before - cornerCost(cur[i - 1], cur[i], cur[i + 1]);
        movedNow[i] = 1;
      }
    }
    for (std::size_t i = 1; i + 1 < cur.size(); ++i)
      active[i] = movedNow[i - 1] || movedNow[i] || movedNow[i + 1] ? 1 : 0;
    if (gain < opts.refine_tolerance_m) break;
  }
  return cur;
}

}  // namespace detail
}  // namespace iaco3d
