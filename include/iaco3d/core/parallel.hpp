// iaco3d — the one parallel primitive of the core: a static-block parallel for over std::thread.
//
// Work item i always runs the same code on the same data whatever the thread count, and writes
// only its own output slot, so results are bit-for-bit identical for any `threads` (the
// determinism rule of the project). The blocks run on a process-wide pool of workers started on
// first use (a colony calls parallelFor once an iteration: starting threads each time cost ~70 µs
// a call on the project machine, handing blocks to waiting workers a few µs). A call made while the
// pool is busy — from inside a block, or from a second thread planning at the same time — starts
// its own threads instead, so calls never wait for each other. A call states its grain (the fewest
// items worth a thread of their own) and small inputs run on the calling thread.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace iaco3d {

namespace detail {

/// Worker threads that share the blocks of one parallelFor at a time with its caller. Blocks
/// are claimed one by one (an atomic counter tagged with the call's number), so when a worker is
/// slow to start — the cores busy with other processes — the caller runs the blocks itself
/// instead of waiting for it. Grows to the largest thread count asked; joined at exit. Between
/// calls a worker spins for up to kSpin before it parks on a condition variable, so the calls
/// of a loop (a colony's iterations) find it awake; the caller waits for claimed blocks the
/// same way.
class BlockPool {
 public:
  static BlockPool& instance() {
    static BlockPool pool;
    return pool;
  }

  /// Runs block(b) for every b in [0, blocks) on the calling thread and up to threads − 1
  /// workers, and returns true; or returns false at once when the pool is running another call.
  bool tryRun(std::size_t blocks, std::size_t threads,
              const std::function<void(std::size_t)>& block) {
    std::unique_lock<std::mutex> use(use_, std::try_to_lock);
    if (!use) return false;
    while (workers_.size() + 1 < threads) workers_.emplace_back([this] { work(); });
    std::uint32_t call;
    {
      std::lock_guard<std::mutex> lock(m_);  // the call's job, size and number change together
      job_ = &block;
      blocks_ = blocks;
      seats_ = threads - 1;
      finished_.store(0, std::memory_order_relaxed);
      call = std::uint32_t(calls_.load(std::memory_order_relaxed) + 1);
      claim_.store(std::uint64_t(call) << 32, std::memory_order_release);
      calls_.store(call, std::memory_order_release);
    }
    wake_.notify_all();
    runBlocks(call, block, blocks);
    awaitOrPark([&] { return finished_.load(std::memory_order_acquire) == blocks; }, done_);
    return true;
  }

  ~BlockPool() {
    {
      std::lock_guard<std::mutex> lock(m_);
      quit_ = true;
      calls_.fetch_add(1, std::memory_order_release);
    }
    wake_.notify_all();
    for (auto& t : workers_) t.join();
  }

 private:
  BlockPool() = default;
  static constexpr std::chrono::microseconds kSpin{200};

  /// Claims and runs blocks of call `call` until none is left (or a newer call began).
  void runBlocks(std::uint32_t call, const std::function<void(std::size_t)>& block,
                 std::size_t blocks) {
    std::uint64_t v = claim_.load(std::memory_order_acquire);
    for (;;) {
      if (std::uint32_t(v >> 32) != call || (v & 0xffffffffu) >= blocks) return;
      if (!claim_.compare_exchange_weak(v, v + 1, std::memory_order_acq_rel,
                                        std::memory_order_acquire))
        continue;
      block(std::size_t(v & 0xffffffffu));
      if (finished_.fetch_add(1, std::memory_order_acq_rel) + 1 == blocks) {
        std::lock_guard<std::mutex> lock(m_);
        done_.notify_one();
      }
      v = claim_.load(std::memory_order_acquire);
    }
  }

  /// A spin-wait hint to the core (no system call: on the project machine, a VM, a sched_yield
  /// took ~50 µs to come back).
  static void cpuRelax() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#elif defined(__aarch64__)
    asm volatile("yield");
#else
    std::this_thread::yield();
#endif
  }

  /// Waits until ready(): spinning for up to kSpin, then parked on `cv` (notified under m_).
  template <class Ready>
  void awaitOrPark(const Ready& ready, std::condition_variable& cv) {
    const auto until = std::chrono::steady_clock::now() + kSpin;
    for (unsigned n = 1; !ready(); ++n) {
      if (n % 64 != 0 || std::chrono::steady_clock::now() < until) {
        cpuRelax();
        continue;
      }
      std::unique_lock<std::mutex> lock(m_);
      cv.wait(lock, ready);
      return;
    }
  }

  void work() {
    std::uint32_t seen = 0;
    for (;;) {
      awaitOrPark([&] { return calls_.load(std::memory_order_acquire) != seen; }, wake_);
      const std::function<void(std::size_t)>* job;
      std::size_t blocks;
      {
        std::lock_guard<std::mutex> lock(m_);  // the current call, read consistently
        if (quit_) return;
        seen = calls_.load(std::memory_order_relaxed);
        job = job_;
        blocks = blocks_;
        if (seats_ == 0) continue;  // this call has the threads it asked for
        --seats_;
      }
      runBlocks(seen, *job, blocks);
    }
  }

  std::mutex use_;  // held for the whole of one call
  std::mutex m_;
  std::condition_variable wake_, done_;
  std::vector<std::thread> workers_;
  const std::function<void(std::size_t)>* job_ = nullptr;
  std::size_t blocks_ = 0;
  std::size_t seats_ = 0;                 // workers the latest call may still take (under m_)
  std::atomic<std::uint32_t> calls_{0};   // number of the latest call
  std::atomic<std::uint64_t> claim_{0};   // (call << 32) | next unclaimed block
  std::atomic<std::size_t> finished_{0};  // blocks of the latest call that have returned
  bool quit_ = false;
};

}  // namespace detail

/// The number of threads `threads` means: 0 = every core the machine reports (at least 1).
inline int resolveThreads(int threads) {
  if (threads > 0) return threads;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw > 0 ? int(hw) : 1;
}

/// Blocks of one parallelFor per thread, at most, unless the items are few (see parallelFor).
constexpr std::size_t kBlocksPerThread = 4;

/// Calls f(i) for every i in [0, n) on up to `threads` threads (0: all cores), one thread for at
/// least every `grain` items (fewer threads when n is small), in contiguous blocks; returns when
/// all calls have returned. An exception thrown by any f(i) is rethrown here (the one of the lowest
/// block), after every thread has finished. Which thread runs an item never changes what it
/// computes. Safe to call from several threads at once and from inside f.
template <class F>
void parallelFor(std::size_t n, int threads, F&& f, std::size_t grain = 1) {
  const std::size_t t = std::min<std::size_t>(std::size_t(resolveThreads(threads)),
                                              n / std::max<std::size_t>(grain, 1));
  if (t <= 1) {
    for (std::size_t i = 0; i < n; ++i) f(i);
    return;
  }
  // Once there are threads, kBlocksPerThread blocks a thread, claimed in turn: a thread held up
  // (by the OS, or by costlier items) leaves its share to the others. Up to twice that many items
  // (the ants of a colony iteration, 10 by default) are claimed one by one: blocks of one and of
  // two items left a thread idle for up to an item's time (about 2 ms of a 1e6-node colony run).
  const std::size_t blocks = n <= 2 * t * kBlocksPerThread ? n : t * kBlocksPerThread;
  std::vector<std::exception_ptr> errors(blocks);
  auto block = [&](std::size_t b) {
    const std::size_t lo = n * b / blocks, hi = n * (b + 1) / blocks;
    try {
      for (std::size_t i = lo; i < hi; ++i) f(i);
    } catch (...) {
      errors[b] = std::current_exception();
    }
  };
  const std::function<void(std::size_t)> job = block;
  if (!detail::BlockPool::instance().tryRun(blocks, t, job)) {  // busy: threads of our own
    std::atomic<std::size_t> next{0};
    auto claim = [&] {
      for (std::size_t b; (b = next.fetch_add(1)) < blocks;) block(b);
    };
    std::vector<std::thread> own;
    own.reserve(t - 1);
    for (std::size_t w = 1; w < t; ++w) own.emplace_back(claim);
    claim();
    for (auto& th : own) th.join();
  }
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace iaco3d
