// Timing, memory and core-speed probes shared by the benchmarks (bench_core, bench_scale,
// bench_octoscale).
#pragma once

#include <sched.h>
#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <random>
#include <thread>
#include <vector>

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

/// Page faults of the process so far that found the page in no file (fresh memory included).
inline long minorFaults() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_minflt;
}

/// Peak resident set size of the process so far [MiB].
inline double peakRssMiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

/// Pins the calling thread to `cpu`; `before` (when given) receives the affinity it had. False
/// when cpu < 0 or the system refuses.
inline bool pinTo(int cpu, cpu_set_t* before = nullptr) {
  if (cpu < 0 || (before && sched_getaffinity(0, sizeof *before, before) != 0)) return false;
  cpu_set_t one;
  CPU_ZERO(&one);
  CPU_SET(cpu, &one);
  return sched_setaffinity(0, sizeof one, &one) == 0;
}

/// Runs f() with the calling thread pinned to `cpu` (unpinned when cpu < 0 or pinning fails).
template <class F>
auto pinnedTo(int cpu, F&& f) {
  cpu_set_t before;
  const bool pinned = pinTo(cpu, &before);
  auto r = f();
  if (pinned) sched_setaffinity(0, sizeof before, &before);
  return r;
}

/// Seconds a fixed compute loop (random draws and exp, no memory traffic) takes with the calling
/// thread pinned to CPU `cpu`, or -1 when it cannot be pinned. On a shared VM one core can run
/// tens of percent slower than the other for minutes, which bounds what a second thread can gain.
inline double coreLoopSeconds(int cpu) {
  cpu_set_t before;
  if (!pinTo(cpu, &before)) return -1;
  std::mt19937_64 gen(1);
  volatile double sink = 0;
  const double t = seconds([&] {
    double s = 0;
    for (int i = 0; i < 4000000; ++i) s += std::exp(-double(gen() >> 11) * 0x1.0p-53);
    sink = s;
  });
  (void)sink;
  sched_setaffinity(0, sizeof before, &before);
  return t;
}

/// The loop's best time on each of the first two CPUs the process may use, three tries each in
/// turn, and the faster CPU; times -1 without two usable CPUs.
struct CoreTimes {
  double fast = -1, slow = -1;
  int fastCpu = -1;
};
inline CoreTimes coreLoopTimes() {
  cpu_set_t mine;
  if (sched_getaffinity(0, sizeof mine, &mine) != 0) return {};
  std::vector<int> cpus;
  for (int c = 0; c < CPU_SETSIZE && cpus.size() < 2; ++c)
    if (CPU_ISSET(c, &mine)) cpus.push_back(c);
  if (cpus.size() < 2) return {};
  double best[2] = {1e300, 1e300};
  for (int rep = 0; rep < 3; ++rep)
    for (int k = 0; k < 2; ++k) {
      const double t = coreLoopSeconds(cpus[std::size_t(k)]);
      if (t < 0) return {};
      best[k] = std::min(best[k], t);
    }
  const int f = best[0] <= best[1] ? 0 : 1;
  return {best[f], best[1 - f], cpus[std::size_t(f)]};
}

/// What a second core adds to memory-bound work at the time: a loop that streams through a
/// 128 MiB array and one that reads 8 B at random places of it (each read's address depends on
/// the one before, as in a graph walk), each timed alone on the faster CPU and then twice at once,
/// one copy pinned to each CPU; a gain is 2 × (time alone) / (time of the pair), 2 at best, and
/// the compute loop above reaches it when the cores are equal. -1 without two usable CPUs.
struct MemoryGains {
  double stream = -1, random = -1;
};
inline MemoryGains memoryGains(const CoreTimes& cores) {
  if (cores.fastCpu < 0) return {};
  cpu_set_t mine;
  if (sched_getaffinity(0, sizeof mine, &mine) != 0) return {};
  int other = -1;
  for (int c = 0; c < CPU_SETSIZE && other < 0; ++c)
    if (CPU_ISSET(c, &mine) && c != cores.fastCpu) other = c;
  if (other < 0) return {};
  const std::size_t n = (std::size_t(128) << 20) / sizeof(std::uint64_t);
  std::vector<std::uint64_t> data(n);
  std::mt19937_64 gen(7);
  for (auto& x : data) x = gen();
  std::atomic<std::uint64_t> sink{0};
  auto streamLoop = [&] {
    std::uint64_t s = 0;
    for (int rep = 0; rep < 8; ++rep)
      for (std::size_t i = 0; i < n; ++i) s += data[i];
    sink += s;
  };
  auto randomLoop = [&] {
    std::uint64_t at = 0;
    for (int i = 0; i < 1000000; ++i) at = data[(at + std::uint64_t(i)) % n];
    sink += at;
  };
  auto alone = [&](auto& loop) { return pinnedTo(cores.fastCpu, [&] { return seconds(loop); }); };
  auto pair = [&](auto& loop) {
    return seconds([&] {
      std::thread second([&] {
        pinnedTo(other, [&] {
          loop();
          return 0;
        });
      });
      pinnedTo(cores.fastCpu, [&] {
        loop();
        return 0;
      });
      second.join();
    });
  };
  auto gain = [&](auto& loop) {
    double one = 1e300, two = 1e300;
    for (int rep = 0; rep < 3; ++rep)
      one = std::min(one, alone(loop)), two = std::min(two, pair(loop));
    return 2 * one / two;
  };
  return {gain(streamLoop), gain(randomLoop)};
}

}  // namespace iaco3d::bench
