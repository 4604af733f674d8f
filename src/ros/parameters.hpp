// iaco3d ROS front end — reading and validating every parameter in one place.
#pragma once

#include <ros/node_handle.h>

#include <string>
#include <vector>

#include "options_table.hpp"

namespace iaco3d::ros1 {

/// Everything the planner node is configured with.
struct Config {
  std::string map_file;  ///< ~map_file: bathymetry grid (.asc, GDAL rasters) or OctoMap .bt/.ot
  NodeOptions node;
  BathymetryOptions map;  ///< clearance applies to OctoMap trees too
#ifdef IACO3D_HAVE_OCTOMAP
  OctomapOptions octomap;  ///< its clearance is ignored: map.clearance is used
#endif
  std::string preset = "default";  ///< ~preset: the planner options before the parameters
  PlannerOptions planner;          ///< every planner option (colony options held once)
  RefineOptions refine;            ///< path refinement and vehicle limits
  /// ~currents_file: a CF NetCDF current field ("" = still water; ~load_currents changes it)
  std::string currents_file;
  VehicleOptions vehicle;        ///< speed through the water, objective, departure (currents)
  CurrentsFileOptions currents;  ///< how a currents file is read (outside, target EPSG)
  /// ~test_inject_fault (tests only, docs/ros.md): every request throws inside the planner, so
  /// that the INTERNAL_ERROR path (status "error") is reached by a rostest. Never set it on a
  /// vehicle.
  bool test_inject_fault = false;
};

/// Reads every parameter of the private namespace `pnh` from the tables, with the library's
/// defaults for the ones not set, and validates them.
/// @throw InvalidInput naming the parameter (fully resolved), its value and the allowed range
///        or type, for the first bad one.
Config readParameters(const ros::NodeHandle& pnh);

/// Names of parameters under `pnh` that no table knows (typos), fully resolved.
std::vector<std::string> unknownParameters(const ros::NodeHandle& pnh);

}  // namespace iaco3d::ros1
