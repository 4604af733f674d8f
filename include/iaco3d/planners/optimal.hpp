// iaco3d — the exact shortest path on the search graph, by dynamic programming over planes.
// The plane graph is a DAG (every move advances one plane), so one sweep is exact: the ground
// truth every colony is measured against, and a planner in its own right.
#pragma once

#include <algorithm>
#include <cassert>
#include <chrono>
#include <limits>
#include <vector>

#include "iaco3d/core/memory.hpp"
#include "iaco3d/core/result.hpp"
#include "iaco3d/core/termination.hpp"
#include "iaco3d/search/graph.hpp"

namespace iaco3d {

/// Nodes the exact optimum sweeps between two polls of its Termination.
constexpr int kOptimalPollEvery = 1 << 14;

namespace detail {

/// The forward sweep of the exact optimum: dist[live index] = the shortest start → node length,
/// prev[live index] = its predecessor's node id (−1: none); ties go to the lowest predecessor id,
/// then the lowest move index. planOptimal and the corridors' labels (planners/alternatives.hpp)
/// share it, so the optimum they read is the same bit for bit. False when `stop` fired (polled
/// every kOptimalPollEvery nodes).
inline bool forwardSweep(const SearchGraph& g, const Termination& stop, LargeVector<double>& dist,
                         LargeVector<int>& prev) {
  const double inf = std::numeric_limits<double>::infinity();
  const auto L = std::size_t(g.liveNodeCount());
  dist.assign(L, inf);  // by live index
  prev.assign(L, -1);   // node id of the predecessor
  dist[std::size_t(g.liveIndex(g.startId()))] = 0;
  const auto& moves = g.moves();
  for (int a = 0; a < g.nodeCount(); ++a) {  // ids increase plane by plane: a topological order
    if (a % kOptimalPollEvery == 0 && stop()) return false;
    if (g.liveIndex(a) < 0) continue;
    const double da = dist[std::size_t(g.liveIndex(a))];
    if (da == inf) continue;
    for (const MoveIndex* e = g.successorsBegin(a); e != g.successorsEnd(a); ++e) {
      const Move& m = moves[*e];
      const auto b = std::size_t(g.liveIndex(g.target(a, m)));  // successors are live
      const double nd = da + m.length;
      if (nd < dist[b]) {
        dist[b] = nd;
        prev[b] = a;
      }
    }
  }
  return true;
}

/// The optimum from the forward sweep's predecessors: the path back from the goal, its length,
/// status kSuccess and the one-entry history.
inline void optimumFromSweep(const SearchGraph& g, const LargeVector<int>& prev, PlanResult& r) {
  std::vector<int> ids;
  for (int n = g.goalId(); n != -1; n = prev[std::size_t(g.liveIndex(n))]) ids.push_back(n);
  std::reverse(ids.begin(), ids.end());
  assert(ids.front() == g.startId());
  setPath(r, g, ids);
  r.status = Status::kSuccess;
  r.history = {r.length_m};
}

/// The status of an optimum whose sweep `stop` ended (a sweep has no best-so-far path).
inline void optimumStopped(const Termination& stop, PlanResult& r) {
  r.status = stop.expired() ? Status::kTimedOut : Status::kCancelled;
  r.message = "the exact optimum was stopped before its sweep reached the goal";
}

}  // namespace detail

/// Shortest start–goal path [m] on the graph; status kNoPath when none exists (or the graph's
/// status when its build was stopped). Ties are broken towards the lowest move index, so the
/// result is deterministic. Memory: two values per live node. `stop` is polled every
/// kOptimalPollEvery nodes: when it fires the result is kTimedOut / kCancelled without a path
/// (a sweep has no best-so-far path).
inline PlanResult planOptimal(const SearchGraph& g, const Termination& stop = {}) {
  const auto t0 = std::chrono::steady_clock::now();
  PlanResult r;
  r.graph_time_s = g.buildTime();
  if (!detail::graphReady(g, r)) return r;
  LargeVector<double> dist;
  LargeVector<int> prev;
  if (!detail::forwardSweep(g, stop, dist, prev)) {
    detail::optimumStopped(stop, r);
    return r;
  }
  detail::optimumFromSweep(g, prev, r);
  r.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace iaco3d
