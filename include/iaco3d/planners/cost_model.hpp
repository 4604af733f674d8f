// iaco3d — the cost a request plans on (issue 21 items 3–4): without a current field, length
// (every stage as before, bit for bit); with one, the vehicle's objective (time by default, or
// energy) for the exact optimum and the refinement, and what the outcome says about every
// delivered path: travel time, energy and, per point, the ETA, the heading through the water
// (crab angle), the water speed and the ground speed.
//
// Core header: standard library and Eigen only.
#pragma once

#include <atomic>
#include <cmath>
#include <future>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "iaco3d/core/termination.hpp"
#include "iaco3d/maps/currents.hpp"
#include "iaco3d/planners/colony.hpp"
#include "iaco3d/planners/lazy_optimum.hpp"
#include "iaco3d/planners/optimal.hpp"
#include "iaco3d/planners/optimal_cost.hpp"
#include "iaco3d/planners/plan.hpp"
#include "iaco3d/planners/travel_cost.hpp"
#include "iaco3d/refine/cost_refine.hpp"
#include "iaco3d/search/lattice.hpp"

namespace iaco3d {

/// A path through the current, point by point. Point n's heading, water speed and ground speed
/// are those of the segment leaving it, at the point when it leaves (its ETA plus its wait; the
/// last point's: of the segment arriving there, at its ETA).
struct PathMotion {
  bool feasible = false;  ///< every segment can be held
  std::string message;    ///< why not (the first segment that cannot be held)
  Objective objective = Objective::kTime;
  double value = kInf;          ///< the objective's value (s, J or m)
  double travel_time_s = kInf;  ///< [s]
  double energy_j = kInf;       ///< [J]
  double length_m = 0;          ///< [m]
  std::vector<double> eta_s;    ///< seconds after departure at each point (start: 0), arriving
  /// Seconds waited at each point before leaving it (time-varying fields, vehicle.max_wait_s:
  /// the segment leaving it cannot be held before; the goal: 0); the next point's ETA includes it.
  std::vector<double> wait_s;
  /// The heading through the water minus the track's heading, horizontally [deg], positive
  /// counter-clockwise (the vehicle points to the left of its track); 0 on a vertical segment.
  std::vector<double> crab_deg;
  std::vector<double> water_speed_mps;   ///< speed through the water [m/s]
  std::vector<double> ground_speed_mps;  ///< speed along the track [m/s]
};

namespace detail {

/// The crab angle [deg] of water heading h against the track direction d, horizontally.
inline double crabDeg(const Vec3& d, const Vec3& h) {
  const double cross = d.x() * h.y() - d.y() * h.x(), dot = d.x() * h.x() + d.y() * h.y();
  return std::hypot(d.x(), d.y()) > 0 ? std::atan2(cross, dot) * 180 / kPi : 0.0;
}

/// Heading, water and ground speed at p (time t) holding direction `delta` at water speed v.
template <class Field>
void motionAt(const TravelCost<Field>& cost, const Vec3& p, double t, const Vec3& delta, double v,
              PathMotion& m) {
  Vec3 c = cost.field().velocity(p, t);
  if (!knownCurrent(c) && cost.options().unknown_current == UnknownCurrent::kZero) c = Vec3::Zero();
  const double L = delta.norm();
  double s = 0, crab = 0;
  if (L > 0) {
    const Vec3 d = delta / L;
    s = groundSpeed(c, d, v);
    crab = std::isfinite(s) ? crabDeg(d, waterHeading(c, d, s, v)) : std::nan("");
  }
  m.crab_deg.push_back(crab);
  m.water_speed_mps.push_back(v);
  m.ground_speed_mps.push_back(s);
}

}  // namespace detail

namespace detail {
/// motionAlong one way: each segment as TravelCost::segmentAs(…, cruise) prices it.
template <class Field>
PathMotion motionAlongAs(const TravelCost<Field>& cost, const std::vector<Vec3>& path,
                         bool cruise) {
  PathMotion m;
  m.objective = cost.objective();
  m.length_m = polylineLength(path);
  const double depart = cost.options().depart_s;
  double t = depart, energy = 0;
  for (std::size_t n = 0; n < path.size(); ++n) {
    m.eta_s.push_back(t - depart);
    if (n + 1 == path.size()) {  // the goal: the segment arriving there
      m.wait_s.push_back(0);
      if (n == 0) break;
      detail::motionAt(cost, path[n], t, path[n] - path[n - 1], m.water_speed_mps.back(), m);
      break;
    }
    const SegmentCost c = cost.segmentAs(path[n], path[n + 1], t, cruise);
    if (!c.feasible()) {
      m.message = "segment " + detail::str(n) + ", " + detail::str(path[n]) + " -> " +
                  detail::str(path[n + 1]) + ", cannot be held: " + toString(c.fault);
      if (cost.options().max_wait_s > 0 && !cost.field().steady())
        m.message += " (waiting up to " + detail::str(cost.options().max_wait_s) + " s)";
      return m;
    }
    m.wait_s.push_back(c.wait_s);  // leaves at t + wait: heading and speeds then
    detail::motionAt(cost, path[n], t + c.wait_s, path[n + 1] - path[n], c.water_speed_mps, m);
    t += c.time_s;
    energy += c.energy_j;
  }
  m.feasible = true;
  m.travel_time_s = t - depart;
  m.energy_j = energy;
  m.value = m.objective == Objective::kEnergy ? m.energy_j
            : m.objective == Objective::kTime ? m.travel_time_s
                                              : m.length_m;
  return m;
}
}  // namespace detail

/// The motion along `path` leaving at cost.options().depart_s, each segment at the objective's
/// water speed (cruise speed for time and length, the least-energy speed for energy); the energy
/// objective in a time-varying field flies it the cheaper of its two ways (TravelCost::segmentAs:
/// all at the least-energy speeds, or all at cruise speed).
template <class Field>
PathMotion motionAlong(const TravelCost<Field>& cost, const std::vector<Vec3>& path) {
  PathMotion m = detail::motionAlongAs(cost, path, false);
  if (!cost.twoWays()) return m;
  PathMotion fast = detail::motionAlongAs(cost, path, true);
  return fast.feasible && !(m.feasible && m.energy_j <= fast.energy_j) ? fast : m;
}

/// What a request through a current says beside its runs: the exact optimum of the objective on
/// the lattice and the shortest lattice path, both through the current ("time saved").
struct CurrentsOutcome {
  Objective objective = Objective::kTime;
  double depart_s = 0;
  double max_current_mps = 0;  ///< the field's largest speed [m/s]
  /// The objective's exact optimum on the plane lattice (o.optimum's path); along a global
  /// route the legs' optima on the objective chained (RouteSummary::optimum_value); not computed
  /// (not feasible) for the length objective: `message` says why.
  PathMotion optimum;
  PathMotion shortest;  ///< the shortest lattice path (length optimum) through the current
  long long infeasible_edges = 0;  ///< lattice edges the vehicle cannot hold (the optimum's sweep;
                                   ///< on the time without colonies: among those it priced)
  long long edges_priced = 0;      ///< edges the optimum priced (planOptimalTimeLazy: not all)
  bool unholdable = false;         ///< the vehicle can hold no lattice path (the optimum's kNoPath)
  std::string message;
  /// Issue 21 item 3: where the delivered paths come from: "lattice" (the plane lattice's runs)
  /// or "route" (the 26-connected route on the objective, refined: when it beats the plane
  /// lattice's runs, or when no plane lattice joins the ends).
  std::string planned_on = "lattice";
  /// The 26-connected route on the objective (planners/cost_route.hpp), refined on it, through
  /// the current: the request's other candidate (not feasible when it was not planned or failed;
  /// `route_message` says why). route_raw_value: the A* route's own value (s or J).
  PathMotion route;
  double route_raw_value = kInf;
  long long route_expanded = 0;  ///< nodes the route search expanded
  std::string route_message;
  /// The departure sweep (vehicle.depart_window_s > 0): each departure's exact optimum on the
  /// plane lattice and the best, at which the request ran (depart_s); nullopt without a window.
  /// A steady field, or a request along the global route, is planned once at vehicle.depart_s:
  /// one departure, `message` says why.
  std::optional<DepartureSweep> sweep;
};

/// The cost a request plans on. Without a field: length, every stage as without currents.
class RequestCost {
 public:
  RequestCost() = default;
  /// The field (may be null: still water) and the vehicle; throws InvalidInput for bad vehicle
  /// options. The energy objective in a time-varying field plans on (time, energy) labels
  /// (planOptimalEnergyLabels).
  RequestCost(std::shared_ptr<const GridCurrents> field, const VehicleOptions& vehicle)
      : field_(std::move(field)) {
    if (!field_) return;
    travel_.emplace(*field_, vehicle);
  }

  bool hasField() const { return bool(field_); }
  /// A departure sweep is asked for: a field, an objective other than length, a window.
  bool sweeps() const { return onObjective() && travel_->options().depart_window_s > 0; }
  /// The same cost leaving at `depart_s` (the departure sweep's best).
  void departAt(double depart_s) {
    VehicleOptions v = travel_->options();
    v.depart_s = depart_s;
    travel_.emplace(*field_, v);
  }
  /// A field and an objective other than length: the optimum and the refinement plan on it.
  bool onObjective() const { return travel_ && travel_->objective() != Objective::kLength; }
  const TravelCost<GridCurrents>& travel() const { return *travel_; }

  /// Throws InvalidInput when the lattice (or the departure, or the departure sweep's window)
  /// reaches beyond the field and the field's outside is kError (requireCurrentCoverage).
  void requireCoverage(const Lattice& lattice) const {
    if (!field_) return;
    const LatticeGeometry& g = lattice.geometry();
    const Vec3 hi = g.origin + ((g.shape - 1).cast<double>() * g.spacing.array()).matrix();
    const VehicleOptions& v = travel_->options();
    const double t = v.depart_s, end = sweeps() ? t + v.depart_window_s : t;
    const CurrentBounds b = field_->bounds();
    if (end > t && field_->outside() == CurrentsOutside::kError && b.containsTime(t) &&
        !b.containsTime(end))
      throw InvalidInput("vehicle.depart_window_s = " + detail::str(v.depart_window_s) +
                         " s after vehicle.depart_s = " + detail::str(t) + " s ends at " +
                         detail::str(end) + " s, beyond the current field's time axis " +
                         detail::str(b.t_lo) + " .. " + detail::str(b.t_hi) +
                         " s: allowed depart_window_s <= " + detail::str(b.t_hi - t) +
                         ", or currents_outside = zero");
    requireCurrentCoverage(*field_, g.origin, hi, t, end, field_->outside());
  }

  /// The summary's frame before any path: objective, departure, the field's largest speed.
  CurrentsOutcome outcome() const {
    CurrentsOutcome c;
    c.objective = travel_->objective();
    c.depart_s = travel_->options().depart_s;
    c.max_current_mps = field_->maxSpeed();
    return c;
  }

 private:
  std::shared_ptr<const GridCurrents> field_;
  std::optional<TravelCost<GridCurrents>> travel_;
};

/// The still-water metres of one unit of the objective: 1 / speed_mps for time (s), or for
/// energy (J) the still-water energy per metre at cruise speed, (H + k V³) / V, inverted — so a
/// path's time or energy over it is in the paper's length units (eq. 1–4, 14–15 keep their scale).
inline double stillWaterMetresPerUnit(const VehicleOptions& v, Objective objective) {
  const double V = v.speed_mps;
  return objective == Objective::kEnergy ? V / (v.hotel_power_w + v.drag_coefficient * V * V * V)
                                         : V;
}

/// Issue 21 item 3, the colonies' D (eq. 2) on the objective: −w_distance · ln D per edge, D the
/// edge's price (priceEdges) in still-water metres; an edge the vehicle cannot hold gets D =
/// kUnholdableD × its length (finite: an ant at a node whose every edge is unholdable still
/// moves, its path scored inf by the fitness). Q (eq. 4) stays the distance to the goal: its
/// objective's counterpart, the lower bound of the time to the goal distance / (V + |c|max) in
/// still-water metres, is a constant multiple of it, which the roulette's normalisation cancels.
inline LargeVector<double> edgeLogHeuristic(const SearchGraph& g, const LargeVector<double>& price,
                                            double metresPerUnit) {
  constexpr double kUnholdableD = 1e6;
  const double w = g.options().w_distance;
  LargeVector<double> out(price.size(), 0.0);
  const auto& moves = g.moves();
  parallelFor(
      std::size_t(g.nodeCount()), g.options().threads,
      [&](std::size_t a) {
        if (g.liveIndex(int(a)) < 0) return;
        for (const MoveIndex* e = g.successorsBegin(int(a)); e != g.successorsEnd(int(a)); ++e) {
          const std::size_t i = g.edgeIndex(e);
          const double D = price[i] < kInf ? std::max(price[i] * metresPerUnit, 1e-9)
                                           : kUnholdableD * moves[*e].length;
          out[i] = -w * std::log(D);
        }
      },
      4096);
  return out;
}

/// Issue 21: the edges' values the stages read. On the time objective the exact optimum prices
/// only the edges that can matter itself (planOptimalTimeLazy), and the colonies' D is each
/// edge's time bound (edgeTimeBounds: a lower bound at any departure, within a few per cent of
/// the time where the field is smooth on the scale of a cell; a heuristic, the fitness stays the
/// true travel time). On energy every edge is priced once (priceEdges): through a steady field
/// the exact optimum's edge costs (g.edgeCosts()), and when colonies run their D
/// (g.edgeLogHeuristic(); a time-varying field frozen at depart_s, on the time). Nothing without
/// a field or for the length objective.
inline void priceGraph(SearchGraph& g, const RequestCost& cost, bool colonies,
                       const Termination& until) {
  if (!cost.onObjective()) return;
  const TravelCost<GridCurrents>& travel = cost.travel();
  const bool steady = travel.field().steady();
  // the exact optimum on the time prices only the edges that can matter (planOptimalTimeLazy)
  if (!colonies && (!steady || travel.objective() == Objective::kTime)) return;
  if (travel.objective() == Objective::kTime) {  // D: a lower bound of each edge's time
    LargeVector<double> bound = edgeTimeBounds(g, travel, until);
    if (!bound.empty())
      g.setEdgeLogHeuristic(
          edgeLogHeuristic(g, bound, stillWaterMetresPerUnit(travel.options(), Objective::kTime)));
    return;
  }
  LargeVector<double> price = priceEdges(g, travel, until);
  if (price.empty()) return;  // stopped: the stages stop too
  const Objective unit = steady ? travel.objective() : Objective::kTime;
  if (colonies)
    g.setEdgeLogHeuristic(
        edgeLogHeuristic(g, price, stillWaterMetresPerUnit(travel.options(), unit)));
  if (steady) g.setEdgeCosts(std::move(price));
}

/// The request's exact optimum on the objective (planOptimalTravel on the graph's edge costs when
/// priced, polled by `until`), with the shortest lattice path through the current in `out`.
/// kNoPath naming the current when no lattice path can be held.
inline PlanResult planCostOptimum(const SearchGraph& g, const RequestCost& cost,
                                  const Termination& until, CurrentsOutcome& out) {
  // the shortest lattice path ("time saved"), on a thread of its own beside the optimum when
  // the graph has two threads: it polls the deadline and a flag raised when the request is
  // cancelled (the request's predicate need not be thread safe), else `until` after it
  std::atomic<bool> abandon{false};
  const bool beside = resolveThreads(g.options().threads) > 1;
  std::future<PlanResult> shortestBeside;
  if (beside)
    shortestBeside = std::async(std::launch::async, [&g, t = until.withStop([&abandon] {
                                  return abandon.load();
                                })] { return planOptimal(g, t); });
  const bool priced = !g.edgeCosts().empty() && cost.travel().field().steady();
  long long relaxed = g.edgeCount();
  LabelPlanResult best =
      priced || cost.travel().objective() != Objective::kTime
          ? planOptimalTravel(g, cost.travel(), until, priced ? &g.edgeCosts() : nullptr)
          : planOptimalTimeLazy(g, cost.travel(), until, &relaxed);
  out.infeasible_edges = best.infeasible_edges;
  out.edges_priced = relaxed;
  out.unholdable = best.plan.status == Status::kNoPath;
  if (best.plan) out.optimum = motionAlong(cost.travel(), best.plan.positions);
  if (beside && until.cancelled()) abandon = true;
  const PlanResult shortest = beside ? shortestBeside.get() : planOptimal(g, until);
  if (shortest) out.shortest = motionAlong(cost.travel(), shortest.positions);
  return std::move(best.plan);
}

/// Issue 21 item 3, the departure sweep (vehicle.depart_window_s > 0, a time-varying field):
/// the exact optimum on g for each of vehicle.depart_count departures over the window
/// (sweepDepartures, polled by `until`), recorded in out.sweep; `cost` then leaves at the best
/// departure (the one of least objective value; when none has a path, at vehicle.depart_s), and
/// every later stage plans there. A steady field is left to finishSweep (one departure).
inline void chooseDeparture(const SearchGraph& g, RequestCost& cost, const Termination& until,
                            CurrentsOutcome& out) {
  if (!cost.sweeps() || cost.travel().field().steady()) return;
  const VehicleOptions& v = cost.travel().options();
  DepartureSweep s = sweepDepartures(g, cost.travel().field(), v, v.depart_s,
                                     v.depart_s + v.depart_window_s, v.depart_count, until);
  if (s.best_index >= 0) cost.departAt(s.best_depart_s);
  if (s.best_index < 0 && !s.stopped)
    s.message = "no departure of the window has a lattice path the vehicle can hold";
  out.depart_s = cost.travel().options().depart_s;
  out.sweep = std::move(s);
}

/// Issue 21 item 3: a sweep asked for but not run (a steady field: every departure gives the
/// same optimum; a request along the global route; a request that ended before it: a bad end,
/// the graph stopped) is reported as the one departure planned, vehicle.depart_s, with the
/// optimum's value and why.
inline void finishSweep(const RequestCost& cost, bool alongRoute, CurrentsOutcome& c) {
  if (!cost.sweeps() || c.sweep) return;
  DepartureSweep s;
  s.objective = c.objective;
  s.depart_s = {c.depart_s};
  s.travel_time_s = {c.optimum.feasible ? c.optimum.travel_time_s : kInf};
  s.value = {c.optimum.feasible ? c.optimum.value : kInf};
  s.best_depart_s = c.depart_s;
  s.best_travel_time_s = s.travel_time_s[0];
  s.best_value = s.value[0];
  s.best_index = c.optimum.feasible ? 0 : -1;
  s.message = cost.travel().field().steady()
                  ? "a steady field: every departure gives the same optimum, planned once at "
                    "vehicle.depart_s"
              : alongRoute ? "along the global route the departures are not swept: planned at "
                             "vehicle.depart_s"
                           : "not swept: the request ended before the sweep (its status says why)";
  c.sweep = std::move(s);
}

/// Issue 21 item 2, the colonies' fitness on the objective: an ant path's travel time (energy)
/// through the current, in still-water metres — time × speed_mps, or energy over the still-water
/// energy per metre at cruise speed, (H + k V³) / V — so that the deposits (Q / f, eq. 14–15)
/// keep their scale and rank paths by the objective; inf when a segment cannot be held. The same
/// path always gives the same value (the colony caches it). `graph` and `cost` must outlive it.
template <class Field>
FitnessFunction travelFitness(const SearchGraph& graph, const TravelCost<Field>& cost) {
  const double perMetre = 1 / stillWaterMetresPerUnit(cost.options(), cost.objective());
  return [&graph, &cost, perMetre](const std::vector<int>& ids) {
    std::vector<Vec3> positions;
    positions.reserve(ids.size());
    for (int id : ids) positions.push_back(graph.position(id));
    FitnessValue f;
    f.length_m = detail::CostLabels<Field>(cost).value(positions) / perMetre;
    return f;
  };
}

/// The colony options of a run on the objective: every ant's path scored by travelFitness (the
/// refined-fitness machinery of issue 12 with the objective for the score).
inline PlannerOptions onObjective(PlannerOptions one) {
  one.colony.fitness = Fitness::kRefined;
  one.colony.fitness_ants = one.colony.ants;
  return one;
}

}  // namespace iaco3d
