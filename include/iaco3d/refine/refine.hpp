// iaco3d — turning a lattice path into the shortest safe path in continuous space, within the
// vehicle limits (maximum pitch, minimum turning radius).
//
// A lattice path zig-zags node to node, plane by plane. refinePath() pulls it taut against the
// map's own continuous check (map.isSegmentFree, exact for BathymetryMap), then optionally
// replaces its horizontal corners by arcs of the minimum turning radius, and densifies it.
//
// Usage (any map type of the IsMap concept):
//
//   iaco3d::PlanResult lattice = iaco3d::plan(graph, plannerOptions);
//   iaco3d::RefineOptions ro;          // defaults: taut path, no vehicle limits, corners only
//   ro.max_pitch_deg = 30;             // climb/dive limit [deg]
//   ro.min_turn_radius_m = 50;         // horizontal turning radius [m]
//   ro.densify_spacing_m = 25;         // one point every 25 m
//   iaco3d::RefinedPath r = iaco3d::refinePath(map, lattice.positions, ro);
//   if (r) use(r.positions);           // else r.message says which limit or segment failed
//
// Before planning, applyPitchWindow(search, geometry, start, goal, ro) sets the lattice move
// window that keeps every lattice step within the pitch limit (windowVerticalForPitch), and
// pitchConflict() explains why a start/goal pair is out of reach under it.
//
// Core header: standard library and Eigen only.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "iaco3d/search/lattice.hpp"
#include "iaco3d/core/options.hpp"
#include "iaco3d/core/types.hpp"

namespace iaco3d {

constexpr double kPi = 3.14159265358979323846;

/// Options of the path refinement and the vehicle limits it enforces.
struct RefineOptions {
  /// Pull the path taut: shortest chain over mutually visible path points (visibility DP).
  bool shortcut = true;
  /// Re-anchoring rounds after the first shortcut: each subdivides every segment and shortcuts
  /// again, so corners slide along the edges towards the taut path.
  int refine_rounds = 4;
  /// Points per segment in each re-anchoring round.
  int refine_subdivisions = 6;
  /// Vertical alternatives of every interior path point tried by the first shortcut: the points
  /// lift_step_m·m above and below it (m = 1 .. lift_levels, where free), so the taut path may
  /// pass over an obstacle the input went around. 0 = none.
  int lift_levels = 10;
  /// Spacing of those alternatives [m]; 0 = the smallest non-zero height change between
  /// consecutive input points (for a lattice path: the level spacing dz).
  double lift_step_m = 0;
  /// Sweeps that slide every corner towards the chord of its neighbours (0 = none).
  int relax_sweeps = 4;
  /// Stop the rounds when one shortens the path by less than this [m].
  double refine_tolerance_m = 0.01;
  /// Replace horizontal corners by arcs of radius min_turn_radius_m (no effect when it is 0).
  bool smoothing = true;
  /// Maximum climb/dive angle of every segment [deg]; 90 = no limit.
  double max_pitch_deg = 90;
  /// Minimum horizontal turning radius [m]; 0 = no limit (the path keeps its corners).
  double min_turn_radius_m = 0;
  /// Front ends (CLI, ROS) set window_vertical = windowVerticalForPitch(...) when the pitch
  /// limit is active, so that every lattice step respects it.
  bool window_from_pitch = true;
  /// Insert points so that no segment of the result is longer than this [m]; 0 = corners only.
  double densify_spacing_m = 0;
  /// Largest heading change between two consecutive points of an arc [deg].
  double arc_step_deg = 5;

  template <class V>
  void visit(V&& v) {
    v(shortcut,
      FieldInfo{"shortcut", "", 0, 1, "pull the refined path taut (visibility shortcuts)"});
    v(refine_rounds,
      FieldInfo{"refine_rounds", "", 0, 100, "re-anchoring rounds (subdivide + shortcut)"});
    v(refine_subdivisions,
      FieldInfo{"refine_subdivisions", "", 2, 64, "points per segment in a re-anchoring round"});
    v(lift_levels,
      FieldInfo{"lift_levels", "", 0, 1000, "vertical alternatives per path point, each way"});
    v(lift_step_m,
      FieldInfo{"lift_step_m", "m", 0, 1e6, "spacing of the vertical alternatives (0: auto)"});
    v(relax_sweeps,
      FieldInfo{"relax_sweeps", "", 0, 1000, "corner-sliding sweeps after re-anchoring"});
    v(refine_tolerance_m,
      FieldInfo{"refine_tolerance_m", "m", 0, 1e9, "stop re-anchoring when a round gains less"});
    v(smoothing,
      FieldInfo{"smoothing", "", 0, 1, "round horizontal corners with min_turn_radius_m arcs"});
    v(max_pitch_deg,
      FieldInfo{"max_pitch_deg", "deg", 0.1, 90, "maximum climb/dive angle (90: none)"});
    v(min_turn_radius_m,
      FieldInfo{"min_turn_radius_m", "m", 0, 1e7, "minimum horizontal turning radius (0: none)"});
    v(window_from_pitch, FieldInfo{"window_from_pitch", "", 0, 1,
                                   "derive window_vertical from max_pitch_deg when it is < 90"});
    v(densify_spacing_m, FieldInfo{"densify_spacing_m", "m", 0, 1e9,
                                   "longest segment of the refined path (0: corners only)"});
    v(arc_step_deg, FieldInfo{"arc_step_deg", "deg", 0.1, 45, "heading change between arc points"});
  }
  void validate() { detail::validateFields("refine", *this); }

  /// True when the pitch limit is active.
  bool limitsPitch() const { return max_pitch_deg < 90; }
};

/// A refined path: the continuous-space counterpart of a lattice path.
struct RefinedPath {
  /// kSuccess, or kNoPath when no path meets the map and the limits (message says why).
  Status status = Status::kNoPath;
  std::string message;
  std::vector<Vec3> positions;  ///< start first, goal last (exactly the input's end points) [m]
  double length_m = std::numeric_limits<double>::infinity();  ///< [m]
  double time_s = 0;                                          ///< refinement time [s]
  long long segment_checks = 0;                               ///< calls of map.isSegmentFree
  int rounds = 0;                                             ///< re-anchoring rounds done

  explicit operator bool() const { return status == Status::kSuccess && !positions.empty(); }
};

/// Length of a polyline [m].
inline double polylineLength(const std::vector<Vec3>& p) {
  double L = 0;
  for (std::size_t n = 1; n < p.size(); ++n) L += (p[n] - p[n - 1]).norm();
  return L;
}

/// Pitch of the segment a→b [deg], positive when climbing; ±90 for a vertical segment.
inline double pitchDeg(const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  return std::atan2(d.z(), std::hypot(d.x(), d.y())) * 180.0 / kPi;
}

/// Horizontal turning radius at b of the points a, b, c [m]: the radius of the circle through
/// their (x, y) projections; infinity when they are collinear or two coincide.
inline double turnRadius(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Eigen::Vector2d p = a.head<2>(), q = b.head<2>(), r = c.head<2>();
  const double A = (q - p).norm(), B = (r - q).norm(), C = (r - p).norm();
  const Eigen::Vector2d u = q - p, w = r - p;
  const double cross2 = std::abs(u.x() * w.y() - u.y() * w.x());  // twice the triangle area
  if (A == 0 || B == 0 || cross2 <= 1e-12 * A * B) return std::numeric_limits<double>::infinity();
  return A * B * C / (2 * cross2);
}

/// The largest vertical move window whose lattice steps respect max_pitch_deg: a step of dv
/// levels across one plane climbs dv·dz over at least the main-axis spacing, so
/// window_vertical = floor(tan(pitch)·d_main/dz), capped at the SearchOptions maximum (7).
/// The main axis is the one the search graph picks for this start/goal pair.
inline int windowVerticalForPitch(const LatticeGeometry& g, const Index3& start, const Index3& goal,
                                  double maxPitchDeg) {
  if (!(maxPitchDeg > 0 && maxPitchDeg <= 90))
    throw InvalidInput("max_pitch_deg = " + detail::str(maxPitchDeg) +
                       " is out of range: allowed 0 .. 90 deg (exclusive of 0)");
  if (maxPitchDeg >= 90) return 7;
  const Index3 d = goal - start;
  const int main = std::abs(d[0]) >= std::abs(d[1]) ? 0 : 1;
  const double w = std::tan(maxPitchDeg * kPi / 180.0) * g.spacing[main] / g.spacing[2];
  return int(std::min(7.0, std::floor(w + 1e-9)));
}

/// What front ends (CLI, ROS) do before building the search graph: with the pitch limit active
/// and window_from_pitch on, the vertical move window becomes windowVerticalForPitch(...).
inline void applyPitchWindow(SearchOptions& search, const LatticeGeometry& g, const Index3& start,
                             const Index3& goal, const RefineOptions& ro) {
  if (ro.limitsPitch() && ro.window_from_pitch)
    search.window_vertical = windowVerticalForPitch(g, start, goal, ro.max_pitch_deg);
}

/// Why a plane-to-plane lattice path from start to goal cannot exist under the pitch limit with
/// the given vertical window, or "" when the climb is within reach. The planner advances one
/// plane per step, so it can change level by at most window_vertical levels per plane.
inline std::string pitchConflict(const LatticeGeometry& g, const Index3& start, const Index3& goal,
                                 int windowVertical, double maxPitchDeg) {
  const Index3 d = goal - start;
  const int main = std::abs(d[0]) >= std::abs(d[1]) ? 0 : 1;
  const int steps = std::abs(d[main]);
  if (std::abs(d[2]) <= windowVertical * steps) return "";
  const double dz = d[2] * g.spacing[2], run = steps * g.spacing[main];
  const double need = std::atan2(std::abs(dz), run) * 180.0 / kPi;
  return "the goal is " + detail::str(std::abs(dz)) + " m " + (dz > 0 ? "above" : "below") +
         " the start over " + detail::str(run) + " m along the main axis: that needs a pitch of " +
         detail::str(need) + " deg, but max_pitch_deg = " + detail::str(maxPitchDeg) +
         " allows window_vertical = " + detail::str(windowVertical) + " level(s) of " +
         detail::str(g.spacing[2]) + " m per plane (at most " +
         detail::str(windowVertical * steps) + " of the " + detail::str(std::abs(d[2])) +
         " levels needed)";
}

namespace detail {

/// Shortest chain pts[0] → pts.back() over forward links i → j (station[i] < station[j]) that
/// `valid` accepts: a DP over the visibility DAG of the points, listed in station order.
/// Candidates of each point are tried cheapest first, so the first valid one is its best
/// predecessor and most links are never checked. `window` limits links to j − i <= window.
template <class Valid>
std::vector<int> shortestVisibleChain(const std::vector<Vec3>& pts, const std::vector<int>& station,
                                      Valid&& valid, int window = std::numeric_limits<int>::max()) {
  const int m = int(pts.size());
  std::vector<double> d(m, std::numeric_limits<double>::infinity());
  std::vector<int> pred(m, -1);
  d[0] = 0;
  std::vector<std::pair<double, int>> cand;
  for (int j = 1; j < m; ++j) {
    cand.clear();
    for (int i = std::max(0, j - window); i < j && station[i] < station[j]; ++i)
      if (std::isfinite(d[i])) cand.emplace_back(d[i] + (pts[j] - pts[i]).norm(), i);
    std::sort(cand.begin(), cand.end());
    for (const auto& [cost, i] : cand)
      if (valid(i, j)) {
        d[j] = cost;
        pred[j] = i;
        break;
      }
  }
  std::vector<int> chain;
  if (!std::isfinite(d[m - 1])) return chain;
  for (int j = m - 1; j >= 0; j = pred[j]) chain.push_back(j);
  std::reverse(chain.begin(), chain.end());
  return chain;
}

/// Points every `spacing` metres along a polyline (end points kept exactly); spacing <= 0
/// returns it unchanged.
inline std::vector<Vec3> densify(const std::vector<Vec3>& p, double spacing) {
  if (spacing <= 0 || p.size() < 2) return p;
  std::vector<Vec3> out{p.front()};
  for (std::size_t n = 1; n < p.size(); ++n) {
    const double L = (p[n] - p[n - 1]).norm();
    const int parts = std::max(1, int(std::ceil(L / spacing - 1e-9)));
    for (int k = 1; k < parts; ++k)
      out.push_back(p[n - 1] + (p[n] - p[n - 1]) * (double(k) / parts));
    out.push_back(p[n]);
  }
  return out;
}

/// Every segment split into `parts` equal pieces.
inline std::vector<Vec3> subdivide(const std::vector<Vec3>& p, int parts) {
  std::vector<Vec3> out{p.front()};
  for (std::size_t n = 1; n < p.size(); ++n) {
    for (int k = 1; k < parts; ++k)
      out.push_back(p[n - 1] + (p[n] - p[n - 1]) * (double(k) / parts));
    out.push_back(p[n]);
  }
  return out;
}

/// The polyline without the vertices that lie on the straight line between their neighbours
/// (within `tol` metres) and whose merged segment `valid` accepts.
template <class Valid>
std::vector<Vec3> dropCollinear(const std::vector<Vec3>& p, Valid&& valid, double tol = 1e-6) {
  if (p.size() < 3) return p;
  std::vector<Vec3> out{p.front()};
  for (std::size_t n = 1; n + 1 < p.size(); ++n) {
    const Vec3 a = out.back(), b = p[n + 1], d = b - a;
    const double L2 = d.squaredNorm();
    bool onLine = false;
    if (L2 > 0) {
      const double t = (p[n] - a).dot(d) / L2;
      onLine = t > 0 && t < 1 && (a + t * d - p[n]).norm() <= tol;
    }
    // Nearly collinear is not exactly collinear: the merged segment is checked too.
    if (!onLine || !valid(a, b)) out.push_back(p[n]);
  }
  out.push_back(p.back());
  return out;
}

/// Horizontal corners replaced by arcs of radius R (z linear in arc length between the tangent
/// points); owner[k] is the input vertex whose corner out[k] belongs to. Returns false with a
/// reason when a segment is too short for the tangents of the two arcs at its ends.
inline bool filletCorners(const std::vector<Vec3>& p, double R, double arcStepRad,
                          std::vector<Vec3>& out, std::vector<int>& owner, std::string& why,
                          int& shortSegment) {
  shortSegment = -1;
  const int n = int(p.size());
  out.assign(1, p.front());
  owner.assign(1, 0);
  if (n < 3 || R <= 0) {
    out = p;
    for (int i = 1; i < n; ++i) owner.push_back(i);
    return true;
  }
  std::vector<double> hlen(n - 1), t(n, 0.0), theta(n, 0.0);
  for (int s = 0; s + 1 < n; ++s) hlen[s] = (p[s + 1] - p[s]).head<2>().norm();
  for (int i = 1; i + 1 < n; ++i) {
    if (hlen[i - 1] <= 0 || hlen[i] <= 0) continue;  // vertical segment: no heading there
    const Eigen::Vector2d a = (p[i] - p[i - 1]).head<2>() / hlen[i - 1];
    const Eigen::Vector2d b = (p[i + 1] - p[i]).head<2>() / hlen[i];
    theta[i] = std::acos(std::clamp(a.dot(b), -1.0, 1.0));
    if (theta[i] < 1e-9) theta[i] = 0;
    if (theta[i] > kPi - 1e-6) {
      why = "the path reverses its heading at " + str(p[i]) + "; no arc can turn there";
      return false;
    }
    t[i] = R * std::tan(theta[i] / 2);
  }
  for (int s = 0; s + 1 < n; ++s)
    if (t[s] + t[s + 1] > hlen[s] * (1 + 1e-9)) {
      shortSegment = s;
      why = "the segment " + str(p[s]) + " -> " + str(p[s + 1]) + " (" + str(hlen[s]) +
            " m horizontally) is too short for turns of radius " + str(R) + " m at both ends (" +
            str(t[s] + t[s + 1]) + " m needed)";
      return false;
    }
  for (int i = 1; i + 1 < n; ++i) {
    if (theta[i] == 0) {
      out.push_back(p[i]);
      owner.push_back(i);
      continue;
    }
    const Vec3 T1 = p[i] + (p[i - 1] - p[i]) * (t[i] / hlen[i - 1]);
    const Vec3 T2 = p[i] + (p[i + 1] - p[i]) * (t[i] / hlen[i]);
    const Eigen::Vector2d a = (p[i] - p[i - 1]).head<2>() / hlen[i - 1];
    const Eigen::Vector2d b = (p[i + 1] - p[i]).head<2>() / hlen[i];
    const double turn = a.x() * b.y() - a.y() * b.x() > 0 ? 1.0 : -1.0;  // left (+) or right
    const Eigen::Vector2d normal(-a.y() * turn, a.x() * turn);           // towards the centre
    const Eigen::Vector2d centre = T1.head<2>() + R * normal;
    const int steps = std::max(1, int(std::ceil(theta[i] / arcStepRad - 1e-9)));
    out.push_back(T1);
    owner.push_back(i);
    for (int k = 1; k < steps; ++k) {
      const double phi = turn * theta[i] * k / steps;
      const Eigen::Vector2d r0 = T1.head<2>() - centre;
      const Eigen::Vector2d rk(std::cos(phi) * r0.x() - std::sin(phi) * r0.y(),
                               std::sin(phi) * r0.x() + std::cos(phi) * r0.y());
      const Eigen::Vector2d q = centre + rk;
      out.emplace_back(q.x(), q.y(), T1.z() + (T2.z() - T1.z()) * double(k) / steps);
      owner.push_back(i);
    }
    out.push_back(T2);
    owner.push_back(i);
  }
  out.push_back(p.back());
  owner.push_back(n - 1);
  return true;
}

}  // namespace detail

/// Refines a path (e.g. PlanResult::positions) against the map: taut shortcuts that pass the
/// map's continuous segment check and the pitch limit, horizontal arcs of the minimum turning
/// radius, densification. The result starts and ends exactly at path.front() and path.back(),
/// every consecutive segment is map.isSegmentFree and within the pitch limit, and it is never
/// longer than the input when the input itself satisfies the check and no arcs are added (arcs
/// only shorten corners).
/// Throws InvalidInput for bad options or a path with fewer than two points; a path the limits
/// or the map rule out is a status (kNoPath) with a message, never an exception.
template <class Map>
RefinedPath refinePath(const Map& map, const std::vector<Vec3>& path, RefineOptions opts = {}) {
  static_assert(IsMap<Map>::value,
                "iaco3d::refinePath: the map type needs isFree(Vec3), isSegmentFree(Vec3, Vec3) "
                "and whyNotFree(Vec3) const members");
  const auto t0 = std::chrono::steady_clock::now();
  opts.validate();
  if (path.size() < 2)
    throw InvalidInput("refinePath: the path has " + detail::str(path.size()) +
                       " point(s); at least 2 (start and goal) are needed");
  RefinedPath r;
  const double tanPitch = std::tan(opts.max_pitch_deg * kPi / 180.0);
  auto pitchOk = [&](const Vec3& a, const Vec3& b) {
    if (!opts.limitsPitch()) return true;
    const Vec3 d = b - a;
    return std::abs(d.z()) <= tanPitch * std::hypot(d.x(), d.y()) + 1e-9 * d.norm();
  };
  auto segmentOk = [&](const Vec3& a, const Vec3& b) {
    if (!pitchOk(a, b)) return false;
    ++r.segment_checks;
    return map.isSegmentFree(a, b);
  };
  auto finish = [&](Status s, std::string msg) {
    r.status = s;
    r.message = std::move(msg);
    if (s != Status::kSuccess) r.positions.clear();
    r.length_m = s == Status::kSuccess ? polylineLength(r.positions)
                                       : std::numeric_limits<double>::infinity();
    r.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
  };

  // 1. The input must be a valid path itself: the refinement only ever keeps valid segments.
  for (std::size_t n = 0; n + 1 < path.size(); ++n) {
    if (!pitchOk(path[n], path[n + 1]))
      return finish(Status::kNoPath,
                    "segment " + detail::str(n) + " of the input path, " + detail::str(path[n]) +
                        " -> " + detail::str(path[n + 1]) + ", has a pitch of " +
                        detail::str(pitchDeg(path[n], path[n + 1])) +
                        " deg, beyond max_pitch_deg = " + detail::str(opts.max_pitch_deg) +
                        " (plan with window_vertical = windowVerticalForPitch(...))");
    ++r.segment_checks;
    if (!map.isSegmentFree(path[n], path[n + 1]))
      return finish(Status::kNoPath, "segment " + detail::str(n) + " of the input path, " +
                                         detail::str(path[n]) + " -> " + detail::str(path[n + 1]) +
                                         ", is not free under the map's check (planned with "
                                         "edge_check off?)");
  }

  // 2. Taut path: shortcut, then re-anchor (subdivide + shortcut) until a round gains little.
  std::vector<Vec3> cur = path;
  std::vector<std::vector<Vec3>> candidates{path};  // for the turning arcs, least taut first
  // Points of a valid polyline, with `original` marking its own vertices: links between
  // consecutive originals are its segments, known to be valid.
  auto shortcutOnce = [&](const std::vector<Vec3>& pts, const std::vector<int>& station,
                          const std::vector<char>& original, int window) {
    const std::vector<int> chain = detail::shortestVisibleChain(
        pts, station,
        [&](int i, int j) {
          if (original[i] && original[j] && station[j] == station[i] + 1) return true;
          return segmentOk(pts[i], pts[j]);
        },
        window);
    std::vector<Vec3> out;
    for (int i : chain) out.push_back(pts[i]);
    return out;
  };
  // A re-anchoring round: links span at most two segments of the subdivided path, so a corner
  // can slide along both of its edges while the cost stays linear in the number of points.
  auto plainShortcut = [&](const std::vector<Vec3>& pts) {
    std::vector<int> station(pts.size());
    for (std::size_t n = 0; n < pts.size(); ++n) station[n] = int(n);
    return shortcutOnce(pts, station, std::vector<char>(pts.size(), 0),
                        2 * opts.refine_subdivisions);
  };
  if (opts.shortcut && segmentOk(path.front(), path.back())) {
    cur = {path.front(), path.back()};  // the straight line: the lower bound of every path
  } else if (opts.shortcut) {
    // First shortcut over the input's points and their vertical alternatives.
    double h = opts.lift_step_m;
    if (h <= 0) {
      h = std::numeric_limits<double>::infinity();
      for (std::size_t n = 0; n + 1 < path.size(); ++n) {
        const double dz = std::abs(path[n + 1].z() - path[n].z());
        if (dz > 1e-9) h = std::min(h, dz);
      }
    }
    std::vector<Vec3> pts;
    std::vector<int> station;
    std::vector<char> original;
    for (std::size_t n = 0; n < path.size(); ++n) {
      pts.push_back(path[n]);
      station.push_back(int(n));
      original.push_back(1);
      if (n == 0 || n + 1 == path.size() || !std::isfinite(h)) continue;
      for (int m = -opts.lift_levels; m <= opts.lift_levels; ++m) {
        const Vec3 q = path[n] + Vec3(0, 0, m * h);
        if (m == 0 || !map.isFree(q)) continue;
        pts.push_back(q);
        station.push_back(int(n));
        original.push_back(0);
      }
    }
    cur = shortcutOnce(pts, station, original, std::numeric_limits<int>::max());
    candidates.push_back(cur);
    double L = polylineLength(cur);
    for (int round = 0; round < opts.refine_rounds; ++round) {
      std::vector<Vec3> next = detail::dropCollinear(
          plainShortcut(detail::subdivide(cur, opts.refine_subdivisions)), segmentOk);
      const double Ln = polylineLength(next);
      ++r.rounds;
      if (next.size() >= 2 && Ln < L) {
        cur = std::move(next);
        if (L - Ln < opts.refine_tolerance_m) break;
        L = Ln;
      } else {
        break;
      }
    }
    candidates.push_back(cur);
    // Slide each corner towards the chord of its neighbours as far as the map allows (halving
    // the step): the corners settle on the obstacles they wrap around. Never lengthens the
    // path, since |a − x| + |x − b| is convex along that move and smaller at its end.
    // A corner whose neighbours did not move in the last sweep would not move again: skip it.
    std::vector<char> active(cur.size(), 1), movedNow(cur.size(), 0);
    for (int sweep = 0; sweep < opts.relax_sweeps; ++sweep) {
      double gain = 0;
      std::fill(movedNow.begin(), movedNow.end(), 0);
      for (std::size_t i = 1; i + 1 < cur.size(); ++i) {
        if (!active[i]) continue;
        const Vec3 a = cur[i - 1], v = cur[i], b = cur[i + 1], d = b - a;
        const double t = std::clamp((v - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
        const Vec3 target = a + t * d;
        const double before = (v - a).norm() + (b - v).norm();
        bool moved = false;
        for (double lambda = 1; lambda >= 1.0 / 64 && !moved; lambda /= 2) {
          const Vec3 x = v + lambda * (target - v);
          const double after = (x - a).norm() + (b - x).norm();
          if (!(after < before)) break;
          if (segmentOk(a, x) && segmentOk(x, b)) {
            cur[i] = x;
            gain += before - after;
            moved = true;
            movedNow[i] = 1;
          }
        }
        if (moved) continue;
        // Blocked towards the chord: a corner resting on an obstacle slides along it instead
        // (pattern search over the 26 neighbours of a cube with a shrinking step).
        double step = 0.02 * std::min((v - a).norm(), (b - v).norm());
        Vec3 x = v;
        double fx = before;
        int moves = 0;
        for (int level = 0; level < 5 && moves < 256; ++level, step /= 4) {
          bool better = false;
          for (int dir = 0; dir < 27 && !better; ++dir) {
            if (dir == 13) continue;  // (0, 0, 0)
            const Vec3 y = x + step * Vec3(dir % 3 - 1, dir / 3 % 3 - 1, dir / 9 - 1);
            const double fy = (y - a).norm() + (b - y).norm();
            if (fy < fx && segmentOk(a, y) && segmentOk(y, b)) {
              x = y;
              fx = fy;
              better = true;
              ++moves;
            }
          }
          if (better) --level, step *= 4;  // keep the step while it pays
        }
        if (fx < before) {
          cur[i] = x;
          gain += before - fx;
          movedNow[i] = 1;
        }
      }
      for (std::size_t i = 1; i + 1 < cur.size(); ++i)
        active[i] = movedNow[i - 1] || movedNow[i] || movedNow[i + 1];
      if (gain < opts.refine_tolerance_m) break;
    }
    cur = detail::dropCollinear(cur, segmentOk);
  }

  candidates.push_back(cur);
  std::reverse(candidates.begin(), candidates.end());

  // 3. Vehicle turning limit: horizontal arcs at the corners, checked against the map.
  const double R = opts.smoothing ? opts.min_turn_radius_m : 0.0;
  auto whyArc = [&](const Vec3& a, const Vec3& b) {
    std::string w = map.whyNotFree(b);
    if (w.empty()) w = map.whyNotFree(a);
    return w.empty() ? std::string(" (between its points)") : " (" + w + ")";
  };
  if (R > 0) {
    // A taut path wraps its obstacles, so an arc cutting a corner can enter them. Then the
    // corner is pushed outwards (horizontally, along its bisector) by the arc's sagitta
    // R·(sec(θ/2) − 1), doubled on each retry, so that the arc passes where the corner was.
    auto smooth = [&](std::vector<Vec3>& cur, std::string& err) -> bool {
      const double step = opts.arc_step_deg * kPi / 180.0;
      std::vector<int> pushes(cur.size(), 0);
      for (int attempt = 0;; ++attempt) {
        std::vector<Vec3> arcs;
        std::vector<int> owner;
        std::string why;
        int sh = -1;
        if (!detail::filletCorners(cur, R, step, arcs, owner, why, sh)) {
          // Two corners too close for their arcs, turning the same way (a path wrapping a curved
          // obstacle): merge them into one corner where their outer edges meet, outside the
          // obstacle, and try again.
          if (sh >= 1 && sh + 2 < int(cur.size()) && attempt < 4 * int(cur.size()) + 64) {
            const Eigen::Vector2d p0 = cur[sh - 1].head<2>(), p1 = cur[sh].head<2>(),
                                  p2 = cur[sh + 1].head<2>(), p3 = cur[sh + 2].head<2>();
            const Eigen::Vector2d d1 = p1 - p0, d2 = p3 - p2;
            auto cross = [](const Eigen::Vector2d& u, const Eigen::Vector2d& w) {
              return u.x() * w.y() - u.y() * w.x();
            };
            const double turn1 = cross(d1, p2 - p1), turn2 = cross(p2 - p1, d2),
                         den = cross(d1, d2);
            if (turn1 * turn2 > 0 && std::abs(den) > 1e-12 * d1.norm() * d2.norm()) {
              const double u = cross(p2 - p0, d2) / den;  // p0 + u·d1 meets the line p2 + w·d2
              const Eigen::Vector2d q = p0 + u * d1;
              if (u >= 1) {
                const double f =
                    (q - p1).norm() / std::max((q - p1).norm() + (p2 - q).norm(), 1e-300);
                const Vec3 merged(q.x(), q.y(), cur[sh].z() + f * (cur[sh + 1].z() - cur[sh].z()));
                if (segmentOk(cur[sh - 1], merged) && segmentOk(merged, cur[sh + 2])) {
                  cur[sh] = merged;
                  cur.erase(cur.begin() + sh + 1);
                  pushes.erase(pushes.begin() + sh + 1);
                  continue;
                }
              }
            }
          }
          err = "no path meets min_turn_radius_m = " + detail::str(R) + " m: " + why;
          return false;
        }
        std::size_t bad = arcs.size();
        for (std::size_t n = 0; n + 1 < arcs.size() && bad == arcs.size(); ++n)
          if (!segmentOk(arcs[n], arcs[n + 1])) bad = n;
        if (bad == arcs.size()) {
          cur = std::move(arcs);
          return true;
        }
        const int i = owner[bad + 1] > 0 && owner[bad + 1] + 1 < int(cur.size()) ? owner[bad + 1]
                                                                                 : owner[bad];
        auto fail = [&](const std::string& more) {
          err = "no path meets min_turn_radius_m = " + detail::str(R) + " m: the turn near " +
                detail::str(arcs[bad]) + " " +
                (pitchOk(arcs[bad], arcs[bad + 1])
                     ? "leaves the free space" + whyArc(arcs[bad], arcs[bad + 1])
                     : "would be steeper than max_pitch_deg = " + detail::str(opts.max_pitch_deg)) +
                more;
          return false;
        };
        if (i <= 0 || i + 1 >= int(cur.size()) || pushes[i] >= 6 || attempt >= 64)
          return fail(
              i > 0 && i + 1 < int(cur.size()) ? " (moving the corner outwards did not help)" : "");
        const Eigen::Vector2d in = (cur[i] - cur[i - 1]).head<2>().normalized(),
                              out = (cur[i + 1] - cur[i]).head<2>().normalized();
        const double theta = std::acos(std::clamp(in.dot(out), -1.0, 1.0));
        const Eigen::Vector2d away = (in - out).normalized();
        const double delta = R * (1 / std::cos(theta / 2) - 1) * std::pow(2.0, pushes[i]++) + 1e-6;
        const Vec3 moved = cur[i] + Vec3(away.x(), away.y(), 0) * delta;
        if (!segmentOk(cur[i - 1], moved) || !segmentOk(moved, cur[i + 1]))
          return fail(" (there is no room to move the corner outwards)");
        cur[i] = moved;
      }
    };
    // The tautest candidate whose corners take arcs wins; the candidates get less taut (fewer,
    // longer segments) down to the input path itself, whose segments are one plane long.
    std::string firstErr;
    bool done = false;
    for (std::vector<Vec3>& c : candidates) {
      std::string err;
      if (smooth(c, err)) {
        cur = std::move(c);
        done = true;
        break;
      }
      if (firstErr.empty()) firstErr = err;
    }
    if (!done) return finish(Status::kNoPath, firstErr);
  }

  // 4. Densify. Sub-segments of free segments are free in exact arithmetic; the points are
  // rounded, so each is checked and a segment that grazes an obstacle is left whole.
  r.positions.assign(1, cur.front());
  int whole = 0;
  for (std::size_t n = 1; n < cur.size(); ++n) {
    const std::vector<Vec3> piece =
        detail::densify(std::vector<Vec3>{cur[n - 1], cur[n]}, opts.densify_spacing_m);
    bool ok = true;
    for (std::size_t k = 0; k + 1 < piece.size() && ok && piece.size() > 2; ++k)
      ok = segmentOk(piece[k], piece[k + 1]);
    if (ok)
      r.positions.insert(r.positions.end(), piece.begin() + 1, piece.end());
    else
      r.positions.push_back(cur[n]), ++whole;
  }
  r.positions.front() = path.front();
  r.positions.back() = path.back();
  if (polylineLength(r.positions) > polylineLength(path))
    return finish(Status::kNoPath, "the turns of radius " + detail::str(R) +
                                       " m make the path longer than the input path");
  if (whole > 0)
    return finish(Status::kSuccess,
                  detail::str(whole) + " segment(s) graze an obstacle and were not densified");
  return finish(Status::kSuccess, "");
}

}  // namespace iaco3d
