// iaco3d — shared small types: lattice indices, world positions, statuses, errors.
// Core header: standard library and Eigen only.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace iaco3d {

/// A lattice sequence coordinate a¹(i, j, k) (paper §2): i along world x, j along world y,
/// k along world z (up). Indices are always in world axis order, whatever the main axis.
using Index3 = Eigen::Array3i;
/// A world position a²(x, y, z) [m], z = elevation (up, negative below sea level).
using Vec3 = Eigen::Vector3d;

/// Bad input or configuration (tier 1 of the error model): the message names the value and
/// what is allowed.
class InvalidInput : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// A map or data file that cannot be read or is malformed.
class MapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Outcome of a planning request (tier 3: "no path" is a status, never an exception).
enum class Status : std::uint8_t {
  kSuccess = 0,  ///< a path was found and the run finished its iterations
  kTimedOut,     ///< the wall-clock budget ran out; the path is the best found so far
  kNoPath,       ///< no lattice path connects start and goal under the move rules
  kCancelled,    ///< a caller's callback stopped the run; the path is the best so far
};

inline const char* toString(Status s) {
  switch (s) {
    case Status::kSuccess: return "success";
    case Status::kTimedOut: return "timed_out";
    case Status::kNoPath: return "no_path";
    case Status::kCancelled: return "cancelled";
  }
  return "unknown";
}

/// Main axis of travel: planes Π_i are perpendicular to it.
enum class Axis : std::uint8_t { kX = 0, kY = 1 };

namespace detail {
/// Formats a value for an error message.
template <class T>
std::string str(const T& v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}
inline std::string str(const Vec3& v) {
  std::ostringstream os;
  os.precision(10);
  os << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return os.str();
}
inline std::string str(const Index3& v) {
  std::ostringstream os;
  os << "(" << v[0] << ", " << v[1] << ", " << v[2] << ")";
  return os.str();
}
}  // namespace detail

}  // namespace iaco3d
