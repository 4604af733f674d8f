// iaco3d — a lower bound on the distance to obstacles over a regular grid of cubic cells (an exact
// Euclidean distance transform of the cells that obstacles touch), for quick and exact "free"
// answers of segment checks. Core header: standard library and Eigen only.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "iaco3d/core/types.hpp"

namespace iaco3d::detail {

/// Cells of size `cell` [m] from `origin`, shape n. mark() the closed obstacle boxes, then
/// finish(); lowerBound(p) is then at most the distance from p to every marked box, and to
/// anything outside the grid (which may be an obstacle the grid does not hold).
///
/// The bound of a cell v is the distance between v and the nearest marked cell u (the gap
/// between the two cubes, s·sqrt(Σ max(0, |Δ| − 1)²)): that is the squared Euclidean distance
/// transform (Felzenszwalb–Huttenlocher, exact on integers) of the marked cells grown by one cell
/// along every axis. Marking every cell a box touches makes the bound conservative.
class DistanceField {
 public:
  DistanceField(const Vec3& origin, double cell, const Eigen::Array3i& n)
      : origin_(origin), s_(cell), n_(n), mark_(std::size_t(n.prod()), 0) {}

  const Vec3& origin() const { return origin_; }
  double cell() const { return s_; }
  const Eigen::Array3i& shape() const { return n_; }

  /// Marks every cell the closed box [lo, hi] touches.
  void mark(const Vec3& lo, const Vec3& hi) {
    Eigen::Array3i a, b;
    for (int d = 0; d < 3; ++d) {
      // A face within rounding of a cell boundary marks the cell beyond it too.
      const double l = std::floor((lo[d] - origin_[d]) / s_ - 1e-6);
      const double h = std::floor((hi[d] - origin_[d]) / s_ + 1e-6);
      if (h < 0 || l > n_[d] - 1) return;
      a[d] = int(std::max(l, 0.0));
      b[d] = int(std::min(h, double(n_[d] - 1)));
    }
    for (int k = a[2]; k <= b[2]; ++k)
      for (int j = a[1]; j <= b[1]; ++j)
        std::fill_n(mark_.begin() + std::ptrdiff_t(at(a[0], j, k)), b[0] - a[0] + 1, 1);
  }

  /// Computes the bounds from the marks.
  void finish() {
    grow();
    std::vector<double> d2(mark_.size());
    for (std::size_t c = 0; c < mark_.size(); ++c) d2[c] = mark_[c] ? 0.0 : kFar;
    for (int axis = 0; axis < 3; ++axis) transformAlong(axis, d2);
    bound_.resize(d2.size());
    for (int k = 0; k < n_[2]; ++k)
      for (int j = 0; j < n_[1]; ++j)
        for (int i = 0; i < n_[0]; ++i) {
          const std::size_t c = at(i, j, k);
          // Cells of the grid's outer layer may border an obstacle outside it.
          const int edge = std::min({i, j, k, n_[0] - 1 - i, n_[1] - 1 - j, n_[2] - 1 - k});
          const double b = std::min(std::sqrt(d2[c]), double(edge)) * s_;
          bound_[c] = float(std::max(0.0, b * (1 - 1e-6) - 1e-9));  // rounded down, safely
        }
    mark_.clear();
    mark_.shrink_to_fit();
  }

  /// A lower bound [m] on the distance from p to every marked box; 0 outside the grid.
  double lowerBound(const Vec3& p) const {
    Eigen::Array3i c;
    for (int d = 0; d < 3; ++d) {
      const double f = std::floor((p[d] - origin_[d]) / s_);
      if (!(f >= 0 && f < n_[d])) return 0;
      c[d] = int(f);
    }
    // p may lie an ulp outside the cell found; the cell's bound is shrunk by far more.
    return bound_[at(c[0], c[1], c[2])];
  }

  /// True when every point of the segment a–b is at least `need` [m] from every marked box
  /// (and more than 0 when need is 0): decided from the bounds of pieces of at most one cell.
  bool segmentClears(const Vec3& a, const Vec3& b, double need) const {
    const double len = (b - a).norm();
    const int pieces = std::max(1, int(std::ceil(len / s_)));
    if (pieces > 64) return false;  // long segments: left to the exact test
    const double radius = 0.5 * len / pieces;
    for (int i = 0; i < pieces; ++i) {
      const Vec3 m = a + ((i + 0.5) / pieces) * (b - a);
      const double clear = lowerBound(m) - radius;
      if (!(clear >= need && clear > 0)) return false;
    }
    return true;
  }

 private:
  static constexpr double kFar = 1e30;

  std::size_t at(int i, int j, int k) const {
    return (std::size_t(k) * std::size_t(n_[1]) + std::size_t(j)) * std::size_t(n_[0]) +
           std::size_t(i);
  }
  /// Grows the marks by one cell along every axis (a 3 × 3 × 3 dilation, one axis at a time).
  void grow() {
    for (int axis = 0; axis < 3; ++axis) {
      const std::vector<std::uint8_t> before = mark_;
      const std::size_t stride = axis == 0   ? 1
                                 : axis == 1 ? std::size_t(n_[0])
                                             : std::size_t(n_[0]) * n_[1];
      for (int k = 0; k < n_[2]; ++k)
        for (int j = 0; j < n_[1]; ++j)
          for (int i = 0; i < n_[0]; ++i) {
            const int x = axis == 0 ? i : axis == 1 ? j : k;
            const std::size_t c = at(i, j, k);
            if (before[c]) continue;
            if ((x > 0 && before[c - stride]) || (x + 1 < n_[axis] && before[c + stride]))
              mark_[c] = 1;
          }
    }
  }
  /// The exact 1D squared distance transform (lower envelope of parabolas) along one axis.
  void transformAlong(int axis, std::vector<double>& d2) const {
    const int n = n_[axis];
    const std::size_t stride = axis == 0   ? 1
                               : axis == 1 ? std::size_t(n_[0])
                                           : std::size_t(n_[0]) * n_[1];
    const auto len = static_cast<std::size_t>(n);
    std::vector<double> f(len + 1), z(len + 1), out(len);
    std::vector<int> v(len + 1);
    const int o1 = axis == 0 ? 1 : 0, o2 = axis == 2 ? 1 : 2;  // the two other axes
    for (int q = 0; q < n_[o2]; ++q)
      for (int p = 0; p < n_[o1]; ++p) {
        Eigen::Array3i start(0, 0, 0);
        start[o1] = p;
        start[o2] = q;
        const std::size_t base = at(start[0], start[1], start[2]);
        for (int x = 0; x < n; ++x) f[std::size_t(x)] = d2[base + std::size_t(x) * stride];
        envelope(f.data(), n, v.data(), z.data(), out.data());
        for (int x = 0; x < n; ++x) d2[base + std::size_t(x) * stride] = out[std::size_t(x)];
      }
  }
  static void envelope(const double* f, int n, int* v, double* z, double* out) {
    int k = -1;
    for (int q = 0; q < n; ++q) {
      if (f[q] >= kFar) continue;
      double sInt = -std::numeric_limits<double>::infinity();
      while (k >= 0) {
        sInt = ((f[q] + double(q) * q) - (f[v[k]] + double(v[k]) * v[k])) / (2.0 * (q - v[k]));
        if (sInt > z[k]) break;
        --k;
      }
      ++k;
      v[k] = q;
      z[k] = k == 0 ? -std::numeric_limits<double>::infinity() : sInt;
      z[k + 1] = std::numeric_limits<double>::infinity();
    }
    if (k < 0) {
      std::fill_n(out, n, kFar);
      return;
    }
    int j = 0;
    for (int q = 0; q < n; ++q) {
      while (z[j + 1] < q) ++j;
      const double d = double(q - v[j]);
      out[q] = d * d + f[v[j]];
    }
  }

  Vec3 origin_;
  double s_;
  Eigen::Array3i n_;
  std::vector<std::uint8_t> mark_;
  std::vector<float> bound_;
};

}  // namespace iaco3d::detail
