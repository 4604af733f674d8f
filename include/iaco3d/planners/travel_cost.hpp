// iaco3d — the vehicle in a current (issue 21 item 2): ground speed along a track, the time of a
// straight segment integrated through a steady or time-varying field, and the energy of a
// segment at the water speed that minimises it. Core header: standard library and Eigen only.
//
// The vehicle holds each segment's track: with water speed v and current c, its velocity over
// ground c + v·h (h its heading through the water, |h| = 1) must point along the track's unit
// direction d, so the current's component across the track is cancelled and the ground speed is
//   s = c·d + sqrt(v² − |c|² + (c·d)²)                                       (Zermelo)
// A point where v² − |c|² + (c·d)² < 0 (the cross current beats the vehicle) or s <= 10⁻³ v
// (pushed back, or a stall) cannot be held; a segment with such a point among its integration nodes
// is infeasible.
//
// Time: dt/dℓ = 1 / s(p(ℓ), t) along the segment p(ℓ) = a + ℓ d, ℓ in [0, L], from the time the
// vehicle is at a (time-varying fields are evaluated when the vehicle is there). Integrated by
// classical RK4 with step doubling: each step h is taken once whole and once as two halves; the
// difference / 15 estimates the halves' local error, the step is kept when that is at most
// time_tolerance · T_lo · h / L (T_lo = L / (v + |c|max), a lower bound of the segment's time)
// and the result is Richardson-extrapolated. The sum of the estimates is reported (error_s); it
// bounds the error where the integrand is smooth on the scale of a step (steps start at a quarter
// of the field's cell size; a gridded field's segment is cut at its cells and each part, where
// the trilinear field is a polynomial, starts whole: HasCellLines), and the tests check it
// against fine references on the vortex and a gridded vortex. In a
// steady field RK4 is Simpson's rule, so a steady field's time (a plain quadrature) is integrated
// as that (steadyTime: the same estimate and step control at 4 field samples a step instead of
// 10); in a uniform steady field it is exact.
//
// Waiting (time-varying fields, max_wait_s > 0): a segment that cannot be held when the vehicle
// reaches its start may be held later (a cross current stronger than the vehicle at peak tide is
// not at slack water): departing() waits for the earliest time it can, up to max_wait_s.
//
// Energy: hotel power H [W] for the whole time plus propulsion k·v³ [W] at water speed v:
//   E(v) = (H + k v³) · T(v),
// v chosen per segment in [speed_min_mps, speed_mps] by golden-section search (exact when E(v)
// is unimodal there, as in a uniform current; the endpoints are always compared too).
#pragma once

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>

#include "iaco3d/core/options.hpp"
#include "iaco3d/maps/currents.hpp"

namespace iaco3d {

/// What a path is optimised for.
enum class Objective : std::uint8_t {
  kAuto = 0,    ///< length without a current field, time with one
  kLength = 1,  ///< metres (the paper; every result as without currents)
  kTime = 2,    ///< seconds through the current at speed_mps
  kEnergy = 3,  ///< joules: hotel + propulsion, water speed chosen per segment
};

/// The objective's name (the options table's choice).
inline const char* toString(Objective o) {
  switch (o) {
    case Objective::kAuto: return "auto";
    case Objective::kLength: return "length";
    case Objective::kTime: return "time";
    case Objective::kEnergy: return "energy";
  }
  return "unknown";
}

/// What a segment that meets "no information" (a fill value, or outside the field's time) gets.
enum class UnknownCurrent : std::uint8_t {
  kInfeasible = 0,  ///< the vehicle does not enter water it knows nothing about (default)
  kZero = 1,        ///< taken as still water (counted in the report)
};

/// The vehicle and the objective: one Options table (visit) for CLI, ROS and YAML.
struct VehicleOptions {
  double speed_mps = 1.5;      ///< V, cruise speed through the water [m/s]
  double speed_min_mps = 0.5;  ///< slowest water speed the energy objective may choose [m/s]
  Objective objective = Objective::kAuto;
  double hotel_power_w = 20;  ///< H, sensors and computers, whatever the speed [W]
  /// k of the propulsion power k·v³ [W s³/m³]: 10 gives 34 W at 1.5 m/s, the order of a small
  /// survey AUV's propulsion.
  double drag_coefficient = 10;
  double depart_s = 0;  ///< departure, seconds after the current field's time origin
  UnknownCurrent unknown_current = UnknownCurrent::kInfeasible;
  /// Relative error allowed in a segment's time (see the header comment).
  double time_tolerance = 1e-7;
  /// Time-varying fields: the longest the vehicle may wait at a node for a segment it cannot
  /// hold yet (0: it never waits; every result as without waiting) [s].
  double max_wait_s = 0;
  /// The wait search's step: the first of t + k·wait_step_s at which the segment can be held is
  /// refined by bisection (TravelCost::departing) [s].
  double wait_step_s = 60;
  /// The energy objective in a time-varying field: the most (arrival time, energy) labels kept
  /// per lattice node (planOptimalEnergyLabels; docs/currents.md says which are kept when the
  /// cap bites, and when the optimum is exact). Memory: ~32 bytes a label.
  int energy_labels = 16;
  /// Time-varying fields, the departure sweep: the window's length after depart_s; the request
  /// tries depart_count departures evenly over [depart_s, depart_s + depart_window_s] (each the
  /// exact lattice optimum) and plans at the best (0: no sweep, every result as without) [s].
  double depart_window_s = 0;
  int depart_count = 25;  ///< departures the sweep tries (with depart_window_s > 0)

  template <class V>
  void visit(V&& v) {
    v(speed_mps, FieldInfo{"speed_mps", "m/s", 1e-3, 100, "speed through the water"});
    v(speed_min_mps, FieldInfo{"speed_min_mps", "m/s", 1e-3, 100,
                               "slowest water speed the energy objective may choose "
                               "(<= speed_mps)"});
    v(objective, FieldInfo{"objective",
                           "",
                           0,
                           3,
                           "what the path minimises (auto: length without currents, time with)",
                           {"auto", "length", "time", "energy"}});
    v(hotel_power_w, FieldInfo{"hotel_power_w", "W", 0, 1e7, "hotel power (sensors, computers)"});
    v(drag_coefficient,
      FieldInfo{"drag_coefficient", "W s^3/m^3", 0, 1e9, "k of the propulsion power k v^3"});
    v(depart_s, FieldInfo{"depart_s", "s", -1e12, 1e12,
                          "departure, seconds after the current field's time origin"});
    v(unknown_current, FieldInfo{"unknown_current",
                                 "",
                                 0,
                                 1,
                                 "segments meeting a fill value (no information): infeasible, "
                                 "or still water",
                                 {"infeasible", "zero"}});
    v(time_tolerance, FieldInfo{"time_tolerance", "", 1e-12, 1e-2,
                                "relative error allowed in a segment's travel time"});
    v(max_wait_s, FieldInfo{"max_wait_s", "s", 0, 1e7,
                            "time-varying currents: longest wait at a node for a segment that "
                            "cannot be held yet (0: never wait)"});
    v(wait_step_s,
      FieldInfo{"wait_step_s", "s", 1e-3, 1e6, "step of the wait search (refined by bisection)"});
    v(energy_labels, FieldInfo{"energy_labels", "", 1, 1024,
                               "energy objective, time-varying currents: (arrival time, energy) "
                               "labels kept per lattice node"});
    v(depart_window_s, FieldInfo{"depart_window_s", "s", 0, 1e9,
                                 "time-varying currents: departure sweep over depart_s .. "
                                 "depart_s + this, planned at the best (0: no sweep)"});
    v(depart_count, FieldInfo{"depart_count", "", 2, 10000,
                              "departures the sweep tries, evenly over its window"});
  }
  void validate() {
    detail::validateFields("vehicle", *this);
    if (speed_min_mps > speed_mps)
      throw InvalidInput("vehicle.speed_min_mps = " + detail::str(speed_min_mps) +
                         " is above vehicle.speed_mps = " + detail::str(speed_mps) +
                         ": allowed speed_min_mps <= speed_mps");
    if (objective == Objective::kEnergy && hotel_power_w == 0 && drag_coefficient == 0)
      throw InvalidInput(
          "vehicle.objective = energy with hotel_power_w = 0 and "
          "drag_coefficient = 0: every path costs nothing; allowed a positive one");
    if (max_wait_s > kMaxWaitSteps * wait_step_s)
      throw InvalidInput("vehicle.max_wait_s = " + detail::str(max_wait_s) + " is more than " +
                         detail::str(kMaxWaitSteps) +
                         " steps of vehicle.wait_step_s = " + detail::str(wait_step_s) +
                         ": allowed max_wait_s <= " + detail::str(kMaxWaitSteps) + " wait_step_s");
  }
  /// The most steps of wait_step_s one wait search may take (validate): each is a field sample
  /// at least, on every edge that cannot be held, so the sweep between two polls of the time
  /// limit (a plane) stays bounded.
  static constexpr double kMaxWaitSteps = 10000;
  /// The objective in effect: kAuto resolved by whether a current field is given.
  Objective effective(bool haveCurrents) const {
    if (objective != Objective::kAuto) return objective;
    return haveCurrents ? Objective::kTime : Objective::kLength;
  }
};

/// A ground speed below this fraction of the water speed is a stall: not holdable (the time
/// ∫ dℓ / s diverges where s falls to 0 along a track, so a track that reaches a point of s <= 0
/// would otherwise be integrated towards an infinite time).
constexpr double kStallFraction = 1e-3;

/// Ground speed along the unit direction d with water speed v in current c; NaN when the track
/// cannot be held (the cross current beats v, or the vehicle is pushed back or stalls:
/// s <= kStallFraction · v).
inline double groundSpeed(const Vec3& c, const Vec3& d, double v) {
  const double along = c.dot(d);
  const double disc = v * v - c.squaredNorm() + along * along;
  if (!(disc >= 0)) return std::numeric_limits<double>::quiet_NaN();
  const double s = along + std::sqrt(disc);
  return s > kStallFraction * v ? s : std::numeric_limits<double>::quiet_NaN();
}

/// The heading through the water (unit) that holds direction d at ground speed s in current c.
inline Vec3 waterHeading(const Vec3& c, const Vec3& d, double s, double v) {
  return (s * d - c) / v;
}

/// Why a segment is infeasible.
enum class SegmentFault : std::uint8_t {
  kNone = 0,
  kUnholdable,    ///< somewhere the current beats the vehicle across or against the track
  kUnknown,       ///< it meets a fill value or leaves the field's time (unknown_current)
  kNotConverged,  ///< the integration would need more steps than allowed (a near stall)
};

/// The cost of one straight segment.
struct SegmentCost {
  SegmentFault fault = SegmentFault::kNone;
  double length_m = 0;
  double time_s = std::numeric_limits<double>::infinity();
  double energy_j = std::numeric_limits<double>::infinity();
  double water_speed_mps = 0;  ///< the water speed used
  /// Waited at the segment's start before it could be held (TravelCost::departing); included in
  /// time_s and, at hotel power, in energy_j [s].
  double wait_s = 0;
  double error_s = 0;           ///< the integration's error estimate [s]
  int steps = 0;                ///< integration steps kept
  bool zeroed_unknown = false;  ///< unknown current was taken as still water on the way
  bool feasible() const { return fault == SegmentFault::kNone; }
};

/// A field whose segments are cut at its cells (GridCurrents::alongCells, CellLine): inside a
/// cell its interpolation is a polynomial along the segment.
template <class F, class = void>
struct HasCellLines : std::false_type {};
template <class F>
struct HasCellLines<F, std::void_t<typename F::CellLine>> : std::true_type {};

/// The vehicle's costs in one current field. Thread safe (const), holds a reference to the field.
template <class Field>
class TravelCost {
  static_assert(IsCurrentField<Field>::value, "TravelCost needs a current field (currents.hpp)");

 public:
  /// The most RK4 steps one segment may take (a near stall: s -> 0).
  static constexpr int kMaxSteps = 100000;

  TravelCost(const Field& field, VehicleOptions options) : field_(&field), o_(options) {
    o_.validate();
    objective_ = o_.effective(true);
  }

  const VehicleOptions& options() const { return o_; }
  Objective objective() const { return objective_; }
  const Field& field() const { return *field_; }

  /// The segment a -> b at water speed v, leaving a at time t0.
  SegmentCost atSpeed(const Vec3& a, const Vec3& b, double t0, double v) const {
    if (field_->steady())
      return steadyAtSpeed(a, b, t0, v, field_->velocity(a, t0), field_->velocity(b, t0));
    SegmentCost r;
    if (zeroLength(r, a, b, v)) return r;
    const double L = r.length_m;
    const Vec3 d = (b - a) / L;
    const double tLo = L / (v + field_->maxSpeed());
    const double tolPerM = o_.time_tolerance * tLo / L;  // allowed error per metre
    double h = firstStep(L);
    double l = 0, t = t0;
    // the integrand: dt/dl = 1 / s; NaN means a fault, recorded in r.fault
    auto rate = [&](double at, double time) { return holdRate(r, a, d, v, at, time); };
    double k0 = rate(0, t);
    int tries = 0;
    while (l < L && r.feasible()) {
      if (++tries > kMaxSteps) {
        r.fault = SegmentFault::kNotConverged;
        break;
      }
      adaptiveStep(rate, r, L, tolPerM, l, t, h, k0);
    }
    if (r.feasible()) r.time_s = t - t0;
    return finish(r, v);
  }

  /// The segment a -> b at water speed v in a steady field whose velocities at a and b are
  /// ca and cb (nodes' samples shared between the edges that meet there; unknownCurrent() for
  /// no information). The same time, error estimate and faults as atSpeed up to rounding.
  SegmentCost steadyAtSpeed(const Vec3& a, const Vec3& b, double t0, double v, const Vec3& ca,
                            const Vec3& cb) const {
    assert(field_->steady());
    SegmentCost r;
    if (zeroLength(r, a, b, v)) return r;
    const double L = r.length_m;
    // tolerance · T_lo / L per metre, T_lo = L / (v + |c|max)
    steadyTime(r, a, (b - a) * (1 / L), L, v, t0, o_.time_tolerance / (v + field_->maxSpeed()), ca,
               cb);
    return finish(r, v);
  }

  /// The segment at cruise speed (the time objective's cost).
  SegmentCost fastest(const Vec3& a, const Vec3& b, double t0) const {
    return atSpeed(a, b, t0, o_.speed_mps);
  }

  /// Halvings of the wait search's last step: the wait is known to wait_step_s / 2^20.
  static constexpr int kWaitBisections = 20;

  /// The segment at cruise speed for a vehicle at a from t0 that may wait there up to
  /// max_wait_s: it leaves at t0 when the segment can be held then, and waits only when it
  /// cannot (under FIFO, leaving later never arrives earlier, so waiting before a segment that
  /// can be held never pays). Else it leaves at the earliest time it can: the first of
  /// t0 + k·wait_step_s (k = 1, 2, ...; the last step is t0 + max_wait_s) at which the segment
  /// can be held, refined by kWaitBisections bisections against the step before — first on the
  /// segment's start alone (one field sample a probe: where the current at a turns, the whole
  /// segment usually can be held from then), then, if the segment cannot be held from there, on
  /// the whole segment. So a later arrival never leaves earlier (where the segment stays
  /// holdable once it is, within a step). time_s and energy_j include the wait (at hotel power:
  /// the vehicle keeps its place, on the seabed or loitering; holding station against the
  /// current is not priced), wait_s says how long. No wait in a steady field (it never changes),
  /// with max_wait_s = 0, or for a current of no information (waiting only goes further past the
  /// field's time): fastest itself.
  SegmentCost departing(const Vec3& a, const Vec3& b, double t0) const {
    SegmentCost c = fastest(a, b, t0);
    if (c.feasible() || !(o_.max_wait_s > 0) || field_->steady() ||
        c.fault == SegmentFault::kUnknown)
      return c;
    const Vec3 d = (b - a).normalized();  // b != a: a zero-length segment is feasible
    double lo = 0, hi = 0;
    while (hi < o_.max_wait_s) {
      lo = hi;
      hi = std::min(hi + o_.wait_step_s, o_.max_wait_s);
      SegmentCost held = fastest(a, b, t0 + hi);
      if (held.fault == SegmentFault::kUnknown) return c;  // beyond the field's time
      if (!held.feasible()) continue;
      double from = lo, to = hi;  // the start: cannot be held at `from` (or the rest cannot)
      for (int i = 0; i < kWaitBisections; ++i) {
        const double mid = 0.5 * (from + to);
        SegmentCost probe;
        (std::isnan(rateOf(probe, field_->velocity(a, t0 + mid), d, o_.speed_mps)) ? from : to) =
            mid;
      }
      if (SegmentCost first = fastest(a, b, t0 + to); first.feasible()) return waited(first, to);
      for (lo = to; hi - lo > o_.wait_step_s / (1 << kWaitBisections);) {  // the whole segment
        const double mid = 0.5 * (lo + hi);
        SegmentCost m = fastest(a, b, t0 + mid);
        if (m.feasible())
          hi = mid, held = m;
        else
          lo = mid;
      }
      return waited(held, hi);
    }
    return c;  // the first fault: it cannot be held within max_wait_s
  }

  /// The golden-section search stops when the speed is known to this fraction of speed_mps:
  /// E is flat at its minimum, so E is then within ~1e-8 of the least (about 20 integrations of
  /// the segment, against 1 for the time objective).
  static constexpr double kSpeedResolution = 1e-4;

  /// The segment at the water speed in [speed_min_mps, speed_mps] of least energy
  /// (golden-section search to kSpeedResolution; both ends compared).
  SegmentCost leastEnergy(const Vec3& a, const Vec3& b, double t0) const {
    return leastEnergy(a, b, t0, kSpeedResolution);
  }
  /// leastEnergy to the speed resolution `resolution` (a fraction of speed_mps): a coarser one
  /// takes fewer integrations (the refinement's search steps use 1e-2).
  SegmentCost leastEnergy(const Vec3& a, const Vec3& b, double t0, double resolution) const {
    // a steady field's end samples are the same at every speed: taken once
    const bool steady = field_->steady();
    const Vec3 ca = steady ? field_->velocity(a, t0) : Vec3::Zero();
    const Vec3 cb = steady ? field_->velocity(b, t0) : Vec3::Zero();
    auto at = [&](double v) {
      return steady ? steadyAtSpeed(a, b, t0, v, ca, cb) : atSpeed(a, b, t0, v);
    };
    double lo = o_.speed_min_mps, hi = o_.speed_mps;
    SegmentCost best = at(hi);
    if (lo == hi) return best;
    auto keep = [&](const SegmentCost& c) {
      if (c.feasible() && (!best.feasible() || c.energy_j < best.energy_j)) best = c;
    };
    keep(at(lo));
    constexpr double g = 0.6180339887498949;
    double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
    SegmentCost c1 = at(x1), c2 = at(x2);
    for (int i = 0; i < 60 && hi - lo > resolution * o_.speed_mps; ++i) {
      if (c1.energy_j <= c2.energy_j) {  // an infeasible (inf) speed loses
        hi = x2;
        x2 = x1;
        c2 = c1;
        x1 = hi - g * (hi - lo);
        c1 = at(x1);
      } else {
        lo = x1;
        x1 = x2;
        c1 = c2;
        x2 = lo + g * (hi - lo);
        c2 = at(x2);
      }
    }
    keep(c1);
    keep(c2);
    return best;
  }

  /// leastEnergy for a vehicle at a from t0 that may wait up to max_wait_s where no speed can
  /// hold the segment yet: leaving at t0 when one can; else at the earliest time the segment can
  /// be held at cruise speed (departing's wait), at the least-energy speed then, the wait at
  /// hotel power in energy_j (and in time_s, wait_s). A steady field, or max_wait_s = 0:
  /// leastEnergy itself.
  SegmentCost leastEnergyDeparting(const Vec3& a, const Vec3& b, double t0,
                                   double resolution = kSpeedResolution) const {
    SegmentCost c = leastEnergy(a, b, t0, resolution);
    if (c.feasible() || field_->steady() || !(o_.max_wait_s > 0)) return c;
    const SegmentCost w = departing(a, b, t0);
    if (!w.feasible() || !(w.wait_s > 0)) return c;
    // cruise speed is among leastEnergy's speeds, and it holds the segment after the wait
    const SegmentCost e = leastEnergy(a, b, t0 + w.wait_s, resolution);
    return e.feasible() ? waited(e, w.wait_s) : c;
  }

  /// The energy objective in a time-varying field flies a path one of two ways (docs/currents.md):
  /// every segment at its least-energy speed (leastEnergyDeparting, `cruise` false: segment), or
  /// every segment at cruise speed (departing, `cruise` true: the time objective's segments, their
  /// energy at cruise speed), whichever spends less on the whole path.
  SegmentCost segmentAs(const Vec3& a, const Vec3& b, double t0, bool cruise) const {
    return cruise ? departing(a, b, t0) : segment(a, b, t0);
  }
  /// The energy objective in a time-varying field: the two ways of flying a path (segmentAs).
  bool twoWays() const { return objective_ == Objective::kEnergy && !field_->steady(); }

  /// The segment as the objective prices it (length and time: at cruise speed, waiting up to
  /// max_wait_s when it cannot be held yet: departing; energy: leastEnergyDeparting).
  SegmentCost segment(const Vec3& a, const Vec3& b, double t0) const {
    return objective_ == Objective::kEnergy ? leastEnergyDeparting(a, b, t0) : departing(a, b, t0);
  }
  /// The objective's value of a segment (m, s or J); inf when infeasible.
  double value(const SegmentCost& c) const {
    if (!c.feasible()) return std::numeric_limits<double>::infinity();
    switch (objective_) {
      case Objective::kEnergy: return c.energy_j;
      case Objective::kTime: return c.time_s;
      default: return c.length_m;
    }
  }
  /// The objective's value of the straight segment a -> b leaving at t0.
  double operator()(const Vec3& a, const Vec3& b, double t0) const {
    return value(segment(a, b, t0));
  }

 private:
  /// Starts r for the segment a -> b at water speed v: its length; true (time and energy 0)
  /// when a = b.
  static bool zeroLength(SegmentCost& r, const Vec3& a, const Vec3& b, double v) {
    r.water_speed_mps = v;
    r.length_m = (b - a).norm();
    if (r.length_m != 0) return false;
    r.time_s = 0;
    r.energy_j = 0;
    return true;
  }
  /// c left after waiting `wait` [s]: the wait in its time and, at hotel power, its energy.
  SegmentCost waited(SegmentCost c, double wait) const {
    c.wait_s = wait;
    c.time_s += wait;
    c.energy_j += o_.hotel_power_w * wait;
    return c;
  }
  /// The energy of a segment whose time is known, E = (P + k v³) t; r unchanged when infeasible.
  SegmentCost& finish(SegmentCost& r, double v) const {
    if (r.feasible()) r.energy_j = (o_.hotel_power_w + o_.drag_coefficient * v * v * v) * r.time_s;
    return r;
  }
  /// The integrand 1 / s for the current c (holdRate without the field lookup).
  double rateOf(SegmentCost& r, Vec3 c, const Vec3& d, double v) const {
    if (!knownCurrent(c)) {
      if (o_.unknown_current == UnknownCurrent::kZero) {
        r.zeroed_unknown = true;
        c = Vec3::Zero();
      } else {
        if (r.fault == SegmentFault::kNone) r.fault = SegmentFault::kUnknown;
        return std::numeric_limits<double>::quiet_NaN();
      }
    }
    const double s = groundSpeed(c, d, v);
    if (std::isnan(s)) {
      if (r.fault == SegmentFault::kNone) r.fault = SegmentFault::kUnholdable;
      return std::numeric_limits<double>::quiet_NaN();
    }
    return 1 / s;
  }
  /// A steady field's time ∫₀ᴸ dℓ / s(a + ℓ d): a plain quadrature, no ODE. Adaptive Simpson
  /// with Richardson extrapolation (simpsonPiece). A field that cuts a segment into the parts
  /// inside its cells (HasCellLines: GridCurrents) is integrated part by part, each from one
  /// whole-part step: inside a cell the trilinear field is a polynomial in ℓ, so the integrand
  /// is smooth on every step and the estimate bounds the error (a step across a cell's edge would
  /// straddle the kink of the interpolation, where the step-doubling estimate is only heuristic
  /// and converges slowly). Other fields: [0, L] from a quarter-cell first step. The end samples
  /// ca, cb are given (shared between the edges of a node).
  void steadyTime(SegmentCost& r, const Vec3& a, const Vec3& d, double L, double v, double t0,
                  double tolPerM, const Vec3& ca, const Vec3& cb) const {
    const double f1 = rateOf(r, cb, d, v);
    double f0 = rateOf(r, ca, d, v);
    double t = 0;  // from 0: the same time leaving at any t0, bit for bit (edge prices)
    int tries = 0;
    if constexpr (HasCellLines<Field>::value) {
      field_->alongCells(a, d, L, t0, [&](double l0, double l1, const auto& line) {
        auto rate = [&](double at) { return rateOf(r, line.at(at), d, v); };
        const double fe = l1 >= L ? f1 : rate(l1);
        simpsonPiece(r, rate, l0, l1, l1 - l0, f0, fe, tolPerM, t, tries);
        f0 = fe;
        return r.feasible();
      });
    } else {
      auto rate = [&](double at) { return rateOf(r, field_->velocity(a + at * d, t0), d, v); };
      simpsonPiece(r, rate, 0, L, firstStep(L), f0, f1, tolPerM, t, tries);
    }
    if (r.feasible()) r.time_s = t;
  }
  /// Adds ∫ dℓ / s over [l0, l1] to t by adaptive Simpson from the first step h, the rates f0
  /// and f1 at the ends given: the step [l, l + h] is Simpson's rule once whole (ends and
  /// midpoint) and once as two halves (two more samples); |both − whole| / 15 is the estimate,
  /// accepted and h scaled exactly as RK4's step doubling (adaptiveStep), which in a steady field
  /// is this rule, so the result and error_s are RK4's up to rounding, at 4 field samples a step
  /// instead of 10. `tries` counts the steps tried against kMaxSteps.
  template <class Rate>
  void simpsonPiece(SegmentCost& r, Rate& rate, double l0, double l1, double h, double f0,
                    double f1, double tolPerM, double& t, int& tries) const {
    const double span = l1 - l0;
    double l = l0;
    while (l < l1 && r.feasible()) {
      if (++tries > kMaxSteps) {
        r.fault = SegmentFault::kNotConverged;
        break;
      }
      h = std::min(h, l1 - l);
      const bool last = l + h >= l1;
      const double fe = last ? f1 : rate(l + h);
      // RK4's samples (k2 = k3), its sums multiplied out: no division
      const double half = 0.5 * h, mid = l + half;
      const double fm = rate(mid), fq = rate(l + 0.5 * half), f3 = rate(mid + 0.5 * half);
      if (!r.feasible()) break;
      constexpr double kSixth = 1.0 / 6, kFifteenth = 1.0 / 15;
      const double whole = h * kSixth * (f0 + 4 * fm + fe);
      const double both = half * kSixth * (f0 + 4 * fq + 2 * fm + 4 * f3 + fe);
      const double err = std::abs(both - whole) * kFifteenth;
      const double allowed = tolPerM * h;
      if (err <= allowed || h <= 1e-9 * span) {
        t += both + (both - whole) * kFifteenth;
        l = last ? l1 : l + h;
        r.error_s += err;
        ++r.steps;
        f0 = fe;
        if (last) break;  // no next step to size
      }
      // 0.9 (allowed / err)^(1/5) >= 4 when err <= allowed 0.9⁵ / 4⁵: the clamp, without pow
      const double grow =
          err <= allowed * (0.59049 / 1024) ? 4.0 : 0.9 * std::pow(allowed / err, 0.2);
      h *= std::clamp(grow, 0.2, 4.0);
    }
  }
  /// The first integration step along a segment of length L [m]: a quarter of the field's cell,
  /// the whole segment where the field has no cell size.
  double firstStep(double L) const {
    const double cell = field_->cellSize();
    double h = std::min(L, std::isfinite(cell) ? 0.25 * cell : L);
    if (!(h > 0)) h = L;
    return h;
  }
  /// The integrand dt/dl = 1 / s at distance `at` [m] along the track a + at·d and at `time`,
  /// s the ground speed holding the track at water speed v. NaN on a fault, recorded in r.fault
  /// (unknown current unless taken as still water, or a current the vehicle cannot hold).
  double holdRate(SegmentCost& r, const Vec3& a, const Vec3& d, double v, double at,
                  double time) const {
    return rateOf(r, field_->velocity(a + at * d, time), d, v);
  }

  /// One adaptive step by step doubling: one RK4 step over h against two over h/2; the step is
  /// kept (with the Richardson correction (both − whole)/15) when the error estimate
  /// |both − whole|/15 is within tolPerM·h, and h scaled by 0.9·(allowed/err)^(1/5) in [0.2, 4].
  template <class Rate>
  void adaptiveStep(Rate& rate, SegmentCost& r, double L, double tolPerM, double& l, double& t,
                    double& h, double& k0) const {
    h = std::min(h, L - l);
    const double whole = rk4(rate, l, t, h, k0);
    const double half = rk4(rate, l, t, 0.5 * h, k0);
    const double k1 = rate(l + 0.5 * h, t + half);
    const double both = half + rk4(rate, l + 0.5 * h, t + half, 0.5 * h, k1);
    if (!r.feasible()) return;
    const double err = std::abs(both - whole) / 15;
    const double allowed = tolPerM * h;
    if (err <= allowed || h <= 1e-9 * L) {
      t += both + (both - whole) / 15;
      l = l + h >= L ? L : l + h;
      r.error_s += err;
      ++r.steps;
      k0 = rate(l, t);
    }
    const double grow = err > 0 ? 0.9 * std::pow(allowed / err, 0.2) : 4.0;
    h *= std::clamp(grow, 0.2, 4.0);
  }
  /// One classical RK4 step of dt/dl = f(l, t) from (l, t) over h, f(l, t) = k0 given; returns Δt.
  template <class F>
  static double rk4(F& f, double l, double t, double h, double k0) {
    const double k1 = k0;
    const double k2 = f(l + 0.5 * h, t + 0.5 * h * k1);
    const double k3 = f(l + 0.5 * h, t + 0.5 * h * k2);
    const double k4 = f(l + h, t + h * k3);
    return h * (k1 + 2 * k2 + 2 * k3 + k4) / 6;
  }

  const Field* field_;
  VehicleOptions o_;
  Objective objective_ = Objective::kTime;
};

/// Zermelo's closed form: the time [s] to cross displacement dvec at water speed V in the uniform
/// current w, T = [−d·w + sqrt((d·w)² + (V² − |w|²)|d|²)] / (V² − |w|²), |w| < V; inf when
/// the track cannot be held (the formula for |w| >= V is not used).
inline double zermeloTime(const Vec3& dvec, const Vec3& w, double V) {
  const double a = V * V - w.squaredNorm();
  const double dw = dvec.dot(w);
  if (!(a > 0)) return std::numeric_limits<double>::infinity();
  return (-dw + std::sqrt(dw * dw + a * dvec.squaredNorm())) / a;
}

}  // namespace iaco3d
