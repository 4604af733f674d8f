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

namespace iaco3d::ros1 {

/// At most this many triangles in the seabed mesh (two per grid quad): the grid is sampled every
/// seabedStride() cells beyond it. 2e5 triangles are 6e5 vertices, about 24 MB of marker.
constexpr std::size_t kMaxSeabedTriangles = 200000;
/// At most this many cubes for an OctoMap's occupied voxels: coarsened by 2 per axis beyond it.
constexpr std::size_t kMaxVoxelCubes = 100000;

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
visualization_msgs::MarkerArray pathMarkers(const nav_msgs::Path* path,
                                            const std::vector<Vec3>& raw,
                                            const std::vector<Vec3>& obstacles,
                                            const Vec3& halfExtent, const LatticeGeometry& g,
                                            const MarkerView& view);

}  // namespace iaco3d::ros1
