// iaco3d — when a request stops: a deadline and a stop predicate, polled by every stage
// (graph build, route, colony, optimum, refinement), in the manner of OMPL's
// PlannerTerminationCondition. A stage that sees it fire returns its best result so far with
// status timed_out (deadline) or cancelled (predicate).
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <limits>
#include <mutex>
#include <utility>

namespace iaco3d {

class Termination {
 public:
  using Clock = std::chrono::steady_clock;
  /// A clock that reads seconds since any fixed epoch. Deadlines are on Clock unless one is
  /// injected: a test gives the process's CPU time, so that a deadline measures the work done,
  /// not the load of a shared machine. Called from several threads at once.
  using SecondsClock = double (*)();

  /// Never fires.
  Termination() = default;
  /// Fires `seconds` from now (inf: never; 0: at once).
  explicit Termination(double seconds) : deadline_(deadlineAfter(seconds)) {}
  /// Fires when `stop()` returns true or `seconds` from now, whichever comes first.
  Termination(std::function<bool()> stop, double seconds)
      : deadline_(deadlineAfter(seconds)), stop_(std::move(stop)) {}
  /// The same with the deadline, and every deadline within() derives from it, on `clock`.
  Termination(std::function<bool()> stop, double seconds, SecondsClock clock)
      : clock_(clock), deadline_(deadlineAfter(seconds)), stop_(std::move(stop)) {}

  /// True when the request must stop now.
  bool operator()() const { return expired() || cancelled(); }
  /// The deadline has passed.
  bool expired() const { return deadline_ < kNever && now() >= deadline_; }
  /// The stop predicate fired (a newer request, a shutdown).
  bool cancelled() const { return stop_ && stop_(); }
  /// Seconds left before the deadline (inf when there is none).
  double remainingSeconds() const { return deadline_ < kNever ? deadline_ - now() : kNever; }
  /// The same deadline (and clock) with another stop predicate: for a thread of its own, which
  /// must not call the request's predicate beside the request's stages (it need not be thread
  /// safe: SharedPoll).
  Termination withStop(std::function<bool()> stop) const {
    Termination t = *this;
    t.stop_ = std::move(stop);
    return t;
  }
  /// The same predicate with a deadline no later than `seconds` from now.
  Termination within(double seconds) const {
    Termination t = *this;
    const double d = deadlineAfter(seconds);
    if (d < t.deadline_) t.deadline_ = d;
    return t;
  }

 private:
  static constexpr double kNever = std::numeric_limits<double>::infinity();

  double now() const {
    if (clock_) return clock_();
    return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
  }
  double deadlineAfter(double seconds) const {
    if (!(seconds < 1e9)) return kNever;  // inf, NaN, or beyond 30 years
    return seconds <= 0 ? now() : now() + seconds;
  }

  SecondsClock clock_ = nullptr;  // null: Clock
  double deadline_ = kNever;      // on clock_ [s]
  std::function<bool()> stop_;
};

/// A Termination polled by the threads of one parallel pass: the predicate is called under a
/// lock, so that it needs no thread safety of its own, and once it has fired every later poll
/// says so at once, without calling it again.
class SharedPoll {
 public:
  explicit SharedPoll(const Termination& stop) : stop_(stop) {}
  /// True when the pass must stop (the termination fired at this poll or an earlier one).
  bool operator()() {
    if (fired_.load(std::memory_order_acquire)) return true;
    const std::lock_guard<std::mutex> lock(mutex_);
    if (fired_.load(std::memory_order_relaxed)) return true;
    if (!stop_()) return false;
    cancelled_ = stop_.cancelled();
    fired_.store(true, std::memory_order_release);
    return true;
  }
  /// Some poll fired.
  bool fired() const { return fired_.load(std::memory_order_acquire); }
  /// It fired through the stop predicate (else the deadline); read once fired() is true.
  bool cancelled() const { return cancelled_; }

 private:
  const Termination& stop_;
  std::mutex mutex_;
  std::atomic<bool> fired_{false};
  bool cancelled_ = false;
};

}  // namespace iaco3d
