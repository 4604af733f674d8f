// Unit tests of iaco3d::ros1::cloudToPoints (no ROS master needed): every malformed layout that
// used to crash, loop or read garbage is refused with a message naming the problem, and FLOAT32
// and FLOAT64 clouds are read correctly.
#include <gtest/gtest.h>
#include <sensor_msgs/point_cloud2_iterator.h>

#include <cstring>
#include <string>

#include "../../src/ros/cloud_conversion.hpp"

namespace {

using iaco3d::Vec3;
using iaco3d::ros1::cloudToPoints;
using sensor_msgs::PointCloud2;
using sensor_msgs::PointField;

const Eigen::Isometry3d kIdentity = Eigen::Isometry3d::Identity();

PointField field(const std::string& name, std::uint32_t offset, std::uint8_t type) {
  PointField f;
  f.name = name, f.offset = offset, f.datatype = type, f.count = 1;
  return f;
}

/// A well-formed cloud of `points`, x/y/z of type T (float or double), packed.
template <class T>
PointCloud2 cloudOf(const std::vector<Vec3>& points) {
  PointCloud2 c;
  const std::uint8_t type = sizeof(T) == 8 ? PointField::FLOAT64 : PointField::FLOAT32;
  c.fields = {field("x", 0, type), field("y", sizeof(T), type), field("z", 2 * sizeof(T), type)};
  c.point_step = 3 * sizeof(T);
  c.height = 1;
  c.width = std::uint32_t(points.size());
  c.row_step = c.width * c.point_step;
  c.data.resize(c.row_step);
  for (std::size_t n = 0; n < points.size(); ++n)
    for (int a = 0; a < 3; ++a) {
      const T v = T(points[n][a]);
      std::memcpy(&c.data[n * c.point_step + a * sizeof(T)], &v, sizeof v);
    }
  return c;
}

/// cloudToPoints(c) throws InvalidInput whose message contains every one of `mention`.
void expectRefused(const PointCloud2& c, const std::vector<std::string>& mention) {
  try {
    cloudToPoints(c, kIdentity);
    ADD_FAILURE() << "accepted";
  } catch (const iaco3d::InvalidInput& e) {
    for (const std::string& m : mention)
      EXPECT_NE(std::string(e.what()).find(m), std::string::npos) << e.what();
  }
}

TEST(CloudToPoints, ReadsFloat32AndTransforms) {
  const std::vector<Vec3> in = {{1, 2, 3}, {-4.5, 5.25, -6}};
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Vec3(100, 200, -10);
  const std::vector<Vec3> out = cloudToPoints(cloudOf<float>(in), T);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0], Vec3(101, 202, -7));
  EXPECT_EQ(out[1], Vec3(95.5, 205.25, -16));
}

TEST(CloudToPoints, ReadsFloat64AtFullPrecision) {
  // UTM-sized coordinates: float32 would round them to 0.5 m.
  const std::vector<Vec3> in = {{280300.123456789, 5344800.987654321, -600.0001}};
  const std::vector<Vec3> out = cloudToPoints(cloudOf<double>(in), kIdentity);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0], in[0]);
}

TEST(CloudToPoints, ReadsTheIteratorsLayoutAndPaddedRows) {
  PointCloud2 c;
  sensor_msgs::PointCloud2Modifier mod(c);
  mod.setPointCloud2FieldsByString(2, "xyz", "rgb");  // x y z padding rgb: point_step 16+
  mod.resize(3);
  sensor_msgs::PointCloud2Iterator<float> x(c, "x"), y(c, "y"), z(c, "z");
  for (int n = 0; n < 3; ++n, ++x, ++y, ++z) *x = float(n), *y = float(2 * n), *z = float(-n);
  // A padded row (row_step > width * point_step) is allowed.
  PointCloud2 padded = c;
  padded.row_step += 8;
  padded.data.resize(padded.row_step * padded.height);
  for (const PointCloud2* p : {&c, &padded}) {
    const std::vector<Vec3> out = cloudToPoints(*p, kIdentity);
    ASSERT_EQ(out.size(), 3u);
    EXPECT_EQ(out[2], Vec3(2, 4, -2));
  }
}

TEST(CloudToPoints, SkipsNonFinitePointsAndAcceptsAnEmptyCloud) {
  const double nan = std::nan("");
  EXPECT_EQ(cloudToPoints(cloudOf<float>({{nan, 0, 0}, {1, 1, 1}}), kIdentity).size(), 1u);
  EXPECT_TRUE(cloudToPoints(PointCloud2(), kIdentity).empty());
  EXPECT_TRUE(cloudToPoints(cloudOf<float>({}), kIdentity).empty());
}

// Issue 10 item 2(b): point_step 12, width 1, 13 bytes segfaulted (the iterator ran past data).
TEST(CloudToPoints, DataLongerThanTheRowsIsRefused) {
  PointCloud2 c = cloudOf<float>({{1, 2, 3}});
  c.data.resize(13);
  expectRefused(c, {"13 bytes", "row_step 12", "height 1"});
}

// Issue 10 item 2(c): point_step 0 with 12 bytes looped forever and allocated GBs.
TEST(CloudToPoints, PointStepZeroIsRefused) {
  PointCloud2 c = cloudOf<float>({{1, 2, 3}});
  c.point_step = 0;
  expectRefused(c, {"point_step is 0"});
}

TEST(CloudToPoints, ShortDataAndWrongRowStepAreRefused) {
  PointCloud2 c = cloudOf<float>({{1, 2, 3}, {4, 5, 6}});
  c.data.resize(20);
  expectRefused(c, {"20 bytes", "24 expected"});
  c = cloudOf<float>({{1, 2, 3}, {4, 5, 6}});
  c.row_step = 12;  // less than width x point_step
  expectRefused(c, {"row_step 12", "width 2", "point_step 12"});
  c = cloudOf<float>({{1, 2, 3}});
  c.width = 0xFFFFFFFFu;  // a huge width claimed with 12 bytes: no allocation, a refusal
  c.row_step = 0xFFFFFFFFu;
  expectRefused(c, {"row_step"});
}

TEST(CloudToPoints, OtherDatatypesAreRefusedNotReadAsFloat) {
  for (std::uint8_t t : {PointField::INT8, PointField::UINT8, PointField::INT16, PointField::UINT16,
                         PointField::INT32, PointField::UINT32}) {
    PointCloud2 c = cloudOf<float>({{1, 2, 3}});
    c.fields[1].datatype = t;
    expectRefused(c, {"field 'y'", "FLOAT32 (7) or FLOAT64 (8)"});
  }
  PointCloud2 c = cloudOf<float>({{1, 2, 3}});
  c.fields[2].datatype = 42;
  expectRefused(c, {"field 'z'", "unknown datatype 42"});
}

TEST(CloudToPoints, Float64DeclaredOnFloat32DataIsRefusedWhenItLeavesThePoint) {
  PointCloud2 c = cloudOf<float>({{1, 2, 3}});
  c.fields[2].datatype = PointField::FLOAT64;  // 8 bytes at offset 8 of a 12-byte point
  expectRefused(c, {"field 'z'", "ends at byte 16", "point_step 12"});
}

TEST(CloudToPoints, FieldOffsetsBeyondThePointAreRefused) {
  PointCloud2 c = cloudOf<float>({{1, 2, 3}});
  c.fields[0].offset = 4000000000u;
  expectRefused(c, {"field 'x'", "offset 4000000000", "point_step 12"});
}

TEST(CloudToPoints, MissingDuplicateAndZeroCountFieldsAreRefused) {
  PointCloud2 c = cloudOf<float>({{1, 2, 3}});
  c.fields.pop_back();
  expectRefused(c, {"no field 'z'"});
  c = cloudOf<float>({{1, 2, 3}});
  c.fields.push_back(c.fields[0]);
  expectRefused(c, {"field 'x' appears more than once"});
  c = cloudOf<float>({{1, 2, 3}});
  c.fields[0].count = 0;
  expectRefused(c, {"field 'x' has count 0"});
}

TEST(CloudToPoints, TheOtherByteOrderIsRefused) {
  PointCloud2 c = cloudOf<float>({{1, 2, 3}});
  c.is_bigendian = true;  // this machine is little-endian (amd64, arm64)
  expectRefused(c, {"is_bigendian is true"});
}

}  // namespace
