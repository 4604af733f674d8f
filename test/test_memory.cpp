// Memory kept between requests (core/memory.hpp): LargeAllocator's freed blocks are kept, already
// faulted in, only once a program asks for it (keepFreedMemoryForReuse), within a bound, and
// handed to later allocations whole, so that a repeated request faults in no fresh pages.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cstdint>
#include <cstdlib>
#include <thread>
#include <vector>

#include "iaco3d/core/memory.hpp"

namespace iaco3d::test {
namespace {

using detail::LargeBlockCache;
constexpr std::size_t kMiB = std::size_t(1) << 20;

void* block(std::size_t bytes) { return std::aligned_alloc(detail::kHugePage, bytes); }

long minorFaults() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_minflt;
}

TEST(Memory, FreedBlocksAreKeptOnlyWhenAskedFor) {
  LargeBlockCache cache;  // capacity 0, as the process's cache starts
  void* p = block(4 * kMiB);
  EXPECT_FALSE(cache.give(p, 4 * kMiB)) << "a library keeps no memory its caller did not ask for";
  EXPECT_EQ(cache.heldBytes(), 0u);
  cache.setCapacity(8 * kMiB);
  ASSERT_TRUE(cache.give(p, 4 * kMiB));
  EXPECT_EQ(cache.heldBytes(), 4 * kMiB);
  EXPECT_EQ(cache.take(8 * kMiB), nullptr) << "no kept block holds 8 MiB";
  EXPECT_EQ(cache.take(4 * kMiB), p) << "the kept block goes to the next allocation it holds";
  EXPECT_EQ(cache.take(4 * kMiB), nullptr) << "a block is handed out once";
  EXPECT_EQ(cache.heldBytes(), 0u);
  std::free(p);
}

TEST(Memory, KeptBlocksGoToTheSmallestFitAndTheOldestLeaveFirst) {
  LargeBlockCache cache;
  cache.setCapacity(10 * kMiB);
  void* a = block(6 * kMiB);
  void* b = block(4 * kMiB);
  ASSERT_TRUE(cache.give(a, 6 * kMiB));
  ASSERT_TRUE(cache.give(b, 4 * kMiB));
  EXPECT_EQ(cache.take(2 * kMiB), b) << "best fit: the 4 MiB block, not the 6 MiB one";
  // Given back with the size it was taken for, it is kept with its true size.
  ASSERT_TRUE(cache.give(b, 2 * kMiB));
  EXPECT_EQ(cache.heldBytes(), 10 * kMiB);
  void* c = block(4 * kMiB);
  ASSERT_TRUE(cache.give(c, 4 * kMiB));  // over the capacity: the oldest, a, is freed
  EXPECT_EQ(cache.heldBytes(), 8 * kMiB);
  EXPECT_EQ(cache.take(6 * kMiB), nullptr) << "the oldest block left first";
  void* big = block(12 * kMiB);
  EXPECT_FALSE(cache.give(big, 12 * kMiB)) << "a block larger than the capacity is not kept";
  std::free(big);
  cache.setCapacity(0);  // frees every kept block
  EXPECT_EQ(cache.heldBytes(), 0u);
}

TEST(Memory, ARepeatedLargeArrayReusesTheFaultedInBlockOfTheOneBefore) {
  keepFreedMemoryForReuse();
  // A request's large arrays, then, before the next request, the small allocations a program
  // makes between requests (messages, strings, results). From the C library's free lists those
  // are carved out of the freed large block, and the next large array must fault in fresh pages.
  constexpr std::size_t kDoubles = 64 * kMiB / sizeof(double);  // 64 MiB, within the bound
  const void* first = nullptr;
  long firstFaults = 0, againFaults = 0;
  {
    const long f0 = minorFaults();
    LargeVector<double> v(kDoubles, 1.0);  // written: every page faulted in
    firstFaults = minorFaults() - f0;
    first = v.data();
  }
  EXPECT_GE(LargeBlockCache::instance().heldBytes(), 64 * kMiB);
  std::vector<std::vector<char>> between;
  for (int n = 0; n < 64; ++n) between.emplace_back(200 * 1024, char(n));
  {
    const long f0 = minorFaults();
    LargeVector<double> v(kDoubles, 2.0);
    againFaults = minorFaults() - f0;
    EXPECT_EQ(static_cast<const void*>(v.data()), first) << "the freed block is handed out again";
  }
  EXPECT_GT(firstFaults, 0);
  EXPECT_LT(againFaults, firstFaults / 4 + 1)
      << "first " << firstFaults << ", again " << againFaults;
  EXPECT_LE(LargeBlockCache::instance().heldBytes(), std::size_t(256) * kMiB);
}

TEST(Memory, ThreadsAllocatingAtOnceNeverShareABlock) {
  keepFreedMemoryForReuse();
  constexpr int kThreads = 4, kRounds = 60;
  std::vector<int> bad(kThreads, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([t, &bad] {
      for (int r = 0; r < kRounds; ++r) {
        const std::size_t n = (2 + std::size_t((t + r) % 3)) * kMiB;  // 2, 3 or 4 MiB
        LargeVector<std::uint8_t> v(n, std::uint8_t(t + 1));
        for (std::size_t i = 0; i < n; i += 4096) bad[t] += v[i] != std::uint8_t(t + 1);
      }
    });
  for (auto& th : threads) th.join();
  for (int t = 0; t < kThreads; ++t) EXPECT_EQ(bad[t], 0) << "thread " << t;
}

}  // namespace
}  // namespace iaco3d::test
