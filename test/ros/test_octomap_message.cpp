// ~octomap without a ROS master (src/ros/octomap_message.hpp): a binary and a full message of a
// tree give the lattice the same tree gives from its file; malformed messages are refused with
// a message naming the fault, before OctoMap parses them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include "../../src/ros/octomap_message.hpp"
#include "iaco3d/maps/octomap.hpp"

namespace {

using iaco3d::InvalidInput;
using iaco3d::MapError;
using iaco3d::ros1::BaseMap;
using iaco3d::ros1::Config;
using iaco3d::ros1::octomapMessageToMap;

const std::string kTree = std::string(IACO3D_SOURCE_DIR) + "/data/octomap_gap_and_overhang.bt";

/// The tree of kTree as a message, the way octomap_msgs/conversions.h writes one.
octomap_msgs::Octomap message(bool binary) {
  const auto tree = iaco3d::readOcTree(kTree);
  std::stringstream s;
  if (binary)
    tree->writeBinaryData(s);
  else
    tree->writeData(s);
  const std::string bytes = s.str();
  octomap_msgs::Octomap m;
  m.header.frame_id = "octomap";
  m.binary = binary;
  m.id = "OcTree";
  m.resolution = tree->getResolution();
  m.data.resize(bytes.size());
  std::memcpy(m.data.data(), bytes.data(), bytes.size());
  return m;
}

/// The message's refusal message ("" when it is accepted).
std::string refusal(const octomap_msgs::Octomap& m, const Config& c = {}) {
  try {
    octomapMessageToMap(c, m, "~octomap");
  } catch (const MapError& e) {
    return e.what();
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

void expectSameLattice(const BaseMap& a, const BaseMap& b) {
  const auto &ga = a.lattice.geometry(), &gb = b.lattice.geometry();
  ASSERT_TRUE((ga.shape == gb.shape).all());
  EXPECT_EQ(ga.origin, gb.origin);
  EXPECT_EQ(ga.spacing, gb.spacing);
  const auto &fa = a.lattice.feasibility(), &fb = b.lattice.feasibility();
  ASSERT_EQ(fa.size(), fb.size());
  long long feasible = 0, differ = 0;
  for (Eigen::Index i = 0; i < fa.size(); ++i)
    feasible += fa.data()[i] != 0, differ += (fa.data()[i] != 0) != (fb.data()[i] != 0);
  EXPECT_EQ(differ, 0);
  EXPECT_GT(feasible, 0);
  EXPECT_LT(feasible, fa.size()) << "the tree blocks nothing: the test would test nothing";
  EXPECT_EQ(a.corner, b.corner);
}

TEST(OctomapMessage, BinaryAndFullGiveTheLatticeOfTheFile) {
  Config c;
  c.map.clearance = 0.5;
  const BaseMap file = iaco3d::ros1::loadBaseMap(c, kTree);
  for (bool binary : {true, false}) {
    SCOPED_TRACE(binary ? "binary" : "full");
    const BaseMap topic = octomapMessageToMap(c, message(binary), "~octomap");
    EXPECT_EQ(topic.source, "octomap");
    EXPECT_EQ(topic.file, "~octomap");
    expectSameLattice(file, topic);
  }
}

TEST(OctomapMessage, MalformedMessagesAreRefusedNamingTheFault) {
  for (bool binary : {true, false}) {
    SCOPED_TRACE(binary ? "binary" : "full");
    const octomap_msgs::Octomap good = message(binary);
    ASSERT_EQ(refusal(good), "");
    auto m = good;
    m.id = "ColorOcTree";
    EXPECT_NE(refusal(m).find("type 'ColorOcTree'"), std::string::npos) << refusal(m);
    for (double r : {0.0, -0.1, std::nan(""), std::numeric_limits<double>::infinity()}) {
      m = good, m.resolution = r;
      EXPECT_NE(refusal(m).find("must be a finite number > 0"), std::string::npos) << refusal(m);
    }
    m = good, m.data.clear();
    EXPECT_NE(refusal(m).find("empty"), std::string::npos) << refusal(m);
    m = good, m.data.pop_back();
    EXPECT_NE(refusal(m).find("truncated"), std::string::npos) << refusal(m);
    m = good, m.data.push_back(0);
    EXPECT_NE(refusal(m).find("1 bytes follow"), std::string::npos) << refusal(m);
    // A chain of inner nodes deeper than 16 levels (OctoMap would recurse through them all).
    m = good, m.data.clear();
    for (int d = 0; d < 40; ++d) {
      if (binary) {
        m.data.push_back(3), m.data.push_back(0);  // child 0 inner, the others unknown
      } else {
        const float v = 0.5f;
        const auto* b = reinterpret_cast<const std::int8_t*>(&v);
        m.data.insert(m.data.end(), b, b + sizeof v);
        m.data.push_back(1);  // child 0 follows
      }
    }
    EXPECT_NE(refusal(m).find(binary ? "depth 16" : "deeper than the 16"), std::string::npos)
        << refusal(m);
    m = good;
    m.data.resize(iaco3d::ros1::kMaxOctomapBytes + 1);
    EXPECT_NE(refusal(m).find("at most"), std::string::npos) << refusal(m);
    Config depth;
    depth.map.min_depth = 2;
    EXPECT_NE(refusal(good, depth).find("min_depth"), std::string::npos) << refusal(good, depth);
  }
  // A non-finite occupancy in a full tree.
  auto m = message(false);
  const float nan = std::nanf("");
  std::memcpy(m.data.data(), &nan, sizeof nan);
  EXPECT_NE(refusal(m).find("non-finite"), std::string::npos) << refusal(m);
}

}  // namespace
