// iaco3d — a composite map: any base map plus a set of obstacle points (e.g. the occupied points
// of a live sensor cloud), each inflated to an axis-aligned box. Core header: std and Eigen only.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "iaco3d/search/lattice.hpp"

namespace iaco3d {

/// Base map + obstacle points. A position is free when the base map says so and it lies outside
/// every obstacle box [o − half_extent, o + half_extent]; a segment is free when the base map's
/// segment check passes and the segment misses every box (exact slab test, no sampling).
/// Boxes rather than spheres because lattices are anisotropic (km across, metres vertically):
/// half_extent = spacing / 2 makes a point block exactly the lattice cell it falls in.
template <class Base>
class ObstacleMap {
  static_assert(IsMap<Base>::value,
                "iaco3d::ObstacleMap<Base>: Base needs isFree(Vec3), isSegmentFree(Vec3, Vec3) and "
                "whyNotFree(Vec3) const members");

 public:
  /// @param base       the static map (shared, not copied)
  /// @param points     obstacle points [m], in the base map's frame; non-finite points are dropped
  /// @param halfExtent half size of each obstacle box along x, y, z [m], each finite and > 0
  /// @throw InvalidInput when halfExtent is not usable or base is null
  ObstacleMap(std::shared_ptr<const Base> base, std::vector<Vec3> points, const Vec3& halfExtent)
      : base_(std::move(base)), half_(halfExtent) {
    if (!base_) throw InvalidInput("ObstacleMap: the base map is null");
    if (!half_.allFinite() || (half_.array() <= 0).any())
      throw InvalidInput("obstacle half extent " + detail::str(half_) +
                         " is invalid: each component must be a finite number > 0 m");
    cell_ = 2 * half_;
    points_.reserve(points.size());
    for (const Vec3& p : points)
      if (p.allFinite()) points_.push_back(p);
    for (std::size_t n = 0; n < points_.size(); ++n) buckets_[key(cellOf(points_[n]))].push_back(n);
  }

  const Base& base() const { return *base_; }
  const std::vector<Vec3>& points() const { return points_; }
  const Vec3& halfExtent() const { return half_; }

  bool isFree(const Vec3& p) const { return base_->isFree(p) && obstacleAt(p) < 0; }

  std::string whyNotFree(const Vec3& p) const {
    std::string why = base_->whyNotFree(p);
    if (!why.empty()) return why;
    const long n = obstacleAt(p);
    if (n >= 0)
      return "it is within " + detail::str(half_) + " m of the obstacle point " +
             detail::str(points_[std::size_t(n)]);
    return "";
  }

  bool isSegmentFree(const Vec3& a, const Vec3& b) const {
    if (!base_->isSegmentFree(a, b)) return false;
    if (points_.empty()) return true;
    // Every box that can touch the segment has its point inside the segment's bounding box
    // grown by half_extent; the buckets are 2·half_extent wide, so visit those cells.
    const Vec3 lo = a.cwiseMin(b) - half_, hi = a.cwiseMax(b) + half_;
    const Eigen::Array3i c0 = cellOf(lo), c1 = cellOf(hi);
    const long long cells =
        (long long)(c1[0] - c0[0] + 1) * (c1[1] - c0[1] + 1) * (c1[2] - c0[2] + 1);
    if (cells > (long long)buckets_.size()) {  // long segment, few points: scan the points
      for (const Vec3& o : points_)
        if (segmentHitsBox(a, b, o)) return false;
      return true;
    }
    for (int i = c0[0]; i <= c1[0]; ++i)
      for (int j = c0[1]; j <= c1[1]; ++j)
        for (int k = c0[2]; k <= c1[2]; ++k) {
          const auto it = buckets_.find(key(Eigen::Array3i(i, j, k)));
          if (it == buckets_.end()) continue;
          for (std::size_t n : it->second)
            if (segmentHitsBox(a, b, points_[n])) return false;
        }
    return true;
  }

 private:
  Eigen::Array3i cellOf(const Vec3& p) const {
    return (p.array() / cell_.array()).floor().template cast<int>();
  }
  static std::uint64_t key(const Eigen::Array3i& c) {
    const auto u = [](int v) { return std::uint64_t(std::uint32_t(v) & 0x1FFFFFu); };
    return (u(c[0]) << 42) | (u(c[1]) << 21) | u(c[2]);
  }
  bool inBox(const Vec3& p, const Vec3& o) const {
    return ((p - o).cwiseAbs().array() <= half_.array()).all();
  }
  /// Index of an obstacle whose box holds p, or −1.
  long obstacleAt(const Vec3& p) const {
    if (points_.empty() || !p.allFinite()) return -1;
    const Eigen::Array3i c = cellOf(p);
    for (int i = -1; i <= 1; ++i)
      for (int j = -1; j <= 1; ++j)
        for (int k = -1; k <= 1; ++k) {
          const auto it = buckets_.find(key(c + Eigen::Array3i(i, j, k)));
          if (it == buckets_.end()) continue;
          for (std::size_t n : it->second)
            if (inBox(p, points_[n])) return long(n);
        }
    return -1;
  }
  /// Slab test: does the closed segment a–b meet the closed box around o?
  bool segmentHitsBox(const Vec3& a, const Vec3& b, const Vec3& o) const {
    double t0 = 0, t1 = 1;
    for (int d = 0; d < 3; ++d) {
      const double lo = o[d] - half_[d], hi = o[d] + half_[d], delta = b[d] - a[d];
      if (delta == 0) {
        if (a[d] < lo || a[d] > hi) return false;
        continue;
      }
      double ta = (lo - a[d]) / delta, tb = (hi - a[d]) / delta;
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
      if (t0 > t1) return false;
    }
    return true;
  }

  std::shared_ptr<const Base> base_;
  Vec3 half_;
  Vec3 cell_;
  std::vector<Vec3> points_;
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> buckets_;
};

}  // namespace iaco3d
