// iaco3d ROS front end — sensor_msgs/PointCloud2 to obstacle points, with the layout validated.
//
// Kept apart from the nodelet (no node handle, no master) so that unit tests and the libFuzzer
// harness call it directly.
#pragma once

#include <sensor_msgs/PointCloud2.h>

#include <Eigen/Geometry>
#include <vector>

#include "iaco3d/core/types.hpp"

namespace iaco3d::ros1 {

/// The points of `cloud`, each mapped by `toFrame` (cloud frame -> planning frame) [m].
///
/// Accepted layout: fields "x", "y" and "z", each FLOAT32 or FLOAT64 with count >= 1 (the first
/// element is read), lying inside point_step; point_step > 0; row_step >= width * point_step
/// (padding at the end of a row is allowed); data.size() == row_step * height; the byte order of
/// this machine (is_bigendian). A cloud with no points (width * height == 0 and no data) is
/// accepted without fields: it clears the obstacles. Points with a NaN or infinite coordinate
/// are skipped (organised clouds mark missing returns so).
/// @throw InvalidInput naming the field or layout value that is wrong and what is allowed.
std::vector<Vec3> cloudToPoints(const sensor_msgs::PointCloud2& cloud,
                                const Eigen::Isometry3d& toFrame);

}  // namespace iaco3d::ros1
