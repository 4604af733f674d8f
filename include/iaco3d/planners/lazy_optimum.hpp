// iaco3d — the exact time optimum on the plane lattice, pricing only the edges that can matter
// (issue 21, the speed target: a steady-current request within 2× the length-only one). Core
// header: standard library and Eigen only.
//
// The plane sweep of planOptimalLabels relaxes every edge out of a plane, and through a current
// each relaxation is a segment's integrated time (about 150 ns, against one addition by length).
// Here each edge first gets a lower bound of its head's label, label(tail) + bound(edge)
// (cost_bounds.hpp: the largest ground speed along the edge in the field's cells around the
// tail), then per head:
//   1. the edge of least bound is priced: its label U is an upper bound of the head's label;
//   2. every other edge whose bound is below U is priced; the rest are not (their true label is
//      above their bound, so at or above U, and strictly above the head's label: bounds are
//      scaled below the integrated times, so none of them could win, nor tie);
//   3. the head's label and predecessor are reduced in id order exactly as planOptimalLabels
//      does (keepBestLabels), the edges not priced carrying the largest finite double.
// So labels, predecessors and the path are those of the full sweep, bit for bit, for any thread
// count (tested); only `infeasible_edges` counts the unholdable edges among those priced (and
// those the bound already shows unholdable), and `priced` says how many were priced.
#pragma once

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <limits>
#include <type_traits>
#include <vector>

#include "iaco3d/core/parallel.hpp"
#include "iaco3d/planners/cost_bounds.hpp"
#include "iaco3d/planners/optimal_cost.hpp"

namespace iaco3d {

namespace detail {

/// The edge bounds of one graph: a GroundSpeedBound over the graph's move directions and the
/// box the moves out of a node span.
template <class Field>
class EdgeBounds {
 public:
  EdgeBounds(const SearchGraph& g, const TravelCost<Field>& cost)
      : g_(&g),
        V_(cost.options().speed_mps),
        tol_(cost.options().time_tolerance),
        reach_(reach(g)),
        lo_(g.lattice().geometry().origin),
        hi_(lo_ + ((g.lattice().geometry().shape - 1).cast<double>() *
                   g.lattice().geometry().spacing.array())
                      .matrix()),
        bound_(cost.field(), directions(g), V_, lo_, hi_, usedMoves(g), g.options().threads) {
    const LatticeGeometry& geo = g.lattice().geometry();
    for (int a = 0; a < 3; ++a)  // each lattice index's cells along each axis, taken once
      for (int i = 0; i < geo.shape[a]; ++i) {
        const double p = geo.origin[a] + i * geo.spacing[a];  // Lattice::position's
        axis_[a].push_back(
            bound_.axisCells(a, std::max(p - reach_[a], lo_[a]), std::min(p + reach_[a], hi_[a])));
      }
  }

  using Cells = typename GroundSpeedBound<Field>::Cells;
  /// The field's cells of every move out of the node `id` of g.
  Cells cellsFrom(int id) const {
    const Index3 n = g_->index(id);
    return bound_.combine(axis_[0][std::size_t(n[0])], axis_[1][std::size_t(n[1])],
                          axis_[2][std::size_t(n[2])]);
  }
  /// A lower bound of the time of move `mi` out of a node whose cells are `c`.
  double of(std::size_t mi, const Cells& c) const {
    return timeBoundOf(g_->moves()[mi].length, bound_.speedMax(mi, c), V_, tol_);
  }

 private:
  /// The moves an edge of g can take: none that leaves the plane across (|du| >= nu) or in
  /// depth (|dv| >= nv), so a lattice of one level tables only the window's in-plane moves.
  static std::vector<bool> usedMoves(const SearchGraph& g) {
    std::vector<bool> used;
    for (const Move& m : g.moves())
      used.push_back(std::abs(m.du) < g.nu() && std::abs(m.dv) < g.nv());
    return used;
  }
  /// The world displacement of every move of g, as a unit vector.
  static std::vector<Vec3> directions(const SearchGraph& g) {
    std::vector<Vec3> out;
    for (const Move& m : g.moves()) out.push_back(displacement(g, m).normalized());
    return out;
  }
  static Vec3 displacement(const SearchGraph& g, const Move& m) {
    const Vec3& s = g.lattice().geometry().spacing;
    const int main = g.axis() == Axis::kX ? 0 : 1;
    Vec3 d = Vec3::Zero();
    d[main] = g.sign() * s[main];
    d[1 - main] = m.du * s[1 - main];
    d[2] = m.dv * s[2];
    return d;
  }
  /// The half-widths of the box that holds every move out of a node.
  static Vec3 reach(const SearchGraph& g) {
    Vec3 r = Vec3::Zero();
    for (const Move& m : g.moves()) r = r.cwiseMax(displacement(g, m).cwiseAbs());
    return r;
  }

  const SearchGraph* g_;
  double V_, tol_;
  Vec3 reach_, lo_, hi_;
  GroundSpeedBound<Field> bound_;
  std::vector<typename GroundSpeedBound<Field>::AxisCells> axis_[3];
};

}  // namespace detail

/// A lower bound of every edge's time (by edgeIndex; inf where the bound shows it cannot be held),
/// at any departure: the colonies' heuristic D on the time (cost_model.hpp priceGraph), where the
/// exact time of every edge is not needed. Plane by plane on the graph's threads (the same for
/// any thread count), polling `stop` before each plane; empty when it fired.
template <class Field>
LargeVector<double> edgeTimeBounds(const SearchGraph& g, const TravelCost<Field>& cost,
                                   const Termination& stop = {}) {
  const detail::EdgeBounds<Field> bounds(g, cost);
  LargeVector<double> out(std::size_t(g.edgeCount()), std::numeric_limits<double>::infinity());
  const int plane = g.nu() * g.nv();
  std::atomic<bool> stopped{false};
  parallelFor(
      std::size_t(g.planes()), g.options().threads,
      [&](std::size_t p) {
        if (stopped.load(std::memory_order_relaxed) || (stop() && (stopped = true))) return;
        for (int a = int(p) * plane; a < int(p + 1) * plane; ++a) {
          if (g.liveIndex(a) < 0) continue;
          const auto cells = bounds.cellsFrom(a);
          for (const MoveIndex* e = g.successorsBegin(a); e != g.successorsEnd(a); ++e)
            out[g.edgeIndex(e)] = bounds.of(*e, cells);
        }
      },
      4);
  if (stopped) out.clear();
  return out;
}

namespace detail {

/// One plane's step of planOptimalLazy (see the top of this file), by chunks of heads on the
/// graph's threads (forHeadChunks): each chunk bounds the edges into its heads, prices what can
/// matter and reduces its heads' labels in id order, so no thread waits for another within the
/// plane. The vectors are kept from plane to plane.
template <class Field, class Relax, class Sample>
class LazyPlaneStep {
 public:
  LazyPlaneStep(const SearchGraph& g, const TravelCost<Field>& cost, Relax& relax, Sample& sample)
      : g_(g), bounds_(g, cost), relax_(relax), sample_(sample) {}

  void operator()(LargeVector<double>& label, LargeVector<int>& prev, int first, int plane,
                  long long& infeasible) {
    const double inf = std::numeric_limits<double>::infinity();
    const MoveIndex* base = g_.successorsBegin(first);
    const auto edges = std::size_t(g_.successorsEnd(first + plane - 1) - base);
    buf_.assign(edges, inf);
    lower_.assign(edges, inf);
    least_.assign(std::size_t(plane), inf);
    leastEdge_.assign(std::size_t(plane), -1);
    leastTail_.assign(std::size_t(plane), -1);
    if (first == 0) sample_(0, plane);  // the first plane's tails
    std::atomic<long long> unholdable{0}, relaxed{0};
    forHeadChunks(
        g_, first, plane,
        [&](int a0, int a1, int h0, int h1) {
          sample_(h0, h1);  // the chunk's heads
          boundEdges(label, base, first + plane, a0, a1, h0, h1);
          const long long n = priceLeast(label, first + plane, h0, h1) +
                              priceBelow(label, base, first + plane, a0, a1, h0, h1);
          relaxed.fetch_add(n, std::memory_order_relaxed);
          unholdable.fetch_add(keepBestInChunk(g_, buf_, base, a0, a1, h0, h1, label, prev),
                               std::memory_order_relaxed);
        },
        64, 2);  // pricing is dear: small chunks pay
    infeasible += unholdable.load();
    priced_ += relaxed.load();
  }
  long long priced() const { return priced_; }

 private:
  double labelOf(const LargeVector<double>& label, int a) const {
    const int live = g_.liveIndex(a);
    return live < 0 ? std::numeric_limits<double>::infinity() : label[std::size_t(live)];
  }
  /// Every edge of the chunk: lower = label(tail) + its time bound, and per head the least.
  void boundEdges(const LargeVector<double>& label, const MoveIndex* base, int next, int a0, int a1,
                  int h0, int h1) {
    int tail = -1;  // the tail whose cells `cells` are
    typename EdgeBounds<Field>::Cells cells{};
    forEdgesIntoChunk(g_, label, a0, a1, h0, h1,
                      [&](int a, double la, const MoveIndex* e, int head) {
                        if (a != tail) cells = bounds_.cellsFrom(a), tail = a;
                        const std::ptrdiff_t at = e - base;
                        const double lb = la + bounds_.of(*e, cells);
                        lower_[std::size_t(at)] = lb;
                        const auto h = std::size_t(head - next);
                        if (lb < least_[h]) least_[h] = lb, leastEdge_[h] = at, leastTail_[h] = a;
                      });
  }
  /// 1: each head's edge of least bound, its label an upper bound of the head's.
  long long priceLeast(const LargeVector<double>& label, int next, int h0, int h1) {
    long long n = 0;
    for (int head = h0; head < h1; ++head) {
      const auto h = std::size_t(head - next);
      if (leastEdge_[h] < 0) continue;
      const int a = leastTail_[h];
      buf_[std::size_t(leastEdge_[h])] = relax_(a, head, labelOf(label, a));
      ++n;
    }
    return n;
  }
  /// 2: the other edges whose bound is below their head's upper bound; the rest are skipped.
  long long priceBelow(const LargeVector<double>& label, const MoveIndex* base, int next, int a0,
                       int a1, int h0, int h1) {
    const double skipped = std::numeric_limits<double>::max();  // not lower, and not unholdable
    long long n = 0;
    forEdgesIntoChunk(g_, label, a0, a1, h0, h1, [&](int a, double la, const MoveIndex* e, int b) {
      const std::ptrdiff_t at = e - base;
      const auto h = std::size_t(b - next);
      if (at == leastEdge_[h]) return;
      const double lb = lower_[std::size_t(at)];
      if (lb == std::numeric_limits<double>::infinity()) return;  // cannot be held: inf, as priced
      if (!(lb < buf_[std::size_t(leastEdge_[h])])) {
        buf_[std::size_t(at)] = skipped;
        return;
      }
      buf_[std::size_t(at)] = relax_(a, b, la);
      ++n;
    });
    return n;
  }

  const SearchGraph& g_;
  const EdgeBounds<Field> bounds_;
  Relax& relax_;
  Sample& sample_;
  std::vector<double> buf_;                ///< per edge of the plane: its label at the head
  std::vector<double> lower_;              ///< per edge of the plane: label(tail) + bound
  std::vector<double> least_;              ///< per head: the least bound, and its edge
  std::vector<std::ptrdiff_t> leastEdge_;  ///< (offset from the plane's first edge; −1: none)
  std::vector<int> leastTail_;
  long long priced_ = 0;
};

}  // namespace detail

/// planOptimalLabels for arrival-time labels that `relax(a, b, t)` propagates (t + the edge's
/// time from a to b leaving at t, waits included; inf where it cannot be held), from
/// `start_label`, relaxing only the edges that can matter (see the top of this file): the same
/// result, bit for bit. `sample(n0, n1)` is called for the nodes [n0, n1) of a plane before any
/// edge into them (or, for the first plane, out of them) is relaxed: what relax reads of them
/// (steady fields: their current). `priced` (when given) counts the relaxations made.
template <class Field, class Relax, class Sample>
LabelPlanResult planOptimalLazy(const SearchGraph& g, const TravelCost<Field>& cost, Relax&& relax,
                                Sample&& sample, double start_label, const Termination& stop = {},
                                long long* priced = nullptr) {
  detail::LazyPlaneStep<Field, std::remove_reference_t<Relax>, std::remove_reference_t<Sample>>
      step(g, cost, relax, sample);
  LabelPlanResult r = detail::sweepPlanes(g, step, start_label, stop);
  if (priced) *priced = step.priced();
  return r;
}

/// The exact time optimum of the vehicle of `cost` on g (planOptimalTravel's, bit for bit: the
/// arrival-time labels from depart_s, waits included) by planOptimalLazy; steady fields price
/// each segment with the nodes' current samples shared, as priceEdges does (sampled plane by
/// plane, two planes kept).
template <class Field>
LabelPlanResult planOptimalTimeLazy(const SearchGraph& g, const TravelCost<Field>& cost,
                                    const Termination& stop = {}, long long* priced = nullptr) {
  assert(cost.objective() == Objective::kTime);
  const double depart = cost.options().depart_s;
  if (!cost.field().steady()) {
    LabelPlanResult r = planOptimalLazy(
        g, cost,
        [&](int a, int b, double t) {
          const SegmentCost c = cost.departing(g.position(a), g.position(b), t);
          return c.feasible() ? t + c.time_s : std::numeric_limits<double>::infinity();
        },
        [](int, int) {}, depart, stop, priced);
    if (r.plan.status == Status::kNoPath) r.plan.message += detail::waitingNote(cost.options());
    return r;
  }
  const int plane = g.nu() * g.nv();
  std::vector<Vec3> at[2] = {std::vector<Vec3>(std::size_t(plane)),
                             std::vector<Vec3>(std::size_t(plane))};  // planes p, p + 1
  const auto currentAt = [&](int n) -> Vec3& {
    return at[(n / plane) & 1][std::size_t(n % plane)];
  };
  const double V = cost.options().speed_mps;
  return planOptimalLazy(
      g, cost,
      [&](int a, int b, double t) {
        const SegmentCost c =
            cost.steadyAtSpeed(g.position(a), g.position(b), depart, V, currentAt(a), currentAt(b));
        return t + cost.value(c);
      },
      [&](int n0, int n1) {
        for (int n = n0; n < n1; ++n)
          if (g.liveIndex(n) >= 0) currentAt(n) = cost.field().velocity(g.position(n), depart);
      },
      depart, stop, priced);
}

/// Travel time against departure time: the objective's exact lattice optimum for each of `count`
/// departures evenly spaced over [from_s, to_s] (one when count = 1), and the best of them.
struct DepartureSweep {
  Objective objective = Objective::kTime;  ///< what `value` is and the best minimises
  std::vector<double> depart_s;            ///< the departures tried
  std::vector<double> travel_time_s;       ///< the optimum's travel time for each (inf: no path)
  std::vector<double> value;  ///< the optimum's objective value for each (s or J; inf: no path)
  double best_depart_s = 0;
  double best_travel_time_s = std::numeric_limits<double>::infinity();
  double best_value = std::numeric_limits<double>::infinity();
  int best_index = -1;   ///< into depart_s (-1: no departure has a path)
  bool stopped = false;  ///< the Termination ended it: the best of the departures done
  std::string message;   ///< a note on how it ran (a steady field, stopped, ...)
  LabelPlanResult best;  ///< the optimum of the best departure
};

namespace detail {

/// The time to fly `path` leaving at t0 (segment by segment, waits included; inf when a segment
/// cannot be held): the travel time of an optimum whose label is not the time.
template <class Field>
double pathTravelTime(const TravelCost<Field>& cost, const std::vector<Vec3>& path, double t0) {
  double t = t0;
  for (std::size_t n = 0; n + 1 < path.size(); ++n) {
    const SegmentCost c = cost.segment(path[n], path[n + 1], t);
    if (!c.feasible()) return std::numeric_limits<double>::infinity();
    t += c.time_s;
  }
  return t - t0;
}

}  // namespace detail

/// The departure sweep of the vehicle's objective (time or energy; auto: time; length is
/// refused: InvalidInput): each departure an exact optimum (planOptimalTravel), so the best is
/// the best of those departures, not between them; the best has the least objective value (the
/// earliest departure of a tie). In a steady field every departure gives the same optimum: the
/// edges are priced once. `stop` is polled by every departure's optimum: when it ends the sweep,
/// `stopped` is set and the best is that of the departures done.
template <class Field>
DepartureSweep sweepDepartures(const SearchGraph& g, const Field& field, VehicleOptions o,
                               double from_s, double to_s, int count,
                               const Termination& stop = {}) {
  if (!(std::isfinite(from_s) && std::isfinite(to_s) && from_s <= to_s) || count < 1 ||
      count > 100000 || (count > 1 && from_s == to_s))
    throw InvalidInput("departure sweep " + detail::str(from_s) + " .. " + detail::str(to_s) +
                       " s in " + detail::str(count) +
                       " departures: allowed a finite window from <= to and 1 .. 100000 "
                       "departures (one for an empty window)");
  const Objective objective = o.effective(true);
  if (objective == Objective::kLength)
    throw InvalidInput(
        "a departure sweep needs objective = time or energy (length does not depend on the "
        "departure): allowed auto, time or energy");
  o.objective = objective;
  DepartureSweep out;
  out.objective = objective;
  LargeVector<double> priced;  // a steady field: the same edge prices for every departure
  if (field.steady()) {
    priced = priceEdges(g, TravelCost<Field>(field, o), stop);
    out.message = "a steady field: every departure gives the same optimum";
  }
  for (int n = 0; n < count; ++n) {
    if (stop() || (field.steady() && priced.empty() && g.edgeCount() > 0)) {
      out.stopped = true;
      break;
    }
    o.depart_s = count == 1 ? from_s : from_s + (to_s - from_s) * n / (count - 1);
    const TravelCost<Field> cost(field, o);
    // a time-varying field on the time: only the edges that can matter (the same optimum)
    LabelPlanResult r = !field.steady() && objective == Objective::kTime
                            ? planOptimalTimeLazy(g, cost, stop)
                            : planOptimalTravel(g, cost, stop, field.steady() ? &priced : nullptr);
    if (r.plan.status == Status::kTimedOut || r.plan.status == Status::kCancelled) {
      out.stopped = true;
      break;
    }
    constexpr double kNone = std::numeric_limits<double>::infinity();
    const double T = !r.plan ? kNone
                     : objective == Objective::kTime
                         ? r.label - o.depart_s
                         : detail::pathTravelTime(cost, r.plan.positions, o.depart_s);
    const double value = !r.plan ? kNone : objective == Objective::kTime ? T : r.label;
    out.depart_s.push_back(o.depart_s);
    out.travel_time_s.push_back(T);
    out.value.push_back(value);
    if (value < out.best_value) {
      out.best_value = value;
      out.best_travel_time_s = T;
      out.best_depart_s = o.depart_s;
      out.best_index = n;
      out.best = std::move(r);
    }
  }
  if (out.stopped)
    out.message = "stopped after " + detail::str(int(out.depart_s.size())) + " of " +
                  detail::str(count) + " departures: the best of those";
  return out;
}

}  // namespace iaco3d
