// iaco3d — the plane-to-plane search graph every planner runs on (IACO, ACO, exact optimum).
//
// From the lattice and a start/goal pair it fixes the main axis and its sign (paper §3.3.1: the
// vehicle moves plane Π_i -> Π_{i+1}), lists each node's admissible moves inside the visual
// domain, drops moves whose segment hits the map (edge check), prunes every node from which the
// goal cannot be reached, and precomputes the heuristic terms of eq. 1–4.
#pragma once

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "iaco3d/core/options.hpp"
#include "iaco3d/search/lattice.hpp"
#include "iaco3d/search/safety.hpp"

namespace iaco3d {

/// The main axis of a request (paper §3.3.1): the one of x (0) and y (1) along which start and
/// goal lie farther apart, x on a tie. The graph advances one plane along it per step; the pitch
/// window and the test fixtures use the same rule.
inline int mainAxis(const Index3& start, const Index3& goal) {
  const Index3 d = goal - start;
  return std::abs(d[0]) >= std::abs(d[1]) ? 0 : 1;
}

/// One admissible step from plane p to plane p + 1 (plane frame: u across, v vertical).
struct Move {
  int du = 0, dv = 0;
  int delta = 0;       ///< id(target) − id(source) in the plane frame
  double length = 0;   ///< D of eq. 2 [m]
  double logHeur = 0;  ///< −w_distance · ln D, the D-part of ln H (eq. 1)
};

/// The search graph in the plane frame (p along the travel direction, u across, v up).
/// Node id = (p · nu + u) · nv + v; p = 0 is the start plane, p = planes − 1 the goal plane.
class SearchGraph {
 public:
  /// Builds the graph. Throws InvalidInput when start or goal are outside the lattice,
  /// infeasible, or in the same plane; an unreachable goal is not an error (reachable() false).
  template <class Map>
  SearchGraph(const Lattice& lattice, const Map& map, const Index3& start, const Index3& goal,
              SearchOptions opts)
      : lattice_(&lattice), opts_(opts), start_(start), goal_(goal) {
    const auto t0 = std::chrono::steady_clock::now();
    opts_.validate();
    checkEndpoint(lattice, start, "start");
    checkEndpoint(lattice, goal, "goal");
    const Index3 d = goal - start;
    if (d[0] == 0 && d[1] == 0)
      throw InvalidInput("start " + detail::str(start) + " and goal " + detail::str(goal) +
                         " lie in the same vertical column: the planner moves plane to plane along "
                         "x or y, so they must differ in i or j");
    main_ = mainAxis(start, goal);
    axis_ = main_ == 0 ? Axis::kX : Axis::kY;
    lat_ = 1 - main_;
    sign_ = d[main_] > 0 ? 1 : -1;
    planes_ = std::abs(d[main_]) + 1;
    nu_ = lattice.shape()[lat_];
    nv_ = lattice.shape()[2];
    for (int dv = -opts_.window_vertical; dv <= opts_.window_vertical; ++dv)
      for (int du = -opts_.window_lateral; du <= opts_.window_lateral; ++du) {
        Move m;
        m.du = du;
        m.dv = dv;
        const Vec3 step(lattice.geometry().spacing[main_], du * lattice.geometry().spacing[lat_],
                        dv * lattice.geometry().spacing[2]);
        m.length = step.norm();
        m.logHeur = -opts_.w_distance * std::log(m.length);
        m.delta = nu_ * nv_ + du * nv_ + dv;
        moves_.push_back(m);
      }
    build(map);
    buildTime_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  // --- geometry of the plane frame ------------------------------------------------------------
  int planes() const { return planes_; }
  int nu() const { return nu_; }
  int nv() const { return nv_; }
  int nodeCount() const { return planes_ * nu_ * nv_; }
  int id(int p, int u, int v) const { return (p * nu_ + u) * nv_ + v; }
  int plane(int id) const { return id / (nu_ * nv_); }
  int startId() const { return id(0, start_[lat_], start_[2]); }
  int goalId() const { return id(planes_ - 1, goal_[lat_], goal_[2]); }
  Axis axis() const { return axis_; }
  int sign() const { return sign_; }
  const Index3& start() const { return start_; }
  const Index3& goal() const { return goal_; }
  const Lattice& lattice() const { return *lattice_; }
  const SearchOptions& options() const { return opts_; }
  const std::vector<Move>& moves() const { return moves_; }
  /// Seconds spent building this graph (edge checks, pruning, heuristic terms).
  double buildTime() const { return buildTime_; }

  /// Lattice index (i, j, k) of a plane-frame node.
  Index3 index(int nid) const {
    const int v = nid % nv_, u = (nid / nv_) % nu_, p = nid / (nu_ * nv_);
    Index3 n;
    n[main_] = start_[main_] + sign_ * p;
    n[lat_] = u;
    n[2] = v;
    return n;
  }
  Vec3 position(int nid) const { return lattice_->position(index(nid)); }

  // --- the graph ------------------------------------------------------------------------------
  /// True when at least one lattice path joins start and goal.
  bool reachable() const { return reachable_; }
  /// Admissible successors of a node: indices into moves(); each leads to a node that can still
  /// reach the goal, so an ant that follows them always completes its path.
  const std::uint8_t* successorsBegin(int nid) const { return succ_.data() + offs_[nid]; }
  const std::uint8_t* successorsEnd(int nid) const { return succ_.data() + offs_[nid + 1]; }
  int successorCount(int nid) const { return int(offs_[nid + 1] - offs_[nid]); }
  /// The node a move leads to.
  int target(int nid, const Move& m) const { return nid + m.delta; }
  /// w_safety · ln S(b) − w_goal · ln Q(b): the node part of ln H (eq. 1, 3, 4).
  double nodeLogHeur(int nid) const { return nodeLogHeur_[nid]; }
  /// S of eq. 3 at a plane-frame node.
  float safety(int nid) const {
    const Index3 n = index(nid);
    return safety_(n[0], n[1], n[2]);
  }
  /// Safety grade of every lattice node for this direction of travel.
  const FieldTensor& safetyField() const { return safety_; }
  /// Number of admissible edges (after edge checks and pruning).
  long long edgeCount() const { return (long long)succ_.size(); }
  /// Number of nodes that lie on some start–goal path.
  long long liveNodeCount() const { return liveNodes_; }

  /// Length [m] of a path given as plane-frame ids.
  double length(const std::vector<int>& ids) const {
    double L = 0;
    for (std::size_t n = 1; n < ids.size(); ++n)
      L += (position(ids[n]) - position(ids[n - 1])).norm();
    return L;
  }

 private:
  static void checkEndpoint(const Lattice& l, const Index3& n, const char* what) {
    if (!l.contains(n))
      throw InvalidInput(std::string(what) + " index " + detail::str(n) +
                         " is outside the lattice: allowed 0 .. " +
                         detail::str(Index3(l.shape() - 1)));
    if (!l.feasible(n))
      throw InvalidInput(std::string(what) + " index " + detail::str(n) + " at " +
                         detail::str(l.position(n)) + " is an infeasible node");
  }

  template <class Map>
  void build(const Map& map) {
    const int N = nodeCount(), plane = nu_ * nv_;
    const FeasibilityTensor& F = lattice_->feasibility();
    auto free = [&](int nid) {
      const Index3 n = index(nid);
      return F(n[0], n[1], n[2]) != 0;
    };
    // Admissible moves per node, before pruning (window, feasibility, edge check).
    std::vector<std::uint32_t> offs(N + 1, 0);
    std::vector<std::uint8_t> raw;
    raw.reserve(std::size_t(N) * 4);
    for (int p = 0; p + 1 < planes_; ++p)
      for (int u = 0; u < nu_; ++u)
        for (int v = 0; v < nv_; ++v) {
          const int a = id(p, u, v);
          offs[a] = std::uint32_t(raw.size());
          if (!free(a)) continue;
          const Vec3 pa = position(a);
          for (std::size_t m = 0; m < moves_.size(); ++m) {
            const int u2 = u + moves_[m].du, v2 = v + moves_[m].dv;
            if (u2 < 0 || u2 >= nu_ || v2 < 0 || v2 >= nv_) continue;
            const int b = a + plane + moves_[m].du * nv_ + moves_[m].dv;
            if (!free(b)) continue;
            if (opts_.edge_check && !map.isSegmentFree(pa, position(b))) continue;
            raw.push_back(std::uint8_t(m));
          }
        }
    for (int a = (planes_ - 1) * plane; a <= N; ++a) offs[a] = std::uint32_t(raw.size());
    // Backward reachability from the goal (pruning), forward from the start (liveness).
    std::vector<std::uint8_t> toGoal(N, 0), fromStart(N, 0);
    toGoal[goalId()] = 1;
    for (int p = planes_ - 2; p >= 0; --p)
      for (int a = p * plane; a < (p + 1) * plane; ++a)
        for (std::uint32_t e = offs[a]; e < offs[a + 1]; ++e)
          if (toGoal[target(a, moves_[raw[e]])]) {
            toGoal[a] = 1;
            break;
          }
    reachable_ = toGoal[startId()] != 0;
    offs_.assign(N + 1, 0);
    succ_.clear();
    if (reachable_) fromStart[startId()] = 1;
    for (int a = 0; a < N; ++a) {
      offs_[a] = std::uint32_t(succ_.size());
      if (!fromStart[a] || !toGoal[a]) continue;
      for (std::uint32_t e = offs[a]; e < offs[a + 1]; ++e) {
        const int b = target(a, moves_[raw[e]]);
        if (toGoal[b]) {
          succ_.push_back(raw[e]);
          fromStart[b] = 1;
        }
      }
    }
    offs_[N] = std::uint32_t(succ_.size());
    liveNodes_ = 0;
    for (int a = 0; a < N; ++a) liveNodes_ += fromStart[a] && toGoal[a];
    // Heuristic node terms: S (eq. 3) through the summed-volume table, Q (eq. 4).
    VisualDomain dom;
    dom.axis = axis_;
    dom.sign = sign_;
    dom.lookahead = opts_.safety_lookahead;
    dom.lateral = opts_.safety_lateral;
    dom.vertical = opts_.safety_vertical;
    safety_ = safetyGrade(F, dom);
    nodeLogHeur_.assign(N, 0.0);
    const Vec3 g = lattice_->position(goal_);
    const double qFloor = 1e-6 * lattice_->geometry().spacing.minCoeff();
    constexpr double kSFloor = 1e-6;  // S = 0 only where nothing ahead is free; keep ln finite
    for (int a = 0; a < N; ++a) {
      if (!fromStart[a] || !toGoal[a]) continue;
      const Index3 n = index(a);
      const double S = std::max(double(safety_(n[0], n[1], n[2])), kSFloor);
      const double Q = std::max((lattice_->position(n) - g).norm(), qFloor);
      nodeLogHeur_[a] = opts_.w_safety * std::log(S) - opts_.w_goal * std::log(Q);
    }
  }

  const Lattice* lattice_;
  SearchOptions opts_;
  Index3 start_, goal_;
  Axis axis_ = Axis::kX;
  int main_ = 0, lat_ = 1, sign_ = 1, planes_ = 0, nu_ = 0, nv_ = 0;
  std::vector<Move> moves_;
  std::vector<std::uint32_t> offs_;
  std::vector<std::uint8_t> succ_;
  std::vector<double> nodeLogHeur_;
  FieldTensor safety_;
  bool reachable_ = false;
  long long liveNodes_ = 0;
  double buildTime_ = 0;
};

}  // namespace iaco3d
