// Tests of the path refinement (include/iaco3d/refine/refine.hpp): validity under the map's own
// check, never longer than the lattice path, exact end points, vehicle limits, clear failures.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "fixtures.hpp"
#include "iaco3d/iaco3d.hpp"
#include "iaco3d/refine/refine.hpp"

namespace iaco3d {
namespace {

const char* kGrids[] = {IACO3D_SOURCE_DIR "/data/a_flat_shelf_21x21.asc",
                        IACO3D_SOURCE_DIR "/data/b_steep_slope_21x21.asc"};

/// A random west→east or south→north request on the paper lattice (21x21x11) with a reachable
/// goal; the generator is seeded, so the cases are the same on every run. Each draw is its own
/// statement: the order in which a constructor's arguments are evaluated is unspecified (g++
/// goes right to left, clang left to right), and drawing inside one call gave each compiler
/// other cases.
struct Case {
  Index3 start, goal;
};
std::vector<Case> randomCases(const Lattice& lattice, const BathymetryMap& map,
                              const SearchOptions& so, int count, std::uint64_t seed) {
  std::mt19937_64 gen(seed);
  auto pick = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(gen); };
  std::vector<Case> out;
  for (int tries = 0; int(out.size()) < count && tries < 1000; ++tries) {
    const bool alongX = pick(0, 1) == 0;
    Index3 s, g;
    s[0] = pick(0, 3);
    s[1] = pick(0, 20);
    g[0] = pick(17, 20);
    g[1] = pick(0, 20);
    if (!alongX) std::swap(s[0], s[1]), std::swap(g[0], g[1]);
    std::vector<int> ks, kg;
    for (int k = 0; k < lattice.shape()[2]; ++k) {
      if (lattice.feasible(Index3(s[0], s[1], k))) ks.push_back(k);
      if (lattice.feasible(Index3(g[0], g[1], k))) kg.push_back(k);
    }
    if (ks.empty() || kg.empty()) continue;
    s[2] = ks[pick(0, int(ks.size()) - 1)];
    g[2] = kg[pick(0, int(kg.size()) - 1)];
    if (!SearchGraph(lattice, map, s, g, so).reachable()) continue;
    out.push_back({s, g});
  }
  return out;
}

/// Every property a refined path must have, checked against the map's own segment test.
void expectValid(const BathymetryMap& map, const std::vector<Vec3>& lattice, const RefinedPath& r,
                 const RefineOptions& ro, const std::string& what) {
  ASSERT_TRUE(bool(r)) << what << ": " << r.message;
  ASSERT_GE(r.positions.size(), 2u) << what;
  // The exact start and goal, bit for bit.
  EXPECT_EQ(r.positions.front(), lattice.front()) << what;
  EXPECT_EQ(r.positions.back(), lattice.back()) << what;
  // Never longer than the lattice path (exactly, under the same summation; densified points
  // change the sum only by rounding), never shorter than the straight line.
  const double rounding = ro.densify_spacing_m > 0 ? 1e-12 * polylineLength(lattice) : 0.0;
  EXPECT_LE(r.length_m, polylineLength(lattice) + rounding) << what;
  EXPECT_GE(r.length_m, (lattice.back() - lattice.front()).norm() - 1e-9) << what;
  EXPECT_NEAR(r.length_m, polylineLength(r.positions), 1e-9 * r.length_m) << what;
  // Free, within the pitch limit and the turning radius: the library's one path validator.
  EXPECT_TRUE(test::validDelivered(map, r.positions, PathLimits::of(ro))) << what;
  for (std::size_t n = 0; ro.densify_spacing_m > 0 && n + 1 < r.positions.size(); ++n)
    EXPECT_LE((r.positions[n + 1] - r.positions[n]).norm(), ro.densify_spacing_m * (1 + 1e-9))
        << what << ": segment " << n;
}

TEST(Refine, RandomRequestsOnBothGridsGiveValidShorterPaths) {
  for (const char* file : kGrids) {
    for (double minDepth : {0.0, 20.0}) {
      BathymetryOptions bo;
      bo.min_depth = minDepth;
      bo.clearance = 5;
      const BathymetryMap map(readEsriAscii(file), bo);
      const Lattice lattice = Lattice::fromMap(map, map.defaultGeometry(11));
      PlannerOptions po;
      po.colony.iterations = 20;

      int n = 0;
      for (const Case& c : randomCases(lattice, map, po.search, 6, 42)) {
        const SearchGraph graph(lattice, map, c.start, c.goal, po.search);
        for (Algorithm alg : {Algorithm::kIaco, Algorithm::kOptimal}) {
          PlannerOptions run = po;
          run.algorithm = alg;
          run.colony.seed = std::uint64_t(++n);
          const PlanResult res = plan(graph, run);
          ASSERT_TRUE(bool(res));
          const RefineOptions ro;
          const RefinedPath r = refinePath(map, res.positions, ro);
          expectValid(map, res.positions, r, ro,
                      std::string(file) + " " + toString(alg) + " " + detail::str(c.start) +
                          " -> " + detail::str(c.goal));
          // The lattice path zig-zags plane by plane: refining it must pay off. Where the straight
          // line is free the refinement is that line, however close to straight the lattice path
          // already was (a lattice diagonal); elsewhere it gains at least 0.01 %.
          if (map.isSegmentFree(res.positions.front(), res.positions.back()))
            EXPECT_EQ(r.positions.size(), 2u);
          else
            EXPECT_LT(r.length_m, res.length_m * (1 - 1e-4));
        }
      }
      EXPECT_GE(n, 8) << file << ": too few reachable random requests";
    }
  }
}

TEST(Refine, VehicleLimitsAreMetOnSeededRuns) {
  int ok = 0, total = 0;
  for (const char* file : kGrids) {
    BathymetryOptions bo;
    bo.clearance = 5;
    const BathymetryMap map(readEsriAscii(file), bo);
    const Lattice lattice = Lattice::fromMap(map, map.defaultGeometry(11));
    RefineOptions ro;
    ro.max_pitch_deg = 8;
    ro.min_turn_radius_m = 150;
    ro.densify_spacing_m = 250;
    PlannerOptions po;
    po.colony.iterations = 20;

    for (const Case& c0 : randomCases(lattice, map, po.search, 8, 7)) {
      PlannerOptions run = po;
      run.search.window_vertical =
          windowVerticalForPitch(lattice.geometry(), c0.start, c0.goal, ro.max_pitch_deg);
      const SearchGraph graph(lattice, map, c0.start, c0.goal, run.search);
      if (!graph.reachable()) continue;  // the limit (or the terrain under it) rules it out
      run.colony.seed = std::uint64_t(total + 1);
      const PlanResult res = plan(graph, run);
      ASSERT_TRUE(bool(res));
      ++total;
      const RefinedPath r = refinePath(map, res.positions, ro);
      if (!r) {
        EXPECT_FALSE(r.message.empty());
        EXPECT_TRUE(r.positions.empty()) << "a failed refinement must not return a path";
        continue;
      }
      ++ok;
      expectValid(map, res.positions, r, ro, std::string(file) + " " + detail::str(c0.start));
    }
  }
  ASSERT_GE(total, 8);
  // Arcs of 150 m at corners of kilometre-long segments almost always fit.
  EXPECT_GE(ok, total * 3 / 4) << ok << " of " << total << " refinements met the limits";
  std::printf("vehicle limits met on %d of %d seeded runs\n", ok, total);
}

TEST(Refine, TautPathAroundAWallIsNearTheAnalyticOptimum) {
  // An infinite vertical wall on the plane x = 5 for y < 1 (no seabed): the shortest path from
  // (0, 0, 0) to (10, 0, 0) bends around the wall's edge at (5, 1): length 2·√26.
  struct Wall {
    bool isFree(const Vec3& p) const { return !(std::abs(p.x() - 5) < 1e-12 && p.y() < 1); }
    bool isSegmentFree(const Vec3& a, const Vec3& b) const {
      if ((a.x() - 5) * (b.x() - 5) > 0) return isFree(a) && isFree(b);
      if (a.x() == b.x()) return a.y() >= 1 && b.y() >= 1;
      const double t = (5 - a.x()) / (b.x() - a.x());
      return a.y() + t * (b.y() - a.y()) >= 1;
    }
    std::string whyNotFree(const Vec3& p) const { return isFree(p) ? "" : "in the wall"; }
  } wall;
  // A lattice-like detour: plane by plane, up to y = 4 and back, with a vertical wiggle.
  std::vector<Vec3> path;
  const double ys[] = {0, 1, 2, 3, 4, 4, 3, 2, 1, 0, 0};
  const double zs[] = {0, 1, 1, 0, -1, 0, 1, 0, 0, 1, 0};
  for (int i = 0; i <= 10; ++i) path.emplace_back(i, ys[i], zs[i]);
  ASSERT_TRUE(wall.isSegmentFree(path[4], path[5]));
  const RefinedPath r = refinePath(wall, path);
  ASSERT_TRUE(bool(r)) << r.message;
  const double best = 2 * std::sqrt(26.0);
  EXPECT_GE(r.length_m, best - 1e-9);
  EXPECT_LE(r.length_m, best * 1.001) << "refined " << r.length_m << " vs optimum " << best;
  EXPECT_TRUE(test::validDelivered(wall, r.positions));
}

TEST(Refine, SameInputGivesTheSamePathBitForBit) {
  const BathymetryMap map(readEsriAscii(kGrids[1]), {0, 480});
  const Lattice lattice = Lattice::fromMap(map, map.defaultGeometry(11));
  const PlanResult res = plan(lattice, map, Index3(18, 0, 6), Index3(18, 20, 6), PlannerOptions{});
  ASSERT_TRUE(bool(res));
  RefineOptions ro;
  ro.min_turn_radius_m = 100;
  ro.densify_spacing_m = 200;
  const RefinedPath a = refinePath(map, res.positions, ro), b = refinePath(map, res.positions, ro);
  ASSERT_TRUE(bool(a)) << a.message;
  ASSERT_EQ(a.positions.size(), b.positions.size());
  for (std::size_t n = 0; n < a.positions.size(); ++n) EXPECT_EQ(a.positions[n], b.positions[n]);
  EXPECT_EQ(a.length_m, b.length_m);
  // The taut path wraps the wall, so its arcs needed corners pushed outwards: still valid.
  expectValid(map, res.positions, a, ro, "around the wall with 100 m turns");
}

TEST(Refine, PitchLimitDerivesTheWindowAndExplainsImpossiblePairs) {
  const BathymetryMap map(readEsriAscii(kGrids[1]));
  const LatticeGeometry geo = map.defaultGeometry(11);  // dx = 1000 m, dz = 121.5 m
  const Index3 s(0, 10, 2), g(4, 10, 6);
  // tan(30°)·1000 / 121.5 = 4.75 levels per plane.
  EXPECT_EQ(windowVerticalForPitch(geo, s, g, 30), 4);
  EXPECT_EQ(windowVerticalForPitch(geo, s, g, 5), 0);
  EXPECT_EQ(windowVerticalForPitch(geo, s, g, 89), kMaxWindow);  // capped at the maximum window
  // Four planes cannot climb four levels with window 0; they can with window 1.
  const std::string why = pitchConflict(geo, s, g, 0, 5);
  EXPECT_NE(why.find("max_pitch_deg = 5"), std::string::npos) << why;
  EXPECT_NE(why.find("above"), std::string::npos) << why;
  EXPECT_TRUE(pitchConflict(geo, s, g, 1, 10).empty());
  EXPECT_THROW(windowVerticalForPitch(geo, s, g, 0), InvalidInput);
  // And the graph agrees: with the derived window the goal is out of reach.
  const Lattice lattice = Lattice::fromMap(map, geo);
  ASSERT_TRUE(lattice.feasible(s) && lattice.feasible(g));
  SearchOptions so;
  so.window_vertical = 0;
  EXPECT_FALSE(SearchGraph(lattice, map, s, g, so).reachable());
}

TEST(Refine, InvalidInputPathsAreAStatusNotAPath) {
  const BathymetryMap map(readEsriAscii(kGrids[0]));
  const Lattice lattice = Lattice::fromMap(map, map.defaultGeometry(11));
  const Vec3 s = lattice.position(Index3(0, 10, 4)), g = lattice.position(Index3(20, 2, 4));
  ASSERT_FALSE(map.isSegmentFree(s, g));  // the seabed ridge blocks it
  const RefinedPath r = refinePath(map, std::vector<Vec3>{s, g});
  EXPECT_FALSE(bool(r));
  EXPECT_EQ(r.status, Status::kNoPath);
  EXPECT_TRUE(r.positions.empty());
  EXPECT_NE(r.message.find("not free"), std::string::npos) << r.message;
  // Steeper than the pitch limit.
  const Vec3 a = lattice.position(Index3(0, 10, 4)), b = lattice.position(Index3(1, 10, 6));
  ASSERT_TRUE(map.isSegmentFree(a, b));
  RefineOptions ro;
  ro.max_pitch_deg = 0.5;
  const RefinedPath p = refinePath(map, std::vector<Vec3>{a, b}, ro);
  EXPECT_EQ(p.status, Status::kNoPath);
  EXPECT_NE(p.message.find("max_pitch_deg"), std::string::npos) << p.message;
  // A turning radius that no corner of a path around a wall can fit: min_depth 480 m makes the
  // shelf edge of grid B a wall that the path has to bend around.
  const BathymetryMap walled(readEsriAscii(kGrids[1]), {0, 480});
  const Lattice wl = Lattice::fromMap(walled, walled.defaultGeometry(11));
  const PlanResult around = plan(wl, walled, Index3(18, 0, 6), Index3(18, 20, 6), PlannerOptions{});
  ASSERT_TRUE(bool(around));
  RefineOptions huge;
  huge.min_turn_radius_m = 1e6;
  const RefinedPath t = refinePath(walled, around.positions, huge);
  EXPECT_FALSE(bool(t));
  EXPECT_TRUE(t.positions.empty());
  EXPECT_NE(t.message.find("min_turn_radius_m = 1000000 m"), std::string::npos) << t.message;
  const PlanResult res = plan(lattice, map, Index3(0, 10, 4), Index3(20, 2, 4), PlannerOptions{});
  ASSERT_TRUE(bool(res));
  // Bad options and degenerate paths are exceptions that name the value.
  RefineOptions bad;
  bad.max_pitch_deg = 120;
  try {
    refinePath(map, res.positions, bad);
    ADD_FAILURE() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("refine.max_pitch_deg = 120"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(refinePath(map, std::vector<Vec3>{s}), InvalidInput);
}

TEST(Refine, DensifyKeepsTheGeometry) {
  const BathymetryMap map(readEsriAscii(kGrids[0]));
  const Lattice lattice = Lattice::fromMap(map, map.defaultGeometry(11));
  const PlanResult res = plan(lattice, map, Index3(0, 10, 4), Index3(20, 2, 4), PlannerOptions{});
  ASSERT_TRUE(bool(res));
  RefineOptions coarse, dense;
  dense.densify_spacing_m = 100;
  const RefinedPath a = refinePath(map, res.positions, coarse);
  const RefinedPath b = refinePath(map, res.positions, dense);
  ASSERT_TRUE(a && b);
  EXPECT_NEAR(a.length_m, b.length_m, 1e-6 * a.length_m);
  EXPECT_GE(b.positions.size(), std::size_t(a.length_m / 100));
  expectValid(map, res.positions, b, dense, "densified");
}

// --- the CLI: refined_path / refined_length_m in the JSON, the limit flags ---------------------

struct CliRun {
  int code = -1;
  std::string out;
};
CliRun cli(const test::TempDir& dir, const std::string& args) {
  const std::string out = dir.path("stdout.txt");
  const std::string cmd =
      "'" + std::string(IACO3D_PLAN_EXE) + "' " + args + " > '" + out + "' 2>&1";
  const int status = std::system(cmd.c_str());
  std::ifstream in(out);
  std::stringstream ss;
  ss << in.rdbuf();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, ss.str()};
}

TEST(RefineCli, JsonCarriesTheRefinedPathBesideTheLatticePath) {
  const test::TempDir dir("refine_cli");
  const std::string json = dir.path("out.json");
  const CliRun r = cli(dir, std::string("--map '") + kGrids[1] +
                                "' --min-depth 480 --start-index 18,0,6 --goal-index 18,20,6 "
                                "--runs 2 --iterations 20 --min-turn-radius-m 100 "
                                "--densify-spacing-m 300 --json '" +
                                json + "'");
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream in(json);
  const nlohmann::json doc = nlohmann::json::parse(in);
  ASSERT_EQ(doc["runs"].size(), 2u);
  EXPECT_EQ(doc["options"]["min_turn_radius_m"], 100.0);
  const BathymetryMap map(readEsriAscii(kGrids[1]), {0, 480});
  for (const auto& run : doc["runs"]) {
    ASSERT_TRUE(run["refined_length_m"].is_number()) << run.dump();
    const double lattice = run["length_m"], refined = run["refined_length_m"];
    EXPECT_LE(refined, lattice);
    const auto& path = run["path"];
    const auto& rp = run["refined_path"];
    ASSERT_GE(rp.size(), 2u);
    EXPECT_EQ(rp.front()["position"], path.front()["position"]);
    EXPECT_EQ(rp.back()["position"], path.back()["position"]);
    EXPECT_FALSE(rp.front().contains("index"));  // refined points are off the lattice
    std::vector<Vec3> pts;
    for (const auto& p : rp) pts.emplace_back(p["position"][0], p["position"][1], p["position"][2]);
    EXPECT_NEAR(polylineLength(pts), refined, 1e-6 * refined);
    for (std::size_t n = 0; n + 1 < pts.size(); ++n) {
      EXPECT_TRUE(map.isSegmentFree(pts[n], pts[n + 1])) << "segment " << n;
      EXPECT_LE((pts[n + 1] - pts[n]).norm(), 300 * (1 + 1e-9)) << "segment " << n;
    }
  }
  EXPECT_TRUE(doc["summary"]["mean_refined_length_m"].is_number());
}

TEST(RefineCli, APitchLimitThatRulesThePairOutIsReported) {
  const test::TempDir dir("refine_cli_pitch");
  // Grid B, 486 m up over 4 km (6.9 deg) with a 5 deg limit: window_vertical 0, no path.
  const CliRun r = cli(dir, std::string("--map '") + kGrids[1] +
                                "' --start-index 0,10,2 --goal-index 4,10,6 --max-pitch-deg 5");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("pitch limit rules it out"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("max_pitch_deg = 5"), std::string::npos) << r.out;
  // With 10 deg the window is 1 level per plane: the climb is possible and the path within it.
  const std::string json = dir.path("ok.json");
  const CliRun ok = cli(dir, std::string("--map '") + kGrids[1] +
                                 "' --start-index 0,10,2 --goal-index 4,10,6 --max-pitch-deg 10 "
                                 "--algorithm optimal --json '" +
                                 json + "'");
  ASSERT_EQ(ok.code, 0) << ok.out;
  std::ifstream in(json);
  const nlohmann::json doc = nlohmann::json::parse(in);
  EXPECT_EQ(doc["options"]["window_vertical"], 1);
  const auto& rp = doc["runs"][0]["refined_path"];
  for (std::size_t n = 0; n + 1 < rp.size(); ++n) {
    const Vec3 a(rp[n]["position"][0], rp[n]["position"][1], rp[n]["position"][2]);
    const Vec3 b(rp[n + 1]["position"][0], rp[n + 1]["position"][1], rp[n + 1]["position"][2]);
    EXPECT_LE(std::abs(pitchDeg(a, b)), 10 + 1e-7);
  }
  // An impossible turning radius: a lattice path exists, but none meets the limits.
  const CliRun turn = cli(dir, std::string("--map '") + kGrids[1] +
                                   "' --min-depth 480 --start-index 18,0,6 --goal-index 18,20,6 "
                                   "--algorithm optimal --min-turn-radius-m 1e6");
  EXPECT_EQ(turn.code, 3) << turn.out;
  EXPECT_NE(turn.out.find("no path meets the vehicle limits"), std::string::npos) << turn.out;
}

}  // namespace
}  // namespace iaco3d
