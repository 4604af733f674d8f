// The harbour OctoMap of the OctoMap benchmarks (issue 12 item 4): 100 × 50 × 25 m at 0.5 m.
#pragma once

#include <octomap/OcTree.h>

#include <cmath>
#include <memory>

namespace iaco3d::bench {

/// What the harbour holds at a point [m] (x 0..100, y 0..50, z -25..0): a wavy seabed, a quay
/// wall along y = 0, a pier on pillars, a moored hull and a breakwater with a 30 m mouth.
inline bool harbourOccupied(double x, double y, double z) {
  if (z < -22 + 1.5 * std::sin(x / 13.0) + 1.0 * std::cos(y / 7.0)) return true;  // seabed
  if (y < 3) return true;                                                         // quay wall
  if (x >= 30 && x < 36 && y < 30) {                                              // pier
    if (z >= -3) return true;                                                     // deck
    if (std::fmod(x - 30, 6.0) < 1 && std::fmod(y, 6.0) < 1) return true;         // pillars
  }
  if (x >= 55 && x < 85 && y >= 20 && y < 30 && z >= -8) return true;  // a moored hull
  return y >= 45 && x < 70;                                            // breakwater
}

/// The harbour at 0.5 m: 200 × 100 × 50 = 10^6 voxels, each known free or occupied (pruned).
inline const std::shared_ptr<octomap::OcTree>& harbourTree() {
  static const std::shared_ptr<octomap::OcTree> tree = [] {
    auto t = std::make_shared<octomap::OcTree>(0.5);
    for (int k = 0; k < 50; ++k)
      for (int j = 0; j < 100; ++j)
        for (int i = 0; i < 200; ++i) {
          const double x = 0.5 * i + 0.25, y = 0.5 * j + 0.25, z = -25 + 0.5 * k + 0.25;
          t->updateNode(octomap::point3d(float(x), float(y), float(z)), harbourOccupied(x, y, z),
                        true);
        }
    t->updateInnerOccupancy();
    t->prune();
    return t;
  }();
  return tree;
}

}  // namespace iaco3d::bench
