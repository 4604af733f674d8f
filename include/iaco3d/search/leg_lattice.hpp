// iaco3d — a plane lattice for one leg of a route, in the leg's own frame: planes perpendicular
// to the leg's horizontal direction (any direction, not only ±x/±y), nodes across it and in
// depth. Today's lattice is the one-leg, axis-aligned case of it.
//
// The leg frame is a rigid motion of the world: local x along the leg (horizontal), local y
// across it (horizontal, to the left), local z = world z (up). A leg lattice is an ordinary
// axis-aligned Lattice in local coordinates over a FramedMap (the world map seen through the
// frame), so SearchGraph, the safety grade S and the heuristic of eq. 1–4, the colonies and the
// exact DP all run on it unchanged and are, by construction, defined on the leg's own frame.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "iaco3d/search/lattice.hpp"

namespace iaco3d {

/// A rigid frame: world = origin + R · local, R = [along | across | up] (orthonormal columns).
struct LegFrame {
  Vec3 origin = Vec3::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();

  /// The frame whose local x points along the horizontal direction (cos θ, sin θ, 0), origin at
  /// `origin`; local z stays world z.
  static LegFrame horizontal(const Vec3& origin, double theta) {
    LegFrame f;
    f.origin = origin;
    const double c = std::cos(theta), s = std::sin(theta);
    f.rotation << c, -s, 0, s, c, 0, 0, 0, 1;
    return f;
  }
  Vec3 toWorld(const Vec3& local) const { return origin + rotation * local; }
  Vec3 toLocal(const Vec3& world) const { return rotation.transpose() * (world - origin); }
  /// Unit horizontal direction of the leg in the world [x, y, 0].
  Vec3 along() const { return rotation.col(0); }
};

/// The world map seen in a leg's frame: models the map concept of lattice.hpp.
template <class Map>
class FramedMap {
 public:
  FramedMap(const Map& map, const LegFrame& frame) : map_(&map), frame_(frame) {}
  bool isFree(const Vec3& p) const { return map_->isFree(frame_.toWorld(p)); }
  bool isSegmentFree(const Vec3& a, const Vec3& b) const {
    return map_->isSegmentFree(frame_.toWorld(a), frame_.toWorld(b));
  }
  std::string whyNotFree(const Vec3& p) const { return map_->whyNotFree(frame_.toWorld(p)); }
  const LegFrame& frame() const { return frame_; }

 private:
  const Map* map_;
  LegFrame frame_;
};

/// Shape of a leg lattice in its frame, before any map is asked.
struct LegLayout {
  LegFrame frame;
  LatticeGeometry geometry;  ///< local, axis-aligned: x along, y across, z = world z
  Index3 start, goal;        ///< local lattice indices of the leg's ends
};

/// Lays out the lattice of the leg a → b: `planes` − 1 equal steps along the horizontal chord
/// (no longer than `step` [m]), 2·halfWidth + 1 nodes across every `step` [m] with the chord in
/// the middle, and the world lattice's own depth levels (so that ends on world nodes are local
/// nodes). Returns false when the leg has no horizontal extent (a purely vertical leg).
inline bool layoutLeg(const Vec3& a, const Vec3& b, double step, int halfWidth,
                      const LatticeGeometry& world, LegLayout& out) {
  const Eigen::Vector2d h(b.x() - a.x(), b.y() - a.y());
  const double len = h.norm();
  if (!(len > 1e-9 * step) || !(step > 0)) return false;
  const int planes = int(std::ceil(len / step - 1e-9)) + 1;
  out.frame = LegFrame::horizontal(Vec3(a.x(), a.y(), 0), std::atan2(h.y(), h.x()));
  LatticeGeometry& g = out.geometry;
  g.spacing = Vec3(len / (planes - 1), step, world.spacing.z());
  g.origin = Vec3(0, -halfWidth * step, world.origin.z());
  g.shape = Index3(planes, 2 * halfWidth + 1, world.shape[2]);
  const auto level = [&](double z) { return int(std::lround((z - g.origin.z()) / g.spacing.z())); };
  out.start = Index3(0, halfWidth, level(a.z()));
  out.goal = Index3(planes - 1, halfWidth, level(b.z()));
  return g.contains(out.start) && g.contains(out.goal);
}

/// Lateral half-width [m] of the corridor that holds the points around the chord a → b.
inline double corridorHalfWidth(const Vec3& a, const Vec3& b, const std::vector<Vec3>& points) {
  const Eigen::Vector2d h(b.x() - a.x(), b.y() - a.y());
  const double len = h.norm();
  if (len == 0) return 0;
  double w = 0;
  for (const Vec3& p : points) {
    const Eigen::Vector2d d(p.x() - a.x(), p.y() - a.y());
    w = std::max(w, std::abs(h.x() * d.y() - h.y() * d.x()) / len);
  }
  return w;
}

}  // namespace iaco3d
