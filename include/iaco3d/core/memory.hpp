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
#include <new>
#include <type_traits>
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
    const std::size_t rounded = (bytes + detail::kHugePage - 1) & ~(detail::kHugePage - 1);
    void* p = std::aligned_alloc(detail::kHugePage, rounded);
    if (!p) throw std::bad_alloc();
    adviseHugePages(p, rounded);
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < detail::kHugePage)
      std::allocator<T>().deallocate(p, n);
    else
      std::free(p);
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

/// For programs (not called by the library): makes the C library keep freed memory for the next
/// allocation instead of returning it to the system (glibc: blocks up to 32 MiB come from the
/// heap, and up to 256 MiB of free heap is kept). A process that plans again and again — the
/// CLI's runs, the ROS node's requests, the benchmarks — then reuses pages it has already
/// touched instead of faulting fresh ones in every run; the peak memory stays what one request
/// needs. iaco3d_plan, planner_node and the benchmarks call it first thing. Returns false where
/// it has no effect (not glibc).
inline bool keepFreedMemoryForReuse() {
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
