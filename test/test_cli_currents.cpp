// The CLI's --currents (issue 21, src/currents_cli.hpp), run as a program: the time-optimal
// lattice path through an eastward jet over the bundled shelf beats the shortest path's time,
// every run gets travel_time_s / energy_j / eta_s, each named error exits 2, and without
// --currents the result is what it was.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_runner.hpp"
#include "fixtures.hpp"

namespace iaco3d::test {
namespace {

using Json = nlohmann::json;

const std::string kShelf = "--map '" + sourcePath("data/a_flat_shelf_21x21.asc") +
                           "' --start-index 0,10,5 --goal-index 20,4,6 --iterations 20";
std::string currents(const char* file) {
  return " --currents '" + sourcePath(std::string("test/data/currents/") + file) + "'";
}

TEST(CliCurrents, TheFastestLatticePathBeatsTheShortestPathsTime) {
  const TempDir dir("cli_currents");
  const std::string json = dir.path("out.json");
  const CliRun r = cli(dir, kShelf + currents("shelf_jet.nc") + " --json '" + json + "'");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const Json doc = Json::parse(slurp(json));
  ASSERT_TRUE(doc["optimum_travel_time_s"].is_number()) << doc.dump(1);
  const double fastest = doc["optimum_travel_time_s"],
               shortest = doc["shortest_path_travel_time_s"];
  EXPECT_LT(fastest, shortest * 0.95);  // the jet: 7 % saved
  EXPECT_EQ(doc["currents"]["objective"], "time");
  EXPECT_EQ(doc["currents"]["fill_values"], 0);
  EXPECT_EQ(doc["currents"]["optimum_eta_s"].back(), fastest);
  const Json& run = doc["runs"][0];
  ASSERT_TRUE(run["travel_time_s"].is_number());
  ASSERT_EQ(run["eta_s"].size(), run["refined_path"].size());
  EXPECT_EQ(run["eta_s"].back(), run["travel_time_s"]);
  EXPECT_NE(r.out.find("time saved"), std::string::npos) << r.out;
  // the request itself is unchanged by --currents
  const std::string plain = dir.path("plain.json");
  ASSERT_EQ(cli(dir, kShelf + " --json '" + plain + "'").code, 0);
  const Json p = Json::parse(slurp(plain));
  EXPECT_FALSE(p.contains("currents"));
  EXPECT_FALSE(p.contains("optimum_travel_time_s"));
  EXPECT_EQ(p["optimum_length_m"], doc["optimum_length_m"]);
  EXPECT_EQ(p["runs"][0]["length_m"], run["length_m"]);
  EXPECT_EQ(p["runs"][0]["path"], run["path"]);
  EXPECT_EQ(p["runs"][0]["refined_path"], run["refined_path"]);
}

TEST(CliCurrents, EnergyAndAStrongerVehicle) {
  const TempDir dir("cli_currents");
  const std::string json = dir.path("out.json");
  const CliRun r = cli(
      dir, kShelf + currents("shelf_jet.nc") +
               " --objective energy --speed-mps 2 --window-lateral 1 --window-vertical 1 --json '" +
               json + "'");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const Json doc = Json::parse(slurp(json));
  EXPECT_EQ(doc["currents"]["objective"], "energy");
  EXPECT_TRUE(doc["currents"]["optimum_energy_j"].is_number());
  EXPECT_LE(doc["currents"]["optimum_energy_j"].get<double>(),
            doc["shortest_path_energy_j"].get<double>());
}

TEST(CliCurrents, EachBadCurrentsInputExitsTwoNamingIt) {
  const TempDir dir("cli_currents");
  const struct {
    const char* file;
    const char* extra;
    const char* says;
  } cases[] = {
      {"bad_no_velocity.nc", "", "no velocity variable"},
      {"bad_mismatched.nc", "", "mismatched dimensions"},
      {"bad_nan.nc", "", "NaN"},
      {"bad_units.nc", "", "unknown units"},
      {"bad_time.nc", "", "unusable time axis"},
      {"projected_xy.nc", "", "currents_outside = zero"},  // 300 m of field under a 20 km lattice
      {"shelf_jet.nc", " --speed-min-mps 3", "speed_min_mps"},
      {"shelf_jet.nc", " --objective fastest", "allowed auto, length, time, energy"},
      {"missing.nc", "", "cannot open currents file"},
  };
  for (const auto& c : cases) {
    const CliRun r = cli(dir, kShelf + currents(c.file) + c.extra);
    EXPECT_EQ(r.code, 2) << c.file << c.extra << "\n" << r.out << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.file << ": " << r.err;
  }
  // outside = zero: still water beyond the small field, planned
  EXPECT_EQ(cli(dir, kShelf + currents("projected_xy.nc") + " --currents-outside zero").code, 0);
}

}  // namespace
}  // namespace iaco3d::test
