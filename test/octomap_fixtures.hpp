// iaco3d test fixtures: occupancy trees built in code whose feasible set and optimal path are
// known by construction (a wall with one gap, a tunnel, an overhang, a seamount). Shared by the
// OctoMap tests, the conformance suite, the benchmark and scripts/make_octomap_examples.cpp.
//
// Every scene is a block of voxels of 1 m (resolution `res`), voxel (i, j, k) spanning
// [i, i+1] × [j, j+1] × [z0 + k, z0 + k + 1] · res; the lattice has one node per voxel centre, so
// lattice index (i, j, k) is voxel (i, j, k). The optima below are worked out by hand in the
// comments: every move advances one plane, and a step of (Δu, Δv) costs sqrt(1 + Δu² + Δv²) m,
// which is convex, so to climb n across m planes the cheapest is n unit diagonal steps.
#pragma once

#include <octomap/OcTree.h>

#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <string>

#include "iaco3d/maps/bathymetry.hpp"
#include "iaco3d/maps/octomap.hpp"
#include "iaco3d/search/lattice.hpp"

namespace iaco3d::fixtures {

/// What a scene puts in voxel (i, j, k).
using VoxelFn = std::function<Occupancy(int i, int j, int k)>;

/// A tree scene and the planning problem on it.
struct Scene {
  std::string name;
  Index3 shape;        ///< voxels (= lattice nodes) along x, y, z
  double res = 1.0;    ///< voxel size [m]
  double z0 = 0.0;     ///< z of the bottom of voxel layer 0 [m]
  VoxelFn voxel;       ///< the occupancy of each voxel inside the block
  Index3 start, goal;  ///< lattice indices
  double optimum = std::numeric_limits<double>::quiet_NaN();  ///< known optimum [m], if any

  Box3 bounds() const {
    return {Vec3(0, 0, z0), Vec3(shape[0] * res, shape[1] * res, z0 + shape[2] * res)};
  }
  /// The voxel (i, j, k) as a box [m].
  Box3 voxelBox(int i, int j, int k) const {
    const Vec3 lo(i * res, j * res, z0 + k * res);
    return {lo, lo + Vec3::Constant(res)};
  }
  /// One node per voxel centre.
  LatticeGeometry geometry() const {
    LatticeGeometry g;
    g.origin = Vec3(res / 2, res / 2, z0 + res / 2);
    g.spacing = Vec3::Constant(res);
    g.shape = shape;
    return g;
  }
};

/// Builds the tree of a scene: every voxel the scene marks free or occupied is set (once, so its
/// occupancy is OctoMap's hit or miss probability), unknown voxels are left out; then inner
/// occupancies are updated and the tree pruned, so uniform regions become large leaves.
inline std::shared_ptr<octomap::OcTree> buildTree(const Scene& s) {
  auto tree = std::make_shared<octomap::OcTree>(s.res);
  for (int k = 0; k < s.shape[2]; ++k)
    for (int j = 0; j < s.shape[1]; ++j)
      for (int i = 0; i < s.shape[0]; ++i) {
        const Occupancy o = s.voxel(i, j, k);
        if (o == Occupancy::kUnknown) continue;
        const Box3 b = s.voxelBox(i, j, k);
        const Vec3 c = (b.min + b.max) / 2;
        tree->updateNode(octomap::point3d(float(c.x()), float(c.y()), float(c.z())),
                         o == Occupancy::kOccupied, true);
      }
  tree->updateInnerOccupancy();
  tree->prune();
  return tree;
}

constexpr Occupancy kFree = Occupancy::kFree, kOcc = Occupancy::kOccupied,
                    kUnknown = Occupancy::kUnknown;

/// A wall across the whole block at i = 10 with one gap, voxel (10, 6, 5).
/// Start (0, 4, 3), goal (20, 4, 3): the path must climb 2 and shift 2 to the gap and back.
/// Each half (10 planes, to or from the gap column) costs 2·√3 + 8 (two (1, 1) steps, eight
/// straight ones); entering and leaving the gap straight is one of these optima, so
/// optimum = 16 + 4√3 m whether or not segments grazing the gap's rim count as blocked.
inline Scene wallWithGap(Occupancy wall = kOcc) {
  Scene s;
  s.name = "wall_with_gap";
  s.shape = Index3(21, 9, 7);
  s.voxel = [wall](int i, int j, int k) { return i == 10 && !(j == 6 && k == 5) ? wall : kFree; };
  s.start = Index3(0, 4, 3);
  s.goal = Index3(20, 4, 3);
  s.optimum = 16 + 4 * std::sqrt(3.0);
  return s;
}

/// A solid block i = 5 .. 15 across the whole section, pierced by a straight tunnel at
/// (j, k) = (2, 2). Start (0, 6, 6), goal (20, 6, 6): 4 diagonal steps (1, 1) down to the tunnel
/// mouth at i = 4, 12 straight steps to i = 16, 4 diagonal steps back up:
/// optimum = 12 + 8√3 m.
inline Scene tunnel() {
  Scene s;
  s.name = "tunnel";
  s.shape = Index3(21, 9, 9);
  s.voxel = [](int i, int j, int k) {
    return i >= 5 && i <= 15 && !(j == 2 && k == 2) ? kOcc : kFree;
  };
  s.start = Index3(0, 6, 6);
  s.goal = Index3(20, 6, 6);
  s.optimum = 12 + 8 * std::sqrt(3.0);
  return s;
}

/// A seabed (layer k = 0) and a slab hanging from the top over i = 8 .. 13, k = 4 .. 8 (a pier,
/// an ice shelf): free water under it at k = 1 .. 3, which no heightmap can express.
/// Start (0, 2, 6), goal (20, 2, 6): 3 diagonal steps (Δk = −1) within the 7 planes to i = 7,
/// 7 straight steps under the slab to i = 14, 3 diagonal steps up within the last 6 planes:
/// optimum = 14 + 6√2 m.
inline Scene overhang() {
  Scene s;
  s.name = "overhang";
  s.shape = Index3(21, 5, 9);
  s.voxel = [](int i, int, int k) {
    if (k == 0) return kOcc;
    return i >= 8 && i <= 13 && k >= 4 ? kOcc : kFree;
  };
  s.start = Index3(0, 2, 6);
  s.goal = Index3(20, 2, 6);
  s.optimum = 14 + 6 * std::sqrt(2.0);
  return s;
}

/// Height of the seamount's column (i, j) in voxels: a cone of 8 voxels over a flat seabed.
inline int seamountColumn(int i, int j) {
  const double r = std::hypot(i - 10.0, j - 10.0);
  return std::max(1, int(std::floor(8.5 - 0.9 * r)));
}

/// A seamount under water: the block spans z = −10 .. 0 m, column (i, j) is occupied up to
/// seamountColumn(i, j) voxels. Expressible as a heightmap too (seamountGrid), with the same
/// feasible nodes. Start (0, 10, 2), goal (20, 10, 2): the peak is in the way.
inline Scene seamount() {
  Scene s;
  s.name = "seamount";
  s.shape = Index3(21, 21, 10);
  s.z0 = -10;
  s.voxel = [](int i, int j, int k) { return k < seamountColumn(i, j) ? kOcc : kFree; };
  s.start = Index3(0, 10, 2);
  s.goal = Index3(20, 10, 2);
  return s;
}

/// The seamount as a bathymetry grid: seabed at the top of each occupied column. At the voxel
/// centres both sources agree: z = −9.5 + k lies above the seabed −10 + h exactly when voxel k
/// is free (k >= h).
inline BathymetryGrid seamountGrid() {
  BathymetryGrid g;
  g.xll = 0;
  g.yll = 0;
  g.cell = 1;
  g.elevation.resize(21, 21);
  for (int j = 0; j < 21; ++j)
    for (int i = 0; i < 21; ++i) g.elevation(i, j) = -10.0 + seamountColumn(i, j);
  return g;
}

/// A wall with no gap at all: the goal side cannot be reached (no path).
inline Scene sealedWall() {
  Scene s = wallWithGap();
  s.name = "sealed_wall";
  s.voxel = [](int i, int, int) { return i == 10 ? kOcc : kFree; };
  s.optimum = std::numeric_limits<double>::quiet_NaN();
  return s;
}

/// The documentation scene: a wall with one gap, then an overhang to dive under.
/// Block 41 × 9 × 9 m: seabed k = 0; wall at i = 10 with the gap at (j, k) = (2, 6); slab over
/// i = 24 .. 31 from k = 4 up. Start (0, 6, 3), goal (40, 6, 6).
inline Scene gapAndOverhang() {
  Scene s;
  s.name = "gap_and_overhang";
  s.shape = Index3(41, 9, 9);
  s.voxel = [](int i, int j, int k) {
    if (k == 0) return kOcc;
    if (i == 10 && !(j == 2 && k == 6)) return kOcc;
    if (i >= 24 && i <= 31 && k >= 4) return kOcc;
    return kFree;
  };
  s.start = Index3(0, 6, 3);
  s.goal = Index3(40, 6, 6);
  return s;
}

/// A thick wall x in [20, 22) m across the whole block of 44 x 32 x 8 voxels of 1 m, free
/// elsewhere: long segments from one side to the other must always be blocked (issue 10 item 1).
/// Start (0, 10, 5), goal (43, 31, 2): no path.
inline Scene thickWall() {
  Scene s;
  s.name = "thick_wall";
  s.shape = Index3(44, 32, 8);
  s.voxel = [](int i, int, int) { return i == 20 || i == 21 ? kOcc : kFree; };
  s.start = Index3(0, 10, 5);
  s.goal = Index3(43, 31, 2);
  return s;
}

}  // namespace iaco3d::fixtures
