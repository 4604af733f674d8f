// iaco3d — the global route on a current's objective (issue 21 item 3): the 26-connected A* of
// search/route.hpp with each move priced by the vehicle's travel time (or energy) through the
// field, so that the route is the exact time-optimal (energy-optimal) path on the 26-connected
// lattice graph. Unlike a plane lattice's paths it may curve back against any axis (it rides a
// vortex).
//
//   label: time — the arrival time [s after the field's origin] from depart_s; energy — the
//          energy [J] spent from the start (steady fields only: a time-varying field is refused
//          with InvalidInput, which the request reports in currents.route_message);
//   edge:  the label at b when the straight move a -> b is taken at a's label (CostLabels, the
//          refinement's labels): the field at the time the vehicle is there; a move the vehicle
//          cannot hold (or that meets unknown current) is inf, i.e. skipped;
//   heuristic: the straight distance to the goal times objectivePerMetreBound (see there: a
//          lower bound of the objective per metre of any track, so it never overestimates and is
//          consistent).
//
// Exact: A* with a consistent heuristic expands the goal with its least label whenever the
// relaxation is non-decreasing in the label: always for sums (steady fields), and for arrival
// times when edges are FIFO (leaving later never arrives earlier: docs/currents.md, the same
// assumption as the plane lattice's arrival-time DP). Up to the integration's tolerance.
//
// Core header: standard library and Eigen only.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <queue>
#include <vector>

#include "iaco3d/core/memory.hpp"
#include "iaco3d/core/termination.hpp"
#include "iaco3d/planners/cost_bounds.hpp"
#include "iaco3d/planners/travel_cost.hpp"
#include "iaco3d/refine/cost_refine.hpp"
#include "iaco3d/search/route.hpp"

namespace iaco3d {

/// A lower bound of the objective per metre of track, anywhere and at any time in the field:
///
/// - time [s/m]: 1 / (V + C), V = speed_mps, C = the field's maxSpeed(). Holding the unit track
///   direction d in current c the ground speed is s = c·d + sqrt(V² − |c|² + (c·d)²); since
///   (c·d)² ≤ |c|² the root is at most V, and c·d ≤ |c| ≤ C, so s ≤ V + C at every point (also
///   where unknown current is taken as zero, and outside a field whose outside is zero). A track
///   of length ℓ takes ∫ dℓ / s ≥ ℓ / (V + C), and any track from p to the goal is at least
///   |p − goal| long: the heuristic |p − goal| / (V + C) never overestimates. It is consistent:
///   a move a -> b takes at least |a − b| / (V + C) ≥ (|a − g| − |b − g|) / (V + C) = h(a) − h(b)
///   (triangle inequality).
/// - energy [J/m]: at water speed u (one per segment, in [speed_min_mps, V]) the power is
///   H + k u³ and the time at least ℓ / (u + C), so E ≥ ℓ · φ(u), φ(u) = (H + k u³) / (u + C).
///   φ'(u) has the sign of 2k u³ + 3k C u² − H, increasing in u ≥ 0: φ falls, then rises, and its
///   least value on [speed_min_mps, V] is at its root clamped to the interval (found by
///   bisection). The same triangle argument makes it consistent.
///
/// Both are scaled by (1 − 2 · time_tolerance): the integrated edge times are within that
/// tolerance of the exact ones, so the heuristic stays below the search's own edge values too.
template <class Field>
double objectivePerMetreBound(const TravelCost<Field>& cost) {
  const VehicleOptions& v = cost.options();
  const double C = cost.field().maxSpeed(), V = v.speed_mps;
  const double slack = 1 - 2 * v.time_tolerance;
  if (cost.objective() == Objective::kLength) return 1.0;
  if (cost.objective() != Objective::kEnergy) return slack / (V + C);
  const double H = v.hotel_power_w, k = v.drag_coefficient;
  const auto phi = [&](double u) { return (H + k * u * u * u) / (u + C); };
  const auto slope = [&](double u) { return 2 * k * u * u * u + 3 * k * C * u * u - H; };
  double lo = v.speed_min_mps, hi = V, u = lo;
  if (slope(lo) >= 0)
    u = lo;
  else if (slope(hi) <= 0)
    u = hi;
  else {
    for (int i = 0; i < 200 && hi - lo > 1e-12 * V; ++i) {
      const double mid = 0.5 * (lo + hi);
      (slope(mid) < 0 ? lo : hi) = mid;
    }
    u = 0.5 * (lo + hi);
  }
  // φ is flat at its least value: the bisection's rounding is far inside the slack
  return slack * std::min({phi(u), phi(lo), phi(hi)});
}

namespace detail {

/// The route's heuristic on the time objective (steady or time-varying fields): for every lattice
/// node the least time to the goal on the 26-connected lattice with each move priced by its lower
/// bound (moveBound: timeBoundOf with GroundSpeedBound, the largest ground speed along the move in
/// the field's cells around it, cost_bounds.hpp), without segment checks (an obstacle only makes
/// the true time longer). Every such path's bound is below its time, so h(a) never overestimates;
/// and h(a) ≤ bound(a -> b) + h(b) ≤ time(a -> b) + h(b): it is consistent, and the A* stays
/// exact. Unlike the straight-line bound it sees where the current helps and where it hinders (on
/// the speed check's gyre h(start) is 0.5 % below the route's time, the straight-line bound 21 %,
/// and the A* expands 58,465 nodes instead of 421,752). inf where no move sequence reaches the
/// goal. Not ready when `stop` fired first, or above kMaxNodes.
///
/// The search is Dijkstra's backwards from the goal with a bucket queue (Dial's): buckets of a
/// width below every move's bound, so that no node of a bucket can lower another of it and each
/// bucket's labels are final when it is taken, in any order: exact, in O(1) a node.
template <class Field>
class TimeToGoal {
 public:
  static constexpr long long kMaxNodes = 8000000;

  TimeToGoal(const Lattice& lattice, const TravelCost<Field>& cost, const Index3& goal,
             const Termination& stop)
      : lattice_(&lattice),
        nb_(lattice.geometry()),
        V_(cost.options().speed_mps),
        tol_(cost.options().time_tolerance),
        hi_(lattice.geometry().origin +
            ((lattice.geometry().shape - 1).cast<double>() * lattice.geometry().spacing.array())
                .matrix()),
        bound_(cost.field(), directions(nb_, lattice.geometry()), V_, lattice.geometry().origin,
               hi_, usedMoves(nb_, lattice.geometry())) {
    if (lattice.geometry().size() > kMaxNodes) return;
    const LatticeGeometry& g = lattice.geometry();
    for (int a = 0; a < 3; ++a)  // each lattice index's cells along each axis, taken once
      for (int i = 0; i < g.shape[a]; ++i) {
        const double p = g.origin[a] + i * g.spacing[a];
        axis_[a].push_back(bound_.axisCells(a, std::max(p - g.spacing[a], g.origin[a]),
                                            std::min(p + g.spacing[a], hi_[a])));
      }
    const std::vector<bool> used = usedMoves(nb_, g);
    for (int m = 0; m < 26; ++m)
      if (used[std::size_t(m)]) moves_.push_back(m);
    search(goal, stop);
  }

  bool ready() const { return !h_.empty(); }
  double at(long long id) const { return h_[std::size_t(id)]; }

  /// A lower bound of the time of move m out of the node `id` (one cell lookup a node: the
  /// last node's cells are kept, so the A*'s 26 moves of an expansion share them).
  double moveBound(long long id, int m) const {
    if (id != cellsOf_) cells_ = cellsAround(fromLinearId(lattice_->geometry(), id)), cellsOf_ = id;
    return timeBoundOf(nb_.length[m], bound_.speedMax(std::size_t(m), cells_), V_, tol_);
  }

 private:
  using Cells = typename GroundSpeedBound<Field>::Cells;

  static std::vector<Vec3> directions(const Neighbourhood& nb, const LatticeGeometry& g) {
    std::vector<Vec3> dirs(26);
    for (int m = 0; m < 26; ++m)
      dirs[std::size_t(m)] =
          (nb.offset[m].cast<double>() * g.spacing.array()).matrix() / nb.length[m];
    return dirs;
  }
  /// The moves a lattice of this shape has (none along an axis of one node).
  static std::vector<bool> usedMoves(const Neighbourhood& nb, const LatticeGeometry& g) {
    std::vector<bool> used(26);
    for (int m = 0; m < 26; ++m)
      used[std::size_t(m)] = ((nb.offset[m] == 0) || (g.shape > 1)).all();
    return used;
  }
  /// The cells of every move from or to the node n: one spacing around it, inside the
  /// lattice's box.
  Cells cellsAround(const Index3& n) const {
    return bound_.combine(axis_[0][std::size_t(n[0])], axis_[1][std::size_t(n[1])],
                          axis_[2][std::size_t(n[2])]);
  }
  /// The bucket width: below every move's bound (the shortest move at V + the field's peak).
  double bucketWidth() const {
    double w = kInf;
    const std::vector<bool> used = usedMoves(nb_, lattice_->geometry());
    for (int m = 0; m < 26; ++m)
      if (used[std::size_t(m)])
        w = std::min(w, timeBoundOf(nb_.length[m], bound_.peak(), V_, tol_));
    return 0.999 * w;
  }

  void search(const Index3& goal, const Termination& stop) {
    const Lattice& lattice = *lattice_;
    const LatticeGeometry& g = lattice.geometry();
    const double w = bucketWidth();
    // a move's bound is at most its length at the stall speed: so many buckets ahead at most
    double longest = 0;
    for (int m = 0; m < 26; ++m) longest = std::max(longest, nb_.length[m]);
    const auto B = std::size_t(std::ceil(longest / (kStallFraction * V_) / w)) + 2;
    if (!(w > 0) || !std::isfinite(w) || B > (std::size_t(1) << 24)) return;
    LargeVector<double> h(std::size_t(g.size()), kInf);
    LargeVector<std::uint8_t> done(std::size_t(g.size()), 0);
    std::vector<std::vector<long long>> bucket(B);
    const long long gid = linearId(g, goal);
    h[std::size_t(gid)] = 0;
    bucket[0].push_back(gid);
    std::size_t queued = 1;
    long long pops = 0;
    for (std::size_t k = 0; queued > 0; ++k) {
      std::vector<long long>& here = bucket[k % B];
      for (std::size_t n = 0; n < here.size(); ++n) {  // grows only into later buckets
        const long long vid = here[n];
        if (done[std::size_t(vid)]) continue;
        done[std::size_t(vid)] = 1;
        if ((++pops & 255) == 0 && stop()) return;
        relaxInto(vid, h, done, bucket, w, queued);
      }
      queued -= here.size();
      here.clear();
    }
    h_ = std::move(h);
  }
  /// Lowers the label of every not finished u with a move m into v = vid.
  void relaxInto(long long vid, LargeVector<double>& h, const LargeVector<std::uint8_t>& done,
                 std::vector<std::vector<long long>>& bucket, double w, std::size_t& queued) const {
    const LatticeGeometry& g = lattice_->geometry();
    const Index3 v = fromLinearId(g, vid);
    const Cells cells = cellsAround(v);
    const double hv = h[std::size_t(vid)];
    for (const int m : moves_) {  // the move m from u = v − offset[m] into v
      const Index3 u = v - nb_.offset[m];
      if (!lattice_->feasible(u)) continue;
      const long long uid = vid - nb_.delta[m];
      if (done[std::size_t(uid)]) continue;
      const double c =
          hv + timeBoundOf(nb_.length[m], bound_.speedMax(std::size_t(m), cells), V_, tol_);
      if (c < h[std::size_t(uid)]) {
        h[std::size_t(uid)] = c;
        bucket[std::size_t(c / w) % bucket.size()].push_back(uid);
        ++queued;
      }
    }
  }

  const Lattice* lattice_;
  Neighbourhood nb_;
  double V_, tol_;
  Vec3 hi_;
  GroundSpeedBound<Field> bound_;
  LargeVector<double> h_;
  std::vector<typename GroundSpeedBound<Field>::AxisCells> axis_[3];
  std::vector<int> moves_;  ///< the moves a lattice of this shape has
  mutable Cells cells_{};
  mutable long long cellsOf_ = -1;
};

/// The route's pricing on a current's objective (see the top of this file). In a steady field on
/// the time objective each node's current is sampled once and shared by the 26 moves that meet
/// there (TravelCost::steadyAtSpeed: the same time as CostLabels' bit for bit), on lattices of up
/// to kSharedSampleNodes nodes (25 bytes a node).
template <class Field>
struct TravelPricing {
  static constexpr long long kSharedSampleNodes = 8000000;

  CostLabels<Field> labels;
  Vec3 goal = Vec3::Zero();
  double perMetre = 0;                ///< objectivePerMetreBound
  mutable LargeVector<Vec3> current;  // unwritten until sampled (LargeAllocator)
  mutable LargeVector<std::uint8_t> sampled;
  const TimeToGoal<Field>* toGoal = nullptr;  ///< the time objective's heuristic, when built

  TravelPricing(const TravelCost<Field>& cost, const Vec3& g, long long nodes)
      : labels(cost), goal(g), perMetre(objectivePerMetreBound(cost)) {
    if (cost.field().steady() && cost.objective() == Objective::kTime &&
        nodes <= kSharedSampleNodes) {
      current.resize(std::size_t(nodes));
      sampled.assign(std::size_t(nodes), 0);
    }
  }

  double start() const { return labels.start(); }
  double relax(const Vec3& a, const Vec3& b, long long aid, long long bid, int m, double label,
               double best) const {
    // a move whose lower bound cannot lower b's label is not priced (it could not either)
    if (toGoal && !(label + toGoal->moveBound(aid, m) < best)) return kInf;
    if (sampled.empty()) return labels.relax(a, b, label);
    const TravelCost<Field>& cost = labels.cost();
    const SegmentCost c = cost.steadyAtSpeed(a, b, label, cost.options().speed_mps,
                                             at(a, aid, label), at(b, bid, label));
    return c.feasible() ? label + c.time_s : kInf;
  }
  double heuristic(const Vec3& p, long long id) const {
    const double straight = (p - goal).norm() * perMetre;
    return toGoal ? std::max(straight, toGoal->at(id)) : straight;
  }
  double value(const std::vector<Vec3>&, double label) const { return label - labels.start(); }

 private:
  const Vec3& at(const Vec3& p, long long id, double t) const {
    if (!sampled[std::size_t(id)])
      current[std::size_t(id)] = labels.cost().field().velocity(p, t), sampled[std::size_t(id)] = 1;
    return current[std::size_t(id)];
  }
};

}  // namespace detail

/// The exact time-optimal (energy-optimal) 26-connected lattice path from `start` to `goal`
/// through the field of `cost` (findRouteWith with the moves priced by the objective; see the
/// top of this file): GlobalRoute::cost is its time [s] (energy [J]), length_m its length. The
/// length objective is findRoute's search. kNoPath with the component diagnostic when no
/// collision-free lattice path exists; kNoPath naming the current when collision-free ones do but
/// none the vehicle can hold (a second search, by length, tells the two apart).
/// @throw InvalidInput as findRoute.
template <class Map, class Field>
GlobalRoute findRouteOnCost(const Lattice& lattice, const Map& map, const Index3& start,
                            const Index3& goal, const TravelCost<Field>& cost,
                            bool edgeCheck = true, const Termination& stop = Termination(),
                            double maxChecks = std::numeric_limits<double>::infinity()) {
  if (cost.objective() == Objective::kLength)
    return findRoute(lattice, map, start, goal, edgeCheck, stop, maxChecks);
  if (cost.objective() == Objective::kEnergy && !cost.field().steady())
    throw InvalidInput(
        "the 26-connected route on vehicle.objective = energy needs a steady current field: in a "
        "time-varying one a move's energy depends on when it is flown, which an energy label "
        "does not say (the plane lattice's (time, energy) labels plan it); allowed objective = "
        "time, or a steady field");
  detail::TravelPricing<Field> price(cost, lattice.position(goal), lattice.geometry().size());
  std::optional<detail::TimeToGoal<Field>> toGoal;
  if (cost.objective() == Objective::kTime && lattice.contains(goal)) {
    toGoal.emplace(lattice, cost, goal, stop);
    if (!toGoal->ready() && stop()) {
      GlobalRoute r;
      r.status = stop.expired() ? Status::kTimedOut : Status::kCancelled;
      r.message = r.status == Status::kTimedOut
                      ? "the time limit ran out in the global route's heuristic, before any path"
                      : "the global route search was cancelled in its heuristic";
      return r;
    }
    if (toGoal->ready()) price.toGoal = &*toGoal;
  }
  GlobalRoute r = findRouteWith(lattice, map, start, goal, price, edgeCheck, stop, maxChecks);
  if (r.status != Status::kNoPath) return r;
  // why: the obstacles (no collision-free route either: its diagnostic), or the current
  GlobalRoute free = findRoute(lattice, map, start, goal, edgeCheck, stop, maxChecks);
  if (!free) return free;
  r.message = "no 26-connected lattice path the vehicle can hold against the current (" +
              std::string(toString(cost.objective())) + " objective): a collision-free route of " +
              detail::str(free.length_m) +
              " m exists, but every way meets a current the vehicle cannot hold (or unknown "
              "current); the vehicle's reach holds " +
              detail::str(r.component) + " nodes";
  return r;
}

/// Any-angle waypoints of a route on a current's objective: string pulling (stringPull) where a
/// straight segment from the anchor is taken only when it is free and reaches the later route
/// point no later (no dearer) than the route does, the route's label at the anchor as its start.
/// So the pulled path's label at every waypoint is at most the route's (by induction, under FIFO)
/// and the route's curves that ride the current stay. Returns indices into `points`, first and
/// last included.
template <class Map, class Field>
std::vector<int> stringPullOnCost(const Map& map, const std::vector<Vec3>& points,
                                  const TravelCost<Field>& cost) {
  std::vector<int> way;
  if (points.empty()) return way;
  const detail::CostLabels<Field> labels(cost);
  const std::vector<double> route = labels.along(points);
  int anchor = 0;
  way.push_back(0);
  const int last = int(points.size()) - 1;
  while (anchor < last) {
    int j = anchor + 1;  // route neighbours are joined by checked segments
    const Vec3& a = points[std::size_t(anchor)];
    while (j < last && map.isSegmentFree(a, points[std::size_t(j + 1)]) &&
           labels.relax(a, points[std::size_t(j + 1)], route[std::size_t(anchor)]) <=
               route[std::size_t(j + 1)])
      ++j;
    way.push_back(j);
    anchor = j;
  }
  return way;
}

}  // namespace iaco3d
