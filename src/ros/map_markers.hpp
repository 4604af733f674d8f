// iaco3d ROS front end — what RViz shows: the map (seabed mesh or occupied voxels, lattice box,
// colour legend) and the plan (refined path, raw lattice path, start, goal, live obstacles), as
// visualization_msgs markers. No node handle here: the nodelet publishes what these functions
// build, and tests call them directly.
//
// Every marker position is in frames.frame_id (Frames::toOutput), then its z is multiplied by the
// vertical exaggeration (~marker_exaggeration): z' = e·z about z = 0 of frame_id, the sea surface
// when map_origin.z is 0. Only the markers are exaggerated; ~plan and make_plan stay true.
// docs/ros.md ("RViz") lists each marker, its colours and the legend.
#pragma once

#include <geometry_msgs/Point.h>
#include <nav_msgs/Path.h>
#include <std_msgs/ColorRGBA.h>
#include <visualization_msgs/MarkerArray.h>

#include <cstddef>
#include <string>
#include <vector>

#include "../map_sources.hpp"
#include "frames.hpp"
#include "iaco3d/maps/currents.hpp"
#include "iaco3d/planners/optimal_cost.hpp"
#include "iaco3d/planners/travel_cost.hpp"

namespace iaco3d::ros1 {

/// At most this many triangles in the seabed mesh (two per grid quad): the grid is sampled every
/// seabedStride() cells beyond it. 2e5 triangles are 6e5 vertices, about 24 MB of marker.
constexpr std::size_t kMaxSeabedTriangles = 200000;
/// At most this many cubes for an OctoMap's occupied voxels: coarsened by 2 per axis beyond it.
constexpr std::size_t kMaxVoxelCubes = 100000;

/// At most this many arrows for a current field (~current_markers): the lattice's nodes are
/// sampled every currentStride() nodes per axis beyond it.
constexpr std::size_t kMaxCurrentArrows = 4000;
/// At most this many points in a path coloured by ground speed.
constexpr std::size_t kMaxSpeedSamples = 2000;

/// A point of a path (grid_frame) and the vehicle's ground speed there [m/s] (0: not holdable).
struct SpeedSample {
  Vec3 position = Vec3::Zero();
  double speed_mps = 0;
};

/// Where and how markers are drawn.
struct MarkerView {
  Frames frames;            ///< grid_frame -> frame_id
  double exaggeration = 1;  ///< vertical exaggeration of every marker, > 0
  ros::Time stamp;

  /// A grid_frame position as a marker point: in frame_id, z exaggerated.
  geometry_msgs::Point place(const Vec3& grid) const { return placeOutput(frames.toOutput(grid)); }
  /// A frame_id position as a marker point: z exaggerated.
  geometry_msgs::Point placeOutput(const Vec3& output) const;
};

/// The water-depth colour map, light yellow (t = 0, the map's shallowest water) through green and
/// blue to dark navy (t = 1, its deepest), after cmocean "deep"; t is clamped to [0, 1].
std_msgs::ColorRGBA depthColour(double t);
/// Land (z > 0): olive green at the shore (t = 0) to light brown at the highest point (t = 1).
std_msgs::ColorRGBA landColour(double t);
/// NODATA cells: flat mid grey, drawn at z = 0.
std_msgs::ColorRGBA noDataColour();

/// The sampling step [cells] that keeps a mesh of ncols x nrows cell centres within maxTriangles
/// (two triangles per quad of neighbouring samples): the smallest step s >= 1 with
/// 2·ceil((ncols-1)/s)·ceil((nrows-1)/s) <= maxTriangles.
int seabedStride(int ncols, int nrows, std::size_t maxTriangles = kMaxSeabedTriangles);

/// The seabed as a TRIANGLE_LIST (ns "seabed"), one vertex per sampled cell centre, coloured by
/// depth (depthColour over the map's own water-depth range, landColour above z = 0) and shaded by
/// the slope of the exaggerated surface; quads with a NODATA corner are flat and grey at z = 0.
visualization_msgs::Marker seabedMesh(const BathymetryGrid& grid, const MarkerView& view);

/// The seabed legend's text: the depth range of the colour map, then land and NODATA only when
/// the grid has them, then the exaggeration.
std::string seabedLegend(const BathymetryGrid& grid, double exaggeration);

/// The edges of the box the lattice's nodes span (± half a spacing), a LINE_LIST (ns "bounds").
visualization_msgs::Marker latticeBox(const LatticeGeometry& g, const MarkerView& view);

/// A text marker (ns "legend") above the lattice box's far edge showing `text` (seabedLegend's
/// for a bathymetry grid).
visualization_msgs::Marker legend(const std::string& text, const LatticeGeometry& g,
                                  const MarkerView& view);

/// The marker line width [m] for a lattice: 5 % of a horizontal spacing, and at least 1/250 of
/// the horizontal extent (about 4 px when RViz shows the whole map).
double markerWidth(const LatticeGeometry& g);

#ifdef IACO3D_HAVE_OCTOMAP
/// The occupied voxels of an OctoMap as a CUBE_LIST (ns "voxels"), coloured by height (the depth
/// colour map: highest light, lowest dark). Beyond kMaxVoxelCubes, voxels are merged into cubes of
/// 2^k voxels per axis, the smallest k that stays within the bound (a cube is shown when any voxel
/// in it is occupied). `level` returns k when given.
visualization_msgs::Marker occupiedVoxels(const OctomapMap& map, const MarkerView& view,
                                          std::size_t maxCubes = kMaxVoxelCubes,
                                          int* level = nullptr);
#endif

/// Everything static about a map, published latched on ~map_markers once per map: a DELETEALL
/// first (a new map replaces the old picture), then the seabed mesh (bathymetry) or the occupied
/// voxels (OctoMap), the lattice box and the legend.
visualization_msgs::MarkerArray mapMarkers(const AnySourceMap& map, const LatticeGeometry& g,
                                           const MarkerView& view);

/// What one plan adds, published latched on ~markers per plan: a DELETEALL, then the path shown
/// on ~plan (ns "path", positions already in frame_id), the raw lattice path behind a refined
/// one (ns "raw_path", grid_frame), start and goal (ns "start", "goal": the path's ends), and
/// the live ~cloud_in obstacle boxes (ns "obstacles", grid_frame centres, halfExtent [m]).
/// With `groundSpeed` (at least two samples: a current field) the "path" line goes through the
/// samples, each vertex coloured by its ground speed (speedColour over the samples' range), and
/// a text marker (ns "path_legend") above the path's start names the range.
visualization_msgs::MarkerArray pathMarkers(const nav_msgs::Path* path,
                                            const std::vector<Vec3>& raw,
                                            const std::vector<Vec3>& obstacles,
                                            const Vec3& halfExtent, const LatticeGeometry& g,
                                            const MarkerView& view,
                                            const std::vector<SpeedSample>& groundSpeed = {});

/// The speed colour map: blue (t = 0, slow) through cyan and yellow to red (t = 1, fast).
std_msgs::ColorRGBA speedColour(double t);

/// The vehicle's ground speed along `path` (grid_frame) through `field`: the path sampled every
/// segment's length / ceil(length / step) (step: the path's length / maxSamples, so at most about
/// maxSamples + the number of segments points), each at the time the vehicle is there
/// (travel.eta_s after `vehicle.depart_s`) and the segment's water speed (travel.water_speed_mps):
/// groundSpeed (planners/travel_cost.hpp) along the segment, 0 where the track cannot be held.
/// Empty when travel is not feasible or the path has fewer than two points.
std::vector<SpeedSample> groundSpeedAlong(const GridCurrents& field, const VehicleOptions& vehicle,
                                          const std::vector<Vec3>& path, const PathTravel& travel,
                                          std::size_t maxSamples = kMaxSpeedSamples);

/// The sampling step [nodes] that keeps a lattice of `shape` nodes within maxArrows samples: the
/// smallest s >= 1 with ceil(nx/s)·ceil(ny/s)·ceil(nz/s) <= maxArrows.
int currentStride(const Index3& shape, std::size_t maxArrows = kMaxCurrentArrows);

/// The current field at time t on the lattice's nodes, published latched on ~current_markers: a
/// DELETEALL, then (with a field) the arrows as one LINE_LIST (ns "currents": a shaft and two
/// head strokes per arrow, 6 points, every vertex coloured by the current's speed with
/// speedColour over 0 .. the field's largest speed), at most maxArrows arrows (nodes sampled
/// every currentStride() per axis; nodes with no information or no current get none), each as
/// long as 0.9 of the sample spacing at the field's largest speed; and a legend (ns
/// "currents_legend") naming the speed range, the time and the sampling. `arrows` returns the
/// number drawn when given.
visualization_msgs::MarkerArray currentMarkers(const GridCurrents* field, double t,
                                               const LatticeGeometry& g, const MarkerView& view,
                                               std::size_t maxArrows = kMaxCurrentArrows,
                                               std::size_t* arrows = nullptr);

}  // namespace iaco3d::ros1
