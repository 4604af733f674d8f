// iaco3d — the distinct corridors the lattice offers (issue 23 item 3: the best side of every
// obstacle). The refinement keeps the homotopy of the path it is given: a lattice optimum that
// passes an obstacle on the side that is shorter on the lattice, but longer once pulled taut,
// stays on that side. So the request also refines the best lattice path through each of a few
// other corridors and delivers the shortest valid refined path.
//
// A corridor, found on the existing search graph (a DAG, one plane a step) in three sweeps:
//   f(n): shortest start → n (forward DP), b(n): shortest n → goal (backward DP);
//   via(n) = f(n) + b(n) is the length of the best start–goal path through n ("via-node"
//   alternatives, as in road routing). Within each plane, the live nodes with
//   via(n) ≤ (1 + kCorridorSlack) · optimum form connected regions (8-connected in the plane's
//   across × vertical grid): an obstacle that cuts the near-optimal band of a plane in two (an
//   island, a bank as a wall, a ridge) leaves one region on each side. The best path through a
//   region is the via path of its best node.
// Regions are taken in order of that path's length (ties: the lower node id, so the result does
// not depend on anything but the graph); a region that a path already taken passes through adds
// nothing; the first is the optimum's own. At most kCorridorPaths paths: a bound on the extra
// refinements, whatever the map.
//
// Core header: standard library and Eigen only.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "iaco3d/core/memory.hpp"
#include "iaco3d/core/parallel.hpp"
#include "iaco3d/core/result.hpp"
#include "iaco3d/core/termination.hpp"
#include "iaco3d/planners/optimal.hpp"
#include "iaco3d/refine/ends.hpp"
#include "iaco3d/refine/refine.hpp"
#include "iaco3d/refine/validate.hpp"
#include "iaco3d/search/graph.hpp"

namespace iaco3d {

/// At most this many distinct corridor paths (the optimum's corridor included).
constexpr int kCorridorPaths = 4;
/// A region's nodes lie on start–goal paths at most this much longer than the optimum.
constexpr double kCorridorSlack = 0.10;

namespace detail {

/// Forward (f, pred) and backward (b, next) shortest-path labels of every live node, by live
/// index; ties go to the lowest move index, as in planOptimal.
struct ViaLabels {
  LargeVector<double> f, b;
  LargeVector<int> pred, next;  // node ids, −1 at the ends
};

/// The two sweeps; false when `stop` fired (polled every kOptimalPollEvery nodes).
inline bool viaLabels(const SearchGraph& g, const Termination& stop, ViaLabels& v) {
  const double inf = std::numeric_limits<double>::infinity();
  const auto L = std::size_t(g.liveNodeCount());
  v.f.assign(L, inf), v.b.assign(L, inf), v.pred.assign(L, -1), v.next.assign(L, -1);
  const auto& moves = g.moves();
  v.f[std::size_t(g.liveIndex(g.startId()))] = 0;
  for (int a = 0; a < g.nodeCount(); ++a) {  // ids increase plane by plane: topological order
    if (a % kOptimalPollEvery == 0 && stop()) return false;
    const int la = g.liveIndex(a);
    if (la < 0 || v.f[std::size_t(la)] == inf) continue;
    for (const MoveIndex* e = g.successorsBegin(a); e != g.successorsEnd(a); ++e) {
      const auto lb = std::size_t(g.liveIndex(g.target(a, moves[*e])));
      const double d = v.f[std::size_t(la)] + moves[*e].length;
      if (d < v.f[lb]) v.f[lb] = d, v.pred[lb] = a;
    }
  }
  v.b[std::size_t(g.liveIndex(g.goalId()))] = 0;
  for (int a = g.nodeCount() - 1; a >= 0; --a) {
    if (a % kOptimalPollEvery == 0 && stop()) return false;
    const int la = g.liveIndex(a);
    if (la < 0) continue;
    for (const MoveIndex* e = g.successorsBegin(a); e != g.successorsEnd(a); ++e) {
      const int t = g.target(a, moves[*e]);
      const double d = moves[*e].length + v.b[std::size_t(g.liveIndex(t))];
      if (d < v.b[std::size_t(la)]) v.b[std::size_t(la)] = d, v.next[std::size_t(la)] = t;
    }
  }
  return true;
}

/// The regions of each plane: region[live index] (−1 outside the band), and per region its best
/// node and that node's via length.
struct CorridorRegions {
  LargeVector<int> region;
  std::vector<std::pair<double, int>> best;  // (via length, node id) per region
};

/// Labels the 8-connected regions of the band via ≤ limit, plane by plane; false when `stop`
/// fired (polled once a plane).
inline bool corridorRegions(const SearchGraph& g, const ViaLabels& v, double limit,
                            const Termination& stop, CorridorRegions& c) {
  c.region.assign(std::size_t(g.liveNodeCount()), -1);
  const auto inBand = [&](int id) {
    const int l = g.liveIndex(id);
    return l >= 0 && v.f[std::size_t(l)] + v.b[std::size_t(l)] <= limit;
  };
  std::vector<int> stack;
  for (int p = 0; p < g.planes(); ++p) {
    if (stop()) return false;
    for (int u = 0; u < g.nu(); ++u)
      for (int w = 0; w < g.nv(); ++w) {
        const int seed = g.id(p, u, w);
        if (!inBand(seed) || c.region[std::size_t(g.liveIndex(seed))] >= 0) continue;
        const int label = int(c.best.size());
        c.best.emplace_back(std::numeric_limits<double>::infinity(), -1);
        c.region[std::size_t(g.liveIndex(seed))] = label;
        stack.assign(1, seed);
        while (!stack.empty()) {
          const int n = stack.back();
          stack.pop_back();
          const auto ln = std::size_t(g.liveIndex(n));
          const std::pair<double, int> here(v.f[ln] + v.b[ln], n);
          if (here < c.best[std::size_t(label)]) c.best[std::size_t(label)] = here;
          const int nu = (n / g.nv()) % g.nu(), nw = n % g.nv();
          for (int du = -1; du <= 1; ++du)
            for (int dw = -1; dw <= 1; ++dw) {
              const int uu = nu + du, ww = nw + dw;
              if ((du == 0 && dw == 0) || uu < 0 || ww < 0 || uu >= g.nu() || ww >= g.nv())
                continue;
              const int m = g.id(p, uu, ww);
              if (!inBand(m) || c.region[std::size_t(g.liveIndex(m))] >= 0) continue;
              c.region[std::size_t(g.liveIndex(m))] = label;
              stack.push_back(m);
            }
        }
      }
  }
  return true;
}

/// The node ids of the best start–goal path through node n.
inline std::vector<int> viaPath(const SearchGraph& g, const ViaLabels& v, int n) {
  std::vector<int> ids;
  for (int a = n; a != -1; a = v.pred[std::size_t(g.liveIndex(a))]) ids.push_back(a);
  std::reverse(ids.begin(), ids.end());
  for (int a = v.next[std::size_t(g.liveIndex(n))]; a != -1;
       a = v.next[std::size_t(g.liveIndex(a))])
    ids.push_back(a);
  return ids;
}

}  // namespace detail

namespace detail {
/// The plane-frame id of lattice node n on the graph, −1 when it lies in no plane of it.
inline int graphId(const SearchGraph& g, const Index3& n) {
  const int main = g.axis() == Axis::kX ? 0 : 1, lat = 1 - main;
  const int p = (n[main] - g.start()[main]) * g.sign();
  if (p < 0 || p >= g.planes() || n[lat] < 0 || n[lat] >= g.nu() || n[2] < 0 || n[2] >= g.nv())
    return -1;
  return g.id(p, n[lat], n[2]);
}
}  // namespace detail

/// Up to kCorridorPaths lattice paths through distinct corridors of the graph (see the top of
/// this file), shortest first, none through a corridor that a `known` path (lattice indices, e.g.
/// the runs' paths) passes through; without known paths the first is an optimum. Empty when the
/// graph has no path or `stop` fired. Deterministic: the same graph and known paths give the same
/// paths. Memory: 28 bytes per live node for the sweeps.
inline std::vector<PlanResult> corridorPaths(const SearchGraph& g,
                                             const std::vector<std::vector<Index3>>& known = {},
                                             const Termination& stop = {}) {
  std::vector<PlanResult> out;
  if (g.status() != Status::kSuccess || !g.reachable()) return out;
  detail::ViaLabels v;
  if (!detail::viaLabels(g, stop, v)) return out;
  const double optimum = v.f[std::size_t(g.liveIndex(g.goalId()))];
  detail::CorridorRegions c;
  if (!detail::corridorRegions(g, v, optimum * (1 + kCorridorSlack), stop, c)) return out;
  std::vector<int> order(c.best.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = int(k);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return c.best[std::size_t(a)] < c.best[std::size_t(b)]; });
  std::vector<char> covered(c.best.size(), 0);
  const auto cover = [&](int id) {  // every node of a via path lies in the band, up to rounding
    const int l = id < 0 ? -1 : g.liveIndex(id);
    if (const int k = l < 0 ? -1 : c.region[std::size_t(l)]; k >= 0) covered[std::size_t(k)] = 1;
  };
  for (const std::vector<Index3>& path : known)
    for (const Index3& n : path) cover(detail::graphId(g, n));
  for (int k : order) {
    if (covered[std::size_t(k)]) continue;
    const std::vector<int> ids = detail::viaPath(g, v, c.best[std::size_t(k)].second);
    for (int id : ids) cover(id);
    PlanResult r;
    detail::setPath(r, g, ids);
    r.status = Status::kSuccess;
    out.push_back(std::move(r));
    if (int(out.size()) == kCorridorPaths) break;
  }
  return out;
}

/// At most this many extra refinement passes polish a refined path (polishRefined).
constexpr int kPolishPasses = 2;

/// A refined path refined again from its own few vertices, while that shortens it (at most
/// kPolishPasses): the taut stage then shortcuts between the corners the first pass left on a
/// curved wall (the near-tie bank: 20,524 m → 20,352 m, 0.4 % above the best OMPL path instead of
/// 1.2 %). `r` changes only to a pass that finished, is shorter and that the validator accepts;
/// its ends stay the same points (refinePath keeps them exactly).
/// The points of `path` that are corners: a point within 1e-6 m of the segment joining the last
/// corner kept and the next point is dropped (the points a densification put on a straight
/// segment), so polishing a densified path refines its few corners, not its many points.
inline std::vector<Vec3> cornersOf(const std::vector<Vec3>& path) {
  if (path.size() <= 2) return path;
  std::vector<Vec3> out{path.front()};
  for (std::size_t i = 1; i + 1 < path.size(); ++i) {
    const Vec3 a = out.back(), b = path[i + 1], d = b - a;
    const double len2 = d.squaredNorm();
    const double t = len2 > 0 ? std::clamp((path[i] - a).dot(d) / len2, 0.0, 1.0) : 0.0;
    if ((a + t * d - path[i]).norm() > 1e-6) out.push_back(path[i]);
  }
  out.push_back(path.back());
  return out;
}

template <class Map>
void polishRefined(const Map& map, RefinedPath& r, const RefineOptions& opts,
                   const Termination& until) {
  for (int pass = 0; pass < kPolishPasses && r && r.status == Status::kSuccess && !until();
       ++pass) {
    RefinedPath next = refinePath(map, cornersOf(r.positions), opts, until);
    if (!(next && next.status == Status::kSuccess && next.length_m < r.length_m)) return;
    if (!whyPathIsInvalid(map, next.positions, PathLimits::of(opts)).empty()) return;
    next.time_s += r.time_s;
    next.segment_checks += r.segment_checks;
    next.rounds += r.rounds;
    r = std::move(next);
  }
}

/// The refinement of each corridor path with the request's exact ends joined (refine/ends.hpp)
/// and its options, polished (polishRefined); a refined path the validator refuses (a refinement
/// stopped before its arcs) is dropped: the result then has no positions. The corridors are
/// refined in parallel on up to `threads` threads (each writes only its own slot: the same result
/// for any thread count).
template <class Map>
std::vector<RefinedPath> refineCorridors(const Map& map, const std::vector<PlanResult>& paths,
                                         const EndJoin& start, const EndJoin& goal,
                                         const RefineOptions& opts, const Termination& until,
                                         int threads = 1) {
  std::vector<RefinedPath> out(paths.size());
  parallelFor(paths.size(), threads, [&](std::size_t k) {
    if (until()) return;
    out[k] = refinePath(map, joinEnds(paths[k].positions, start, goal), opts, until);
    if (out[k] && !whyPathIsInvalid(map, out[k].positions, PathLimits::of(opts)).empty())
      out[k].positions.clear(), out[k].length_m = kInf;
    polishRefined(map, out[k], opts, until);
  });
  return out;
}

}  // namespace iaco3d
