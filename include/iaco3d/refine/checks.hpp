// iaco3d — what every refinement stage asks of a segment (SegmentTest: the pitch limit and the
// map's own isSegmentFree, with a stop that turns every later answer into "blocked"), and the
// checks of the input before any stage runs (the one path validator, validate.hpp).
//
// Core header: standard library and Eigen only.
#pragma once

#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "iaco3d/core/termination.hpp"
#include "iaco3d/core/types.hpp"
#include "iaco3d/refine/geometry.hpp"
#include "iaco3d/refine/options.hpp"
#include "iaco3d/refine/validate.hpp"

namespace iaco3d {

/// Most points densification may add to a refined path: densify_spacing_m must be at least the
/// input path's length / kMaxDensifyPoints (1e6 points: 24 MB of positions).
constexpr double kMaxDensifyPoints = 1e6;

namespace detail {

/// The segment test of every refinement stage: within the pitch limit and free under the map's
/// own isSegmentFree. Once the termination fires, every further segment is "blocked": a stage
/// then keeps what it has (a blocked segment only ever keeps the previous, valid geometry), so
/// the pipeline ends quickly with a valid path.
template <class Map>
class SegmentTest {
 public:
  SegmentTest(const Map& map, double maxPitchDeg, const Termination& stop)
      : map_(&map), stop_(&stop), validator_(map, PathLimits{maxPitchDeg, 0}) {}

  /// |climb| <= tan(max_pitch)·horizontal run (PathValidator::pitchOk).
  bool pitchOk(const Vec3& a, const Vec3& b) const { return validator_.pitchOk(a, b); }
  /// The pitch limit and the map's segment check; false for every segment once stopped.
  bool operator()(const Vec3& a, const Vec3& b) {
    if (!pitchOk(a, b) || stopped()) return false;
    ++checks_;
    return map_->isSegmentFree(a, b);
  }
  /// The path validator of the map and the pitch limit (no termination: for the input itself).
  const PathValidator<Map>& validator() const { return validator_; }
  /// Counts segment checks made outside operator() (the validator's).
  void addChecks(long long n) { checks_ += n; }
  /// The map's check of a point (no termination: points are cheap).
  bool isFree(const Vec3& p) const { return map_->isFree(p); }
  const Map& map() const { return *map_; }
  /// The termination it polls (its deadline may be read from any thread, its predicate not).
  const Termination& termination() const { return *stop_; }
  double maxPitchDeg() const { return validator_.limits().max_pitch_deg; }
  long long checks() const { return checks_; }

  /// True once the termination has fired (polled every kPollEvery calls, then latched).
  bool stopped() {
    if (!stoppedAs_ && ++polls_ % kPollEvery == 0 && (*stop_)())
      stoppedAs_ = stop_->expired() ? Status::kTimedOut : Status::kCancelled;
    return bool(stoppedAs_);
  }
  /// True when an earlier poll saw the termination fire (does not poll again).
  bool hasStopped() const { return bool(stoppedAs_); }
  /// kTimedOut or kCancelled once stopped, else kSuccess.
  Status stopStatus() const { return stoppedAs_ ? *stoppedAs_ : Status::kSuccess; }

 private:
  static constexpr long long kPollEvery = 8;

  const Map* map_;
  const Termination* stop_;
  PathValidator<Map> validator_;
  long long checks_ = 0, polls_ = -1;  // the first poll happens on the first call
  std::optional<Status> stoppedAs_;
};

/// Why the input path is not a valid path itself (PathValidator: a point or segment the map
/// rejects, a segment beyond the pitch limit), or "". The refinement only ever keeps valid
/// segments, so it needs one.
template <class Map>
std::string whyInputIsInvalid(const std::vector<Vec3>& path, SegmentTest<Map>& test) {
  const PathValidator<Map>& v = test.validator();
  const long long before = v.checks();
  const PathViolation why = v.whyPath(path);
  test.addChecks(v.checks() - before);
  if (!why) return "";
  const std::size_t n = why.segment;
  std::string m = "segment " + str(n) + " of the input path, " + str(path[n]) + " -> " +
                  str(path[n + 1]) + ", " + why.reason;
  if (why.kind == PathViolation::Kind::kPitch)
    m += " (plan with window_vertical = windowVerticalForPitch(...))";
  if (why.kind == PathViolation::Kind::kSegmentNotFree) m += " (planned with edge_check off?)";
  return m;
}

/// Throws InvalidInput when the path has fewer than two points or a non-finite one, or when
/// densify_spacing_m would add more than kMaxDensifyPoints points to it (the refined path is
/// never longer than the input, so the input's length bounds the count).
inline void checkInputShape(const std::vector<Vec3>& path, const RefineOptions& opts) {
  if (path.size() < 2)
    throw InvalidInput("refinePath: the path has " + str(path.size()) +
                       " point(s); at least 2 (start and goal) are needed");
  for (std::size_t n = 0; n < path.size(); ++n)
    if (!path[n].allFinite())
      throw InvalidInput("refinePath: point " + str(n) + " of the path, " + str(path[n]) +
                         ", is not finite");
  const double length = polylineLength(path);
  if (opts.densify_spacing_m > 0 && length / opts.densify_spacing_m > kMaxDensifyPoints)
    throw InvalidInput("refine.densify_spacing_m = " + str(opts.densify_spacing_m) +
                       " m would put " + str(length / opts.densify_spacing_m) + " points on the " +
                       str(length) + " m path; at most " + str(kMaxDensifyPoints) +
                       " are allowed: densify_spacing_m must be at least " +
                       str(length / kMaxDensifyPoints) + " m (or 0: corners only)");
}

}  // namespace detail
}  // namespace iaco3d
