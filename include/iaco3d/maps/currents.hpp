// iaco3d — ocean current fields (issue 21): the water's velocity [m/s] at a world point [m] and a
// time [s], analytic fields for tests and examples, and a gridded field (trilinear in space,
// linear in time) that the NetCDF reader (src/currents_netcdf.cpp) fills.
//
// A type `F` models a current field (IsCurrentField) when it has
//   Vec3 velocity(const Vec3& p, double t) const;  // [m/s] in the map's frame (x east, y north,
//                                                   // z up); NaN components: no information
//   bool steady() const;                           // velocity does not depend on t
//   CurrentBounds bounds() const;                  // where (and when) it holds information
//   double maxSpeed() const;                       // an upper bound of |velocity| everywhere
//   double cellSize() const;                       // the length over which it varies [m]
//                                                   // (grid spacing; inf for a uniform field)
// The const members are called from several threads at once.
//
// "No information" (a NetCDF fill value: land, missing data) is NaN, never zero by accident:
// the travel-cost model (planners/travel_cost.hpp) treats a segment that meets it as not
// holdable (infeasible) unless the user asks for unknown = zero, and counts those segments.
// Core header: standard library and Eigen only.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "iaco3d/core/types.hpp"

namespace iaco3d {

namespace detail {
inline constexpr double kCurrentPi = 3.14159265358979323846;
}  // namespace detail

/// What happens where a lattice (or a vehicle's time) reaches beyond a field's information.
enum class CurrentsOutside : std::uint8_t {
  kError = 0,  ///< refused with an error naming the extents (the default)
  kZero = 1,   ///< still water outside the field
};

/// The box (and time window) a current field holds information for; infinite when unbounded.
struct CurrentBounds {
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  Vec3 lo = Vec3::Constant(-kInf);  ///< [m]
  Vec3 hi = Vec3::Constant(kInf);   ///< [m]
  double t_lo = -kInf;              ///< [s] from the field's time origin
  double t_hi = kInf;               ///< [s]

  bool containsPoint(const Vec3& p) const {  // scalar compares: on every field sample
    return p.x() >= lo.x() && p.y() >= lo.y() && p.z() >= lo.z() && p.x() <= hi.x() &&
           p.y() <= hi.y() && p.z() <= hi.z();
  }
  bool containsTime(double t) const { return t >= t_lo && t <= t_hi; }
};

template <class F, class = void>
struct IsCurrentField : std::false_type {};
template <class F>
struct IsCurrentField<F, std::void_t<decltype(Vec3(std::declval<const F&>().velocity(Vec3(), 0.0))),
                                     decltype(bool(std::declval<const F&>().steady())),
                                     decltype(CurrentBounds(std::declval<const F&>().bounds())),
                                     decltype(double(std::declval<const F&>().maxSpeed())),
                                     decltype(double(std::declval<const F&>().cellSize()))>>
    : std::true_type {};

/// True when v carries information (no NaN component).
inline bool knownCurrent(const Vec3& v) { return v.allFinite(); }

/// The "no information" velocity.
inline Vec3 unknownCurrent() { return Vec3::Constant(std::numeric_limits<double>::quiet_NaN()); }

/// Refuses a planning box [lo, hi] (a lattice's extent) or a time window that reaches beyond the
/// field's information, unless `outside` is kZero. `what` names the field in the message.
template <class F>
void requireCurrentCoverage(const F& field, const Vec3& lo, const Vec3& hi, double t0, double t1,
                            CurrentsOutside outside, const std::string& what = "current field") {
  static_assert(IsCurrentField<F>::value, "requireCurrentCoverage needs a current field");
  if (outside == CurrentsOutside::kZero) return;
  const CurrentBounds b = field.bounds();
  static const char* const kAxes[] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a)
    if (lo[a] < b.lo[a] || hi[a] > b.hi[a])
      throw InvalidInput("the lattice spans " + std::string(kAxes[a]) + " " + detail::str(lo[a]) +
                         " .. " + detail::str(hi[a]) + " m but the " + what + " covers " +
                         kAxes[a] + " " + detail::str(b.lo[a]) + " .. " + detail::str(b.hi[a]) +
                         " m: allowed a lattice inside the field, or currents_outside = zero "
                         "(still water outside it)");
  if (t0 < b.t_lo || t1 > b.t_hi)
    throw InvalidInput("the mission's time " + detail::str(t0) + " .. " + detail::str(t1) +
                       " s lies outside the " + what + "'s time axis " + detail::str(b.t_lo) +
                       " .. " + detail::str(b.t_hi) +
                       " s: allowed a departure inside it, or currents_outside = zero");
}

// --- analytic fields --------------------------------------------------------------------------

/// The same current everywhere, always.
struct UniformCurrent {
  Vec3 c = Vec3::Zero();  ///< [m/s]

  Vec3 velocity(const Vec3&, double) const { return c; }
  bool steady() const { return true; }
  CurrentBounds bounds() const { return {}; }
  double maxSpeed() const { return c.norm(); }
  double cellSize() const { return std::numeric_limits<double>::infinity(); }
};

/// A Rankine vortex about the vertical line through `centre`: solid-body rotation inside the
/// core radius R, irrotational (speed ∝ 1/r) outside; the tangential speed peaks at r = R with
/// `peak_mps` (> 0 counter-clockwise seen from above, < 0 clockwise). Horizontal, steady.
struct RankineVortex {
  Vec3 centre = Vec3::Zero();  ///< [m] (its z is not used)
  double core_radius_m = 100;  ///< R [m], > 0
  double peak_mps = 1;         ///< tangential speed at r = R [m/s]

  Vec3 velocity(const Vec3& p, double) const {
    const double dx = p.x() - centre.x(), dy = p.y() - centre.y();
    const double r = std::hypot(dx, dy);
    if (r == 0) return Vec3::Zero();
    const double R = core_radius_m;
    const double vt = r <= R ? peak_mps * r / R : peak_mps * R / r;
    return Vec3(-dy / r * vt, dx / r * vt, 0);
  }
  bool steady() const { return true; }
  CurrentBounds bounds() const { return {}; }
  double maxSpeed() const { return std::abs(peak_mps); }
  double cellSize() const { return core_radius_m; }
};

/// The double gyre of Shadden, Lekien & Marsden (2005, Physica D 212:271), in metres: on the
/// domain [0, 2L] × [0, L] from `origin`, with x̂ = (x − x0)/L, ŷ = (y − y0)/L,
///   ψ = (U L / π) sin(π f(x̂, t)) sin(π ŷ),  f = a(t) x̂² + b(t) x̂,
///   a = ε sin(ωt), b = 1 − 2ε sin(ωt),
///   u = −∂ψ/∂y = −U sin(π f) cos(π ŷ),  v = ∂ψ/∂x = U cos(π f) sin(π ŷ) ∂f/∂x̂.
/// U is the paper's peak speed πA in physical units; ε = 0 gives the steady double gyre (their
/// values A = 0.1, ε = 0.25, ω = 2π/10 in units of length L: shadden2005() converts them).
/// Horizontal, divergence free; defined everywhere (the formula continues outside the domain).
struct DoubleGyre {
  Vec3 origin = Vec3::Zero();  ///< corner (x0, y0) of the domain [m]
  double length_m = 1000;      ///< L [m]: the domain is 2L × L
  double speed_mps = 0.5;      ///< U [m/s]: the peak speed of the steady gyres
  double epsilon = 0;          ///< ε: amplitude of the gyres' oscillation (0: steady)
  double omega_rad_s = 0;      ///< ω [rad/s]

  /// Shadden et al. (2005)'s unsteady gyre (A = 0.1, ε = 0.25, ω = 2π/10 in the paper's units)
  /// scaled to a domain of 2L × L metres with peak speed U: the paper's time unit is πA·L/U
  /// seconds, so its period of 10 units is 10 π A L / U seconds.
  static DoubleGyre shadden2005(double L, double U, bool unsteady = true) {
    DoubleGyre g;
    g.length_m = L;
    g.speed_mps = U;
    if (unsteady) {
      const double A = 0.1, unit_s = detail::kCurrentPi * A * L / U;
      g.epsilon = 0.25;
      g.omega_rad_s = 2 * detail::kCurrentPi / (10 * unit_s);
    }
    return g;
  }

  Vec3 velocity(const Vec3& p, double t) const {
    const double x = (p.x() - origin.x()) / length_m, y = (p.y() - origin.y()) / length_m;
    const double s = epsilon * std::sin(omega_rad_s * t);
    const double a = s, b = 1 - 2 * s;
    const double f = a * x * x + b * x, df = 2 * a * x + b;
    return Vec3(
        -speed_mps * std::sin(detail::kCurrentPi * f) * std::cos(detail::kCurrentPi * y),
        speed_mps * std::cos(detail::kCurrentPi * f) * std::sin(detail::kCurrentPi * y) * df, 0);
  }
  bool steady() const { return epsilon == 0 || omega_rad_s == 0; }
  CurrentBounds bounds() const { return {}; }
  /// |u| ≤ U and, on the domain, |v| ≤ U (1 + 2|ε|) (|∂f/∂x̂| ≤ 1 + 2|ε| for x̂ in [0, 2]): a
  /// bound on the domain, the region the field is meant for.
  double maxSpeed() const {
    const double k = 1 + 2 * std::abs(epsilon);
    return std::abs(speed_mps) * std::sqrt(1 + k * k);
  }
  double cellSize() const { return length_m; }
};

/// A tidal current: uniform in space, along the horizontal unit `axis`, sinusoidal in time:
///   c(t) = axis · (mean + amplitude · sin(2π (t − phase) / period)).
/// The M2 tide has a period of 44,712 s (12.42 h).
struct TidalCurrent {
  Vec3 axis = Vec3::UnitX();  ///< direction of the flood current (normalised on use)
  double mean_mps = 0;        ///< residual current along the axis [m/s]
  double amplitude_mps = 1;   ///< [m/s]
  double period_s = 44712;    ///< [s], > 0
  double phase_s = 0;         ///< time of the first zero crossing towards flood [s]

  Vec3 velocity(const Vec3&, double t) const {
    return axis.normalized() *
           (mean_mps + amplitude_mps * std::sin(2 * detail::kCurrentPi * (t - phase_s) / period_s));
  }
  bool steady() const { return amplitude_mps == 0; }
  CurrentBounds bounds() const { return {}; }
  double maxSpeed() const { return std::abs(mean_mps) + std::abs(amplitude_mps); }
  double cellSize() const { return std::numeric_limits<double>::infinity(); }
};

// --- the gridded field ------------------------------------------------------------------------

/// One axis of a gridded field: strictly increasing coordinates (regular or not); a single
/// coordinate means the field does not vary along it (a depth-averaged or a steady field).
struct GridAxis {
  std::vector<double> values;

  /// Throws MapError unless the coordinates are finite and strictly increasing.
  void validate(const char* name) const {
    if (values.empty()) throw MapError(std::string("current grid: the ") + name + " axis is empty");
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (!std::isfinite(values[i]))
        throw MapError(std::string("current grid: the ") + name + " axis has a non-finite value " +
                       detail::str(values[i]) + " at index " + detail::str(i));
      if (i > 0 && !(values[i] > values[i - 1]))
        throw MapError(std::string("current grid: the ") + name + " axis is not strictly " +
                       "increasing at index " + detail::str(i) + " (" + detail::str(values[i - 1]) +
                       ", " + detail::str(values[i]) + ")");
    }
  }
  std::size_t size() const { return values.size(); }
  /// The cell holding x: index i and weight f of values[i + 1] (x = values[i] + f · step). A
  /// single-value axis gives (0, 0) everywhere. x outside the axis is clamped (callers check
  /// the bounds first).
  std::pair<std::size_t, double> locate(double x) const {
    const std::size_t n = values.size();
    if (n == 1 || x <= values.front()) return {0, 0.0};
    if (x >= values.back()) return {n - 2, 1.0};
    // the cell an evenly spaced axis puts x in, kept when it holds x (values[i] <= x <
    // values[i + 1]: the same cell as the binary search's, which finds it otherwise)
    std::size_t i = std::min(n - 2, std::size_t((x - values.front()) /
                                                (values.back() - values.front()) * double(n - 1)));
    if (!(values[i] <= x && x < values[i + 1]))
      i = std::size_t(std::upper_bound(values.begin(), values.end(), x) - values.begin()) - 1;
    return {i, (x - values[i]) / (values[i + 1] - values[i])};
  }
  double lo() const { return size() == 1 ? -std::numeric_limits<double>::infinity() : values[0]; }
  double hi() const {
    return size() == 1 ? std::numeric_limits<double>::infinity() : values.back();
  }
  /// The smallest spacing (inf for a single value).
  double minStep() const {
    double h = std::numeric_limits<double>::infinity();
    for (std::size_t i = 1; i < values.size(); ++i) h = std::min(h, values[i] - values[i - 1]);
    return h;
  }
};

/// A current field sampled on a grid: x, y, z (elevation, up: depths are negative) and time
/// axes, trilinear in space and linear in time. Samples u, v, w [m/s] are stored at
/// index ((t · nz + k) · ny + j) · nx + i; NaN marks a fill value (no information). An
/// interpolated velocity is unknown (NaN) when any sample with a non-zero weight is; outside the
/// grid (in space or time) it is unknown, or still water with CurrentsOutside::kZero.
class GridCurrents {
 public:
  GridCurrents() = default;
  /// Takes the axes and samples; throws MapError naming what is inconsistent. `w` may be empty
  /// (no vertical current). An infinite sample is refused (NaN is a fill value).
  GridCurrents(GridAxis x, GridAxis y, GridAxis z, GridAxis t, std::vector<float> u,
               std::vector<float> v, std::vector<float> w,
               CurrentsOutside outside = CurrentsOutside::kError)
      : x_(std::move(x)),
        y_(std::move(y)),
        z_(std::move(z)),
        t_(std::move(t)),
        u_(std::move(u)),
        v_(std::move(v)),
        w_(std::move(w)),
        outside_(outside) {
    x_.validate("x");
    y_.validate("y");
    z_.validate("z");
    t_.validate("time");
    const std::size_t n = x_.size() * y_.size() * z_.size() * t_.size();
    if (u_.size() != n || v_.size() != n || (!w_.empty() && w_.size() != n))
      throw MapError("current grid: " + detail::str(u_.size()) + " u, " + detail::str(v_.size()) +
                     " v and " + detail::str(w_.size()) + " w samples for " + detail::str(n) +
                     " grid points (x " + detail::str(x_.size()) + " × y " +
                     detail::str(y_.size()) + " × z " + detail::str(z_.size()) + " × time " +
                     detail::str(t_.size()) + "): mismatched dimensions");
    double peak2 = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double a = u_[i], b = v_[i], c = w_.empty() ? 0.0 : double(w_[i]);
      if (std::isinf(a) || std::isinf(b) || std::isinf(c))
        throw MapError("current grid: an infinite velocity at sample " + detail::str(i) +
                       ": allowed finite values or fill values");
      if (std::isnan(a) || std::isnan(b) || std::isnan(c)) {
        ++fill_;
        continue;
      }
      peak2 = std::max(peak2, a * a + b * b + c * c);
    }
    maxSpeed_ = std::sqrt(peak2);
    cell_ = std::min({x_.minStep(), y_.minStep(), z_.minStep()});
    const GridAxis* axes[3] = {&x_, &y_, &z_};
    for (int a = 0; a < 3; ++a)
      for (std::size_t i = 1; i < axes[a]->size(); ++i)
        inverseStep_[a].push_back(1 / (axes[a]->values[i] - axes[a]->values[i - 1]));
    for (int a = 0; a < 3; ++a) {  // evenly spaced to 1e-9 of a step: cellOf's guess
      const auto& v = axes[a]->values;
      if (v.size() < 2) continue;
      const double step = (v.back() - v.front()) / double(v.size() - 1);
      bool even = true;
      for (std::size_t i = 1; i < v.size() && even; ++i)
        even = std::abs(v[i] - v[i - 1] - step) <= 1e-9 * step;
      if (even) evenInv_[a] = double(v.size() - 1) / (v.back() - v.front());
    }
  }

  Vec3 velocity(const Vec3& p, double t) const {
    const CurrentBounds b = bounds();
    if (!b.containsPoint(p) || !b.containsTime(t))
      return outside_ == CurrentsOutside::kZero ? Vec3::Zero() : unknownCurrent();
    const auto [it, ft] = t_.locate(t);
    const Vec3 a = spatial(it, p);
    if (ft == 0) return a;
    const Vec3 c = spatial(it + 1, p);
    if (ft == 1) return c;
    return (1 - ft) * a + ft * c;
  }
  bool steady() const { return t_.size() == 1; }
  CurrentBounds bounds() const {
    CurrentBounds b;
    b.lo = Vec3(x_.lo(), y_.lo(), z_.lo());
    b.hi = Vec3(x_.hi(), y_.hi(), z_.hi());
    b.t_lo = t_.lo();
    b.t_hi = t_.hi();
    return b;
  }
  /// The largest sample speed: interpolation (a convex combination) never exceeds it.
  double maxSpeed() const { return maxSpeed_; }
  double cellSize() const { return cell_; }  // taken once: on every segment's first step

  CurrentsOutside outside() const { return outside_; }
  void setOutside(CurrentsOutside o) { outside_ = o; }
  /// Samples with a fill value (no information) in any component.
  std::size_t fillCount() const { return fill_; }
  std::size_t sampleCount() const { return u_.size(); }
  const GridAxis& xAxis() const { return x_; }
  const GridAxis& yAxis() const { return y_; }
  const GridAxis& zAxis() const { return z_; }
  const GridAxis& tAxis() const { return t_; }
  /// The sample (i, j, k, time n), NaN components for a fill value.
  Vec3 sample(std::size_t i, std::size_t j, std::size_t k, std::size_t n) const {
    const std::size_t at = index(i, j, k, n);
    return Vec3(u_[at], v_[at], w_.empty() ? 0.0f : w_[at]);
  }

  /// The field along the line a + ℓ d (|d| = 1) inside one grid cell at time index 0 (steady
  /// fields), a polynomial in ℓ there (trilinear: each weight is linear in ℓ), evaluated from the
  /// cell's samples loaded once (no cell search a sample). Equal to velocity(a + ℓ d, t) up to
  /// rounding inside the cell; where the cell has a fill value or lies outside the grid, it is
  /// velocity itself (the same zero-weight and outside rules). Made by alongCells.
  class CellLine {
   public:
    Vec3 at(double l) const {
      if (!fast_) return field_->velocity(a_ + l * d_, t_);
      const double x = weight(f_[0], l), y = weight(f_[1], l);
      const Vec3 x00 = corner_[0] + x * (corner_[1] - corner_[0]);
      const Vec3 x10 = corner_[2] + x * (corner_[3] - corner_[2]);
      const Vec3 y0 = x00 + y * (x10 - x00);
      if (!deep_) return y0;
      const Vec3 x01 = corner_[4] + x * (corner_[5] - corner_[4]);
      const Vec3 x11 = corner_[6] + x * (corner_[7] - corner_[6]);
      return y0 + weight(f_[2], l) * (x01 + y * (x11 - x01) - y0);
    }

   private:
    friend class GridCurrents;
    struct Affine {  // the weight of the upper sample at ℓ: f0 + ℓ df
      double f0 = 0, df = 0;
    };
    CellLine(const GridCurrents& field, const Vec3& a, const Vec3& d, double t)
        : field_(&field), a_(a), d_(d), t_(t), deep_(field.z_.size() > 1) {}
    /// Loads the cell (i, j, k) (-1 or beyond the last cell: outside the grid).
    void load(const long (&cell)[3]) {
      const GridAxis* axes[3] = {&field_->x_, &field_->y_, &field_->z_};
      std::size_t at[3] = {0, 0, 0};
      fast_ = field_->steady();
      for (int n = 0; n < 3 && fast_; ++n) {
        const auto& v = axes[n]->values;
        if (v.size() == 1) {
          at[n] = 0;
          continue;
        }
        fast_ = cell[n] >= 0 && cell[n] + 1 < long(v.size());
        if (!fast_) break;
        at[n] = std::size_t(cell[n]);
        const double inv = field_->inverseStep_[n][at[n]];  // 1 / the cell's width
        f_[n].f0 = (a_[n] - v[at[n]]) * inv;
        f_[n].df = d_[n] * inv;
      }
      for (int c = 0; c < (deep_ ? 8 : 4) && fast_; ++c) {
        corner_[c] =
            field_->sample(at[0] + (c & 1), at[1] + (c & 2 ? 1 : 0), at[2] + (c & 4 ? 1 : 0), 0);
        fast_ = knownCurrent(corner_[c]);
      }
    }
    static double weight(const Affine& f, double l) {
      return std::clamp(f.f0 + l * f.df, 0.0, 1.0);
    }
    const GridCurrents* field_;
    Vec3 a_, d_;
    double t_;
    bool deep_, fast_ = false;
    Affine f_[3];
    Vec3 corner_[8];
  };

  /// Cuts [0, L] of the line a + ℓ d (|d| = 1) where it crosses the grid's lines and calls
  /// piece(l0, l1, line) for each part in order, `line` the field inside its cell (CellLine);
  /// stops when piece returns false. Crossings closer than 10⁻⁹ L are merged (a corner).
  template <class Piece>
  void alongCells(const Vec3& a, const Vec3& d, double L, double t, Piece&& piece) const {
    Crossings cx(x_, evenInv_[0], a.x(), d.x()), cy(y_, evenInv_[1], a.y(), d.y()),
        cz(z_, evenInv_[2], a.z(), d.z());
    const double merge = 1e-9 * L;
    auto pass = [&](double l) {
      cx.passed(l);
      cy.passed(l);
      cz.passed(l);
    };
    pass(merge);  // a on a grid line
    CellLine line(*this, a, d, t);
    double l0 = 0;
    while (l0 < L) {
      double l1 = std::min({L, cx.next, cy.next, cz.next});
      if (L - l1 <= merge) l1 = L;
      line.load({cx.cell(), cy.cell(), cz.cell()});
      if (!piece(l0, l1, static_cast<const CellLine&>(line))) return;
      pass(l1 + merge);
      l0 = l1;
    }
  }

 private:
  /// locate(x).first for x in [front, back], without a division on an evenly spaced axis
  /// (evenInv = (n − 1) / (back − front); 0: uneven).
  static std::size_t cellOf(const GridAxis& axis, double evenInv, double x) {
    const auto& v = axis.values;
    const std::size_t n = v.size();
    if (evenInv > 0) {
      const std::size_t i = std::min(n - 2, std::size_t((x - v[0]) * evenInv));
      if (v[i] <= x && (x < v[i + 1] || i == n - 2)) return i;
    }
    return axis.locate(x).first;
  }
  /// The line's crossings of one axis's grid values, in order of ℓ: `next` the coming one, and
  /// the cell the line is in before it (-1 or size - 1: outside the axis).
  struct Crossings {
    Crossings(const GridAxis& axis, double evenInv, double a, double d)
        : v(&axis.values), a(a), d(d), inv(1 / d) {
      const auto& x = *v;
      if (x.size() < 2) return;
      if (d == 0) {  // parallel to the axis's lines: one cell
        k = x[0] <= a && a <= x.back() ? long(cellOf(axis, evenInv, a)) : -1;
        return;
      }
      // the first value above a (going up) or the last below it (going down), from the cell
      // locate finds (no search on an evenly spaced axis)
      if (a < x[0] || a >= x.back()) {
        const long n = long(x.size());
        k = d > 0 ? (a < x[0] ? 0 : n) : (a < x[0] ? -1 : a > x.back() ? n - 1 : n - 2);
      } else {
        const auto i = long(cellOf(axis, evenInv, a));  // x[i] <= a < x[i + 1]
        k = d > 0 ? i + 1 : (x[std::size_t(i)] < a ? i : i - 1);
      }
      set();
    }
    /// Moves past every crossing at ℓ <= l.
    void passed(double l) {
      while (next <= l) {
        k += d > 0 ? 1 : -1;
        set();
      }
    }
    void set() {
      next = k >= 0 && k < long(v->size()) ? ((*v)[std::size_t(k)] - a) * inv
                                           : std::numeric_limits<double>::infinity();
    }
    /// The cell before the next crossing: between values k - 1 and k going up, k and k + 1 down.
    long cell() const {
      if (v->size() < 2) return 0;
      return d > 0 ? k - 1 : k;
    }
    const std::vector<double>* v;
    double a, d, inv;  // inv = 1 / d
    long k = -1;
    double next = std::numeric_limits<double>::infinity();
  };

 public:
 private:
  std::size_t index(std::size_t i, std::size_t j, std::size_t k, std::size_t n) const {
    return ((n * z_.size() + k) * y_.size() + j) * x_.size() + i;
  }
  /// Trilinear in space at time index n; unknown when a sample with non-zero weight is.
  Vec3 spatial(std::size_t n, const Vec3& p) const {
    const auto [i, fx] = x_.locate(p.x());
    const auto [j, fy] = y_.locate(p.y());
    const auto [k, fz] = z_.locate(p.z());
    Vec3 sum = Vec3::Zero();
    for (int c = 0; c < 8; ++c) {
      const int di = c & 1, dj = (c >> 1) & 1, dk = (c >> 2) & 1;
      const double wgt = (di ? fx : 1 - fx) * (dj ? fy : 1 - fy) * (dk ? fz : 1 - fz);
      if (wgt == 0) continue;
      const Vec3 s = sample(i + std::size_t(di), j + std::size_t(dj), k + std::size_t(dk), n);
      if (!knownCurrent(s)) return unknownCurrent();
      sum += wgt * s;
    }
    return sum;
  }

  GridAxis x_, y_, z_, t_;
  std::vector<float> u_, v_, w_;
  CurrentsOutside outside_ = CurrentsOutside::kError;
  std::size_t fill_ = 0;
  double maxSpeed_ = 0;
  double cell_ = std::numeric_limits<double>::infinity();
  std::vector<double> inverseStep_[3];  ///< 1 / the width of each cell of x, y, z (CellLine)
  double evenInv_[3] = {0, 0, 0};       ///< cellOf's guess per axis (0: uneven)
};

/// A field sampled on the horizontal grid x × y (one depth, no vertical current) at the times
/// of `t`: a GridCurrents from an analytic field (tests, benchmarks, examples). `field` is any
/// callable velocity(p, t) or current field.
template <class F>
GridCurrents sampleCurrents(const F& field, GridAxis x, GridAxis y, GridAxis t = GridAxis{{0.0}},
                            CurrentsOutside outside = CurrentsOutside::kError) {
  std::vector<float> u, v;
  for (double tt : t.values)
    for (double yy : y.values)
      for (double xx : x.values) {
        Vec3 c;
        if constexpr (IsCurrentField<F>::value)
          c = field.velocity(Vec3(xx, yy, 0), tt);
        else
          c = field(Vec3(xx, yy, 0), tt);
        u.push_back(float(c.x()));
        v.push_back(float(c.y()));
      }
  return GridCurrents(std::move(x), std::move(y), GridAxis{{0.0}}, std::move(t), std::move(u),
                      std::move(v), {}, outside);
}

/// The axis lo, lo + step, ... up to hi.
inline GridAxis regularAxis(double lo, double hi, double step) {
  GridAxis a;
  for (double v = lo; v <= hi + 1e-9 * step; v += step) a.values.push_back(v);
  return a;
}

static_assert(IsCurrentField<UniformCurrent>::value && IsCurrentField<RankineVortex>::value &&
                  IsCurrentField<DoubleGyre>::value && IsCurrentField<TidalCurrent>::value &&
                  IsCurrentField<GridCurrents>::value,
              "every bundled field models the current-field concept");

}  // namespace iaco3d
