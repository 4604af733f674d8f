// iaco3d — densification: points inserted so that no segment is longer than a given spacing.
// The number of points is bounded (kMaxDensifyPoints, checks.hpp) before any is made.
//
// Core header: standard library and Eigen only.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "iaco3d/refine/checks.hpp"

namespace iaco3d {
namespace detail {

/// Into how many equal pieces a segment of length L [m] is split for `spacing` [m] (>= 1).
/// @throw InvalidInput when that is more than kMaxDensifyPoints.
inline long long densifyParts(double L, double spacing) {
  const double parts = std::ceil(L / spacing - 1e-9);
  if (!(parts <= kMaxDensifyPoints))
    throw InvalidInput("refine.densify_spacing_m = " + str(spacing) + " m would split a " + str(L) +
                       " m segment into " + str(parts) + " pieces; at most " +
                       str(kMaxDensifyPoints) +
                       " points are allowed: densify_spacing_m must be "
                       "at least " +
                       str(L / kMaxDensifyPoints) + " m");
  return std::max(1LL, static_cast<long long>(parts));
}

/// The points of a→b every `spacing` metres, b included and a excluded (a and b exactly).
inline std::vector<Vec3> densifySegment(const Vec3& a, const Vec3& b, double spacing) {
  const long long parts = densifyParts((b - a).norm(), spacing);
  std::vector<Vec3> out;
  out.reserve(std::size_t(parts));
  for (long long k = 1; k < parts; ++k) out.push_back(a + (b - a) * (double(k) / double(parts)));
  out.push_back(b);
  return out;
}

/// Points every `spacing` metres along a polyline (end points kept exactly); spacing <= 0
/// returns it unchanged.
inline std::vector<Vec3> densify(const std::vector<Vec3>& p, double spacing) {
  if (spacing <= 0 || p.size() < 2) return p;
  std::vector<Vec3> out{p.front()};
  for (std::size_t n = 1; n < p.size(); ++n) {
    const std::vector<Vec3> piece = densifySegment(p[n - 1], p[n], spacing);
    out.insert(out.end(), piece.begin(), piece.end());
  }
  return out;
}

/// densify() with every new piece checked: sub-segments of free segments are free in exact
/// arithmetic, but the points are rounded, so a segment whose pieces do not all pass the test
/// (one that grazes an obstacle, or any once the termination fired) is left whole. `whole`
/// counts those segments.
template <class Map>
std::vector<Vec3> densifyChecked(const std::vector<Vec3>& p, double spacing, SegmentTest<Map>& test,
                                 int& whole) {
  whole = 0;
  if (spacing <= 0 || p.size() < 2) return p;
  std::vector<Vec3> out{p.front()};
  for (std::size_t n = 1; n < p.size(); ++n) {
    const std::vector<Vec3> piece = densifySegment(p[n - 1], p[n], spacing);
    bool ok = true;
    for (std::size_t k = 0; k < piece.size() && ok && piece.size() > 1; ++k)
      ok = test(k == 0 ? p[n - 1] : piece[k - 1], piece[k]);
    if (ok) {
      out.insert(out.end(), piece.begin(), piece.end());
    } else {
      out.push_back(p[n]);
      ++whole;
    }
  }
  return out;
}

}  // namespace detail
}  // namespace iaco3d
