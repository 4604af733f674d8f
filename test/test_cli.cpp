// The CLI iaco3d_plan, run as a program on the bundled grid: exit codes 0 / 2 / 3, the JSON
// schema, messages on stderr, and seeds S, S+1, S+2 for --runs 3.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_runner.hpp"
#include "fixtures.hpp"
#include "special_files.hpp"

namespace iaco3d::test {
namespace {

using Json = nlohmann::json;

const std::string kMap = "--map '" + sourcePath("data/a_flat_shelf_21x21.asc") + "'";
const std::string kEnds = " --start-index 0,10,5 --goal-index 20,4,6";
// The same crossing by position (index ends depend on --levels).
const std::string kWorldEnds = " --start 283200,5416800,-40 --goal 303200,5410800,-40";

TEST(Cli, PlansAndWritesTheDocumentedJson) {
  const TempDir dir("cli");
  const std::string json = dir.path("out.json");
  const CliRun r =
      cli(dir, kMap + kEnds + " --runs 3 --seed 7 --iterations 20 --json '" + json + "'");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const Json doc = Json::parse(slurp(json));
  for (const char* key : {"algorithm", "lattice", "runs", "summary", "optimum_length_m"})
    ASSERT_TRUE(doc.contains(key)) << key;
  EXPECT_EQ(doc["algorithm"], "iaco");
  EXPECT_EQ(doc["lattice"]["shape"], Json::parse("[21, 21, 11]"));
  for (const char* key : {"origin", "spacing"}) ASSERT_EQ(doc["lattice"][key].size(), 3u) << key;
  const double opt = doc["optimum_length_m"];
  ASSERT_EQ(doc["runs"].size(), 3u);
  double sum = 0, lo = kInf, hi = 0;
  for (std::size_t n = 0; n < 3; ++n) {
    const Json& run = doc["runs"][n];
    for (const char* key : {"seed", "status", "length_m", "gap", "time_s", "iterations",
                            "stopped_at_optimum", "path", "history"})
      ASSERT_TRUE(run.contains(key)) << key;
    EXPECT_EQ(run["seed"], 7 + n);  // seeds S, S+1, S+2
    EXPECT_EQ(run["status"], "success");
    const double len = run["length_m"];
    // issue 23 item 5: a colony stops once its best equals the exact optimum
    if (run["stopped_at_optimum"].get<bool>()) {
      EXPECT_LT(run["iterations"].get<int>(), 20);
      EXPECT_LE(len, opt * (1 + kOptimumTolerance));
    } else {
      EXPECT_EQ(run["iterations"], 20);
    }
    EXPECT_EQ(run["history"].size(), run["iterations"].get<std::size_t>());
    EXPECT_GE(len, opt * (1 - 1e-12));
    EXPECT_NEAR(run["gap"].get<double>(), len / opt - 1, 1e-12);
    sum += len;
    lo = std::min(lo, len);
    hi = std::max(hi, len);
    // The path: one node per plane from the start to the goal, positions on the lattice.
    const Json& path = run["path"];
    ASSERT_EQ(path.size(), 21u);
    EXPECT_EQ(path.front()["index"], Json::parse("[0, 10, 5]"));
    EXPECT_EQ(path.back()["index"], Json::parse("[20, 4, 6]"));
    double measured = 0;
    for (std::size_t p = 0; p < path.size(); ++p) {
      for (int c = 0; c < 3; ++c) {
        const double want =
            doc["lattice"]["origin"][c].get<double>() +
            path[p]["index"][c].get<int>() * doc["lattice"]["spacing"][c].get<double>();
        EXPECT_NEAR(path[p]["position"][c].get<double>(), want, 1e-6);
      }
      if (p > 0) {
        double d2 = 0;
        for (int c = 0; c < 3; ++c) {
          const double d =
              path[p]["position"][c].get<double>() - path[p - 1]["position"][c].get<double>();
          d2 += d * d;
        }
        measured += std::sqrt(d2);
      }
    }
    EXPECT_NEAR(measured, len, 1e-6 * len);
  }
  const Json& s = doc["summary"];
  for (const char* key :
       {"mean_length_m", "min_length_m", "max_length_m", "mean_time_s", "mean_gap"})
    ASSERT_TRUE(s.contains(key)) << key;
  EXPECT_NEAR(s["mean_length_m"].get<double>(), sum / 3, 1e-9 * sum);
  EXPECT_EQ(s["min_length_m"].get<double>(), lo);
  EXPECT_EQ(s["max_length_m"].get<double>(), hi);
  EXPECT_NEAR(s["mean_gap"].get<double>(), sum / 3 / opt - 1, 1e-12);

  // The second run of --runs 3 --seed 7 is the run of --seed 8, bit for bit.
  const std::string json8 = dir.path("seed8.json");
  ASSERT_EQ(cli(dir, kMap + kEnds + " --seed 8 --iterations 20 --json '" + json8 + "'").code, 0);
  const Json one = Json::parse(slurp(json8));
  EXPECT_EQ(one["runs"][0]["path"], doc["runs"][1]["path"]);
  EXPECT_EQ(one["runs"][0]["length_m"].get<double>(), doc["runs"][1]["length_m"].get<double>());
}

TEST(Cli, TheRefinedPathBeginsAndEndsAtTheRequestedPointsEvenAboveAnInfeasibleNode) {
  // Issue 23: a flat seabed at -100 m, clearance 3 m, levels every 10 m from -100: the start
  // 4 m above the seabed is in open water, its nearest node (level 0) is not. It used to be
  // refused ("snaps to node ... which is infeasible"); the refined path now begins at it.
  const TempDir dir("cli_ends");
  std::string asc = "ncols 21\nnrows 21\nxllcorner 280000\nyllcorner 5300000\ncellsize 100\n";
  for (int n = 0; n < 21 * 21; ++n) asc += "-100 ";
  std::ofstream(dir.path("flat.asc")) << asc << "\n";
  const std::string json = dir.path("out.json");
  const double start[3] = {280280, 5301070, -96}, goal[3] = {281760, 5300860, -55};
  const std::string ends = " --start 280280,5301070,-96 --goal 281760,5300860,-55";
  for (const std::string limits : {"", " --max-pitch-deg 20 --min-turn-radius-m 50"}) {
    const CliRun r = cli(dir, "--map '" + dir.path("flat.asc") + "' --clearance 3" + ends + limits +
                                  " --iterations 20 --json '" + json + "'");
    ASSERT_EQ(r.code, 0) << r.out << r.err;
    const Json doc = Json::parse(slurp(json));
    EXPECT_EQ(doc["start_join"]["joined"], true);
    EXPECT_EQ(doc["goal_join"]["joined"], true);
    const Json& rp = doc["runs"][0]["refined_path"];
    ASSERT_GE(rp.size(), 2u);
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(rp.front()["position"][c].get<double>(), start[c]) << limits;
      EXPECT_EQ(rp.back()["position"][c].get<double>(), goal[c]) << limits;
    }
  }
  // With a tolerance below the 6 m to the lowest feasible node, it is refused naming it.
  const CliRun refused =
      cli(dir, "--map '" + dir.path("flat.asc") + "' --clearance 3" + ends + " --tolerance-m 5");
  EXPECT_EQ(refused.code, 2) << refused.out << refused.err;
  EXPECT_NE(refused.err.find("no feasible lattice node within 5 m"), std::string::npos)
      << refused.err;
}

TEST(Cli, TheEnvelopeFlagsBoundTheEndsAndAnEmptyBandIsRefused) {
  const TempDir dir("cli_envelope");
  const CliRun deep = cli(dir, kMap + kWorldEnds + " --max-depth-m 30");  // the ends are at 40 m
  EXPECT_EQ(deep.code, 2) << deep.out << deep.err;
  EXPECT_NE(deep.err.find("deeper than max_depth_m = 30 m"), std::string::npos) << deep.err;
  const CliRun band = cli(dir, kMap + kWorldEnds + " --clearance 3 --max-altitude-m 2");
  EXPECT_EQ(band.code, 2) << band.out << band.err;
  EXPECT_NE(band.err.find("max_altitude_m = 2 m leaves no water"), std::string::npos) << band.err;
  const std::string json = dir.path("out.json");
  ASSERT_EQ(cli(dir, kMap + kWorldEnds + " --max-depth-m 60 --json '" + json + "'").code, 0);
  for (const Json& p : Json::parse(slurp(json))["runs"][0]["refined_path"])
    EXPECT_GE(p["position"][2].get<double>(), -60 - 1e-9);
}

TEST(Cli, OptimalHasZeroGap) {
  const TempDir dir("cli");
  const std::string json = dir.path("opt.json");
  ASSERT_EQ(cli(dir, kMap + kEnds + " --algorithm optimal --runs 4 --json '" + json + "'").code, 0);
  const Json doc = Json::parse(slurp(json));
  EXPECT_EQ(doc["algorithm"], "optimal");
  ASSERT_EQ(doc["runs"].size(), 1u);  // deterministic: one run whatever --runs says
  EXPECT_EQ(doc["runs"][0]["length_m"].get<double>(), doc["optimum_length_m"].get<double>());
  EXPECT_EQ(doc["runs"][0]["gap"].get<double>(), 0.0);
}

TEST(Cli, BadInputExitsWithTwoAndSaysWhyOnStderr) {
  const TempDir dir("cli");
  const std::string missing = "--map '" + dir.path("nope.asc") + "'";
  const std::string broken = "--map '" + dir.file("broken.asc", "ncols 2\nnrows 1\n") + "'";
  const std::vector<std::pair<std::string, std::string>> cases{
      {kMap + kEnds + " --alpha -1", "colony.alpha = -1 is out of range"},
      {kMap + kEnds + " --algorithm aco --zeta 1", "aco.zeta = 1"},
      {kMap + kEnds + " --window-vertical 9", "search.window_vertical = 9"},
      {kMap + kEnds + " --runs 0", "--runs 0"},
      {kMap + " --start-index 0,10,5 --goal-index 21,4,6",
       "goal index (21, 4, 6) is outside the lattice"},
      {kMap + " --start-index 0,10,0 --goal-index 20,4,6", "start index (0, 10, 0)"},
      {kMap + kWorldEnds + " --levels 100000", "search.max_edge_checks allows 500000000"},
      {kMap + " --start-index 0,10 --goal-index 20,4,6", "three comma-separated numbers"},
      {kMap + " --start 1,2,3 --goal-index 20,4,6", "outside the lattice"},
      {kEnds, "--map is required"},
      {missing + kEnds, "cannot open"},
      {broken + kEnds, "broken.asc"},
  };
  for (const auto& c : cases) {
    const CliRun r = cli(dir, c.first);
    EXPECT_EQ(r.code, 2) << c.first << "\n" << r.out << r.err;
    EXPECT_NE(r.err.find(c.second), std::string::npos) << c.first << "\nstderr: " << r.err;
  }
  // CLI11's own parse errors (unknown flag, wrong type) are bad input too.
  EXPECT_EQ(cli(dir, kMap + kEnds + " --no-such-flag").code, 2);
  EXPECT_EQ(cli(dir, kMap + kEnds + " --ants many").code, 2);
}

/// The "Maximum resident set size (kbytes)" of a `/usr/bin/time -v` report, or -1.
long maxRssKb(const std::string& report) {
  const std::string key = "Maximum resident set size (kbytes): ";
  const auto at = report.find(key);
  return at == std::string::npos ? -1 : std::stol(report.substr(at + key.size()));
}

TEST(Cli, MapsThatAreNotRegularFilesAreRefusedAtOnceInLittleMemory) {
  // Issue 25: --map /dev/zero behind a .asc or .bt link read an endless header token (3.25 GB
  // at 20 s, still running at 60 s); a FIFO blocked in open(). Each kind, under every reader's
  // extension, and /dev/urandom itself, exits 2 naming it in under 1 s and 100 MB.
  if (!std::filesystem::exists("/usr/bin/time")) GTEST_SKIP() << "no /usr/bin/time";
  const TempDir dir("cli_special");
  std::vector<SpecialFile> files{{"/dev/urandom", "is a character device"},
                                 {"/dev/zero", "is a character device"}};
  for (const char* ext : {".asc", ".bt", ".tif"})
    for (const SpecialFile& f : makeSpecialFiles(dir.path(std::string("s") + ext), ext))
      files.push_back(f);
  ASSERT_GE(files.size(), 14u);
  for (const SpecialFile& f : files) {
    SCOPED_TRACE(f.path);
    const std::string time = dir.path("time.txt"), err = dir.path("stderr.txt");
    const std::string cmd = "/usr/bin/time -v -o '" + time + "' '" + IACO3D_PLAN_EXE + "' --map '" +
                            f.path + "'" + kEnds + " > /dev/null 2> '" + err + "'";
    const auto t0 = std::chrono::steady_clock::now();
    const int status = std::system(cmd.c_str());
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::string message = slurp(err);
    EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 2) << message;
    EXPECT_NE(message.find(f.kind), std::string::npos) << message;
    EXPECT_NE(message.find("allowed a regular file"), std::string::npos) << message;
    EXPECT_LT(seconds, 1.0);
    const long rss = maxRssKb(slurp(time));
    EXPECT_GT(rss, 0);
    EXPECT_LT(rss, 100 * 1024) << "kB";
  }
}

TEST(Cli, TheTimeLimitBoundsManyRunsAndTheJsonListsOnlyTheRunsBegun) {
  // Issue 25: --runs 100000 --time-limit 3 ran 58 s (2.6 GB); --runs 20000 --time-limit 1
  // wrote a 114 MB JSON of 19,407 timed_out runs.
  const TempDir dir("cli");
  const std::string json = dir.path("many.json");
  const auto t0 = std::chrono::steady_clock::now();
  // (runs of every iteration: stopped at the optimum, each takes a fraction of a millisecond)
  const CliRun r =
      cli(dir, kMap + kEnds + " --runs 100000 --no-stop-at-optimum --time-limit 3 --json '" + json +
                   "'");
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(took, 4.0);
  ASSERT_EQ(r.code, 0) << r.out << r.err;  // timed out with the best path so far
  const Json doc = Json::parse(slurp(json));
  EXPECT_EQ(doc["status"], "timed_out");
  EXPECT_EQ(doc["runs_requested"], 100000);
  EXPECT_GT(doc["runs_skipped"].get<int>(), 0);
  EXPECT_EQ(doc["runs"].size(), doc["runs_begun"].get<std::size_t>());
  EXPECT_EQ(doc["runs_begun"].get<int>() + doc["runs_skipped"].get<int>(), 100000);
  EXPECT_LT(std::filesystem::file_size(json), 20u << 20) << "only the runs begun are written";
  EXPECT_NE(r.out.find("the time limit ended before the other"), std::string::npos) << r.out;
}

TEST(Cli, ATimeLimitEndedBeforeAnyPathExitsWithFive) {
  // Issue 25: it exited 3 ("no path"), which says no path exists; docs/reliability.md decides
  // 5 for "timed out before any path", 0 for "timed out with the best path so far".
  const TempDir dir("cli");
  const std::string json = dir.path("t.json");
  const CliRun r = cli(dir, kMap + kEnds + " --time-limit 0 --json '" + json + "'");
  EXPECT_EQ(r.code, 5) << r.out << r.err;
  EXPECT_NE(r.out.find("timed_out: "), std::string::npos) << r.out;
  EXPECT_EQ(Json::parse(slurp(json))["status"], "timed_out");
  const CliRun best =
      cli(dir, kMap + kEnds + " --iterations 100000000 --no-stop-at-optimum --time-limit 0.3");
  EXPECT_EQ(best.code, 0) << best.out << best.err;
  EXPECT_NE(best.out.find("timed_out: "), std::string::npos) << best.out;
}

TEST(Cli, SeedsTakeTheFullSixtyFourBitRangeAndARefusedOneIsQuotedAsWritten) {
  // Issue 25: 18446744073709551615 was refused (the largest accepted 2^64 - 2048) and
  // 18446744073709551616 was reported as ...551615.
  const TempDir dir("cli");
  const std::string json = dir.path("s.json");
  const CliRun r =
      cli(dir, kMap + kEnds + " --seed 18446744073709551615 --runs 2 --iterations 3 --json '" +
                   json + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const Json doc = Json::parse(slurp(json));
  EXPECT_EQ(doc["runs"][0]["seed"].get<std::uint64_t>(), 18446744073709551615ull);
  EXPECT_EQ(doc["runs"][1]["seed"].get<std::uint64_t>(), 0u);  // S + 1 modulo 2^64
  for (const char* bad : {"18446744073709551616", "1e3", "-1", "18446744073709551615000"}) {
    const CliRun b = cli(dir, kMap + kEnds + " --seed " + bad);
    EXPECT_EQ(b.code, 2) << bad;
    EXPECT_NE(b.err.find(std::string("--seed '") + bad + "'"), std::string::npos) << b.err;
    EXPECT_NE(b.err.find("0 .. 18446744073709551615"), std::string::npos) << b.err;
  }
}

TEST(Cli, ALatticeBeyondTheWorkBoundIsRefusedBeforeAnyEdgeCheck) {
  // Issue 10 item 5: --levels 100000 (4.4e7 nodes, 6e8 segment checks) ran for minutes; now
  // refused from the footprint, before the graph is built, naming the count and the bound.
  const TempDir dir("cli");
  const CliRun r = cli(dir, kMap + kWorldEnds + " --levels 100000");
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("segment checks; search.max_edge_checks allows 500000000"),
            std::string::npos)
      << r.err;
  // The bound is an option: its value is the one named.
  const CliRun raised = cli(dir, kMap + kWorldEnds + " --levels 100000 --max-edge-checks 1e3");
  EXPECT_NE(raised.err.find("allows 1000"), std::string::npos) << raised.err;
}

TEST(Cli, StartAndGoalInOneVerticalColumnArePlannedAlongTheRoute) {
  // No plane lattice joins two nodes of one column (the planes lie along x or y); the route does
  // (issue 9: a path whenever one exists). Before, this was exit 2 "same vertical column".
  const TempDir dir("cli");
  const std::string json = dir.path("column.json");
  const CliRun r =
      cli(dir, kMap + " --start-index 3,10,5 --goal-index 3,10,7 --json '" + json + "'");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const Json doc = Json::parse(slurp(json));
  EXPECT_EQ(doc["status"], "success");
  EXPECT_EQ(doc["main_axis"], "+z");
  ASSERT_FALSE(doc["runs"].empty());
  const Json& path = doc["runs"][0]["path"];
  ASSERT_GE(path.size(), 2u);
  EXPECT_EQ(path.front()["position"][0], path.back()["position"][0]);
  EXPECT_EQ(path.front()["position"][1], path.back()["position"][1]);
  EXPECT_LT(path.front()["position"][2].get<double>(), path.back()["position"][2].get<double>());
}

TEST(Cli, NoPlaneLatticePathIsPlannedAlongTheRoute) {
  const TempDir dir("cli");
  const std::string json = dir.path("none.json");
  // Goal 6 rows across, but no lateral moves allowed: the plane lattice has no path, a
  // collision-free path exists, so the request plans along the global route (issue 9; exit 3 only
  // when no path exists at all: test_route.cpp, RouteCli.NoPathExitsThreeAndSaysWhy).
  const CliRun r = cli(dir, kMap + kEnds + " --window-lateral 0 --json '" + json + "'");
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  const Json doc = Json::parse(slurp(json));
  EXPECT_EQ(doc["status"], "success");
  EXPECT_TRUE(doc.contains("route"));
  EXPECT_FALSE(doc["runs"].empty());
}

TEST(Cli, AnUnwritableJsonIsRefusedBeforePlanningAndLeavesNoTemporaryFile) {
  const TempDir dir("cli");
  // --json into a directory: exit 4 before any planning, no <path>.tmp left behind.
  const std::string sub = dir.path("adir");
  std::filesystem::create_directory(sub);
  CliRun r = cli(dir, kMap + kEnds + " --json '" + sub + "'");
  EXPECT_EQ(r.code, 4) << r.out << r.err;
  EXPECT_NE(r.err.find("is a directory"), std::string::npos) << r.err;
  EXPECT_EQ(r.out.find("run 1"), std::string::npos) << "nothing was planned: " << r.out;
  EXPECT_FALSE(std::filesystem::exists(sub + ".tmp"));
  // A missing directory: the same, named.
  r = cli(dir, kMap + kEnds + " --json '" + dir.path("no/such/dir/out.json") + "'");
  EXPECT_EQ(r.code, 4) << r.out << r.err;
  EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r.err;
}

TEST(Cli, EnumChoicesAreListedAndANegativeSeedIsRefused) {
  const TempDir dir("cli");
  const CliRun help = cli(dir, "--help");
  EXPECT_NE(help.out.find("(iaco, aco, optimal)"), std::string::npos) << help.out;
  EXPECT_EQ(help.out.find("->"), std::string::npos) << "no garbled CLI11 transformer text";
  const CliRun bad = cli(dir, kMap + kEnds + " --algorithm foo");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--algorithm 'foo' is not allowed: allowed iaco, aco, optimal"),
            std::string::npos)
      << bad.err;
  const CliRun seed = cli(dir, kMap + kEnds + " --seed -1");
  EXPECT_EQ(seed.code, 2) << seed.out;
  EXPECT_NE(seed.err.find("negative"), std::string::npos) << seed.err;
  // The preset comes first and a flag overrides it, wherever it stands on the line.
  const std::string json = dir.path("p.json");
  const CliRun p =
      cli(dir, kMap + kEnds + " --ants 4 --preset paper --iterations 3 --json '" + json + "'");
  ASSERT_EQ(p.code, 0) << p.err;
  const Json doc = Json::parse(slurp(json));
  EXPECT_EQ(doc["options"]["ants"], 4);
  EXPECT_EQ(doc["options"]["local_factor"], 1.0);  // from the paper preset
}

TEST(Cli, OptionsTableListsEveryOption) {
  const TempDir dir("cli");
  const CliRun r = cli(dir, "--options-table");
  ASSERT_EQ(r.code, 0);
  PlannerOptions po;
  int rows = 0;
  po.visit([&](auto&, const FieldInfo& f) {
    ++rows;
    EXPECT_NE(r.out.find("(`" + std::string(f.name) + "`)"), std::string::npos) << f.name;
  });
  EXPECT_GT(rows, 20);
}

}  // namespace
}  // namespace iaco3d::test
