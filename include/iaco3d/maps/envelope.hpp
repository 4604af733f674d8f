// iaco3d — the vehicle's envelope (issue 23): its rated depth (max_depth_m: never deeper) and the
// band above the seabed it may use (clearance .. max_altitude_m: terrain following). The map
// that knows the seabed applies it in isFree / isSegmentFree (BathymetryMap, exactly), so the
// lattice, the graph's edge checks, the refinement and every path check honour it; these helpers
// let the request name it: an end outside it, a band too narrow to join the ends.
//
// Core header: standard library and Eigen only.
#pragma once

#include <string>
#include <type_traits>
#include <utility>

#include "iaco3d/core/types.hpp"

namespace iaco3d {
namespace detail {

template <class M, class = void>
struct HasEnvelope : std::false_type {};
template <class M>
struct HasEnvelope<M, std::void_t<decltype(std::declval<const M&>().whyOutsideEnvelope(Vec3())),
                                  decltype(std::declval<const M&>().options().max_altitude_m)>>
    : std::true_type {};

template <class M, class = void>
struct HasBase : std::false_type {};
template <class M>
struct HasBase<M, std::void_t<decltype(std::declval<const M&>().base())>> : std::true_type {};

}  // namespace detail

/// Why p lies outside the envelope of `map` (or of the map it wraps), or "" (also for a map
/// without an envelope).
template <class Map>
std::string whyOutsideEnvelope(const Map& map, const Vec3& p) {
  if constexpr (detail::HasEnvelope<Map>::value)
    return map.whyOutsideEnvelope(p);
  else if constexpr (detail::HasBase<Map>::value)
    return whyOutsideEnvelope(map.base(), p);
  else
    return "";
}

/// The envelope of `map` in words when it bounds the water ("" when it does not).
template <class Map>
std::string envelopeNote(const Map& map) {
  if constexpr (detail::HasEnvelope<Map>::value) {
    const auto& o = map.options();
    if (!(o.max_depth_m > 0 || o.max_altitude_m > 0)) return "";
    std::string m = "the vehicle's envelope bounds the water the path may use (";
    if (o.max_depth_m > 0) m += "max_depth_m = " + detail::str(o.max_depth_m) + " m";
    if (o.max_depth_m > 0 && o.max_altitude_m > 0) m += ", ";
    if (o.max_altitude_m > 0)
      m += "a band " + detail::str(o.clearance) + " .. " + detail::str(o.max_altitude_m) +
           " m above the seabed (clearance .. max_altitude_m)";
    return m + ")";
  } else if constexpr (detail::HasBase<Map>::value) {
    return envelopeNote(map.base());
  } else {
    return "";
  }
}

}  // namespace iaco3d
