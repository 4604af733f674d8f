// ~elevation + ~elevation_info without a ROS master (src/ros/elevation_message.hpp): the shelf's
// grid as a 32FC1 image gives the lattice of its file; malformed images and georeferences are
// refused naming the fault, before any allocation of their size.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "../../src/ros/elevation_message.hpp"

namespace {

using iaco3d::MapError;
using iaco3d::ros1::Config;

const std::string kShelf = std::string(IACO3D_SOURCE_DIR) + "/data/a_flat_shelf_21x21.asc";

struct Messages {
  sensor_msgs::Image image;
  nav_msgs::MapMetaData info;
};

Messages shelf() {
  const iaco3d::BathymetryGrid g = iaco3d::readEsriAscii(kShelf);
  Messages m;
  m.info.resolution = float(g.cell);
  m.info.width = g.ncols(), m.info.height = g.nrows();
  m.info.origin.position.x = g.xll, m.info.origin.position.y = g.yll;
  m.info.origin.orientation.w = 1;
  m.image.encoding = "32FC1";
  m.image.width = g.ncols(), m.image.height = g.nrows(), m.image.step = 4 * g.ncols();
  m.image.data.resize(std::size_t(m.image.step) * m.image.height);
  for (int r = 0; r < g.nrows(); ++r)
    for (int c = 0; c < g.ncols(); ++c) {
      const float v = float(g.elevation(c, r));
      std::memcpy(&m.image.data[std::size_t(r) * m.image.step + 4 * c], &v, 4);
    }
  return m;
}

std::string refusal(const Messages& m) {
  try {
    iaco3d::ros1::elevationMessageToMap(Config{}, m.image, m.info, "~elevation");
  } catch (const MapError& e) {
    return e.what();
  }
  return "";
}

TEST(ElevationMessage, TheShelfAsAnImageGivesTheLatticeOfItsFile) {
  const Config c;
  const auto file = iaco3d::ros1::loadBaseMap(c, kShelf);
  const Messages m = shelf();
  const auto topic = iaco3d::ros1::elevationMessageToMap(c, m.image, m.info, "~elevation");
  EXPECT_EQ(topic.source, "bathymetry");
  ASSERT_TRUE((topic.lattice.geometry().shape == file.lattice.geometry().shape).all());
  EXPECT_EQ(topic.lattice.geometry().spacing.head<2>(), file.lattice.geometry().spacing.head<2>());
  EXPECT_NEAR((topic.lattice.geometry().origin - file.lattice.geometry().origin).norm(), 0, 1e-4);
  const auto &a = topic.lattice.feasibility(), &b = file.lattice.feasibility();
  long long differ = 0, feasible = 0;
  for (Eigen::Index i = 0; i < a.size(); ++i)
    differ += (a.data()[i] != 0) != (b.data()[i] != 0), feasible += a.data()[i] != 0;
  EXPECT_EQ(differ, 0);
  EXPECT_GT(feasible, 0);
  EXPECT_EQ(topic.corner, file.corner);
  // Row 0 is the south: the seabed under the south-west cell centre is the file's first value
  // of its last line.
  const auto& grid = std::get<iaco3d::BathymetryMap>(*topic.typed).grid();
  EXPECT_NEAR(grid.elevation(0, 0), iaco3d::readEsriAscii(kShelf).elevation(0, 0), 1e-5);
}

TEST(ElevationMessage, MalformedImagesAndGeoreferencesAreRefused) {
  const Messages good = shelf();
  ASSERT_EQ(refusal(good), "");
  const auto expect = [&](const Messages& m, const std::string& why) {
    EXPECT_NE(refusal(m).find(why), std::string::npos) << "'" << refusal(m) << "' lacks " << why;
  };
  Messages m = good;
  m.image.encoding = "16UC1";
  expect(m, "encoding '16UC1'");
  m = good, m.image.width = m.info.width = 0;
  expect(m, "empty");
  m = good, m.info.width += 1;
  expect(m, "~elevation_info describes");
  m = good, m.image.width = m.info.width = 4294967295u,
  m.image.height = m.info.height = 4294967295u;
  expect(m, "at most");
  m = good, m.image.step -= 1;
  expect(m, "do not match");
  m = good, m.image.data.pop_back();
  expect(m, "do not match");
  m = good, m.info.origin.orientation.z = 0.6, m.info.origin.orientation.w = 0.8;
  expect(m, "rotated");
  for (float r : {0.0f, -1.0f, std::nanf("")}) {
    m = good, m.info.resolution = r;
    expect(m, "cellsize");
  }
  m = good, m.info.origin.position.x = std::numeric_limits<double>::infinity();
  expect(m, "not finite");
  m = good;
  const float inf = std::numeric_limits<float>::infinity(), nan = std::nanf("");
  std::memcpy(&m.image.data[4 * 5], &inf, 4);
  expect(m, "pixel (5, 0) is infinite");
  m = good;
  for (std::size_t i = 0; i < m.image.data.size(); i += 4) std::memcpy(&m.image.data[i], &nan, 4);
  expect(m, "NODATA");
  // Big-endian data is read as such.
  m = good, m.image.is_bigendian = 1;
  for (std::size_t i = 0; i < m.image.data.size(); i += 4) {
    std::swap(m.image.data[i], m.image.data[i + 3]);
    std::swap(m.image.data[i + 1], m.image.data[i + 2]);
  }
  EXPECT_EQ(refusal(m), "");
}

}  // namespace
