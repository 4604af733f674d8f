// iaco3d ROS front end — a bathymetry map from topics (see elevation_message.hpp).
#include "elevation_message.hpp"

#include <cmath>
#include <cstring>

namespace iaco3d::ros1 {

BathymetryGrid elevationGrid(const sensor_msgs::Image& image, const nav_msgs::MapMetaData& info,
                             const std::string& what) {
  auto fail = [&](const std::string& why) { return MapError(what + ": " + why); };
  if (image.encoding != "32FC1")
    throw fail("encoding '" + detail::printable(image.encoding) +
               "'; allowed 32FC1 (seabed elevation in metres, z up, NaN for NODATA)");
  if (image.width == 0 || image.height == 0) throw fail("the image is empty (0 pixels)");
  if (image.width != info.width || image.height != info.height)
    throw fail("the image is " + detail::str(image.width) + " x " + detail::str(image.height) +
               " pixels but ~elevation_info describes " + detail::str(info.width) + " x " +
               detail::str(info.height) + " cells");
  const double cells = double(image.width) * double(image.height);
  if (cells > double(BathymetryGrid::kMaxCells))
    throw fail(detail::str(image.width) + " x " + detail::str(image.height) + " = " +
               detail::str(cells) + " cells; at most " + detail::str(BathymetryGrid::kMaxCells) +
               " are allowed (8 bytes each)");
  if (std::uint64_t(image.step) < std::uint64_t(image.width) * 4 ||
      std::uint64_t(image.step) * image.height != image.data.size())
    throw fail("step " + detail::str(image.step) + " and " + detail::str(image.height) +
               " rows do not match the " + detail::str((long long)image.data.size()) +
               " data bytes of " + detail::str(image.width) + " float32 pixels a row");
  const auto& q = info.origin.orientation;
  if (!(std::abs(q.x) < 1e-9 && std::abs(q.y) < 1e-9 && std::abs(q.z) < 1e-9 &&
        std::abs(std::abs(q.w) - 1) < 1e-9))
    throw fail("the origin is rotated (orientation " + detail::str(q.x) + ", " + detail::str(q.y) +
               ", " + detail::str(q.z) + ", " + detail::str(q.w) +
               "): the grid's axes must be grid_frame's (orientation 0, 0, 0, 1)");
  BathymetryGrid g;
  g.cell = info.resolution;
  g.xll = info.origin.position.x, g.yll = info.origin.position.y;
  g.elevation.resize(image.width, image.height);
  const bool swap = image.is_bigendian != 0;
  for (std::uint32_t r = 0; r < image.height; ++r)
    for (std::uint32_t c = 0; c < image.width; ++c) {
      unsigned char b[4];
      std::memcpy(b, &image.data[std::size_t(r) * image.step + 4 * std::size_t(c)], 4);
      if (swap) std::swap(b[0], b[3]), std::swap(b[1], b[2]);
      float v;
      std::memcpy(&v, b, 4);
      if (std::isinf(v))
        throw fail("pixel (" + detail::str(c) + ", " + detail::str(r) +
                   ") is infinite; allowed a finite elevation or NaN (NODATA)");
      g.elevation(c, r) = v;  // NaN stays NaN: NODATA
    }
  try {
    g.validate();  // cell size, corner, not every cell NODATA
  } catch (const MapError& e) {
    throw fail(e.what());
  }
  return g;
}

BaseMap elevationMessageToMap(const Config& c, const sensor_msgs::Image& image,
                              const nav_msgs::MapMetaData& info, const std::string& what) {
  MapSourceOptions o = mapSourceOptions(c, what);
  o.validate();
  BathymetryMap map(elevationGrid(image, info, what), o.bathymetry());
  return baseMapOf<BathymetrySource>(std::move(map), o, what);
}

}  // namespace iaco3d::ros1
