// The exact ends of a request (issue 23, refine/ends.hpp): the delivered path begins at the
// requested start and ends at the requested goal; an end in open water whose nearest node is in
// the seabed joins the nearest node a free segment within the pitch limit reaches; where none can
// be joined within the limits the outcome says how far the path ends from it.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <tuple>

#include "fixtures.hpp"
#include "iaco3d/iaco3d.hpp"

namespace iaco3d {
namespace {

/// A flat seabed at −100 m on 21 × 21 cells of 100 m with a clearance of 3 m, on the CLI's
/// default lattice: node (i, j, k) at (50 + 100 i, 50 + 100 j, −100 + 10 k); level 0 lies on
/// the seabed (inside the clearance: infeasible), so a point 4 m above the seabed is in open
/// water while its nearest node is not.
struct FlatSeabed {
  BathymetryMap map;
  Lattice lattice;
  FlatSeabed()
      : map(test::flatGrid(21, 21, -100, 100), options()),
        lattice(Lattice::fromMap(map, map.defaultGeometry(11))) {}
  static BathymetryOptions options() {
    BathymetryOptions o;
    o.clearance = 3;
    return o;
  }
  Vec3 node(int i, int j, int k) const { return lattice.position(Index3(i, j, k)); }
};

const FlatSeabed& flat() {
  static const FlatSeabed f;
  return f;
}

/// Every segment within the pitch limit [deg].
::testing::AssertionResult withinPitch(const std::vector<Vec3>& p, double maxPitchDeg) {
  for (std::size_t n = 0; n + 1 < p.size(); ++n)
    if (std::abs(pitchDeg(p[n], p[n + 1])) > maxPitchDeg + 1e-6)
      return ::testing::AssertionFailure()
             << "segment " << n << " " << detail::str(p[n]) << " -> " << detail::str(p[n + 1])
             << " has a pitch of " << pitchDeg(p[n], p[n + 1]) << " deg";
  return ::testing::AssertionSuccess();
}

/// The delivered path of the best run (empty when none).
std::vector<Vec3> delivered(const PlanOutcome& o) {
  const RunOutcome* r = o.best();
  return r ? *o.deliveredPath(*r) : std::vector<Vec3>{};
}

TEST(Ends, AnOpenWaterStartWhoseNearestNodeIsInTheSeabedIsThePathsFirstPoint) {
  const FlatSeabed& f = flat();
  const Vec3 start = f.node(2, 10, 0) + Vec3(30, 20, 4);  // 4 m above the seabed
  const Vec3 goal = f.node(18, 8, 4) + Vec3(-40, 10, 5);
  ASSERT_TRUE(f.map.isFree(start));
  ASSERT_FALSE(f.lattice.feasible(Index3(2, 10, 0))) << "the fixture's nearest node is infeasible";
  for (const double pitch : {90.0, 20.0}) {
    RequestOptions o;
    o.refine.max_pitch_deg = pitch;
    o.refine.min_turn_radius_m = pitch < 90 ? 50 : 0;
    const PlanOutcome out =
        planRequest(f.map, f.lattice, PlanRequest{Endpoint::at(start), Endpoint::at(goal)}, o);
    ASSERT_EQ(out.status, RequestStatus::kSuccess) << out.message;
    EXPECT_TRUE(out.start_join.joined && out.goal_join.joined) << out.message;
    EXPECT_EQ(out.message, "");
    EXPECT_TRUE(f.lattice.feasible(out.start));
    const std::vector<Vec3> p = delivered(out);
    ASSERT_GE(p.size(), 2u);
    EXPECT_EQ(p.front(), start);
    EXPECT_EQ(p.back(), goal);
    EXPECT_TRUE(withinPitch(p, pitch));
    for (std::size_t n = 0; n + 1 < p.size(); ++n)
      EXPECT_TRUE(f.map.isSegmentFree(p[n], p[n + 1])) << n;
  }
}

TEST(Ends, TheJoinsAreRefinedWithThePathNoStubBackwardsOrDownToTheNode) {
  // The start lies 45 m ahead of its node towards the goal and 4 m above it: joining after the
  // refinement (the ROS node's old way) ran back to the node and up to it; the refinement with
  // the requested ends as fixed points heads for the goal from the first segment on.
  const FlatSeabed& f = flat();
  const Vec3 start = f.node(3, 10, 3) + Vec3(45, 0, 4), goal = f.node(17, 6, 2) + Vec3(-45, 0, -3);
  for (const double R : {0.0, 200.0}) {
    RequestOptions o;
    o.refine.max_pitch_deg = 30;
    o.refine.min_turn_radius_m = R;
    o.refine.densify_spacing_m = 25;
    const PlanOutcome out =
        planRequest(f.map, f.lattice, PlanRequest{Endpoint::at(start), Endpoint::at(goal)}, o);
    ASSERT_EQ(out.status, RequestStatus::kSuccess) << out.message;
    const std::vector<Vec3> p = delivered(out);
    ASSERT_GE(p.size(), 2u);
    EXPECT_EQ(p.front(), start);
    EXPECT_EQ(p.back(), goal);
    EXPECT_TRUE(withinPitch(p, 30));
    const Eigen::Vector2d toGoal = (goal - start).head<2>();
    for (std::size_t n = 0; n + 1 < p.size(); ++n)
      EXPECT_GT((p[n + 1] - p[n]).head<2>().dot(toGoal), 0)
          << "segment " << n << " does not head towards the goal";
    EXPECT_LE(polylineLength(p), (goal - start).norm() * (1 + 1e-9)) << "the line is free";
  }
}

/// The start 4 m straight above node (5, 10, 3) of the flat seabed, the goal on node (15, 9, 3),
/// under a pitch limit [deg].
PlanOutcome aboveANode(double maxPitchDeg) {
  const FlatSeabed& f = flat();
  RequestOptions o;
  o.refine.max_pitch_deg = maxPitchDeg;
  return planRequest(
      f.map, f.lattice,
      PlanRequest{Endpoint::at(f.node(5, 10, 3) + Vec3(0, 0, 4)), Endpoint::at(f.node(15, 9, 3))},
      o);
}

TEST(Ends, AJoinBeyondThePitchLimitTakesAnotherNodeNotAVerticalStub) {
  const Vec3 start = flat().node(5, 10, 3) + Vec3(0, 0, 4);  // straight above its node
  const PlanOutcome out = aboveANode(30);
  ASSERT_EQ(out.status, RequestStatus::kSuccess) << out.message;
  EXPECT_TRUE(out.start_join.joined);
  EXPECT_GT((out.start_join.node - start).head<2>().norm(), 1)
      << "the nodes straight below and above (vertical joins) are not taken";
  EXPECT_LE(std::abs(pitchDeg(start, out.start_join.node)), 30);
  EXPECT_EQ(delivered(out).front(), start);
}

TEST(Ends, WhereNoNodeCanBeJoinedWithinThePitchThePathSaysHowFarItBeginsFromTheStart) {
  // A 1 deg pitch limit: every node within a cell diagonal of a point 4 m above a level is
  // more than 1 deg away from it, so the path begins at the node below, 4 m from the start.
  const FlatSeabed& f = flat();
  const PlanOutcome out = aboveANode(1);
  ASSERT_EQ(out.status, RequestStatus::kSuccess) << out.message;
  EXPECT_FALSE(out.start_join.joined);
  EXPECT_TRUE(out.goal_join.joined);
  EXPECT_NEAR(out.start_join.gap_m, 4, 1e-9);
  EXPECT_EQ(delivered(out).front(), f.node(5, 10, 3));
  EXPECT_NE(out.message.find("the path begins at the lattice node"), std::string::npos)
      << out.message;
  EXPECT_NE(out.message.find("4 m from the requested start"), std::string::npos) << out.message;
  EXPECT_NE(out.message.find("max_pitch_deg = 1"), std::string::npos) << out.message;
}

TEST(Ends, AnOpenWaterEndWithNoJoinableNodeWithinTheToleranceIsRefusedNamingTheDistance) {
  const FlatSeabed& f = flat();
  const Vec3 start = f.node(2, 10, 0) + Vec3(0, 0, 4);  // 6 m below the lowest feasible node
  PlanRequest r{Endpoint::at(start, 5), Endpoint::at(f.node(15, 9, 3))};
  PlanOutcome out = planRequest(f.map, f.lattice, r, RequestOptions{});
  EXPECT_EQ(out.status, RequestStatus::kInvalidStart);
  EXPECT_NE(out.message.find("no feasible lattice node within 5 m"), std::string::npos)
      << out.message;
  r.start.tolerance_m = 6.5;  // now the node above is within reach
  out = planRequest(f.map, f.lattice, r, RequestOptions{});
  ASSERT_EQ(out.status, RequestStatus::kSuccess) << out.message;
  EXPECT_EQ(delivered(out).front(), start);
}

TEST(Ends, TheCandidateNodesComeNearestFirstInShellsOfBoundedSize) {
  // 100 × 100 × 20 nodes, nine in ten feasible, searched from near the middle over the whole
  // lattice: the shells (at most 2^16 nodes each, so the last ones are split) visit exactly the
  // feasible nodes within the radius, in the order of a full sort by distance, ties by index.
  const Index3 shape(100, 100, 20);
  const test::TensorMap map(test::geometry(shape, Vec3(10, 10, 3)),
                            test::randomFeasibility(shape, 0.9, 5));
  const Lattice lattice = map.lattice();
  const Vec3 p(501.3, 488.2, 17.9);
  const double radius = 900;
  std::vector<std::tuple<double, int, int, int>> all;
  for (int k = 0; k < shape[2]; ++k)
    for (int j = 0; j < shape[1]; ++j)
      for (int i = 0; i < shape[0]; ++i) {
        const double d = (lattice.position(Index3(i, j, k)) - p).norm();
        if (d <= radius && lattice.feasible(Index3(i, j, k))) all.emplace_back(d, k, j, i);
      }
  std::sort(all.begin(), all.end());
  std::vector<Index3> seen;
  EXPECT_FALSE(detail::visitFeasibleNodesNear(lattice, p, radius, [&](const Index3& n) {
    seen.push_back(n);
    return false;
  }));
  ASSERT_EQ(seen.size(), all.size());
  for (std::size_t n = 0; n < all.size(); ++n)
    ASSERT_TRUE(
        (seen[n] == Index3(std::get<3>(all[n]), std::get<2>(all[n]), std::get<1>(all[n]))).all())
        << "candidate " << n;
}

TEST(Ends, RandomOpenWaterEndsOnTheBundledGridsAreThePathsEnds) {
  // Seeded positions anywhere in the water column of the bundled grids, with and without
  // vehicle limits: every delivered path begins and ends exactly at them, within the limits.
  for (const char* file : {"a_flat_shelf_21x21.asc", "b_steep_slope_21x21.asc"}) {
    const test::BundledProblem p(file);
    const LatticeGeometry& g = p.lattice.geometry();
    int planned = 0;
    for (std::uint64_t s = 0; s < 24; ++s) {
      const auto at = [&](std::uint64_t salt) {
        const Vec3 lo = g.origin,
                   span = (g.shape - 1).cast<double>().matrix().cwiseProduct(g.spacing);
        return Vec3(lo.x() + test::unit(s * 7 + salt) * span.x(),
                    lo.y() + test::unit(s * 7 + salt + 1) * span.y(),
                    lo.z() + test::unit(s * 7 + salt + 2) * span.z());
      };
      const Vec3 a = at(0), b = at(3);
      if (!p.map.isFree(a) || !p.map.isFree(b) || (b - a).head<2>().norm() < 3 * g.spacing.x())
        continue;
      RequestOptions o;
      o.planner.colony.iterations = 20;
      o.refine.max_pitch_deg = s % 2 ? 30 : 90;
      o.refine.min_turn_radius_m = s % 3 == 0 ? 300 : 0;
      const PlanOutcome out =
          planRequest(p.map, p.lattice, PlanRequest{Endpoint::at(a), Endpoint::at(b)}, o);
      if (!out) continue;
      ++planned;
      const std::vector<Vec3> path = delivered(out);
      EXPECT_TRUE(out.start_join.joined && out.goal_join.joined) << out.message;
      EXPECT_EQ(path.front(), a) << file << " seed " << s;
      EXPECT_EQ(path.back(), b) << file << " seed " << s;
      EXPECT_TRUE(withinPitch(path, o.refine.max_pitch_deg)) << file << " seed " << s;
      for (std::size_t n = 0; n + 1 < path.size(); ++n)
        ASSERT_TRUE(p.map.isSegmentFree(path[n], path[n + 1])) << file << " seed " << s;
    }
    EXPECT_GE(planned, 5) << file;
  }
}

// --- a path within the limits whenever one exists (issue 23, item 4) ------------------------

/// A channel 60 m wide (0 <= y <= 60) with a roof-shaped baffle rising from its floor to an apex
/// at (50, 50): blocked where y < 50 − |x − 50|. The lattice's diagonal moves run exactly along
/// the roof, so the lattice path over the apex is already taut, and arcs of any radius must pass
/// outside the apex: every path within the turning limit is longer than the lattice path.
struct RoofChannel {
  static double roof(double x) { return 50 - std::abs(x - 50); }
  bool isFree(const Vec3& p) const {
    return p.allFinite() && p.y() >= 0 && p.y() <= 60 && !(p.y() < roof(p.x()));
  }
  bool isSegmentFree(const Vec3& a, const Vec3& b) const {
    if (!isFree(a) || !isFree(b)) return false;  // the channel is convex: its walls are clear
    // roof(x) − y is concave along the segment: its maximum is at an end or where x = 50.
    const double dx = b.x() - a.x();
    if (dx == 0) return true;
    const double t = (50 - a.x()) / dx;
    if (t <= 0 || t >= 1) return true;
    return !(a.y() + t * (b.y() - a.y()) < 50);
  }
  std::string whyNotFree(const Vec3& p) const { return isFree(p) ? "" : "in the baffle or a wall"; }
};

TEST(Limits, AOneMetreTurnOverABaffleInASixtyMetreChannelIsDelivered) {
  // Issue 23: "the turns of radius 1 m make the path longer than the input path" dropped the
  // only kind of path within the limit, and the request answered limits_unmet.
  const RoofChannel map;
  const Lattice lattice = Lattice::fromMap(map, test::geometry(Index3(21, 13, 3), Vec3(5, 5, 5)));
  RequestOptions o;
  o.planner.algorithm = Algorithm::kOptimal;
  o.refine.min_turn_radius_m = 1;
  const PlanOutcome out = planRequest(
      map, lattice, PlanRequest{Endpoint::node(Index3(0, 0, 1)), Endpoint::node(Index3(20, 0, 1))},
      o);
  ASSERT_EQ(out.status, RequestStatus::kSuccess) << out.message;
  const std::vector<Vec3> p = delivered(out);
  const double lattice_m = out.runs[0].raw.length_m;
  EXPECT_NEAR(lattice_m, 100 * std::sqrt(2.0), 1e-9) << "the lattice path is the roof itself";
  EXPECT_GT(polylineLength(p), lattice_m);
  EXPECT_LT(polylineLength(p), lattice_m * 1.01) << "only the arcs' detour longer";
  for (std::size_t n = 0; n + 1 < p.size(); ++n)
    EXPECT_TRUE(map.isSegmentFree(p[n], p[n + 1])) << "segment " << n;
  for (std::size_t n = 1; n + 1 < p.size(); ++n)
    EXPECT_GE(turnRadius(p[n - 1], p[n], p[n + 1]), 1 - 1e-6) << "point " << n;
}

TEST(Limits, RandomRequestsAreNeverLimitsUnmetWhereTheLatticePathsArcsFit) {
  // Hundreds of seeded requests on small random grids with a turning radius and a pitch limit:
  // wherever arcs of the radius fit on a lattice path of the request as it is (a path within
  // the limits, found independently of the refinement's choice), the request delivers a path.
  int requests = 0, unmetWithArcs = 0, delivered = 0;
  for (std::uint64_t seed = 0; seed < 400; ++seed) {
    const Index3 shape(10 + int(seed % 5), 6 + int(seed % 3), 4);
    const test::TensorMap map(test::geometry(shape, Vec3(10, 10, 4)),
                              test::randomFeasibility(shape, 0.75, seed), 0.05, seed);
    const Lattice lattice = map.lattice();
    const auto feasibleIn = [&](int i) -> std::optional<Index3> {
      for (int n = 0; n < shape[1] * shape[2]; ++n) {
        const int m = int((test::mix(seed * 31 + std::uint64_t(i)) + std::uint64_t(n)) %
                          std::uint64_t(shape[1] * shape[2]));
        const Index3 node(i, m % shape[1], m / shape[1]);
        if (lattice.feasible(node)) return node;
      }
      return std::nullopt;
    };
    const std::optional<Index3> a = feasibleIn(0), b = feasibleIn(shape[0] - 1);
    if (!a || !b) continue;
    RequestOptions o;
    o.planner.algorithm = seed % 4 == 0 ? Algorithm::kIaco : Algorithm::kOptimal;
    o.planner.colony.iterations = 10;
    o.planner.colony.seed = seed;
    o.refine.min_turn_radius_m = std::vector<double>{1, 3, 8, 20}[seed % 4];
    o.refine.max_pitch_deg = seed % 3 == 0 ? 90 : 40;
    const PlanOutcome out =
        planRequest(map, lattice, PlanRequest{Endpoint::node(*a), Endpoint::node(*b)}, o);
    ++requests;
    if (out) ++delivered;
    if (out.status != RequestStatus::kLimitsUnmet) continue;
    const Termination never;
    for (const RunOutcome& run : out.runs) {
      if (!run.raw) continue;
      detail::SegmentTest<test::TensorMap> test(map, o.refine.max_pitch_deg, never);
      std::vector<Vec3> arcs = run.raw.positions;
      std::string why;
      if (detail::fitArcs(arcs, o.refine.min_turn_radius_m, o.refine.arc_step_deg, test, why)) {
        ++unmetWithArcs;
        ADD_FAILURE() << "seed " << seed << ": limits_unmet (" << out.message
                      << ") although the lattice path's arcs of radius "
                      << o.refine.min_turn_radius_m << " m fit";
        break;
      }
    }
  }
  EXPECT_GE(requests, 300);
  EXPECT_GE(delivered, requests / 2);
  EXPECT_EQ(unmetWithArcs, 0);
}

// --- the vehicle's envelope: max_depth_m, max_altitude_m (issue 23, item 2) ----------------

/// Every point of the path and 200 points along each of its segments within the band:
/// z >= −max_depth_m, clearance <= z − seabed <= max_altitude_m (rounding allowed).
::testing::AssertionResult insideBand(const BathymetryMap& map, const std::vector<Vec3>& p) {
  const BathymetryOptions& o = map.options();
  for (std::size_t n = 0; n + 1 < p.size(); ++n)
    for (int k = 0; k <= 200; ++k) {
      const Vec3 q = p[n] + (p[n + 1] - p[n]) * (k / 200.0);
      const double above = q.z() - map.grid().seabed(q.x(), q.y());
      if ((o.max_depth_m > 0 && q.z() < -o.max_depth_m - 1e-6) || above < o.clearance - 1e-6 ||
          (o.max_altitude_m > 0 && above > o.max_altitude_m + 1e-6))
        return ::testing::AssertionFailure()
               << detail::str(q) << " (segment " << n << ") is " << above << " m above the seabed";
    }
  return ::testing::AssertionSuccess();
}

TEST(Envelope, NoDeliveredPointLeavesTheBandAboveTheSeabed) {
  const BathymetryGrid grid = readEsriAscii(test::sourcePath("data/b_steep_slope_21x21.asc"));
  BathymetryOptions bo;
  bo.clearance = 5;
  bo.max_altitude_m = 60;
  bo.max_depth_m = 900;
  const BathymetryMap map(grid, bo);
  const Lattice lattice = Lattice::fromMap(map, map.defaultGeometry(41));
  const LatticeGeometry& g = lattice.geometry();
  int planned = 0;
  for (std::uint64_t s = 0; s < 16; ++s) {
    const auto at = [&](int i, std::uint64_t salt) {  // a point in the band over column i
      const double x = g.origin.x() + i * g.spacing.x() + 0.3 * g.spacing.x() * test::unit(salt);
      const double y = g.origin.y() + g.spacing.y() * (1 + 18 * test::unit(salt + 1));
      const double sea = grid.seabed(x, y);
      return Vec3(x, y, std::max(sea + 6 + 45 * test::unit(salt + 2), -890.0));
    };
    const Vec3 a = at(1, s * 11), b = at(19, s * 11 + 5);
    if (!map.isFree(a) || !map.isFree(b)) continue;
    RequestOptions o;
    o.planner.colony.iterations = 20;
    o.refine.max_pitch_deg = s % 2 ? 25 : 90;
    o.refine.min_turn_radius_m = s % 3 == 0 ? 400 : 0;
    o.refine.densify_spacing_m = 100;
    const PlanOutcome out =
        planRequest(map, lattice, PlanRequest{Endpoint::at(a), Endpoint::at(b)}, o);
    if (!out) continue;
    ++planned;
    const std::vector<Vec3> p = delivered(out);
    EXPECT_EQ(p.front(), a);
    EXPECT_EQ(p.back(), b);
    EXPECT_TRUE(insideBand(map, p)) << "seed " << s;
  }
  EXPECT_GE(planned, 8);
}

TEST(Envelope, ABandTooNarrowToJoinTheEndsIsNoPathNamingIt) {
  // A 300 m wide trench 100 m deep between two shelves at −40 m: with a rated depth of 60 m and
  // at most 15 m above the seabed there is no water over the trench the vehicle may use.
  BathymetryGrid grid = test::flatGrid(21, 21, -40, 100);
  for (int i = 9; i <= 11; ++i) grid.elevation.row(i).setConstant(-100);
  const Vec3 start(250, 1050, -30), goal(1850, 950, -30);
  BathymetryOptions bo;
  bo.clearance = 3;
  RequestOptions o;
  o.planner.algorithm = Algorithm::kOptimal;
  {
    const BathymetryMap open(grid, bo);
    const Lattice lattice = Lattice::fromMap(open, open.defaultGeometry(21));
    EXPECT_EQ(
        planRequest(open, lattice, PlanRequest{Endpoint::at(start), Endpoint::at(goal)}, o).status,
        RequestStatus::kSuccess);
  }
  bo.max_depth_m = 60;
  bo.max_altitude_m = 15;
  const BathymetryMap map(grid, bo);
  const Lattice lattice = Lattice::fromMap(map, map.defaultGeometry(21));
  const PlanOutcome out =
      planRequest(map, lattice, PlanRequest{Endpoint::at(start), Endpoint::at(goal)}, o);
  EXPECT_EQ(out.status, RequestStatus::kNoPath) << out.message;
  EXPECT_NE(out.message.find("max_depth_m = 60 m"), std::string::npos) << out.message;
  EXPECT_NE(out.message.find("3 .. 15 m above the seabed"), std::string::npos) << out.message;
}

TEST(Envelope, AnEndOutsideTheEnvelopeIsANamedError) {
  BathymetryOptions bo;
  bo.clearance = 3;
  bo.max_depth_m = 95;
  bo.max_altitude_m = 30;
  const BathymetryMap map(test::flatGrid(21, 21, -100, 100), bo);
  const Lattice lattice = Lattice::fromMap(map, map.defaultGeometry(21));
  const Vec3 goal(1850, 950, -80);
  PlanOutcome out =
      planRequest(map, lattice, PlanRequest{Endpoint::at(Vec3(250, 1050, -96)), Endpoint::at(goal)},
                  RequestOptions{});
  EXPECT_EQ(out.status, RequestStatus::kInvalidStart);
  EXPECT_NE(out.message.find("deeper than max_depth_m = 95 m"), std::string::npos) << out.message;
  out =
      planRequest(map, lattice, PlanRequest{Endpoint::at(goal), Endpoint::at(Vec3(250, 1050, -50))},
                  RequestOptions{});
  EXPECT_EQ(out.status, RequestStatus::kInvalidGoal);
  EXPECT_NE(out.message.find("higher than max_altitude_m = 30 m"), std::string::npos)
      << out.message;
  EXPECT_THROW(BathymetryMap(test::flatGrid(4, 4, -100), BathymetryOptions{3, 0, 0, 3}),
               InvalidInput);  // max_altitude_m at the clearance: an empty band
}

// --- a time limit that still delivers a refined path (issue 23, item 5) --------------------

TEST(Budget, ARequestThatRunsOutOfTimeStillDeliversARefinedPath) {
  // The colony would run for hours; time_limit_s = 0.3 s. It used to take all of it and the
  // refinement, stopped at once, returned the lattice path (timed_out) under the refined label.
  const test::BundledProblem p("a_flat_shelf_21x21.asc");
  RequestOptions o;
  o.planner.colony.iterations = 100000000;
  o.planner.colony.stop_at_optimum = false;  // nor stop at the optimum
  o.planner.time_limit_s = 0.3;
  const auto t0 = std::chrono::steady_clock::now();
  const PlanOutcome out = planRequest(
      p.map, p.lattice,
      PlanRequest{Endpoint::node(Index3(0, 10, 5)), Endpoint::node(Index3(20, 4, 6)), 2}, o);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(out.status, RequestStatus::kTimedOut) << out.message;
  ASSERT_TRUE(out);
  for (const RunOutcome& run : out.runs) {
    ASSERT_TRUE(run.raw);
    EXPECT_EQ(run.refined.status, Status::kSuccess) << run.refined.message;
    EXPECT_LT(run.refined.length_m, run.raw.length_m) << "refined, not the lattice path";
  }
  EXPECT_LT(took, 0.3 + 2.0) << "the deadline bounds the request (shared machine: 2 s margin)";
}

}  // namespace
}  // namespace iaco3d
