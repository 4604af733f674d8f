// Timing and memory probes shared by the scale benchmarks (bench_scale, bench_octoscale).
#pragma once

#include <sys/resource.h>

#include <chrono>
#include <ctime>

namespace iaco3d::bench {

/// Wall-clock seconds f() takes.
template <class F>
double seconds(F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// CPU seconds (user + system) of every thread of the process so far.
inline double cpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

/// Peak resident set size of the process so far [MiB].
inline double peakRssMiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

}  // namespace iaco3d::bench
