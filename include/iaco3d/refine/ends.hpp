// iaco3d — the exact ends of a request (issue 23): the delivered path begins at the requested
// start and ends at the requested goal, not at their lattice nodes.
//
// A requested position in free water is joined to a lattice node by one straight segment that
// is free under the map's own check and within the pitch limit: its nearest node when that one
// can be joined, else the nearest feasible node within `tolerance` [m] (default one lattice cell
// diagonal) that can. The lattice plans node to node; the refinement then takes the requested
// points as its fixed first and last points (joinEnds), so the joins are pulled taut with the
// rest of the path: no backward stub, no vertical stub, no join beyond the pitch limit, and the
// turning arcs fit the join corners like any other.
//
// Where no node can be joined within the pitch limit (but one can by a free segment), or the
// requested point is not free itself (then it snaps within an explicit tolerance only, as
// before), the path ends at the node and EndJoin says why and how far it ends from the point.
//
// Core header: standard library and Eigen only.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "iaco3d/core/termination.hpp"
#include "iaco3d/core/types.hpp"
#include "iaco3d/maps/envelope.hpp"
#include "iaco3d/planners/plan.hpp"
#include "iaco3d/refine/validate.hpp"
#include "iaco3d/search/lattice.hpp"

namespace iaco3d {

/// How one end of a request is reached by the delivered path.
struct EndJoin {
  bool by_position = false;       ///< the end was requested as a position
  Vec3 requested = Vec3::Zero();  ///< that position [m] (the node's when given as an index)
  Vec3 node = Vec3::Zero();       ///< the position of the lattice node planned from / to [m]
  bool joined = true;             ///< the delivered path reaches `requested` exactly
  double gap_m = 0;               ///< distance from the path's end to `requested` [m]
  std::string why;                ///< why it is not joined ("" when joined)
};

namespace detail {

/// One lattice cell's diagonal [m]: the default search radius for a joinable node.
inline double cellDiagonal(const LatticeGeometry& g) { return g.spacing.norm(); }

/// The feasible nodes n with inner < |n − p| <= outer [m] (in the box p ± outer clipped to the
/// lattice), nearest first (ties in index order, so the choice is deterministic); false, with
/// `out` cleared, when there are more than `cap` of them.
inline bool feasibleNodesInShell(const Lattice& lattice, const Vec3& p, double inner, double outer,
                                 std::size_t cap, std::vector<Index3>& out) {
  out.clear();
  const LatticeGeometry& g = lattice.geometry();
  Index3 lo, hi;
  for (int a = 0; a < 3; ++a) {  // clamp in double first: p may be far outside
    const double f0 = (p[a] - outer - g.origin[a]) / g.spacing[a];
    const double f1 = (p[a] + outer - g.origin[a]) / g.spacing[a];
    if (f1 < 0 || f0 > g.shape[a] - 1) return true;  // the box misses the lattice
    lo[a] = int(std::clamp(std::floor(f0), 0.0, double(g.shape[a] - 1)));
    hi[a] = int(std::clamp(std::ceil(f1), 0.0, double(g.shape[a] - 1)));
  }
  std::vector<std::tuple<double, int, int, int>> found;
  for (int k = lo[2]; k <= hi[2]; ++k)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int i = lo[0]; i <= hi[0]; ++i) {
        const Index3 n(i, j, k);
        const double d = (lattice.position(n) - p).norm();
        if (d > inner && d <= outer && lattice.feasible(n)) found.emplace_back(d, k, j, i);
        if (found.size() > cap) return false;
      }
  std::sort(found.begin(), found.end());
  out.reserve(found.size());
  for (const auto& [d, k, j, i] : found) out.emplace_back(i, j, k);
  return true;
}

/// Calls visit(node) for the feasible nodes within `radius` [m] of p, nearest first, until it
/// returns true (then true). The nodes are gathered in shells, each at most twice as far out as
/// the one before and holding at most 2^16 nodes (thinner where they are dense), so a large
/// radius never holds the whole lattice in memory.
template <class Visit>
bool visitFeasibleNodesNear(const Lattice& lattice, const Vec3& p, double radius, Visit&& visit) {
  constexpr std::size_t kShellNodes = std::size_t(1) << 16;
  std::vector<Index3> shell;
  double inner = -1;
  double step = std::min(radius, cellDiagonal(lattice.geometry()));
  while (inner < radius) {
    const double outer = std::min(radius, std::max(inner, 0.0) + step);
    const bool thinnest = step <= 1e-9 * radius;  // then take the shell whatever its size
    if (!feasibleNodesInShell(lattice, p, inner, outer,
                              thinnest ? std::numeric_limits<std::size_t>::max() : kShellNodes,
                              shell)) {
      step /= 2;  // too many nodes in this shell: a thinner one
      continue;
    }
    for (const Index3& n : shell)
      if (visit(n)) return true;
    inner = outer;
    step = std::min(2 * step, std::max(outer, step));  // the next shell reaches 2·outer at most
  }
  return false;
}

/// Plans from / to node n for the requested end `join.requested`: records the node, whether
/// the path joins the requested point (else the gap and why).
inline Index3 useEndNode(const Lattice& lattice, EndJoin& join, const Index3& n, bool joined,
                         std::string why) {
  join.node = lattice.position(n);
  join.joined = joined;
  join.gap_m = joined ? 0.0 : (join.node - join.requested).norm();
  join.why = std::move(why);
  return n;
}

/// Free water at p but no node joinable: outside the lattice, snapToLattice's message; else the
/// radius searched.
template <class Map>
[[noreturn]] void refuseUnjoinableFreeEnd(const Lattice& lattice, const Map& map, const Vec3& p,
                                          double tolerance, double radius, const char* what) {
  const LatticeGeometry& g = lattice.geometry();
  const Vec3 lo = g.origin - g.spacing / 2, hi = g.position(g.shape - 1) + g.spacing / 2;
  if ((p.array() < lo.array()).any() || (p.array() > hi.array()).any())
    snapToLattice(lattice, map, p, what);
  throw InvalidInput(
      std::string(what) + " " + detail::str(p) +
      " is in free water, but no feasible lattice node within " + detail::str(radius) + " m (" +
      (tolerance > 0 ? "tolerance_m" : "one lattice cell diagonal; see tolerance_m") +
      ") can be joined to it by a free segment");
}

/// p in free water: the nearest feasible node within the radius (tolerance, else one cell
/// diagonal) joined to p by a free segment within the pitch limit; else the nearest joined by a
/// free segment beyond it (not joined, saying why); else refused.
template <class Map>
Index3 joinFreeEnd(const Lattice& lattice, const Map& map, const Vec3& p, double tolerance,
                   double maxPitchDeg, const char* what, EndJoin& join) {
  const double radius = tolerance > 0 ? tolerance : cellDiagonal(lattice.geometry());
  const PathValidator<Map> pitch(map, PathLimits{maxPitchDeg, 0});
  std::optional<Index3> freeOnly;  // the nearest node joined by a free segment beyond the pitch
  std::optional<Index3> joined;
  visitFeasibleNodesNear(lattice, p, radius, [&](const Index3& n) {
    const Vec3 q = lattice.position(n);
    if (q == p) return bool(joined = n);
    if (!map.isSegmentFree(p, q)) return false;
    if (pitch.pitchOk(p, q)) return bool(joined = n);
    if (!freeOnly) freeOnly = n;
    return false;
  });
  if (joined) return useEndNode(lattice, join, *joined, true, "");
  if (!freeOnly) refuseUnjoinableFreeEnd(lattice, map, p, tolerance, radius, what);
  const Vec3 q = lattice.position(*freeOnly);
  return useEndNode(lattice, join, *freeOnly, false,
                    "no lattice node within " + detail::str(radius) +
                        " m can be joined to it within "
                        "max_pitch_deg = " +
                        detail::str(maxPitchDeg) + " (the nearest free join, to " + detail::str(q) +
                        ", has a pitch of " + detail::str(pitchDeg(p, q)) + " deg)");
}

/// p not free: snapped as snapToLattice does; failing that, with a tolerance, the nearest
/// feasible node within it (never joined, saying why).
template <class Map>
Index3 snapBlockedEnd(const Lattice& lattice, const Map& map, const Vec3& p, double tolerance,
                      const char* what, EndJoin& join) {
  try {
    const Index3 n = snapToLattice(lattice, map, p, what);  // throws: p is not free
    return useEndNode(lattice, join, n, false, "it is not free: " + map.whyNotFree(p));
  } catch (const InvalidInput& first) {
    if (!(tolerance > 0) || !p.allFinite()) throw;
    std::optional<Index3> nearest;
    visitFeasibleNodesNear(lattice, p, tolerance,
                           [&](const Index3& n) { return bool(nearest = n); });
    if (!nearest)
      throw InvalidInput(std::string(first.what()) +
                         "; no feasible node lies within the tolerance " + detail::str(tolerance) +
                         " m");
    std::string why = map.whyNotFree(p);
    return useEndNode(lattice, join, *nearest, false,
                      why.empty() ? "its nearest node is infeasible" : "it is not free: " + why);
  }
}

}  // namespace detail

/// The lattice node for a requested position p and how the path reaches p (see the top of this
/// file). `tolerance` [m]: for p in free water the search radius for a joinable node (0: one
/// cell diagonal); for p not free, how far it may snap (0: not at all, as snapToLattice).
/// @throw InvalidInput naming `what`, the value and the reason (p not finite, outside the
/// vehicle's envelope (maps/envelope.hpp) or outside the lattice, p not free and no feasible node
/// within the tolerance, p free but no node within the radius searched can be joined to it by a
/// free segment).
template <class Map>
Index3 resolvePositionEnd(const Lattice& lattice, const Map& map, const Vec3& p, double tolerance,
                          double maxPitchDeg, const char* what, EndJoin& join) {
  join = EndJoin{};
  join.by_position = true;
  join.requested = p;
  if (const std::string out = p.allFinite() ? whyOutsideEnvelope(map, p) : ""; !out.empty())
    throw InvalidInput(std::string(what) + " " + detail::str(p) +
                       " is outside the vehicle's envelope: " + out);
  if (p.allFinite() && map.isFree(p))
    return detail::joinFreeEnd(lattice, map, p, tolerance, maxPitchDeg, what, join);
  return detail::snapBlockedEnd(lattice, map, p, tolerance, what, join);
}

/// The path the refinement takes: the lattice path with the requested points as its first and
/// last points where they are joined (and differ from the nodes).
inline std::vector<Vec3> joinEnds(const std::vector<Vec3>& lattice, const EndJoin& start,
                                  const EndJoin& goal) {
  std::vector<Vec3> p;
  p.reserve(lattice.size() + 2);
  if (start.joined && !lattice.empty() && start.requested != lattice.front() && start.by_position)
    p.push_back(start.requested);
  p.insert(p.end(), lattice.begin(), lattice.end());
  if (goal.joined && !lattice.empty() && goal.requested != lattice.back() && goal.by_position)
    p.push_back(goal.requested);
  return p;
}

/// What the status message says about ends the path does not reach ("" when both are joined).
inline std::string endsNote(const EndJoin& start, const EndJoin& goal) {
  std::string m;
  const auto one = [&m](const EndJoin& e, const char* verb, const char* what) {
    if (e.joined) return;
    if (!m.empty()) m += "; ";
    m += std::string("the path ") + verb + " at the lattice node " + detail::str(e.node) + ", " +
         detail::str(e.gap_m) + " m from the requested " + what + " " + detail::str(e.requested) +
         ": " + e.why;
  };
  one(start, "begins", "start");
  one(goal, "ends", "goal");
  return m;
}

}  // namespace iaco3d
