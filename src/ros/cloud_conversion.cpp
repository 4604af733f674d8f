// iaco3d ROS front end — PointCloud2 conversion (see cloud_conversion.hpp).
#include "cloud_conversion.hpp"

#include <sensor_msgs/PointField.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

namespace iaco3d::ros1 {
namespace {

using sensor_msgs::PointField;

/// Where one coordinate sits in a point and how wide it is.
struct Coordinate {
  std::uint32_t offset = 0;
  bool is_double = false;  ///< FLOAT64, else FLOAT32
};

std::string datatypeName(std::uint8_t t) {
  switch (t) {
    case PointField::INT8: return "INT8";
    case PointField::UINT8: return "UINT8";
    case PointField::INT16: return "INT16";
    case PointField::UINT16: return "UINT16";
    case PointField::INT32: return "INT32";
    case PointField::UINT32: return "UINT32";
    case PointField::FLOAT32: return "FLOAT32";
    case PointField::FLOAT64: return "FLOAT64";
    default: return "unknown datatype " + std::to_string(int(t));
  }
}

bool hostIsBigEndian() {
  const std::uint16_t one = 1;
  unsigned char first;
  std::memcpy(&first, &one, 1);
  return first == 0;
}

InvalidInput refuse(const std::string& why) { return InvalidInput("PointCloud2 refused: " + why); }

/// The field `name`, checked: present once, FLOAT32/FLOAT64, count >= 1, inside point_step.
Coordinate findCoordinate(const sensor_msgs::PointCloud2& c, const char* name) {
  const PointField* found = nullptr;
  for (const PointField& f : c.fields) {
    if (f.name != name) continue;
    if (found) throw refuse(std::string("field '") + name + "' appears more than once");
    found = &f;
  }
  if (!found) throw refuse(std::string("no field '") + name + "': fields x, y and z are required");
  const PointField& f = *found;
  if (f.datatype != PointField::FLOAT32 && f.datatype != PointField::FLOAT64)
    throw refuse(std::string("field '") + name + "' is " + datatypeName(f.datatype) +
                 ": allowed FLOAT32 (7) or FLOAT64 (8)");
  if (f.count < 1) throw refuse(std::string("field '") + name + "' has count 0: allowed >= 1");
  const bool is_double = f.datatype == PointField::FLOAT64;
  const std::uint64_t end = std::uint64_t(f.offset) + (is_double ? 8 : 4);
  if (end > c.point_step)
    throw refuse(std::string("field '") + name + "' at offset " + std::to_string(f.offset) + " (" +
                 datatypeName(f.datatype) + ") ends at byte " + std::to_string(end) +
                 ", beyond point_step " + std::to_string(c.point_step));
  return Coordinate{f.offset, is_double};
}

/// Checks point_step, row_step, the data length and the byte order against width and height.
void checkLayout(const sensor_msgs::PointCloud2& c) {
  if (bool(c.is_bigendian) != hostIsBigEndian())
    throw refuse(std::string("is_bigendian is ") + (c.is_bigendian ? "true" : "false") +
                 ": only this machine's byte order (" + (hostIsBigEndian() ? "big" : "little") +
                 "-endian) is read");
  if (c.point_step == 0) throw refuse("point_step is 0: allowed > 0 bytes");
  const std::uint64_t minRow = std::uint64_t(c.width) * c.point_step;
  if (c.row_step < minRow)
    throw refuse("row_step " + std::to_string(c.row_step) + " is less than width " +
                 std::to_string(c.width) + " x point_step " + std::to_string(c.point_step) + " = " +
                 std::to_string(minRow));
  const std::uint64_t expected = std::uint64_t(c.row_step) * c.height;
  if (c.data.size() != expected)
    throw refuse("data holds " + std::to_string(c.data.size()) + " bytes; row_step " +
                 std::to_string(c.row_step) + " x height " + std::to_string(c.height) + " = " +
                 std::to_string(expected) + " expected");
}

double read(const std::uint8_t* point, const Coordinate& c) {
  if (c.is_double) {
    double d;
    std::memcpy(&d, point + c.offset, sizeof d);
    return d;
  }
  float f;
  std::memcpy(&f, point + c.offset, sizeof f);
  return f;
}

}  // namespace

std::vector<Vec3> cloudToPoints(const sensor_msgs::PointCloud2& cloud,
                                const Eigen::Isometry3d& toFrame) {
  if (std::uint64_t(cloud.width) * cloud.height == 0 && cloud.data.empty()) return {};
  checkLayout(cloud);
  const std::array<Coordinate, 3> xyz = {findCoordinate(cloud, "x"), findCoordinate(cloud, "y"),
                                         findCoordinate(cloud, "z")};
  std::vector<Vec3> points;
  points.reserve(std::size_t(cloud.width) * cloud.height);  // bounded by data.size() (checked)
  for (std::uint32_t row = 0; row < cloud.height; ++row)
    for (std::uint32_t col = 0; col < cloud.width; ++col) {
      const std::uint8_t* p = cloud.data.data() + std::size_t(row) * cloud.row_step +
                              std::size_t(col) * cloud.point_step;
      const Vec3 v(read(p, xyz[0]), read(p, xyz[1]), read(p, xyz[2]));
      if (v.allFinite()) points.push_back(toFrame * v);
    }
  return points;
}

}  // namespace iaco3d::ros1
