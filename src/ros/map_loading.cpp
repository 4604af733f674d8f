// iaco3d ROS front end — loading the node's map and describing it (see map_loading.hpp).
#include "map_loading.hpp"

#include <cstdio>

#include "iaco3d/core/files.hpp"

namespace iaco3d::ros1 {

MapSourceOptions mapSourceOptions(const Config& c, const std::string& file,
                                  const RasterOptions& raster) {
  MapSourceOptions o;
  o.file = file;
  o.clearance = c.map.clearance;
  o.min_depth = c.map.min_depth;
  o.max_depth_m = c.map.max_depth_m;  // the vehicle's envelope (issue 23)
  o.max_altitude_m = c.map.max_altitude_m;
#ifdef IACO3D_HAVE_OCTOMAP
  o.unknown = c.octomap.unknown;
#endif
  o.levels = c.node.levels;
  if (!c.node.spacing.empty())
    o.spacing = Vec3(c.node.spacing[0], c.node.spacing[1], c.node.spacing[2]);
  o.raster = raster;
  return o;
}

BaseMap loadBaseMap(const Config& c, const std::string& file, const RasterOptions& raster) {
  if (file.empty())
    throw InvalidInput(
        "no map file given: a bathymetry grid (.asc, or a raster GDAL reads) or an OctoMap "
        "(.bt/.ot)");
  // A FIFO would block open() for ever and /dev/zero feed an endless header token (issue 25):
  // only a regular file (symlinks followed) reaches a reader.
  requireRegularFile(file, "map file");
  LoadedMap m = loadMap(mapSourceOptions(c, file, raster));
  BaseMap b;
  b.lattice = std::move(m.lattice);
  b.file = file;
  b.source = m.source;
  b.typed = std::make_shared<const AnySourceMap>(m.map);
  b.map = std::visit(
      [&b](auto& map) {
        b.corner = lowerLeftCorner(map);  // the source's traits (maps/map_traits.hpp)
        b.grid_frame = gridFrameName(map);
        return std::make_shared<const AnyMap>(std::move(map));
      },
      m.map);
  return b;
}

namespace {
geometry_msgs::Point toPoint(const Vec3& v) {
  geometry_msgs::Point p;
  p.x = v.x(), p.y = v.y(), p.z = v.z();
  return p;
}

std::uint64_t feasibleNodes(const Lattice& l) {
  const FeasibilityTensor& F = l.feasibility();
  std::uint64_t n = 0;
  for (Eigen::Index i = 0; i < F.size(); ++i) n += F.data()[i] != 0;
  return n;
}
}  // namespace

iaco3d::MapBounds boundsMessage(const Lattice& lattice, const std::string& file,
                                const std::string& source, const Frames& frames,
                                const ros::Time& stamp) {
  const LatticeGeometry& g = lattice.geometry();
  iaco3d::MapBounds b;
  b.header.frame_id = frames.frame_id;
  b.header.stamp = stamp;
  b.map_file = file;
  b.source = source;
  b.min = toPoint(frames.toOutput(g.origin - g.spacing / 2));
  b.max = toPoint(frames.toOutput(g.position(g.shape - 1) + g.spacing / 2));
  for (int a = 0; a < 3; ++a) b.shape[a] = std::uint32_t(g.shape[a]), b.spacing[a] = g.spacing[a];
  b.feasible_nodes = feasibleNodes(lattice);
  return b;
}

std::string describe(const Lattice& lattice, const std::string& file, const std::string& source) {
  const LatticeGeometry& g = lattice.geometry();
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s map, lattice %dx%dx%d (spacing %.6g x %.6g x %.6g m)",
                source.c_str(), g.shape[0], g.shape[1], g.shape[2], g.spacing.x(), g.spacing.y(),
                g.spacing.z());
  return file + ": " + buf;
}

}  // namespace iaco3d::ros1
