// The summed-volume safety grade S (eq. 3) against brute-force counting of Definition 1's visual
// domain, on random feasibility tensors of several shapes, both axes, both signs, lookahead > 1.
#include <gtest/gtest.h>

#include <string>

#include "fixtures.hpp"

namespace iaco3d::test {
namespace {

/// S at one node by enumerating its visual domain (Definition 1) node by node.
float bruteSafety(const FeasibilityTensor& f, const VisualDomain& d, int i, int j, int k) {
  if (!f(i, j, k)) return 0.f;
  const int shape[3] = {int(f.dimension(0)), int(f.dimension(1)), int(f.dimension(2))};
  const int a = d.axis == Axis::kX ? 0 : 1, l = 1 - a;
  const int n[3] = {i, j, k};
  long long all = 0, feasible = 0;
  for (int s = 1; s <= d.lookahead; ++s)
    for (int u = -d.lateral; u <= d.lateral; ++u)
      for (int v = -d.vertical; v <= d.vertical; ++v) {
        int m[3] = {n[0], n[1], n[2]};
        m[a] += d.sign * s;
        m[l] += u;
        m[2] += v;
        bool inside = true;
        for (int c = 0; c < 3; ++c) inside = inside && m[c] >= 0 && m[c] < shape[c];
        if (!inside) continue;
        ++all;
        feasible += f(m[0], m[1], m[2]) != 0;
      }
  return all == 0 ? 1.f : float(double(feasible) / double(all));
}

TEST(SafetyGrade, MatchesBruteForceOnRandomTensors) {
  const std::vector<Index3> shapes{{1, 1, 1}, {5, 4, 3}, {7, 2, 6},
                                   {3, 9, 4}, {6, 6, 1}, {2, 3, 8}};
  std::uint64_t seed = 1;
  int checked = 0;
  for (const Index3& shape : shapes)
    for (const double density : {0.3, 0.8}) {
      const FeasibilityTensor f = randomFeasibility(shape, density, seed++);
      for (const Axis axis : {Axis::kX, Axis::kY})
        for (const int sign : {+1, -1})
          for (const int lookahead : {1, 2, 4})
            for (const int lateral : {0, 1, 3})
              for (const int vertical : {0, 2}) {
                const VisualDomain d{axis, sign, lookahead, lateral, vertical};
                const FieldTensor s = safetyGrade(f, d);
                ASSERT_EQ(s.dimension(0), shape[0]);
                ASSERT_EQ(s.dimension(1), shape[1]);
                ASSERT_EQ(s.dimension(2), shape[2]);
                for (int k = 0; k < shape[2]; ++k)
                  for (int j = 0; j < shape[1]; ++j)
                    for (int i = 0; i < shape[0]; ++i) {
                      ASSERT_FLOAT_EQ(s(i, j, k), bruteSafety(f, d, i, j, k))
                          << "shape " << detail::str(shape) << " node (" << i << ", " << j << ", "
                          << k << ") axis " << int(axis) << " sign " << sign << " lookahead "
                          << lookahead << " lateral " << lateral << " vertical " << vertical;
                      ++checked;
                    }
              }
    }
  EXPECT_GT(checked, 10000);
}

TEST(SafetyGrade, IsAFractionAndZeroExactlyOnInfeasibleNodes) {
  const FeasibilityTensor f = randomFeasibility(Index3(6, 5, 4), 0.6, 99);
  const FieldTensor s = safetyGrade(f, VisualDomain{Axis::kY, -1, 3, 2, 1});
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 6; ++i) {
        EXPECT_GE(s(i, j, k), 0.f);
        EXPECT_LE(s(i, j, k), 1.f);
        if (!f(i, j, k)) {
          EXPECT_EQ(s(i, j, k), 0.f);
        }
      }
}

TEST(SummedVolumeTable, BoxCountsMatchBruteForceIncludingClippedBoxes) {
  // The small shape is built on one thread; the large one has slices and rows enough for
  // several blocks of each pass, so the parallel passes are checked too.
  for (const Index3& shape : {Index3(7, 5, 4), Index3(300, 251, 6)})
    for (int threads : {1, 2, 3}) {
      SCOPED_TRACE(detail::str(shape) + ", " + std::to_string(threads) + " threads");
      const FeasibilityTensor f = randomFeasibility(shape, 0.5, 7);
      const SummedVolumeTable svt(f, threads);
      const int boxes = shape[0] < 100 ? 2000 : 300;  // brute force costs the box's volume
      for (int t = 0; t < boxes; ++t) {
        Index3 lo, hi;
        for (int c = 0; c < 3; ++c) {
          lo[c] = int(unit(4 * t + c) * (shape[c] + 4)) - 2;  // may stick out on either side
          hi[c] = lo[c] + int(unit(4 * t + c + 1000000) * (shape[c] + 2)) - 1;  // may be empty
        }
        long long count = 0, volume = 0;
        for (int k = std::max(lo[2], 0); k <= std::min(hi[2], shape[2] - 1); ++k)
          for (int j = std::max(lo[1], 0); j <= std::min(hi[1], shape[1] - 1); ++j)
            for (int i = std::max(lo[0], 0); i <= std::min(hi[0], shape[0] - 1); ++i) {
              ++volume;
              count += f(i, j, k) != 0;
            }
        long long v = -1;
        ASSERT_EQ(svt.count(lo, hi, &v), count) << detail::str(lo) << " .. " << detail::str(hi);
        ASSERT_EQ(v, volume) << detail::str(lo) << " .. " << detail::str(hi);
      }
    }
}

}  // namespace
}  // namespace iaco3d::test
