// config/iaco3d.yaml holds the library's defaults: it must be exactly what the Options tables
// generate (rosrun iaco3d iaco3d_defaults_yaml > config/iaco3d.yaml), so the two cannot drift.
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

#include "../../src/ros/options_table.hpp"

namespace {

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(DefaultsYaml, FileEqualsTheTables) {
  const std::string path = std::string(IACO3D_SOURCE_DIR) + "/config/iaco3d.yaml";
  std::string file = readFile(path);
  ASSERT_FALSE(file.empty()) << "cannot read " << path;
#ifndef IACO3D_HAVE_OCTOMAP
  // A build without OctoMap generates no OctoMap section (up to the next blank line).
  const auto a = file.find("\n# --- map (OctoMap");
  if (a != std::string::npos) file.erase(a, file.find("\n\n", a + 1) - a);
#endif
  EXPECT_EQ(file, iaco3d::ros1::defaultsYaml())
      << path << " differs from the Options tables: regenerate it with\n"
      << "  rosrun iaco3d iaco3d_defaults_yaml > config/iaco3d.yaml";
}

// Independent of the generator: every option of every table appears once as a "name: " line.
TEST(DefaultsYaml, EveryOptionHasOneLine) {
  const std::string yaml = iaco3d::ros1::defaultsYaml();
  std::set<std::string> names;
  const auto collect = [&names](const auto&, const iaco3d::FieldInfo& f) {
    EXPECT_TRUE(names.insert(iaco3d::ros1::parameterName(f.name)).second) << "duplicate " << f.name;
  };
  iaco3d::ros1::NodeOptions().visit(collect);
  iaco3d::BathymetryOptions().visit(collect);
  iaco3d::PlannerOptions().visit(collect);
  iaco3d::RefineOptions().visit(collect);
  iaco3d::VehicleOptions().visit(collect);
  iaco3d::CurrentsFileOptions().visit(collect);
#ifdef IACO3D_HAVE_OCTOMAP
  iaco3d::OctomapOptions o;
  iaco3d::ros1::visitOctomapOwn(o, collect);
#endif
  names.insert("frame_id");
  names.insert("grid_frame");
  names.insert("map_origin");
  names.insert("robot_frame");
  names.insert("spacing");
  names.insert("preset");
  std::istringstream in(yaml);
  std::string line;
  std::set<std::string> seen;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto colon = line.find(':');
    ASSERT_NE(colon, std::string::npos) << line;
    const std::string key = line.substr(0, colon);
    EXPECT_TRUE(names.count(key)) << "unknown key " << key;
    EXPECT_TRUE(seen.insert(key).second) << "key twice: " << key;
  }
  EXPECT_EQ(seen, names);
}

TEST(DefaultsYaml, NumbersReadBackExactly) {
  for (double v : {0.0, 0.2, 0.5, 1e-9, 1 - 1e-9, 1e100, 1.8446744073709552e19, 1000.0})
    EXPECT_EQ(std::strtod(iaco3d::ros1::yamlNumber(v).c_str(), nullptr), v) << v;
  EXPECT_EQ(iaco3d::ros1::yamlNumber(iaco3d::kInf), ".inf");
  EXPECT_EQ(iaco3d::ros1::yamlNumber(0.2), "0.2");
  EXPECT_EQ(iaco3d::ros1::yamlNumber(1000), "1000");  // YAML 1.1 reads 1e+03 as a string
  EXPECT_EQ(iaco3d::ros1::yamlNumber(1e-9), "1.0e-09");
}

}  // namespace
