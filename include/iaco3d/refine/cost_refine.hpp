// iaco3d — the refinement on the vehicle's objective (issue 21 item 3): a lattice path through a
// current made continuous by steps that are each accepted only when they lower the objective
// (travel time, or energy), not the length.
//
// The stages mirror refine/taut.hpp's, with the objective's labels in place of lengths:
//   - the shortcut DP over the path's vertices (links up to kShortcutStations apart), its labels
//     the arrival time (time objective) or the energy spent (energy objective, steady fields):
//     the input's own segments are links, so the chain is never worse than the input;
//   - long shortcuts over the chain's own vertices while it drops vertices;
//   - re-anchoring rounds (every segment subdivided, links over two segments) while a round
//     lowers the objective by more than kCostRefineTolerance of it;
//   - corner relaxation: each corner slides towards its neighbours' chord, or by a pattern search
//     over 10 directions, when that lowers the label at the next corner; the search prices
//     segments at a coarser tolerance (kSearchTimeTolerance), the result is chosen on the
//     vehicle's.
// A time label is exact under FIFO (optimal_cost.hpp): arriving earlier at the next corner never
// arrives later at the goal along the same rest of the path, so a local step that lowers it
// lowers the travel time. The time labels wait where a segment cannot be held yet
// (TravelCost::departing, vehicle.max_wait_s), as the delivered path's motion does: every
// segment of the refined path is priced, and held, at the time it is flown after its wait. Energy
// labels are sums on steady fields; in a time-varying field a segment's energy depends on when it
// is flown, so there the search steps run on arrival times (a heuristic for energy: a shortcut
// that arrives earlier usually spends less) and every candidate below is compared by its energy
// flown at its own times (CostLabels::along), so a step is delivered only when it lowers that.
//
// Then, as refinePath does: arcs of the turning radius (fitTurns on the chain, else on the input)
// and the densified points. The delivered path is the best by the objective of three: this chain,
// the length refinement (refinePath: the straight line, when the current allows it, is often the
// fastest) and — without a turning radius — the input itself, so its travel time (energy) is never
// above the input's. A path no segment of which the vehicle can hold is kNoPath, naming the
// current.
//
// Core header: standard library and Eigen only.
#pragma once

#include <algorithm>
#include <atomic>
#include <cassert>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "iaco3d/core/parallel.hpp"
#include "iaco3d/planners/travel_cost.hpp"
#include "iaco3d/refine/refine.hpp"

namespace iaco3d {

/// A re-anchoring round or a relaxation sweep that gains less than this fraction of the path's
/// objective ends its stage.
constexpr double kCostRefineTolerance = 1e-6;

/// Two paths whose objectives differ by less than this fraction are a tie, which the length
/// refinement's path (the shorter, with fewer corners) wins: the integrated times of equal paths
/// differ by rounding (a segment is summed cell by cell).
constexpr double kCostTie = 1e-12;

/// The search steps of the refinement price segments at this relative time tolerance (at most
/// the vehicle's time_tolerance) and, for energy, this speed resolution: a search step is a
/// heuristic, and the delivered path is chosen on the vehicle's own tolerance.
constexpr double kSearchTimeTolerance = 1e-5;
constexpr double kSearchSpeedResolution = 1e-2;

/// How a refinement's kNoPath message begins when the current is the reason.
constexpr const char* kNotHoldablePrefix = "cannot be held against the current: ";

/// Why a segment cannot be held, for messages.
inline const char* toString(SegmentFault f) {
  switch (f) {
    case SegmentFault::kNone: return "holdable";
    case SegmentFault::kUnholdable: return "the current beats the vehicle across or against it";
    case SegmentFault::kUnknown:
      return "it meets a current of no information (a fill value, or beyond the field's time)";
    case SegmentFault::kNotConverged: return "the vehicle nearly stalls on it";
  }
  return "unknown";
}

namespace detail {

/// The objective's labels along a path: the arrival time (time objective, from the departure) or
/// the energy spent (energy objective, steady fields: from 0). relax(a, b, label) is the label at
/// b after the straight segment a -> b; inf when the vehicle cannot hold it.
template <class Field>
class CostLabels {
 public:
  /// `speedResolution`: leastEnergy's (the energy objective).
  explicit CostLabels(const TravelCost<Field>& cost,
                      double speedResolution = TravelCost<Field>::kSpeedResolution)
      : cost_(&cost),
        energy_(cost.objective() == Objective::kEnergy),
        flown_(energy_ && !cost.field().steady()),
        resolution_(speedResolution) {}

  /// The energy objective in a time-varying field: an energy label does not say when the vehicle
  /// arrives, so relax is not defined; along and value fly the path with its times carried, the
  /// cheaper of its two ways (TravelCost::segmentAs).
  bool flown() const { return flown_; }
  double start() const { return energy_ ? 0.0 : cost_->options().depart_s; }
  double relax(const Vec3& a, const Vec3& b, double label) const {
    assert(!flown_ && "the energy labels of a time-varying field need the time: along()");
    if (energy_) {
      const SegmentCost c = cost_->leastEnergy(a, b, cost_->options().depart_s, resolution_);
      return c.feasible() ? label + c.energy_j : kInf;
    }
    const SegmentCost c = cost_->departing(a, b, label);  // waits where it cannot be held yet
    return c.feasible() ? label + c.time_s : kInf;
  }
  /// The label at every point of p (inf from the first segment that cannot be held).
  std::vector<double> along(const std::vector<Vec3>& p) const {
    std::vector<double> l(p.size(), kInf);
    if (p.empty()) return l;
    l[0] = start();
    if (flown_) {  // each segment from the time it is flown, the cheaper way (segmentAs)
      std::vector<double> fast = l;
      for (bool cruise : {false, true}) {
        std::vector<double>& way = cruise ? fast : l;
        double t = cost_->options().depart_s;
        for (std::size_t n = 1; n < p.size(); ++n) {
          const SegmentCost c = cruise
                                    ? cost_->departing(p[n - 1], p[n], t)
                                    : cost_->leastEnergyDeparting(p[n - 1], p[n], t, resolution_);
          if (!c.feasible()) break;
          t += c.time_s;
          way[n] = way[n - 1] + c.energy_j;
        }
      }
      return fast.back() < l.back() ? fast : l;
    }
    for (std::size_t n = 1; n < p.size() && l[n - 1] < kInf; ++n)
      l[n] = relax(p[n - 1], p[n], l[n - 1]);
    return l;
  }
  /// The objective's value of the whole path (s or J); inf when a segment cannot be held.
  double value(const std::vector<Vec3>& p) const {
    return p.empty() ? kInf : along(p).back() - start();
  }
  const TravelCost<Field>& cost() const { return *cost_; }
  /// A steady field: relax(a, b, label) = label + relax(a, b, 0) bit for bit (a segment's time
  /// or energy does not depend on when it is flown), so segments may be priced ahead, in any
  /// order, on any thread.
  bool additive() const { return !flown_ && cost_->field().steady(); }

 private:
  const TravelCost<Field>* cost_;
  bool energy_;
  bool flown_;
  double resolution_;
};

/// The vehicle of `cost` with the search's coarser time tolerance (kSearchTimeTolerance).
inline VehicleOptions searchVehicle(VehicleOptions v) {
  v.time_tolerance = std::max(v.time_tolerance, kSearchTimeTolerance);
  return v;
}

/// The links of costChain's DP priced ahead on `threads` threads (an additive label: a steady
/// field): link (i, j) for every j and every i of its window, NaN where not priced. The DP takes
/// each price as it would compute it (label + price is relax's sum, bit for bit), so the chain
/// is the same for any thread count; pricing stops at the deadline of the test's termination
/// (the DP prices what is left itself, as it does with one thread, a time-varying field or
/// above kMaxLinks links).
class LinkPrices {
 public:
  template <class Map, class Field>
  LinkPrices(const ShortcutPoints& sp, int window, const CostLabels<Field>& labels,
             SegmentTest<Map>& test, int threads) {
    const int m = int(sp.pts.size());
    first_.assign(std::size_t(m) + 1, 0);
    lo_.assign(std::size_t(m), 0);
    for (int j = 1, lo = 0; j < m; ++j) {  // the DP's windows
      while (sp.station[lo] < sp.station[j] - window) ++lo;
      lo_[std::size_t(j)] = lo;
      first_[std::size_t(j) + 1] = first_[std::size_t(j)] + std::size_t(j - lo);
    }
    if (!labels.additive() || resolveThreads(threads) < 2 || m < 2 * kBlock ||
        first_.back() > kMaxLinks)
      return;
    price_.assign(first_.back(), std::numeric_limits<double>::quiet_NaN());
    const Termination& stop = test.termination();
    std::atomic<bool> late{false};
    parallelFor(
        std::size_t(m + kBlock - 1) / kBlock, threads,
        [&](std::size_t b) {
          if (late.load(std::memory_order_relaxed) || (stop.expired() && (late = true))) return;
          for (int j = std::max(1, int(b) * kBlock); j < std::min(m, int(b + 1) * kBlock); ++j)
            for (int i = lo_[std::size_t(j)]; i < j && sp.station[i] < sp.station[j]; ++i)
              price_[at(i, j)] = labels.relax(sp.pts[i], sp.pts[j], 0.0);
        },
        1);
  }
  /// The first candidate of point j's window.
  int lo(int j) const { return lo_[std::size_t(j)]; }
  /// relax(pts[i], pts[j], label), from the price when it was priced ahead.
  template <class Field>
  double relax(const ShortcutPoints& sp, int i, int j, double label,
               const CostLabels<Field>& labels) const {
    const double p = price_.empty() ? std::numeric_limits<double>::quiet_NaN() : price_[at(i, j)];
    if (std::isnan(p)) return labels.relax(sp.pts[i], sp.pts[j], label);
    return p < std::numeric_limits<double>::infinity() ? label + p : p;
  }

 private:
  static constexpr int kBlock = 16;                   ///< points a block of the pricing
  static constexpr std::size_t kMaxLinks = 1u << 22;  ///< priced ahead at most (32 MB)
  std::size_t at(int i, int j) const { return first_[std::size_t(j)] + std::size_t(i - lo(j)); }
  std::vector<std::size_t> first_;  ///< per point j: its window's first price
  std::vector<int> lo_;
  std::vector<double> price_;
};

/// The chain over `sp` (links up to `window` stations) of least final label, as positions; empty
/// when no chain can be held. A point's candidate links are priced first (ahead, on `threads`
/// threads, where the label is additive: LinkPrices), then tried cheapest first until one passes
/// the segment test (ties: the smaller index, so every run is the same).
template <class Map, class Field>
std::vector<Vec3> costChain(const ShortcutPoints& sp, SegmentTest<Map>& test, int window,
                            const CostLabels<Field>& labels, int threads = 1) {
  const int m = int(sp.pts.size());
  const double inf = std::numeric_limits<double>::infinity();
  const LinkPrices prices(sp, window, labels, test, threads);
  std::vector<double> lab(std::size_t(m), inf);
  std::vector<int> pred(std::size_t(m), -1);
  lab[0] = labels.start();
  std::vector<std::pair<double, int>> cand;
  for (int j = 1; j < m; ++j) {
    cand.clear();
    for (int i = prices.lo(j); i < j && sp.station[i] < sp.station[j]; ++i)
      if (lab[i] < inf)
        if (const double c = prices.relax(sp, i, j, lab[i], labels); c < inf)
          cand.emplace_back(c, i);
    std::sort(cand.begin(), cand.end());
    for (const auto& [c, i] : cand) {
      const bool known = sp.original[i] && sp.original[j] && sp.station[j] == sp.station[i] + 1;
      if (!known && !test(sp.pts[i], sp.pts[j])) continue;
      lab[j] = c;
      pred[j] = i;
      break;
    }
  }
  std::vector<Vec3> out;
  if (!(lab[m - 1] < inf)) return out;
  for (int j = m - 1; j >= 0; j = pred[j]) out.push_back(sp.pts[j]);
  std::reverse(out.begin(), out.end());
  return out;
}

/// Long shortcuts on the objective: the chain DP over its own vertices while it drops vertices.
template <class Map, class Field>
std::vector<Vec3> coarsenOnCost(std::vector<Vec3> cur, SegmentTest<Map>& test,
                                const CostLabels<Field>& labels, int threads = 1) {
  while (cur.size() > 2) {
    const bool global = cur.size() <= std::size_t(kShortcutStations) + 1;
    std::vector<Vec3> next =
        costChain(verticesOf(cur, true), test, kShortcutStations, labels, threads);
    if (next.size() < 2 || next.size() >= cur.size()) break;
    cur = std::move(next);
    if (global) break;
  }
  return cur;
}

/// Re-anchoring rounds on the objective: subdivide, the chain DP with links over two segments,
/// collinear vertices dropped; a round is kept only when it lowers the objective.
template <class Map, class Field>
std::vector<Vec3> reanchorOnCost(std::vector<Vec3> cur, const RefineOptions& opts,
                                 SegmentTest<Map>& test, const CostLabels<Field>& labels,
                                 int& rounds, int threads = 1) {
  double V = labels.value(cur);
  for (int round = 0; round < opts.refine_rounds; ++round) {
    const ShortcutPoints sp = verticesOf(subdivide(cur, opts.refine_subdivisions), false);
    std::vector<Vec3> next =
        dropCollinear(costChain(sp, test, 2 * opts.refine_subdivisions, labels, threads), test);
    ++rounds;
    const double Vn = next.size() >= 2 ? labels.value(next) : V;
    if (!(Vn < V)) break;
    cur = std::move(next);
    const bool small = V - Vn < kCostRefineTolerance * V;
    V = Vn;
    if (small) break;
  }
  return cur;
}

/// The pattern search's directions: the 8 horizontal compass points, up and down.
inline const Vec3& searchDirection(int n) {
  static const Vec3 kDirs[10] = {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0),  Vec3(0, -1, 0),
                                 Vec3(1, 1, 0), Vec3(1, -1, 0), Vec3(-1, 1, 0), Vec3(-1, -1, 0),
                                 Vec3(0, 0, 1), Vec3(0, 0, -1)};
  return kDirs[n];
}

/// Moves corner cur[i] to the first of: towards its neighbours' chord (the whole way, 1/2, ...
/// 1/64), else a pattern search over 10 directions (searchDirection; 5 sizes, at most 64 moves);
/// each move accepted when both segments pass the test and the label at cur[i + 1] gets lower. `la`
/// is the label at cur[i - 1], `lb` the label at cur[i + 1] now; true when it moved.
template <class Map, class Field>
bool relaxCornerOnCost(std::vector<Vec3>& cur, std::size_t i, double la, double& lb,
                       SegmentTest<Map>& test, const CostLabels<Field>& labels) {
  const Vec3 a = cur[i - 1], b = cur[i + 1];
  const auto labelAtB = [&](const Vec3& x) {
    const double lx = labels.relax(a, x, la);
    return lx < std::numeric_limits<double>::infinity() ? labels.relax(x, b, lx) : lx;
  };
  const Vec3 d = b - a;
  if (d.squaredNorm() > 0) {
    const Vec3 target = a + std::clamp((cur[i] - a).dot(d) / d.squaredNorm(), 0.0, 1.0) * d;
    for (double lambda = 1; lambda >= 1.0 / 64; lambda /= 2) {
      const Vec3 x = cur[i] + lambda * (target - cur[i]);
      const double lx = labelAtB(x);
      if (lx < lb && test(a, x) && test(x, b)) {
        cur[i] = x, lb = lx;
        return true;
      }
    }
  }
  double step = 0.02 * std::min((cur[i] - a).norm(), (b - cur[i]).norm());
  Vec3 x = cur[i];
  double fx = lb;
  int moves = 0;
  for (int level = 0; level < 5 && moves < 64 && step > 0; ++level, step /= 4) {
    bool better = false;
    for (int dir = 0; dir < 10 && !better; ++dir) {
      const Vec3 y = x + step * searchDirection(dir);
      const double fy = labelAtB(y);
      if (fy < fx && test(a, y) && test(y, b)) x = y, fx = fy, better = true, ++moves;
    }
    if (better) --level, step *= 4;  // keep the step while it pays
  }
  if (!(fx < lb)) return false;
  cur[i] = x, lb = fx;
  return true;
}

/// relax_sweeps sweeps of relaxCornerOnCost over the corners, the labels after a moved corner
/// brought up to date; until a sweep gains less than kCostRefineTolerance of the objective.
template <class Map, class Field>
std::vector<Vec3> relaxCornersOnCost(std::vector<Vec3> cur, const RefineOptions& opts,
                                     SegmentTest<Map>& test, const CostLabels<Field>& labels) {
  std::vector<double> lab = labels.along(cur);
  for (int sweep = 0; sweep < opts.relax_sweeps && cur.size() > 2; ++sweep) {
    const double before = lab.back();
    for (std::size_t i = 1; i + 1 < cur.size(); ++i) {
      double lb = lab[i + 1];
      if (!relaxCornerOnCost(cur, i, lab[i - 1], lb, test, labels)) continue;
      for (std::size_t n = i; n < cur.size(); ++n)
        lab[n] = labels.relax(cur[n - 1], cur[n], lab[n - 1]);
    }
    if (!(before - lab.back() >= kCostRefineTolerance * (before - labels.start()))) break;
  }
  return cur;
}

/// The objective's taut path from a valid path: the shortcut DP, long shortcuts, re-anchoring and
/// corner relaxation (see the top of this file); empty when no chain can be held. The chains'
/// links are priced on `threads` threads where the label is additive (the same path).
template <class Map, class Field>
std::vector<Vec3> tautOnCost(const std::vector<Vec3>& path, const RefineOptions& opts,
                             SegmentTest<Map>& test, const CostLabels<Field>& labels, int& rounds,
                             int threads = 1) {
  if (!opts.shortcut) return labels.value(path) < kInf ? path : std::vector<Vec3>{};
  std::vector<Vec3> cur =
      costChain(verticesOf(path, true), test, kShortcutStations, labels, threads);
  if (cur.size() < 2) return {};
  if (path.size() > std::size_t(kShortcutStations) + 1)
    cur = coarsenOnCost(std::move(cur), test, labels, threads);
  cur = reanchorOnCost(std::move(cur), opts, test, labels, rounds, threads);
  const double V = labels.value(cur);
  std::vector<Vec3> relaxed = dropCollinear(relaxCornersOnCost(cur, opts, test, labels), test);
  return labels.value(relaxed) < V ? relaxed : cur;
}

/// The first segment of p the vehicle cannot hold, and why ("" when every one can).
template <class Field>
std::string whyNotHoldable(const TravelCost<Field>& cost, const std::vector<Vec3>& p) {
  double t = cost.options().depart_s;
  for (std::size_t n = 1; n < p.size(); ++n) {
    const SegmentCost c = cost.segment(p[n - 1], p[n], t);
    if (!c.feasible())
      return "segment " + str(n - 1) + " of the lattice path, " + str(p[n - 1]) + " -> " +
             str(p[n]) + ", cannot be held: " + toString(c.fault);
    t += c.time_s;
  }
  return "";
}

}  // namespace detail

/// Refines `path` (a valid path: the lattice path with its joined ends) on the vehicle's
/// objective in the current of `cost` (see the top of this file). The result starts and ends
/// exactly at path.front() and path.back(); every segment passes the map's segment check and the
/// pitch limit; without a turning radius its objective (time, energy) is never above the input's.
/// kNoPath with the reason (naming the current) when no path from the input can be held; a
/// stopped refinement is the best valid path so far (kTimedOut, kCancelled). The length objective
/// is refinePath itself. `threads` price the shortcuts' links in a steady field (the same path for
/// any count).
/// @throw InvalidInput as refinePath does.
template <class Map, class Field>
RefinedPath refineOnCost(const Map& map, const std::vector<Vec3>& path, RefineOptions opts,
                         const TravelCost<Field>& cost, const Termination& stop = {},
                         int threads = 1) {
  RefinedPath byLength = refinePath(map, path, opts, stop);
  if (cost.objective() == Objective::kLength) return byLength;
  const auto t0 = std::chrono::steady_clock::now();
  opts.validate();
  detail::SegmentTest<Map> test(map, opts.max_pitch_deg, stop);
  RefinedPath r;
  const auto done = [&](Status s, std::string msg) {
    r.segment_checks = test.checks() + byLength.segment_checks;
    return detail::finishRefined(r, s, std::move(msg), t0);
  };
  if (std::string why = detail::whyInputIsInvalid(path, test); !why.empty())
    return done(Status::kNoPath, why);
  const detail::CostLabels<Field> labels(cost);
  VehicleOptions searching = detail::searchVehicle(cost.options());
  // energy in a time-varying field: the search steps on arrival times (a heuristic for energy),
  // the delivered path chosen on the energy flown at its times
  if (labels.flown()) searching.objective = Objective::kTime;
  const TravelCost<Field> coarse(cost.field(), searching);
  const detail::CostLabels<Field> search(coarse, kSearchSpeedResolution);
  std::vector<Vec3> corners = detail::tautOnCost(path, opts, test, search, r.rounds, threads);
  const double R = opts.turnRadiusLimit();
  std::string arcError;
  if (R > 0) {
    std::vector<std::vector<Vec3>> candidates;
    if (corners.size() >= 2) candidates.push_back(corners);
    candidates.push_back(path);
    std::optional<std::vector<Vec3>> arcs =
        detail::fitTurns(std::move(candidates), R, opts.arc_step_deg, kInf, test, arcError);
    corners = arcs ? std::move(*arcs) : std::vector<Vec3>{};
  }
  if (corners.size() >= 2) {
    int whole = 0;
    r.positions = detail::densifyChecked(corners, opts.densify_spacing_m, test, whole);
    r.positions.front() = path.front();
    r.positions.back() = path.back();
  }
  // The best by the objective of: this path, the length refinement, the input (no arcs).
  const double mine = labels.value(r.positions);
  const double theirs = byLength ? labels.value(byLength.positions) : kInf;
  const double input = R > 0 ? kInf : labels.value(path);
  // the least of the three; a tie (within kCostTie) goes to the fewer corners: the length
  // refinement's path, then this one, then the input
  const double least = std::min({mine, theirs, input});
  const auto ties = [&](double v) { return v <= least + kCostTie * least; };
  if (least < kInf && ties(theirs)) return byLength;
  if (least < kInf && !ties(mine) && ties(input)) {
    r.positions = path;
    return done(test.hasStopped() ? test.stopStatus() : Status::kSuccess,
                "the lattice path itself: no refinement step lowered its " +
                    std::string(toString(cost.objective())));
  }
  if (!(mine < kInf)) {
    std::string why = detail::whyNotHoldable(cost, path);
    if (why.empty()) why = arcError.empty() ? "no refined path can be held" : arcError;
    return done(Status::kNoPath, kNotHoldablePrefix + why);
  }
  if (test.hasStopped())
    return done(test.stopStatus(), detail::stoppedMessage(test.stopStatus(), false, R, 0));
  return done(Status::kSuccess, "");
}

}  // namespace iaco3d
