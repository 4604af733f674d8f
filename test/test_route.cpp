// Planning in any topology (issue 9): the global A* route, the leg lattices in their own frames,
// planAlongRoute on every topology fixture and on the real coast, and the diagnostics when no
// path exists.
#include <gtest/gtest.h>

#include <atomic>

#include <sys/wait.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "fixtures.hpp"
#include "iaco3d/iaco3d.hpp"
#include "iaco3d/planners/route_planner.hpp"
#include "route_fixtures.hpp"

namespace iaco3d {
namespace {

namespace rf = route_fixtures;

/// The raw chained path of IACO (library defaults) against the A* route optimum: measured at
/// most 1.085 × over seeds 1..10 on every fixture and the coast (bench/peers_topology.cpp); the
/// exact optimum over the chained legs stays within 1.02 × (any-angle legs cut the corners of
/// the 26-connected route, the plane spacing adds a little). The delivered (refined) path must
/// be within 1.02 × A* (issue 9); measured at most 0.95 ×.
constexpr double kRawFactor = 1.10;
constexpr double kChainedOptimumFactor = 1.02;
constexpr double kDeliveredFactor = 1.02;

/// Checks a route result: exact ends, every point free, every segment free under the map's own
/// check and under dense sampling (every 1/20 of the smallest spacing), legs joined end to end,
/// the length that of the points.
template <class Map>
void expectValidPath(const Map& map, const Lattice& l, const RouteResult& r, const Index3& s,
                     const Index3& g) {
  ASSERT_TRUE(r) << r.message;
  ASSERT_GE(r.positions.size(), 2u);
  EXPECT_EQ(r.positions.front(), l.position(s));
  EXPECT_EQ(r.positions.back(), l.position(g));
  EXPECT_TRUE(test::validDelivered(map, r.positions));  // the library's one path validator
  const double step = l.geometry().spacing.minCoeff() / 20;
  for (std::size_t n = 1; n < r.positions.size(); ++n) {  // and dense sampling
    const Vec3 a = r.positions[n - 1], b = r.positions[n];
    const int samples = int(std::ceil((b - a).norm() / step));
    for (int t = 1; t < samples; ++t)
      ASSERT_TRUE(map.isFree(a + (b - a) * (double(t) / samples)))
          << "segment " << n << " sample " << t;
  }
  EXPECT_NEAR(r.length_m, polylineLength(r.positions), 1e-9 * r.length_m);
  ASSERT_FALSE(r.legs.empty());
  EXPECT_EQ(r.legs.front().from, r.positions.front());
  EXPECT_EQ(r.legs.back().to, r.positions.back());
  double sum = 0;
  for (std::size_t i = 0; i < r.legs.size(); ++i) {
    const RouteLeg& leg = r.legs[i];
    EXPECT_EQ(r.positions[leg.first], leg.from);
    EXPECT_EQ(r.positions[leg.last], leg.to);
    if (i > 0) {
      EXPECT_EQ(r.legs[i - 1].to, leg.from);
      EXPECT_EQ(r.legs[i - 1].last, leg.first);
    }
    EXPECT_GE(leg.length_m, leg.optimum_m - 1e-9) << "leg " << i << " beats its exact optimum";
    sum += leg.optimum_m;
  }
  EXPECT_NEAR(sum, r.optimum_length_m, 1e-9 * sum);
}

/// The plane lattice of today cannot join the endpoints (what makes the fixture a topology case).
template <class Map>
bool planeLatticeJoins(const Lattice& l, const Map& map, const Index3& s, const Index3& g) {
  return SearchGraph(l, map, s, g, SearchOptions{}).reachable();
}

/// Plans a topology case with seeds 1..3 and checks everything a delivered path must satisfy.
template <class Map>
RouteResult expectRoutedWithin(const Map& map, const Lattice& l, const Index3& s, const Index3& g,
                               double lowerBound, double bruteForce) {
  EXPECT_FALSE(planeLatticeJoins(l, map, s, g));
  RouteResult r;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    PlannerOptions o;
    o.colony.seed = seed;
    r = planAlongRoute(map, l, s, g, o);
    EXPECT_EQ(r.status, Status::kSuccess) << r.message;
    expectValidPath(map, l, r, s, g);
    EXPECT_NEAR(r.route.length_m, bruteForce, 1e-9 * bruteForce) << "A* is not the exact optimum";
    EXPECT_GE(r.route.length_m, lowerBound);
    EXPECT_GE(r.length_m, lowerBound);
    EXPECT_GE(r.optimum_length_m, lowerBound);
    EXPECT_LE(r.length_m, kRawFactor * r.route.length_m);
    EXPECT_LE(r.optimum_length_m, kChainedOptimumFactor * r.route.length_m);
    // The refinement over the whole route stays valid and never gets longer (issue 9, item 5).
    const RefinedPath ref = refinePath(map, r.positions, RefineOptions{});
    EXPECT_TRUE(ref) << ref.message;
    EXPECT_LE(ref.length_m, r.length_m + 1e-9);
    EXPECT_GE(ref.length_m, lowerBound) << "the refined path cuts through an obstacle";
    EXPECT_LE(ref.length_m, kDeliveredFactor * r.route.length_m);
  }
  return r;
}

// --- bathymetry ----------------------------------------------------------------------------------

struct GridProblem {
  BathymetryMap map;
  Lattice lattice;
  explicit GridProblem(const rf::GridCase& c)
      : map(c.grid, c.options), lattice(Lattice::fromMap(map, map.defaultGeometry(c.levels))) {}
};

TEST(Route, FjordArmToArmRoundTheMouth) {
  const rf::GridCase c = rf::fjord();
  const GridProblem p(c);
  const double brute = rf::bruteForceShortest(p.lattice, p.map, c.start, c.goal);
  const RouteResult r =
      expectRoutedWithin(p.map, p.lattice, c.start, c.goal, c.lower_bound_m, brute);
  EXPECT_GE(r.legs.size(), 2u);  // down one arm, up the other
}

TEST(Route, EnclosedLakeHasNoPathAndSaysWhy) {
  const rf::GridCase c = rf::enclosedLake();
  const GridProblem p(c);
  EXPECT_EQ(rf::bruteForceShortest(p.lattice, p.map, c.start, c.goal),
            std::numeric_limits<double>::infinity());
  const RouteResult r = planAlongRoute(p.map, p.lattice, c.start, c.goal, PlannerOptions{});
  EXPECT_EQ(r.status, Status::kNoPath);
  EXPECT_FALSE(r);
  EXPECT_NE(r.message.find("different free components"), std::string::npos) << r.message;
  EXPECT_NE(r.route.blocked_by.find("seabed"), std::string::npos) << r.route.blocked_by;
  // The nearest reachable node lies on the sea side of the land bar, next to it.
  EXPECT_EQ(r.route.nearest[0], 9) << detail::str(r.route.nearest);
  EXPECT_GT(r.route.component, 0);
}

TEST(Route, AnyDirectionLegIsOneRotatedPlaneLattice) {
  // Open water, a goal at 37° from the start: one leg whose planes are perpendicular to it, whose
  // exact DP runs straight along the chord.
  const BathymetryMap map(rf::flatGrid(30, 30, 100, -60.0), {5, 0});
  const Lattice l = Lattice::fromMap(map, map.defaultGeometry(7));
  const Index3 s(2, 3, 3), g(26, 21, 3);
  PlannerOptions o;
  o.algorithm = Algorithm::kOptimal;
  const RouteResult r = planAlongRoute(map, l, s, g, o);
  expectValidPath(map, l, r, s, g);
  ASSERT_EQ(r.legs.size(), 1u);
  EXPECT_TRUE(r.legs[0].plane_lattice);
  const Vec3 d = l.position(g) - l.position(s);
  EXPECT_NEAR(r.legs[0].direction.x(), 0.8, 1e-12);  // (24, 18) / 30
  EXPECT_NEAR(r.legs[0].direction.y(), 0.6, 1e-12);
  EXPECT_NEAR(r.optimum_length_m, d.norm(), 1e-6);
  EXPECT_NEAR(r.length_m, d.norm(), 1e-6);
  EXPECT_LT(r.length_m, r.route.length_m);  // any angle beats the 26-connected route
}

TEST(Route, SameSeedSamePathBitForBit) {
  const rf::GridCase c = rf::fjord();
  const GridProblem p(c);
  const RouteResult a = planAlongRoute(p.map, p.lattice, c.start, c.goal, PlannerOptions{});
  const RouteResult b = planAlongRoute(p.map, p.lattice, c.start, c.goal, PlannerOptions{});
  ASSERT_TRUE(a);
  EXPECT_EQ(a.positions, b.positions);
  PlannerOptions other;
  other.colony.seed = 99;
  const RouteResult d = planAlongRoute(p.map, p.lattice, c.start, c.goal, other);
  expectValidPath(p.map, p.lattice, d, c.start, c.goal);
  // One prepared route serves every run (the CLI's --runs): the same paths as fresh calls.
  const RoutePlan<BathymetryMap> plan(p.map, p.lattice, c.start, c.goal, PlannerOptions{});
  EXPECT_EQ(plan.run(PlannerOptions{}).positions, a.positions);
  EXPECT_EQ(plan.run(other).positions, d.positions);
  EXPECT_EQ(plan.optimumLength(), a.optimum_length_m);
}

TEST(Route, EveryAlgorithmFindsTheFjordRoute) {
  const rf::GridCase c = rf::fjord();
  const GridProblem p(c);
  for (Algorithm alg : {Algorithm::kIaco, Algorithm::kAco, Algorithm::kOptimal}) {
    PlannerOptions o;
    o.algorithm = alg;
    const RouteResult r = planAlongRoute(p.map, p.lattice, c.start, c.goal, o);
    expectValidPath(p.map, p.lattice, r, c.start, c.goal);
    if (alg == Algorithm::kOptimal) {
      EXPECT_NEAR(r.length_m, r.optimum_length_m, 1e-9 * r.length_m);
    }
  }
}

TEST(Route, InfeasibleEndpointIsBadInputNamingWhy) {
  const rf::GridCase c = rf::fjord();
  const GridProblem p(c);
  try {
    findRoute(p.lattice, p.map, c.start, Index3(20, 20, 3));  // on land
    FAIL() << "no exception";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("goal index (20, 20, 3)"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("seabed"), std::string::npos) << e.what();
  }
  EXPECT_THROW(findRoute(p.lattice, p.map, Index3(-1, 0, 0), c.goal), InvalidInput);
  EXPECT_THROW(planAlongRoute(p.map, p.lattice, c.start, c.start, PlannerOptions{}), InvalidInput);
}

TEST(Route, VerticalRouteIsOneStraightLeg) {
  // Start and goal in one column: no plane lattice has planes to advance through, the route
  // still joins them.
  const BathymetryMap map(rf::flatGrid(10, 10, 100, -60.0), {5, 0});
  const Lattice l = Lattice::fromMap(map, map.defaultGeometry(7));
  const Index3 s(4, 4, 1), g(4, 4, 5);
  const RouteResult r = planAlongRoute(map, l, s, g, PlannerOptions{});
  expectValidPath(map, l, r, s, g);
  ASSERT_EQ(r.legs.size(), 1u);
  EXPECT_FALSE(r.legs[0].plane_lattice);
  EXPECT_NEAR(r.length_m, 40.0, 1e-9);
}

// --- the request pipeline (planRequest) and the CLI ---------------------------------------------

RequestOptions defaultRequest() { return RequestOptions{}; }

TEST(RouteRequest, PlaneLatticeCasesAreUnchanged) {
  // Where the single axis-aligned plane lattice joins the ends, the request never routes and its
  // paths are those of the plane lattice, bit for bit (the paper preset's numbers stay).
  const BathymetryMap map(readEsriAscii(test::sourcePath("data/b_steep_slope_21x21.asc")));
  const Lattice l = Lattice::fromMap(map, map.defaultGeometry(11));
  const Index3 s(0, 17, 4), g(20, 4, 8);
  RequestOptions o;
  o.planner = paperPreset();
  PlanRequest req;
  req.start = Endpoint::node(s);
  req.goal = Endpoint::node(g);
  const PlanOutcome out = planRequest(map, l, req, o);
  ASSERT_EQ(out.status, RequestStatus::kSuccess) << out.message;
  EXPECT_FALSE(out.route);
  const SearchGraph graph(l, map, s, g, o.planner.search);
  const PlanResult direct = plan(graph, o.planner);
  EXPECT_EQ(out.runs[0].raw.positions, direct.positions);
  EXPECT_EQ(out.optimum.length_m, planOptimal(graph).length_m);
}

TEST(RouteRequest, FjordIsPlannedAlongTheRoute) {
  const rf::GridCase c = rf::fjord();
  const GridProblem p(c);
  PlanRequest req;
  req.start = Endpoint::node(c.start);
  req.goal = Endpoint::node(c.goal);
  req.runs = 2;
  const PlanOutcome out = planRequest(p.map, p.lattice, req, defaultRequest());
  ASSERT_EQ(out.status, RequestStatus::kSuccess) << out.message;
  ASSERT_TRUE(out.route);
  EXPECT_GE(out.route->legs.size(), 2u);
  EXPECT_NEAR(out.optimum.length_m, out.route->optimum_length_m, 1e-9 * out.optimum.length_m);
  ASSERT_EQ(out.runs.size(), 2u);
  for (const RunOutcome& run : out.runs) {
    ASSERT_TRUE(run.raw);
    EXPECT_EQ(run.raw.positions.front(), p.lattice.position(c.start));
    EXPECT_EQ(run.raw.positions.back(), p.lattice.position(c.goal));
    EXPECT_TRUE(test::validDelivered(p.map, run.raw.positions));
    ASSERT_TRUE(run.refined) << run.refined.message;
    EXPECT_LE(run.refined.length_m, kDeliveredFactor * out.route->route.length_m);
  }
  EXPECT_EQ(out.runs[0].raw.seed + 1, out.runs[1].raw.seed);
  EXPECT_TRUE(out.best());
}

TEST(RouteRequest, ARouteRequestIsStoppedInItsRefinement) {
  // The stop predicate fires once the refinement stage begins: the route's refinement polls the
  // request's one Termination (it used to be handed none, and ran to its end).
  const rf::GridCase c = rf::fjord();
  const GridProblem p(c);
  PlanRequest req{Endpoint::node(c.start), Endpoint::node(c.goal), 1};
  std::atomic<bool> refining{false};
  const Termination stop([&refining] { return refining.load(); }, kInf);
  const PlanOutcome out =
      planRequest(p.map, p.lattice, req, defaultRequest(), stop, [&refining](const Progress& pr) {
        if (pr.stage == Stage::kRefine) refining = true;
      });
  ASSERT_TRUE(out.route);
  ASSERT_EQ(out.runs.size(), 1u);
  EXPECT_EQ(out.runs[0].raw.status, Status::kSuccess) << "stopped after the legs were planned";
  EXPECT_EQ(out.runs[0].refined.status, Status::kCancelled) << out.runs[0].refined.message;
  EXPECT_EQ(out.status, RequestStatus::kCancelled) << out.message;
  ASSERT_TRUE(out) << "a stopped refinement keeps the best valid path so far";
  EXPECT_TRUE(test::validDelivered(p.map, *out.deliveredPath(*out.best())));
}

TEST(Route, TheRouteSearchHasAWorkBound) {
  // Issue 10 item 5: search.max_edge_checks bounds the route's A* too (RoutePlan passes it; the
  // checks are counted as the search runs): beyond it, bad input naming the bound, not minutes of
  // work. planRequest turns it into invalid_request.
  const rf::GridCase c = rf::fjord();
  const GridProblem p(c);
  const GlobalRoute full = findRoute(p.lattice, p.map, c.start, c.goal);
  ASSERT_TRUE(full);
  std::string m;
  try {
    findRoute(p.lattice, p.map, c.start, c.goal, true, Termination(), 100.0);
  } catch (const InvalidInput& e) {
    m = e.what();
  }
  EXPECT_NE(m.find("search.max_edge_checks = 100 segment checks"), std::string::npos) << m;
  PlannerOptions o;
  o.search.max_edge_checks = 1e3;
  EXPECT_THROW(RoutePlan<BathymetryMap>(p.map, p.lattice, c.start, c.goal, o), InvalidInput);
}

TEST(RouteRequest, EnclosedLakeIsNoPathWithTheDiagnostic) {
  const rf::GridCase c = rf::enclosedLake();
  const GridProblem p(c);
  PlanRequest req;
  req.start = Endpoint::node(c.start);
  req.goal = Endpoint::node(c.goal);
  const PlanOutcome out = planRequest(p.map, p.lattice, req, defaultRequest());
  EXPECT_EQ(out.status, RequestStatus::kNoPath);
  EXPECT_FALSE(out);
  EXPECT_NE(out.message.find("different free components"), std::string::npos) << out.message;
}

/// Runs iaco3d_plan; returns its exit code and fills `out` with stdout.
int runCli(const test::TempDir& dir, const std::string& args, std::string& out) {
  const std::string file = dir.path("stdout.txt");
  const int status =
      std::system(("'" + std::string(IACO3D_PLAN_EXE) + "' " + args + " > '" + file + "'").c_str());
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  out = ss.str();
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(RouteCli, JsonHasTheRouteLegsAndOptima) {
  const test::TempDir dir("route");
  const std::string asc = dir.path("fjord.asc"), json = dir.path("fjord.json");
  rf::writeEsriAscii(rf::fjord().grid, asc);
  std::string out;
  const int code = runCli(dir,
                          "--map '" + asc +
                              "' --clearance 5 --levels 7 --start-index 12,33,3 "
                              "--goal-index 28,33,3 --runs 2 --json '" +
                              json + "'",
                          out);
  ASSERT_EQ(code, 0) << out;
  EXPECT_NE(out.find("the plane lattice cannot join them"), std::string::npos) << out;
  const nlohmann::json doc = nlohmann::json::parse(std::ifstream(json));
  ASSERT_TRUE(doc.contains("route")) << doc.dump(1);
  const auto& route = doc["route"];
  EXPECT_EQ(route["status"], "success");
  EXPECT_GE(route["legs"].size(), 2u);
  EXPECT_EQ(route["legs"][0]["kind"], "plane_lattice");
  EXPECT_NEAR(doc["optimum_length_m"].get<double>(),
              route["chained_optimum_length_m"].get<double>(), 1e-6);
  const double astar = route["length_m"];
  for (const auto& run : doc["runs"]) {
    EXPECT_FALSE(run["path"].empty());
    EXPECT_FALSE(run["path"][0].contains("index"));  // off the map's lattice
    EXPECT_LE(run["refined_length_m"].get<double>(), kDeliveredFactor * astar);
    EXPECT_GE(run["length_m"].get<double>(), doc["optimum_length_m"].get<double>() - 1e-9);
  }
}

TEST(RouteCli, NoPathExitsThreeAndSaysWhy) {
  const test::TempDir dir("route");
  const std::string asc = dir.path("lake.asc"), json = dir.path("lake.json");
  rf::writeEsriAscii(rf::enclosedLake().grid, asc);
  std::string out;
  const int code = runCli(dir,
                          "--map '" + asc +
                              "' --clearance 5 --levels 7 --start-index 3,10,3 "
                              "--goal-index 22,10,3 --json '" +
                              json + "'",
                          out);
  EXPECT_EQ(code, 3) << out;
  EXPECT_NE(out.find("different free components"), std::string::npos) << out;
  const nlohmann::json doc = nlohmann::json::parse(std::ifstream(json));
  EXPECT_EQ(doc["status"], "no_path");
  EXPECT_EQ(doc["route"]["status"], "no_path");
  EXPECT_NE(doc["route"]["blocked_by"].get<std::string>().find("seabed"), std::string::npos);
  EXPECT_GT(doc["route"]["component_nodes"].get<long long>(), 0);
}

// --- the real coast: Strait of Juan de Fuca to the open Pacific off Barkley Sound ----------------

struct Coast {
  BathymetryMap map{readEsriAscii(test::sourcePath("data/e_juan_de_fuca_coast_179x106.asc")),
                    {20.0, 0.0}};
  Lattice lattice = Lattice::fromMap(map, map.defaultGeometry(31));
  Index3 start = snapToLattice(lattice, map, Vec3(427200, 5347300, -120), "start");
  Index3 goal = snapToLattice(lattice, map, Vec3(297200, 5417300, -40), "goal");
};

TEST(Route, RoundsVancouverIslandOnTheRealCoast) {
  const Coast c;
  // The straight line crosses the island.
  EXPECT_FALSE(c.map.isSegmentFree(c.lattice.position(c.start), c.lattice.position(c.goal)));
  const RouteResult r = planAlongRoute(c.map, c.lattice, c.start, c.goal, PlannerOptions{});
  EXPECT_EQ(r.status, Status::kSuccess) << r.message;
  expectValidPath(c.map, c.lattice, r, c.start, c.goal);
  const double straight = (c.lattice.position(c.goal) - c.lattice.position(c.start)).norm();
  EXPECT_GT(r.length_m, straight);
  EXPECT_LE(r.length_m, kRawFactor * r.route.length_m);
  const RefinedPath ref = refinePath(c.map, r.positions, RefineOptions{});
  EXPECT_TRUE(ref) << ref.message;
  EXPECT_LE(ref.length_m, kDeliveredFactor * r.route.length_m);
}

// From inside the strait round Cape Flattery to the Pacific off the Olympic coast, south of the
// strait's mouth: the route turns back east, which no plane lattice along x or y holds.
TEST(Route, StraitRoundCapeFlatteryNeedsTheRoute) {
  const Coast c;
  const Index3 s = snapToLattice(c.lattice, c.map, Vec3(424200, 5346300, -100), "start");
  const Index3 g = snapToLattice(c.lattice, c.map, Vec3(363200, 5333300, -50), "goal");
  EXPECT_FALSE(planeLatticeJoins(c.lattice, c.map, s, g));
  const RouteResult r = planAlongRoute(c.map, c.lattice, s, g, PlannerOptions{});
  EXPECT_EQ(r.status, Status::kSuccess) << r.message;
  expectValidPath(c.map, c.lattice, r, s, g);
  EXPECT_GE(r.legs.size(), 2u);
  EXPECT_LE(r.length_m, kRawFactor * r.route.length_m);
  EXPECT_LE(r.optimum_length_m, kChainedOptimumFactor * r.route.length_m);
  const RefinedPath ref = refinePath(c.map, r.positions, RefineOptions{});
  EXPECT_TRUE(ref) << ref.message;
  EXPECT_LE(ref.length_m, kDeliveredFactor * r.route.length_m);
  EXPECT_GT(ref.length_m, (c.lattice.position(g) - c.lattice.position(s)).norm());
}

TEST(Route, DeadlineStopsTheRouteSearch) {
  const Coast c;
  const RouteResult r =
      planAlongRoute(c.map, c.lattice, c.start, c.goal, PlannerOptions{}, Termination(0.0));
  EXPECT_EQ(r.status, Status::kTimedOut);
  EXPECT_FALSE(r);
}

// --- OctoMap scenes
// --------------------------------------------------------------------------------
#ifdef IACO3D_HAVE_OCTOMAP
struct TreeProblem {
  OctomapMap map;
  Lattice lattice;
  explicit TreeProblem(const fixtures::Scene& s)
      : map(fixtures::buildTree(s), {}, s.bounds()), lattice(map.lattice(s.geometry())) {}
};

void expectTreeCaseRouted(const rf::OctoCase& c) {
  SCOPED_TRACE(c.scene.name);
  const TreeProblem p(c.scene);
  const double brute = rf::bruteForceShortest(p.lattice, p.map, c.scene.start, c.scene.goal);
  expectRoutedWithin(p.map, p.lattice, c.scene.start, c.scene.goal, c.lower_bound_m, brute);
}

TEST(Route, HarbourBasinOutThroughTheMouth) { expectTreeCaseRouted(rf::harbourBasin()); }
TEST(Route, BreakwaterFarGap) { expectTreeCaseRouted(rf::breakwater()); }
TEST(Route, GoalBehindABlock) { expectTreeCaseRouted(rf::behindBlock()); }

// A segment that crosses the breakwater's wall, found by refinePath on the route's path: the
// exact segment-box distance of an ancestor cell [20, 24] x [8, 12] x [0, 4] came out 1.3e-29
// instead of 0 (the piece's end evaluated just outside the face it crosses), so the descent
// skipped the cell and the segment passed as free through the wall.
TEST(Route, SegmentThroughTheBreakwaterIsBlocked) {
  const rf::OctoCase c = rf::breakwater();
  const TreeProblem p(c.scene);
  const Vec3 a(4.1888888888888891, 10.501055130404549, 0.5);
  const Vec3 b(30.139463718335197, 10.500541518139725, 0.5);
  EXPECT_EQ(detail::segmentBoxDist2(a, b, Box3{Vec3(20, 8, 0), Vec3(24, 12, 4)}), 0.0);
  EXPECT_FALSE(p.map.isSegmentFree(a, b));
}

TEST(Route, SealedWallHasNoPathAndNamesTheOccupiedVoxel) {
  const fixtures::Scene s = fixtures::sealedWall();
  const TreeProblem p(s);
  EXPECT_EQ(rf::bruteForceShortest(p.lattice, p.map, s.start, s.goal),
            std::numeric_limits<double>::infinity());
  const RouteResult r = planAlongRoute(p.map, p.lattice, s.start, s.goal, PlannerOptions{});
  EXPECT_EQ(r.status, Status::kNoPath);
  EXPECT_NE(r.message.find("different free components"), std::string::npos) << r.message;
  EXPECT_NE(r.route.blocked_by.find("occupied voxel"), std::string::npos) << r.route.blocked_by;
  EXPECT_EQ(r.route.nearest[0], 9);
  EXPECT_EQ(r.route.component, 10 * 9 * 7);  // every node of the start's side
}
#endif

}  // namespace
}  // namespace iaco3d
