// The core stays ROS-free and Eigen-only: no header in include/iaco3d includes ros/, and only
// the OctoMap adapter (include/iaco3d/octomap*.hpp) may include octomap/.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "fixtures.hpp"

namespace iaco3d::test {
namespace {

/// The forbidden includes of one header's text: "ros/..." always; "octomap/..." (and
/// "octomap_msgs/...") unless the header is the OctoMap adapter.
std::vector<std::string> forbiddenIncludes(const std::string& text, bool octomapAdapter) {
  static const std::regex include(R"(^\s*#\s*include\s*[<"]([^>"]+)[>"])");
  std::vector<std::string> bad;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::smatch m;
    if (!std::regex_search(line, m, include)) continue;
    const std::string target = m[1];
    const bool ros = target.rfind("ros/", 0) == 0;
    const bool octomap = target.rfind("octomap/", 0) == 0 || target.rfind("octomap_msgs/", 0) == 0;
    if (ros || (octomap && !octomapAdapter)) bad.push_back(target);
  }
  return bad;
}

TEST(CoreHeaders, TheScannerCatchesForbiddenIncludes) {
  const std::string text =
      "#include <Eigen/Core>\n#include <ros/ros.h>\n  #  include \"octomap/OcTree.h\"\n"
      "// #include <ros/commented.h> is not an include\n#include \"iaco3d/core/types.hpp\"\n";
  EXPECT_EQ(forbiddenIncludes(text, false),
            (std::vector<std::string>{"ros/ros.h", "octomap/OcTree.h"}));
  EXPECT_EQ(forbiddenIncludes(text, true), (std::vector<std::string>{"ros/ros.h"}));
  EXPECT_TRUE(forbiddenIncludes("#include <vector>\n#include <rosbag_like.hpp>\n", false).empty());
}

TEST(CoreHeaders, NoCoreHeaderIncludesRosOrOctomap) {
  const std::filesystem::path dir = sourcePath("include/iaco3d");
  int headers = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string ext = e.path().extension().string();
    if (ext != ".hpp" && ext != ".h") continue;
    ++headers;
    const std::string name = e.path().filename().string();
    const bool adapter = name.rfind("octomap", 0) == 0;
    std::ifstream in(e.path());
    std::stringstream ss;
    ss << in.rdbuf();
    const std::vector<std::string> bad = forbiddenIncludes(ss.str(), adapter);
    EXPECT_TRUE(bad.empty()) << e.path().string() << " includes " << (bad.empty() ? "" : bad[0])
                             << ": the core must stay ROS-free (and OctoMap-free outside "
                                "include/iaco3d/octomap*.hpp)";
  }
  EXPECT_GE(headers, 10);
}

}  // namespace
}  // namespace iaco3d::test
