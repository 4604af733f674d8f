// iaco3d tests — small fixture problems and checks shared by the core's test files, kept in one
// place (ensmallen `problems/` style).
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "iaco3d/iaco3d.hpp"

namespace iaco3d::test {

/// Absolute path of a file in the source tree (data/..., include/...).
inline std::string sourcePath(const std::string& relative) {
  return std::string(IACO3D_SOURCE_DIR) + "/" + relative;
}

/// SplitMix64: a fixed, portable hash (used for reproducible "random" fixtures).
inline std::uint64_t mix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}
/// A hash mapped to [0, 1).
inline double unit(std::uint64_t x) { return double(mix(x) >> 11) * 0x1.0p-53; }

/// A random feasibility tensor: each node feasible with probability `density`.
inline FeasibilityTensor randomFeasibility(const Index3& shape, double density,
                                           std::uint64_t seed) {
  FeasibilityTensor f(shape[0], shape[1], shape[2]);
  std::uint64_t n = 0;
  for (int k = 0; k < shape[2]; ++k)
    for (int j = 0; j < shape[1]; ++j)
      for (int i = 0; i < shape[0]; ++i) f(i, j, k) = unit(seed * 1000003ULL + n++) < density;
  return f;
}

inline FeasibilityTensor allFeasible(const Index3& shape) {
  FeasibilityTensor f(shape[0], shape[1], shape[2]);
  f.setConstant(1);
  return f;
}

/// A map given node by node: a position is free when its nearest node lies in the lattice and
/// is feasible. A segment is free when both ends are free and a fixed hash of its two end nodes
/// does not block it; `blocked` is the fraction of blocked segments, so that the edge check has
/// edges to remove that the node check alone would keep.
class TensorMap {
 public:
  TensorMap(LatticeGeometry g, FeasibilityTensor f, double blocked = 0, std::uint64_t salt = 0)
      : g_(g), f_(std::move(f)), blocked_(blocked), salt_(salt) {}

  bool isFree(const Vec3& p) const {
    if (!p.allFinite()) return false;
    const Index3 n = g_.nearest(p);
    return g_.contains(n) && f_(n[0], n[1], n[2]) != 0;
  }
  bool isSegmentFree(const Vec3& a, const Vec3& b) const {
    if (!isFree(a) || !isFree(b)) return false;
    if (blocked_ <= 0) return true;
    const long long ia = linear(g_.nearest(a)), ib = linear(g_.nearest(b));
    const std::uint64_t key = std::uint64_t(std::min(ia, ib)) * 0x100000001ULL +
                              std::uint64_t(std::max(ia, ib)) + salt_ * 0x51ED27ULL;
    return unit(key) >= blocked_;
  }
  std::string whyNotFree(const Vec3& p) const {
    return isFree(p) ? "" : "the node is an obstacle of the fixture";
  }

  const LatticeGeometry& geometry() const { return g_; }
  Lattice lattice() const { return Lattice::fromMap(*this, g_); }

 private:
  long long linear(const Index3& n) const {
    return (static_cast<long long>(n[2]) * g_.shape[1] + n[1]) * g_.shape[0] + n[0];
  }
  LatticeGeometry g_;
  FeasibilityTensor f_;
  double blocked_;
  std::uint64_t salt_;
};
static_assert(IsMap<TensorMap>::value, "the test map models the map concept");

inline LatticeGeometry geometry(const Index3& shape, const Vec3& spacing = Vec3(1, 1, 1),
                                const Vec3& origin = Vec3::Zero()) {
  LatticeGeometry g;
  g.shape = shape;
  g.spacing = spacing;
  g.origin = origin;
  return g;
}

/// A flat seabed at elevation `z` [m] on an nx × ny grid of `cell`-metre cells.
inline BathymetryGrid flatGrid(int nx, int ny, double z, double cell = 100) {
  BathymetryGrid g;
  g.elevation = Eigen::ArrayXXd::Constant(nx, ny, z);
  g.cell = cell;
  return g;
}

/// One of the bundled real grids (data/*.asc) on the CLI's default lattice (21 × 21 × 11).
struct BundledProblem {
  std::string name;
  BathymetryMap map;
  Lattice lattice;

  explicit BundledProblem(const std::string& file, int levels = 11,
                          const BathymetryOptions& options = {})
      : name(file),
        map(readEsriAscii(sourcePath("data/" + file)), options),
        lattice(Lattice::fromMap(map, map.defaultGeometry(levels))) {}

  /// The node `above` levels over the lowest feasible node of column (i, j).
  Index3 over(int i, int j, int above = 1) const {
    for (int k = 0; k < lattice.shape()[2]; ++k)
      if (lattice.feasible(Index3(i, j, k)))
        return Index3(i, j, std::min(k + above, lattice.shape()[2] - 1));
    ADD_FAILURE() << name << ": column (" << i << ", " << j << ") has no feasible node";
    return Index3(i, j, lattice.shape()[2] - 1);
  }
};

/// Start/goal columns on the 21 × 21 grids for the four directions of travel.
struct Direction {
  const char* name;
  int si, sj, gi, gj;
};
inline const std::vector<Direction>& directions() {
  static const std::vector<Direction> d{
      {"+x", 0, 10, 20, 4}, {"-x", 20, 4, 0, 10}, {"+y", 10, 0, 4, 20}, {"-y", 4, 20, 10, 0}};
  return d;
}

/// Checks everything a returned path must satisfy, independently of the search graph: exact
/// start and goal, one plane per step along the main axis (the larger of |Δi|, |Δj|), moves
/// inside the window, feasible nodes, positions matching the lattice, the reported length, and
/// when the edge check is on the library's path validator (whyPathIsInvalid: free segments).
template <class Map>
::testing::AssertionResult validPath(const PlanResult& r, const Lattice& l, const Map& map,
                                     const SearchOptions& so, const Index3& start,
                                     const Index3& goal) {
  using ::testing::AssertionFailure;
  if (r.indices.empty()) return AssertionFailure() << "no path (" << toString(r.status) << ")";
  if (r.positions.size() != r.indices.size())
    return AssertionFailure() << r.positions.size() << " positions for " << r.indices.size()
                              << " indices";
  if ((r.indices.front() != start).any())
    return AssertionFailure() << "path starts at " << detail::str(r.indices.front()) << ", not at "
                              << detail::str(start);
  if ((r.indices.back() != goal).any())
    return AssertionFailure() << "path ends at " << detail::str(r.indices.back()) << ", not at "
                              << detail::str(goal);
  const Index3 d = goal - start;
  const int a = mainAxis(start, goal), lat = 1 - a;
  const int sign = d[a] > 0 ? 1 : -1;
  if (int(r.indices.size()) != std::abs(d[a]) + 1)
    return AssertionFailure() << r.indices.size() << " nodes, expected one per plane ("
                              << std::abs(d[a]) + 1 << ")";
  double length = 0;
  for (std::size_t n = 0; n < r.indices.size(); ++n) {
    const Index3& p = r.indices[n];
    if (!l.feasible(p))
      return AssertionFailure() << "node " << n << " " << detail::str(p) << " is infeasible";
    if (!map.isFree(l.position(p)))
      return AssertionFailure() << "node " << n << " " << detail::str(p)
                                << " is not free in the map";
    if (r.positions[n] != l.position(p))
      return AssertionFailure() << "position " << n << " does not match its index";
    if (n == 0) continue;
    const Index3 step = p - r.indices[n - 1];
    if (step[a] != sign)
      return AssertionFailure() << "step " << n << " " << detail::str(step)
                                << " does not advance exactly one plane";
    if (std::abs(step[lat]) > so.window_lateral || std::abs(step[2]) > so.window_vertical)
      return AssertionFailure() << "step " << n << " " << detail::str(step)
                                << " leaves the move window";
    length += (r.positions[n] - r.positions[n - 1]).norm();
  }
  if (so.edge_check)  // the segments: the library's one path validator
    if (const std::string why = whyPathIsInvalid(map, r.positions); !why.empty())
      return AssertionFailure() << why;
  if (!(std::abs(length - r.length_m) <= 1e-9 * std::max(1.0, length)))
    return AssertionFailure() << "reported length " << r.length_m << " m, the path measures "
                              << length << " m";
  return ::testing::AssertionSuccess();
}

/// A delivered path (refined, or along a route) within the map and the vehicle limits, by the
/// library's one path validator.
template <class Map>
::testing::AssertionResult validDelivered(const Map& map, const std::vector<Vec3>& path,
                                          const PathLimits& limits = {}) {
  if (const std::string why = whyPathIsInvalid(map, path, limits); !why.empty())
    return ::testing::AssertionFailure() << why;
  return ::testing::AssertionSuccess();
}

/// A temporary directory removed at the end of the test.
class TempDir {
 public:
  explicit TempDir(const std::string& tag) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            ("iaco3d_" + tag + "_" + std::string(info ? info->name() : "x") + "_" +
             std::to_string(
                 mix(std::uint64_t(reinterpret_cast<std::uintptr_t>(this)) ^
                     std::uint64_t(std::chrono::steady_clock::now().time_since_epoch().count())) %
                 1000000007ULL));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string file(const std::string& name, const std::string& content) const {
    const std::string p = (path_ / name).string();
    std::ofstream(p) << content;
    return p;
  }
  std::string path(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace iaco3d::test
