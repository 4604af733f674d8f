// iaco3d — the exact optimum on the search graph for any edge cost (issue 21 item 3): the same
// sweep over planes as planOptimal (optimal.hpp, which stays the length planner, bit for bit),
// with labels propagated by a functor instead of lengths added.
//
// A label is what the objective accumulates at a node: the time of arrival, the energy spent, or
// the length. relax(a, b, label_a) returns the label at b when the edge a -> b is taken from a
// with label_a (inf: the edge is infeasible). The plane graph is a DAG, so one sweep in id order
// visits every node after all its predecessors, and the result is exact whenever relax is
// non-decreasing in its label (a better label at a never gives a worse one at b):
//   - steady fields: relax = label + edge cost, trivially so (time, energy or length);
//   - time-varying fields, label = arrival time: relax is non-decreasing when edges are FIFO
//     (leaving later never arrives earlier). A vehicle holding a track obeys dt/dℓ = 1/s(ℓ, t);
//     two departures' solutions t(ℓ) of that ODE cannot cross where 1/s is Lipschitz in t
//     (s above the stall), so the exact edges are FIFO and the integrated ones are FIFO up to
//     the integration error (tested on the unsteady double gyre). Under FIFO, waiting before an
//     edge the vehicle can hold never arrives earlier; but an edge it cannot hold now may be
//     holdable later (a cross current stronger than the vehicle at peak tide, not at slack):
//     with vehicle.max_wait_s > 0 the relax waits there for the earliest time it can
//     (TravelCost::departing), and stays non-decreasing (a later arrival never leaves earlier)
//     while no wait is cut off by max_wait_s (an earlier arrival that would need to wait longer
//     than that is lost to a later one that would not: then the optimum is not exact).
//
// Edges of one plane are relaxed on SearchOptions::threads threads into a buffer, then reduced in
// id order with a strict "<" (the lowest predecessor id wins a tie): the same path for any thread
// count.
#pragma once

#include <algorithm>
#include <atomic>
#include <cassert>
#include <chrono>
#include <cmath>
#include <iterator>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "iaco3d/core/memory.hpp"
#include "iaco3d/core/parallel.hpp"
#include "iaco3d/core/result.hpp"
#include "iaco3d/core/termination.hpp"
#include "iaco3d/planners/travel_cost.hpp"
#include "iaco3d/search/graph.hpp"

namespace iaco3d {

/// The optimum for an edge cost: the plan (path, geometric length) and the labels along it.
struct LabelPlanResult {
  PlanResult plan;
  double label = std::numeric_limits<double>::infinity();  ///< the goal's label
  std::vector<double> labels;      ///< the label at each node of the path (start first)
  long long infeasible_edges = 0;  ///< relaxations that returned inf (unholdable, unknown, ...)
};

namespace detail {

/// What waiting would do where no lattice path can be held in a time-varying field.
inline std::string waitingNote(const VehicleOptions& o) {
  return o.max_wait_s > 0 ? "; waiting up to vehicle.max_wait_s = " + str(o.max_wait_s) +
                                " s at a node does not help"
                          : "; the vehicle does not wait (vehicle.max_wait_s = 0): waiting for "
                            "the current to turn, or another departure, may help";
}

/// Relaxes every edge out of the plane whose first node is `first` into buf (by edge offset
/// from the plane's first successor; inf where the tail has no label), on the graph's threads.
template <class Relax>
inline void relaxPlaneEdges(const SearchGraph& g, Relax& relax, const LargeVector<double>& label,
                            int first, int plane, std::vector<double>& buf) {
  const double inf = std::numeric_limits<double>::infinity();
  const auto& moves = g.moves();
  const MoveIndex* base = g.successorsBegin(first);
  const std::size_t edges = std::size_t(g.successorsEnd(first + plane - 1) - base);
  buf.assign(edges, inf);
  parallelFor(
      std::size_t(plane), g.options().threads,
      [&](std::size_t l) {
        const int a = first + int(l);
        if (g.liveIndex(a) < 0) return;
        const double la = label[std::size_t(g.liveIndex(a))];
        if (la == inf) return;
        for (const MoveIndex* e = g.successorsBegin(a); e != g.successorsEnd(a); ++e)
          buf[std::size_t(e - base)] = relax(a, g.target(a, moves[*e]), la);
      },
      64);
}

/// Runs body(tailFirst, tailEnd, headFirst, headEnd) over chunks of the next plane's heads (ids
/// [headFirst, headEnd)), on the graph's threads when the plane is large: [tailFirst, tailEnd)
/// holds every tail of the plane with an edge into the chunk, so a body that scans those tails in
/// id order and keeps only the edges into its chunk sees each head's edges in the order of the
/// whole plane's scan; every head belongs to one chunk (no two threads write it). Chunked when the
/// plane has at least `minPlane` nodes and `overlap` times the tails a chunk shares with its
/// neighbours (a cheap body wants large chunks, an expensive one takes small ones).
template <class Body>
void forHeadChunks(const SearchGraph& g, int first, int plane, Body&& body, int minPlane = 512,
                   int overlap = 8) {
  int reach = 0;  // the largest |head − tail| within the plane frame, over the moves
  for (const Move& m : g.moves()) reach = std::max(reach, std::abs(m.delta - plane));
  const int threads = resolveThreads(g.options().threads);
  const int chunks =
      threads > 1 && plane >= minPlane && plane >= overlap * (2 * reach + 1) ? 2 * threads : 1;
  const int next = first + plane;
  if (chunks == 1) return body(first, next, next, next + plane);  // no thread woken
  parallelFor(
      std::size_t(chunks), threads,
      [&](std::size_t c) {
        const int h0 = int((long long)plane * int(c) / chunks),
                  h1 = int((long long)plane * (int(c) + 1) / chunks);
        body(first + std::max(0, h0 - reach), first + std::min(plane, h1 + reach), next + h0,
             next + h1);
      },
      1);
}

/// Calls visit(a, la, e, head) for every edge e out of a tail a of [a0, a1) that has a label
/// (la) into a head of [h0, h1): tails in id order, each tail's edges in order (forHeadChunks).
template <class Visit>
void forEdgesIntoChunk(const SearchGraph& g, const LargeVector<double>& label, int a0, int a1,
                       int h0, int h1, Visit&& visit) {
  const auto& moves = g.moves();
  for (int a = a0; a < a1; ++a) {
    const int live = g.liveIndex(a);
    if (live < 0 || label[std::size_t(live)] == std::numeric_limits<double>::infinity()) continue;
    const double la = label[std::size_t(live)];
    for (const MoveIndex* e = g.successorsBegin(a); e != g.successorsEnd(a); ++e) {
      const int head = g.target(a, moves[*e]);
      if (head >= h0 && head < h1) visit(a, la, e, head);
    }
  }
}

/// keepBestLabels for one chunk of heads [h0, h1) (tails [a0, a1), forHeadChunks), buf by edge
/// offset from `base`, the plane's first successor: the unholdable (inf) edges it met.
inline long long keepBestInChunk(const SearchGraph& g, const std::vector<double>& buf,
                                 const MoveIndex* base, int a0, int a1, int h0, int h1,
                                 LargeVector<double>& label, LargeVector<int>& prev) {
  long long n = 0;
  forEdgesIntoChunk(g, label, a0, a1, h0, h1, [&](int a, double, const MoveIndex* e, int head) {
    const double nb = buf[std::size_t(e - base)];
    if (!(nb < std::numeric_limits<double>::infinity())) {
      ++n;
      return;
    }
    const auto b = std::size_t(g.liveIndex(head));
    if (nb < label[b]) {
      label[b] = nb;
      prev[b] = a;
    }
  });
  return n;
}

/// Reduces the plane's relaxed edges in id order with a strict "<" (the lowest predecessor id
/// wins a tie): label and prev of every head improved; counts the infeasible (inf) edges. By
/// chunks of heads on the graph's threads (forHeadChunks): the same labels, predecessors and
/// count for any thread count.
inline void keepBestLabels(const SearchGraph& g, const std::vector<double>& buf, int first,
                           int plane, LargeVector<double>& label, LargeVector<int>& prev,
                           long long& infeasible) {
  const MoveIndex* base = g.successorsBegin(first);
  std::atomic<long long> unholdable{0};
  forHeadChunks(g, first, plane, [&](int a0, int a1, int h0, int h1) {
    unholdable.fetch_add(keepBestInChunk(g, buf, base, a0, a1, h0, h1, label, prev),
                         std::memory_order_relaxed);
  });
  infeasible += unholdable.load();
}

/// The path to the goal read back along prev, with its labels; status kSuccess.
inline void traceLabelPath(LabelPlanResult& out, const SearchGraph& g,
                           const LargeVector<double>& label, const LargeVector<int>& prev) {
  PlanResult& r = out.plan;
  std::vector<int> ids;
  for (int n = g.goalId(); n != -1; n = prev[std::size_t(g.liveIndex(n))]) ids.push_back(n);
  std::reverse(ids.begin(), ids.end());
  assert(ids.front() == g.startId());
  for (int id : ids) out.labels.push_back(label[std::size_t(g.liveIndex(id))]);
  detail::setPath(r, g, ids);
  r.status = Status::kSuccess;
  r.history = {r.length_m};
}

}  // namespace detail

namespace detail {

/// Polled once per plane by the sweeps: true, with r kTimedOut / kCancelled and why, when `stop`
/// fired before the sweep reached the goal.
inline bool sweepStopped(const Termination& stop, PlanResult& r) {
  if (!stop()) return false;
  r.status = stop.expired() ? Status::kTimedOut : Status::kCancelled;
  r.message = "the exact optimum was stopped before its sweep reached the goal";
  return true;
}

/// The plane sweep of the exact optima: step(label, prev, first, plane, infeasible) brings the
/// labels and predecessors of the heads of every edge out of the plane whose first node is
/// `first` up to date (adding the unholdable edges it met to `infeasible`), plane by plane in id
/// order from the start's `start_label`; `stop` polled once per plane.
template <class Step>
LabelPlanResult sweepPlanes(const SearchGraph& g, Step&& step, double start_label,
                            const Termination& stop) {
  const auto t0 = std::chrono::steady_clock::now();
  LabelPlanResult out;
  PlanResult& r = out.plan;
  r.graph_time_s = g.buildTime();
  if (!detail::graphReady(g, r)) return out;
  const double inf = std::numeric_limits<double>::infinity();
  const auto L = std::size_t(g.liveNodeCount());
  LargeVector<double> label(L, inf);  // by live index
  LargeVector<int> prev(L, -1);
  label[std::size_t(g.liveIndex(g.startId()))] = start_label;
  const int plane = g.nu() * g.nv();
  long long infeasible = 0;
  for (int p = 0; p + 1 < g.planes(); ++p) {  // a DAG: plane by plane, in id order
    if (detail::sweepStopped(stop, r)) return out;
    step(label, prev, p * plane, plane, infeasible);
  }
  out.infeasible_edges = infeasible;
  const double goal = label[std::size_t(g.liveIndex(g.goalId()))];
  r.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (goal == inf) {
    r.status = Status::kNoPath;
    r.message =
        "no lattice path can be held: every path meets a segment the vehicle cannot hold "
        "against the current (or a current of no information)";
    return out;
  }
  detail::traceLabelPath(out, g, label, prev);
  out.label = goal;
  return out;
}

/// The plane sweep of planOptimalLabels: fill(label, first, plane, buf) puts the labels every
/// edge out of the plane whose first node is `first` gives its head into buf (by edge offset from
/// the plane's first successor, inf where the tail has no label); the best kept per head.
template <class Fill>
LabelPlanResult sweepLabels(const SearchGraph& g, Fill&& fill, double start_label,
                            const Termination& stop) {
  std::vector<double> buf;
  return sweepPlanes(
      g,
      [&](LargeVector<double>& label, LargeVector<int>& prev, int first, int plane,
          long long& infeasible) {
        fill(label, first, plane, buf);
        keepBestLabels(g, buf, first, plane, label, prev, infeasible);
      },
      start_label, stop);
}

}  // namespace detail

/// The best start–goal path on g for the labels `relax` propagates from `start_label`; status
/// kNoPath when no path has a finite label (or the graph's status when its build was stopped).
/// `stop` is polled once per plane: when it fires the result is kTimedOut / kCancelled without a
/// path (a sweep has no best-so-far path).
template <class Relax>
LabelPlanResult planOptimalLabels(const SearchGraph& g, Relax&& relax, double start_label = 0,
                                  const Termination& stop = {}) {
  return detail::sweepLabels(
      g,
      [&](const LargeVector<double>& label, int first, int plane, std::vector<double>& buf) {
        detail::relaxPlaneEdges(g, relax, label, first, plane, buf);
      },
      start_label, stop);
}

/// The same for labels that add a fixed cost per edge (`cost` by edge index, inf: infeasible):
/// the sweep alone, each edge one addition (the costs priced once, edgeCosts).
inline LabelPlanResult planOptimalOnEdgeCosts(const SearchGraph& g, const LargeVector<double>& cost,
                                              double start_label = 0,
                                              const Termination& stop = {}) {
  assert(cost.size() == std::size_t(g.edgeCount()));
  return detail::sweepLabels(
      g,
      [&](const LargeVector<double>& label, int first, int plane, std::vector<double>& buf) {
        const double inf = std::numeric_limits<double>::infinity();
        const MoveIndex* base = g.successorsBegin(first);
        const std::size_t b0 = g.edgeIndex(base);
        buf.assign(std::size_t(g.successorsEnd(first + plane - 1) - base), inf);
        for (int a = first; a < first + plane; ++a) {
          if (g.liveIndex(a) < 0) continue;
          const double la = label[std::size_t(g.liveIndex(a))];
          if (la == inf) continue;
          for (std::size_t e = g.edgeIndex(g.successorsBegin(a)),
                           end = g.edgeIndex(g.successorsEnd(a));
               e < end; ++e)
            buf[e - b0] = la + cost[e];
        }
      },
      start_label, stop);
}

/// The travel time, energy and ETA of a path (world positions) leaving at `depart_s`, each
/// segment at the objective's water speed (waiting where it cannot be held yet, up to
/// max_wait_s); inf time when a segment cannot be held.
struct PathTravel {
  double time_s = 0;
  double energy_j = 0;
  std::vector<double> eta_s;            ///< seconds after departure at each point (start: 0)
  std::vector<double> wait_s;           ///< waited at each point before leaving it (goal: 0)
  std::vector<double> water_speed_mps;  ///< per segment
  bool feasible = true;
};

/// travelAlong one way: each segment as TravelCost::segmentAs(…, cruise) prices it.
template <class Field>
PathTravel travelAlongAs(const TravelCost<Field>& cost, const std::vector<Vec3>& path,
                         double depart_s, bool cruise) {
  PathTravel out;
  double t = depart_s;
  if (!path.empty()) out.eta_s.push_back(0);
  for (std::size_t n = 1; n < path.size(); ++n) {
    const SegmentCost c = cost.segmentAs(path[n - 1], path[n], t, cruise);
    if (!c.feasible()) {
      out.feasible = false;
      out.time_s = out.energy_j = std::numeric_limits<double>::infinity();
      return out;
    }
    t += c.time_s;
    out.energy_j += c.energy_j;
    out.eta_s.push_back(t - depart_s);
    out.wait_s.push_back(c.wait_s);
    out.water_speed_mps.push_back(c.water_speed_mps);
  }
  if (!path.empty()) out.wait_s.push_back(0);
  out.time_s = t - depart_s;
  return out;
}

/// The travel of a path: each segment as the objective prices it (TravelCost::segment); the
/// energy objective in a time-varying field flies it the cheaper of its two ways (segmentAs).
template <class Field>
PathTravel travelAlong(const TravelCost<Field>& cost, const std::vector<Vec3>& path,
                       double depart_s) {
  PathTravel out = travelAlongAs(cost, path, depart_s, false);
  if (!cost.twoWays()) return out;
  PathTravel fast = travelAlongAs(cost, path, depart_s, true);
  return fast.feasible && !(out.energy_j <= fast.energy_j) ? fast : out;
}

/// The current at every live node of g (by live index) at time t, on the graph's threads.
template <class Field>
LargeVector<Vec3> nodeCurrents(const SearchGraph& g, const Field& field, double t) {
  LargeVector<Vec3> out;
  out.resize(std::size_t(g.liveNodeCount()));  // unwritten: first touched on every thread below
  parallelFor(
      std::size_t(g.nodeCount()), g.options().threads,
      [&](std::size_t n) {
        const int live = g.liveIndex(int(n));
        if (live >= 0) out[std::size_t(live)] = field.velocity(g.position(int(n)), t);
      },
      4096);
  return out;
}

/// A field frozen at time t: every sample at t, steady (the colonies' heuristic of a
/// time-varying field, priceEdges).
template <class Field>
struct FrozenField {
  const Field* field;
  double t;
  Vec3 velocity(const Vec3& p, double) const { return field->velocity(p, t); }
  bool steady() const { return true; }
  CurrentBounds bounds() const {
    CurrentBounds b = field->bounds();
    b.t_lo = -CurrentBounds::kInf;
    b.t_hi = CurrentBounds::kInf;
    return b;
  }
  double maxSpeed() const { return field->maxSpeed(); }
  double cellSize() const { return field->cellSize(); }
};

namespace detail {
template <class Field>
LargeVector<double> priceSteadyEdges(const SearchGraph& g, const TravelCost<Field>& cost,
                                     const Termination& stop);
}  // namespace detail

/// The objective's value (s or J) of every edge of g by edgeIndex, inf where the vehicle cannot
/// hold it, leaving at depart_s: exact in a steady field (the time or energy the exact optimum
/// adds up); a time-varying field is frozen at depart_s (a heuristic for the colonies, not the
/// edge's time). Priced once, plane by plane on the graph's threads, each edge on its own (the
/// same for any thread count); the time objective's nodes' current samples taken once and shared
/// by the edges that meet there. Empty when `stop` fired first.
template <class Field>
LargeVector<double> priceEdges(const SearchGraph& g, const TravelCost<Field>& cost,
                               const Termination& stop = {}) {
  if (cost.field().steady()) return detail::priceSteadyEdges(g, cost, stop);
  const FrozenField<Field> frozen{&cost.field(), cost.options().depart_s};
  VehicleOptions o = cost.options();
  if (o.effective(true) == Objective::kEnergy) o.objective = Objective::kTime;
  return detail::priceSteadyEdges(g, TravelCost<FrozenField<Field>>(frozen, o), stop);
}

namespace detail {

/// priceEdges in a steady field.
template <class Field>
LargeVector<double> priceSteadyEdges(const SearchGraph& g, const TravelCost<Field>& cost,
                                     const Termination& stop) {
  const double depart = cost.options().depart_s;
  LargeVector<double> out(std::size_t(g.edgeCount()), std::numeric_limits<double>::infinity());
  const bool energy = cost.objective() == Objective::kEnergy;
  const LargeVector<Vec3> at = energy ? LargeVector<Vec3>{} : nodeCurrents(g, cost.field(), depart);
  // the live nodes' positions, taken once (a node id's position costs integer divisions)
  std::vector<Vec3> pos(std::size_t(g.liveNodeCount()));
  parallelFor(
      std::size_t(g.nodeCount()), g.options().threads,
      [&](std::size_t n) {
        if (const int live = g.liveIndex(int(n)); live >= 0)
          pos[std::size_t(live)] = g.position(int(n));
      },
      4096);
  const double V = cost.options().speed_mps;
  const int plane = g.nu() * g.nv();
  std::atomic<bool> stopped{false};
  const auto& moves = g.moves();
  parallelFor(
      std::size_t(g.planes()), g.options().threads,
      [&](std::size_t p) {
        if (stopped.load(std::memory_order_relaxed) || (stop() && (stopped = true))) return;
        for (int a = int(p) * plane; a < int(p + 1) * plane; ++a) {
          const auto la = std::size_t(g.liveIndex(a));
          if (g.liveIndex(a) < 0) continue;
          for (const MoveIndex* e = g.successorsBegin(a); e != g.successorsEnd(a); ++e) {
            const auto lb = std::size_t(g.liveIndex(g.target(a, moves[*e])));
            const SegmentCost c =
                energy ? cost.segment(pos[la], pos[lb], depart)
                       : cost.steadyAtSpeed(pos[la], pos[lb], depart, V, at[la], at[lb]);
            out[g.edgeIndex(e)] = cost.value(c);
          }
        }
      },
      4);
  if (stopped) out.clear();
  return out;
}

}  // namespace detail

/// A label of the energy objective in a time-varying field: the vehicle at a node at time t [s]
/// having spent e [J], reached from label prev_label of node prev (-1: the start).
struct EnergyLabel {
  double t = 0;
  double e = 0;
  int prev = -1;
  int prev_label = -1;
};

namespace detail {

/// Inserts c into the Pareto front f (sorted by time ascending, so energy strictly descending):
/// dropped when a label of f is no later and no dearer (a tie: the one in f, inserted earlier,
/// wins), else the labels c dominates (no earlier and no cheaper) are removed.
inline void insertPareto(std::vector<EnergyLabel>& f, const EnergyLabel& c) {
  const auto lo = std::lower_bound(f.begin(), f.end(), c.t,
                                   [](const EnergyLabel& l, double t) { return l.t < t; });
  if (lo != f.begin() && std::prev(lo)->e <= c.e) return;  // an earlier label no dearer
  if (lo != f.end() && lo->t == c.t && lo->e <= c.e) return;
  auto hi = lo;  // the labels from lo no earlier than c: dominated while no cheaper
  while (hi != f.end() && hi->e >= c.e) ++hi;
  f.insert(f.erase(lo, hi), c);
}

/// The cap of a front (time ascending) at k labels: its earliest and its least-energy label and
/// k − 2 spread evenly between them by rank (index ⌊j (n − 1) / (k − 1)⌋, j = 0 .. k − 1); k = 1
/// keeps the least energy alone.
inline void capPareto(std::vector<EnergyLabel>& f, int k) {
  const auto n = static_cast<long long>(f.size());
  if (n <= k) return;
  if (k == 1) {
    f = {f.back()};
    return;
  }
  std::vector<EnergyLabel> kept;
  kept.reserve(std::size_t(k));
  for (long long j = 0; j < k; ++j) kept.push_back(f[std::size_t(j * (n - 1) / (k - 1))]);
  f = std::move(kept);
}

}  // namespace detail

/// The energy objective's optimum on g in a time-varying field (docs/currents.md, "Energy in a
/// time-varying field"): every node keeps a Pareto front of (arrival time, energy) labels, each
/// segment flown at the least-energy speed from the time the label arrives
/// (TravelCost::segment: leastEnergyDeparting, waiting up to max_wait_s where it cannot be held
/// yet). The plane graph is a DAG: plane by plane in id order, a node's front is complete before
/// it is expanded, capped then at vehicle.energy_labels labels (capPareto). Each plane's labels
/// are relaxed on the graph's threads into a buffer and inserted in id order (node, edge, label):
/// the same path for any thread count. `stop` is polled once per plane. The goal's least energy
/// is the result (its label; labels: the energy at each node of the path). Exact when no front
/// is capped and dominance is safe (leaving a node later never costs less energy to the goal on
/// any continuation); else a heuristic whose gap the tests measure against brute force. `cruise`:
/// every segment at cruise speed instead (TravelCost::segmentAs).
template <class Field>
LabelPlanResult planOptimalEnergyLabels(const SearchGraph& g, const TravelCost<Field>& cost,
                                        const Termination& stop = {}, bool cruise = false) {
  const auto t0 = std::chrono::steady_clock::now();
  LabelPlanResult out;
  PlanResult& r = out.plan;
  r.graph_time_s = g.buildTime();
  if (!detail::graphReady(g, r)) return out;
  const auto& moves = g.moves();
  const int K = cost.options().energy_labels;
  std::vector<std::vector<EnergyLabel>> front(std::size_t(g.liveNodeCount()));
  front[std::size_t(g.liveIndex(g.startId()))].push_back({cost.options().depart_s, 0, -1, -1});
  const int plane = g.nu() * g.nv();
  std::vector<std::size_t> offset(std::size_t(plane) + 1);
  std::vector<EnergyLabel> buf;
  long long infeasible = 0;
  for (int p = 0; p + 1 < g.planes(); ++p) {  // a DAG: plane by plane, in id order
    if (detail::sweepStopped(stop, r)) return out;
    const int first = p * plane;
    const auto labelsOf = [&](int a) -> std::vector<EnergyLabel>* {
      return g.liveIndex(a) < 0 ? nullptr : &front[std::size_t(g.liveIndex(a))];
    };
    for (int l = 0; l < plane; ++l) {  // the fronts are complete: capped, then slots counted
      std::vector<EnergyLabel>* f = labelsOf(first + l);
      if (f) detail::capPareto(*f, K);
      offset[std::size_t(l) + 1] =
          offset[std::size_t(l)] +
          (f ? f->size() * std::size_t(g.successorsEnd(first + l) - g.successorsBegin(first + l))
             : 0);
    }
    buf.assign(offset.back(), EnergyLabel{kInf, kInf, -1, -1});
    parallelFor(
        std::size_t(plane), g.options().threads,
        [&](std::size_t l) {
          const int a = first + int(l);
          const std::vector<EnergyLabel>* f = labelsOf(a);
          if (!f || f->empty()) return;
          const Vec3 pa = g.position(a);
          std::size_t slot = offset[l];
          for (const MoveIndex* e = g.successorsBegin(a); e != g.successorsEnd(a); ++e) {
            const Vec3 pb = g.position(g.target(a, moves[*e]));
            for (std::size_t i = 0; i < f->size(); ++i, ++slot) {
              const EnergyLabel& from = (*f)[i];
              const SegmentCost c = cost.segmentAs(pa, pb, from.t, cruise);
              if (c.feasible()) buf[slot] = {from.t + c.time_s, from.e + c.energy_j, a, int(i)};
            }
          }
        },
        16);
    for (int l = 0; l < plane; ++l) {  // in id order: node, edge, label
      const int a = first + l;
      const std::vector<EnergyLabel>* f = labelsOf(a);
      if (!f || f->empty()) continue;
      std::size_t slot = offset[std::size_t(l)];
      for (const MoveIndex* e = g.successorsBegin(a); e != g.successorsEnd(a); ++e) {
        std::vector<EnergyLabel>& to = front[std::size_t(g.liveIndex(g.target(a, moves[*e])))];
        for (std::size_t i = 0; i < f->size(); ++i, ++slot) {
          if (!(buf[slot].e < kInf)) {
            ++infeasible;
            continue;
          }
          detail::insertPareto(to, buf[slot]);
        }
      }
    }
  }
  out.infeasible_edges = infeasible;
  r.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::vector<EnergyLabel>& goal = front[std::size_t(g.liveIndex(g.goalId()))];
  if (goal.empty()) {
    r.status = Status::kNoPath;
    r.message =
        "no lattice path can be held: every path meets a segment the vehicle cannot hold "
        "against the current (or a current of no information)";
    return out;
  }
  std::vector<int> ids;  // from the goal's least energy (the front's last label) back
  for (int n = g.goalId(), i = int(goal.size()) - 1; n != -1;) {
    const EnergyLabel& lab = front[std::size_t(g.liveIndex(n))][std::size_t(i)];
    ids.push_back(n);
    out.labels.push_back(lab.e);
    n = lab.prev, i = lab.prev_label;
  }
  std::reverse(ids.begin(), ids.end());
  std::reverse(out.labels.begin(), out.labels.end());
  detail::setPath(r, g, ids);
  r.status = Status::kSuccess;
  r.history = {r.length_m};
  out.label = goal.back().e;
  return out;
}

/// The exact optimum of the vehicle's objective on g (time, energy; length gives planOptimal's
/// length): labels are arrival times for the time objective (exact for steady fields, and for
/// time-varying ones where edges are FIFO), energies for the energy objective in a steady field
/// (exact), (arrival time, energy) fronts in a time-varying one (planOptimalEnergyLabels: an
/// energy label alone does not say when the vehicle arrives). Leaves at cost.options().depart_s. In
/// a steady field every edge is priced once (priceEdges; `priced` when given: that table, for this
/// cost and graph) and the sweep adds the prices.
template <class Field>
LabelPlanResult planOptimalTravel(const SearchGraph& g, const TravelCost<Field>& cost,
                                  const Termination& stop = {},
                                  const LargeVector<double>* priced = nullptr) {
  const double depart = cost.options().depart_s;
  if (cost.objective() == Objective::kLength)
    return planOptimalLabels(
        g, [&](int a, int b, double l) { return l + g.stepLength(a, b); }, 0, stop);
  if (cost.field().steady()) {
    LargeVector<double> own;
    if (!priced) {
      own = priceEdges(g, cost, stop);
      if (own.empty() && g.edgeCount() > 0) {  // stopped while pricing
        LabelPlanResult out;
        out.plan.graph_time_s = g.buildTime();
        out.plan.status = stop.expired() ? Status::kTimedOut : Status::kCancelled;
        out.plan.message = "the exact optimum was stopped while it priced the edges";
        return out;
      }
      priced = &own;
    }
    return planOptimalOnEdgeCosts(g, *priced, cost.objective() == Objective::kEnergy ? 0 : depart,
                                  stop);
  }
  if (cost.objective() == Objective::kEnergy) {  // time-varying: (time, energy) labels
    // both ways of flying (segmentAs): at the least-energy speeds, and at cruise speed (its
    // fronts keep the earliest arrival: the time optimum's path, so never dearer than that)
    LabelPlanResult r = planOptimalEnergyLabels(g, cost, stop);
    if (r.plan.status == Status::kSuccess || r.plan.status == Status::kNoPath) {
      LabelPlanResult fast = planOptimalEnergyLabels(g, cost, stop, true);
      if (fast.plan.status == Status::kSuccess && !(r.label <= fast.label)) {
        fast.infeasible_edges += r.infeasible_edges;
        r = std::move(fast);
      } else if (fast.plan.status == Status::kSuccess || fast.plan.status == Status::kNoPath) {
        r.infeasible_edges += fast.infeasible_edges;
      }
    }
    if (r.plan.status == Status::kNoPath && cost.options().max_wait_s > 0)
      r.plan.message +=
          "; waiting up to vehicle.max_wait_s = " + detail::str(cost.options().max_wait_s) +
          " s at a node does not help";
    return r;
  }
  // time-varying: arrival-time labels, waiting where an edge cannot be held yet (departing)
  LabelPlanResult r = planOptimalLabels(
      g,
      [&](int a, int b, double t) {
        const SegmentCost c = cost.departing(g.position(a), g.position(b), t);
        return c.feasible() ? t + c.time_s : std::numeric_limits<double>::infinity();
      },
      depart, stop);
  if (r.plan.status == Status::kNoPath) r.plan.message += detail::waitingNote(cost.options());
  return r;
}

}  // namespace iaco3d
