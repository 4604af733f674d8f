// iaco3d — the one parallel primitive of the core: a static-block parallel for over std::thread.
//
// Work item i always runs the same code on the same data whatever the thread count, and writes
// only its own output slot, so results are bit-for-bit identical for any `threads` (the
// determinism rule of the project). No thread pool: a request spawns at most `threads - 1`
// threads per call, which costs ~20 µs on an idle machine but up to a scheduler time slice when
// the cores are busy, so a call states its grain (the fewest items worth a thread of their own)
// and small inputs run on the calling thread.
#pragma once

#include <algorithm>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace iaco3d {

/// The number of threads `threads` means: 0 = every core the machine reports (at least 1).
inline int resolveThreads(int threads) {
  if (threads > 0) return threads;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw > 0 ? int(hw) : 1;
}

/// Calls f(i) for every i in [0, n) on up to `threads` threads (0: all cores), in contiguous
/// blocks of at least `grain` items (fewer threads when n is small); returns when all calls have
/// returned. An exception thrown by any f(i) is rethrown here (the one of the lowest block),
/// after every thread has finished. Which thread runs an item never changes what it computes.
template <class F>
void parallelFor(std::size_t n, int threads, F&& f, std::size_t grain = 1) {
  const std::size_t blocks = n / std::max<std::size_t>(grain, 1);
  const std::size_t t = std::min<std::size_t>(std::size_t(resolveThreads(threads)), blocks);
  if (t <= 1) {
    for (std::size_t i = 0; i < n; ++i) f(i);
    return;
  }
  std::vector<std::exception_ptr> errors(t);
  auto block = [&](std::size_t b) {
    const std::size_t lo = n * b / t, hi = n * (b + 1) / t;
    try {
      for (std::size_t i = lo; i < hi; ++i) f(i);
    } catch (...) {
      errors[b] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(t - 1);
  for (std::size_t b = 1; b < t; ++b) pool.emplace_back(block, b);
  block(0);
  for (auto& th : pool) th.join();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace iaco3d
