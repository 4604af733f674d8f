// iaco3d — the OctoMap source's options and its planning box, without OctoMap's headers, so
// front ends and option tables can name them in builds without OctoMap.
#pragma once

#include <cstdint>

#include "iaco3d/core/options.hpp"
#include "iaco3d/core/types.hpp"

namespace iaco3d {

/// What unknown space (no leaf of the tree covers it) means for the vehicle.
enum class UnknownSpace : std::uint8_t {
  kOccupied = 0,  ///< unknown is an obstacle: the safe default
  kFree = 1,      ///< unknown is navigable
};

/// Feasibility rules of the OctoMap source.
struct OctomapOptions {
  /// Minimum distance [m] between the vehicle's reference point and any obstacle voxel.
  double clearance = 0.0;
  UnknownSpace unknown = UnknownSpace::kOccupied;

  template <class V>
  void visit(V&& v) {
    v(clearance, FieldInfo{"clearance", "m", 0, 1e5, "minimum distance to any obstacle voxel"});
    v(unknown,
      FieldInfo{"unknown", "", 0, 1, "unknown space inside the bounds is", {"occupied", "free"}});
  }
  void validate() { detail::validateFields("octomap", *this); }
};

/// A closed axis-aligned box [min, max] [m].
struct Box3 {
  Vec3 min = Vec3::Zero();
  Vec3 max = Vec3::Zero();

  bool contains(const Vec3& p) const {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  }
  /// True when the box has a positive extent along every axis.
  bool solid() const { return (max.array() > min.array()).all(); }
  Box3 intersection(const Box3& o) const { return {min.cwiseMax(o.min), max.cwiseMin(o.max)}; }
  bool overlaps(const Box3& o) const {
    return (min.array() <= o.max.array()).all() && (max.array() >= o.min.array()).all();
  }
};

}  // namespace iaco3d
