// iaco3d — the front-end half of the map interface: what a map source offers so that a front end
// (CLI, ROS node, benchmark) can lay a lattice over it without knowing its type. The planning half
// (isFree, isSegmentFree, whyNotFree) is IsMap in search/lattice.hpp.
//
// A type `M` models IsMapSource when it models IsMap and has
//   LatticeGeometry defaultGeometry() const;                  // or defaultGeometry(int levels)
//   LatticeGeometry geometryWithSpacing(const Vec3&) const;   // throws InvalidInput when the
//                                                             // spacing is bad or too fine
// and optionally `Lattice lattice(const LatticeGeometry&) const`, a faster equivalent of
// Lattice::fromMap (OctoMap walks its tree instead of asking every node).
#pragma once

#include <type_traits>
#include <utility>

#include "iaco3d/search/lattice.hpp"

namespace iaco3d {

template <class M, class = void>
struct HasLatticeBuilder : std::false_type {};
template <class M>
struct HasLatticeBuilder<
    M, std::void_t<decltype(std::declval<const M&>().lattice(std::declval<LatticeGeometry>()))>>
    : std::true_type {};

template <class M, class = void>
struct IsMapSource : std::false_type {};
template <class M>
struct IsMapSource<M, std::void_t<decltype(std::declval<const M&>().geometryWithSpacing(Vec3())),
                                  decltype(std::declval<const M&>().defaultGeometry())>>
    : std::bool_constant<IsMap<M>::value> {};

/// The lattice of `map` over geometry g: the map's own builder when it has one.
template <class M>
Lattice latticeOf(const M& map, const LatticeGeometry& g) {
  static_assert(IsMap<M>::value,
                "a map needs isFree(Vec3), isSegmentFree(Vec3, Vec3) and whyNotFree(Vec3)");
  if constexpr (HasLatticeBuilder<M>::value)
    return map.lattice(g);
  else
    return Lattice::fromMap(map, g);
}

}  // namespace iaco3d
