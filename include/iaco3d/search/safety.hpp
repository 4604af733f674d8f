// iaco3d — the safety grade S of eq. 3 for every node at once, through a 3D summed-volume table.
// Every map source (bathymetry, OctoMap) goes through this one definition.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "iaco3d/core/memory.hpp"
#include "iaco3d/core/parallel.hpp"
#include "iaco3d/core/termination.hpp"
#include "iaco3d/search/lattice.hpp"

namespace iaco3d {

/// Inclusive prefix sums of a feasibility tensor: box counts in O(1) (8 look-ups). The sums are
/// held modulo 2^32 (4 B a node): every box count is below 2^32 (the lattice bound), and
/// unsigned arithmetic is exact modulo 2^32, so the differences of eq. 3's counts stay exact.
///
/// Built as three one-dimensional prefix sums (along i, then j, then k), each pass in parallel
/// over the lines it sums; the sums are exact integers, so the table is the same for any
/// thread count and any order. With `poll`, polled once per slice and once per row: once it has
/// fired the table is unfinished (the caller drops it).
class SummedVolumeTable {
 public:
  explicit SummedVolumeTable(const FeasibilityTensor& f, int threads = 1,
                             SharedPoll* poll = nullptr)
      : nx_(int(f.dimension(0))), ny_(int(f.dimension(1))), nz_(int(f.dimension(2))) {
    const std::size_t rx = std::size_t(nx_) + 1, slice = rx * (std::size_t(ny_) + 1);
    sum_.resize(slice * (std::size_t(nz_) + 1));  // every entry is written below
    std::fill(sum_.begin(), sum_.begin() + std::ptrdiff_t(slice), 0u);  // the k = 0 face
    // Along i then j, slice by slice (the slices are independent): row j + 1 of slice k + 1
    // holds the sums over i' <= i of f(i', j, k), then adds the row before it.
    const std::size_t grain = std::max<std::size_t>(1, 65536 / slice);  // slices worth a thread
    parallelFor(
        std::size_t(nz_), threads,
        [&](std::size_t k) {
          if (poll && (*poll)()) return;
          std::uint32_t* s = &sum_[(k + 1) * slice];
          std::fill(s, s + rx, 0u);  // the j = 0 face
          for (int j = 0; j < ny_; ++j) {
            std::uint32_t* row = s + std::size_t(j + 1) * rx;
            const std::uint32_t* before = row - rx;
            std::uint32_t run = 0;
            row[0] = 0;  // the i = 0 face
            for (int i = 0; i < nx_; ++i) {
              run += f(i, j, int(k)) ? 1u : 0u;
              row[i + 1] = run + before[i + 1];
            }
          }
        },
        grain);
    // Along k: each slice adds the one below it, the rows of a slice in parallel blocks.
    const std::size_t rows = std::size_t(ny_) + 1;
    const std::size_t rowGrain = std::max<std::size_t>(1, 65536 / (rx * std::size_t(nz_ + 1)));
    parallelFor(
        rows, threads,
        [&](std::size_t j) {
          if (poll && (*poll)()) return;
          for (int k = 1; k <= nz_; ++k) {
            std::uint32_t* row = &sum_[std::size_t(k) * slice + j * rx];
            const std::uint32_t* below = row - slice;
            for (std::size_t i = 0; i < rx; ++i) row[i] += below[i];
          }
        },
        rowGrain);
  }

  /// Number of feasible nodes in the box [lo, hi] (inclusive), clipped to the lattice.
  /// Returns the count and, through `volume`, the number of nodes in the clipped box.
  long long count(Index3 lo, Index3 hi, long long* volume = nullptr) const {
    lo = lo.max(0);
    hi = hi.min(Index3(nx_ - 1, ny_ - 1, nz_ - 1));
    if ((hi < lo).any()) {
      if (volume) *volume = 0;
      return 0;
    }
    if (volume)
      *volume = (long long)(hi[0] - lo[0] + 1) * (hi[1] - lo[1] + 1) * (hi[2] - lo[2] + 1);
    const int x0 = lo[0], y0 = lo[1], z0 = lo[2], x1 = hi[0] + 1, y1 = hi[1] + 1, z1 = hi[2] + 1;
    const std::uint32_t c = get(x1, y1, z1) - get(x0, y1, z1) - get(x1, y0, z1) - get(x1, y1, z0) +
                            get(x0, y0, z1) + get(x0, y1, z0) + get(x1, y0, z0) - get(x0, y0, z0);
    return (long long)c;
  }

 private:
  static_assert(LatticeGeometry::kMaxNodes < (1LL << 32), "box counts must fit 32 bits");
  std::uint32_t& at(int i, int j, int k) {
    return sum_[(std::size_t(k) * (ny_ + 1) + j) * (nx_ + 1) + i];
  }
  std::uint32_t get(int i, int j, int k) const {
    return sum_[(std::size_t(k) * (ny_ + 1) + j) * (nx_ + 1) + i];
  }
  int nx_, ny_, nz_;
  LargeVector<std::uint32_t> sum_;
};

/// The visual domain of Definition 1 for the safety grade: `lookahead` planes ahead of the node
/// along the direction of travel, ±`lateral` across it and ±`vertical` in depth.
struct VisualDomain {
  Axis axis = Axis::kX;
  int sign = +1;  ///< +1: travel towards increasing index along the main axis
  int lookahead = 1;
  int lateral = 2;
  int vertical = 2;
};

/// Eq. 3 for every node: S = (Num − UNum) / Num, read as the feasible fraction of the node's
/// visual domain (Num = all nodes of the domain clipped to the lattice, UNum = its infeasible
/// ones; the literal "Num = feasible nodes" would make S negative). S = 0 for an infeasible node
/// ("0 if the points cannot choose"); S = 1 where the domain lies wholly outside the lattice.
/// O(N) whatever the size of the domain; depth levels in parallel on `threads` threads (0: all
/// cores), each writing only its own level, so S does not depend on the thread count. With
/// `poll`, polled once per row of a level (and by the table): once it has fired the grade is
/// unfinished (the caller drops it).
inline FieldTensor safetyGrade(const FeasibilityTensor& f, const VisualDomain& d, int threads = 1,
                               SharedPoll* poll = nullptr) {
  const SummedVolumeTable svt(f, threads, poll);
  if (poll && poll->fired()) return FieldTensor();
  const int nx = int(f.dimension(0)), ny = int(f.dimension(1)), nz = int(f.dimension(2));
  FieldTensor s(nx, ny, nz);
  adviseHugePages(s.data(), std::size_t(s.size()) * sizeof(float));
  const int a = d.axis == Axis::kX ? 0 : 1;  // main axis
  const int l = 1 - a;                       // lateral axis
  const std::size_t grain = std::max<std::size_t>(1, 50000 / (std::size_t(nx) * ny));  // nodes
  parallelFor(
      std::size_t(nz), threads,
      [&](std::size_t kk) {
        const int k = int(kk);
        for (int j = 0; j < ny; ++j) {
          if (poll && (*poll)()) return;
          for (int i = 0; i < nx; ++i) {
            if (!f(i, j, k)) {
              s(i, j, k) = 0.f;
              continue;
            }
            const Index3 n(i, j, k);
            Index3 lo = n, hi = n;
            const int m0 = n[a] + d.sign, m1 = n[a] + d.sign * d.lookahead;
            lo[a] = std::min(m0, m1);
            hi[a] = std::max(m0, m1);
            lo[l] = n[l] - d.lateral;
            hi[l] = n[l] + d.lateral;
            lo[2] = k - d.vertical;
            hi[2] = k + d.vertical;
            long long vol = 0;
            const long long num = svt.count(lo, hi, &vol);
            s(i, j, k) = vol == 0 ? 1.f : float(double(num) / double(vol));
          }
        }
      },
      grain);
  return s;
}

}  // namespace iaco3d
