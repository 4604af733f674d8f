// iaco3d — what a front end asks of a map source beyond planning on it (issue 20 item 6): where
// its coordinates lie (bounds, and the lower-left corner a local output frame starts at), what
// they are (the frame named for its coordinate system), and which cells show it (a seabed height
// grid, or an octree's occupied voxels). The ROS node (src/ros/frames.hpp, map_loading.cpp,
// map_markers.cpp, planner_nodelet.cpp) reads only these, so a new map source needs no edit there.
//
// A map source specialises MapTraits for its Map type, in this header or in its own (as
// maps/octomap.hpp does for OctomapMap):
//   static constexpr const char* kFrame;     // the grid frame ~grid_frame "auto" names
//   static constexpr MapCells kCells;        // how the map is drawn
//   static Box3 bounds(const Map&);          // the box its lattice may span [m]
//   // kCells = kSeabedGrid: static const BathymetryGrid& seabed(const Map&);
//   // kCells = kOctree:     static const OctomapMap& octree(const Map&);
// A Map without a specialisation does not compile where a front end asks for its traits.
#pragma once

#include <algorithm>
#include <cmath>

#include "iaco3d/core/types.hpp"
#include "iaco3d/maps/bathymetry.hpp"
#include "iaco3d/maps/octomap_options.hpp"

namespace iaco3d {

/// The cells that show a map (the ROS node's ~map_markers draws them).
enum class MapCells : std::uint8_t {
  kSeabedGrid = 0,  ///< a seabed height grid (BathymetryGrid): a mesh coloured by depth
  kOctree = 1,      ///< an octree's occupied voxels (OctomapMap): cubes coloured by height
};

/// What a front end asks of a map type: specialised per map source (see the top of this file).
template <class Map>
struct MapTraits;

/// Bathymetry grids: UTM metres (GDAL reprojects a non-metric raster to UTM), drawn as the seabed.
template <>
struct MapTraits<BathymetryMap> {
  static constexpr const char* kFrame = "utm";
  static constexpr MapCells kCells = MapCells::kSeabedGrid;
  /// The grid's cells (their outer edges) from its lowest point (or z = 0) up to the sea surface.
  static Box3 bounds(const BathymetryMap& m) {
    const BathymetryGrid& g = m.grid();
    double lowest = 0;
    for (Eigen::Index c = 0; c < g.elevation.size(); ++c)
      if (std::isfinite(g.elevation(c))) lowest = std::min(lowest, g.elevation(c));
    return {Vec3(g.xll, g.yll, lowest),
            Vec3(g.xll + g.ncols() * g.cell, g.yll + g.nrows() * g.cell, 0)};
  }
  static const BathymetryGrid& seabed(const BathymetryMap& m) { return m.grid(); }
};

/// The default origin of a local output frame: the min corner (x, y) of the map's bounds at z = 0,
/// the sea surface (a bathymetry grid: xllcorner, yllcorner, the corner of its first cell, not
/// its centre; an OctoMap tree: the min corner of its planning bounds).
template <class Map>
Vec3 lowerLeftCorner(const Map& m) {
  const Box3 b = MapTraits<Map>::bounds(m);
  return Vec3(b.min.x(), b.min.y(), 0);
}

/// The frame named for what the map's coordinates are (MapTraits::kFrame).
template <class Map>
const char* gridFrameName(const Map&) {
  return MapTraits<Map>::kFrame;
}

}  // namespace iaco3d
