// iaco3d ROS front end — the map the node plans on: loading it (at start-up from ~map_file, at run
// time through ~load_map) and describing it on ~map_bounds.
#pragma once

#include <ros/time.h>

#include <memory>
#include <string>

#include "../map_sources.hpp"
#include "frames.hpp"
#include "iaco3d/MapBounds.h"
#include "iaco3d/maps/any_map.hpp"
#include "parameters.hpp"

namespace iaco3d::ros1 {

/// A map loaded from a file, with its lattice: what the node plans on before ~cloud_in obstacles.
struct BaseMap {
  std::shared_ptr<const AnyMap> map;
  Lattice lattice;
  std::string file;            ///< the file it came from
  std::string source;          ///< kName of the map source that read it ("bathymetry", "octomap")
  Vec3 corner = Vec3::Zero();  ///< its lower-left corner at z = 0: the default map_origin
  std::string grid_frame;      ///< the frame ~grid_frame "auto" names (MapTraits::kFrame)
  std::shared_ptr<const AnySourceMap> typed;  ///< the same map by its own type (~map_markers)
};

/// The map-source options (src/map_sources.hpp) of `file` with the node's map parameters
/// (clearance, min_depth, unknown, levels, spacing) and the given raster options.
MapSourceOptions mapSourceOptions(const Config& c, const std::string& file,
                                  const RasterOptions& raster = {});

/// Loads `file` through the map-source registry with the node's map parameters. Anything but a
/// regular file (after symlinks: a FIFO, a device such as /dev/zero, a directory, a socket) is
/// refused at once, before it is opened (core/files.hpp requireRegularFile).
/// @throw InvalidInput / MapError naming the file and the problem (the caller's map is untouched).
BaseMap loadBaseMap(const Config& c, const std::string& file, const RasterOptions& raster = {});

/// A map read from a message (`what` names it) as a BaseMap: the source's default lattice (or
/// o.spacing), its corner, the map by its own type.
template <class Source>
BaseMap baseMapOf(typename Source::Map map, const MapSourceOptions& o, const std::string& what) {
  BaseMap b;
  b.lattice = latticeOf(map, Source::geometry(map, o));
  b.file = what;
  b.source = Source::kName;
  b.corner = lowerLeftCorner(map);
  b.grid_frame = gridFrameName(map);
  b.typed = std::make_shared<const AnySourceMap>(map);
  b.map = std::make_shared<const AnyMap>(std::move(map));
  return b;
}

/// The ~map_bounds message of a map's lattice: its box in the output frame (Frames::frame_id)
/// [m], shape and spacing.
iaco3d::MapBounds boundsMessage(const Lattice& lattice, const std::string& file,
                                const std::string& source, const Frames& frames,
                                const ros::Time& stamp);

/// One line for the log and the ~load_map reply: file, source, lattice shape and spacing.
std::string describe(const Lattice& lattice, const std::string& file, const std::string& source);

}  // namespace iaco3d::ros1
