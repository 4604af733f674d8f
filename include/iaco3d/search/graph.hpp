// iaco3d — the plane-to-plane search graph every planner runs on (IACO, ACO, exact optimum).
//
// From the lattice and a start/goal pair it fixes the main axis and its sign (paper §3.3.1: the
// vehicle moves plane Π_i -> Π_{i+1}), lists each node's admissible moves inside the visual
// domain, drops moves whose segment hits the map (edge check), prunes every node from which the
// goal cannot be reached, and precomputes the heuristic terms of eq. 1–4.
//
// Scale: the edge checks and the edge compaction run plane by plane on `SearchOptions::threads`
// threads (each plane writes only its own slots, so the graph is identical for any thread
// count); the reachability passes between them go plane after plane, 64 nodes a machine word
// (each move's nodes of a plane are a bit set, shifted onto the next plane); every per-node
// array a planner reads is indexed by a compact live index (liveIndex()), so memory follows the
// live nodes; the memory the build needs is estimated and bounded before any work is done; a
// Termination is polled once per plane in every pass (edge checks, both reachability passes,
// both compaction passes), once per level row of the safety grade and once per block of the
// heuristic terms, so that a request stops within about one plane's work of its deadline.
#pragma once

#include <algorithm>
#include <atomic>
#include <cassert>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <mutex>
#include <string>
#include <type_traits>
#include <vector>

#include "iaco3d/core/memory.hpp"
#include "iaco3d/core/options.hpp"
#include "iaco3d/core/parallel.hpp"
#include "iaco3d/core/result.hpp"
#include "iaco3d/core/termination.hpp"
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

/// Index of a move in SearchGraph::moves(): the smallest unsigned type that holds every move of
/// the largest window, so that raising kMaxWindow widens it instead of wrapping silently.
using MoveIndex = std::conditional_t<(kMaxMoves <= 0x100), std::uint8_t, std::uint16_t>;
static_assert(kMaxMoves >= 1 && kMaxMoves - 1 <= std::numeric_limits<MoveIndex>::max(),
              "MoveIndex cannot hold every move index of the largest window (kMaxMoves)");

/// One admissible step from plane p to plane p + 1 (plane frame: u across, v vertical).
struct Move {
  int du = 0, dv = 0;
  int delta = 0;       ///< id(target) − id(source) in the plane frame
  double length = 0;   ///< D of eq. 2 [m]
  double logHeur = 0;  ///< −w_distance · ln D, the D-part of ln H (eq. 1)
};

/// What building a graph will take at most, known before it is built.
struct GraphFootprint {
  long long nodes = 0;           ///< plane-frame nodes (planes × across × levels)
  long long feasible_nodes = 0;  ///< feasible ones among them: an upper bound on live nodes
  int moves = 0;                 ///< moves per node (the window)
  double edge_checks = 0;        ///< segment checks at most (feasible nodes × moves)
  double bytes = 0;              ///< peak memory of the build at most [B]
};

/// The search graph in the plane frame (p along the travel direction, u across, v up).
/// Node id = (p · nu + u) · nv + v; p = 0 is the start plane, p = planes − 1 the goal plane.
class SearchGraph {
 public:
  /// Largest build accepted (GraphFootprint::bytes): 4 GiB.
  static constexpr double kMaxBytes = 4.0 * (1ull << 30);
  /// Edges are addressed with 32-bit offsets.
  static constexpr double kMaxEdges = double(std::numeric_limits<std::uint32_t>::max());

  /// Builds the graph. Throws InvalidInput when start or goal are outside the lattice,
  /// infeasible or in the same plane, or when the build would need more than kMaxBytes (checked
  /// before any work); an unreachable goal is not an error (reachable() false: no edges, no live
  /// node, no safety field). `stop` is polled once per plane of every pass: when it fires, the
  /// graph is left empty with status() kTimedOut or kCancelled and every planner returns that
  /// status.
  template <class Map>
  SearchGraph(const Lattice& lattice, const Map& map, const Index3& start, const Index3& goal,
              SearchOptions opts, const Termination& stop = Termination())
      : lattice_(&lattice), opts_(opts), start_(start), goal_(goal) {
    const auto t0 = std::chrono::steady_clock::now();
    opts_.validate();
    setFrame(lattice, start, goal);
    checkFootprint(footprint(lattice, start, goal, opts_), opts_.max_edge_checks);
    makeMoves();
    build(map, stop);
    buildTime_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  /// The memory and work a graph on this lattice would take at most (throws InvalidInput on
  /// bad endpoints or options, like the constructor). Costs one pass over the feasibility of
  /// the lattice between the start and goal planes.
  static GraphFootprint footprint(const Lattice& lattice, const Index3& start, const Index3& goal,
                                  SearchOptions opts) {
    opts.validate();
    SearchGraph frame(lattice, start, goal, opts);
    GraphFootprint f;
    f.nodes = (long long)frame.planes_ * frame.nu_ * frame.nv_;
    f.moves = (2 * opts.window_lateral + 1) * (2 * opts.window_vertical + 1);
    const FeasibilityTensor& F = lattice.feasibility();
    const std::uint8_t* d = F.data();
    const long long lo = std::min(start[frame.main_], goal[frame.main_]);
    const long long hi = std::max(start[frame.main_], goal[frame.main_]);
    const Index3 s = lattice.shape();
    for (long long k = 0; k < s[2]; ++k)
      for (long long j = 0; j < s[1]; ++j)
        for (long long i = 0; i < s[0]; ++i) {
          const long long m = frame.main_ == 0 ? i : j;
          if (m >= lo && m <= hi) f.feasible_nodes += d[(k * s[1] + j) * s[0] + i] != 0;
        }
    f.edge_checks = double(f.feasible_nodes) * f.moves;
    // Per node: offsets, per-plane offsets and live index (3 × 4 B), reachability bits (2 bits)
    // and one bit per move (the moves' bit sets of the reachability passes); over the lattice:
    // the safety grade and its summed-volume table (4 + 4 B); per possible edge its move index
    // twice (the unpruned and the kept edges).
    f.bytes = double(f.nodes) * (12 + (2.0 + f.moves) / 8) + double(lattice.geometry().size()) * 8 +
              2 * f.edge_checks * sizeof(MoveIndex);
    return f;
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
  /// kSuccess when the build finished; kTimedOut / kCancelled when the Termination fired.
  Status status() const { return status_; }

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
  const MoveIndex* successorsBegin(int nid) const { return succ_.data() + offs_[nid]; }
  const MoveIndex* successorsEnd(int nid) const { return succ_.data() + offs_[nid + 1]; }
  int successorCount(int nid) const { return int(offs_[nid + 1] - offs_[nid]); }
  /// The node a move leads to.
  int target(int nid, const Move& m) const { return nid + m.delta; }
  /// Position of a live node in 0 .. liveNodeCount() − 1 (in id order), −1 for any other node:
  /// the index of every per-node array of the planners.
  int liveIndex(int nid) const { return live_[nid]; }
  /// w_safety · ln S(b) − w_goal · ln Q(b): the node part of ln H (eq. 1, 3, 4), live nodes.
  double nodeLogHeur(int nid) const { return nodeLogHeur_[std::size_t(live_[nid])]; }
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

  /// The index of the edge at `e` (a pointer into a node's successors) in 0 .. edgeCount() − 1:
  /// nodes in id order, each node's successors in order.
  std::size_t edgeIndex(const MoveIndex* e) const { return std::size_t(e - succ_.data()); }
  /// Issue 21: the objective's cost of every edge (by edgeIndex; inf: the vehicle cannot hold
  /// it), priced once through a steady current and read by the exact optimum; empty: none.
  void setEdgeCosts(LargeVector<double> cost) {
    assert(cost.empty() || cost.size() == succ_.size());
    edgeCost_ = std::move(cost);
  }
  const LargeVector<double>& edgeCosts() const { return edgeCost_; }
  /// Issue 21: −w_distance · ln D of every edge (by edgeIndex), D from the objective in
  /// still-water metres (planners/cost_model.hpp), in place of the move's logHeur in the
  /// colonies' eq. 1; empty: the move's D, the length (every colony as without currents).
  void setEdgeLogHeuristic(LargeVector<double> logHeur) {
    assert(logHeur.empty() || logHeur.size() == succ_.size());
    edgeLogHeur_ = std::move(logHeur);
  }
  const LargeVector<double>& edgeLogHeuristic() const { return edgeLogHeur_; }

  /// Length [m] of a path given as plane-frame ids: the sum, from the start, of the lengths D of
  /// its moves (eq. 2), the sum the exact optimum minimises, so no path is ever shorter than the
  /// optimum by rounding. A step that is no move of the window counts as its straight distance.
  double length(const std::vector<int>& ids) const {
    double L = 0;
    for (std::size_t n = 1; n < ids.size(); ++n) L += stepLength(ids[n - 1], ids[n]);
    return L;
  }
  /// D of the move from node a to node b (eq. 2), the distance between them when b is not one
  /// move of the window from a.
  double stepLength(int a, int b) const {
    const int pa = a / (nu_ * nv_), pb = b / (nu_ * nv_);
    const int ra = a % (nu_ * nv_), rb = b % (nu_ * nv_);
    const int du = rb / nv_ - ra / nv_, dv = rb % nv_ - ra % nv_;
    const int wl = opts_.window_lateral, wv = opts_.window_vertical;
    if (pb == pa + 1 && std::abs(du) <= wl && std::abs(dv) <= wv)
      return moves_[std::size_t((dv + wv) * (2 * wl + 1) + du + wl)].length;
    return (position(b) - position(a)).norm();
  }

 private:
  /// The frame only (footprint()): no moves, no build.
  SearchGraph(const Lattice& lattice, const Index3& start, const Index3& goal,
              const SearchOptions& opts)
      : lattice_(&lattice), opts_(opts), start_(start), goal_(goal) {
    setFrame(lattice, start, goal);
  }

  static void checkEndpoint(const Lattice& l, const Index3& n, const char* what) {
    if (!l.contains(n))
      throw InvalidInput(std::string(what) + " index " + detail::str(n) +
                         " is outside the lattice: allowed 0 .. " +
                         detail::str(Index3(l.shape() - 1)));
    if (!l.feasible(n))
      throw InvalidInput(std::string(what) + " index " + detail::str(n) + " at " +
                         detail::str(l.position(n)) + " is an infeasible node");
  }

  static void checkFootprint(const GraphFootprint& f, double maxEdgeChecks) {
    if (f.bytes > kMaxBytes)
      throw InvalidInput("the search graph of " + detail::str(f.nodes) + " nodes (" +
                         detail::str(f.feasible_nodes) + " feasible, " + detail::str(f.moves) +
                         " moves each) needs up to " + detail::str(f.bytes / (1 << 20)) +
                         " MiB; at most " + detail::str(kMaxBytes / (1 << 20)) +
                         " MiB are allowed (a coarser lattice or a smaller window)");
    if (f.edge_checks > maxEdgeChecks)
      throw InvalidInput("the search graph of " + detail::str(f.nodes) + " nodes (" +
                         detail::str(f.feasible_nodes) + " feasible, " + detail::str(f.moves) +
                         " moves each) needs up to " + detail::str(f.edge_checks) +
                         " segment checks; search.max_edge_checks allows " +
                         detail::str(maxEdgeChecks) +
                         " (a bound on the request's time): a coarser lattice, fewer "
                         "levels, a smaller window, or a larger search.max_edge_checks");
    if (f.edge_checks > kMaxEdges)
      throw InvalidInput("the search graph of " + detail::str(f.nodes) + " nodes may have " +
                         detail::str(f.edge_checks) + " edges; at most " + detail::str(kMaxEdges) +
                         " are allowed (a coarser lattice)");
  }

  /// Main axis, its sign and the plane frame (paper §3.3.1).
  void setFrame(const Lattice& lattice, const Index3& start, const Index3& goal) {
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
  }

  /// The visual-domain window of moves with D (eq. 2) and its part of ln H (eq. 1).
  void makeMoves() {
    const Vec3& h = lattice_->geometry().spacing;
    for (int dv = -opts_.window_vertical; dv <= opts_.window_vertical; ++dv)
      for (int du = -opts_.window_lateral; du <= opts_.window_lateral; ++du) {
        Move m;
        m.du = du;
        m.dv = dv;
        m.length = Vec3(h[main_], du * h[lat_], dv * h[2]).norm();
        m.logHeur = -opts_.w_distance * std::log(m.length);
        m.delta = nu_ * nv_ + du * nv_ + dv;
        moves_.push_back(m);
      }
    assert(int(moves_.size()) <= kMaxMoves && "options.hpp bounds the window by kMaxWindow");
  }

  /// Admissible moves of one plane before pruning (window, feasibility, edge check); offsets
  /// are local to the plane.
  struct PlaneMoves {
    std::vector<std::uint32_t> offs;  // nu · nv + 1
    std::vector<MoveIndex> moves;
    /// Per move m, words() words: bit l set when node l has move m (for the reachability passes,
    /// which then handle 64 nodes a word).
    std::vector<std::uint64_t> has;
  };

  /// 64-bit words of a bit set over the nodes of one plane.
  std::size_t words() const { return (std::size_t(nu_) * std::size_t(nv_) + 63) / 64; }
  /// The shift of move m's target within the next plane: l' = l + shift(m).
  std::ptrdiff_t shift(std::size_t m) const {
    return std::ptrdiff_t(moves_[m].du) * nv_ + std::ptrdiff_t(moves_[m].dv);
  }
  /// Bits `at` .. `at` + 63 of the plane bit set `b` (`n` words), 0 outside it.
  static std::uint64_t bitsFrom(const std::uint64_t* b, std::size_t n, std::ptrdiff_t at) {
    const std::ptrdiff_t q = at >= 0 ? at / 64 : -((-at + 63) / 64), r = at - 64 * q;
    auto word = [&](std::ptrdiff_t i) { return i >= 0 && i < std::ptrdiff_t(n) ? b[i] : 0; };
    const std::uint64_t lo = word(q) >> r;
    return r == 0 ? lo : lo | word(q + 1) << (64 - r);
  }
  static bool bit(const std::uint64_t* b, std::size_t l) { return (b[l >> 6] >> (l & 63)) & 1u; }

  bool isFeasible(int nid) const {
    const Index3 n = index(nid);
    return lattice_->feasibility()(n[0], n[1], n[2]) != 0;
  }

  /// Lattice index of plane-frame node (p, u, v).
  Index3 latticeIndex(int p, int u, int v) const {
    Index3 n;
    n[main_] = start_[main_] + sign_ * p;
    n[lat_] = u;
    n[2] = v;
    return n;
  }

  /// False when no start–goal path can pass (p, u, v) whatever the map: a path advances one
  /// plane a step and moves at most window_lateral across and window_vertical up or down, so
  /// a node farther from the start or the goal than that many steps allow is never live. Its
  /// edges are not checked; the graph is the same (no live node reaches such a node, so its
  /// reachability never counts).
  bool withinReach(int p, int u, int v) const {
    const long long wl = opts_.window_lateral, wv = opts_.window_vertical;
    const long long back = planes_ - 1 - p;
    return std::abs(u - start_[lat_]) <= p * wl && std::abs(v - start_[2]) <= p * wv &&
           std::abs(u - goal_[lat_]) <= back * wl && std::abs(v - goal_[2]) <= back * wv;
  }

  /// Per node of plane p: feasible and within reach (column-major u, v as the ids).
  std::vector<std::uint8_t> planeCandidates(int p, bool reach) const {
    const FeasibilityTensor& F = lattice_->feasibility();
    std::vector<std::uint8_t> c(std::size_t(nu_) * nv_, 0);
    for (int u = 0; u < nu_; ++u)
      for (int v = 0; v < nv_; ++v) {
        const Index3 n = latticeIndex(p, u, v);
        c[std::size_t(u) * nv_ + v] = F(n[0], n[1], n[2]) != 0 && (!reach || withinReach(p, u, v));
      }
    return c;
  }

  /// A map that judges the segments over one horizontal footprint at once (SegmentFan of the
  /// bathymetry map); any other map is asked segment by segment.
  template <class M, class = void>
  struct HasSegmentFan : std::false_type {};
  template <class M>
  struct HasSegmentFan<M, std::void_t<decltype(std::declval<const M&>().segmentFan(
                              Vec3(), Vec3(), std::vector<double>()))>> : std::true_type {};
  /// The fan type of such a map (int, unused, for any other).
  template <class M, bool = HasSegmentFan<M>::value>
  struct FanOf {
    using type = int;
  };
  template <class M>
  struct FanOf<M, true> {
    using type =
        decltype(std::declval<const M&>().segmentFan(Vec3(), Vec3(), std::vector<double>()));
  };

  /// Per node of plane p: the map calls its position free (isFree), where `candidates` is set.
  template <class Map>
  std::vector<std::uint8_t> planeEndsFree(const Map& map, int p,
                                          const std::vector<std::uint8_t>& candidates) const {
    std::vector<std::uint8_t> f(candidates.size(), 0);
    for (int u = 0; u < nu_; ++u)
      for (int v = 0; v < nv_; ++v) {
        const std::size_t l = std::size_t(u) * nv_ + v;
        if (candidates[l]) f[l] = map.isFree(lattice_->position(latticeIndex(p, u, v)));
      }
    return f;
  }

  /// The edge check of one move: isSegmentFree(a, b), decided by the footprint's fan where it
  /// can (Map with segmentFan: both ends free, then SegmentFan::verdict, the exact test only when
  /// the verdict is too close to call), so the answer is the exact test's either way. `b` gives
  /// the end position, computed only when the exact test needs it.
  template <class Map, class Fan, class End>
  static bool segmentFree(const Map& map, const Vec3& pa, End&& b, bool endsFree, const Fan* fan,
                          int climb) {
    if constexpr (HasSegmentFan<Map>::value) {
      if (!endsFree) return false;
      const int verdict = fan->verdict(pa.z(), climb);
      if (verdict != Fan::kUndecided) return verdict == Fan::kFree;
    }
    return map.isSegmentFree(pa, b());
  }

  template <class Map>
  PlaneMoves collectPlane(const Map& map, int p) const {
    constexpr bool kFans = HasSegmentFan<Map>::value;
    using Fan = typename FanOf<Map>::type;
    const bool check = opts_.edge_check;
    const std::vector<std::uint8_t> from = planeCandidates(p, true);
    const std::vector<std::uint8_t> to = planeCandidates(p + 1, true);
    std::vector<std::uint8_t> fromFree, toFree;
    if (kFans && check)
      fromFree = planeEndsFree(map, p, from), toFree = planeEndsFree(map, p + 1, to);
    const int wl = opts_.window_lateral, wv = opts_.window_vertical;
    std::vector<double> climbs;  // of the moves' dv, by dv + window_vertical
    for (int dv = -wv; dv <= wv; ++dv) climbs.push_back(dv * lattice_->geometry().spacing.z());
    std::vector<Fan> fans(std::size_t(2 * wl + 1));
    PlaneMoves pm;
    pm.offs.reserve(std::size_t(nu_) * nv_ + 1);
    const std::size_t W = words();
    pm.has.assign(moves_.size() * W, 0);
    pm.moves.reserve(std::size_t(std::count(from.begin(), from.end(), 1)) * moves_.size());
    for (int u = 0; u < nu_; ++u) {
      bool fansMade = false;
      for (int v = 0; v < nv_; ++v) {
        pm.offs.push_back(std::uint32_t(pm.moves.size()));
        const std::size_t la = std::size_t(u) * nv_ + v;
        if (!from[la]) continue;
        const Vec3 pa = lattice_->position(latticeIndex(p, u, v));
        if constexpr (kFans) {
          if (check && !fansMade) {  // the fans of column u, once, when a node of it needs them
            for (int du = -wl; du <= wl; ++du)
              if (u + du >= 0 && u + du < nu_)
                fans[std::size_t(du + wl)] =
                    map.segmentFan(pa, lattice_->position(latticeIndex(p + 1, u + du, 0)), climbs);
            fansMade = true;
          }
        }
        for (std::size_t m = 0; m < moves_.size(); ++m) {
          const int u2 = u + moves_[m].du, v2 = v + moves_[m].dv;
          if (u2 < 0 || u2 >= nu_ || v2 < 0 || v2 >= nv_) continue;
          const std::size_t lb = std::size_t(u2) * nv_ + v2;
          if (!to[lb]) continue;
          if (check) {
            const auto pb = [&] { return lattice_->position(latticeIndex(p + 1, u2, v2)); };
            const bool endsFree = kFans && fromFree[la] && toFree[lb];
            if (!segmentFree(map, pa, pb, endsFree, &fans[std::size_t(moves_[m].du + wl)],
                             moves_[m].dv + wv))
              continue;
          }
          pm.moves.push_back(MoveIndex(m));
          pm.has[m * W + (la >> 6)] |= std::uint64_t(1) << (la & 63);
        }
      }
    }
    pm.offs.push_back(std::uint32_t(pm.moves.size()));
    return pm;
  }

  /// Planes worth a thread of their own in the passes over whole planes: ~2e5 candidate moves
  /// (~1 ms of edge checks), so a paper-sized lattice (21 × 11 nodes a plane) stays on the
  /// calling thread.
  std::size_t planeGrain() const {
    const std::size_t perPlane = std::size_t(nu_) * std::size_t(nv_) * moves_.size();
    return std::max<std::size_t>(1, 200000 / std::max<std::size_t>(perPlane, 1));
  }

  /// f(p) for the planes p in [0, count) in parallel, each after a poll of `poll` (SharedPoll: the
  /// predicate is called under a lock); false, the planes after the poll left undone, when it
  /// fired.
  template <class F>
  bool forPlanes(std::size_t count, SharedPoll& poll, F&& f) const {
    parallelFor(
        count, opts_.threads,
        [&](std::size_t p) {
          if (!poll()) f(p);
        },
        planeGrain());
    return !poll.fired();
  }

  /// Every plane's moves, planes in parallel; false when `poll` fired (once per plane).
  template <class Map>
  bool collectMoves(const Map& map, SharedPoll& poll, std::vector<PlaneMoves>& planes) {
    planes.assign(std::size_t(planes_ - 1), PlaneMoves{});
    return forPlanes(planes.size(), poll,
                     [&](std::size_t p) { planes[p] = collectPlane(map, int(p)); });
  }

  /// Bit sets over the nodes, plane by plane (words() words a plane).
  using PlaneBits = std::vector<std::uint64_t>;

  /// Backward reachability from the goal: bit a set when some path leads from node a to the
  /// goal. Plane by plane from the goal's, 64 nodes a word: a node reaches the goal when one of its
  /// moves m leads to a node that does, so plane p's set is the OR over the moves of has(m) AND the
  /// next plane's set shifted by m. Exact booleans: the same for any thread count. False when
  /// `poll` fired (once per plane).
  bool markGoalReachable(const std::vector<PlaneMoves>& planes, SharedPoll& poll,
                         PlaneBits& goal) const {
    const std::size_t W = words();
    goal.assign(std::size_t(planes_) * W, 0);
    const std::size_t g = std::size_t(goalId() - (planes_ - 1) * nu_ * nv_);
    goal[std::size_t(planes_ - 1) * W + (g >> 6)] = std::uint64_t(1) << (g & 63);
    for (int p = planes_ - 2; p >= 0; --p) {
      if (poll()) return false;
      std::uint64_t* here = &goal[std::size_t(p) * W];
      const std::uint64_t* next = here + W;
      for (std::size_t m = 0; m < moves_.size(); ++m) {
        const std::uint64_t* has = &planes[std::size_t(p)].has[m * W];
        const std::ptrdiff_t s = shift(m);
        for (std::size_t w = 0; w < W; ++w)
          if (has[w]) here[w] |= has[w] & bitsFrom(next, W, std::ptrdiff_t(64 * w) + s);
      }
    }
    return true;
  }

  /// Forward reachability from the start among the nodes that reach the goal: bit a set when a
  /// is on some start–goal path (live). A node of plane p + 1 is reached when a live node of
  /// plane p has a move to it; live = reached AND reaches the goal. 64 nodes a word, as above.
  /// False when `poll` fired (once per plane).
  bool markLive(const std::vector<PlaneMoves>& planes, const PlaneBits& goal, SharedPoll& poll,
                PlaneBits& live) const {
    const std::size_t W = words();
    live.assign(std::size_t(planes_) * W, 0);
    const std::size_t s0 = std::size_t(startId());
    live[s0 >> 6] = std::uint64_t(1) << (s0 & 63);
    for (int p = 0; p + 1 < planes_; ++p) {
      if (poll()) return false;
      const std::uint64_t* here = &live[std::size_t(p) * W];
      std::uint64_t* next = &live[std::size_t(p + 1) * W];
      for (std::size_t m = 0; m < moves_.size(); ++m) {
        const std::uint64_t* has = &planes[std::size_t(p)].has[m * W];
        const std::ptrdiff_t s = shift(m);
        for (std::size_t w = 0; w < W; ++w) {  // next[l'] |= (here AND has)[l' - s]
          const std::ptrdiff_t at = std::ptrdiff_t(64 * w) - s;
          next[w] |= bitsFrom(here, W, at) & bitsFrom(has, W, at);
        }
      }
      const std::uint64_t* reaches = &goal[std::size_t(p + 1) * W];
      for (std::size_t w = 0; w < W; ++w) next[w] &= reaches[w];
    }
    return true;
  }

  /// Keeps the edges between live nodes (`live`, from markLive) and numbers the live nodes
  /// (live_): the arrays of one sequential pass over the nodes in id order, built with the planes
  /// in parallel. Pass 1: each plane moves each live node's kept edges (those to nodes that reach
  /// the goal, which a live node's moves make live) to the front of its raw ones and notes their
  /// count in offs_, and counts its live nodes and kept edges. A prefix sum over the planes gives
  /// each plane its first live number and edge slot. Pass 2: each plane numbers its live nodes,
  /// turns the counts into offsets and copies the kept edges into place. False when `poll` fired
  /// (once per plane of each pass).
  bool keepLiveEdges(std::vector<PlaneMoves>& planes, const PlaneBits& goal, const PlaneBits& live,
                     SharedPoll& poll) {
    const int N = nodeCount();
    offs_.resize(std::size_t(N) + 1);  // every entry is written below
    live_.resize(std::size_t(N));
    const std::size_t count = std::size_t(planes_);
    std::vector<std::uint32_t> planeEdges(count), planeLive(count);
    if (!forPlanes(count, poll, [&](std::size_t p) {
          keepPlaneLiveEdges(p, planes, goal, live, planeEdges, planeLive);
        }))
      return false;
    std::vector<std::uint32_t> firstEdge(count), firstLive(count);
    const std::size_t total = planeStarts(planeEdges, planeLive, firstEdge, firstLive);
    succ_.resize(total);  // every entry is written by pass 2
    if (!forPlanes(count, poll, [&](std::size_t p) {
          placePlaneLiveEdges(p, planes, firstEdge[p], firstLive[p]);
        }))
      return false;
    offs_[std::size_t(N)] = std::uint32_t(succ_.size());
    return true;
  }

  /// keepLiveEdges' pass 1 over plane p: marks its live nodes (live_ 0, else −1), moves each live
  /// node's kept edges to the front of its raw ones, their count in offs_; the plane's kept
  /// edges and live nodes in planeEdges[p], planeLive[p].
  void keepPlaneLiveEdges(std::size_t p, std::vector<PlaneMoves>& planes, const PlaneBits& goal,
                          const PlaneBits& live, std::vector<std::uint32_t>& planeEdges,
                          std::vector<std::uint32_t>& planeLive) {
    const std::size_t W = words(), P = std::size_t(nu_) * std::size_t(nv_);
    const std::size_t count = std::size_t(planes_);
    const std::uint64_t* here = &live[p * W];
    const std::uint64_t* next = p + 1 < count ? here + W : nullptr;
    const std::uint64_t* reaches = next ? &goal[(p + 1) * W] : nullptr;
    PlaneMoves* pm = next ? &planes[p] : nullptr;
    std::uint32_t edges = 0, liveHere = 0;
    for (std::size_t l = 0; l < P; ++l) {
      const std::size_t a = p * P + l;
      offs_[a] = 0;  // the node's kept edges, until pass 2
      live_[a] = bit(here, l) ? 0 : -1;
      if (live_[a] < 0) continue;
      ++liveHere;
      if (!pm) continue;
      MoveIndex* raw = pm->moves.data() + pm->offs[l];
      const std::uint32_t n = pm->offs[l + 1] - pm->offs[l];
      std::uint32_t kept = 0;
      for (std::uint32_t e = 0; e < n; ++e)
        if (bit(reaches, std::size_t(std::ptrdiff_t(l) + shift(raw[e])))) raw[kept++] = raw[e];
      offs_[a] = kept;
      edges += kept;
    }
    planeEdges[p] = edges;
    planeLive[p] = liveHere;
  }

  /// The prefix sums over the planes: each plane's first edge slot and first live number;
  /// liveNodes_ the live nodes in all; returns the kept edges in all.
  std::size_t planeStarts(const std::vector<std::uint32_t>& planeEdges,
                          const std::vector<std::uint32_t>& planeLive,
                          std::vector<std::uint32_t>& firstEdge,
                          std::vector<std::uint32_t>& firstLive) {
    std::size_t total = 0;
    liveNodes_ = 0;
    for (std::size_t p = 0; p < planeEdges.size(); ++p) {
      firstEdge[p] = std::uint32_t(total);
      firstLive[p] = std::uint32_t(liveNodes_);
      total += planeEdges[p];
      liveNodes_ += planeLive[p];
    }
    return total;
  }

  /// keepLiveEdges' pass 2 over plane p: numbers its live nodes from `number`, turns the kept
  /// counts into offsets from `at` and copies the kept edges into succ_.
  void placePlaneLiveEdges(std::size_t p, const std::vector<PlaneMoves>& planes, std::uint32_t at,
                           std::uint32_t number) {
    const std::size_t P = std::size_t(nu_) * std::size_t(nv_);
    const PlaneMoves* pm = p + 1 < std::size_t(planes_) ? &planes[p] : nullptr;
    for (std::size_t l = 0; l < P; ++l) {
      const std::size_t a = p * P + l;
      const std::uint32_t kept = offs_[a];
      offs_[a] = at;
      if (live_[a] < 0) continue;
      live_[a] = int(number++);
      if (!pm) continue;
      std::copy_n(pm->moves.data() + pm->offs[l], kept, succ_.data() + at);
      at += kept;
    }
  }

  /// Heuristic node terms of the live nodes: S (eq. 3) through the summed-volume table, Q (eq. 4).
  /// False when `poll` fired (once per level row of S, once per block of kGrain nodes here).
  bool computeNodeHeuristic(SharedPoll& poll) {
    VisualDomain dom;
    dom.axis = axis_;
    dom.sign = sign_;
    dom.lookahead = opts_.safety_lookahead;
    dom.lateral = opts_.safety_lateral;
    dom.vertical = opts_.safety_vertical;
    safety_ = safetyGrade(lattice_->feasibility(), dom, opts_.threads, &poll);
    if (poll.fired()) return false;
    nodeLogHeur_.resize(std::size_t(liveNodes_));  // every entry is written below, on every thread
    const Vec3 g = lattice_->position(goal_);
    const double qFloor = 1e-6 * lattice_->geometry().spacing.minCoeff();
    constexpr double kSFloor = 1e-6;       // S = 0 only where nothing ahead is free; keep ln finite
    constexpr std::size_t kGrain = 50000;  // nodes worth a thread (~0.5 ms of logs at live ones)
    const std::size_t N = std::size_t(nodeCount()), blocks = (N + kGrain - 1) / kGrain;
    parallelFor(blocks, opts_.threads, [&](std::size_t b) {
      if (poll()) return;
      for (std::size_t a = b * kGrain; a < std::min(N, (b + 1) * kGrain); ++a) {
        const int c = live_[a];
        if (c < 0) continue;
        const Index3 n = index(int(a));
        const double S = std::max(double(safety_(n[0], n[1], n[2])), kSFloor);
        const double Q = std::max((lattice_->position(n) - g).norm(), qFloor);
        nodeLogHeur_[std::size_t(c)] = opts_.w_safety * std::log(S) - opts_.w_goal * std::log(Q);
      }
    });
    return !poll.fired();
  }

  /// The passes of the build, each polling `stop`; an unreachable goal ends it after the first
  /// reachability pass (the request plans along the route then), a fired poll anywhere leaves
  /// the graph empty with status() kTimedOut or kCancelled.
  template <class Map>
  void build(const Map& map, const Termination& stop) {
    SharedPoll poll(stop);
    std::vector<PlaneMoves> planes;
    PlaneBits goal, live;
    if (collectMoves(map, poll, planes) && markGoalReachable(planes, poll, goal)) {
      reachable_ = bit(goal.data(), std::size_t(startId()));
      if (reachable_ && markLive(planes, goal, poll, live) &&
          keepLiveEdges(planes, goal, live, poll) && computeNodeHeuristic(poll))
        return;
    }
    if (poll.fired()) status_ = poll.cancelled() ? Status::kCancelled : Status::kTimedOut;
    leaveEmpty();
  }

  /// No edges and no live node: the graph of an unreachable goal or of a stopped build.
  void leaveEmpty() {
    reachable_ = false;
    liveNodes_ = 0;
    offs_.assign(std::size_t(nodeCount()) + 1, 0);
    live_.assign(std::size_t(nodeCount()), -1);
    succ_.clear();
    nodeLogHeur_.clear();
    safety_ = FieldTensor();
  }

  const Lattice* lattice_;
  SearchOptions opts_;
  Index3 start_, goal_;
  Axis axis_ = Axis::kX;
  int main_ = 0, lat_ = 1, sign_ = 1, planes_ = 0, nu_ = 0, nv_ = 0;
  std::vector<Move> moves_;
  LargeVector<std::uint32_t> offs_;
  LargeVector<MoveIndex> succ_;
  LargeVector<int> live_;                       // liveIndex() of every node
  LargeVector<double> nodeLogHeur_;             // by live index
  LargeVector<double> edgeCost_, edgeLogHeur_;  // issue 21: by edge index, or empty
  FieldTensor safety_;
  Status status_ = Status::kSuccess;
  bool reachable_ = false;
  long long liveNodes_ = 0;
  double buildTime_ = 0;
};

namespace detail {
/// Fills the path part of a result from plane-frame ids.
inline void setPath(PlanResult& r, const SearchGraph& g, const std::vector<int>& ids) {
  r.indices.clear();
  r.positions.clear();
  for (int id : ids) {
    r.indices.push_back(g.index(id));
    r.positions.push_back(g.position(id));
  }
  r.length_m = g.length(ids);
}

/// The check every planner makes before it plans g: false, with r's status and why, when g's
/// build was stopped (its status) or no lattice path joins start and goal (kNoPath).
inline bool graphReady(const SearchGraph& g, PlanResult& r) {
  if (g.status() != Status::kSuccess) {
    r.status = g.status();
    r.message = "the search graph was not finished: the request was stopped while building it";
    return false;
  }
  if (!g.reachable()) {
    r.status = Status::kNoPath;
    r.message = "no lattice path joins start and goal under the move window";
    return false;
  }
  return true;
}
}  // namespace detail

}  // namespace iaco3d
