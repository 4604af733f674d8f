// iaco3d — the ant colony: one main loop (paper §3.5, Steps 1–5), two pheromone policies.
//
//   Colony<ExclusionPheromone>  the paper's IACO: per-ant fields, attraction Λ and exclusion Φ
//                               (eq. 5–9), local deposit (eq. 11), per-ant evaporation (eq. 12),
//                               global deposit (eq. 15);
//   Colony<SharedPheromone>     the paper's classic ACO: one shared node pheromone, local decay
//                               (eq. 10), global reinforcement of the best path (eq. 13–14).
//
// Both share the heuristic H of eq. 1–4, the roulette of §3.3.2 (4) and the search graph, so the
// only difference between them is the pheromone, as in the paper's comparison.
#pragma once

#include <algorithm>
#include <atomic>
#include <cassert>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <vector>

#include "iaco3d/core/options.hpp"
#include "iaco3d/core/parallel.hpp"
#include "iaco3d/core/result.hpp"
#include "iaco3d/core/termination.hpp"
#include "iaco3d/search/graph.hpp"

namespace iaco3d {

/// What an observer sees after each iteration.
struct IterationRecord {
  int iteration = 0;            ///< 1-based number of the iteration just finished
  double best_length_m = 0;     ///< best length found so far [m]
  double iteration_best_m = 0;  ///< best length of this iteration [m]
  double elapsed_s = 0;         ///< planning time so far [s]
  /// Issue 23 item 5: the best equals the known exact optimum: this was the run's last iteration.
  bool at_optimum = false;
};
/// Called after each iteration; returning false stops the run (status kCancelled).
using IterationCallback = std::function<bool(const IterationRecord&)>;

/// A path's fitness under Fitness::kRefined: the length of its refined path [m] (inf when no
/// path meets the map and the vehicle limits), and whether the refinement was stopped early (its
/// length is then that of the best valid path so far, and the colony stops too).
struct FitnessValue {
  double length_m = std::numeric_limits<double>::infinity();
  bool stopped = false;
};
/// Scores an ant path (plane-frame node ids, start to goal) for Fitness::kRefined; must give the
/// same value for the same path (refinedFitness in planners/fitness.hpp does).
using FitnessFunction = std::function<FitnessValue(const std::vector<int>&)>;

/// The random source: std::mt19937_64 (fully specified by the C++ standard) and a portable
/// mapping to [0, 1), so the same seed gives the same path for any thread count; the test
/// iaco3d_consumer checks that g++ and clang++ builds (x86-64 Linux) print the same paths.
class alignas(64) Rng {  // a cache line of its own: ants on other threads draw beside it
 public:
  explicit Rng(std::uint64_t seed) : gen_(seed) {}
  /// Stream `stream` of `seed`: the engine seeded through std::seed_seq (also specified by the
  /// standard) from both; a colony gives each ant its own stream, so an ant's draws never depend
  /// on the other ants, on their order or on the thread that builds it.
  Rng(std::uint64_t seed, std::uint64_t stream) {
    std::seed_seq seq{std::uint32_t(seed), std::uint32_t(seed >> 32), std::uint32_t(stream),
                      std::uint32_t(stream >> 32)};
    gen_.seed(seq);
  }
  double uniform() { return double(gen_() >> 11) * 0x1.0p-53; }

 private:
  std::mt19937_64 gen_;
};

/// A colony's memory of the iteration's paths, handed to the pheromone policy's global update.
struct ColonyPaths {
  const std::vector<std::vector<int>>& paths;  ///< this iteration's path of each ant
  const std::vector<double>& lengths;          ///< their lengths [m]
  const std::vector<int>& reinforced;          ///< the path the global update reinforces
  double reinforcedLength = 0;                 ///< its length [m]
  int reinforcedAnt = 0;                       ///< the ant that built it
};

/// IACO pheromone (eq. 5–9, 11, 12, 15): ant k keeps its own field τ^k over the nodes.
///
/// All fields evaporate by the same factor at the same time (eq. 12), so they are stored as
/// τ^k = s · t^k with one shared scale s: evaporation is O(1), and eq. 8–9 depend only on ratios
/// t^k / Σ_{m≠k} t^m, in which s cancels. When s falls below 1e-100 the fields are rescaled and
/// floored at 1e-250 so that thousands of iterations stay finite (see docs/algorithm.md).
///
/// Memory follows the nodes a deposit has reached: until then every field of a node holds the
/// same t (untouchedT_), so the node needs no entry; its first deposit gives it a slot (slot_,
/// by live node) with one t per ant. The ln of each ant's pheromone factor at each slot is cached
/// and refreshed only where a deposit changed a field, so a transition costs one exp per
/// candidate; the caches are held ant by ant, so that ants built on different threads never
/// write the same cache line.
class ExclusionPheromone {
 public:
  using Options = IacoOptions;

  ExclusionPheromone(const SearchGraph& g, const Options& o)
      : g_(&g),
        o_(o),
        ants_(o.ants),
        untouchedT_(o.tau0),
        initialLogw_(o.alpha * std::log(1.0 / std::max(o.ants - 1, 1))),
        slot_((checkSize(g, o), std::size_t(g.liveNodeCount())), -1) {
    // (all fields start equal: τ^k / Π^k = 1 / (A − 1) everywhere). The arrays are sized for a
    // slot at every live node but left unwritten (LargeAllocator): a slot's entries are written
    // when it is made, so only the pages of made slots are ever touched. A small graph gets
    // every slot at once, in live order; the values are those the slots would get on their
    // first deposit, so results do not depend on it.
    const std::size_t L = slot_.size(), A = std::size_t(o.ants);
    const std::size_t cache = (L + kChunk - 1) / kChunk * kChunk * A;  // whole chunks
    t_.resize(L * A);
    logw_.resize(cache);
    entryVersion_.resize(cache);
    nodeVersion_.reserve(L);
    if (double(L) * double(A) <= kEagerEntries)
      for (std::size_t c = 0; c < L; ++c) slot_[c] = int(makeSlot());
  }

  /// ln of the pheromone factor of eq. 9 for each candidate b of ant k:
  /// η ∝ (Λ^k / Φ^k)^α (eq. 8) and Λ^k / Φ^k ∝ τ^k(b) / Π^k(b) (eq. 5–7), the normalising sums
  /// of eq. 5, 6 and 8 being common to all candidates of one choice. Safe to call for different
  /// ants on different threads at once (only ant k's cache is written).
  void logWeights(int k, const int* targets, int n, double* out) const {
    for (int c = 0; c < n; ++c) out[c] = logFactor(k, targets[c]);
  }

  /// Eq. 11: τ^k(b) += Q^k when ant k passes node b.
  void onVisit(int k, int node) {
    if (o_.local_factor > 0) {
      const std::size_t e = slotOf(node);
      t_[e * ants_ + std::size_t(k)] += o_.local_factor * o_.deposit / s_;
      touch(e);
    }
  }

  /// Eq. 12 then eq. 15, after all ants have built their paths.
  void onIterationEnd(const ColonyPaths& it) {
    s_ *= 1.0 - o_.rho;                                       // eq. 12 for every field at once
    const double f = it.reinforcedLength / o_.cost_unit_m;    // f(x^k(t)), the best fitness
    const double add = o_.deposit / f / s_;                   // eq. 15: Q^k / f
    for (std::size_t n = 1; n < it.reinforced.size(); ++n) {  // the start node is never chosen
      const std::size_t e = slotOf(it.reinforced[n]);
      double* tb = &t_[e * ants_];
      if (o_.global_deposit == GlobalDeposit::kBestAnt) {
        tb[it.reinforcedAnt] += add;
      } else {
        for (int m = 0; m < ants_; ++m) tb[m] += add;
      }
      touch(e);
    }
    if (s_ < 1e-100) rescale();
  }

  /// τ^k at a node (tests, pictures).
  double tau(int k, int node) const {
    const int e = slot_[live(node)];
    return s_ * (e >= 0 ? t_[std::size_t(e) * ants_ + std::size_t(k)] : untouchedT_);
  }
  /// ln of ant k's pheromone factor (τ^k / Π^k)^α at a node (tests).
  double logFactor(int k, int node) const {
    const int e = slot_[live(node)];
    if (e < 0) return initialLogw_;  // no deposit here yet: every field still equal
    const auto se = std::size_t(e), ke = cacheIndex(k, se);
    std::uint32_t& version = entryVersion_[ke];
    double& logw = logw_[ke];
    if (version != nodeVersion_[se]) {  // a deposit changed this node since
      version = nodeVersion_[se];
      logw = o_.alpha * std::log(t_[se * ants_ + std::size_t(k)] / exclusion(k, se));
    }
    return logw;
  }
  /// Bytes of per-ant state per node a deposit reached (τ and the cached factor, 8 B each, its
  /// version 4 B).
  static constexpr double bytesPerNodeAndAnt() { return 20.0; }

 private:
  static constexpr double kFloor = 1e-250;
  /// Live nodes × ants up to which every slot is made at the start (20 B each: 1.3 MB).
  static constexpr double kEagerEntries = 65536;
  /// Largest per-ant pheromone store accepted, should the deposits reach every live node.
  static constexpr double kMaxBytes = 8.0 * (1ull << 30);

  /// The compact index of a live node (every node an ant can stand on is live).
  std::size_t live(int node) const {
    assert(g_->liveIndex(node) >= 0 && "pheromone is held on live nodes only");
    return std::size_t(g_->liveIndex(node));
  }

  static void checkSize(const SearchGraph& g, const Options& o) {
    const double entries = double(g.liveNodeCount()) * o.ants;
    if (entries * bytesPerNodeAndAnt() > kMaxBytes)
      throw InvalidInput("iaco.ants = " + detail::str(o.ants) + " on a graph of " +
                         detail::str(g.liveNodeCount()) + " live nodes needs up to " +
                         detail::str(entries * bytesPerNodeAndAnt() / (1 << 30)) +
                         " GiB of per-ant pheromone; at most 8 GiB are allowed (fewer ants or a "
                         "coarser lattice)");
  }

  /// The slot of a node, made on its first deposit.
  std::size_t slotOf(int node) {
    int& e = slot_[live(node)];
    if (e < 0) e = int(makeSlot());
    return std::size_t(e);
  }
  /// A new slot: every ant's t the untouched value, every cached factor the initial one, valid.
  std::size_t makeSlot() {
    const std::size_t e = nodeVersion_.size();
    nodeVersion_.push_back(0);
    std::fill(t_.begin() + std::ptrdiff_t(e * ants_), t_.begin() + std::ptrdiff_t((e + 1) * ants_),
              untouchedT_);
    for (int k = 0; k < ants_; ++k) {
      logw_[cacheIndex(k, e)] = initialLogw_;
      entryVersion_[cacheIndex(k, e)] = 0;
    }
    return e;
  }
  /// Where ant k's cached factor of slot e lives: in chunks of kChunk slots, each chunk ant by
  /// ant (kChunk entries of ant 0, then of ant 1, ...). Ants built on different threads thus
  /// never write the same cache line, and the slots made so far fill a dense prefix of the
  /// array, so only its pages are touched.
  std::size_t cacheIndex(int k, std::size_t e) const {
    return ((e / kChunk) * std::size_t(ants_) + std::size_t(k)) * kChunk + e % kChunk;
  }
  static constexpr std::size_t kChunk = 4096;

  /// Π^k(b) of eq. 7: the pheromone of every other ant at the node, summed without τ^k so that
  /// it does not cancel where τ^k dominates; floored so that the ratio stays finite.
  double exclusion(int k, std::size_t e) const {
    const double* tb = &t_[e * ants_];
    double others = 0;
    for (int m = 0; m < k; ++m) others += tb[m];
    for (int m = k + 1; m < ants_; ++m) others += tb[m];
    return others > 0 ? others : kFloor;
  }
  /// A deposit changed the fields at slot e: its cached factors are out of date. Versions are
  /// 32-bit; before one wraps, every cache is invalidated at once (version 1 everywhere, entries
  /// 0), so a stale entry can never match its node's version again.
  void touch(std::size_t e) {
    if (++nodeVersion_[e] != std::numeric_limits<std::uint32_t>::max()) return;
    std::fill(nodeVersion_.begin(), nodeVersion_.end(), 1u);
    for (std::size_t e = 0; e < nodeVersion_.size(); ++e)
      for (int k = 0; k < ants_; ++k) entryVersion_[cacheIndex(k, e)] = 0u;
  }
  void rescale() {
    for (std::size_t e = 0; e < nodeVersion_.size() * std::size_t(ants_); ++e)
      t_[e] = std::max(t_[e] * s_, kFloor);
    untouchedT_ = std::max(untouchedT_ * s_, kFloor);
    s_ = 1.0;
    for (std::size_t e = 0; e < nodeVersion_.size(); ++e) touch(e);  // every cache out of date
  }

  const SearchGraph* g_;
  Options o_;
  int ants_;
  double untouchedT_;      // t of every ant at a node no deposit has reached
  double initialLogw_;     // the cached factor of every entry of a new slot
  LargeVector<int> slot_;  // by live node: its slot, -1 before its first deposit
  LargeVector<double> t_;  // slot-major: t_[slot * ants + k], written up to the made slots
  // Cache of α · ln(τ^k / Π^k), ant by ant: logw_[cacheIndex(k, slot)]; an entry is valid while
  // its version equals its slot's (a deposit at a node bumps the node's version). Not
  // observable state.
  mutable LargeVector<double> logw_;
  mutable LargeVector<std::uint32_t> entryVersion_;
  std::vector<std::uint32_t> nodeVersion_;  // by slot: as many as slots are made
  double s_ = 1.0;
};

/// Classic ACO pheromone (eq. 10, 13, 14): one field shared by all ants over the live nodes,
/// held as ln τ so that any number of local decays stays finite.
class SharedPheromone {
 public:
  using Options = AcoOptions;

  SharedPheromone(const SearchGraph& g, const Options& o)
      : g_(&g),
        o_(o),
        logTau_(std::size_t(g.liveNodeCount()), std::log(o.tau0)),
        logDecay_(std::log1p(-o.zeta)) {}

  /// ln τ(b)^α for each candidate.
  void logWeights(int, const int* targets, int n, double* out) const {
    for (int c = 0; c < n; ++c) out[c] = o_.alpha * logTau_[live(targets[c])];
  }

  /// Eq. 10: τ = (1 − ζ) τ on the node the ant just passed.
  void onVisit(int, int node) { logTau_[live(node)] += logDecay_; }

  /// Eq. 13–14 on the nodes of the reinforced path: τ = (1 − ρ) τ + ρ K / min length.
  void onIterationEnd(const ColonyPaths& it) {
    const double delta = o_.k / (it.reinforcedLength / o_.cost_unit_m);  // eq. 14
    const double a = std::log1p(-o_.rho), b = std::log(o_.rho * delta);
    for (std::size_t n = 1; n < it.reinforced.size(); ++n) {
      double& l = logTau_[live(it.reinforced[n])];
      const double x = a + l, hi = std::max(x, b);  // ln((1 − ρ) τ + ρ Δτ), eq. 13
      l = hi + std::log1p(std::exp(std::min(x, b) - hi));
    }
  }

  double tau(int, int node) const { return std::exp(logTau_[live(node)]); }

 private:
  std::size_t live(int node) const {
    assert(g_->liveIndex(node) >= 0 && "pheromone is held on live nodes only");
    return std::size_t(g_->liveIndex(node));
  }

  const SearchGraph* g_;
  Options o_;
  LargeVector<double> logTau_;
  double logDecay_;
};

namespace detail {

/// The dynamic programme of corridorOptimum, kept between the passes of corridorDescent: row p
/// (the corridor cells of plane p) depends only on the rows before it and on the path's nodes of
/// planes p − 1 and p, so a pass whose path first differs from the previous pass's at plane d
/// recomputes rows d onward and keeps rows 0 … d − 1 as they are: the same values, bit for bit,
/// as a fresh programme (the same additions in the same order). At 1e6 nodes (steep) a third of
/// a colony run's descent rows are kept.
struct CorridorRows {
  std::vector<int> path;     // the path of the last pass
  std::vector<double> dist;  // by row (plane) and corridor cell
  std::vector<int> prev;     // likewise: the best predecessor cell
  std::vector<int> pu, pv;   // the path's (u, v) by plane
  int radius = -1;           // the corridor's of the last pass
};

/// One pass of corridorOptimum on `rows` (empty: a fresh programme).
inline std::vector<int> corridorPass(const SearchGraph& g, const std::vector<int>& path, int radius,
                                     CorridorRows& rows) {
  const int w = 2 * radius + 1, cells = w * w, P = int(path.size());
  const double inf = std::numeric_limits<double>::infinity();
  int from = 0;  // the first plane whose row is recomputed
  if (rows.radius == radius && rows.path.size() == path.size())
    while (from < P && path[std::size_t(from)] == rows.path[std::size_t(from)]) ++from;
  std::vector<double>& dist = rows.dist;
  std::vector<int>& prev = rows.prev;
  std::vector<int>&pu = rows.pu, &pv = rows.pv;
  if (from == 0) {
    dist.assign(std::size_t(P) * cells, inf);
    prev.assign(dist.size(), -1);
    pu.resize(std::size_t(P));
    pv.resize(std::size_t(P));
  } else if (from < P) {
    std::fill(dist.begin() + std::ptrdiff_t(from) * cells, dist.end(), inf);
    std::fill(prev.begin() + std::ptrdiff_t(from) * cells, prev.end(), -1);
  }
  rows.path = path;
  rows.radius = radius;
  for (int p = from; p < P; ++p) {
    pu[std::size_t(p)] = (path[std::size_t(p)] / g.nv()) % g.nu();
    pv[std::size_t(p)] = path[std::size_t(p)] % g.nv();
  }
  // Corridor cell c of plane p is the node (u, v) = path[p]'s + (c / w − radius, c % w − radius).
  auto node = [&](int p, int c) { return path[p] + (c / w - radius) * g.nv() + (c % w - radius); };
  const int center = radius * w + radius;
  if (from == 0) dist[std::size_t(center)] = 0;
  const auto& moves = g.moves();
  for (int p = std::max(from - 1, 0); p + 1 < P; ++p)
    for (int c = 0; c < cells; ++c) {
      const double da = dist[std::size_t(p) * cells + c];
      if (da == inf) continue;
      const int a = node(p, c);
      // the target's offset from the next plane's path node, before adding the move
      const int du0 = pu[std::size_t(p)] + c / w - radius - pu[std::size_t(p) + 1];
      const int dv0 = pv[std::size_t(p)] + c % w - radius - pv[std::size_t(p) + 1];
      for (const MoveIndex* e = g.successorsBegin(a); e != g.successorsEnd(a); ++e) {
        const Move& m = moves[*e];
        const int du = du0 + m.du, dv = dv0 + m.dv;
        if (du < -radius || du > radius || dv < -radius || dv > radius) continue;
        const std::size_t ib =
            std::size_t(p + 1) * cells + std::size_t((du + radius) * w + dv + radius);
        if (da + m.length < dist[ib]) {
          dist[ib] = da + m.length;
          prev[ib] = c;
        }
      }
    }
  std::vector<int> ids(static_cast<std::size_t>(P));
  int c = center;  // the goal is the centre of the last plane
  for (int p = P - 1; p >= 0; --p) {
    ids[std::size_t(p)] = node(p, c);
    if (p > 0) c = prev[std::size_t(p) * cells + c];
  }
  return ids;
}

}  // namespace detail

/// The shortest path on the graph among those that stay, in every plane, within `radius` nodes
/// across and up/down of `path` (one node per plane, start to goal): dynamic programming over
/// the corridor, planes × (2 radius + 1)^2 nodes. Never longer than `path`, which lies in it.
inline std::vector<int> corridorOptimum(const SearchGraph& g, const std::vector<int>& path,
                                        int radius) {
  detail::CorridorRows rows;
  return detail::corridorPass(g, path, radius, rows);
}

/// corridorOptimum repeated around its own result while that is shorter, at most `rounds` times:
/// each pass may move the path by `radius` nodes, so a path far from a shorter one walks to it.
/// Never longer than `path`. The passes share one programme (detail::CorridorRows), which
/// recomputes only the planes from the first one the path changed in.
inline std::vector<int> corridorDescent(const SearchGraph& g, const std::vector<int>& path,
                                        int radius, int rounds) {
  detail::CorridorRows rows;
  std::vector<int> cur = detail::corridorPass(g, path, radius, rows);
  double len = g.length(cur);
  for (int r = 1; r < rounds; ++r) {
    std::vector<int> next = detail::corridorPass(g, cur, radius, rows);
    const double l = g.length(next);
    if (!(l < len)) break;
    cur = std::move(next);
    len = l;
  }
  return cur;
}

/// The colony: the paper's main loop with a pheromone policy.
template <class Pheromone>
class Colony {
 public:
  using Options = typename Pheromone::Options;

  /// Validates the options (throws InvalidInput naming the field). The ants of an iteration are
  /// built on up to `threads` threads (0: every core; lattices too small to pay for a thread
  /// stay on the calling one); the result is the same for any value.
  Colony(const SearchGraph& graph, Options opts, int threads = 0)
      : g_(graph), o_(std::move(opts)), threads_(threads) {
    o_.validate();
    if (threads < 0 || threads > 1024)
      throw InvalidInput("threads = " + detail::str(threads) +
                         " is out of range: allowed 0 (every core) .. 1024");
  }

  /// Runs the colony until the iteration cap or the callback stops it.
  /// `fitness` scores ant paths when options().fitness is kRefined (ignored for kLattice).
  PlanResult run(const IterationCallback& onIteration = {},
                 const FitnessFunction& fitness = {}) const {
    return run(Termination(), onIteration, fitness);
  }

  /// The same, also stopped by `stop` (polled after every ant): its deadline gives kTimedOut,
  /// its predicate kCancelled, each with the best path so far. A graph whose build was stopped
  /// gives its status and no path.
  ///
  /// With Fitness::kRefined, after the ants (and the local search) of an iteration, its
  /// fitness_ants shortest distinct paths by lattice length are scored by `fitness` (cached by
  /// path): the iteration-best, the global update (eq. 13–15), the best-so-far, the history and
  /// the returned path use that score; the result's length_m stays the lattice length of the
  /// returned path. Without any finite score (every refinement failed, or a stop before the
  /// first iteration ended) the lattice-shortest path is returned.
  /// @throw InvalidInput when the fitness is kRefined and `fitness` is empty.
  PlanResult run(const Termination& stop, const IterationCallback& onIteration = {},
                 const FitnessFunction& fitness = {}) const {
    if (o_.fitness == Fitness::kRefined && !fitness)
      throw InvalidInput(
          "colony.fitness = refined needs the map to refine ant paths: plan through planRequest "
          "(or pass refinedFitness(map, graph, refineOptions) to the colony)");
    Run s(o_, stop, fitness);
    PlanResult r;
    r.seed = o_.seed;
    r.graph_time_s = g_.buildTime();
    if (!detail::graphReady(g_, r)) return r;
    Pheromone pher(g_, o_);  // Step 1: all ants at the start, the pheromone initialised
    while (s.status == Status::kSuccess && r.iterations < o_.iterations &&
           !r.stopped_at_optimum) {        // issue 23 item 5: no iteration after the optimum
      buildPaths(pher, s);                 // Steps 2–4: every ant builds its path
      if (!collectPaths(s, r)) break;      // their lengths and the best so far, in ant order
      localUpdate(pher, s);                // Step 3: eq. 11 (IACO) or eq. 10 (ACO)
      localSearch(s);                      // on the iteration-best path (not in the paper)
      if (s.refined) scoreRefined(s);      // Fitness::kRefined: the refined lengths
      globalUpdate(pher, s);               // Step 5: eq. 15 (IACO) or eq. 13–14 (ACO)
      recordIteration(s, r, onIteration);  // history, observer
    }
    if (s.refined && s.best.path.empty()) s.best.path = s.scores.latticeShortest;  // none finite
    detail::setPath(r, g_, s.best.path);
    r.status = s.status;
    r.time_s = s.elapsed();
    return r;
  }

  const Options& options() const { return o_; }

  /// ln(η · H) of eq. 9 for ant k at `node`, up to a constant common to all candidates: the
  /// pheromone part of eq. 5–8 (IACO) or τ^α (ACO) plus ln H of eq. 1. One entry per successor,
  /// in successor order; `targets` receives the candidate node ids. Both arrays need
  /// graph.successorCount(node) entries. The roulette of construct() draws from exactly these
  /// weights; public so that tests can check eq. 1 and 5–9 against hand-computed values.
  void logTransitionWeights(const Pheromone& pher, int k, int node, int* targets,
                            double* logw) const {
    const auto& moves = g_.moves();
    const MoveIndex* e0 = g_.successorsBegin(node);
    const int n = g_.successorCount(node);
    assert(n <= kMaxMoves && "a node has at most kMaxMoves successors");
    for (int c = 0; c < n; ++c) targets[c] = g_.target(node, moves[e0[c]]);
    pher.logWeights(k, targets, n, logw);  // eq. 5–8 (IACO) or τ^α (ACO)
    // D of eq. 2: the move's length, or through a current the edge's objective (issue 21)
    const auto& edgeD = g_.edgeLogHeuristic();
    const double* eh = edgeD.empty() ? nullptr : edgeD.data() + g_.edgeIndex(e0);
    for (int c = 0; c < n; ++c)  // ln(η · H), eq. 1 and 9
      logw[c] += (eh ? eh[c] : moves[e0[c]].logHeur) + g_.nodeLogHeur(targets[c]);
  }

 private:
  /// The state of Fitness::kRefined within one run: the scoring function, its cache (one entry
  /// per distinct path scored: at most iterations × fitness_ants), and the lattice-shortest path
  /// seen, returned when no path ever gets a finite score.
  struct RefinedScores {
    const FitnessFunction& score;
    std::map<std::vector<int>, double> cache;
    std::vector<int> latticeShortest;
    double latticeShortestLen = std::numeric_limits<double>::infinity();
    bool stopped = false;  ///< a refinement was stopped by the termination

    void keepLatticeShortest(const std::vector<int>& path, double len) {
      if (!(len < latticeShortestLen)) return;
      latticeShortestLen = len;
      latticeShortest = path;
    }
    /// The refined length of a path, from the cache or from `score` (a stopped refinement's
    /// length is used once and not cached).
    double of(const std::vector<int>& path) {
      if (auto hit = cache.find(path); hit != cache.end()) return hit->second;
      const FitnessValue v = score(path);
      if (v.stopped)
        stopped = true;
      else
        cache.emplace(path, v.length_m);
      return v.length_m;
    }
  };

  /// The best path so far, its fitness and the ant that built it.
  struct BestSoFar {
    std::vector<int> path;
    double length = std::numeric_limits<double>::infinity();
    int ant = 0;
    /// Takes the path when strictly shorter (the first of equal paths stays).
    void offer(const std::vector<int>& p, double len, int k) {
      if (!(len < length)) return;
      length = len;
      path = p;
      ant = k;
    }
  };

  /// The last local search of a run, its input path and its result. The iteration-best path is
  /// often the one of the iteration before (half the iterations at 1e6 nodes, always the one
  /// just before), and the search is deterministic, so its result is taken again.
  struct LastLocalSearch {
    std::vector<int> in, out;
  };

  /// Everything one run carries from iteration to iteration (Step 1 of §3.5 sets it up): each
  /// ant's random stream, path, length and choices, the best so far, the iteration's best, the
  /// stop signal and the status.
  struct Run {
    Run(const Options& o, const Termination& until, const FitnessFunction& fitness)
        : stop(until),
          refined(o.fitness == Fitness::kRefined),
          paths(std::size_t(o.ants)),
          lengths(std::size_t(o.ants), 0),
          choices(std::size_t(o.ants), 0),
          built(std::size_t(o.ants), 0),
          scores{fitness, {}, {}} {
      rngs.reserve(std::size_t(o.ants));  // each ant draws from its own stream
      for (int k = 0; k < o.ants; ++k) rngs.emplace_back(o.seed, std::uint64_t(k));
    }
    double elapsed() const {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }

    const Termination& stop;
    const std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
    const bool refined;
    std::vector<Rng> rngs;
    std::vector<std::vector<int>> paths;  // this iteration's path of each ant
    std::vector<double> lengths;          // their lattice lengths [m]
    std::vector<int> choices;             // their node choices
    std::vector<std::uint8_t> built;      // 0: the ant was not built (the run was stopped)
    bool late = false;                    // the deadline fired while the ants were built
    int iterBest = -1;                    // the ant of the iteration's best path
    double iterFit = 0;                   // its fitness [m]
    BestSoFar best;
    RefinedScores scores;
    LastLocalSearch lastLocalSearch;
    Status status = Status::kSuccess;
  };

  /// The run's deadline, polled after every ant and after the refined scoring of an iteration:
  /// the termination's deadline has passed (kTimedOut).
  static bool pastDeadline(const Run& s) { return s.stop.expired(); }

  /// The ants' paths of the iteration, in ant order: their choices counted, the iteration-best
  /// ant (lowest lattice length, the first on ties), the best so far (lattice fitness) or the
  /// lattice-shortest path (refined fitness). Returns false, the status set, when the run was
  /// stopped: an ant not built or a late deadline (kTimedOut), the predicate (kCancelled, polled
  /// after every ant on the calling thread).
  bool collectPaths(Run& s, PlanResult& r) const {
    s.iterBest = -1;
    for (int k = 0; k < o_.ants; ++k) {
      if (!s.built[k]) {
        s.status = Status::kTimedOut;
        break;
      }
      r.ant_steps += s.choices[k];
      if (s.iterBest < 0 || s.lengths[k] < s.lengths[s.iterBest]) s.iterBest = k;
      if (s.refined)
        s.scores.keepLatticeShortest(s.paths[k], s.lengths[k]);
      else
        s.best.offer(s.paths[k], s.lengths[k], k);
      if (s.stop.cancelled()) {
        s.status = Status::kCancelled;
        break;
      }
    }
    if (s.late && s.status == Status::kSuccess) s.status = Status::kTimedOut;
    s.iterFit = s.status == Status::kSuccess ? s.lengths[s.iterBest] : 0;
    return s.status == Status::kSuccess;
  }

  /// Step 3, the local update (eq. 11 or eq. 10), ant by ant on the nodes each passed.
  void localUpdate(Pheromone& pher, const Run& s) const {
    for (int k = 0; k < o_.ants; ++k)
      for (std::size_t n = 1; n < s.paths[k].size(); ++n) pher.onVisit(k, s.paths[k][n]);
  }

  /// Local search on the iteration-best path (not in the paper; off when local_search = 0): the
  /// exact shortest path through its corridor (nodes within local_search across and up/down of
  /// the path in each plane), kept when it is shorter. Deterministic (no random draw), so the
  /// ants' random streams are untouched. With the lattice fitness the best so far follows it.
  void localSearch(Run& s) const {
    if (o_.local_search <= 0) return;
    std::vector<int>& path = s.paths[s.iterBest];
    double& len = s.lengths[s.iterBest];
    if (path != s.lastLocalSearch.in) {
      s.lastLocalSearch.in = path;
      s.lastLocalSearch.out = corridorDescent(g_, path, o_.local_search, o_.local_search_rounds);
    }
    const std::vector<int>& better = s.lastLocalSearch.out;
    const double l = g_.length(better);
    if (l < len) {
      path = better;
      len = l;
      if (!s.refined) s.best.offer(path, len, s.iterBest);
    }
    s.iterFit = len;
    if (s.refined) s.scores.keepLatticeShortest(path, len);
  }

  /// Fitness::kRefined at the end of an iteration: scores the fitness_ants shortest distinct
  /// paths by lattice length (ties: lower ant first), updates the best so far with the scores
  /// and makes the ant of the lowest score the iteration-best (the first candidate on ties; the
  /// lattice-shortest ant when none is finite), its score the iteration's fitness. Stops scoring
  /// when a refinement was stopped; then polls the deadline and the predicate.
  void scoreRefined(Run& s) const {
    std::vector<int> order(s.paths.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = int(k);
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return s.lengths[a] < s.lengths[b]; });
    s.iterBest = order.front();
    s.iterFit = std::numeric_limits<double>::infinity();
    std::vector<int> scored;  // the candidates scored so far, distinct paths
    for (std::size_t n = 0; n < order.size() && int(scored.size()) < o_.fitness_ants; ++n) {
      const int k = order[n];
      if (s.scores.stopped) break;
      bool seen = false;  // the same path as a candidate already scored
      for (int m : scored) seen = seen || s.paths[m] == s.paths[k];
      if (seen) continue;
      scored.push_back(k);
      const double f = s.scores.of(s.paths[k]);
      if (f < s.iterFit) s.iterFit = f, s.iterBest = k;
    }
    s.best.offer(s.paths[s.iterBest], s.iterFit, s.iterBest);
    if (pastDeadline(s) || s.scores.stopped)
      s.status = Status::kTimedOut;
    else if (s.stop.cancelled())
      s.status = Status::kCancelled;
  }

  /// Step 5: the global update with the iteration-best or the global-best path.
  void globalUpdate(Pheromone& pher, const Run& s) const {
    if (o_.best_path == BestPath::kGlobalBest)
      pher.onIterationEnd(ColonyPaths{s.paths, s.lengths, s.best.path, s.best.length, s.best.ant});
    else
      pher.onIterationEnd(
          ColonyPaths{s.paths, s.lengths, s.paths[s.iterBest], s.iterFit, s.iterBest});
  }

  /// Issue 23 item 5: the best so far equals the known exact optimum, within kOptimumTolerance
  /// relative, so no later iteration can find a shorter path. Not compared exactly: the same
  /// moves in another order are a path of the same length whose rounded sum differs in the last
  /// bits (on the steep slope at 1e6 nodes the default IACO holds one 1.1e-11 m above the
  /// optimum's sum for all 100 iterations), and a path's sum depends on nothing but its moves and
  /// their order, so the stop does not depend on the thread count. Where the full run would go
  /// on from such a tie to another one a few ulps shorter, the stopped run keeps the tie it
  /// found first: a path of the same length, another order of moves.
  bool atKnownOptimum(const Run& s) const {
    return o_.stop_at_optimum && (o_.fitness == Fitness::kLattice || o_.known_optimum_is_fitness) &&
           o_.known_optimum_m > 0 && s.best.length <= o_.known_optimum_m * (1 + kOptimumTolerance);
  }

  /// The iteration counted, the best length so far in the history, whether it is the known
  /// optimum (the run's last iteration then), the observer called (its false stops the run:
  /// kCancelled).
  void recordIteration(Run& s, PlanResult& r, const IterationCallback& onIteration) const {
    ++r.iterations;
    r.history.push_back(s.best.length);
    r.stopped_at_optimum = s.status == Status::kSuccess && atKnownOptimum(s);
    if (onIteration &&
        !onIteration(IterationRecord{r.iterations, s.best.length, s.iterFit, s.elapsed(),
                                     r.stopped_at_optimum}) &&
        s.status == Status::kSuccess)
      s.status = Status::kCancelled;
  }

  /// Steps 2–4 of §3.5 for every ant of one iteration; s.late is set when the deadline fired.
  ///
  /// The paper moves all ants one plane at a time: Step 2 (each ant chooses its next node) and
  /// Step 3 (the local update where it arrived) repeat until Step 4 finds every path built. Every
  /// move advances one plane, so each deposit of Step 3 lands on a plane all ants have already
  /// passed: no choice of an iteration depends on another ant's path of that iteration. The ants
  /// are therefore built independently from the pheromone at the start of the iteration, each
  /// from its own random stream, on up to threads_ threads (static blocks of ants: a thread
  /// only writes its ants' slots), and the caller applies Step 3 afterwards, which leaves the
  /// pheromone exactly as the lockstep would. The ants' paths, their choices and the pheromone
  /// are the same for any thread count. `late` (the deadline) is polled after every ant; once it
  /// fires, ants not yet started are not built (built[k] = 0). Each ant's lattice length is
  /// computed with its path.
  void buildPaths(const Pheromone& pher, Run& s) const {
    std::atomic<bool> stopped{false};
    // A block of ants is worth a thread of its own from about kChoicesPerThread node choices.
    const std::size_t grain =
        std::size_t(std::max(1, (kChoicesPerThread + g_.planes() - 1) / g_.planes()));
    parallelFor(
        s.paths.size(), threads_,
        [&](std::size_t k) {
          s.built[k] = 0;
          if (stopped.load(std::memory_order_relaxed)) return;
          s.choices[k] = construct(pher, s.rngs[k], int(k), s.paths[k], s.lengths[k]);
          s.built[k] = 1;
          if (pastDeadline(s)) stopped.store(true, std::memory_order_relaxed);
        },
        grain);
    s.late = stopped.load();
  }

  /// Node choices of one iteration below which its ants stay on one thread: waking a parked
  /// pool worker costs tens of µs (core/parallel.hpp), the ants about 0.1 µs a choice.
  static constexpr int kChoicesPerThread = 512;

  /// Step 2 for one ant: from the start, choose the next node plane by plane with eq. 9 and the
  /// roulette, from the pheromone of the iteration's start. Returns the number of choices;
  /// `length` receives the path's length, the sum of its moves' D as SearchGraph::length sums it
  /// (the same bits).
  int construct(const Pheromone& pher, Rng& rng, int k, std::vector<int>& path,
                double& length) const {
    const auto& moves = g_.moves();
    // One node a plane: the path is sized once and written through a pointer, its length summed
    // in a local. Ants built on other threads write the neighbouring paths and lengths, so
    // nothing of theirs shares a cache line that this loop writes at every step.
    path.resize(std::size_t(g_.planes()));
    int* out = path.data();
    int node = g_.startId();
    *out++ = node;
    double len = 0;
    // One slot per move of the largest window: SearchOptions bounds the window by kMaxWindow, so
    // a node never has more than kMaxMoves successors.
    int targets[kMaxMoves];
    double logw[kMaxMoves];
    int choices = 0;
    while (node != g_.goalId()) {
      const MoveIndex* e0 = g_.successorsBegin(node);
      const int n = g_.successorCount(node);
      assert(n > 0 && "pruning guarantees a successor on every live node");
      int pick = 0;
      if (n > 1) {
        logTransitionWeights(pher, k, node, targets, logw);
        pick = choose(logw, n, rng);
        ++choices;
      }
      const Move& m = moves[e0[pick]];
      node = g_.target(node, m);
      *out++ = node;
      len += m.length;
    }
    assert(out == path.data() + path.size() && "one node a plane, start to goal");
    length = len;
    assert(length == g_.length(path) && "the same sum as SearchGraph::length");
    return choices;
  }

  /// The candidate an ant takes among the n of one choice, from their ln(η · H) in `logw`
  /// (overwritten): with probability q0 the first of highest weight (the ACS rule), otherwise
  /// the roulette of §3.3.2 (4) over P of eq. 9, the weights normalised by the largest.
  int choose(double* logw, int n, Rng& rng) const {
    int best = 0;  // the first candidate of highest weight
    for (int c = 1; c < n; ++c)
      if (logw[c] > logw[best]) best = c;
    if (o_.q0 > 0 && rng.uniform() < o_.q0) return best;
    const double mx = logw[best];
    double sum = 0;
    // Weights below e^-40 ≈ 4e-18 of the largest are below the roulette's 2^-53 resolution:
    // they are taken as 0 rather than spending an exp on them.
    for (int c = 0; c < n; ++c) {
      const double d = logw[c] - mx;
      sum += (logw[c] = d > -40.0 ? std::exp(d) : 0.0);
    }
    double x = rng.uniform() * sum;
    for (int c = 0; c < n; ++c) {
      x -= logw[c];
      if (x < 0) return c;
    }
    return n - 1;
  }

  const SearchGraph& g_;
  Options o_;
  int threads_;
};

/// The paper's improved ant colony with pheromone exclusion.
using Iaco = Colony<ExclusionPheromone>;
/// The paper's classic ant colony baseline.
using Aco = Colony<SharedPheromone>;

}  // namespace iaco3d
