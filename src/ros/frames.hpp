// iaco3d ROS front end — the frames of REP 105 as the node uses them.
//
// The map source's own coordinates (UTM metres for a bathymetry grid, the tree's frame for an
// OctoMap) are the frame `grid_frame` (~grid_frame, default "utm"). Every output (~plan,
// make_plan, ~markers, bounds) is in `frame_id` (~frame_id, default "map"), a local frame whose
// origin is `map_origin` in grid coordinates (~map_origin, default: the grid's lower-left corner
// at z = 0), with axes parallel to the grid's. The node publishes the static transform
// grid_frame -> frame_id, so inputs in either frame (or any frame tf2 can reach) are accepted.
// Local coordinates keep RViz (float32) and controllers away from 5e6 m magnitudes.
//
// The planner itself runs in grid coordinates; these two functions are the only conversions.
#pragma once

#include <string>

#include "iaco3d/core/types.hpp"
#include "iaco3d/maps/bathymetry.hpp"
#ifdef IACO3D_HAVE_OCTOMAP
#include "iaco3d/maps/octomap.hpp"
#endif

namespace iaco3d::ros1 {

struct Frames {
  std::string grid_frame = "utm";  ///< the map source's coordinates
  std::string frame_id = "map";    ///< local output frame
  Vec3 map_origin = Vec3::Zero();  ///< frame_id's origin in grid_frame [m]

  /// A position in grid_frame expressed in frame_id.
  Vec3 toOutput(const Vec3& grid) const { return grid - map_origin; }
  /// A position in frame_id expressed in grid_frame.
  Vec3 toGrid(const Vec3& output) const { return output + map_origin; }
};

/// The default map_origin of a bathymetry grid: its lower-left corner (xllcorner, yllcorner, the
/// corner of the first cell, not its centre) at z = 0, the sea surface.
inline Vec3 lowerLeftCorner(const BathymetryMap& m) { return Vec3(m.grid().xll, m.grid().yll, 0); }
#ifdef IACO3D_HAVE_OCTOMAP
/// The default map_origin of an OctoMap tree: the min corner (x, y) of its planning bounds (by
/// default the tree's known box) at z = 0.
inline Vec3 lowerLeftCorner(const OctomapMap& m) {
  return Vec3(m.bounds().min.x(), m.bounds().min.y(), 0);
}
#endif

}  // namespace iaco3d::ros1
