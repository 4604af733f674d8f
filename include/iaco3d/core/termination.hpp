// iaco3d — when a request stops: a deadline and a stop predicate, polled by every stage
// (graph build, route, colony, optimum, refinement), in the manner of OMPL's
// PlannerTerminationCondition. A stage that sees it fire returns its best result so far with
// status timed_out (deadline) or cancelled (predicate).
#pragma once

#include <chrono>
#include <functional>
#include <limits>
#include <utility>

namespace iaco3d {

class Termination {
 public:
  using Clock = std::chrono::steady_clock;

  /// Never fires.
  Termination() = default;
  /// Fires `seconds` from now (inf: never; 0: at once).
  explicit Termination(double seconds) : deadline_(deadlineAfter(seconds)) {}
  /// Fires when `stop()` returns true or `seconds` from now, whichever comes first.
  Termination(std::function<bool()> stop, double seconds)
      : deadline_(deadlineAfter(seconds)), stop_(std::move(stop)) {}

  /// True when the request must stop now.
  bool operator()() const { return expired() || cancelled(); }
  /// The deadline has passed.
  bool expired() const {
    return deadline_ != Clock::time_point::max() && Clock::now() >= deadline_;
  }
  /// The stop predicate fired (a newer request, a shutdown).
  bool cancelled() const { return stop_ && stop_(); }
  /// Seconds left before the deadline (inf when there is none).
  double remainingSeconds() const {
    if (deadline_ == Clock::time_point::max()) return std::numeric_limits<double>::infinity();
    return std::chrono::duration<double>(deadline_ - Clock::now()).count();
  }
  /// The same predicate with a deadline no later than `seconds` from now.
  Termination within(double seconds) const {
    Termination t = *this;
    const Clock::time_point d = deadlineAfter(seconds);
    if (d < t.deadline_) t.deadline_ = d;
    return t;
  }

 private:
  static Clock::time_point deadlineAfter(double seconds) {
    if (!(seconds < 1e9)) return Clock::time_point::max();  // inf, NaN, or beyond 30 years
    if (seconds <= 0) return Clock::now();
    return Clock::now() +
           std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  }

  Clock::time_point deadline_ = Clock::time_point::max();
  std::function<bool()> stop_;
};

}  // namespace iaco3d
