// iaco3d — an OctoMap occupancy tree as a map source: node feasibility with a vehicle clearance,
// a policy for unknown space, exact segment checks and the lattice built from the tree.
//
// The only header of include/iaco3d that includes octomap/. The lattice it builds flows through
// SearchGraph unchanged, so the safety grade S (eq. 3) comes from the same summed-volume code
// (safety.hpp) as for the bathymetry source.
//
// Geometry. Every octree node is an axis-aligned cube; a leaf is free or occupied (the tree's own
// occupancy threshold), and a child an inner node does not have is unknown space. A position p is
// free when it lies inside the bounds and no obstacle O satisfies dist(p, O) = 0 (p inside or on
// O) or dist(p, O) < clearance, where the obstacles are the occupied leaves (inside or outside
// the bounds) and, under UnknownSpace::kOccupied, the parts of unknown cubes inside the bounds.
// A segment is free when its ends lie inside the bounds and the same holds for the distance
// between the segment and every obstacle; that distance is computed exactly (piecewise quadratic
// in the segment parameter), so nothing is sampled.
#pragma once

#include <octomap/AbstractOcTree.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "iaco3d/core/files.hpp"
#include "iaco3d/core/options.hpp"
#include "iaco3d/core/types.hpp"
#include "iaco3d/maps/distance_field.hpp"
#include "iaco3d/maps/map_traits.hpp"
#include "iaco3d/maps/octomap_options.hpp"
#include "iaco3d/maps/printable.hpp"
#include "iaco3d/search/lattice.hpp"

namespace iaco3d {

/// What covers a cube of space in the tree.
enum class Occupancy : std::uint8_t { kFree, kOccupied, kUnknown };

inline const char* toString(Occupancy o) {
  switch (o) {
    case Occupancy::kFree: return "free";
    case Occupancy::kOccupied: return "occupied";
    case Occupancy::kUnknown: return "unknown";
  }
  return "?";
}

namespace detail {

/// Squared distance [m²] between a point and a closed box (0 inside or on the box).
inline double pointBoxDist2(const Vec3& p, const Box3& b) {
  double s = 0;
  for (int a = 0; a < 3; ++a) {
    const double d = std::max({b.min[a] - p[a], 0.0, p[a] - b.max[a]});
    s += d * d;
  }
  return s;
}

/// The parameters in (0, 1) where the segment a + t·d crosses a face plane of `box`, with 0 and
/// 1, sorted; returns how many of `ts` are used.
inline int facePlaneCrossings(const Vec3& a, const Vec3& d, const Box3& box,
                              std::array<double, 8>& ts) {
  ts[0] = 0.0, ts[1] = 1.0;  // 1 stays last: every t inserted is < 1
  int n = 2;
  for (int ax = 0; ax < 3; ++ax) {
    if (d[ax] == 0) continue;
    for (double plane : {box.min[ax], box.max[ax]}) {
      const double t = (plane - a[ax]) / d[ax];
      if (!(t > 0 && t < 1)) continue;
      int m = n++;  // insertion keeps ts sorted
      for (; m > 1 && ts[m - 1] > t; --m) ts[m] = ts[m - 1];
      ts[m] = t;
    }
  }
  return n;
}

/// Minimum over [t0, t1] of the squared distance between a + t·d and `box`, for a piece of the
/// segment that crosses no face plane inside (t0, t1). On such a piece each axis is inside the
/// slab of the box or on one side of it throughout (decided at the piece's midpoint, away from
/// any plane), so the squared distance is f(t) = Σ (c + e·t)² over the outside axes. The minimum
/// is taken from f itself, never from a point a + t·d recomputed on a face (rounding would move
/// it just outside and turn a distance of 0 into 1e-30): a piece inside the box is at 0 exactly.
inline double pieceBoxDist2(const Vec3& a, const Vec3& d, const Box3& box, double t0, double t1) {
  const double tm = 0.5 * (t0 + t1);
  std::array<double, 3> c{}, e{};
  double A = 0, B = 0;  // f(t) = A t² + B t + C
  for (int ax = 0; ax < 3; ++ax) {
    const double p = a[ax] + tm * d[ax];
    if (p < box.min[ax])
      c[ax] = box.min[ax] - a[ax], e[ax] = -d[ax];
    else if (p > box.max[ax])
      c[ax] = a[ax] - box.max[ax], e[ax] = d[ax];
    else
      continue;  // inside the slab: contributes 0
    A += e[ax] * e[ax];
    B += 2 * c[ax] * e[ax];
  }
  const double t = A > 0 ? std::clamp(-B / (2 * A), t0, t1) : tm;
  double f = 0;
  for (int ax = 0; ax < 3; ++ax) {
    const double g = std::max(0.0, c[ax] + e[ax] * t);
    f += g * g;
  }
  return f;
}

/// Exact squared distance [m²] between the segment a–b and a closed box. Along the segment the
/// squared distance is convex and quadratic between the parameters where the segment crosses a
/// face plane of the box, so each piece's minimum is found in closed form (pieceBoxDist2).
inline double segmentBoxDist2(const Vec3& a, const Vec3& b, const Box3& box) {
  const Vec3 d = b - a;
  std::array<double, 8> ts{};
  const int n = facePlaneCrossings(a, d, box, ts);
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i + 1 < n && best > 0; ++i)
    best = std::min(best, pieceBoxDist2(a, d, box, ts[i], ts[i + 1]));
  return best;
}

/// The error of a damaged or refused octree file: names the file and the fault.
inline MapError octreeError(const std::string& path, const std::string& what) {
  return MapError("octree file '" + path + "': " + what);
}

// Header lines (the magic line, comments) and tokens (keywords, values) are bounded, so a
// file with no newline or whitespace (e.g. /dev/zero behind a link) is refused, never slurped.
constexpr std::size_t kMaxOctreeHeaderLine = 4096, kMaxOctreeToken = 64;

/// What an OctoMap header declares: the tree type, the resolution [m] and the node count.
struct OctreeHeader {
  std::string id;
  double res = NAN;
  long long size = -1;
};

/// Reads an OctoMap header's bounded lines, tokens and numbers from `in`.
struct OctreeHeaderReader {
  std::istream& in;
  const std::string& path;

  MapError fail(const std::string& what) const { return octreeError(path, what); }
  void line(std::string& out) {
    if (readLine(in, out, kMaxOctreeHeaderLine) == BoundedRead::kTooLong)
      throw fail("a header line is longer than " + detail::str(kMaxOctreeHeaderLine) +
                 " characters (damaged or not an OctoMap file)");
  }
  bool next(std::string& out) {
    const BoundedRead r = readToken(in, out, kMaxOctreeToken);
    if (r == BoundedRead::kTooLong)
      throw fail("a header token is longer than " + detail::str(kMaxOctreeToken) +
                 " characters ('" + detail::printable(out, 40) + "...')");
    return r == BoundedRead::kOk;
  }
  /// A value: one bounded token, all of it a number (strtoll / strtod), else failbit.
  template <class T>
  void number(T& value) {
    std::string v;
    if (!next(v)) return;
    char* end = nullptr;
    errno = 0;
    if constexpr (std::is_integral_v<T>)
      value = std::strtoll(v.c_str(), &end, 10);
    else
      value = std::strtod(v.c_str(), &end);
    if (end == v.c_str() || *end != '\0' || errno == ERANGE) in.setstate(std::ios::failbit);
  }
};

/// The first line must start with OctoMap's magic for the format (.bt binary, .ot full).
inline void readOctreeMagic(OctreeHeaderReader& r, bool binary) {
  const std::string magic = binary ? "# Octomap OcTree binary file" : "# Octomap OcTree file";
  std::string text;
  r.line(text);
  if (text.compare(0, magic.size(), magic) != 0)
    throw r.fail(std::string("not an OctoMap ") + (binary ? ".bt" : ".ot") +
                 " file: the first line must start with \"" + magic + "\"");
}

/// The keywords up to and including the 'data' line (comments skipped); any other keyword or a
/// keyword without a valid value is refused.
inline OctreeHeader readOctreeKeywords(OctreeHeaderReader& r) {
  OctreeHeader h;
  std::string token, text;
  bool data = false;
  while (!data && r.next(token)) {
    if (token[0] == '#') {
      r.line(text);
    } else if (token == "id") {
      if (!r.next(h.id)) r.in.setstate(std::ios::failbit);
    } else if (token == "size") {
      r.number(h.size);
    } else if (token == "res") {
      r.number(h.res);
    } else if (token == "data") {
      r.line(text);
      data = true;
    } else {
      throw r.fail("unknown header keyword '" + detail::printable(token) + "'");
    }
    if (!r.in) throw r.fail("header keyword '" + detail::printable(token) + "' has no valid value");
  }
  if (!data) throw r.fail("the header has no 'data' line");
  return h;
}

/// An occupancy tree (OcTree) with a finite resolution > 0 and at least one node.
inline void checkOctreeHeader(const OctreeHeader& h, const std::string& path) {
  if (h.id != "OcTree")
    throw octreeError(path, "holds a tree of type '" + detail::printable(h.id) +
                                "'; iaco3d reads OcTree (occupancy) files only");
  if (!(h.res > 0) || !std::isfinite(h.res))
    throw octreeError(path, "resolution " + detail::str(h.res) + " must be a finite number > 0 m");
  if (h.size < 0) throw octreeError(path, "the header has no valid 'size'");
  if (h.size == 0)
    throw octreeError(path, "the tree is empty (size 0): it holds no free or occupied voxel");
}

/// Walks an OctoMap node structure without building anything and counts the nodes; depth 0 is
/// the root, 16 the finest.
struct OctreeNodeWalker {
  std::istream& in;
  bool binary;
  const std::string& path;
  long long nodes = 0;

  /// A binary node: 2 bits per child (0 unknown, 1 free, 2 occupied, 3 inner); returns the
  /// inner children as bits.
  unsigned binaryChildren(int depth) {
    unsigned char c[2];
    if (!in.read(reinterpret_cast<char*>(c), 2)) throw octreeError(path, "truncated node data");
    unsigned children = 0;  // bit i: child i is a node whose data follows
    for (int i = 0; i < 8; ++i) {
      const unsigned bits = (c[i / 4] >> (2 * (i % 4))) & 3u;
      if (bits == 3)
        children |= 1u << i;  // an inner node
      else if (bits != 0)
        ++nodes;  // a free (1) or occupied (2) leaf
    }
    if (children && depth + 1 >= 16)
      throw octreeError(path,
                        "an inner node lies at depth 16, below the finest level (damaged data)");
    return children;
  }
  /// A full node: a finite occupancy value and a byte of children.
  unsigned fullChildren(int depth) {
    float value;
    unsigned char c;
    if (!in.read(reinterpret_cast<char*>(&value), sizeof value) ||
        !in.read(reinterpret_cast<char*>(&c), 1))
      throw octreeError(path, "truncated node data");
    if (!std::isfinite(value)) throw octreeError(path, "a node has a non-finite occupancy value");
    const unsigned children = c;
    if (children && depth >= 16)
      throw octreeError(path, "a node lies deeper than the 16 levels of an OcTree (damaged data)");
    return children;
  }
  void node(int depth) {
    ++nodes;
    const unsigned children = binary ? binaryChildren(depth) : fullChildren(depth);
    for (int i = 0; i < 8; ++i)
      if (children & (1u << i)) node(depth + 1);
  }
};

/// Checks an OctoMap file (.bt or .ot) before OctoMap parses it: header, tree type, resolution,
/// node structure (no node below depth 16, no truncation, node count as declared, finite
/// occupancies). OctoMap's own readers trust the data and recurse without a depth limit, so a
/// damaged file could otherwise crash the process. Throws MapError naming the file and the fault.
/// Only a regular file is opened (a device, FIFO, directory or socket is refused by name first),
/// and every header line and token is bounded (kMaxOctreeHeaderLine, kMaxOctreeToken).
inline void checkOctreeFile(const std::string& path, bool binary) {
  requireRegularFile(path, "octree file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MapError("cannot open octree file '" + path + "'");
  OctreeHeaderReader reader{in, path};
  readOctreeMagic(reader, binary);
  const OctreeHeader header = readOctreeKeywords(reader);
  checkOctreeHeader(header, path);
  OctreeNodeWalker walker{in, binary, path};
  walker.node(0);
  if (walker.nodes != header.size)
    throw octreeError(path, "the header declares " + detail::str(header.size) +
                                " nodes but the data holds " + detail::str(walker.nodes));
}

}  // namespace detail

/// Reads an occupancy octree from a binary (.bt) or full (.ot) OctoMap file, by extension.
/// Throws MapError for an unreadable file, another format or tree type, damaged data or an
/// empty tree.
inline std::shared_ptr<octomap::OcTree> readOcTree(const std::string& path) {
  const auto dot = path.find_last_of('.');
  std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  if (ext != "bt" && ext != "ot")
    throw MapError("octree file '" + path + "' must end in .bt (binary) or .ot (full) OctoMap");
  detail::checkOctreeFile(path, ext == "bt");
  // What passed the check OctoMap reads; should it still refuse, it says why on std::cerr.
  if (ext == "bt") {
    auto tree = std::make_shared<octomap::OcTree>(0.1);
    if (!tree->readBinary(path))
      throw MapError("octree file '" + path + "': OctoMap cannot read it (see its message)");
    return tree;
  }
  std::unique_ptr<octomap::AbstractOcTree> any(octomap::AbstractOcTree::read(path));
  if (!any) throw MapError("octree file '" + path + "': OctoMap cannot read it (see its message)");
  auto* tree = dynamic_cast<octomap::OcTree*>(any.get());
  if (!tree)
    throw MapError("octree file '" + path + "' holds a " + detail::printable(any->getTreeType()) +
                   "; iaco3d reads OcTree (occupancy) files only");
  any.release();
  return std::shared_ptr<octomap::OcTree>(tree);
}

/// The OctoMap map source (models the map concept of lattice.hpp).
class OctomapMap {
 public:
  static constexpr int kDepth = 16;  ///< levels of an OcTree: depth 16 cells are single voxels

  /// Wraps a tree. `bounds` is the planning region [m]; by default the metric bounding box of the
  /// tree's known (free or occupied) leaves. Throws MapError for an empty tree, InvalidInput for
  /// bad options or bounds.
  explicit OctomapMap(std::shared_ptr<const octomap::OcTree> tree, OctomapOptions opts = {},
                      std::optional<Box3> bounds = std::nullopt)
      : tree_(std::move(tree)), opts_(opts) {
    if (!tree_) throw InvalidInput("OctomapMap: the tree pointer is null");
    opts_.validate();
    res_ = tree_->getResolution();
    if (!(res_ > 0) || !std::isfinite(res_))
      throw MapError("octree resolution " + detail::str(res_) + " must be a finite number > 0 m");
    if (int(tree_->getTreeDepth()) != kDepth)
      throw MapError("octree depth " + detail::str(tree_->getTreeDepth()) + " is not 16");
    if (!tree_->getRoot() || tree_->size() == 0)
      throw MapError("the octree is empty: it holds no free or occupied voxel");
    const double half = res_ * double(1 << (kDepth - 1));
    root_ = Box3{Vec3::Constant(-half), Vec3::Constant(half)};
    double x0, y0, z0, x1, y1, z1;
    tree_->getMetricMin(x0, y0, z0);
    tree_->getMetricMax(x1, y1, z1);
    known_ = Box3{Vec3(x0, y0, z0), Vec3(x1, y1, z1)};
    bounds_ = bounds ? *bounds : known_;
    if (!bounds_.min.allFinite() || !bounds_.max.allFinite() || !bounds_.solid())
      throw InvalidInput("bounds " + detail::str(bounds_.min) + " .. " + detail::str(bounds_.max) +
                         " are invalid: each min must be finite and less than its max");
    if (!(bounds_.min.array() >= root_.min.array()).all() ||
        !(bounds_.max.array() <= root_.max.array()).all())
      throw InvalidInput("bounds " + detail::str(bounds_.min) + " .. " + detail::str(bounds_.max) +
                         " reach beyond the space the tree can address (" +
                         detail::str(root_.min.x()) + " .. " + detail::str(root_.max.x()) +
                         " m on each axis at resolution " + detail::str(res_) + " m)");
  }

  const octomap::OcTree& tree() const { return *tree_; }
  const OctomapOptions& options() const { return opts_; }
  /// The planning region [m]: lattice nodes and path ends must lie inside it.
  const Box3& bounds() const { return bounds_; }
  /// Metric bounding box of the tree's known leaves [m].
  const Box3& knownBox() const { return known_; }
  double resolution() const { return res_; }

  // --- the map concept -------------------------------------------------------------------------
  bool isFree(const Vec3& p) const {
    if (!p.allFinite() || !bounds_.contains(p)) return false;
    bool blocked = false;
    const Box3 reach = around(p, p);
    descend(
        reach, [&](const Box3& cell) { return !blocked && detail::pointBoxDist2(p, cell) <= c2(); },
        [&](const Box3& cell, Occupancy o) {
          Box3 ob;
          if (obstacle(cell, o, ob) && blocks(detail::pointBoxDist2(p, ob))) blocked = true;
        });
    return !blocked;
  }

  /// Exact. Once the map has answered kFieldAfterQueries segment queries (so that building the
  /// distance field pays off: a few queries never build it), a segment whose every point the
  /// field proves far enough from every obstacle is free at once; any other goes through the
  /// exact test. The answer is the same either way.
  bool isSegmentFree(const Vec3& a, const Vec3& b) const {
    if (!a.allFinite() || !b.allFinite() || !bounds_.contains(a) || !bounds_.contains(b))
      return false;
    if (fieldPaysOff() && provenFreeByField(a, b)) return true;
    return isSegmentFreeExactly(a, b);
  }

  /// Segment queries answered by the exact test alone before the distance field is built.
  static constexpr long long kFieldAfterQueries = 4096;
  /// Whether the distance field has been built (by isSegmentFree or provenFreeByField).
  bool fieldBuilt() const { return lazy_->built.load(std::memory_order_acquire); }

  /// True when the distance field alone proves every point of the segment a–b (inside the
  /// bounds) free: sphere tracing on the field's exact sample distances keeps the clearance (and
  /// a positive distance) at every point. False says nothing.
  bool provenFreeByField(const Vec3& a, const Vec3& b) const {
    return field().segmentClears(a, b, opts_.clearance);
  }

  /// The exact test alone: the distance between the segment and every obstacle the tree holds
  /// near it, in closed form (segmentBoxDist2).
  bool isSegmentFreeExactly(const Vec3& a, const Vec3& b) const {
    if (!a.allFinite() || !b.allFinite() || !bounds_.contains(a) || !bounds_.contains(b))
      return false;
    bool blocked = false;
    const Box3 reach = around(a, b);
    descend(
        reach,
        [&](const Box3& cell) {
          return !blocked && cell.overlaps(reach) && detail::segmentBoxDist2(a, b, cell) <= c2();
        },
        [&](const Box3& cell, Occupancy o) {
          Box3 ob;
          if (obstacle(cell, o, ob) && blocks(detail::segmentBoxDist2(a, b, ob))) blocked = true;
        });
    return !blocked;
  }

  /// "" when free, else why not: outside the bounds, inside occupied or unknown space, or too
  /// close to it (naming the nearest such voxel).
  std::string whyNotFree(const Vec3& p) const {
    if (!p.allFinite()) return "the position is not finite";
    if (!bounds_.contains(p))
      return "it lies outside the bounds (x " + range(0) + ", y " + range(1) + ", z " + range(2) +
             " m)";
    double best = std::numeric_limits<double>::infinity();
    Box3 bestBox;
    Occupancy bestKind = Occupancy::kFree;
    const Box3 reach = around(p, p);
    descend(
        reach, [&](const Box3& cell) { return detail::pointBoxDist2(p, cell) <= c2(); },
        [&](const Box3& cell, Occupancy o) {
          Box3 ob;
          if (!obstacle(cell, o, ob)) return;
          const double d2 = detail::pointBoxDist2(p, ob);
          if (blocks(d2) && d2 < best) best = d2, bestBox = ob, bestKind = o;
        });
    if (!std::isfinite(best)) return "";
    const std::string what =
        bestKind == Occupancy::kOccupied
            ? "occupied voxel " + detail::str(bestBox.min) + " .. " + detail::str(bestBox.max)
            : "unknown space " + detail::str(bestBox.min) + " .. " + detail::str(bestBox.max) +
                  " (unknown space counts as occupied; the option unknown = free plans through it)";
    if (best == 0) return "it is inside or on the boundary of " + what;
    return "it is " + detail::str(std::sqrt(best)) + " m from " + what +
           ", less than the clearance " + detail::str(opts_.clearance) + " m";
  }

  // --- lattices over the bounds ------------------------------------------------------------------
  /// Nodes every `spacing` [m] over the bounds, half a spacing (or more, centred) inside them:
  /// with spacing = resolution and bounds on voxel boundaries the nodes are the voxel centres.
  LatticeGeometry geometryWithSpacing(const Vec3& spacing) const {
    if (!spacing.allFinite() || (spacing.array() <= 0).any())
      throw InvalidInput("spacing " + detail::str(spacing) +
                         " is invalid: each component must be a finite number > 0 m");
    const Vec3 ext = bounds_.max - bounds_.min;
    Eigen::Array3d n;
    for (int a = 0; a < 3; ++a) n[a] = std::max(1.0, std::floor(ext[a] / spacing[a] + 1e-9));
    if (n.prod() > double(LatticeGeometry::kMaxNodes))
      throw InvalidInput("spacing " + detail::str(spacing) + " gives " + detail::str(n.prod()) +
                         " nodes; at most " + detail::str(LatticeGeometry::kMaxNodes) +
                         " are allowed (use a coarser spacing)");
    LatticeGeometry g;
    g.spacing = spacing;
    g.shape = n.cast<int>();
    g.origin = bounds_.min + (ext.array() - (n - 1) * spacing.array()).matrix() / 2;
    return g;
  }

  /// Largest default lattice [nodes]: at the tree's resolution up to here. The budget: a whole
  /// request on the 10^6-node harbour (edge checks, 1 m clearance) takes about a second on two
  /// cores (docs/octomap.md, "Scale"); past it, time and memory grow with the nodes.
  static constexpr long long kDefaultMaxNodes = 1000000;

  /// The CLI's default lattice: the spacing is the tree resolution times the smallest whole
  /// factor that keeps the lattice within `maxNodes` nodes (the resolution itself wherever the
  /// lattice at it fits).
  LatticeGeometry defaultGeometry(long long maxNodes = kDefaultMaxNodes) const {
    if (maxNodes < 1) throw InvalidInput("maxNodes = " + detail::str(maxNodes) + " must be >= 1");
    const Vec3 ext = bounds_.max - bounds_.min;
    const auto nodes = [&](double f) {  // as geometryWithSpacing counts them; falls as f grows
      double n = 1;
      for (int a = 0; a < 3; ++a) n *= std::max(1.0, std::floor(ext[a] / (res_ * f) + 1e-9));
      return n;
    };
    const double cap = double(maxNodes);
    double f = std::max(1.0, std::floor(std::cbrt(nodes(1) / cap)));  // near the answer
    while (f > 1 && nodes(f - 1) <= cap) --f;
    while (nodes(f) > cap) ++f;
    return geometryWithSpacing(Vec3::Constant(res_ * f));
  }

  /// The lattice over `g`, its feasibility exactly that of isFree() at every node, computed from
  /// the obstacles rather than node by node: each obstacle leaf (and each unknown cube, under
  /// the safe policy) marks the nodes within the clearance of it, found from its index range.
  /// Cost: the tree nodes near the lattice plus, per obstacle, the nodes of its box grown by the
  /// clearance.
  Lattice lattice(const LatticeGeometry& g) const {
    g.validate();
    FeasibilityTensor f = nodesInsideBounds(g);
    const std::array<std::vector<double>, 3> coord = nodeCoordinates(g);
    const Box3 reach = around(g.position(Index3::Zero()), g.position(g.shape - 1));
    std::array<std::vector<double>, 3> d2;  // per-axis squared distances, reused
    descend(
        reach, [&](const Box3& cell) { return cell.overlaps(reach); },
        [&](const Box3& cell, Occupancy o) {
          Box3 ob;
          Index3 lo, hi;
          if (obstacle(cell, o, ob) && nodesNearObstacle(g, coord, ob, lo, hi, d2))
            clearNodesNearObstacle(g, ob, lo, hi, d2, f);
        });
    return Lattice(g, std::move(f));
  }

  /// Visits the tree's cells overlapping `region` [m]: calls leaf(cube, occupancy) for every
  /// leaf and every unknown cube (a child that does not exist) in the cells that keep(cube)
  /// accepts. The descent starts at the deepest node that contains the whole region.
  template <class Keep, class Leaf>
  void descend(const Box3& region, Keep&& keep, Leaf&& leaf) const {
    const octomap::OcTreeNode* node = tree_->getRoot();
    std::array<int, 3> kmin{0, 0, 0};
    std::array<int, 3> klo, khi;
    for (int a = 0; a < 3; ++a) {
      klo[a] = lowestKeyAt(region.min[a]);
      khi[a] = highestKeyAt(region.max[a]);
    }
    int depth = 0;
    while (depth < kDepth && tree_->nodeHasChildren(node)) {
      const int bit = kDepth - 1 - depth;
      int child = 0;
      bool same = true;
      for (int a = 0; a < 3; ++a) {
        const int b = (klo[a] >> bit) & 1;
        same = same && b == ((khi[a] >> bit) & 1);
        child |= b << a;
      }
      if (!same) break;
      std::array<int, 3> ck = kmin;
      for (int a = 0; a < 3; ++a)
        if (child & (1 << a)) ck[a] += 1 << bit;
      if (!tree_->nodeChildExists(node, unsigned(child))) {
        const Box3 cube = cellBox(ck, depth + 1);
        if (keep(cube)) leaf(cube, Occupancy::kUnknown);
        return;
      }
      node = tree_->getNodeChild(node, unsigned(child));
      kmin = ck;
      ++depth;
    }
    const Box3 cube = cellBox(kmin, depth);
    if (keep(cube)) visit(node, kmin, depth, keep, leaf);
  }

 private:
  template <class Keep, class Leaf>
  void visit(const octomap::OcTreeNode* node, const std::array<int, 3>& kmin, int depth, Keep& keep,
             Leaf& leaf) const {
    if (depth == kDepth || !tree_->nodeHasChildren(node)) {
      leaf(cellBox(kmin, depth),
           tree_->isNodeOccupied(node) ? Occupancy::kOccupied : Occupancy::kFree);
      return;
    }
    const int half = 1 << (kDepth - 1 - depth);
    for (unsigned c = 0; c < 8; ++c) {
      std::array<int, 3> ck = kmin;
      for (int a = 0; a < 3; ++a)
        if (c & (1u << a)) ck[a] += half;
      const Box3 cube = cellBox(ck, depth + 1);
      if (!keep(cube)) continue;
      if (!tree_->nodeChildExists(node, c))
        leaf(cube, Occupancy::kUnknown);
      else
        visit(tree_->getNodeChild(node, c), ck, depth + 1, keep, leaf);
    }
  }

  /// The cube of the node at `depth` whose smallest key is `kmin`. Both faces come from face(),
  /// so cells of every depth share their faces bit for bit.
  Box3 cellBox(const std::array<int, 3>& kmin, int depth) const {
    const int size = 1 << (kDepth - depth);
    Box3 b;
    for (int a = 0; a < 3; ++a) {
      b.min[a] = face(kmin[a]);
      b.max[a] = face(kmin[a] + size);
    }
    return b;
  }
  /// The coordinate [m] of the lower face of the voxels with key n.
  double face(int n) const { return double(n - (1 << (kDepth - 1))) * res_; }
  static constexpr int kMaxKey = (1 << kDepth) - 1;
  /// The smallest key whose closed voxel contains x: on a face, the voxel below it, which
  /// touches x too (OctoMap's key, floor(x / res), would miss it). Clamped to the key range.
  int lowestKeyAt(double x) const {
    int n = keyEstimate(x);
    while (n > 0 && face(n) >= x) --n;
    while (n < kMaxKey && face(n + 1) < x) ++n;
    return n;
  }
  /// The largest key whose closed voxel contains x (on a face, the voxel above it).
  int highestKeyAt(double x) const {
    int n = keyEstimate(x);
    while (n < kMaxKey && face(n + 1) <= x) ++n;
    while (n > 0 && face(n) > x) --n;
    return n;
  }
  int keyEstimate(double x) const {
    const double k = std::floor(x / res_) + double(1 << (kDepth - 1));
    return int(std::clamp(k, 0.0, double(kMaxKey)));
  }
  /// The obstacle part of a cell, if any: an occupied leaf, or (safe policy) the part of an
  /// unknown cube inside the bounds at least a millionth of a voxel thick along every axis.
  /// (Bounds given as decimals, -2.7 at 0.3 m voxels, sit an ulp off the tree's faces,
  /// -9 · 0.3 = -2.6999999999999997: the sliver between them is rounding, not unknown space.)
  bool obstacle(const Box3& cell, Occupancy o, Box3& out) const {
    if (o == Occupancy::kOccupied) {
      out = cell;
      return true;
    }
    if (o == Occupancy::kUnknown && opts_.unknown == UnknownSpace::kOccupied) {
      out = cell.intersection(bounds_);
      return ((out.max - out.min).array() > 1e-6 * res_).all();
    }
    return false;
  }
  double clearance() const { return opts_.clearance; }
  /// The box spanned by a and b, grown by the clearance.
  Box3 around(const Vec3& a, const Vec3& b) const {
    const Vec3 c = Vec3::Constant(clearance());
    return {a.cwiseMin(b) - c, a.cwiseMax(b) + c};
  }
  double c2() const { return opts_.clearance * opts_.clearance; }
  /// An obstacle at squared distance d2 blocks: touching it, or closer than the clearance.
  bool blocks(double d2) const { return d2 <= 0 || d2 < c2(); }

  // --- lattice(): feasibility from the obstacles ------------------------------------------------
  /// 1 at the nodes of `g` inside the bounds, 0 elsewhere.
  FeasibilityTensor nodesInsideBounds(const LatticeGeometry& g) const {
    FeasibilityTensor f(g.shape[0], g.shape[1], g.shape[2]);
    for (int k = 0; k < g.shape[2]; ++k)
      for (int j = 0; j < g.shape[1]; ++j)
        for (int i = 0; i < g.shape[0]; ++i)
          f(i, j, k) = bounds_.contains(g.position(Index3(i, j, k))) ? 1 : 0;
    return f;
  }
  /// Node coordinates along each axis, exactly as g.position() gives them.
  static std::array<std::vector<double>, 3> nodeCoordinates(const LatticeGeometry& g) {
    std::array<std::vector<double>, 3> coord;
    for (int a = 0; a < 3; ++a) {
      coord[a].resize(std::size_t(g.shape[a]));
      for (int n = 0; n < g.shape[a]; ++n) {
        Index3 idx = Index3::Zero();
        idx[a] = n;
        coord[a][std::size_t(n)] = g.position(idx)[a];
      }
    }
    return coord;
  }
  /// The index range lo..hi of the nodes that may lie within the clearance of obstacle `ob`
  /// and, per axis, their squared distances to it (d2[a][n - lo[a]]); false when no node does.
  bool nodesNearObstacle(const LatticeGeometry& g, const std::array<std::vector<double>, 3>& coord,
                         const Box3& ob, Index3& lo, Index3& hi,
                         std::array<std::vector<double>, 3>& d2) const {
    const double c = clearance();
    for (int a = 0; a < 3; ++a) {
      const double l = (ob.min[a] - c - g.origin[a]) / g.spacing[a];
      const double h = (ob.max[a] + c - g.origin[a]) / g.spacing[a];
      lo[a] = int(std::max(0.0, std::ceil(l) - 1));
      hi[a] = int(std::min(double(g.shape[a] - 1), std::floor(h) + 1));
      if (hi[a] < lo[a]) return false;
      d2[a].resize(std::size_t(hi[a] - lo[a] + 1));
      for (int n = lo[a]; n <= hi[a]; ++n) {
        const double x = coord[a][std::size_t(n)];
        const double d = std::max({ob.min[a] - x, 0.0, x - ob.max[a]});
        d2[a][std::size_t(n - lo[a])] = d * d;
      }
    }
    return true;
  }
  /// Marks infeasible the nodes in lo..hi closer to obstacle `ob` than the clearance. Squared
  /// distances well away from cc are decided from the per-axis terms d2; those within a relative
  /// 1e-9 of it by the very test isFree() uses, so the two agree bit for bit.
  void clearNodesNearObstacle(const LatticeGeometry& g, const Box3& ob, const Index3& lo,
                              const Index3& hi, const std::array<std::vector<double>, 3>& d2,
                              FeasibilityTensor& f) const {
    const double cc = c2();
    const double ccLo = cc * (1 - 1e-9), ccHi = cc * (1 + 1e-9);
    for (int k = lo[2]; k <= hi[2]; ++k)
      for (int j = lo[1]; j <= hi[1]; ++j) {
        const double yz = d2[1][std::size_t(j - lo[1])] + d2[2][std::size_t(k - lo[2])];
        if (yz > 0 && yz > ccHi) continue;  // the whole row keeps the clearance
        for (int i = lo[0]; i <= hi[0]; ++i) {
          std::uint8_t& v = f(i, j, k);
          if (!v) continue;
          const double dd = yz + d2[0][std::size_t(i - lo[0])];
          if (dd == 0 || dd < ccLo)
            v = 0;
          else if (dd <= ccHi && blocks(detail::pointBoxDist2(g.position(Index3(i, j, k)), ob)))
            v = 0;
        }
      }
  }
  std::string range(int a) const {
    return detail::str(bounds_.min[a]) + " .. " + detail::str(bounds_.max[a]);
  }

  /// Largest distance field [samples]: coarser samples (resolution · 2^(k−1)) beyond it.
  static constexpr long long kMaxFieldSamples = 1LL << 24;

  /// The distance field over the bounds grown by the clearance and two voxels, sampled at the
  /// voxel faces and centres (half the resolution) when that fits kMaxFieldSamples; built once,
  /// on first use, by whichever thread asks first.
  const detail::DistanceField& field() const {
    std::call_once(lazy_->once, [&] {
      lazy_->field = std::make_unique<detail::DistanceField>(buildField());
      lazy_->built.store(true, std::memory_order_release);
    });
    return *lazy_->field;
  }
  detail::DistanceField buildField() const {
    double s = res_;  // the field's cell: samples at its faces and centre
    Vec3 lo, hi;
    Eigen::Array3i n;
    for (;;) {
      const double margin = opts_.clearance + 2 * s;
      lo = ((bounds_.min.array() - margin) / s).floor() * s;
      hi = ((bounds_.max.array() + margin) / s).ceil() * s;
      n = (2 * ((hi - lo).array() / s).round()).cast<int>().max(1) + 1;
      if (double(n[0]) * n[1] * n[2] <= double(kMaxFieldSamples)) break;
      s *= 2;
    }
    detail::DistanceField f(lo, s / 2, n);
    descend(
        Box3{lo, hi},
        [&](const Box3& cell) {
          return cell.overlaps(Box3{lo, hi});
        },
        [&](const Box3& cell, Occupancy o) {
          Box3 ob;
          if (obstacle(cell, o, ob)) f.mark(ob.min, ob.max);
        });
    f.finish();
    return f;
  }

  struct LazyField {
    std::once_flag once;
    std::unique_ptr<detail::DistanceField> field;
    std::atomic<long long> queries{0};  ///< segment queries so far (kFieldAfterQueries)
    std::atomic<bool> built{false};
  };
  bool fieldPaysOff() const {
    return lazy_->queries.load(std::memory_order_relaxed) >= kFieldAfterQueries ||
           lazy_->queries.fetch_add(1, std::memory_order_relaxed) >= kFieldAfterQueries;
  }

  std::shared_ptr<const octomap::OcTree> tree_;
  OctomapOptions opts_;
  double res_ = 0;
  Box3 root_, known_, bounds_;
  std::shared_ptr<LazyField> lazy_ = std::make_shared<LazyField>();  // shared by copies
};

static_assert(IsMap<OctomapMap>::value, "OctomapMap must model the map concept of lattice.hpp");

/// OctoMap trees: the tree's own frame, drawn as its occupied voxels (maps/map_traits.hpp).
template <>
struct MapTraits<OctomapMap> {
  static constexpr const char* kFrame = "octomap";
  static constexpr MapCells kCells = MapCells::kOctree;
  /// The planning bounds (by default the tree's known box).
  static Box3 bounds(const OctomapMap& m) { return m.bounds(); }
  static const OctomapMap& octree(const OctomapMap& m) { return m; }
};

}  // namespace iaco3d
