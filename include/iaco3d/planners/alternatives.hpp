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
/// index; ties go to the lowest move index, as in planOptimal (the forward labels are its sweep,
/// detail::forwardSweep, so the optimum read from them is planOptimal's bit for bit).
struct ViaLabels {
  LargeVector<double> f, b;
  LargeVector<int> pred, next;  // node ids, −1 at the ends
};

/// Which of the two sweeps finished (a sweep `stop` ended has no labels).
struct SweepsDone {
  bool forward = false, backward = false;
};

/// Live nodes from which the two sweeps run on two threads (below, waking a second thread costs
/// more than the backward sweep: about 10 ns a node).
constexpr long long kParallelSweepNodes = 1 << 14;

/// The backward sweep: b = shortest node → goal, next = the successor on it; false when `stop`
/// fired (polled every kOptimalPollEvery nodes). Each node reads only the plane after its own.
inline bool backwardSweep(const SearchGraph& g, const Termination& stop, LargeVector<double>& b,
                          LargeVector<int>& next) {
  const auto L = std::size_t(g.liveNodeCount());
  b.assign(L, std::numeric_limits<double>::infinity()), next.assign(L, -1);
  const auto& moves = g.moves();
  b[std::size_t(g.liveIndex(g.goalId()))] = 0;
  for (int a = g.nodeCount() - 1; a >= 0; --a) {
    if (a % kOptimalPollEvery == 0 && stop()) return false;
    const int la = g.liveIndex(a);
    if (la < 0) continue;
    for (const MoveIndex* e = g.successorsBegin(a); e != g.successorsEnd(a); ++e) {
      const int t = g.target(a, moves[*e]);
      const double d = moves[*e].length + b[std::size_t(g.liveIndex(t))];
      if (d < b[std::size_t(la)]) b[std::size_t(la)] = d, next[std::size_t(la)] = t;
    }
  }
  return true;
}

/// The two sweeps, independent of each other: side by side on two threads when `threads` allows
/// and the graph is large enough (issue 22: they were the request's longest serial stage), each
/// writing only its own arrays, so the labels are the same for any thread count.
inline SweepsDone viaLabels(const SearchGraph& g, const Termination& stop, ViaLabels& v,
                            int threads = 1) {
  bool done[2] = {false, false};
  parallelFor(2, g.liveNodeCount() >= kParallelSweepNodes ? threads : 1, [&](std::size_t k) {
    done[k] = k == 0 ? forwardSweep(g, stop, v.f, v.pred) : backwardSweep(g, stop, v.b, v.next);
  });
  return {done[0], done[1]};
}

/// The regions of each plane: region[live index] (−1 outside the band), and per region its best
/// node and that node's via length.
struct CorridorRegions {
  LargeVector<int> region;
  std::vector<std::pair<double, int>> best;  // (via length, node id) per region
};

/// Labels the 8-connected regions of plane p's band via ≤ limit, numbered from 0 in the order of
/// their first node (region[] of the plane's nodes; best[k]: region k's best node).
inline void planeRegions(const SearchGraph& g, const ViaLabels& v, double limit, int p,
                         LargeVector<int>& region, std::vector<std::pair<double, int>>& best) {
  const auto inBand = [&](int id) {
    const int l = g.liveIndex(id);
    return l >= 0 && v.f[std::size_t(l)] + v.b[std::size_t(l)] <= limit;
  };
  std::vector<int> stack;
  for (int u = 0; u < g.nu(); ++u)
    for (int w = 0; w < g.nv(); ++w) {
      const int seed = g.id(p, u, w);
      if (!inBand(seed) || region[std::size_t(g.liveIndex(seed))] >= 0) continue;
      const int label = int(best.size());
      best.emplace_back(std::numeric_limits<double>::infinity(), -1);
      region[std::size_t(g.liveIndex(seed))] = label;
      stack.assign(1, seed);
      while (!stack.empty()) {
        const int n = stack.back();
        stack.pop_back();
        const auto ln = std::size_t(g.liveIndex(n));
        const std::pair<double, int> here(v.f[ln] + v.b[ln], n);
        if (here < best[std::size_t(label)]) best[std::size_t(label)] = here;
        const int nu = (n / g.nv()) % g.nu(), nw = n % g.nv();
        for (int du = -1; du <= 1; ++du)
          for (int dw = -1; dw <= 1; ++dw) {
            const int uu = nu + du, ww = nw + dw;
            if ((du == 0 && dw == 0) || uu < 0 || ww < 0 || uu >= g.nu() || ww >= g.nv()) continue;
            const int m = g.id(p, uu, ww);
            if (!inBand(m) || region[std::size_t(g.liveIndex(m))] >= 0) continue;
            region[std::size_t(g.liveIndex(m))] = label;
            stack.push_back(m);
          }
      }
    }
}

/// Nodes of planes from which the planes' regions are labelled on several threads.
constexpr int kParallelRegionNodes = 1 << 13;

/// Labels the 8-connected regions of the band via ≤ limit, plane by plane on up to `threads`
/// threads (issue 22: a plane's regions lie in that plane alone; each plane writes only its own
/// nodes' labels and its own list), then numbers them in plane order, as one sweep over the planes
/// would: the same regions for any thread count. False when `stop` fired (polled once a plane).
inline bool corridorRegions(const SearchGraph& g, const ViaLabels& v, double limit,
                            const Termination& stop, CorridorRegions& c, int threads = 1) {
  c.region.assign(std::size_t(g.liveNodeCount()), -1);
  c.best.clear();
  const auto planes = std::size_t(g.planes()), planeNodes = std::size_t(g.nu()) * g.nv();
  std::vector<std::vector<std::pair<double, int>>> best(planes);
  std::vector<char> stopped(planes, 0);
  const std::size_t grain = std::max<std::size_t>(1, kParallelRegionNodes / planeNodes);
  parallelFor(
      planes, threads,
      [&](std::size_t p) {
        if (!(stopped[p] = stop())) planeRegions(g, v, limit, int(p), c.region, best[p]);
      },
      grain);
  if (std::find(stopped.begin(), stopped.end(), 1) != stopped.end()) return false;
  std::vector<int> offset(planes, 0);  // the first global label of each plane
  for (std::size_t p = 0; p < planes; ++p) {
    offset[p] = int(c.best.size());
    c.best.insert(c.best.end(), best[p].begin(), best[p].end());
  }
  parallelFor(
      planes, threads,
      [&](std::size_t p) {
        if (offset[p] == 0) return;
        for (std::size_t id = p * planeNodes; id < (p + 1) * planeNodes; ++id)
          if (const int l = g.liveIndex(int(id)); l >= 0 && c.region[std::size_t(l)] >= 0)
            c.region[std::size_t(l)] += offset[p];
      },
      grain);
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

/// The exact optimum read from the labels' forward sweep: planOptimal's path and length, bit
/// for bit (issue 22: the request sweeps once for both).
inline PlanResult optimumFromLabels(const SearchGraph& g, const detail::ViaLabels& v) {
  PlanResult r;
  r.graph_time_s = g.buildTime();
  detail::optimumFromSweep(g, v.pred, r);
  return r;
}

/// Up to kCorridorPaths lattice paths through distinct corridors of the graph (see the top of
/// this file) from its labels (both sweeps finished), shortest first, none through a corridor
/// that a `known` path (lattice indices, e.g. the runs' paths) passes through; without known
/// paths the first is an optimum. Empty when `stop` fired. Deterministic: the same graph and
/// known paths give the same paths for any `threads` (the regions' labelling).
inline std::vector<PlanResult> corridorPathsFrom(const SearchGraph& g, const detail::ViaLabels& v,
                                                 const std::vector<std::vector<Index3>>& known,
                                                 const Termination& stop, int threads = 1) {
  std::vector<PlanResult> out;
  const double optimum = v.f[std::size_t(g.liveIndex(g.goalId()))];
  detail::CorridorRegions c;
  if (!detail::corridorRegions(g, v, optimum * (1 + kCorridorSlack), stop, c, threads)) return out;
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

/// The same from the graph alone: its two sweeps first (viaLabels). Empty when the graph has no
/// path or `stop` fired. Memory: 24 bytes per live node for the sweeps.
inline std::vector<PlanResult> corridorPaths(const SearchGraph& g,
                                             const std::vector<std::vector<Index3>>& known = {},
                                             const Termination& stop = {}, int threads = 1) {
  if (g.status() != Status::kSuccess || !g.reachable()) return {};
  detail::ViaLabels v;
  const detail::SweepsDone done = detail::viaLabels(g, stop, v, threads);
  if (!done.forward || !done.backward) return {};
  return corridorPathsFrom(g, v, known, stop, threads);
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

/// The refinement of one corridor path with the request's exact ends joined (refine/ends.hpp)
/// and its options, polished (polishRefined); a refined path the validator refuses (a refinement
/// stopped before its arcs) is dropped: the result then has no positions.
template <class Map>
RefinedPath refineCorridor(const Map& map, const PlanResult& path, const EndJoin& start,
                           const EndJoin& goal, const RefineOptions& opts,
                           const Termination& until) {
  RefinedPath out;
  if (until()) return out;
  out = refinePath(map, joinEnds(path.positions, start, goal), opts, until);
  if (out && !whyPathIsInvalid(map, out.positions, PathLimits::of(opts)).empty())
    out.positions.clear(), out.length_m = kInf;
  polishRefined(map, out, opts, until);
  return out;
}

/// refineCorridor of each corridor path, in parallel on up to `threads` threads (each writes
/// only its own slot: the same result for any thread count).
template <class Map>
std::vector<RefinedPath> refineCorridors(const Map& map, const std::vector<PlanResult>& paths,
                                         const EndJoin& start, const EndJoin& goal,
                                         const RefineOptions& opts, const Termination& until,
                                         int threads = 1) {
  std::vector<RefinedPath> out(paths.size());
  parallelFor(paths.size(), threads, [&](std::size_t k) {
    out[k] = refineCorridor(map, paths[k], start, goal, opts, until);
  });
  return out;
}

}  // namespace iaco3d
