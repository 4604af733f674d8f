// iaco3d — the taut path: the shortest chain over the input's points and their vertical
// alternatives, long shortcuts over its own vertices, and re-anchoring rounds that let corners
// slide along the edges. Every stage keeps the previous polyline's segments as known-valid links,
// so its result is never longer than its input (same summation as polylineLength).
//
// Core header: standard library and Eigen only.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "iaco3d/refine/checks.hpp"
#include "iaco3d/refine/geometry.hpp"
#include "iaco3d/refine/options.hpp"
#include "iaco3d/refine/relax.hpp"
#include "iaco3d/refine/visibility.hpp"

namespace iaco3d {
namespace detail {

/// Points for the shortcut DP, in station order; `original` marks the vertices of a valid
/// polyline: a link between originals of consecutive stations is one of its segments.
struct ShortcutPoints {
  std::vector<Vec3> pts;
  std::vector<int> station;
  std::vector<char> original;

  void add(const Vec3& p, int s, bool isOriginal) {
    pts.push_back(p);
    station.push_back(s);
    original.push_back(isOriginal ? 1 : 0);
  }
};

/// Spacing of the vertical alternatives [m]: liftStepM, or when it is 0 the smallest non-zero
/// height change between consecutive points (for a lattice path: dz); inf for a level path.
inline double liftStep(const std::vector<Vec3>& path, double liftStepM) {
  if (liftStepM > 0) return liftStepM;
  double h = std::numeric_limits<double>::infinity();
  for (std::size_t n = 0; n + 1 < path.size(); ++n) {
    const double dz = std::abs(path[n + 1].z() - path[n].z());
    if (dz > 1e-9) h = std::min(h, dz);
  }
  return h;
}

/// The path's points (originals) and, for each interior one, the free points h·m above and below
/// it (m = 1 .. levels), all at the station of that point.
template <class Map>
ShortcutPoints liftedPoints(const std::vector<Vec3>& path, double h, int levels,
                            const SegmentTest<Map>& test) {
  ShortcutPoints sp;
  for (std::size_t n = 0; n < path.size(); ++n) {
    sp.add(path[n], int(n), true);
    if (n == 0 || n + 1 == path.size() || !std::isfinite(h)) continue;
    for (int m = -levels; m <= levels; ++m) {
      const Vec3 q = path[n] + Vec3(0, 0, m * h);
      if (m != 0 && test.isFree(q)) sp.add(q, int(n), false);
    }
  }
  return sp;
}

/// A polyline's own vertices as shortcut points: station = index, all original.
inline ShortcutPoints verticesOf(const std::vector<Vec3>& p, bool original) {
  ShortcutPoints sp;
  for (std::size_t n = 0; n < p.size(); ++n) sp.add(p[n], int(n), original);
  return sp;
}

/// The shortest chain the DP finds over `sp` (links up to `window` stations), as positions;
/// empty when there is none.
template <class Map>
std::vector<Vec3> shortcutOnce(const ShortcutPoints& sp, SegmentTest<Map>& test, int window) {
  const auto visible = [&](int i, int j) {
    if (sp.original[i] && sp.original[j] && sp.station[j] == sp.station[i] + 1) return true;
    return test(sp.pts[i], sp.pts[j]);
  };
  std::vector<Vec3> out;
  for (int i : shortestVisibleChain(sp.pts, sp.station, visible, window)) out.push_back(sp.pts[i]);
  return out;
}

/// Long shortcuts: the DP over the chain's own vertices, again while it drops vertices. Each
/// pass lets a link span kShortcutStations vertices of the previous chain, so a free stretch of
/// any length shrinks to one segment in a few passes.
template <class Map>
std::vector<Vec3> coarsen(std::vector<Vec3> cur, SegmentTest<Map>& test) {
  while (cur.size() > 2) {
    const bool global = cur.size() <= std::size_t(kShortcutStations) + 1;  // every link allowed
    std::vector<Vec3> next = shortcutOnce(verticesOf(cur, true), test, kShortcutStations);
    if (next.size() >= cur.size()) break;
    cur = std::move(next);
    if (global) break;
  }
  return cur;
}

/// Re-anchoring rounds: subdivide every segment, shortcut with links over at most two segments
/// (so a corner slides along both of its edges, in time linear in the points), drop collinear
/// vertices; until a round gains less than refine_tolerance_m. `rounds` counts the rounds done.
template <class Map>
std::vector<Vec3> reanchor(std::vector<Vec3> cur, const RefineOptions& opts, SegmentTest<Map>& test,
                           int& rounds) {
  double L = polylineLength(cur);
  for (int round = 0; round < opts.refine_rounds; ++round) {
    const ShortcutPoints sp = verticesOf(subdivide(cur, opts.refine_subdivisions), false);
    std::vector<Vec3> next =
        dropCollinear(shortcutOnce(sp, test, 2 * opts.refine_subdivisions), test);
    const double Ln = polylineLength(next);
    ++rounds;
    if (!(next.size() >= 2 && Ln < L)) break;
    cur = std::move(next);
    if (L - Ln < opts.refine_tolerance_m) break;
    L = Ln;
  }
  return cur;
}

/// The taut path and the candidates for the turning arcs, tautest first, down to the input.
struct TautPath {
  std::vector<Vec3> path;
  std::vector<std::vector<Vec3>> candidates;
  int rounds = 0;
};

/// Pulls a valid path taut: the straight line when it is free; else the shortcut over the lifted
/// points, long shortcuts, re-anchoring, corner relaxation and long shortcuts again.
template <class Map>
TautPath tautPath(const std::vector<Vec3>& path, const RefineOptions& opts,
                  SegmentTest<Map>& test) {
  TautPath t;
  t.candidates = {path};
  t.path = path;
  if (opts.shortcut && test(path.front(), path.back())) {
    t.path = {path.front(), path.back()};  // the straight line: the lower bound of every path
  } else if (opts.shortcut) {
    const double h = liftStep(path, opts.lift_step_m);
    const ShortcutPoints sp = liftedPoints(path, h, opts.lift_levels, test);
    t.path = shortcutOnce(sp, test, kShortcutStations);
    if (path.size() > std::size_t(kShortcutStations) + 1) t.path = coarsen(std::move(t.path), test);
    t.candidates.push_back(t.path);
    t.path = reanchor(std::move(t.path), opts, test, t.rounds);
    t.candidates.push_back(t.path);
    t.path = relaxCorners(std::move(t.path), opts, test);
    t.path = coarsen(dropCollinear(t.path, test), test);
  }
  t.candidates.push_back(t.path);
  std::reverse(t.candidates.begin(), t.candidates.end());
  return t;
}

}  // namespace detail
}  // namespace iaco3d
