// iaco3d ROS front end — the RViz markers (see map_markers.hpp).
#include "map_markers.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <unordered_set>

#include <Eigen/Geometry>

#include "iaco3d/refine/geometry.hpp"

namespace iaco3d::ros1 {
namespace {

std_msgs::ColorRGBA rgba(double r, double g, double b, double a = 1) {
  std_msgs::ColorRGBA c;
  c.r = float(r), c.g = float(g), c.b = float(b), c.a = float(a);
  return c;
}

/// Piecewise-linear colour ramp through `stops` (equally spaced over t in [0, 1]).
template <std::size_t N>
std_msgs::ColorRGBA ramp(const std::array<std::array<double, 3>, N>& stops, double t) {
  t = std::clamp(std::isfinite(t) ? t : 0.5, 0.0, 1.0) * double(N - 1);
  const std::size_t i = std::min(std::size_t(t), N - 2);
  const double f = t - double(i);
  const auto mix = [&](int c) { return (1 - f) * stops[i][c] + f * stops[i + 1][c]; };
  return rgba(mix(0), mix(1), mix(2));
}

visualization_msgs::Marker blankMarker(const MarkerView& view, const char* ns, int type) {
  visualization_msgs::Marker m;
  m.header.frame_id = view.frames.frame_id;
  m.header.stamp = view.stamp;
  m.ns = ns;
  m.id = 0;
  m.type = type;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1;
  m.scale.x = m.scale.y = m.scale.z = 1;
  m.color = rgba(1, 1, 1);
  return m;
}

visualization_msgs::Marker deleteAll(const MarkerView& view) {
  visualization_msgs::Marker m = blankMarker(view, "", visualization_msgs::Marker::CUBE);
  m.action = visualization_msgs::Marker::DELETEALL;
  return m;
}

/// Sample positions along one grid axis: 0, s, 2s, ... and always the last cell.
std::vector<int> samples(int n, int stride) {
  std::vector<int> v;
  for (int i = 0; i < n; i += stride) v.push_back(i);
  if (v.back() != n - 1) v.push_back(n - 1);
  return v;
}

/// The water-depth range of a grid [m, positive down]: (shallowest, deepest) finite water cell.
std::pair<double, double> depthRange(const BathymetryGrid& grid) {
  double lo = kInf, hi = -kInf;
  for (Eigen::Index c = 0; c < grid.elevation.size(); ++c) {
    const double z = grid.elevation(c);
    if (std::isfinite(z) && z <= 0) lo = std::min(lo, -z), hi = std::max(hi, -z);
  }
  return {lo, hi};
}

double highestLand(const BathymetryGrid& grid) {
  double hi = 0;
  for (Eigen::Index c = 0; c < grid.elevation.size(); ++c)
    if (std::isfinite(grid.elevation(c))) hi = std::max(hi, grid.elevation(c));
  return hi;
}

/// The decimated seabed: sampled cell centres (grid_frame) and their elevations (NaN: NODATA).
struct SampledSeabed {
  std::vector<int> is, js;
  Eigen::ArrayXXd z;  ///< (is.size(), js.size())
  const BathymetryGrid* grid = nullptr;

  Vec3 at(std::size_t a, std::size_t b, double elevation) const {
    return Vec3(grid->xll + (is[a] + 0.5) * grid->cell, grid->yll + (js[b] + 0.5) * grid->cell,
                elevation);
  }
};

SampledSeabed sample(const BathymetryGrid& grid) {
  SampledSeabed s;
  s.grid = &grid;
  const int stride = seabedStride(grid.ncols(), grid.nrows());
  s.is = samples(grid.ncols(), stride);
  s.js = samples(grid.nrows(), stride);
  s.z.resize(Eigen::Index(s.is.size()), Eigen::Index(s.js.size()));
  for (std::size_t a = 0; a < s.is.size(); ++a)
    for (std::size_t b = 0; b < s.js.size(); ++b)
      s.z(Eigen::Index(a), Eigen::Index(b)) = grid.elevation(s.is[a], s.js[b]);
  return s;
}

/// 1 on flat ground, down to 0.55 on a slope facing away from a light in the north-west, 35° up:
/// the relief reads even where the colour barely changes. Slopes of the exaggerated surface.
double shade(const SampledSeabed& s, std::size_t a, std::size_t b, double exaggeration) {
  const auto z = [&](std::size_t i, std::size_t j) {
    const double v = s.z(Eigen::Index(i), Eigen::Index(j));
    return std::isfinite(v) ? v : s.z(Eigen::Index(a), Eigen::Index(b));
  };
  const std::size_t a0 = a ? a - 1 : a, a1 = std::min(a + 1, s.is.size() - 1);
  const std::size_t b0 = b ? b - 1 : b, b1 = std::min(b + 1, s.js.size() - 1);
  const double dx = (s.is[a1] - s.is[a0]) * s.grid->cell, dy = (s.js[b1] - s.js[b0]) * s.grid->cell;
  const double gx = dx > 0 ? exaggeration * (z(a1, b) - z(a0, b)) / dx : 0;
  const double gy = dy > 0 ? exaggeration * (z(a, b1) - z(a, b0)) / dy : 0;
  const Vec3 n = Vec3(-gx, -gy, 1).normalized(), light = Vec3(-1, 1, 2).normalized();
  const double flat = Vec3(0, 0, 1).dot(light);
  return std::clamp(0.55 + 0.45 * n.dot(light) / flat, 0.55, 1.0);
}

std_msgs::ColorRGBA shaded(std_msgs::ColorRGBA c, double f) {
  c.r = float(c.r * f), c.g = float(c.g * f), c.b = float(c.b * f);
  return c;
}

std::string metres(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0f m", v);
  return buf;
}

}  // namespace

geometry_msgs::Point MarkerView::placeOutput(const Vec3& output) const {
  geometry_msgs::Point p;
  p.x = output.x(), p.y = output.y(), p.z = exaggeration * output.z();
  return p;
}

std_msgs::ColorRGBA depthColour(double t) {
  static const std::array<std::array<double, 3>, 5> kDeep{{{0.99, 0.99, 0.80},
                                                           {0.55, 0.83, 0.66},
                                                           {0.24, 0.60, 0.65},
                                                           {0.22, 0.33, 0.58},
                                                           {0.16, 0.11, 0.30}}};
  return ramp(kDeep, t);
}

std_msgs::ColorRGBA landColour(double t) {
  static const std::array<std::array<double, 3>, 3> kLand{
      {{0.33, 0.50, 0.20}, {0.55, 0.50, 0.30}, {0.80, 0.70, 0.50}}};
  return ramp(kLand, t);
}

// Dark grey, a little lighter than RViz's background (48, 48, 48): NODATA reads as "nothing
// known here" without drawing the eye away from the water and the path.
std_msgs::ColorRGBA noDataColour() { return rgba(0.27, 0.27, 0.29); }

int seabedStride(int ncols, int nrows, std::size_t maxTriangles) {
  const auto triangles = [&](long long s) {
    const long long qx = (ncols - 2 + s) / s, qy = (nrows - 2 + s) / s;  // ceil((n-1)/s)
    return 2 * std::max(qx, 0LL) * std::max(qy, 0LL);
  };
  long long s = 1;
  while (triangles(s) > (long long)maxTriangles) ++s;  // at most ~sqrt(cells) steps
  return int(s);
}

visualization_msgs::Marker seabedMesh(const BathymetryGrid& grid, const MarkerView& view) {
  visualization_msgs::Marker m =
      blankMarker(view, "seabed", visualization_msgs::Marker::TRIANGLE_LIST);
  const SampledSeabed s = sample(grid);
  const auto [shallow, deep] = depthRange(grid);
  const double land = highestLand(grid);
  const auto colour = [&](double z) {
    if (z > 0) return landColour(land > 0 ? z / land : 0);
    return depthColour(deep > shallow ? (-z - shallow) / (deep - shallow) : 0.5);
  };
  const auto vertex = [&](std::size_t a, std::size_t b, bool noData) {
    const double z = s.z(Eigen::Index(a), Eigen::Index(b));
    m.points.push_back(view.place(s.at(a, b, noData ? 0.0 : z)));
    m.colors.push_back(noData ? noDataColour()
                              : shaded(colour(z), shade(s, a, b, view.exaggeration)));
  };
  for (std::size_t a = 0; a + 1 < s.is.size(); ++a)
    for (std::size_t b = 0; b + 1 < s.js.size(); ++b) {
      const bool noData = !std::isfinite(s.z(Eigen::Index(a), Eigen::Index(b))) ||
                          !std::isfinite(s.z(Eigen::Index(a + 1), Eigen::Index(b))) ||
                          !std::isfinite(s.z(Eigen::Index(a), Eigen::Index(b + 1))) ||
                          !std::isfinite(s.z(Eigen::Index(a + 1), Eigen::Index(b + 1)));
      for (const auto& [da, db] : {std::pair{0, 0}, {1, 0}, {1, 1}, {0, 0}, {1, 1}, {0, 1}})
        vertex(a + da, b + db, noData);
    }
  assert(m.points.size() / 3 <= kMaxSeabedTriangles);
  if (m.points.empty()) m.action = visualization_msgs::Marker::DELETE;
  return m;
}

double markerWidth(const LatticeGeometry& g) {
  const Vec3 extent = g.spacing.cwiseProduct((g.shape - 1).cast<double>().matrix());
  return std::max(0.05 * std::min(g.spacing.x(), g.spacing.y()),
                  std::max(extent.x(), extent.y()) / 250);
}

visualization_msgs::Marker latticeBox(const LatticeGeometry& g, const MarkerView& view) {
  visualization_msgs::Marker m = blankMarker(view, "bounds", visualization_msgs::Marker::LINE_LIST);
  const Vec3 lo = g.origin - g.spacing / 2, hi = g.position(g.shape - 1) + g.spacing / 2;
  for (int a = 0; a < 3; ++a)
    for (int c = 0; c < 4; ++c) {  // the 4 edges along axis a
      Vec3 p = lo;
      const int b1 = (a + 1) % 3, b2 = (a + 2) % 3;
      if (c & 1) p[b1] = hi[b1];
      if (c & 2) p[b2] = hi[b2];
      Vec3 q = p;
      q[a] = hi[a];
      m.points.push_back(view.place(p));
      m.points.push_back(view.place(q));
    }
  m.scale.x = markerWidth(g) / 2;
  m.color = rgba(0.85, 0.85, 0.85, 0.8);
  return m;
}

visualization_msgs::Marker legend(const std::string& text, const LatticeGeometry& g,
                                  const MarkerView& view) {
  visualization_msgs::Marker m =
      blankMarker(view, "legend", visualization_msgs::Marker::TEXT_VIEW_FACING);
  const Vec3 lo = g.origin - g.spacing / 2, hi = g.position(g.shape - 1) + g.spacing / 2;
  const Vec3 extent = hi - lo;
  const double height = std::max(extent.x(), extent.y()) / 34;
  const Vec3 at((lo.x() + hi.x()) / 2, hi.y(), hi.z());
  m.pose.position = view.place(at);
  m.pose.position.z += 2 * height;
  m.scale.z = height;
  m.text = text;
  return m;
}

#ifdef IACO3D_HAVE_OCTOMAP
namespace {

/// Occupied voxels merged into cubes of 2^level voxels per axis, as octree keys >> level packed
/// into 48 bits; false when there are more than maxCubes (then `bins` is incomplete).
bool occupiedBins(const octomap::OcTree& tree, int level, std::size_t maxCubes,
                  std::unordered_set<std::uint64_t>& bins) {
  bins.clear();
  const double res = tree.getResolution();
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const double size = it.getSize();
    const long long n = std::max(1LL, std::llround(size / res));  // voxels per axis of this leaf
    const octomap::point3d c = it.getCoordinate();
    const double off = size / 2 - res / 2;
    const octomap::OcTreeKey k0 = tree.coordToKey(
        octomap::point3d(float(c.x() - off), float(c.y() - off), float(c.z() - off)));
    std::array<std::uint32_t, 3> b0, b1;
    for (int a = 0; a < 3; ++a)
      b0[a] = std::uint32_t(k0[a]) >> level, b1[a] = std::uint32_t(k0[a] + n - 1) >> level;
    for (std::uint64_t x = b0[0]; x <= b1[0]; ++x)
      for (std::uint64_t y = b0[1]; y <= b1[1]; ++y)
        for (std::uint64_t z = b0[2]; z <= b1[2]; ++z) {
          bins.insert(x | (y << 16) | (z << 32));
          if (bins.size() > maxCubes) return false;
        }
  }
  return true;
}

}  // namespace

visualization_msgs::Marker occupiedVoxels(const OctomapMap& map, const MarkerView& view,
                                          std::size_t maxCubes, int* levelOut) {
  visualization_msgs::Marker m = blankMarker(view, "voxels", visualization_msgs::Marker::CUBE_LIST);
  const octomap::OcTree& tree = map.tree();
  const double res = tree.getResolution();
  std::unordered_set<std::uint64_t> bins;
  int level = 0;
  while (level < OctomapMap::kDepth && !occupiedBins(tree, level, maxCubes, bins)) ++level;
  if (levelOut) *levelOut = level;
  const double side = res * double(1 << level);
  const auto centre = [&](std::uint64_t b) {  // key of the bin's first voxel, to metres
    const double first = double(b << level) - double(1 << (OctomapMap::kDepth - 1));
    return first * res + side / 2;
  };
  std::vector<Vec3> cubes;
  cubes.reserve(bins.size());
  for (std::uint64_t b : bins)
    cubes.emplace_back(centre(b & 0xffff), centre((b >> 16) & 0xffff), centre(b >> 32));
  std::sort(cubes.begin(), cubes.end(), [](const Vec3& p, const Vec3& q) {
    return std::lexicographical_compare(p.data(), p.data() + 3, q.data(), q.data() + 3);
  });  // the same marker for the same tree, whatever the hash order
  double zlo = kInf, zhi = -kInf;
  for (const Vec3& p : cubes) zlo = std::min(zlo, p.z()), zhi = std::max(zhi, p.z());
  for (const Vec3& p : cubes) {
    m.points.push_back(view.place(p));
    m.colors.push_back(depthColour(zhi > zlo ? (zhi - p.z()) / (zhi - zlo) : 0.5));
  }
  m.scale.x = m.scale.y = side;
  m.scale.z = side * view.exaggeration;
  if (m.points.empty()) m.action = visualization_msgs::Marker::DELETE;
  return m;
}
#endif

namespace {

std::string exaggerationText(double e) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "vertical exaggeration x%g", e);
  return buf;
}

}  // namespace

std::string seabedLegend(const BathymetryGrid& grid, double exaggeration) {
  const auto [shallow, deep] = depthRange(grid);
  bool land = false, noData = false;
  for (Eigen::Index c = 0; c < grid.elevation.size(); ++c) {
    const double z = grid.elevation(c);
    land = land || (std::isfinite(z) && z > 0);
    noData = noData || !std::isfinite(z);
  }
  // Only what the mesh shows (no land or NODATA entry for a map without them), a line each.
  std::string text;
  if (std::isfinite(shallow))
    text +=
        "seabed depth " + metres(shallow) + " (light yellow) .. " + metres(deep) + " (dark blue)\n";
  if (land && noData)
    text += "land green-brown, NODATA dark grey (at sea level)\n";
  else if (land)
    text += "land green-brown\n";
  else if (noData)
    text += "NODATA dark grey (at sea level)\n";
  return text + exaggerationText(exaggeration);
}

namespace {

visualization_msgs::MarkerArray bathymetryMarkers(const BathymetryGrid& grid,
                                                  const LatticeGeometry& g,
                                                  const MarkerView& view) {
  visualization_msgs::MarkerArray arr;
  arr.markers.push_back(seabedMesh(grid, view));
  arr.markers.push_back(legend(seabedLegend(grid, view.exaggeration), g, view));
  return arr;
}

#ifdef IACO3D_HAVE_OCTOMAP
visualization_msgs::MarkerArray octomapMarkers(const OctomapMap& map, const LatticeGeometry& g,
                                               const MarkerView& view) {
  visualization_msgs::MarkerArray arr;
  int level = 0;
  arr.markers.push_back(occupiedVoxels(map, view, kMaxVoxelCubes, &level));
  char buf[160];
  std::snprintf(buf, sizeof buf, "occupied voxels (%.3g m%s), light = high, dark = low; ",
                map.resolution() * double(1 << level), level ? ", merged" : "");
  arr.markers.push_back(legend(buf + exaggerationText(view.exaggeration), g, view));
  return arr;
}
#endif

}  // namespace

visualization_msgs::MarkerArray mapMarkers(const AnySourceMap& map, const LatticeGeometry& g,
                                           const MarkerView& view) {
  visualization_msgs::MarkerArray arr;
  arr.markers.push_back(deleteAll(view));
  const visualization_msgs::MarkerArray own = std::visit(
      [&](const auto& m) {
        using Traits = MapTraits<std::decay_t<decltype(m)>>;  // the source's (maps/map_traits.hpp)
        if constexpr (Traits::kCells == MapCells::kSeabedGrid)
          return bathymetryMarkers(Traits::seabed(m), g, view);
#ifdef IACO3D_HAVE_OCTOMAP
        else
          return octomapMarkers(Traits::octree(m), g, view);
#endif
      },
      map);
  arr.markers.insert(arr.markers.end(), own.markers.begin(), own.markers.end());
  arr.markers.push_back(latticeBox(g, view));
  return arr;
}

visualization_msgs::MarkerArray pathMarkers(const nav_msgs::Path* path,
                                            const std::vector<Vec3>& raw,
                                            const std::vector<Vec3>& obstacles,
                                            const Vec3& halfExtent, const LatticeGeometry& g,
                                            const MarkerView& view,
                                            const std::vector<SpeedSample>& groundSpeed) {
  using visualization_msgs::Marker;
  visualization_msgs::MarkerArray arr;
  arr.markers.push_back(deleteAll(view));
  const double width = markerWidth(g);
  const auto add = [&arr](Marker m) {
    if (!m.points.empty() || m.type == Marker::SPHERE) arr.markers.push_back(m);
  };
  if (path && path->poses.size() >= 2) {
    Marker m = blankMarker(view, "path", Marker::LINE_STRIP);
    for (const auto& ps : path->poses)
      m.points.push_back(
          view.placeOutput(Vec3(ps.pose.position.x, ps.pose.position.y, ps.pose.position.z)));
    m.scale.x = width;
    m.color = rgba(0.95, 0.05, 0.45);  // magenta-red: the path a vehicle follows
    const geometry_msgs::Point first = m.points.front(), last = m.points.back();
    if (groundSpeed.size() >= 2) {  // through a current field: coloured by ground speed
      double lo = kInf, hi = -kInf;
      for (const SpeedSample& s : groundSpeed)
        lo = std::min(lo, s.speed_mps), hi = std::max(hi, s.speed_mps);
      m.points.clear();
      for (const SpeedSample& s : groundSpeed) {
        m.points.push_back(view.place(s.position));
        m.colors.push_back(speedColour(hi > lo ? (s.speed_mps - lo) / (hi - lo) : 0.5));
      }
      m.scale.x = 1.5 * width;
      Marker t = blankMarker(view, "path_legend", Marker::TEXT_VIEW_FACING);
      t.pose.position = first;
      t.scale.z = 10 * width;
      t.pose.position.z += 2 * t.scale.z;
      char buf[160];
      std::snprintf(buf, sizeof buf, "path ground speed %.2f .. %.2f m/s (blue slow, red fast)", lo,
                    hi);
      t.text = buf;
      arr.markers.push_back(t);
    }
    add(m);
    const auto end = [&](const char* ns, const geometry_msgs::Point& p, std_msgs::ColorRGBA c) {
      Marker s = blankMarker(view, ns, Marker::SPHERE);
      s.pose.position = p;
      s.scale.x = s.scale.y = s.scale.z = 6 * width;
      s.color = c;
      add(s);
    };
    end("start", first, rgba(0.1, 0.85, 0.1));
    end("goal", last, rgba(0.9, 0.1, 0.1));
  }
  if (path && raw.size() >= 2) {
    Marker m = blankMarker(view, "raw_path", Marker::LINE_STRIP);
    for (const Vec3& p : raw) m.points.push_back(view.place(p));
    m.scale.x = width / 2;
    m.color = rgba(0.95, 0.95, 0.95, 0.9);  // thin white: the lattice path behind it
    add(m);
  }
  if (!obstacles.empty()) {
    Marker m = blankMarker(view, "obstacles", Marker::CUBE_LIST);
    for (const Vec3& p : obstacles) m.points.push_back(view.place(p));
    m.scale.x = 2 * halfExtent.x(), m.scale.y = 2 * halfExtent.y();
    m.scale.z = 2 * halfExtent.z() * view.exaggeration;
    m.color = rgba(1.0, 0.55, 0.0, 0.7);  // orange: live ~cloud_in obstacles
    add(m);
  }
  return arr;
}

std_msgs::ColorRGBA speedColour(double t) {
  static const std::array<std::array<double, 3>, 4> kStops{
      {{0.15, 0.3, 1.0}, {0.0, 0.85, 0.9}, {0.95, 0.9, 0.1}, {0.95, 0.1, 0.05}}};
  return ramp(kStops, t);
}

std::vector<SpeedSample> groundSpeedAlong(const GridCurrents& field, const VehicleOptions& vehicle,
                                          const std::vector<Vec3>& path, const PathTravel& travel,
                                          std::size_t maxSamples) {
  std::vector<SpeedSample> out;
  if (!travel.feasible || path.size() < 2 || travel.eta_s.size() != path.size() ||
      travel.water_speed_mps.size() + 1 != path.size())
    return out;
  const double step =
      std::max(polylineLength(path) / double(std::max<std::size_t>(maxSamples, 1)), 1e-9);
  for (std::size_t n = 0; n + 1 < path.size(); ++n) {
    const Vec3 a = path[n], d = path[n + 1] - a;
    const double L = d.norm();
    if (!(L > 0)) continue;
    const Vec3 u = d / L;
    const int k = int(std::min(std::ceil(L / step), double(maxSamples)));
    // the segment is flown from its start's ETA plus the wait there to the next ETA
    const double wait = travel.wait_s.size() == path.size() ? travel.wait_s[n] : 0.0;
    const double t0 = vehicle.depart_s + travel.eta_s[n] + wait,
                 t1 = vehicle.depart_s + travel.eta_s[n + 1];
    for (int i = n == 0 ? 0 : 1; i <= k; ++i) {  // a segment's first point is the last one's end
      const double f = double(i) / k;
      const Vec3 p = a + f * d;
      const double s =
          groundSpeed(field.velocity(p, t0 + f * (t1 - t0)), u, travel.water_speed_mps[n]);
      out.push_back({p, std::isfinite(s) ? s : 0.0});
    }
  }
  return out;
}

int currentStride(const Index3& shape, std::size_t maxArrows) {
  const auto count = [&](int s) {
    double n = 1;
    for (int a = 0; a < 3; ++a) n *= std::ceil(double(shape[a]) / s);
    return n;
  };
  int s = 1;
  while (count(s) > double(std::max<std::size_t>(maxArrows, 1))) ++s;
  return s;
}

visualization_msgs::MarkerArray currentMarkers(const GridCurrents* field, double t,
                                               const LatticeGeometry& g, const MarkerView& view,
                                               std::size_t maxArrows, std::size_t* arrows) {
  using visualization_msgs::Marker;
  visualization_msgs::MarkerArray arr;
  arr.markers.push_back(deleteAll(view));
  if (arrows) *arrows = 0;
  if (!field) return arr;
  const int s = currentStride(g.shape, maxArrows);
  const double peak = field->maxSpeed();
  const double spacing = s * std::min(g.spacing.x(), g.spacing.y());
  Marker m = blankMarker(view, "currents", Marker::LINE_LIST);
  m.scale.x = markerWidth(g) / 2;
  std::size_t drawn = 0;
  for (int k = 0; k < g.shape[2]; k += s)
    for (int j = 0; j < g.shape[1]; j += s)
      for (int i = 0; i < g.shape[0]; i += s) {
        const Vec3 p = g.position(Index3(i, j, k));
        const Vec3 c = field->velocity(p, t);
        const double speed = c.norm();
        if (!knownCurrent(c) || !(speed > 0) || !(peak > 0)) continue;
        const Vec3 tip = p + c * (0.9 * spacing / peak);
        // the head: two strokes back from the tip, ±25° about the vertical (or about y for a
        // vertical current), a third of the arrow long
        const Vec3 back = (p - tip) / 3;
        const Vec3 axis = std::abs(c.normalized().z()) > 0.99 ? Vec3::UnitY() : Vec3::UnitZ();
        const Eigen::AngleAxisd left(0.436, axis), right(-0.436, axis);
        const std_msgs::ColorRGBA colour = speedColour(speed / peak);
        for (const Vec3& e :
             {p, tip, tip, Vec3(tip + left * back), tip, Vec3(tip + right * back)}) {
          m.points.push_back(view.place(e));
          m.colors.push_back(colour);
        }
        ++drawn;
      }
  if (!m.points.empty()) arr.markers.push_back(m);
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "current 0 .. %.2f m/s (blue slow, red fast) at t = %.0f s, %zu arrows (every %d "
                "nodes)",
                peak, t, drawn, s);
  Marker legendText = legend(buf, g, view);
  legendText.ns = "currents_legend";
  legendText.pose.position.z += 1.5 * legendText.scale.z;  // above the map's legend
  arr.markers.push_back(legendText);
  if (arrows) *arrows = drawn;
  return arr;
}

}  // namespace iaco3d::ros1
