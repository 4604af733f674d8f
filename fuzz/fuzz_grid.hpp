// iaco3d fuzzing — the fuzzed small bathymetry grid and the dense-sampling check of a segment,
// shared by the planning harnesses (fuzz_plan.cpp: the stages one by one; fuzz_request.cpp: the
// request pipeline).
#pragma once

#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "iaco3d/maps/bathymetry.hpp"

namespace iaco3d::fuzz {

/// A grid of nx × ny cells from the input: elevations in metres below sea level (some land
/// above it and NODATA when the input says so).
inline BathymetryGrid fuzzedGrid(FuzzedDataProvider& in) {
  BathymetryGrid g;
  const int nx = in.ConsumeIntegralInRange(2, 9), ny = in.ConsumeIntegralInRange(2, 9);
  g.cell = in.PickValueInArray({1.0, 10.0, 250.0, 1000.0, 0.37});
  g.xll = in.PickValueInArray({0.0, -5000.0, 280000.5, 1e6});
  g.yll = in.PickValueInArray({0.0, 5340000.25, -77.0});
  const double depth = in.PickValueInArray({10.0, 100.0, 1000.0});
  g.elevation.resize(nx, ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const std::uint8_t b = in.ConsumeIntegral<std::uint8_t>();
      g.elevation(i, j) = b == 255 ? std::numeric_limits<double>::quiet_NaN()
                                   : -depth + depth * 1.2 * (b / 254.0);  // up to 20 % above 0
    }
  return g;
}

/// Seabed elevation at p, or where p touches a region with data: a point within 1e-9 cell of
/// the edge of a NODATA cell's bilinear support (say a cell centre next to it, reached with
/// rounding) reads NaN although a neighbour 1e-9 cell away has data. Such a point is on the
/// edge, not inside the unknown region, and counts as free when it clears the neighbour's seabed.
inline double seabedNear(const BathymetryMap& map, const Vec3& p) {
  const BathymetryGrid& g = map.grid();
  double s = g.seabed(p.x(), p.y());
  const double e = 1e-9 * g.cell;
  for (double dx : {-e, e})
    for (double dy : {-e, e})
      if (std::isnan(s)) s = g.seabed(p.x() + dx, p.y() + dy);
  return s;
}

/// Dense sampling: no point of the segment lies in or under the seabed, over NODATA or outside
/// the grid (beyond the tolerances of seabedNear and 1e-9 relative in z).
inline bool sampledFree(const BathymetryMap& map, const Vec3& a, const Vec3& b) {
  constexpr int kSamples = 200;
  for (int s = 0; s <= kSamples; ++s) {
    const Vec3 p = a + (double(s) / kSamples) * (b - a);
    const double seabed = seabedNear(map, p);
    const double tol = 1e-9 * (1 + std::abs(seabed));
    if (!(p.z() > seabed - tol)) return false;
  }
  return true;
}

}  // namespace iaco3d::fuzz
