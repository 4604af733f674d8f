// iaco3d — the shortest chain over mutually visible points (the shortcut step of the
// refinement), and the polyline helpers around it.
//
// The chain is a DP over the visibility DAG of points listed in station order (a station is the
// input point a candidate stands for). A link joins points at most `window` stations apart, so a
// DP costs O(points · window) candidate links, and each point's candidates are tried cheapest
// first until one is visible: its best predecessor. Longer shortcuts come from running the DP
// again over the chain's own vertices (coarsen(), in taut.hpp), each of which then stands for a
// longer stretch of the path — near-linear time in the path's length instead of a rescan of the
// whole path per point.
//
// Core header: standard library and Eigen only.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <utility>
#include <vector>

#include "iaco3d/core/types.hpp"

namespace iaco3d {
namespace detail {

/// Look-ahead of the shortcut DP [stations]: a link spans at most this many stations. On the
/// paper's lattices (21 planes) every link is allowed, as in a full visibility graph.
constexpr int kShortcutStations = 32;

/// Shortest chain pts[0] → pts.back() over forward links i → j (station[i] < station[j] <=
/// station[i] + window) that `valid(i, j)` accepts; empty when there is none. Ties go to the
/// smaller i, so the chain is the same on every run.
template <class Valid>
std::vector<int> shortestVisibleChain(const std::vector<Vec3>& pts, const std::vector<int>& station,
                                      Valid&& valid, int window = kShortcutStations) {
  const int m = int(pts.size());
  std::vector<double> d(m, std::numeric_limits<double>::infinity());
  std::vector<int> pred(m, -1);
  d[0] = 0;
  std::vector<std::pair<double, int>> cand;
  const auto cheapestFirst = std::greater<std::pair<double, int>>();
  int lo = 0;  // first point within the window of j (stations never decrease)
  for (int j = 1; j < m; ++j) {
    while (station[lo] < station[j] - window) ++lo;
    cand.clear();
    for (int i = lo; i < j && station[i] < station[j]; ++i)
      if (std::isfinite(d[i])) cand.emplace_back(d[i] + (pts[j] - pts[i]).norm(), i);
    std::make_heap(cand.begin(), cand.end(), cheapestFirst);
    for (auto end = cand.end(); end != cand.begin(); --end) {
      std::pop_heap(cand.begin(), end, cheapestFirst);
      const auto [cost, i] = *(end - 1);
      if (!valid(i, j)) continue;
      d[j] = cost;
      pred[j] = i;
      break;
    }
  }
  std::vector<int> chain;
  if (!std::isfinite(d[m - 1])) return chain;
  for (int j = m - 1; j >= 0; j = pred[j]) chain.push_back(j);
  std::reverse(chain.begin(), chain.end());
  return chain;
}

/// Every segment split into `parts` equal pieces.
inline std::vector<Vec3> subdivide(const std::vector<Vec3>& p, int parts) {
  std::vector<Vec3> out{p.front()};
  for (std::size_t n = 1; n < p.size(); ++n) {
    for (int k = 1; k < parts; ++k)
      out.push_back(p[n - 1] + (p[n] - p[n - 1]) * (double(k) / parts));
    out.push_back(p[n]);
  }
  return out;
}

/// The polyline without the vertices that lie on the straight line between their neighbours
/// (within `tol` metres) and whose merged segment `valid` accepts.
template <class Valid>
std::vector<Vec3> dropCollinear(const std::vector<Vec3>& p, Valid&& valid, double tol = 1e-6) {
  if (p.size() < 3) return p;
  std::vector<Vec3> out{p.front()};
  for (std::size_t n = 1; n + 1 < p.size(); ++n) {
    const Vec3 a = out.back();  // a copy: out grows below
    const Vec3& b = p[n + 1];
    const Vec3 d = b - a;
    const double L2 = d.squaredNorm();
    bool onLine = false;
    if (L2 > 0) {
      const double t = (p[n] - a).dot(d) / L2;
      onLine = t > 0 && t < 1 && (a + t * d - p[n]).norm() <= tol;
    }
    // Nearly collinear is not exactly collinear: the merged segment is checked too.
    if (!onLine || !valid(a, b)) out.push_back(p[n]);
  }
  out.push_back(p.back());
  return out;
}

}  // namespace detail
}  // namespace iaco3d
