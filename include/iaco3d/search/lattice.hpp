// iaco3d — the lattice of paper §2: a regular 3D grid of nodes over the planning space, its
// feasibility held in an Eigen tensor, and the map concept it is built from.
#pragma once

#include <cmath>
#include <string>
#include <type_traits>
#include <unsupported/Eigen/CXX11/Tensor>
#include <utility>

#include "iaco3d/core/memory.hpp"
#include "iaco3d/core/parallel.hpp"
#include "iaco3d/core/termination.hpp"
#include "iaco3d/core/types.hpp"

namespace iaco3d {

/// Feasibility of every lattice node: 1 = the vehicle may stand there, 0 = not.
using FeasibilityTensor = Eigen::Tensor<std::uint8_t, 3>;
/// A per-node scalar field (e.g. the safety grade S), indexed (i, j, k).
using FieldTensor = Eigen::Tensor<float, 3>;

/// Geometry of the lattice: node (i, j, k) sits at origin + (i·dx, j·dy, k·dz).
struct LatticeGeometry {
  /// Largest lattice accepted: 2e8 nodes (the safety grade's summed-volume table alone then takes
  /// 1.6 GB).
  static constexpr long long kMaxNodes = 200000000LL;

  Vec3 origin = Vec3::Zero();     ///< position of node (0, 0, 0) [m]
  Vec3 spacing = Vec3::Ones();    ///< node spacing along x, y, z [m], each > 0
  Index3 shape = Index3::Ones();  ///< number of nodes along x, y, z, each >= 1

  Vec3 position(const Index3& n) const {
    return origin + (n.cast<double>() * spacing.array()).matrix();
  }
  bool contains(const Index3& n) const { return (n >= 0).all() && (n < shape).all(); }
  long long size() const { return static_cast<long long>(shape[0]) * shape[1] * shape[2]; }
  /// The node nearest to a world position (may lie outside the lattice: check contains()).
  Index3 nearest(const Vec3& p) const {
    const Eigen::Array3d f = (p - origin).array() / spacing.array();
    return f.round().cast<int>();
  }
  /// Throws InvalidInput if the geometry is not usable.
  void validate() const {
    for (int a = 0; a < 3; ++a) {
      if (!std::isfinite(origin[a]))
        throw InvalidInput("lattice origin " + detail::str(origin) + " is not finite");
      if (!(spacing[a] > 0) || !std::isfinite(spacing[a]))
        throw InvalidInput("lattice spacing " + detail::str(spacing) +
                           " is invalid: each component must be a finite number > 0 m");
      if (shape[a] < 1 || shape[a] > 1000000)
        throw InvalidInput("lattice shape " + detail::str(shape) +
                           " is invalid: each component must be in 1 .. 1000000 nodes");
    }
    if (size() > kMaxNodes)
      throw InvalidInput("lattice shape " + detail::str(shape) + " has " + detail::str(size()) +
                         " nodes; at most " + detail::str(kMaxNodes) +
                         " are allowed (use a coarser spacing)");
  }
};

/// A map source the lattice can be built from. A type `M` models it when it has
///   bool isFree(const Vec3& p) const;                        // the vehicle may be at p
///   bool isSegmentFree(const Vec3& a, const Vec3& b) const;  // ... and along the segment a-b
///   std::string whyNotFree(const Vec3& p) const;             // "" when free, else a reason
/// The const members are called from several threads at once (Lattice::fromMap, SearchGraph).
template <class M, class = void>
struct IsMap : std::false_type {};
template <class M>
struct IsMap<M, std::void_t<decltype(std::declval<const M&>().isFree(Vec3())),
                            decltype(std::declval<const M&>().isSegmentFree(Vec3(), Vec3())),
                            decltype(std::declval<const M&>().whyNotFree(Vec3()))>>
    : std::true_type {};

/// The discretised planning space: geometry plus the feasibility of every node.
class Lattice {
 public:
  Lattice() = default;
  Lattice(const LatticeGeometry& g, FeasibilityTensor feasible)
      : geometry_(g), feasible_(std::move(feasible)) {
    g.validate();
    if (feasible_.dimension(0) != g.shape[0] || feasible_.dimension(1) != g.shape[1] ||
        feasible_.dimension(2) != g.shape[2])
      throw InvalidInput("feasibility tensor dimensions do not match the lattice shape " +
                         detail::str(g.shape));
  }

  /// Builds the lattice by asking the map about every node, rows of nodes on `threads` threads
  /// (0: all cores; each row writes only its own nodes, so the result does not depend on it).
  /// With `poll`, polled once per row: once it has fired the lattice is unfinished (the caller
  /// drops it).
  template <class Map>
  static Lattice fromMap(const Map& map, const LatticeGeometry& g, int threads = 0,
                         SharedPoll* poll = nullptr) {
    static_assert(IsMap<Map>::value,
                  "iaco3d::Lattice::fromMap: the map type needs isFree(Vec3), "
                  "isSegmentFree(Vec3, Vec3) and whyNotFree(Vec3) const members");
    g.validate();
    FeasibilityTensor f(g.shape[0], g.shape[1], g.shape[2]);
    adviseHugePages(f.data(), std::size_t(f.size()));
    parallelFor(std::size_t(g.shape[1]) * g.shape[2], threads, [&](std::size_t row) {
      if (poll && (*poll)()) return;
      const int j = int(row % std::size_t(g.shape[1])), k = int(row / std::size_t(g.shape[1]));
      for (int i = 0; i < g.shape[0]; ++i)
        f(i, j, k) = map.isFree(g.position(Index3(i, j, k))) ? 1 : 0;
    });
    return Lattice(g, std::move(f));
  }

  const LatticeGeometry& geometry() const { return geometry_; }
  const Index3& shape() const { return geometry_.shape; }
  const FeasibilityTensor& feasibility() const { return feasible_; }
  FeasibilityTensor& feasibility() { return feasible_; }
  bool contains(const Index3& n) const { return geometry_.contains(n); }
  bool feasible(const Index3& n) const { return contains(n) && feasible_(n[0], n[1], n[2]) != 0; }
  Vec3 position(const Index3& n) const { return geometry_.position(n); }

 private:
  LatticeGeometry geometry_;
  FeasibilityTensor feasible_;
};

}  // namespace iaco3d
