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

/// Reduces the plane's relaxed edges in id order with a strict "<" (the lowest predecessor id
/// wins a tie): label and prev of every head improved; counts the infeasible (inf) edges.
inline void keepBestLabels(const SearchGraph& g, const std::vector<double>& buf, int first,
                           int plane, LargeVector<double>& label, LargeVector<int>& prev,
                           long long& infeasible) {
  const double inf = std::numeric_limits<double>::infinity();
  const auto& moves = g.moves();
  const MoveIndex* base = g.successorsBegin(first);
  for (int a = first; a < first + plane; ++a) {
    if (g.liveIndex(a) < 0 || label[std::size_t(g.liveIndex(a))] == inf) continue;
    for (const MoveIndex* e = g.successorsBegin(a); e != g.successorsEnd(a); ++e) {
      const double nb = buf[std::size_t(e - base)];
      if (!(nb < inf)) {
        ++infeasible;
        continue;
      }
      const auto b = std::size_t(g.liveIndex(g.target(a, moves[*e])));
      if (nb < label[b]) {
        label[b] = nb;
        prev[b] = a;
      }
    }
  }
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

/// The plane sweep of planOptimalLabels: fill(label, first, plane, buf) puts the labels every
/// edge out of the plane whose first node is `first` gives its head into buf (by edge offset from
/// the plane's first successor, inf where the tail has no label); the best kept per head.
template <class Fill>
LabelPlanResult sweepLabels(const SearchGraph& g, Fill&& fill, double start_label,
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
  std::vector<double> buf;
  long long infeasible = 0;
  for (int p = 0; p + 1 < g.planes(); ++p) {  // a DAG: plane by plane, in id order
    if (stop()) {
      r.status = stop.expired() ? Status::kTimedOut : Status::kCancelled;
      r.message = "the exact optimum was stopped before its sweep reached the goal";
      return out;
    }
    fill(label, p * plane, plane, buf);
    detail::keepBestLabels(g, buf, p * plane, plane, label, prev, infeasible);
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

template <class Field>
PathTravel travelAlong(const TravelCost<Field>& cost, const std::vector<Vec3>& path,
                       double depart_s) {
  PathTravel out;
  double t = depart_s;
  if (!path.empty()) out.eta_s.push_back(0);
  for (std::size_t n = 1; n < path.size(); ++n) {
    const SegmentCost c = cost.segment(path[n - 1], path[n], t);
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

/// The current at every live node of g (by live index) at time t, on the graph's threads.
template <class Field>
std::vector<Vec3> nodeCurrents(const SearchGraph& g, const Field& field, double t) {
  std::vector<Vec3> out(std::size_t(g.liveNodeCount()), Vec3::Zero());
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
  const std::vector<Vec3> at = energy ? std::vector<Vec3>{} : nodeCurrents(g, cost.field(), depart);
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

/// The exact optimum of the vehicle's objective on g (time, energy; length gives planOptimal's
/// length): labels are arrival times for the time objective (exact for steady fields, and for
/// time-varying ones where edges are FIFO), energies for the energy objective (steady fields
/// only: in a time-varying field the energy label alone does not say when the vehicle arrives;
/// refused with InvalidInput). Leaves at cost.options().depart_s. In a steady field every edge
/// is priced once (priceEdges; `priced` when given: that table, for this cost and graph) and the
/// sweep adds the prices.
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
  if (cost.objective() == Objective::kEnergy)
    throw InvalidInput(
        "vehicle.objective = energy needs a steady current field on the "
        "lattice's exact optimum (a time-varying one is not supported yet): "
        "allowed objective = time");
  // time-varying: arrival-time labels, waiting where an edge cannot be held yet (departing)
  LabelPlanResult r = planOptimalLabels(
      g,
      [&](int a, int b, double t) {
        const SegmentCost c = cost.departing(g.position(a), g.position(b), t);
        return c.feasible() ? t + c.time_s : std::numeric_limits<double>::infinity();
      },
      depart, stop);
  if (r.plan.status == Status::kNoPath)
    r.plan.message +=
        cost.options().max_wait_s > 0
            ? "; waiting up to vehicle.max_wait_s = " + detail::str(cost.options().max_wait_s) +
                  " s at a node does not help"
            : "; the vehicle does not wait (vehicle.max_wait_s = 0): waiting for the current "
              "to turn, or another departure, may help";
  return r;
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
    LabelPlanResult r = planOptimalTravel(g, cost, stop, field.steady() ? &priced : nullptr);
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
