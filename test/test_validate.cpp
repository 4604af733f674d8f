// The one path validator (include/iaco3d/refine/validate.hpp): each check reached on a map made
// in code, the first violation named with its segment; and every delivered path of the request
// pipeline, refined under vehicle limits, passes it.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "fixtures.hpp"
#include "iaco3d/iaco3d.hpp"
#include "iaco3d/refine/validate.hpp"

namespace iaco3d {
namespace {

/// Free above z = 0, except inside the box |x - 50| < 5, |y| < 5 (a post).
struct PostMap {
  bool isFree(const Vec3& p) const {
    return p.z() > 0 && !(std::abs(p.x() - 50) < 5 && std::abs(p.y()) < 5);
  }
  bool isSegmentFree(const Vec3& a, const Vec3& b) const {
    for (int s = 0; s <= 1000; ++s)
      if (!isFree(a + (b - a) * (s / 1000.0))) return false;
    return true;
  }
  std::string whyNotFree(const Vec3& p) const { return isFree(p) ? "" : "in the post or below"; }
};

using K = PathViolation::Kind;

PathViolation check(const std::vector<Vec3>& p, const PathLimits& l = {}) {
  return PathValidator<PostMap>(PostMap{}, l).whyPath(p);
}

TEST(PathValidator, AFreePathWithinTheLimitsIsValid) {
  const std::vector<Vec3> p{{0, 20, 10}, {100, 20, 12}, {200, 20, 12}};
  EXPECT_FALSE(check(p, PathLimits{10, 50}));
  EXPECT_EQ(whyPathIsInvalid(PostMap{}, p, PathLimits{10, 50}), "");
}

TEST(PathValidator, EachCheckIsReachedAndNamesItsSegment) {
  EXPECT_EQ(check({{0, 0, 10}}).kind, K::kTooFewPoints);
  EXPECT_EQ(check({{0, 0, 10}, {1, 0, std::nan("")}}).kind, K::kNotFinite);
  const PathViolation below = check({{0, 20, 10}, {10, 20, 10}, {20, 20, -1}});
  EXPECT_EQ(below.kind, K::kPointNotFree);
  EXPECT_EQ(below.segment, 1u);
  const PathViolation post = check({{0, 20, 10}, {0, 0, 10}, {100, 0, 10}});
  EXPECT_EQ(post.kind, K::kSegmentNotFree);
  EXPECT_EQ(post.segment, 1u);
  const PathViolation steep = check({{0, 20, 10}, {100, 20, 10}, {110, 20, 20}}, PathLimits{30, 0});
  EXPECT_EQ(steep.kind, K::kPitch);
  EXPECT_EQ(steep.segment, 1u);
  EXPECT_NE(steep.reason.find("beyond max_pitch_deg = 30"), std::string::npos) << steep.reason;
  // A right angle: the circle through the corner and its neighbours has a radius of ~70.7 m.
  const std::vector<Vec3> corner{{0, 20, 10}, {100, 20, 10}, {100, 120, 10}};
  EXPECT_FALSE(check(corner, PathLimits{90, 70}));
  const PathViolation tight = check(corner, PathLimits{90, 80});
  EXPECT_EQ(tight.kind, K::kTurnRadius);
  EXPECT_EQ(tight.segment, 1u);
  const PathViolation back = check({{0, 20, 10}, {100, 20, 10}, {0, 21, 10}}, PathLimits{90, 1});
  EXPECT_EQ(back.kind, K::kTurnRadius) << "a reversal is a turn of radius 0";
}

TEST(PathValidator, DensifiedPointsAreNoCorners) {
  // The right angle with points added on both legs: the radius is measured at the corner alone.
  const std::vector<Vec3> dense{{0, 20, 10},   {50, 20, 10},  {99, 20, 10},
                                {100, 20, 10}, {100, 21, 10}, {100, 120, 10}};
  EXPECT_FALSE(check({{0, 20, 10}, {100, 20, 10}, {100, 120, 10}}, PathLimits{90, 70}));
  // Without the reduction the corner (99, 20) (100, 20) (100, 21) would measure ~0.7 m.
  EXPECT_FALSE(check(dense, PathLimits{90, 70}));
}

TEST(PathValidator, OneSegmentJoinedToAPathIsCheckedWithTheCornerBeforeIt) {
  const PathValidator<PostMap> v(PostMap{}, PathLimits{90, 80});
  const Vec3 before(0, 20, 10), a(100, 20, 10), b(100, 120, 10);
  EXPECT_EQ(v.whySegment(nullptr, a, b).kind, K::kNone) << "no corner at a path's start";
  EXPECT_EQ(v.whySegment(&before, a, b).kind, K::kTurnRadius);
}

TEST(PathValidator, RefinedRequestsUnderVehicleLimitsPassIt) {
  const test::BundledProblem p("b_steep_slope_21x21.asc");
  for (const double radius : {0.0, 200.0}) {
    RequestOptions o;
    o.refine.max_pitch_deg = 10;
    o.refine.min_turn_radius_m = radius;
    o.refine.densify_spacing_m = 500;
    const PlanRequest r{Endpoint::node(Index3(0, 17, 4)), Endpoint::node(Index3(20, 4, 8)), 3};
    const PlanOutcome out = planRequest(p.map, p.lattice, r, o);
    ASSERT_TRUE(out) << out.message;
    for (const RunOutcome& run : out.runs) {
      ASSERT_TRUE(run.refined) << run.refined.message;
      EXPECT_TRUE(test::validDelivered(p.map, run.refined.positions, PathLimits::of(o.refine)))
          << "radius " << radius;
    }
  }
}

}  // namespace
}  // namespace iaco3d
