// iaco3d — exact Euclidean distances from the points of a regular sample grid to a set of closed
// boxes, and the lower bounds and segment proofs they give (sphere tracing), for quick and exact
// "free" answers of segment checks. Core header: standard library and Eigen only.
#pragma once

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "iaco3d/core/parallel.hpp"
#include "iaco3d/core/types.hpp"

namespace iaco3d::detail {

/// Sample points every `spacing` h [m] from `origin`, shape n points. mark() the closed obstacle
/// boxes, then finish(); D(q), the distance from sample q to the nearest marked box (and to the
/// border of the grid, beyond which an obstacle the grid does not hold may lie), is then exact.
///
/// Exact, because a box is first grown outward to the sample grid (faces already on it, as the
/// voxel faces of an OctoMap tree are at h = resolution / 2, stay put): the point of such a box
/// nearest to a sample is a sample, so D is the Euclidean distance transform of the samples
/// inside the boxes (Felzenszwalb–Huttenlocher, exact on integers). Growing only brings boxes
/// nearer, so D never exceeds the true distance.
///
/// A point p, its nearest sample q: dist(p, boxes) >= D(q) − |p − q| (distance is 1-Lipschitz):
/// lowerBound(p). A segment is proven clear by sphere tracing: the ball of radius
/// lowerBound(p) − need around a point p keeps `need`, so the trace steps by that much.
class DistanceField {
 public:
  DistanceField(const Vec3& origin, double spacing, const Eigen::Array3i& n)
      : origin_(origin),
        h_(spacing),
        inv_(1 / spacing),
        n_(n),
        d2_(std::size_t(n.prod()), kUnset),
        serial_(nextSerial()) {}

  const Vec3& origin() const { return origin_; }
  double spacing() const { return h_; }
  const Eigen::Array3i& shape() const { return n_; }

  /// Marks every sample of the closed box [lo, hi] grown outward to the sample grid (a face
  /// within a millionth of a spacing of a sample plane counts as on it; lowerBound() gives that
  /// millionth back).
  void mark(const Vec3& lo, const Vec3& hi) {
    Eigen::Array3i a, b;
    for (int d = 0; d < 3; ++d) {
      const double l = std::floor((lo[d] - origin_[d]) * inv_ + 1e-6);
      const double u = std::ceil((hi[d] - origin_[d]) * inv_ - 1e-6);
      if (u < 0 || l > n_[d] - 1) return;
      a[d] = int(std::max(l, 0.0));
      b[d] = int(std::min(u, double(n_[d] - 1)));
    }
    for (int k = a[2]; k <= b[2]; ++k)
      for (int j = a[1]; j <= b[1]; ++j)
        std::fill_n(d2_.begin() + std::ptrdiff_t(at(a[0], j, k)), b[0] - a[0] + 1, 0);
  }

  /// Computes D from the marks (in place: one 16-bit squared distance a sample), on up to
  /// `threads` threads (0: all cores); the result does not depend on the thread count.
  void finish(int threads = 0) {
    parallelFor(std::size_t(n_[2]), threads, [&](std::size_t k) {
      for (int j = 0; j < n_[1]; ++j) nearestAlongRow(at(0, j, int(k)));
    });
    parallelFor(std::size_t(n_[2]), threads, [&](std::size_t k) {
      LineBuffers buf(n_[1]);
      for (int i = 0; i < n_[0]; ++i) transformLine(at(i, 0, int(k)), n_[1], stride(1), buf);
    });
    parallelFor(std::size_t(n_[1]), threads, [&](std::size_t j) {
      LineBuffers buf(n_[2]);
      for (int i = 0; i < n_[0]; ++i) transformLine(at(i, int(j), 0), n_[2], stride(2), buf);
    });
    parallelFor(std::size_t(n_[2]), threads, [&](std::size_t k) { capPlane(int(k)); });
  }

  /// D(q) [m] of sample (i, j, k).
  double sampleDistance(int i, int j, int k) const {
    return std::sqrt(double(d2_[at(i, j, k)])) * h_;
  }

  /// A lower bound [m] on the distance from p to every marked box (and to the grid's border);
  /// 0 outside the grid.
  double lowerBound(const Vec3& p) const {
    std::size_t c = 0;
    double gap2 = 0;  // |p − q|² for the nearest sample q
    for (int d = 2; d >= 0; --d) {
      const double f = (p[d] - origin_[d]) * inv_ + 0.5;
      if (!(f >= 0 && f < n_[d])) return 0;
      const int i = int(f);  // f >= 0: truncation is the floor
      const double e = p[d] - (origin_[d] + i * h_);
      gap2 += e * e;
      c = c * std::size_t(n_[d]) + std::size_t(i);
    }
    const double b = std::sqrt(double(d2_[c])) * h_ - std::sqrt(gap2);
    // Rounded down safely: the millionth of mark(), and far more than the rounding above.
    return std::max(0.0, b * (1 - 1e-9) - 4e-6 * h_);
  }

  /// True when every point of the segment a–b is at least `need` [m] from every marked box and
  /// more than 0 from it; false says nothing (the trace stalled, or took too many steps).
  /// Sphere tracing from both ends: [0, ta] and [tb, len] are proven, each step proves the ball
  /// around the next point of one side. The bound at a is kept per thread: a search graph asks
  /// for every move of a node in turn.
  bool segmentClears(const Vec3& a, const Vec3& b, double need) const {
    const double keep = std::max(need, 1e-6 * h_);  // > 0 even when need is 0
    const double ra = startBound(a) - keep;
    if (!(ra >= 0)) return false;
    const double len2 = (b - a).squaredNorm();
    if (ra * ra >= len2) return true;  // the ball around a holds the whole segment
    const double len = std::sqrt(len2);
    const double minStep = 1e-3 * h_;
    const Vec3 dir = (b - a) / len;
    double ta = ra, tb = len;  // arc lengths [m] from a
    for (int step = 1; step < kMaxSteps; ++step) {
      const bool fromA = step % 2 == 0;
      const double r = lowerBound(a + (fromA ? ta : tb) * dir) - keep;  // its ball keeps `keep`
      if (!(r >= 0)) return false;
      (fromA ? ta : tb) += fromA ? r : -r;
      if (ta >= tb) return true;
      if (r < minStep) return false;  // grazing: left to the exact test
    }
    return false;
  }

 private:
  /// Squared distances [h²] are capped here (still a lower bound): 250 samples.
  static constexpr std::uint16_t kCap2 = 250u * 250u;
  /// While finish() runs: "not marked" / "at least kCap2 away".
  static constexpr std::uint16_t kUnset = 0xFFFF;
  static constexpr int kMaxSteps = 256;

  static std::uint64_t nextSerial() {
    static std::atomic<std::uint64_t> serial{0};
    return ++serial;
  }
  /// lowerBound(a), remembered per thread for the last start point of this field.
  double startBound(const Vec3& a) const {
    struct Last {
      std::uint64_t serial = 0;
      Vec3 a = Vec3::Zero();
      double bound = 0;
    };
    thread_local Last last;
    if (last.serial != serial_ || last.a != a) last = Last{serial_, a, lowerBound(a)};
    return last.bound;
  }

  std::size_t at(int i, int j, int k) const {
    return (std::size_t(k) * std::size_t(n_[1]) + std::size_t(j)) * std::size_t(n_[0]) +
           std::size_t(i);
  }
  std::size_t stride(int axis) const {
    return axis == 0 ? 1 : axis == 1 ? std::size_t(n_[0]) : std::size_t(n_[0]) * n_[1];
  }
  static std::uint16_t capped(double d2) { return d2 >= kCap2 ? kUnset : std::uint16_t(d2); }

  /// Squared distance [h²] along x to the nearest marked sample (0) of the row from `base`.
  void nearestAlongRow(std::size_t base) {
    const int n = n_[0];
    std::uint16_t* row = d2_.data() + base;
    long long last = -(1LL << 20);
    for (int i = 0; i < n; ++i) {
      if (row[i] == 0) last = i;
      row[i] = capped(double(i - last) * double(i - last));
    }
    last = 1LL << 20;
    for (int i = n - 1; i >= 0; --i) {
      if (row[i] == 0) last = i;
      row[i] = std::min(row[i], capped(double(last - i) * double(last - i)));
    }
  }

  /// Work space of transformLine for lines of n samples.
  struct LineBuffers {
    explicit LineBuffers(int n) : f(std::size_t(n)), z(std::size_t(n) + 1), v(std::size_t(n)) {}
    std::vector<double> f, z;
    std::vector<int> v;
  };

  /// The exact 1D squared distance transform (lower envelope of parabolas) of one line; values
  /// of kCap2 and more stay kUnset (they are skipped: what they would give is capped anyway).
  void transformLine(std::size_t base, int n, std::size_t step, LineBuffers& buf) {
    double* f = buf.f.data();
    double* z = buf.z.data();
    int* v = buf.v.data();
    for (int x = 0; x < n; ++x) f[x] = double(d2_[base + std::size_t(x) * step]);
    int k = -1;
    for (int q = 0; q < n; ++q) {
      if (f[q] >= kUnset) continue;
      double s = -std::numeric_limits<double>::infinity();
      while (k >= 0) {
        s = ((f[q] + double(q) * q) - (f[v[k]] + double(v[k]) * v[k])) / (2.0 * (q - v[k]));
        if (s > z[k]) break;
        --k;
      }
      ++k;
      v[k] = q;
      z[k] = k == 0 ? -std::numeric_limits<double>::infinity() : s;
      z[k + 1] = std::numeric_limits<double>::infinity();
    }
    if (k < 0) return;  // nothing near on this line: every value stays kUnset
    int j = 0;
    for (int q = 0; q < n; ++q) {
      while (z[j + 1] < q) ++j;
      const double d = double(q - v[j]);
      d2_[base + std::size_t(q) * step] = capped(d * d + f[v[j]]);
    }
  }

  /// Caps D² of plane k by kCap2 and by the squared distance to the grid's border.
  void capPlane(int k) {
    for (int j = 0; j < n_[1]; ++j)
      for (int i = 0; i < n_[0]; ++i) {
        const long long e = std::min({i, j, k, n_[0] - 1 - i, n_[1] - 1 - j, n_[2] - 1 - k});
        std::uint16_t& v = d2_[at(i, j, k)];
        v = std::uint16_t(std::min<long long>({v == kUnset ? kCap2 : v, e * e, kCap2}));
      }
  }

  Vec3 origin_;
  double h_, inv_;
  Eigen::Array3i n_;
  std::vector<std::uint16_t> d2_;  ///< D² [h²] of every sample (marks while building)
  std::uint64_t serial_;           ///< tells fields apart in the per-thread cache
};

}  // namespace iaco3d::detail
