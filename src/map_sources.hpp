// iaco3d — the map-source registry of the front ends (CLI, ROS node, benchmarks): which file
// becomes which map, with which default lattice. Header-only, so that each front end gets the map
// types its build has (OctoMap is optional: IACO3D_HAVE_OCTOMAP).
//
// A map source is a struct with
//   using Map = ...;                                     // models IsMap and IsMapSource
//   static constexpr const char* kName;                  // "bathymetry", "octomap", ...
//   static bool handles(const std::string& extension);   // lower case, no dot
//   static Map load(const MapSourceOptions& o);          // reads o.file; throws MapError
//   static LatticeGeometry geometry(const Map&, const MapSourceOptions& o);
// Adding a source: write that struct (below or in its own header), give its Map its MapTraits
// (include/iaco3d/maps/map_traits.hpp: frame name, bounds, the cells that draw it; the ROS node
// reads only those), add its Map to AnySourceMap and the struct to loadMap's list, and
// instantiate the conformance suite (test/test_conformance.cpp) for it.
#pragma once

#include <optional>
#include <string>
#include <variant>

#include "iaco3d/core/files.hpp"
#include "iaco3d/maps/bathymetry.hpp"
#include "iaco3d/maps/map_concept.hpp"
#include "iaco3d/maps/octomap_options.hpp"
#include "iaco3d/search/lattice.hpp"
#include "map_io.hpp"
#ifdef IACO3D_HAVE_OCTOMAP
#include "iaco3d/maps/octomap.hpp"
#endif

namespace iaco3d {

/// The map options of every source, in one table (the CLI flags, the ROS parameters). An option
/// that a source cannot honour is refused by that source, never silently ignored.
struct MapSourceOptions {
  std::string file;             ///< the map file; its extension picks the source
  double clearance = 0.0;       ///< every source: minimum distance to the seabed / obstacles
  double min_depth = 0.0;       ///< bathymetry only: minimum depth below the sea surface
  double max_depth_m = 0.0;     ///< bathymetry only: the vehicle's rated depth (0: none)
  double max_altitude_m = 0.0;  ///< bathymetry only: highest above the seabed (0: none)
  UnknownSpace unknown = UnknownSpace::kOccupied;  ///< OctoMap only
  int levels = 11;                                 ///< bathymetry's default lattice: depth levels
  std::optional<Vec3> spacing;  ///< lattice spacing [m] (default: the source's own)
  std::optional<Box3> bounds;   ///< OctoMap only: the planning region (default: known box)
  RasterOptions raster;         ///< rasters only: depth sign, reprojection (map_io.hpp)

  template <class V>
  void visit(V&& v) {
    v(clearance, FieldInfo{"clearance", "m", 0, 1e5,
                           "minimum height above the seabed / distance to any obstacle voxel"});
    v(min_depth,
      FieldInfo{"min_depth", "m", 0, 1e5, "minimum depth below the sea surface (bathymetry maps)"});
    v(max_depth_m, FieldInfo{"max_depth_m", "m", 0, 1e5,
                             "rated depth: never deeper, 0 = none (bathymetry maps)"});
    v(max_altitude_m,
      FieldInfo{"max_altitude_m", "m", 0, 1e5,
                "never higher above the seabed, 0 = none; clearance is the band's lower bound "
                "(bathymetry maps)"});
    v(unknown, FieldInfo{"unknown",
                         "",
                         0,
                         1,
                         "unknown space inside the bounds is (OctoMap maps)",
                         {"occupied", "free"}});
    v(levels, FieldInfo{"levels", "", 2, 100000, "depth levels of the default bathymetry lattice"});
    raster.visit(v);
  }
  void validate() {
    detail::validateFields("map", *this);
    detail::checkEnvelope(clearance, min_depth, max_depth_m, max_altitude_m);
    raster.validate();
  }

  BathymetryOptions bathymetry() const {
    return {clearance, min_depth, max_depth_m, max_altitude_m};
  }
  OctomapOptions octomap() const { return {clearance, unknown}; }
};

/// Bathymetry rasters: ESRI ASCII with the built-in reader, anything else through GDAL.
struct BathymetrySource {
  using Map = BathymetryMap;
  static constexpr const char* kName = "bathymetry";
  static bool handles(const std::string&) { return true; }  // the fallback: any raster
  static Map load(const MapSourceOptions& o) {
    if (o.bounds)
      throw InvalidInput("bounds apply to OctoMap trees (.bt, .ot) only, not to the raster '" +
                         o.file + "'");
    return Map(readBathymetry(o.file, o.raster), o.bathymetry());
  }
  static LatticeGeometry geometry(const Map& m, const MapSourceOptions& o) {
    return o.spacing ? m.geometryWithSpacing(*o.spacing) : m.defaultGeometry(o.levels);
  }
};

/// OctoMap occupancy trees (.bt, .ot).
struct OctomapSource {
  static constexpr const char* kName = "octomap";
  static bool handles(const std::string& ext) { return ext == "bt" || ext == "ot"; }
#ifdef IACO3D_HAVE_OCTOMAP
  using Map = OctomapMap;
  static Map load(const MapSourceOptions& o) {
    if (o.min_depth != 0)
      throw InvalidInput("min_depth = " + detail::str(o.min_depth) +
                         " applies to bathymetry maps only, not to the octree '" + o.file +
                         "' (a tree has no sea surface): allowed 0");
    if (o.max_depth_m != 0 || o.max_altitude_m != 0)
      throw InvalidInput(
          "max_depth_m and max_altitude_m apply to bathymetry maps only, not to "
          "the octree '" +
          o.file + "' (a tree has no seabed or surface): allowed 0");
    if (o.raster.depth_positive_down || o.raster.target_epsg != 0)
      throw InvalidInput(
          "depth_positive_down and target_epsg apply to rasters only, not to the "
          "octree '" +
          o.file + "'");
    return Map(readOcTree(o.file), o.octomap(), o.bounds);
  }
  /// Without a spacing: the tree's resolution wherever the lattice at it has at most
  /// OctomapMap::kDefaultMaxNodes nodes (the time budget, docs/octomap.md), else a whole multiple.
  static LatticeGeometry geometry(const Map& m, const MapSourceOptions& o) {
    return o.spacing ? m.geometryWithSpacing(*o.spacing) : m.defaultGeometry();
  }
#endif
};

#ifdef IACO3D_HAVE_OCTOMAP
using AnySourceMap = std::variant<BathymetryMap, OctomapMap>;
#else
using AnySourceMap = std::variant<BathymetryMap>;
#endif

/// A loaded map: the source that read it, the map, and its lattice.
struct LoadedMap {
  std::string source;  ///< kName of the source
  AnySourceMap map;
  Lattice lattice;
};

namespace detail {
template <class Source>
LoadedMap loadFrom(const MapSourceOptions& o) {
  static_assert(IsMapSource<typename Source::Map>::value,
                "a map source's Map must model IsMapSource (maps/map_concept.hpp)");
  typename Source::Map map = Source::load(o);
  const LatticeGeometry g = Source::geometry(map, o);
  Lattice lattice = latticeOf(map, g);
  return LoadedMap{Source::kName, AnySourceMap(std::move(map)), std::move(lattice)};
}
}  // namespace detail

/// Loads o.file with the first source that handles its extension (OctoMap trees, then
/// rasters), and builds its lattice. Throws InvalidInput / MapError naming the file.
inline LoadedMap loadMap(MapSourceOptions o) {
  if (o.file.empty())
    throw InvalidInput(
        "no map file given: a bathymetry grid (.asc, or a raster GDAL reads) or an OctoMap "
        "(.bt/.ot)");
  o.validate();
  // Every source opens only a regular file: a device, FIFO, directory or socket is refused here
  // by name, at once, whatever the extension (the readers check again for library callers).
  requireRegularFile(o.file, "map file");
  const std::string ext = lowerExtension(o.file);
  if (OctomapSource::handles(ext)) {
#ifdef IACO3D_HAVE_OCTOMAP
    return detail::loadFrom<OctomapSource>(o);
#else
    throw InvalidInput("'" + o.file +
                       "' is an OctoMap tree, but this build has no OctoMap adapter (install "
                       "liboctomap-dev and rebuild)");
#endif
  }
  return detail::loadFrom<BathymetrySource>(o);
}

/// Calls f(map, lattice) with the loaded map's own type (no virtual call per check).
template <class F>
decltype(auto) visitMap(const LoadedMap& m, F&& f) {
  return std::visit([&](const auto& map) -> decltype(auto) { return f(map, m.lattice); }, m.map);
}

}  // namespace iaco3d
