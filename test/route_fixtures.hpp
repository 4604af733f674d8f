// iaco3d test fixtures for planning in any topology (issue 9): scenes a single axis-aligned plane
// lattice cannot represent, built in code, and an independent brute-force shortest path.
//
// OctoMap scenes (1 m voxels, one lattice node per voxel centre, see octomap_fixtures.hpp): a
// U-shaped harbour basin, a breakwater with a far gap, a goal behind a block. Bathymetry grids:
// a fjord with two arms joined at the mouth, and an enclosed lake (disconnected). The known
// shortest length of each is the 26-connected lattice optimum, computed by bruteForceShortest()
// (an O(N²) Dijkstra with no heap and no heuristic, independent of findRoute's A*) and checked
// against findRoute in test_route.cpp; each scene also states an analytic lower bound.
#pragma once

#include <cmath>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "iaco3d/maps/bathymetry.hpp"
#include "iaco3d/search/lattice.hpp"

#ifdef IACO3D_HAVE_OCTOMAP
#include "octomap_fixtures.hpp"
#endif

namespace iaco3d::route_fixtures {

/// The least label at `g` from `s` over the 26-connected lattice graph, by textbook Dijkstra
/// (linear scan for the next node): feasible nodes, and with `edgeCheck` segments the map's
/// isSegmentFree accepts; the label at s is `start`, an edge relaxes label -> relax(pa, pb, label)
/// (inf: refused). inf when none reaches g. O(N²): small lattices only.
template <class Map, class Relax>
double bruteForceLabel(const Lattice& l, const Map& map, const Index3& s, const Index3& g,
                       double start, const Relax& relax, bool edgeCheck = true) {
  const Index3 shape = l.shape();
  const int N = shape[0] * shape[1] * shape[2];
  const auto id = [&](const Index3& n) { return n[0] + shape[0] * (n[1] + shape[1] * n[2]); };
  const auto idx = [&](int i) {
    return Index3(i % shape[0], (i / shape[0]) % shape[1], i / (shape[0] * shape[1]));
  };
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> d(std::size_t(N), inf);
  std::vector<char> done(std::size_t(N), 0);
  d[std::size_t(id(s))] = start;
  for (;;) {
    int u = -1;
    for (int i = 0; i < N; ++i)
      if (!done[std::size_t(i)] && d[std::size_t(i)] < inf &&
          (u < 0 || d[std::size_t(i)] < d[std::size_t(u)]))
        u = i;
    if (u < 0) return inf;
    if (u == id(g)) return d[std::size_t(u)];
    done[std::size_t(u)] = 1;
    const Index3 a = idx(u);
    for (int dk = -1; dk <= 1; ++dk)
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const Index3 b = a + Index3(di, dj, dk);
          if (b.isApprox(a) || !l.feasible(b) || done[std::size_t(id(b))]) continue;
          const Vec3 pa = l.position(a), pb = l.position(b);
          if (edgeCheck && !map.isSegmentFree(pa, pb)) continue;
          d[std::size_t(id(b))] = std::min(d[std::size_t(id(b))], relax(pa, pb, d[std::size_t(u)]));
        }
  }
}

/// Shortest 26-connected path [m] between two lattice nodes (bruteForceLabel by length).
template <class Map>
double bruteForceShortest(const Lattice& l, const Map& map, const Index3& s, const Index3& g,
                          bool edgeCheck = true) {
  return bruteForceLabel(
      l, map, s, g, 0.0,
      [](const Vec3& pa, const Vec3& pb, double label) { return label + (pb - pa).norm(); },
      edgeCheck);
}

// --- bathymetry grids ------------------------------------------------------------------------

/// A planning problem on a bathymetry grid made in code.
struct GridCase {
  std::string name;
  BathymetryGrid grid;
  BathymetryOptions options;
  int levels = 7;
  Index3 start, goal;
  double lower_bound_m = 0;  ///< an analytic lower bound on any path's length
};

/// An empty grid of `nx` × `ny` cells of `cell` metres, every cell at `elevation`.
inline BathymetryGrid flatGrid(int nx, int ny, double cell, double elevation) {
  BathymetryGrid g;
  g.cell = cell;
  g.elevation = Eigen::ArrayXXd::Constant(nx, ny, elevation);
  return g;
}

/// Writes a grid as an ESRI ASCII file (rows north to south, NODATA -9999), for the CLI tests.
inline void writeEsriAscii(const BathymetryGrid& g, const std::string& path) {
  std::ofstream out(path);
  out << "ncols " << g.ncols() << "\nnrows " << g.nrows() << "\nxllcorner " << g.xll
      << "\nyllcorner " << g.yll << "\ncellsize " << g.cell << "\nNODATA_value -9999\n";
  for (int j = g.nrows() - 1; j >= 0; --j) {
    for (int i = 0; i < g.ncols(); ++i)
      out << (i ? " " : "") << (std::isnan(g.elevation(i, j)) ? -9999.0 : g.elevation(i, j));
    out << "\n";
  }
}

/// A fjord with two arms joined at the mouth: 40 × 40 cells of 100 m, water 60 m deep, land at
/// +20 m. Arm A runs north along x cells 10..14, arm B along x cells 26..30, both from the
/// mouth basin (y cells 2..8, x cells 10..30) up to y cell 36; the mouth opens south to the sea.
/// Start at the head of arm A, goal at the head of arm B, both 30 m deep: the route runs down
/// one arm and up the other, which no plane lattice along x or y holds (it must turn back).
/// Lattice: one node per cell centre, 7 levels (10 m) from −60 to 0 m; clearance 5 m.
/// Lower bound: the land between the arms (x 1500 .. 2600 m) reaches south to y = 900 m at
/// least (its southern cell centres, +20 m, are at y = 950 m), so any path goes from y = 3350 m
/// down to below y = 950 m and back up, and 1100 m across: 2 × 2400 + 1100 = 5900 m.
inline GridCase fjord() {
  GridCase c;
  c.name = "fjord";
  c.grid = flatGrid(40, 40, 100, 20.0);
  for (int j = 0; j < 40; ++j)
    for (int i = 0; i < 40; ++i) {
      const bool armA = i >= 10 && i <= 14 && j >= 2 && j <= 36;
      const bool armB = i >= 26 && i <= 30 && j >= 2 && j <= 36;
      const bool basin = i >= 10 && i <= 30 && j >= 2 && j <= 8;
      const bool sea = j <= 1;
      if (armA || armB || basin || sea) c.grid.elevation(i, j) = -60.0;
    }
  c.options.clearance = 5;
  c.start = Index3(12, 33, 3);
  c.goal = Index3(28, 33, 3);
  c.lower_bound_m = 5900;
  return c;
}

/// A lake enclosed by land next to the sea: 30 × 20 cells of 100 m. Sea x cells 0..9, land
/// x cells 10..14 (+20 m), lake x cells 15..27. Start in the sea, goal in the lake: no path.
inline GridCase enclosedLake() {
  GridCase c;
  c.name = "enclosed_lake";
  c.grid = flatGrid(30, 20, 100, -60.0);
  for (int j = 0; j < 20; ++j)
    for (int i = 0; i < 30; ++i)
      if ((i >= 10 && i <= 14) || i >= 28 || j == 0 || j == 19) c.grid.elevation(i, j) = 20.0;
  for (int j = 0; j < 20; ++j)
    for (int i = 0; i < 10; ++i) c.grid.elevation(i, j) = -60.0;  // the open sea
  c.options.clearance = 5;
  c.start = Index3(3, 10, 3);
  c.goal = Index3(22, 10, 3);
  c.lower_bound_m = std::numeric_limits<double>::infinity();
  return c;
}

// --- OctoMap scenes ----------------------------------------------------------------------------
#ifdef IACO3D_HAVE_OCTOMAP
using fixtures::kFree;
using fixtures::kOcc;
using fixtures::Scene;

/// An OctoMap scene with an analytic lower bound on any path's length [m].
struct OctoCase {
  Scene scene;
  double lower_bound_m = 0;
};

/// A U-shaped harbour basin open towards −x: block 40 × 30 × 3 m; walls along j = 8 and
/// j = 22 over i = 10..30 and across i = 30 over j = 8..22, all layers. Start inside the basin
/// (20, 15, 1), goal beyond its closed +x wall (36, 15, 1): out through the mouth at i < 10,
/// round a corner of the wall, back to the goal. Lower bound (continuous, round the corners of
/// the wall j = 22, which spans x 10 .. 31, y 22 .. 23): start (20.5, 15.5) → (10, 22) → (10, 23)
/// → (31, 23) → goal (36.5, 15.5).
inline OctoCase harbourBasin() {
  Scene s;
  s.name = "harbour_basin";
  s.shape = Index3(40, 30, 3);
  s.voxel = [](int i, int j, int) {
    const bool side = (j == 8 || j == 22) && i >= 10 && i <= 30;
    const bool back = i == 30 && j >= 8 && j <= 22;
    return side || back ? kOcc : kFree;
  };
  s.start = Index3(20, 15, 1);
  s.goal = Index3(36, 15, 1);
  return {s, std::hypot(10.5, 6.5) + 1 + 21 + std::hypot(5.5, 7.5)};
}

/// A breakwater across a 60 m wide channel at i = 20 whose only gap is j = 50..52 in the upper
/// two layers: block 60 × 60 × 3 m. Start (2, 10, 0), goal (57, 10, 0): the route climbs and
/// swings 40 m sideways to the gap and back. Lower bound: straight lines from the start
/// (2.5, 10.5, 0.5) to the gap's near corner (20, 50, 1), through it, and to the goal.
inline OctoCase breakwater() {
  Scene s;
  s.name = "breakwater";
  s.shape = Index3(60, 60, 3);
  s.voxel = [](int i, int j, int k) {
    return i == 20 && !(j >= 50 && j <= 52 && k >= 1) ? kOcc : kFree;
  };
  s.start = Index3(2, 10, 0);
  s.goal = Index3(57, 10, 0);
  return {s, Vec3(17.5, 39.5, 0.5).norm() + 1 + Vec3(36.5, 39.5, 0.5).norm()};
}

/// A goal just behind a block: block 30 × 40 × 3 m, obstacle i = 15..20, j = 8..31, all layers.
/// Start (5, 20, 1), goal (22, 20, 1), one metre behind the block's far face. Lower bound: round
/// the nearer corners (15, 32) and (21, 32) of the block (x 15 .. 21, y 8 .. 32).
inline OctoCase behindBlock() {
  Scene s;
  s.name = "behind_block";
  s.shape = Index3(30, 40, 3);
  s.voxel = [](int i, int j, int) {
    return i >= 15 && i <= 20 && j >= 8 && j <= 31 ? kOcc : kFree;
  };
  s.start = Index3(5, 20, 1);
  s.goal = Index3(22, 20, 1);
  return {s, std::hypot(9.5, 11.5) + 6 + std::hypot(1.5, 11.5)};
}
#endif

}  // namespace iaco3d::route_fixtures
