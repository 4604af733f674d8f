// iaco3d benchmarks — the scenarios of docs/peers.md on the paper's maps (bench/peers_ompl.cpp,
// bench/peers_sides.cpp): the bundled 21 × 21 grids, open and obstructed.
#pragma once

#include <string>
#include <vector>

#include "iaco3d/core/types.hpp"

namespace iaco3d::bench {

struct Scenario {
  std::string name, file, note;
  double min_depth = 0, clearance = 0;
  Index3 start, goal;
};

/// The six bathymetry scenarios, their grids in `data`. Obstructed start/goal pairs were chosen
/// as the west→east (or south→north) pair of the paper lattice whose straight line is blocked
/// and whose detour is longest.
inline std::vector<Scenario> paperScenarios(const std::string& data) {
  const std::string A = data + "/a_flat_shelf_21x21.asc", B = data + "/b_steep_slope_21x21.asc";
  return {
      {"A shelf, open", A, "straight line free", 0, 0, Index3(0, 10, 5), Index3(20, 4, 6)},
      {"B slope, open", B, "straight line free", 0, 0, Index3(0, 10, 5), Index3(20, 10, 9)},
      {"A shelf, seabed ridge", A, "the seabed blocks the straight line", 0, 0, Index3(0, 10, 4),
       Index3(20, 2, 4)},
      {"A shelf, banks as walls", A, "min_depth 57 m: banks shallower than 57 m are walls", 57, 0,
       Index3(0, 18, 4), Index3(20, 2, 4)},
      {"B slope, ridge as wall", B, "min_depth 480 m: the shelf edge is a wall", 480, 0,
       Index3(18, 0, 6), Index3(18, 20, 6)},
      {"A shelf, 10 m clearance", A, "clearance 10 m: the seabed ridge blocks the straight line", 0,
       10, Index3(0, 10, 5), Index3(20, 2, 5)},
  };
}

}  // namespace iaco3d::bench
