// iaco3d ROS front end — a bathymetry map from topics (~elevation + ~elevation_info): a
// sensor_msgs/Image of seabed elevations (32FC1, metres, z up, NaN = NODATA) georeferenced by a
// nav_msgs/MapMetaData (cell size, width, height, the lower-left corner of the first cell in
// grid_frame), checked and built like an ESRI ASCII grid from ~map_file.
#pragma once

#include <nav_msgs/MapMetaData.h>
#include <sensor_msgs/Image.h>

#include <string>

#include "map_loading.hpp"

namespace iaco3d::ros1 {

/// The elevation image as a bathymetry grid: pixel (column c, row r) is the cell whose centre is
/// at origin + ((c + ½)·resolution, (r + ½)·resolution), row 0 at the origin's y (south), the
/// layout of nav_msgs/OccupancyGrid's data under the same MapMetaData.
/// @throw MapError naming `what` and the fault: encoding other than 32FC1, a size that differs
///        from the info's, a step or data size that does not match, more than
///        BathymetryGrid::kMaxCells cells, an infinite elevation, a rotated origin, a
///        non-finite corner or cell size, every cell NODATA.
BathymetryGrid elevationGrid(const sensor_msgs::Image& image, const nav_msgs::MapMetaData& info,
                             const std::string& what);

/// elevationGrid as a map with its lattice, with the node's map parameters (clearance,
/// min_depth, levels, spacing), like loadBaseMap of a grid file.
/// @throw InvalidInput / MapError naming the problem (the caller's map is untouched).
BaseMap elevationMessageToMap(const Config& c, const sensor_msgs::Image& image,
                              const nav_msgs::MapMetaData& info, const std::string& what);

}  // namespace iaco3d::ros1
