// iaco3d — large arrays on huge pages where the system offers them.
//
// A 1e6-node request fills about 50 MB of fresh arrays (graph, safety grade, distances). On
// 4 KiB pages each first touch is a page fault; on the project machine (a VM) a fault costs a
// few µs, which made the faults a fifth of a request's time and a part that does not run in
// parallel (docs/performance.md). Linux backs a range with 2 MiB pages on first touch when it
// is advised so (madvise MADV_HUGEPAGE; the default "madvise" mode of transparent_hugepage).
// LargeAllocator asks for that on every allocation of at least 2 MiB; smaller ones, other
// systems and a refused advice fall back to the ordinary allocator or ordinary pages. Only where
// memory comes from, never what it holds, so no result depends on it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <new>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif
#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace iaco3d {

namespace detail {
constexpr std::size_t kHugePage = std::size_t(2) << 20;  // 2 MiB, the x86-64 / arm64 huge page

/// `bytes` rounded up to whole huge pages: the size of every block LargeAllocator allocates.
constexpr std::size_t wholeHugePages(std::size_t bytes) {
  return (bytes + kHugePage - 1) & ~(kHugePage - 1);
}

/// Freed blocks of LargeAllocator kept, already faulted in, for the next allocations of the
/// process, once a program asks for it (keepFreedMemoryForReuse; capacity 0, keeping nothing, by
/// default: a library keeps no memory its caller did not ask it to keep). On the project machine
/// (a VM) a fresh 2 MiB page took 2–3 ms of system time to fault in (getrusage around repeated
/// 1e6-node requests, 2026-12-21), and the C library's free lists, which hand freed blocks out
/// again in pieces to smaller allocations, made repeated requests still fault in up to a dozen
/// fresh huge pages each (docs/performance.md lists the faults of the benchmark's requests). A kept
/// block goes to the next allocation it holds, the smallest such one (best fit); at most `capacity`
/// bytes are kept, the oldest blocks going back to the C library first. Thread-safe (one lock; a
/// request makes a few dozen large allocations).
class LargeBlockCache {
 public:
  /// The process's cache, which LargeAllocator uses; never destroyed, so that arrays freed
  /// during the exit of the process still find it.
  static LargeBlockCache& instance() {
    static LargeBlockCache* cache = new LargeBlockCache;
    return *cache;
  }
  /// Keeps at most `bytes` of freed blocks from now on (0: none); frees the oldest beyond it.
  void setCapacity(std::size_t bytes) {
    const std::lock_guard<std::mutex> lock(mutex_);
    capacity_ = bytes;
    shrinkTo(capacity_);
  }
  /// A kept block of at least `bytes` (the smallest one), taken out of the cache; or nullptr.
  void* take(std::size_t bytes) {
    const std::lock_guard<std::mutex> lock(mutex_);
    std::size_t best = kept_.size();
    for (std::size_t b = 0; b < kept_.size(); ++b)
      if (kept_[b].bytes >= bytes && (best == kept_.size() || kept_[b].bytes < kept_[best].bytes))
        best = b;
    if (best == kept_.size()) return nullptr;
    const Block block = kept_[best];
    kept_.erase(kept_.begin() + std::ptrdiff_t(best));
    held_ -= block.bytes;
    if (block.bytes != bytes) lent_[block.p] = block.bytes;  // its true size, for give()
    return block.p;
  }
  /// Keeps a freed block of `bytes` from std::aligned_alloc (or from take(), then with the size it
  /// was taken for); returns false when it is not kept: the caller then frees it.
  bool give(void* p, std::size_t bytes) noexcept {
    try {
      const std::lock_guard<std::mutex> lock(mutex_);
      const auto lent = lent_.find(p);
      if (lent != lent_.end()) bytes = lent->second, lent_.erase(lent);
      if (bytes > capacity_) return false;
      shrinkTo(capacity_ - bytes);
      kept_.push_back(Block{p, bytes});
      held_ += bytes;
      return true;
    } catch (...) {  // no memory for the list, or no lock: the block is simply not kept
      return false;
    }
  }
  /// Bytes of the blocks kept now.
  std::size_t heldBytes() {
    const std::lock_guard<std::mutex> lock(mutex_);
    return held_;
  }
  LargeBlockCache() = default;
  LargeBlockCache(const LargeBlockCache&) = delete;
  LargeBlockCache& operator=(const LargeBlockCache&) = delete;
  ~LargeBlockCache() { shrinkTo(0); }

 private:
  struct Block {
    void* p;
    std::size_t bytes;
  };
  void shrinkTo(std::size_t bytes) {  // frees the oldest kept blocks until at most `bytes` are kept
    while (held_ > bytes && !kept_.empty()) {
      held_ -= kept_.front().bytes;
      std::free(kept_.front().p);
      kept_.erase(kept_.begin());
    }
  }
  std::mutex mutex_;
  std::vector<Block> kept_;                      // oldest first
  std::unordered_map<void*, std::size_t> lent_;  // taken blocks larger than asked: true sizes
  std::size_t capacity_ = 0, held_ = 0;
};
}  // namespace detail

/// Advises the kernel to back the whole 2 MiB pages inside [p, p + bytes) with huge pages on
/// first touch (call it before the memory is written). No effect elsewhere than on Linux.
inline void adviseHugePages(void* p, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  const auto lo =
      (reinterpret_cast<std::uintptr_t>(p) + detail::kHugePage - 1) & ~(detail::kHugePage - 1);
  const auto hi = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(detail::kHugePage - 1);
  if (hi > lo) (void)madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);
#else
  (void)p;
  (void)bytes;
#endif
}

/// std::allocator, except that a block of 2 MiB or more is 2 MiB-aligned and advised for huge
/// pages (adviseHugePages), and that an element made without a value is default-initialised:
/// `resize(n)` leaves new ints and doubles unwritten, for arrays a parallel pass fills (their
/// first touch then happens on every thread). `LargeVector<T>(n, value)` and `assign` still
/// write the value.
template <class T>
struct LargeAllocator {
  using value_type = T;
  LargeAllocator() = default;
  template <class U>
  LargeAllocator(const LargeAllocator<U>&) noexcept {}
  template <class U>
  struct rebind {
    using other = LargeAllocator<U>;
  };

  template <class U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible<U>::value) {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }

  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (n > std::size_t(-1) / sizeof(T)) throw std::bad_array_new_length();
    if (bytes < detail::kHugePage) return std::allocator<T>().allocate(n);
    const std::size_t rounded = detail::wholeHugePages(bytes);
    if (void* kept = detail::LargeBlockCache::instance().take(rounded))
      return static_cast<T*>(kept);
    void* p = std::aligned_alloc(detail::kHugePage, rounded);
    if (!p) throw std::bad_alloc();
    adviseHugePages(p, rounded);
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < detail::kHugePage) return std::allocator<T>().deallocate(p, n);
    if (!detail::LargeBlockCache::instance().give(p, detail::wholeHugePages(bytes))) std::free(p);
  }
  template <class U>
  bool operator==(const LargeAllocator<U>&) const noexcept {
    return true;
  }
  template <class U>
  bool operator!=(const LargeAllocator<U>&) const noexcept {
    return false;
  }
};

/// For programs (not called by the library): keeps freed memory for the next allocation instead
/// of returning it to the system: the C library's (glibc: blocks up to 32 MiB come from the heap,
/// and up to 256 MiB of free heap is kept) and LargeAllocator's blocks (up to 256 MiB of them,
/// whole, in detail::LargeBlockCache). A process that plans again and again — the
/// CLI's runs, the ROS node's requests, the benchmarks — then reuses pages it has already
/// touched instead of faulting fresh ones in every run; what is kept between runs is bounded
/// (256 MiB each), so the peak memory is at most that much above what one run needs. iaco3d_plan,
/// planner_node and the benchmarks call it first thing. Returns false where the C library part has
/// no effect (not glibc).
inline bool keepFreedMemoryForReuse() {
  constexpr std::size_t kKeptLargeBlocks = std::size_t(256) << 20;
  detail::LargeBlockCache::instance().setCapacity(kKeptLargeBlocks);
#if defined(__GLIBC__)
  return mallopt(M_MMAP_THRESHOLD, 32 << 20) == 1 && mallopt(M_TRIM_THRESHOLD, 256 << 20) == 1;
#else
  return false;
#endif
}

/// A std::vector whose large buffers come on huge pages (LargeAllocator).
template <class T>
using LargeVector = std::vector<T, LargeAllocator<T>>;

}  // namespace iaco3d
