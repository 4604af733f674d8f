// iaco3d — lower bounds of a segment's travel time through a current (issue 21, the speed of the
// searches on the time objective): what the route's A* heuristic and the plane lattice's pruned
// pricing are built from. Core header: standard library and Eigen only.
//
// Holding the unit track direction d in current c at water speed V the ground speed is
//   s = a + sqrt(V² − b²),   a = c·d (along the track),  b² = |c|² − a² (across it, squared),
// increasing in a and decreasing in b². So where a ≤ A and b² ≥ B everywhere on a segment, s ≤
// S = A + sqrt(V² − B): the segment of length L takes at least L / S, and when S is at or below
// the stall (kStallFraction · V), or B > V², it cannot be held at all. A gridded field is
// interpolated trilinearly (linearly in time): the velocity at a point is a convex combination of
// its cell's corner samples, so its components along d and along two unit vectors n1, n2 across
// it lie within the corners' ranges: A is the largest corner a, and B the sum over n1, n2 of the
// squared least |c·n| over the corners' range (0 when the range holds 0). Per grid cell and
// direction S is tabled once (GroundSpeedBound); for a box the largest S of the cells it meets.
// Where the box reaches outside the table, or a cell meets a fill value, S falls back to V + the
// field's largest speed (the bound of objectivePerMetreBound).
//
// The integrated time is within time_tolerance of the exact one (travel_cost.hpp), so every
// bound is scaled by (1 − 2 · time_tolerance), as objectivePerMetreBound is: below the search's
// own edge values too.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include <Eigen/Geometry>

#include "iaco3d/core/parallel.hpp"
#include "iaco3d/maps/currents.hpp"
#include "iaco3d/planners/travel_cost.hpp"

namespace iaco3d {

/// The bound M of c·d over a box for a fixed set of unit directions d (see the top of this file),
/// from a table of each grid cell's largest c_k·d per direction, over its corner samples (and
/// every time sample of a time-varying field), built once: a box then costs a cell range and a
/// maximum over the cells it meets. Other fields than GridCurrents: their largest speed.
template <class Field>
class GroundSpeedBound {
 public:
  GroundSpeedBound(const Field& field, const std::vector<Vec3>&, double V, const Vec3&, const Vec3&,
                   const std::vector<bool>& = {}, int = 1)
      : peak_(V + field.maxSpeed()) {}
  struct Cells {};
  struct AxisCells {};
  Cells cellsOf(const Vec3&, const Vec3&) const { return {}; }
  AxisCells axisCells(int, double, double) const { return {}; }
  Cells combine(const AxisCells&, const AxisCells&, const AxisCells&) const { return {}; }
  double peak() const { return peak_; }
  double speedMax(std::size_t, const Cells&) const { return peak_; }
  double speedMax(std::size_t, const Vec3&, const Vec3&) const { return peak_; }

 private:
  double peak_;
};

template <>
class GroundSpeedBound<GridCurrents> {
 public:
  /// The table over the cells that meet the region [lo, hi] (a lattice's box), at most
  /// kMaxEntries cells × directions (beyond: no table, the field's largest speed everywhere);
  /// only the directions `used` marks (all when empty); built on `threads` threads.
  GroundSpeedBound(const GridCurrents& field, const std::vector<Vec3>& dirs, double V,
                   const Vec3& lo, const Vec3& hi, const std::vector<bool>& used = {},
                   int threads = 1)
      : field_(&field), dirs_(dirs.size()), V_(V), peak_(V + field.maxSpeed()) {
    const GridAxis* axes[3] = {&field.xAxis(), &field.yAxis(), &field.zAxis()};
    double entries = double(dirs_);
    for (int a = 0; a < 3; ++a) {
      std::size_t c0 = 0, c1 = 0;  // an axis of one value: one cell, everywhere
      const double l = std::max(lo[a], axes[a]->values.front()),
                   h = std::min(hi[a], axes[a]->values.back());
      if (axes[a]->size() > 1 && (!(l <= h) || !cellRange(*axes[a], l, h, c0, c1)))
        return;  // the region misses the grid
      first_[a] = c0, cells_[a] = c1 - c0 + 1;
      entries *= double(cells_[a]);
    }
    if (entries > kMaxEntries) return;
    table_.assign(std::size_t(entries), float(peak_));
    const std::size_t times = field.tAxis().size();
    const bool zeroOutside = times > 1 && field.outside() == CurrentsOutside::kZero;
    std::vector<Across> across;  // two unit vectors across each direction, taken once
    for (const Vec3& d : dirs) across.push_back(Across::of(d));
    parallelFor(  // a row of cells each, on `threads` threads (each cell on its own)
        cells_[1] * cells_[2], threads,
        [&](std::size_t row) {
          const std::size_t j = row % cells_[1], k = row / cells_[1];
          std::vector<Vec3> corners;
          for (std::size_t i = 0; i < cells_[0]; ++i) {
            if (!cornersOf(first_[0] + i, first_[1] + j, first_[2] + k, times, zeroOutside,
                           corners))
              continue;  // a fill value: the peak stays
            for (std::size_t m = 0; m < dirs_; ++m)
              if (used.empty() || used[m])
                table_[index(i, j, k) * dirs_ + m] = upward(speedOver(corners, dirs[m], across[m]));
          }
        },
        4);
  }

  /// V + the field's largest speed: S anywhere.
  double peak() const { return peak_; }
  /// The table's cells a box meets (inside false: it reaches beyond the table's region).
  struct Cells {
    std::size_t c0[3], c1[3];
    bool inside = false;
  };
  /// The table's cells of one axis that [lo, hi] meets along it (ok false: beyond the table).
  struct AxisCells {
    std::size_t c0 = 0, c1 = 0;
    bool ok = false;
  };
  AxisCells axisCells(int a, double lo, double hi) const {
    AxisCells r;
    if (table_.empty()) return r;
    const GridAxis* axes[3] = {&field_->xAxis(), &field_->yAxis(), &field_->zAxis()};
    if (!cellRange(*axes[a], lo, hi, r.c0, r.c1) || r.c0 < first_[a] ||
        r.c1 >= first_[a] + cells_[a])
      return r;
    r.c0 -= first_[a], r.c1 -= first_[a], r.ok = true;
    return r;
  }
  /// The cells of a box from its axes' (axisCells: taken once per lattice index of an axis).
  Cells combine(const AxisCells& x, const AxisCells& y, const AxisCells& z) const {
    Cells c;
    c.inside = x.ok && y.ok && z.ok;
    const AxisCells* r[3] = {&x, &y, &z};
    for (int a = 0; a < 3; ++a) c.c0[a] = r[a]->c0, c.c1[a] = r[a]->c1;
    return c;
  }
  Cells cellsOf(const Vec3& lo, const Vec3& hi) const {
    Cells c;
    if (table_.empty()) return c;
    const GridAxis* axes[3] = {&field_->xAxis(), &field_->yAxis(), &field_->zAxis()};
    for (int a = 0; a < 3; ++a) {
      if (!cellRange(*axes[a], lo[a], hi[a], c.c0[a], c.c1[a]) || c.c0[a] < first_[a] ||
          c.c1[a] >= first_[a] + cells_[a])
        return c;
      c.c0[a] -= first_[a], c.c1[a] -= first_[a];
    }
    c.inside = true;
    return c;
  }
  /// S for direction `dir` over the cells `c` (V + the field's largest speed outside the table).
  double speedMax(std::size_t dir, const Cells& c) const {
    if (!c.inside) return peak_;
    float m = -std::numeric_limits<float>::infinity();
    for (std::size_t k = c.c0[2]; k <= c.c1[2]; ++k)
      for (std::size_t j = c.c0[1]; j <= c.c1[1]; ++j)
        for (std::size_t i = c.c0[0]; i <= c.c1[0]; ++i)
          m = std::max(m, table_[index(i, j, k) * dirs_ + dir]);
    return double(m);
  }
  /// S for direction `dir` over the box [lo, hi].
  double speedMax(std::size_t dir, const Vec3& lo, const Vec3& hi) const {
    return speedMax(dir, cellsOf(lo, hi));
  }

 private:
  std::size_t index(std::size_t i, std::size_t j, std::size_t k) const {
    return (k * cells_[1] + j) * cells_[0] + i;
  }
  /// Two unit vectors across a unit direction d.
  struct Across {
    Vec3 n1, n2;
    static Across of(const Vec3& d) {
      const Vec3 n1 =
          (std::abs(d.z()) < 0.9 ? d.cross(Vec3(Vec3::UnitZ())) : d.cross(Vec3(Vec3::UnitX())))
              .normalized();
      return {n1, d.cross(n1)};
    }
  };
  /// The distinct corner samples of the cell (i, j, k) at every time sample (and still water
  /// where the field is zero outside its time axis) in `out`; false at a fill value.
  bool cornersOf(std::size_t i, std::size_t j, std::size_t k, std::size_t times, bool zeroOutside,
                 std::vector<Vec3>& out) const {
    const GridCurrents& f = *field_;
    const std::size_t i1 = std::min(i + 1, f.xAxis().size() - 1),
                      j1 = std::min(j + 1, f.yAxis().size() - 1),
                      k1 = std::min(k + 1, f.zAxis().size() - 1);
    out.clear();
    if (zeroOutside) out.push_back(Vec3::Zero());
    for (std::size_t n = 0; n < times; ++n)
      for (std::size_t c = 0; c < 8; ++c) {
        const std::size_t ci = c & 1 ? i1 : i, cj = c & 2 ? j1 : j, ck = c & 4 ? k1 : k;
        if ((c & 1 && i1 == i) || (c & 2 && j1 == j) || (c & 4 && k1 == k)) continue;  // again
        const Vec3 v = f.sample(ci, cj, ck, n);
        if (!knownCurrent(v)) return false;
        out.push_back(v);
      }
    return true;
  }
  /// S over the given velocities for the direction d (see the top of this file).
  double speedOver(const std::vector<Vec3>& corners, const Vec3& d, const Across& x) const {
    const double inf = std::numeric_limits<double>::infinity();
    double A = -inf, lo1 = inf, hi1 = -inf, lo2 = inf, hi2 = -inf;
    for (const Vec3& v : corners) {
      A = std::max(A, v.dot(d));
      const double p1 = v.dot(x.n1), p2 = v.dot(x.n2);
      lo1 = std::min(lo1, p1), hi1 = std::max(hi1, p1);
      lo2 = std::min(lo2, p2), hi2 = std::max(hi2, p2);
    }
    const auto least = [](double lo, double hi) { return lo > 0 ? lo : hi < 0 ? -hi : 0.0; };
    const double B = least(lo1, hi1) * least(lo1, hi1) + least(lo2, hi2) * least(lo2, hi2);
    // rounding: B a little low and A a little high keep S an upper bound
    const double B_low = B * (1 - 1e-12), A_high = A + 1e-12 * peak_;
    if (B_low > V_ * V_) return 0;  // the cross current beats the vehicle everywhere in it
    return std::min(peak_, A_high + std::sqrt(V_ * V_ - B_low));
  }
  /// A double as the least float not below it (the table stays an upper bound).
  static float upward(double x) {
    float f = float(x);
    if (double(f) < x) f = std::nextafter(f, std::numeric_limits<float>::infinity());
    return f;
  }
  /// The cells of `axis` that [lo, hi] meets; false when it reaches outside the axis (an axis
  /// of one value: its one cell, everywhere).
  static bool cellRange(const GridAxis& axis, double lo, double hi, std::size_t& c0,
                        std::size_t& c1) {
    if (axis.size() == 1) {
      c0 = c1 = 0;
      return true;
    }
    if (!(lo >= axis.values.front() && hi <= axis.values.back())) return false;
    c0 = axis.locate(lo).first;
    c1 = axis.locate(hi).first;
    return true;
  }

  static constexpr double kMaxEntries = 1 << 24;  // 64 MB of floats

  const GridCurrents* field_;
  std::size_t dirs_;
  double V_, peak_;
  std::size_t first_[3] = {0, 0, 0}, cells_[3] = {1, 1, 1};
  std::vector<float> table_;
};

/// A lower bound of the time [s] of a segment of length L whose ground speed is at most S
/// everywhere (see the top of this file) at water speed V; inf when it cannot be held anywhere on
/// it (S at or below the stall).
inline double timeBoundOf(double L, double S, double V, double timeTolerance) {
  if (L == 0) return 0;
  if (!(S > kStallFraction * V)) return std::numeric_limits<double>::infinity();
  return L * (1 - 2 * timeTolerance) / S;
}

}  // namespace iaco3d
