// The CLI's --currents (issue 21, src/currents_cli.hpp), run as a program: the time-optimal
// lattice path through an eastward jet over the bundled shelf beats the shortest path's time,
// every run gets travel_time_s / energy_j / eta_s, each named error exits 2, and without
// --currents the result is what it was; a tidal cross current stronger than the vehicle is
// crossed by waiting (--max-wait-s), every segment held when it is flown.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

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

/// Arguments and what stderr must name.
struct NamedError {
  std::string args, says;
};

/// Each case exits 2 with its text on stderr.
void expectExitTwoNaming(const TempDir& dir, const std::vector<NamedError>& cases) {
  for (const NamedError& k : cases) {
    const CliRun r = cli(dir, k.args);
    EXPECT_EQ(r.code, 2) << k.args << "\n" << r.out << r.err;
    EXPECT_NE(r.err.find(k.says), std::string::npos) << k.args << ": " << r.err;
  }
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
  const std::size_t points = run["refined_path"].size();
  ASSERT_EQ(run["eta_s"].size(), points);
  EXPECT_EQ(run["eta_s"].back(), run["travel_time_s"]);
  for (const char* key : {"crab_deg", "water_speed_mps", "ground_speed_mps"})
    EXPECT_EQ(run[key].size(), points) << key;
  EXPECT_TRUE(run["energy_j"].is_number());
  EXPECT_TRUE(doc["options"].contains("speed_mps"));
  EXPECT_NE(r.out.find("time saved"), std::string::npos) << r.out;
  // issue 21 item 3: the 26-connected route on the time beside the plane lattice; the colony run
  // delivers whichever refines faster, never slower than the route
  const Json& cur = doc["currents"];
  ASSERT_TRUE(cur["planned_on"] == "lattice" || cur["planned_on"] == "route") << cur.dump(1);
  ASSERT_TRUE(cur["route_value"].is_number()) << cur.dump(1);
  EXPECT_GT(cur["route_expanded"].get<long long>(), 0);
  if (cur["route_travel_time_s"].is_number()) {
    EXPECT_LE(run["travel_time_s"].get<double>(), cur["route_travel_time_s"].get<double>());
  }
  EXPECT_NE(r.out.find("26-connected route"), std::string::npos) << r.out;
  // without --currents: no currents output, and the vehicle's options are not reported
  const std::string plain = dir.path("plain.json");
  ASSERT_EQ(cli(dir, kShelf + " --json '" + plain + "'").code, 0);
  const Json p = Json::parse(slurp(plain));
  EXPECT_FALSE(p.contains("currents"));
  EXPECT_FALSE(p.contains("optimum_travel_time_s"));
  EXPECT_FALSE(p["options"].contains("speed_mps"));
  EXPECT_FALSE(p["runs"][0].contains("eta_s"));
  // through the current the colony scores its ants by travel time: another lattice path
  EXPECT_NE(p["runs"][0]["path"], run["path"]);
}

TEST(CliCurrents, TheDeliveredPathOfTheOptimumIsNoSlowerThanTheTimeOptimalLatticePath) {
  // before the request planned on the current: 11732.4 s (the length-refined path) against the
  // time-optimal lattice path's 11395.0 s
  const TempDir dir("cli_currents");
  const std::string json = dir.path("out.json");
  const CliRun r =
      cli(dir, kShelf + currents("shelf_jet.nc") + " --algorithm optimal --json '" + json + "'");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const Json doc = Json::parse(slurp(json));
  const double optimum = doc["optimum_travel_time_s"];
  const double delivered = doc["runs"][0]["travel_time_s"];
  EXPECT_LE(delivered, optimum);
  EXPECT_LT(optimum, doc["shortest_path_travel_time_s"].get<double>());
  std::printf("shelf_jet.nc: delivered %.1f s, time-optimal lattice path %.1f s, shortest %.1f s\n",
              delivered, optimum, doc["shortest_path_travel_time_s"].get<double>());
}

TEST(CliCurrents, NoHoldablePathExitsThreeNamingTheCurrent) {
  const TempDir dir("cli_currents");
  // westward into the jet's core (0.73 m/s at the goal) at 0.5 m/s through the water
  const std::string west = "--map '" + sourcePath("data/a_flat_shelf_21x21.asc") +
                           "' --start-index 20,4,6 --goal-index 0,10,5 --iterations 20";
  const CliRun r =
      cli(dir, west + currents("shelf_jet.nc") + " --speed-mps 0.5 --speed-min-mps 0.5");
  EXPECT_EQ(r.code, 3) << r.out << r.err;
  EXPECT_NE(r.out.find("current"), std::string::npos) << r.out;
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

TEST(CliCurrents, EnergyThroughATideIsPlannedAndSpendsLessThanTheTimePlan) {
  // shelf_tide.nc (4 m/s across the 1.5 m/s vehicle at its peak) leaving at 36000 s: the energy
  // objective plans on (time, energy) labels (it was refused before) and spends less than the
  // time plan's path; leaving at 20000 s it does not (docs/currents.md: a heuristic)
  const TempDir dir("cli_currents");
  const std::string tide = kShelf + currents("shelf_tide.nc") +
                           " --algorithm optimal --window-lateral 1 --window-vertical 1 "
                           "--depart-s 36000 --max-wait-s 20000 --wait-step-s 600 "
                           "--time-tolerance 1e-5 --energy-labels 4";  // seconds, not minutes
  double energy[2] = {0, 0};
  for (int n = 0; n < 2; ++n) {
    const std::string json = dir.path(n ? "energy.json" : "time.json");
    const CliRun r = cli(
        dir, tide + (n ? " --objective energy" : " --objective time") + " --json '" + json + "'");
    ASSERT_EQ(r.code, 0) << r.out << r.err;
    const Json doc = Json::parse(slurp(json));
    EXPECT_EQ(doc["currents"]["objective"], n ? "energy" : "time");
    const Json& run = doc["runs"][0];
    ASSERT_TRUE(run["holdable"].get<bool>()) << run.dump(1);
    energy[n] = run["energy_j"].get<double>();
  }
  EXPECT_LT(energy[1], energy[0]);
  std::printf("shelf_tide.nc leaving at 36000 s: energy plan %.4g J, time plan %.4g J\n", energy[1],
              energy[0]);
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

/// shelf_tide.nc's northward current at t [s]: 4 sin(2π t / 44712) m/s sampled every 1800 s,
/// linear in between (as the field interpolates it).
double shelfTide(double t) {
  const auto at = [](double s) { return 4 * std::sin(2 * kPi * s / 44712); };
  const double k = std::floor(t / 1800), f = t / 1800 - k;
  return (1 - f) * at(1800 * k) + f * at(1800 * (k + 1));
}

TEST(CliCurrents, ATideStrongerThanTheVehicleIsCrossedByWaiting) {
  // the shelf crossing at the flood's peak (t = 11178 s): 4 m/s northward across the track
  // against 1.5 m/s through the water, no lattice edge can be held
  const TempDir dir("cli_currents");
  const std::string tide = kShelf + currents("shelf_tide.nc") +
                           " --algorithm optimal --window-lateral 1 --window-vertical 1 "
                           "--depart-s 11178";
  const CliRun none = cli(dir, tide);
  EXPECT_EQ(none.code, 3) << none.out << none.err;
  EXPECT_NE(none.out.find("current"), std::string::npos) << none.out;
  EXPECT_NE(none.out.find("max_wait_s = 0"), std::string::npos) << none.out;
  // waiting up to 20000 s at a node (searched in 600 s steps, then bisected)
  const std::string json = dir.path("wait.json");
  const CliRun r = cli(dir, tide + " --max-wait-s 20000 --wait-step-s 600 --json '" + json + "'");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("waiting"), std::string::npos) << r.out;
  const Json doc = Json::parse(slurp(json));
  EXPECT_EQ(doc["options"]["max_wait_s"], 20000);
  EXPECT_EQ(doc["currents"]["optimum_wait_s"].size(), doc["currents"]["optimum_eta_s"].size());
  const Json& run = doc["runs"][0];
  ASSERT_TRUE(run["holdable"].get<bool>()) << run.dump(1);
  const Json& path = run["refined_path"];
  ASSERT_EQ(run["wait_s"].size(), path.size());
  ASSERT_EQ(run["eta_s"].size(), path.size());
  EXPECT_EQ(run["eta_s"].back(), run["travel_time_s"]);
  double waited = 0;
  const double V = 1.5;
  for (std::size_t n = 0; n + 1 < path.size(); ++n) {
    const double wait = run["wait_s"][n], eta = run["eta_s"][n], next = run["eta_s"][n + 1];
    waited += wait;
    EXPECT_GT(next, eta + wait) << n;  // the ETA includes the wait
    // the segment can be held where it starts when it is flown: the cross component of the
    // current (northward) within the vehicle's speed
    const Json &p = path[n]["position"], &q = path[n + 1]["position"];
    const double dx = q[0].get<double>() - p[0].get<double>(),
                 dy = q[1].get<double>() - p[1].get<double>(),
                 dz = q[2].get<double>() - p[2].get<double>();
    const double L = std::sqrt(dx * dx + dy * dy + dz * dz);
    const auto across = [&](double t) {  // |c|² − (c·d)² at time t
      const double c = shelfTide(11178 + t), along = c * dy / L;
      return c * c - along * along;
    };
    // (within the file's float32 samples: a wait ends where the current just lets it go)
    EXPECT_LE(across(eta + wait), V * V * (1 + 1e-5)) << "segment " << n << " at " << eta + wait;
    if (wait > 0) {  // and a minute earlier it could not
      EXPECT_GT(across(eta + wait - 60), V * V) << "segment " << n << " at " << eta + wait;
    }
  }
  EXPECT_EQ(run["wait_s"].back(), 0);
  EXPECT_GT(waited, 3000);  // the flood's peak does not pass in less
  std::printf("shelf_tide.nc at the flood's peak: delivered %.1f s, of which %.1f s waiting\n",
              run["travel_time_s"].get<double>(), waited);
}

TEST(CliCurrents, AnIsoDepartureIsTheSecondsAfterTheFieldsTimeOrigin) {
  // shelf_tide.nc's time axis: seconds since 2020-01-01 00:00:00, 0 .. 86400 s
  const TempDir dir("cli_currents");
  const std::string tide = kShelf + currents("shelf_tide.nc") +
                           " --algorithm optimal --window-lateral 1 --window-vertical 1 "
                           "--max-wait-s 20000 --wait-step-s 600";
  const auto optimum = [&](const std::string& depart, double& at) {
    const std::string json = dir.path("depart.json");
    const CliRun r = cli(dir, tide + " " + depart + " --json '" + json + "'");
    EXPECT_EQ(r.code, 0) << depart << "\n" << r.out << r.err;
    if (r.code != 0) return 0.0;
    const Json doc = Json::parse(slurp(json));
    at = doc["currents"]["depart_s"];
    return doc["optimum_travel_time_s"].get<double>();
  };
  double iso = -1, seconds = -1;
  const double a = optimum("--depart 2020-01-01T06:00:00Z", iso),
               c = optimum("--depart-s 21600", seconds);
  EXPECT_EQ(iso, 21600);
  EXPECT_EQ(seconds, 21600);
  EXPECT_EQ(a, c);
  // named errors, exit 2: outside the time axis (naming both; a zone is taken off), a field
  // without a time origin, neither a time nor seconds, both flags, no field
  const std::vector<NamedError> cases = {
      {tide + " --depart 2020-01-03T00:00:00Z",
       "2020-01-03T00:00:00Z is 172800 s after the time origin"},
      {tide + " --depart 2020-01-03T00:00:00Z", "2020-01-01T00:00:00Z .. 2020-01-02T00:00:00Z"},
      {tide + " --depart 2020-01-03T01:30:00+01:30", "is 172800 s after the time origin"},
      {kShelf + currents("shelf_jet.nc") + " --depart 2020-01-01T06:00:00Z", "time origin"},
      {tide + " --depart tomorrow", "neither an ISO 8601 time"},
      {tide + " --depart 2020-01-01T06:00:00Z --depart-s 5", "allowed one of them"},
      {kShelf + " --depart 2020-01-01T06:00:00Z", "needs --currents"},
  };
  expectExitTwoNaming(dir, cases);
}

TEST(CliCurrents, TheDepartureWindowPlansAtTheBestDeparture) {
  // shelf_tide.nc (4 m/s across the track at the peaks) with a 5 m/s vehicle: five departures
  // over the first half day, each the exact time-optimal lattice path
  const TempDir dir("cli_currents");
  const std::string tide = kShelf + currents("shelf_tide.nc") + " --speed-mps 5";
  const std::string json = dir.path("sweep.json");
  const CliRun r = cli(dir, tide +
                                " --depart-window 2020-01-01T00:00:00Z,2020-01-01T12:00:00Z,5 "
                                "--json '" +
                                json + "'");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("departure sweep: 5 departures"), std::string::npos) << r.out;
  const Json doc = Json::parse(slurp(json));
  const Json& s = doc["departure_sweep"];
  ASSERT_EQ(s["depart_s"].size(), 5u) << s.dump(1);
  ASSERT_EQ(s["travel_time_s"].size(), 5u);
  EXPECT_EQ(s["depart_s"][0], 0);
  EXPECT_EQ(s["depart_s"][4], 43200);
  double least = 1e300, most = 0;
  for (const Json& t : s["travel_time_s"])
    least = std::min(least, t.get<double>()), most = std::max(most, t.get<double>());
  // the best departure's travel time is the least of the sweep, the spread wide (the tide)
  EXPECT_EQ(s["best_travel_time_s"].get<double>(), least);
  EXPECT_GT(most, 1.2 * least);
  const double best = s["best_depart_s"];
  EXPECT_EQ(doc["currents"]["depart_s"], best);  // the request ran there
  EXPECT_EQ(doc["optimum_travel_time_s"].get<double>(), least);
  EXPECT_EQ(doc["options"]["depart_s"], 0);
  EXPECT_EQ(doc["options"]["depart_window_s"], 43200);
  EXPECT_EQ(doc["options"]["depart_count"], 5);
  // the field has a CF time origin: the best departure's ISO time, whole hours here
  ASSERT_TRUE(s.contains("best_depart")) << s.dump(1);
  const long hours = std::lround(best / 3600);
  EXPECT_EQ(hours * 3600.0, best);
  char iso[32];
  std::snprintf(iso, sizeof iso, "2020-01-01T%02ld:00:00Z", hours);
  EXPECT_EQ(s["best_depart"], iso);
  // the delivered path is the one planned at the best departure: the same as --depart-s there
  const std::string at = dir.path("at.json");
  const CliRun d =
      cli(dir, tide + " --depart-s " + std::to_string(hours * 3600) + " --json '" + at + "'");
  ASSERT_EQ(d.code, 0) << d.out << d.err;
  const Json direct = Json::parse(slurp(at));
  EXPECT_FALSE(direct.contains("departure_sweep"));
  EXPECT_EQ(direct["optimum_travel_time_s"], doc["optimum_travel_time_s"]);
  EXPECT_EQ(direct["runs"][0]["refined_path"], doc["runs"][0]["refined_path"]);
  EXPECT_EQ(direct["runs"][0]["travel_time_s"], doc["runs"][0]["travel_time_s"]);
  EXPECT_EQ(direct["currents"]["planned_on"], doc["currents"]["planned_on"]);
  // the table's options do the same in seconds
  const std::string table = dir.path("table.json");
  const CliRun t =
      cli(dir, tide + " --depart-window-s 43200 --depart-count 5 --json '" + table + "'");
  ASSERT_EQ(t.code, 0) << t.out << t.err;
  EXPECT_EQ(Json::parse(slurp(table))["departure_sweep"], s);
}

TEST(CliCurrents, AlongTheGlobalRouteEachLegsOptimumOnTheObjectiveIsReported) {
  // one vertical column of the shelf: no plane lattice joins the ends, the request plans along
  // the global route; through the jet each leg's exact optimum on the time, and when it leaves
  const TempDir dir("cli_currents");
  const std::string column = "--map '" + sourcePath("data/a_flat_shelf_21x21.asc") +
                             "' --start-index 10,10,5 --goal-index 10,10,9 --runs 2";
  const std::string json = dir.path("route.json");
  const CliRun r =
      cli(dir, column + currents("shelf_jet.nc") + " --depart-s 100 --json '" + json + "'");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("leaving at 100.0 s"), std::string::npos) << r.out;
  const Json doc = Json::parse(slurp(json));
  ASSERT_TRUE(doc.contains("route")) << doc.dump(1);
  const Json& route = doc["route"];
  EXPECT_EQ(route["objective"], "time");
  ASSERT_FALSE(route["legs"].empty());
  double sum = 0, depart = 100;
  for (const Json& leg : route["legs"]) {
    ASSERT_TRUE(leg["optimum_value"].is_number()) << leg.dump(1);
    EXPECT_NEAR(leg["depart_s"].get<double>(), depart, 1e-9 * depart);  // as the chain arrives
    sum += leg["optimum_value"].get<double>();
    depart += leg["optimum_value"].get<double>();
  }
  const double chained = route["chained_optimum_value"];
  EXPECT_NEAR(sum, chained, 1e-9 * chained);
  EXPECT_NEAR(doc["optimum_travel_time_s"].get<double>(), chained, 1e-6 * chained);
  // by length, and without a field: no value on an objective
  for (const std::string& other :
       {currents("shelf_jet.nc") + " --objective length", std::string()}) {
    const std::string plain = dir.path("plain.json");
    const CliRun p = cli(dir, column + other + " --json '" + plain + "'");
    ASSERT_EQ(p.code, 0) << p.out << p.err;
    const Json d = Json::parse(slurp(plain));
    EXPECT_FALSE(d["route"].contains("objective")) << other;
    EXPECT_FALSE(d["route"]["legs"][0].contains("optimum_value")) << other;
    EXPECT_EQ(p.out.find("leaving at"), std::string::npos) << other;
  }
}

TEST(CliCurrents, EachBadDepartureWindowExitsTwoNamingIt) {
  const TempDir dir("cli_currents");
  const std::string tide = kShelf + currents("shelf_tide.nc") + " --speed-mps 5";
  const std::vector<NamedError> cases = {
      {kShelf + " --depart-window 0,3600,3", "needs --currents"},
      {tide + " --depart-window 0,3600", "allowed FROM,TO,COUNT"},
      {tide + " --depart-window 0,3600,3,4", "allowed FROM,TO,COUNT"},
      {tide + " --depart-window 0,3600,1", "COUNT 1 is not an integer in 2 .. 10000"},
      {tide + " --depart-window 0,3600,x", "COUNT x"},
      {tide + " --depart-window 3600,0,3", "not after FROM"},
      {tide + " --depart-window tomorrow,3600,3", "--depart-window FROM tomorrow is neither"},
      {tide + " --depart-window 0,2020-01-03T00:00:00Z,3", "outside its time axis"},
      {tide + " --depart-window 0,100000,3", "vehicle.depart_window_s = 100000"},
      {tide + " --depart-window 0,3600,3 --depart-s 5", "allowed --depart-window alone"},
      {tide + " --depart-window 0,3600,3 --depart 2020-01-01T01:00:00Z",
       "allowed --depart-window alone"},
      {tide + " --depart-count 1", "depart_count"},
      {kShelf + currents("shelf_jet.nc") + " --depart-window 2020-01-01T00:00:00Z,3600,3",
       "time origin"},
  };
  expectExitTwoNaming(dir, cases);
}

}  // namespace
}  // namespace iaco3d::test
