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
#include "iaco3d/maps/map_traits.hpp"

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

// The default map_origin of a map and the frame ~grid_frame "auto" names come from the map
// source's traits (iaco3d/maps/map_traits.hpp: lowerLeftCorner, gridFrameName), not from here.

}  // namespace iaco3d::ros1
