// iaco3d — what every refinement stage asks of a segment (SegmentTest: the pitch limit and the
// map's own isSegmentFree, with a stop that turns every later answer into "blocked"), and the
// checks of the input before any stage runs.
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
      : map_(&map),
        stop_(&stop),
        limitsPitch_(maxPitchDeg < 90),
        tanPitch_(std::tan(maxPitchDeg * kPi / 180.0)),
        maxPitchDeg_(maxPitchDeg) {}

  /// |climb| <= tan(max_pitch)·horizontal run (with a relative tolerance of 1e-9).
  bool pitchOk(const Vec3& a, const Vec3& b) const {
    if (!limitsPitch_) return true;
    const Vec3 d = b - a;
    return std::abs(d.z()) <= tanPitch_ * std::hypot(d.x(), d.y()) + 1e-9 * d.norm();
  }
  /// The pitch limit and the map's segment check; false for every segment once stopped.
  bool operator()(const Vec3& a, const Vec3& b) {
    if (!pitchOk(a, b) || stopped()) return false;
    ++checks_;
    return map_->isSegmentFree(a, b);
  }
  /// The map's segment check whatever the termination says (for the input's own segments).
  bool freeUnstoppable(const Vec3& a, const Vec3& b) {
    ++checks_;
    return map_->isSegmentFree(a, b);
  }
  /// The map's check of a point (no termination: points are cheap).
  bool isFree(const Vec3& p) const { return map_->isFree(p); }
  const Map& map() const { return *map_; }
  double maxPitchDeg() const { return maxPitchDeg_; }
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
  bool limitsPitch_;
  double tanPitch_, maxPitchDeg_;
  long long checks_ = 0, polls_ = -1;  // the first poll happens on the first call
  std::optional<Status> stoppedAs_;
};

/// Why the input path is not a valid path itself (a segment beyond the pitch limit, or one the
/// map's check rejects), or "". The refinement only ever keeps valid segments, so it needs one.
template <class Map>
std::string whyInputIsInvalid(const std::vector<Vec3>& path, SegmentTest<Map>& test) {
  for (std::size_t n = 0; n + 1 < path.size(); ++n) {
    const std::string seg = "segment " + str(n) + " of the input path, " + str(path[n]) + " -> " +
                            str(path[n + 1]) + ", ";
    if (!test.pitchOk(path[n], path[n + 1]))
      return seg + "has a pitch of " + str(pitchDeg(path[n], path[n + 1])) +
             " deg, beyond max_pitch_deg = " + str(test.maxPitchDeg()) +
             " (plan with window_vertical = windowVerticalForPitch(...))";
    if (!test.freeUnstoppable(path[n], path[n + 1]))
      return seg + "is not free under the map's check (planned with edge_check off?)";
  }
  return "";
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
