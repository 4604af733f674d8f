// iaco3d — the global route: a resolution-complete search over the lattice the map provides, in
// any topology (harbour basins, breakwaters, fjords, coasts).
//
// 26-connected A* over the lattice nodes: a node is usable when the Lattice marks it feasible,
// an edge when the map's own isSegmentFree accepts its segment (with SearchOptions::edge_check;
// without it, nodes only, as the plane graph does). Edge cost = Euclidean length [m]; the
// heuristic is the Euclidean distance to the goal, admissible and consistent, so the first time
// the goal is expanded its cost is the exact shortest path on this graph (the route optimum).
// The search is generic in its pricing (findRouteWith): a label per node, an edge relaxation and
// a heuristic; planners/cost_route.hpp prices the 26 moves by a current's travel time or energy
// (issue 21).
// When the goal cannot be reached, the search has exhausted the start's free component, and the
// result says so: its size, the node of it nearest to the goal, and what the map says about the
// first blocked point beyond that node towards the goal (land, seabed, clearance, min depth,
// unknown space...).
#pragma once

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "iaco3d/core/memory.hpp"
#include "iaco3d/core/termination.hpp"
#include "iaco3d/core/types.hpp"
#include "iaco3d/search/lattice.hpp"

namespace iaco3d {

/// The shortest 26-connected lattice path between two nodes, or why none exists.
struct GlobalRoute {
  Status status = Status::kNoPath;
  std::string message;          ///< why, when there is no route
  std::vector<Index3> indices;  ///< the route as lattice indices, start first
  std::vector<Vec3> positions;  ///< the same route as world positions [m]
  double length_m = std::numeric_limits<double>::infinity();  ///< exact shortest length [m]
  /// The route's value on its pricing (m for the length search; s or J on a current's objective,
  /// planners/cost_route.hpp): exact on the 26-connected graph.
  double cost = std::numeric_limits<double>::infinity();
  long long expanded = 0;                 ///< nodes expanded by the search
  long long component = 0;                ///< no route: nodes of the start's free component
  Index3 nearest = Index3::Constant(-1);  ///< no route: reachable node nearest to the goal
  double nearest_gap_m = std::numeric_limits<double>::infinity();  ///< its distance to the goal
  std::string blocked_by;  ///< no route: the map's reason beyond `nearest` towards the goal
  double time_s = 0;       ///< search time [s]

  explicit operator bool() const { return !indices.empty(); }
};

/// Largest lattice the route search accepts: its per-node state takes 17 bytes (cost, parent,
/// flag), so this caps it at ~850 MB.
constexpr long long kMaxRouteNodes = 50000000LL;

namespace detail {

/// The 26 neighbour offsets of a lattice node and their lengths [m].
struct Neighbourhood {
  std::array<Index3, 26> offset;
  std::array<double, 26> length;
  std::array<long long, 26> delta;  ///< linear id difference

  Neighbourhood(const LatticeGeometry& g) {
    int n = 0;
    for (int dk = -1; dk <= 1; ++dk)
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          if (di == 0 && dj == 0 && dk == 0) continue;
          offset[n] = Index3(di, dj, dk);
          length[n] = (offset[n].cast<double>() * g.spacing.array()).matrix().norm();
          delta[n] = di + (long long)g.shape[0] * (dj + (long long)g.shape[1] * dk);
          ++n;
        }
  }
};

inline long long linearId(const LatticeGeometry& g, const Index3& n) {
  return n[0] + (long long)g.shape[0] * (n[1] + (long long)g.shape[1] * n[2]);
}
inline Index3 fromLinearId(const LatticeGeometry& g, long long id) {
  const long long nx = g.shape[0], ny = g.shape[1];
  return Index3(int(id % nx), int((id / nx) % ny), int(id / (nx * ny)));
}

/// What blocks the way from `from` towards `to`: the map's reason at the first point of the
/// straight line (sampled every tenth of the smallest spacing) that is not free; "" if none.
template <class Map>
std::string firstBlockBetween(const Map& map, const Vec3& from, const Vec3& to, double step) {
  const double d = (to - from).norm();
  const int n = std::max(1, int(std::ceil(d / step)));
  for (int s = 1; s <= n; ++s) {
    const Vec3 p = from + (to - from) * (double(s) / n);
    if (!map.isFree(p)) return "at " + str(p) + ": " + map.whyNotFree(p);
  }
  return "";
}

template <class Map>
void diagnoseNoRoute(GlobalRoute& r, const Lattice& lattice, const Map& map,
                     const LargeVector<std::uint8_t>& state, const Index3& goal) {
  const LatticeGeometry& g = lattice.geometry();
  const Vec3 pg = lattice.position(goal);
  long long best = -1;
  for (long long id = 0; id < (long long)state.size(); ++id) {
    if (state[std::size_t(id)] != 2) continue;
    ++r.component;
    const double d = (lattice.position(fromLinearId(g, id)) - pg).norm();
    if (d < r.nearest_gap_m) r.nearest_gap_m = d, best = id;
  }
  r.nearest = fromLinearId(g, best);
  const Vec3 pn = lattice.position(r.nearest);
  r.blocked_by = firstBlockBetween(map, pn, pg, 0.1 * g.spacing.minCoeff());
  if (r.blocked_by.empty()) r.blocked_by = "the segments between the lattice nodes";
  r.message =
      "no collision-free path exists on the lattice: start and goal lie in different "
      "free components (the start's holds " +
      str(r.component) + " nodes); the nearest reachable node to the goal is " + str(r.nearest) +
      " at " + str(pn) + ", " + str(r.nearest_gap_m) + " m from it; beyond it, blocked " +
      r.blocked_by;
}

}  // namespace detail

namespace detail {

/// Refuses an endpoint outside the lattice or infeasible (naming why) and a lattice larger than
/// kMaxRouteNodes.
template <class Map>
void checkRouteRequest(const Lattice& lattice, const Map& map, const Index3& start,
                       const Index3& goal) {
  const LatticeGeometry& g = lattice.geometry();
  for (const auto& [n, what] : {std::pair{start, "start"}, std::pair{goal, "goal"}}) {
    if (!lattice.contains(n))
      throw InvalidInput(std::string(what) + " index " + detail::str(n) +
                         " is outside the lattice: allowed 0 .. " +
                         detail::str(Index3(g.shape - 1)));
    if (!lattice.feasible(n)) {
      std::string why = map.whyNotFree(lattice.position(n));
      throw InvalidInput(std::string(what) + " index " + detail::str(n) + " at " +
                         detail::str(lattice.position(n)) + " is infeasible" +
                         (why.empty() ? std::string() : ": " + why));
    }
  }
  if (g.size() > kMaxRouteNodes)
    throw InvalidInput("the route search over " + detail::str(g.size()) +
                       " lattice nodes exceeds "
                       "its limit of " +
                       detail::str(kMaxRouteNodes) + " (use a coarser spacing)");
}

/// The A* state per lattice node: label (cost [m] from the start, or the pricing's label),
/// parent, 0 new / 1 open / 2 closed; and the open queue of (f, id), ties towards the lower id.
struct RouteSearchState {
  using Entry = std::pair<double, long long>;
  LargeVector<double> cost;
  LargeVector<std::int64_t> parent;
  LargeVector<std::uint8_t> state;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;

  /// Sizes and fills the state of n nodes block by block, polling `stop` before each block: a
  /// fresh page faults in on its first write, which on the project machine (a VM) took ~80 ms for
  /// the 17 MB of a 1e6-node lattice on 4 KiB pages. False when `stop` fired.
  bool fill(std::size_t n, const Termination& stop) {
    cost.resize(n);  // LargeAllocator: unwritten until filled below
    parent.resize(n);
    state.resize(n);
    constexpr std::size_t kBlock = std::size_t(1) << 16;  // nodes: ~1 MB of fresh pages
    for (std::size_t lo = 0; lo < n; lo += kBlock) {
      if (stop()) return false;
      const std::size_t hi = std::min(n, lo + kBlock);
      std::fill(cost.begin() + std::ptrdiff_t(lo), cost.begin() + std::ptrdiff_t(hi),
                std::numeric_limits<double>::infinity());
      std::fill(parent.begin() + std::ptrdiff_t(lo), parent.begin() + std::ptrdiff_t(hi), -1);
      std::fill(state.begin() + std::ptrdiff_t(lo), state.begin() + std::ptrdiff_t(hi), 0);
    }
    return true;
  }
};

/// The route's pricing by length: label = metres from the start, edge = the move's length,
/// heuristic = the straight distance to the goal (admissible and consistent).
struct LengthPricing {
  const Neighbourhood* nb = nullptr;
  Vec3 goal = Vec3::Zero();
  double start() const { return 0; }
  double relax(const Vec3&, const Vec3&, long long, long long, int m, double label, double) const {
    return label + nb->length[std::size_t(m)];
  }
  double heuristic(const Vec3& p, long long) const { return (p - goal).norm(); }
  double value(const std::vector<Vec3>&, double label) const { return label; }
};

/// Relaxes the 26 edges out of the expanded node `id` (at `pa`): a feasible, not closed
/// neighbour whose label the pricing lowers (inf: a move it refuses) and whose segment is free
/// (with edgeCheck) is opened with f = label + heuristic. Throws once more than maxChecks
/// segment checks are needed.
template <class Map, class Pricing>
inline void relaxRouteEdges(RouteSearchState& s, const Lattice& lattice, const Map& map,
                            const Neighbourhood& nb, long long id, const Pricing& price,
                            bool edgeCheck, double& checks, double maxChecks, long long expanded) {
  const LatticeGeometry& g = lattice.geometry();
  const Index3 a = fromLinearId(g, id);
  const Vec3 pa = lattice.position(a);
  for (int m = 0; m < 26; ++m) {
    const Index3 b = a + nb.offset[m];
    if (!lattice.feasible(b)) continue;
    const long long bid = id + nb.delta[m];
    if (s.state[std::size_t(bid)] == 2) continue;
    const Vec3 pb = lattice.position(b);
    const double c =
        price.relax(pa, pb, id, bid, m, s.cost[std::size_t(id)], s.cost[std::size_t(bid)]);
    if (!(c < s.cost[std::size_t(bid)])) continue;  // not lower, or refused (inf, NaN)
    if (edgeCheck && ++checks > maxChecks)
      throw InvalidInput(
          "the route search needs more than search.max_edge_checks = " + detail::str(maxChecks) +
          " segment checks (" + detail::str(expanded) + " of " + detail::str(g.size()) +
          " nodes expanded): a coarser lattice or a larger "
          "search.max_edge_checks");
    if (edgeCheck && !map.isSegmentFree(pa, pb)) continue;
    s.cost[std::size_t(bid)] = c;
    s.parent[std::size_t(bid)] = id;
    s.state[std::size_t(bid)] = 1;
    s.open.push({c + price.heuristic(pb, bid), bid});
  }
}

/// The route to the expanded goal `gid`, read back along the parents.
template <class Pricing>
void traceRoute(GlobalRoute& r, const Lattice& lattice, const RouteSearchState& s, long long gid,
                const Pricing& price) {
  for (long long id = gid; id != -1; id = s.parent[std::size_t(id)])
    r.indices.push_back(fromLinearId(lattice.geometry(), id));
  std::reverse(r.indices.begin(), r.indices.end());
  for (const Index3& n : r.indices) r.positions.push_back(lattice.position(n));
  r.cost = price.value(r.positions, s.cost[std::size_t(gid)]);
  if (std::is_same<Pricing, LengthPricing>::value) {
    r.length_m = r.cost;  // as summed by the search
  } else {
    r.length_m = 0;
    for (std::size_t n = 1; n < r.positions.size(); ++n)
      r.length_m += (r.positions[n] - r.positions[n - 1]).norm();
  }
  r.status = Status::kSuccess;
}

}  // namespace detail

/// The 26-connected A* from `start` to `goal` on `price` (see LengthPricing: start(), relax(pa,
/// pb, id a, id b, move, label, b's label so far: inf where it cannot lower it), heuristic(p,
/// id), value(path, label)); exact when the pricing's
/// relaxation is non-decreasing in its label and its heuristic consistent. Ties are broken by node
/// id, so the route is deterministic. Polls `stop` every 256 expansions (about 1 ms): when it fires
/// the result is kTimedOut (or kCancelled) with no route. `maxChecks` bounds the segment checks.
/// @throw InvalidInput as findRoute.
template <class Map, class Pricing>
GlobalRoute findRouteWith(const Lattice& lattice, const Map& map, const Index3& start,
                          const Index3& goal, const Pricing& price, bool edgeCheck,
                          const Termination& stop, double maxChecks) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto seconds = [t0] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  detail::checkRouteRequest(lattice, map, start, goal);
  const LatticeGeometry& g = lattice.geometry();
  const detail::Neighbourhood nb(g);
  GlobalRoute r;
  const auto stopped = [&] {  // no route: why
    r.status = stop.expired() ? Status::kTimedOut : Status::kCancelled;
    r.message = r.status == Status::kTimedOut
                    ? "the time limit ran out in the global route search (A*), before any path"
                    : "the global route search (A*) was cancelled before reaching the goal";
    r.time_s = seconds();
    return r;
  };
  detail::RouteSearchState s;
  if (!s.fill(std::size_t(g.size()), stop)) return stopped();
  const long long sid = detail::linearId(g, start), gid = detail::linearId(g, goal);
  s.cost[std::size_t(sid)] = price.start();
  s.state[std::size_t(sid)] = 1;
  s.open.push({price.start() + price.heuristic(lattice.position(start), sid), sid});
  double checks = 0;
  while (!s.open.empty()) {
    const long long id = s.open.top().second;
    s.open.pop();
    if (s.state[std::size_t(id)] == 2) continue;  // a stale entry
    s.state[std::size_t(id)] = 2;
    if (id == gid) break;
    if ((++r.expanded & 255) == 0 && stop()) return stopped();
    detail::relaxRouteEdges(s, lattice, map, nb, id, price, edgeCheck, checks, maxChecks,
                            r.expanded);
  }
  if (s.state[std::size_t(gid)] != 2)
    detail::diagnoseNoRoute(r, lattice, map, s.state, goal);
  else
    detail::traceRoute(r, lattice, s, gid, price);
  r.time_s = seconds();
  return r;
}

/// Exact shortest 26-connected path from `start` to `goal` on the lattice (A* by length, see
/// findRouteWith). Ties are broken by node id, so the route is deterministic. Polls `stop` every
/// 256 expansions: when it fires the result is kTimedOut (or kCancelled) with no route.
/// `maxChecks` bounds the segment checks (SearchOptions::max_edge_checks).
/// @throw InvalidInput when an endpoint is outside the lattice or infeasible (naming why), the
///        lattice exceeds kMaxRouteNodes, or the search would need more than maxChecks checks.
template <class Map>
GlobalRoute findRoute(const Lattice& lattice, const Map& map, const Index3& start,
                      const Index3& goal, bool edgeCheck = true,
                      const Termination& stop = Termination(),
                      double maxChecks = std::numeric_limits<double>::infinity()) {
  static_assert(IsMap<Map>::value,
                "iaco3d::findRoute: the map type needs isFree(Vec3), "
                "isSegmentFree(Vec3, Vec3) and whyNotFree(Vec3) const members");
  const detail::Neighbourhood nb(lattice.geometry());
  const detail::LengthPricing price{&nb, lattice.position(goal)};
  return findRouteWith(lattice, map, start, goal, price, edgeCheck, stop, maxChecks);
}

/// Any-angle waypoints of a route (string pulling): from each anchor, the furthest later route
/// point that the map's isSegmentFree still sees in a straight line. Returns indices into
/// `points`, first and last included; consecutive waypoints are joined by free segments.
template <class Map>
std::vector<int> stringPull(const Map& map, const std::vector<Vec3>& points) {
  std::vector<int> way;
  if (points.empty()) return way;
  int anchor = 0;
  way.push_back(0);
  const int last = int(points.size()) - 1;
  while (anchor < last) {
    int j = anchor + 1;  // route neighbours are joined by checked segments
    while (j < last && map.isSegmentFree(points[std::size_t(anchor)], points[std::size_t(j + 1)]))
      ++j;
    way.push_back(j);
    anchor = j;
  }
  return way;
}

}  // namespace iaco3d
