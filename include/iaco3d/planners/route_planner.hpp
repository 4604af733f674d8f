// iaco3d — the paper's method along a global route, for topologies one axis-aligned plane
// lattice cannot represent (a goal behind the start's basin wall, a far gap, a fjord arm).
//
//   1. the global route: exact 26-connected A* on the map's lattice (search/route.hpp) — finds a
//      path whenever one exists on that lattice; its length is the route optimum;
//   2. any-angle waypoints: string pulling of the A* path with the map's isSegmentFree;
//   3. legs: consecutive waypoints are merged greedily while one plane lattice, with planes
//      perpendicular to the merged piece's chord, still joins its ends (the exact DP on that leg
//      lattice reaches the end); a piece no leg lattice joins is kept as its free straight segment;
//   4. per leg: SearchGraph (S and the heuristic of eq. 1–4 in the leg's frame), the exact DP and
//      the chosen planner (IACO / ACO / DP); the legs' paths are chained at the junctions.
//
// Exact: the A* route (shortest on the 26-connected lattice graph) and each leg's DP (shortest
// on its leg lattice between its junctions).
//
// Through a current, on the time or energy objective (issue 21; the RoutePlan's TravelCost): the
// A* route is the objective's (planners/cost_route.hpp: exact time- or energy-optimal on the
// 26-connected graph, and the request's exact optimum there), the string pulling keeps a straight
// segment only where it is no slower than the route (stringPullOnCost), and the shortest route by
// length is found beside it (the "time saved" reference). The legs are laid out by length (the
// greedy merge asks the length DP whether a leg lattice joins its ends), then each leg lattice is
// planned on the objective (planners/leg_cost.hpp: the current seen in the leg's frame): its edges
// priced (steady fields), its exact optimum by planOptimalTravel, its colonies scored by the
// travel time (energy) with the D term from the priced edges, as on the plane lattice. The legs
// are planned in order, each leaving at the time the chained path so far arrives at its first
// junction (a time-varying field); a straight leg is its segment's time (energy) from then.
// Exact: each leg's optimum on its own leg lattice between its junctions, from its departure; so
// (FIFO edges) the chained optima are the best path through those junctions. Heuristic: where
// the junctions are (string pulling and the greedy merge), so the sum of the legs' optima is the
// exact optimum over the chained legs, not over every possible chain (a path that crosses a leg's
// end plane elsewhere than at the junction is not searched).
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "iaco3d/core/termination.hpp"
#include "iaco3d/planners/cost_route.hpp"
#include "iaco3d/planners/leg_cost.hpp"
#include "iaco3d/planners/plan.hpp"
#include "iaco3d/refine/refine.hpp"
#include "iaco3d/search/leg_lattice.hpp"
#include "iaco3d/search/route.hpp"

namespace iaco3d {

/// One leg of a route.
struct RouteLeg {
  /// true: planned on its own plane lattice; false: kept as the free straight segment between
  /// its junctions (no plane lattice joins them).
  bool plane_lattice = false;
  Vec3 from = Vec3::Zero(), to = Vec3::Zero();  ///< junctions [m]
  Vec3 direction = Vec3::UnitX();  ///< unit horizontal normal of the leg's planes (x, y, 0)
  Index3 shape = Index3::Zero();   ///< leg lattice (planes, nodes across, levels); 0 if straight
  double optimum_m = 0;            ///< exact shortest path on the leg lattice [m]
  /// Issue 21, on a current's objective: the leg's exact optimum's value (s or J) on its leg
  /// lattice (a straight leg: its segment's), leaving at depart_s; inf when it cannot be held.
  double optimum_value = std::numeric_limits<double>::infinity();
  double depart_s = 0;  ///< on a current's objective: when the chained optimum leaves the leg [s]
  double length_m = 0;  ///< the delivered path of this leg [m]
  Status status = Status::kSuccess;  ///< the leg planner's status
  int iterations = 0;                ///< colony iterations run on this leg
  std::size_t first = 0, last = 0;   ///< its points in RouteResult::positions (inclusive)
};

/// What planAlongRoute returns.
struct RouteResult {
  Status status = Status::kNoPath;
  std::string message;          ///< why there is no path (with the component diagnostic)
  std::vector<Vec3> positions;  ///< the chained raw path [m], start first, goal last
  double length_m = std::numeric_limits<double>::infinity();  ///< its length [m]
  std::vector<RouteLeg> legs;
  GlobalRoute route;  ///< the A* route (route.length_m: the route optimum)
  double optimum_length_m = std::numeric_limits<double>::infinity();  ///< Σ legs' optima [m]
  double time_s = 0;                                                  ///< whole call [s]

  explicit operator bool() const { return !positions.empty(); }
};

/// What a request planned along the route reports beside its runs: the A* route (its length is
/// the route optimum, exact on the 26-connected lattice graph), the legs as laid out, and the
/// exact optimum over the chained legs.
struct RouteSummary {
  GlobalRoute route;
  std::vector<RouteLeg> legs;
  double optimum_length_m = std::numeric_limits<double>::infinity();
  double build_time_s = 0;  ///< route search + leg lattices and graphs [s]
  /// Issue 21: with the route on a current's objective (`route` is then the time- or
  /// energy-optimal one), the shortest route by length; empty otherwise.
  GlobalRoute shortest;
  /// Issue 21, on a current's objective: Σ of the legs' optima's values (s or J; the chained
  /// optimum's travel time or energy, each leg leaving when the one before arrives); inf else.
  double optimum_value = std::numeric_limits<double>::infinity();
};

namespace detail {

/// A leg lattice with its graph (the graph points into the lattice, hence the indirection).
struct LegPlan {
  LegLayout layout;
  std::unique_ptr<Lattice> lattice;
  std::unique_ptr<SearchGraph> graph;
};

/// True when the waypoints way[i..j] advance monotonically along the chord way[i] → way[j]:
/// a plane lattice only advances, so a piece that turns back is not worth a graph.
inline bool advancesAlongChord(const std::vector<Vec3>& pts, const std::vector<int>& way, int i,
                               int j) {
  const Vec3 a = pts[std::size_t(way[i])], b = pts[std::size_t(way[j])];
  const Eigen::Vector2d h(b.x() - a.x(), b.y() - a.y());
  double prev = 0;
  for (int w = i + 1; w <= j; ++w) {
    const Vec3& p = pts[std::size_t(way[w])];
    const double s = h.dot(Eigen::Vector2d(p.x() - a.x(), p.y() - a.y()));
    if (s < prev) return false;
    prev = s;
  }
  return prev > 0;
}

/// The leg lattice of route points [first, last] of `pts`, or null when it cannot join them or
/// `stop` fired while its lattice or graph was built (polled once per lattice row and per plane).
template <class Map>
std::unique_ptr<LegPlan> tryLeg(const Map& map, const Lattice& world, const std::vector<Vec3>& pts,
                                int first, int last, const SearchOptions& search,
                                const Termination& stop) {
  const LatticeGeometry& wg = world.geometry();
  const double step = std::min(wg.spacing.x(), wg.spacing.y());
  const Vec3 a = pts[std::size_t(first)], b = pts[std::size_t(last)];
  const std::vector<Vec3> piece(pts.begin() + first, pts.begin() + last + 1);
  constexpr int kMaxHalfWidth = 200;  // nodes across; wider pieces are split into more legs
  const int margin = std::max(2, search.window_lateral);
  const int half = int(std::ceil(corridorHalfWidth(a, b, piece) / step)) + margin;
  if (half > kMaxHalfWidth) return nullptr;
  auto leg = std::make_unique<LegPlan>();
  if (!layoutLeg(a, b, step, half, wg, leg->layout)) return nullptr;
  const FramedMap<Map> local(map, leg->layout.frame);
  SharedPoll poll(stop);
  leg->lattice = std::make_unique<Lattice>(Lattice::fromMap(local, leg->layout.geometry, 0, &poll));
  if (poll.fired()) return nullptr;
  if (!leg->lattice->feasible(leg->layout.start) || !leg->lattice->feasible(leg->layout.goal))
    return nullptr;
  leg->graph = std::make_unique<SearchGraph>(*leg->lattice, local, leg->layout.start,
                                             leg->layout.goal, search, stop);
  if (!leg->graph->reachable()) return nullptr;  // no leg path, or the build was stopped
  return leg;
}

/// Runs the chosen planner on one leg graph, stopping when `stop` fires.
/// `fitness` (issue 21, may be empty): every ant's path scored by it (travelFitness: the leg's
/// travel time or energy) instead of its length.
inline PlanResult planLeg(const SearchGraph& graph, const PlannerOptions& opts,
                          const Termination& stop, std::uint64_t seed,
                          const IterationCallback& onIteration,
                          const FitnessFunction& fitness = {}) {
  PlannerOptions o = fitness ? onObjective(opts) : opts;
  o.colony.seed = seed;
  if (!fitness)
    o.colony.fitness = Fitness::kLattice;  // a leg alone has no refined length of the whole route
  return plan(graph, o, stop, onIteration, fitness);
}

/// Appends a leg's points to the chained path (its first point is the previous leg's last).
inline void appendLeg(RouteResult& out, RouteLeg& leg, const std::vector<Vec3>& pts) {
  if (out.positions.empty()) out.positions.push_back(pts.front());
  leg.first = out.positions.size() - 1;
  for (std::size_t n = 1; n < pts.size(); ++n) out.positions.push_back(pts[n]);
  leg.last = out.positions.size() - 1;
  leg.length_m = polylineLength(pts);
}

/// The straight leg a → b (a free segment of the string-pulled route).
inline RouteLeg straightLeg(const Vec3& a, const Vec3& b) {
  RouteLeg leg;
  leg.from = a;
  leg.to = b;
  const Eigen::Vector2d h(b.x() - a.x(), b.y() - a.y());
  if (h.norm() > 0) leg.direction = Vec3(h.x(), h.y(), 0) / h.norm();
  leg.optimum_m = (b - a).norm();
  return leg;
}

/// The leg planned on its own lattice: world positions with the junctions exact.
template <class Map>
std::vector<Vec3> legPath(const Map& map, const LegPlan& lp, const PlanResult& r, const Vec3& a,
                          const Vec3& b, bool edgeCheck) {
  std::vector<Vec3> pts;
  for (const Vec3& p : r.positions) pts.push_back(lp.layout.frame.toWorld(p));
  pts.front() = a;  // the same node, up to rounding of the frame
  pts.back() = b;
  if (edgeCheck)
    for (std::size_t n = 1; n < pts.size(); ++n)
      if (!map.isSegmentFree(pts[n - 1], pts[n])) return {};  // re-checked in the world
  return pts;
}

}  // namespace detail

/// The prepared route of one request: the A* route, its legs and their graphs and exact optima,
/// built once; run() then plans the legs with a planner and a seed (the CLI's --runs reuse it,
/// as they reuse one SearchGraph on the plane lattice).
template <class Map>
class RoutePlan {
 public:
  /// Finds the route and lays out its legs. Status kNoPath with the component diagnostic when no
  /// collision-free lattice path exists; kTimedOut / kCancelled when `stop` fires first (before
  /// the route: no path; during the legs: the remaining pieces stay straight).
  /// `travel` (issue 21, may be null; it must outlive the plan): the current and vehicle whose
  /// objective the route is found on (time or energy; length or null: by length).
  /// @throw InvalidInput for infeasible or out-of-lattice endpoints, start == goal, or invalid
  ///        options.
  RoutePlan(const Map& map, const Lattice& lattice, const Index3& start, const Index3& goal,
            const PlannerOptions& opts, const Termination& stop = Termination(),
            const TravelCost<GridCurrents>* travel = nullptr)
      : map_(&map),
        edgeCheck_(opts.search.edge_check),
        travel_(travel && travel->objective() != Objective::kLength ? travel : nullptr) {
    const auto t0 = std::chrono::steady_clock::now();
    PlannerOptions po = opts;
    po.validate();
    if ((start == goal).all())
      throw InvalidInput("start and goal are the same lattice node " + detail::str(start) +
                         ": there is nothing to plan");
    if (travel_) {  // issue 21: on the objective, and the shortest beside it
      route_ = findRouteOnCost(lattice, map, start, goal, *travel_, po.search.edge_check, stop,
                               po.search.max_edge_checks);
      if (route_)
        shortest_ = findRoute(lattice, map, start, goal, po.search.edge_check, stop,
                              po.search.max_edge_checks);
    } else {
      route_ = findRoute(lattice, map, start, goal, po.search.edge_check, stop,
                         po.search.max_edge_checks);
    }
    status_ = route_.status;
    message_ = route_.message;
    if (route_) layOutLegs(lattice, po.search, stop);
    if (route_ && travel_) planLegsOnCost(!plannerEntry(po.algorithm).exact, stop);
    time_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  /// True when a path exists (the route was found).
  bool reachable() const { return bool(route_); }
  Status status() const { return status_; }
  const std::string& message() const { return message_; }
  const GlobalRoute& route() const { return route_; }
  /// Issue 21: true when the route is on a current's time or energy objective.
  bool onCost() const { return travel_ != nullptr; }
  /// The exact optimum over the chained legs: Σ of each leg's DP optimum [m].
  double optimumLength() const { return optimum_; }
  /// Issue 21, on the objective: Σ of each leg's optimum's value (s or J); inf by length.
  double optimumValue() const { return optimumValue_; }
  /// Leg l's graph, in its own frame (null for a straight leg); on the objective its edges
  /// priced (steady fields).
  const SearchGraph* legGraph(std::size_t l) const {
    return legs_[l].plan ? legs_[l].plan->graph.get() : nullptr;
  }
  /// Leg l's frame (null for a straight leg).
  const LegFrame* legFrame(std::size_t l) const {
    return legs_[l].plan ? &legs_[l].plan->layout.frame : nullptr;
  }
  std::size_t legCount() const { return legs_.size(); }
  /// Seconds spent on the route and the legs' lattices and graphs.
  double buildTime() const { return time_s_; }
  /// The route, the legs as laid out and the chained optimum.
  RouteSummary summary() const {
    return {route_, legs(), optimum_, time_s_, shortest_, optimumValue_};
  }
  /// The legs as laid out (junctions, lattice shapes, exact optima; no planner run yet).
  std::vector<RouteLeg> legs() const {
    std::vector<RouteLeg> out;
    for (const Slot& s : legs_) out.push_back(s.leg);
    return out;
  }

  /// Plans every leg with opts.algorithm (leg l with seed opts.colony.seed + l) and chains them,
  /// until `stop` fires (opts.time_limit_s is not read: planAlongRoute folds it into `stop`);
  /// `onIteration` sees every colony iteration of every leg.
  RouteResult run(const PlannerOptions& opts, const Termination& stop = Termination(),
                  const IterationCallback& onIteration = {}) const {
    const auto t0 = std::chrono::steady_clock::now();
    RouteResult out;
    out.route = route_;
    out.status = status_;
    out.message = message_;
    if (route_) {
      out.optimum_length_m = optimum_;
      double clock = travel_ ? travel_->options().depart_s : 0;  // issue 21: when each leg leaves
      for (std::size_t l = 0; l < legs_.size(); ++l)
        runLeg(legs_[l], opts, stop, onIteration, l, clock, out);
      out.length_m = polylineLength(out.positions);
    }
    out.time_s =
        time_s_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
  }

 private:
  using LegField = FramedCurrents<GridCurrents>;
  struct Slot {
    RouteLeg leg;                           // junctions, shape, optimum
    std::unique_ptr<detail::LegPlan> plan;  // null: a straight leg
    PlanResult optimal;                     // the leg's DP path
    std::unique_ptr<LegField> field;        // issue 21: the current in the leg's frame
    PlanResult costOptimal;                 // issue 21: the leg's exact optimum on the objective
  };

  /// True (status_ and message_ set once) when `stop` has fired or the plan has stopped already;
  /// `while_` says in which step.
  bool stopped(const Termination& stop, const std::string& while_) {
    if (status_ != Status::kSuccess) return true;
    if (!stop()) return false;
    status_ = stop.expired() ? Status::kTimedOut : Status::kCancelled;
    message_ = status_ == Status::kCancelled ? "cancelled while " + while_
                                             : "the time limit ran out while " + while_;
    return true;
  }

  /// The vehicle's cost on leg s leaving at t (the current in the leg's frame).
  TravelCost<LegField> legCost(const Slot& s, double t) const {
    return TravelCost<LegField>(*s.field, departingAt(travel_->options(), t));
  }

  /// Issue 21: every leg on the objective, in order, each leaving when the chained optimum
  /// arrives at its first junction: its graph priced (`colonies`: their D too), its exact optimum
  /// (a straight leg: its segment). Once `stop` fires the remaining legs keep their length DP
  /// as their optimum (value inf).
  void planLegsOnCost(bool colonies, const Termination& stop) {
    const bool energy = travel_->objective() == Objective::kEnergy;
    double t = travel_->options().depart_s;
    optimumValue_ = 0;
    for (Slot& s : legs_) {
      RouteLeg& leg = s.leg;
      leg.depart_s = t;
      std::vector<Vec3> pts{leg.from, leg.to};
      if (s.plan && !stopped(stop, "the route's legs were planned on the objective")) {
        s.field = std::make_unique<LegField>(travel_->field(), s.plan->layout.frame);
        const TravelCost<LegField> cost = legCost(s, t);
        SearchGraph& g = *s.plan->graph;
        if (priceLegGraph(g, cost, colonies, stop)) {
          const bool priced = !g.edgeCosts().empty();
          LabelPlanResult r = planOptimalTravel(g, cost, stop, priced ? &g.edgeCosts() : nullptr);
          std::vector<Vec3> p =
              r.plan ? detail::legPath(*map_, *s.plan, r.plan, leg.from, leg.to, edgeCheck_)
                     : std::vector<Vec3>{};
          if (!p.empty()) {
            s.costOptimal = std::move(r.plan);
            leg.optimum_value = energy ? r.label : r.label - t;
            pts = std::move(p);
          }
        }
        if (!s.costOptimal)  // stopped inside the leg's pricing or optimum: say so
          stopped(stop, "the route's legs were planned on the objective");
      } else if (!s.plan) {
        leg.optimum_value = travel_->value(travel_->segment(leg.from, leg.to, t));
      }
      if (s.plan && !s.costOptimal)  // stopped or not holdable: the length DP's path, as a run
        if (std::vector<Vec3> p =
                detail::legPath(*map_, *s.plan, s.optimal, leg.from, leg.to, edgeCheck_);
            !p.empty())
          pts = std::move(p);
      optimumValue_ += leg.optimum_value;
      advance(pts, t);
    }
  }

  /// Issue 21: the clock t moved on by the travel time along pts from t (unchanged when a
  /// segment cannot be held: the chained path is not holdable anyway).
  void advance(const std::vector<Vec3>& pts, double& t) const {
    if (!travel_ || pts.size() < 2) return;
    const PathTravel along = travelAlong(*travel_, pts, t);
    if (along.feasible) t += along.time_s;
  }

  /// Greedy merge: extend each leg while one plane lattice still joins its ends. Once `stop`
  /// fires (polled before each try and inside it) the legs stop growing: each remaining piece is
  /// the free straight segment between consecutive string-pulled waypoints.
  void layOutLegs(const Lattice& lattice, const SearchOptions& search, const Termination& stop) {
    const std::vector<Vec3>& pts = route_.positions;
    const std::vector<int> way =
        travel_ ? stringPullOnCost(*map_, pts, *travel_) : stringPull(*map_, pts);
    optimum_ = 0;
    for (std::size_t i = 0; i + 1 < way.size();) {
      std::unique_ptr<detail::LegPlan> best;
      std::size_t j = i + 1;
      for (std::size_t k = i + 1;
           k < way.size() && !stopped(stop, "the route's legs were laid out"); ++k) {
        if (!detail::advancesAlongChord(pts, way, int(i), int(k))) break;
        auto leg = detail::tryLeg(*map_, lattice, pts, way[i], way[k], search, stop);
        if (!leg) break;
        best = std::move(leg);
        j = k;
      }
      Slot slot;
      if (best) slot.optimal = planOptimal(*best->graph, stop);
      if (best && !slot.optimal) {  // stopped: no merged leg, the next free segment instead
        best.reset();
        j = i + 1;
      }
      slot.leg = detail::straightLeg(pts[std::size_t(way[i])], pts[std::size_t(way[j])]);
      if (best) {
        slot.leg.plane_lattice = true;
        slot.leg.shape = best->layout.geometry.shape;
        slot.leg.optimum_m = slot.optimal.length_m;
        slot.plan = std::move(best);
      }
      optimum_ += slot.leg.optimum_m;
      legs_.push_back(std::move(slot));
      i = j;
    }
  }

  /// Plans leg l of a run leaving it at `clock` (issue 21; moved on to its arrival), appends it.
  void runLeg(const Slot& s, const PlannerOptions& opts, const Termination& stop,
              const IterationCallback& onIteration, std::size_t l, double& clock,
              RouteResult& out) const {
    RouteLeg leg = s.leg;
    std::vector<Vec3> pts{leg.from, leg.to};
    if (s.plan) {
      // issue 21: on the objective, the leg's optimum on it; its colony scored by the leg's
      // travel time (energy) leaving when this run arrives at the junction
      const PlanResult& optimal = s.costOptimal ? s.costOptimal : s.optimal;
      PlanResult r;
      if (plannerEntry(opts.algorithm).exact) {
        r = optimal;
      } else if (s.field) {
        const TravelCost<LegField> cost = legCost(s, clock);
        r = detail::planLeg(*s.plan->graph, opts, stop, opts.colony.seed + l, onIteration,
                            travelFitness(*s.plan->graph, cost));
      } else {
        r = detail::planLeg(*s.plan->graph, opts, stop, opts.colony.seed + l, onIteration);
      }
      std::vector<Vec3> p = r ? detail::legPath(*map_, *s.plan, r, leg.from, leg.to, edgeCheck_)
                              : std::vector<Vec3>{};
      // The colony's path failed the world re-check, or it was stopped before its first path:
      // keep the DP's (the straight chord of a lattice leg may cross the obstacles it avoids).
      if (p.empty()) p = detail::legPath(*map_, *s.plan, optimal, leg.from, leg.to, edgeCheck_);
      if (!p.empty()) pts = std::move(p);
      leg.status = r.status;
      leg.iterations = r.iterations;
      if (r.status != Status::kSuccess && out.status == Status::kSuccess) out.status = r.status;
    }
    detail::appendLeg(out, leg, pts);
    out.legs.push_back(leg);
    advance(pts, clock);
  }

  const Map* map_;
  bool edgeCheck_ = true;
  const TravelCost<GridCurrents>* travel_ = nullptr;
  GlobalRoute route_, shortest_;
  Status status_ = Status::kNoPath;
  std::string message_;
  std::vector<Slot> legs_;
  double optimum_ = std::numeric_limits<double>::infinity();
  double optimumValue_ = std::numeric_limits<double>::infinity();
  double time_s_ = 0;
};

/// A route's path as a PlanResult (what the request pipeline and the front ends carry):
/// positions, no lattice indices (see PlanResult::operator bool). `R`: RouteResult or GlobalRoute.
template <class R>
PlanResult positionsAsPlanResult(const R& r) {
  PlanResult p;
  p.status = r.status;
  p.message = r.message;
  p.positions = r.positions;
  p.length_m = r.length_m;
  p.time_s = r.time_s;
  p.history = {r.length_m};
  return p;
}

/// A route run as a PlanResult: the chained positions, the colony iterations summed.
inline PlanResult asPlanResult(const RouteResult& r) {
  PlanResult p = positionsAsPlanResult(r);
  for (const RouteLeg& leg : r.legs) p.iterations += leg.iterations;
  return p;
}

/// The A* route itself as a PlanResult (positions only): the exact optimum on the 26-connected
/// graph (by length, or on a current's objective).
inline PlanResult asPlanResult(const GlobalRoute& route) { return positionsAsPlanResult(route); }

/// Plans from `start` to `goal` (lattice indices) in any topology: the global route, its legs,
/// the chosen planner on each leg (RoutePlan, then run()). Status kNoPath with the component
/// diagnostic when no collision-free lattice path exists; kTimedOut when `stop` or
/// opts.time_limit_s (read once, here) fires.
/// @throw InvalidInput for infeasible or out-of-lattice endpoints, or invalid options.
template <class Map>
RouteResult planAlongRoute(const Map& map, const Lattice& lattice, const Index3& start,
                           const Index3& goal, const PlannerOptions& opts,
                           const Termination& stop = Termination()) {
  const Termination until = opts.termination(stop);
  return RoutePlan<Map>(map, lattice, start, goal, opts, until).run(opts, until);
}

}  // namespace iaco3d
