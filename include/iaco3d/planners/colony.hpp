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
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : gen_(seed) {}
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

/// IACO pheromone (eq. 5–9, 11, 12, 15): ant k keeps its own field τ^k over the live nodes
/// (SearchGraph::liveIndex), so its memory follows the live part of the graph.
///
/// All fields evaporate by the same factor at the same time (eq. 12), so they are stored as
/// τ^k = s · t^k with one shared scale s: evaporation is O(1), and eq. 8–9 depend only on ratios
/// t^k / Σ_{m≠k} t^m, in which s cancels. When s falls below 1e-100 the fields are rescaled and
/// floored at 1e-250 so that thousands of iterations stay finite (see docs/algorithm.md).
/// The ln of each ant's pheromone factor at each node is cached and refreshed only where a
/// deposit changed a field, so a transition costs one exp per candidate.
class ExclusionPheromone {
 public:
  using Options = IacoOptions;

  ExclusionPheromone(const SearchGraph& g, const Options& o)
      : g_(&g),
        o_(o),
        ants_(o.ants),
        entries_(checkedSize(g, o)),
        t_(new double[entries_]),
        logw_(new double[entries_]),
        entryVersion_(new std::uint32_t[entries_]),
        initialLogw_(o.alpha * std::log(1.0 / std::max(o.ants - 1, 1))),
        nodeVersion_(std::size_t(g.liveNodeCount()), 0),
        made_(std::size_t(g.liveNodeCount()), 0) {}
  // (all fields start equal: τ^k / Π^k = 1 / (A − 1) everywhere). The per-ant arrays are left
  // uninitialised: a node's entries are written when an ant first deposits there (make()), so
  // the memory and the time of a run follow the nodes the ants visit, not the live nodes.

  /// ln of the pheromone factor of eq. 9 for each candidate b of ant k:
  /// η ∝ (Λ^k / Φ^k)^α (eq. 8) and Λ^k / Φ^k ∝ τ^k(b) / Π^k(b) (eq. 5–7), the normalising sums
  /// of eq. 5, 6 and 8 being common to all candidates of one choice.
  void logWeights(int k, const int* targets, int n, double* out) const {
    for (int c = 0; c < n; ++c) out[c] = logFactor(k, targets[c]);
  }

  /// Eq. 11: τ^k(b) += Q^k when ant k passes node b.
  void onVisit(int k, int node) {
    if (o_.local_factor > 0) {
      const std::size_t c = live(node);
      make(c);
      t_[c * ants_ + k] += o_.local_factor * o_.deposit / s_;
      touch(c);
    }
  }

  /// Eq. 12 then eq. 15, after all ants have built their paths.
  void onIterationEnd(const ColonyPaths& it) {
    s_ *= 1.0 - o_.rho;                                       // eq. 12 for every field at once
    const double f = it.reinforcedLength / o_.cost_unit_m;    // f(x^k(t)), the best fitness
    const double add = o_.deposit / f / s_;                   // eq. 15: Q^k / f
    for (std::size_t n = 1; n < it.reinforced.size(); ++n) {  // the start node is never chosen
      const std::size_t node = live(it.reinforced[n]);
      make(node);
      double* tb = &t_[node * ants_];
      if (o_.global_deposit == GlobalDeposit::kBestAnt) {
        tb[it.reinforcedAnt] += add;
      } else {
        for (int m = 0; m < ants_; ++m) tb[m] += add;
      }
      touch(node);
    }
    if (s_ < 1e-100) rescale();
  }

  /// τ^k at a node (tests, pictures).
  double tau(int k, int node) const {
    const std::size_t c = live(node);
    return s_ * (made_[c] ? t_[c * ants_ + k] : o_.tau0);
  }
  /// ln of ant k's pheromone factor (τ^k / Π^k)^α at a node (tests).
  double logFactor(int k, int node) const {
    const std::size_t c = live(node), e = c * ants_ + k;
    if (!made_[c]) return initialLogw_;         // no deposit here yet: every field still τ0
    if (entryVersion_[e] != nodeVersion_[c]) {  // a deposit changed this node since
      entryVersion_[e] = nodeVersion_[c];
      logw_[e] = o_.alpha * std::log(t_[e] / exclusion(k, c));
    }
    return logw_[e];
  }
  /// Bytes of per-ant state per live node (τ and the cached factor, 8 B each, its version 4 B).
  static constexpr double bytesPerNodeAndAnt() { return 20.0; }

 private:
  static constexpr double kFloor = 1e-250;
  /// Largest per-ant pheromone store accepted (three 8-byte values per node and ant).
  static constexpr double kMaxBytes = 8.0 * (1ull << 30);

  /// The compact index of a live node (every node an ant can stand on is live).
  std::size_t live(int node) const {
    assert(g_->liveIndex(node) >= 0 && "pheromone is held on live nodes only");
    return std::size_t(g_->liveIndex(node));
  }

  static std::size_t checkedSize(const SearchGraph& g, const Options& o) {
    const double entries = double(g.liveNodeCount()) * o.ants;
    if (entries * bytesPerNodeAndAnt() > kMaxBytes)
      throw InvalidInput("iaco.ants = " + detail::str(o.ants) + " on a graph of " +
                         detail::str(g.liveNodeCount()) + " live nodes needs " +
                         detail::str(entries * bytesPerNodeAndAnt() / (1 << 30)) +
                         " GiB of per-ant pheromone; at most 8 GiB are allowed (fewer ants or a "
                         "coarser lattice)");
    return std::size_t(entries);
  }

  /// Π^k(b) of eq. 7: the pheromone of every other ant at the node, summed without τ^k so that
  /// it does not cancel where τ^k dominates; floored so that the ratio stays finite.
  double exclusion(int k, std::size_t node) const {
    const double* tb = &t_[node * ants_];
    double others = 0;
    for (int m = 0; m < k; ++m) others += tb[m];
    for (int m = k + 1; m < ants_; ++m) others += tb[m];
    return others > 0 ? others : kFloor;
  }
  /// A deposit changed the fields at live node c: its cached factors are out of date. Versions
  /// are 32-bit; before one wraps, every cache is invalidated at once (version 1 everywhere,
  /// entries 0), so a stale entry can never match its node's version again.
  void touch(std::size_t c) {
    if (++nodeVersion_[c] != std::numeric_limits<std::uint32_t>::max()) return;
    makeAll();
    std::fill(nodeVersion_.begin(), nodeVersion_.end(), 1u);
    std::fill(entryVersion_.get(), entryVersion_.get() + entries_, 0u);
  }
  /// Writes live node c's entries as the constructor would have (τ0, the initial cached factor,
  /// valid), the first time a deposit reaches c.
  void make(std::size_t c) {
    if (made_[c]) return;
    made_[c] = 1;
    const std::size_t e = c * ants_;
    std::fill(t_.get() + e, t_.get() + e + ants_, o_.tau0);
    std::fill(logw_.get() + e, logw_.get() + e + ants_, initialLogw_);
    std::fill(entryVersion_.get() + e, entryVersion_.get() + e + ants_, nodeVersion_[c]);
  }
  void makeAll() {
    for (std::size_t c = 0; c < made_.size(); ++c) make(c);
  }
  void rescale() {
    makeAll();
    for (std::size_t e = 0; e < entries_; ++e) t_[e] = std::max(t_[e] * s_, kFloor);
    s_ = 1.0;
    for (std::size_t c = 0; c < nodeVersion_.size(); ++c) touch(c);  // every cache out of date
  }

  const SearchGraph* g_;
  Options o_;
  int ants_;
  std::size_t entries_;          // live nodes × ants
  std::unique_ptr<double[]> t_;  // live-node-major: t_[liveIndex(node) * ants + k]
  // Cache of α · ln(τ^k / Π^k), same layout; an entry is valid while its version equals its
  // node's (a deposit at a node bumps the node's version). Not part of the observable state.
  mutable std::unique_ptr<double[]> logw_;
  mutable std::unique_ptr<std::uint32_t[]> entryVersion_;
  double initialLogw_;                      // the cached factor of every entry at the start
  std::vector<std::uint32_t> nodeVersion_;  // by live node
  std::vector<std::uint8_t> made_;          // by live node: its entries are written (make())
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
  std::vector<double> logTau_;
  double logDecay_;
};

/// The shortest path on the graph among those that stay, in every plane, within `radius` nodes
/// across and up/down of `path` (one node per plane, start to goal): dynamic programming over
/// the corridor, planes × (2 radius + 1)^2 nodes. Never longer than `path`, which lies in it.
inline std::vector<int> corridorOptimum(const SearchGraph& g, const std::vector<int>& path,
                                        int radius) {
  const int w = 2 * radius + 1, cells = w * w, P = int(path.size());
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> dist(std::size_t(P) * cells, inf);
  std::vector<int> prev(dist.size(), -1);
  // Corridor cell of node `nid` in plane p, or -1 outside.
  auto cell = [&](int p, int nid) {
    const int du = (nid / g.nv()) % g.nu() - (path[p] / g.nv()) % g.nu();
    const int dv = nid % g.nv() - path[p] % g.nv();
    if (du < -radius || du > radius || dv < -radius || dv > radius) return -1;
    return (du + radius) * w + (dv + radius);
  };
  auto node = [&](int p, int c) { return path[p] + (c / w - radius) * g.nv() + (c % w - radius); };
  const int center = radius * w + radius;
  dist[std::size_t(center)] = 0;
  const auto& moves = g.moves();
  for (int p = 0; p + 1 < P; ++p)
    for (int c = 0; c < cells; ++c) {
      const double da = dist[std::size_t(p) * cells + c];
      if (da == inf) continue;
      const int a = node(p, c);
      for (const MoveIndex* e = g.successorsBegin(a); e != g.successorsEnd(a); ++e) {
        const int cb = cell(p + 1, g.target(a, moves[*e]));
        if (cb < 0) continue;
        const std::size_t ib = std::size_t(p + 1) * cells + cb;
        if (da + moves[*e].length < dist[ib]) {
          dist[ib] = da + moves[*e].length;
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

/// The colony: the paper's main loop with a pheromone policy.
template <class Pheromone>
class Colony {
 public:
  using Options = typename Pheromone::Options;

  /// Validates the options (throws InvalidInput naming the field).
  Colony(const SearchGraph& graph, Options opts) : g_(graph), o_(std::move(opts)) { o_.validate(); }

  /// Runs the colony until the iteration cap, the time budget or the callback stops it.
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
    const bool refined = o_.fitness == Fitness::kRefined;
    if (refined && !fitness)
      throw InvalidInput(
          "colony.fitness = refined needs the map to refine ant paths: plan through planRequest "
          "(or pass refinedFitness(map, graph, refineOptions) to the colony)");
    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
    PlanResult r;
    r.seed = o_.seed;
    r.graph_time_s = g_.buildTime();
    if (g_.status() != Status::kSuccess) {
      r.status = g_.status();
      r.message = "the search graph was not finished: the request was stopped while building it";
      return r;
    }
    if (!g_.reachable()) {
      r.status = Status::kNoPath;
      r.message = "no lattice path joins start and goal under the move window";
      return r;
    }
    // Step 1: all ants at the start, parameters initialised.
    Pheromone pher(g_, o_);
    Rng rng(o_.seed);
    const int A = o_.ants;
    std::vector<std::vector<int>> paths(A);
    std::vector<double> lengths(A, 0);
    std::vector<int> best;
    double bestLen = std::numeric_limits<double>::infinity();
    int bestAnt = 0;
    Status status = Status::kSuccess;
    RefinedScores scores{fitness, {}, {}, std::numeric_limits<double>::infinity()};
    for (int it = 0; it < o_.iterations && status == Status::kSuccess; ++it) {
      int iterBest = -1;
      for (int k = 0; k < A; ++k) {  // Steps 2–4: each ant builds its path
        r.ant_steps += construct(pher, rng, k, paths[k]);
        lengths[k] = g_.length(paths[k]);
        if (iterBest < 0 || lengths[k] < lengths[iterBest]) iterBest = k;
        if (refined) {
          scores.keepLatticeShortest(paths[k], lengths[k]);
        } else if (lengths[k] < bestLen) {
          bestLen = lengths[k];
          best = paths[k];
          bestAnt = k;
        }
        if (elapsed() > o_.time_limit_s || stop.expired()) {
          status = Status::kTimedOut;
          break;
        }
        if (stop.cancelled()) {
          status = Status::kCancelled;
          break;
        }
      }
      if (status != Status::kSuccess) break;
      if (o_.local_search > 0) {  // local search on the iteration-best path (not in the paper)
        improveIterationBest(paths[iterBest], lengths[iterBest], best, bestLen, bestAnt, iterBest,
                             !refined);
        if (refined) scores.keepLatticeShortest(paths[iterBest], lengths[iterBest]);
      }
      double iterFit = lengths[iterBest];  // f of the iteration-best path
      if (refined) {
        iterBest = scoreIteration(paths, lengths, scores, iterFit, best, bestLen, bestAnt);
        if (elapsed() > o_.time_limit_s || stop.expired() || scores.stopped)
          status = Status::kTimedOut;
        else if (stop.cancelled())
          status = Status::kCancelled;
      }
      // Step 5: global update with the iteration-best or the global-best path.
      const bool useGlobal = o_.best_path == BestPath::kGlobalBest;
      pher.onIterationEnd(ColonyPaths{paths, lengths, useGlobal ? best : paths[iterBest],
                                      useGlobal ? bestLen : iterFit,
                                      useGlobal ? bestAnt : iterBest});
      ++r.iterations;
      r.history.push_back(bestLen);
      if (onIteration && !onIteration(IterationRecord{r.iterations, bestLen, iterFit, elapsed()}) &&
          status == Status::kSuccess)
        status = Status::kCancelled;
    }
    if (refined && best.empty()) best = scores.latticeShortest;  // no finite refined score
    detail::setPath(r, g_, best);
    r.status = status;
    r.time_s = elapsed();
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
    for (int c = 0; c < n; ++c)            // ln(η · H), eq. 1 and 9
      logw[c] += moves[e0[c]].logHeur + g_.nodeLogHeur(targets[c]);
  }

 private:
  /// The state of Fitness::kRefined within one run: the scoring function, its cache (one entry
  /// per distinct path scored: at most iterations × fitness_ants), and the lattice-shortest path
  /// seen, returned when no path ever gets a finite score.
  struct RefinedScores {
    const FitnessFunction& score;
    std::map<std::vector<int>, double> cache;
    std::vector<int> latticeShortest;
    double latticeShortestLen;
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

  /// Fitness::kRefined at the end of an iteration: scores the fitness_ants shortest distinct
  /// paths by lattice length (ties: lower ant first), updates the best-so-far with the scores and
  /// returns the ant of the lowest score (the first candidate on ties; the lattice-shortest ant
  /// when none is finite), its score in `iterFit`. Stops scoring when a refinement was stopped.
  int scoreIteration(const std::vector<std::vector<int>>& paths, const std::vector<double>& lengths,
                     RefinedScores& scores, double& iterFit, std::vector<int>& best,
                     double& bestLen, int& bestAnt) const {
    std::vector<int> order(paths.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = int(k);
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return lengths[a] < lengths[b]; });
    int iterBest = order.front();
    iterFit = std::numeric_limits<double>::infinity();
    std::vector<int> scored;  // the candidates scored so far, distinct paths
    for (std::size_t n = 0; n < order.size() && int(scored.size()) < o_.fitness_ants; ++n) {
      const int k = order[n];
      if (scores.stopped) break;
      bool seen = false;  // the same path as a candidate already scored
      for (int m : scored) seen = seen || paths[m] == paths[k];
      if (seen) continue;
      scored.push_back(k);
      const double f = scores.of(paths[k]);
      if (f < iterFit) iterFit = f, iterBest = k;
    }
    if (iterFit < bestLen) {
      bestLen = iterFit;
      best = paths[iterBest];
      bestAnt = iterBest;
    }
    return iterBest;
  }

  /// Local search on the iteration-best path: the exact shortest path through its corridor
  /// (nodes within local_search across and up/down of the path in each plane), kept when it is
  /// shorter. Deterministic (no random draw), so the ants' random stream is untouched. With
  /// `updateBest` (lattice fitness) the best-so-far follows the lattice length.
  void improveIterationBest(std::vector<int>& path, double& len, std::vector<int>& best,
                            double& bestLen, int& bestAnt, int ant, bool updateBest) const {
    std::vector<int> better = corridorOptimum(g_, path, o_.local_search);
    const double l = g_.length(better);
    if (!(l < len)) return;
    path = std::move(better);
    len = l;
    if (updateBest && len < bestLen) {
      bestLen = len;
      best = path;
      bestAnt = ant;
    }
  }

  /// Steps 2–3 for one ant: from the start, choose the next node plane by plane with eq. 9 and
  /// the roulette, applying the local update after each move. Returns the number of choices.
  int construct(Pheromone& pher, Rng& rng, int k, std::vector<int>& path) const {
    const auto& moves = g_.moves();
    path.clear();
    int node = g_.startId();
    path.push_back(node);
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
        int best = 0;  // the first candidate of highest weight
        for (int c = 1; c < n; ++c)
          if (logw[c] > logw[best]) best = c;
        const double mx = logw[best];
        if (o_.q0 > 0 && rng.uniform() < o_.q0) {
          pick = best;
        } else {  // roulette over P of eq. 9
          double sum = 0;
          // Weights below e^-40 ≈ 4e-18 of the largest are below the roulette's 2^-53
          // resolution: they are taken as 0 rather than spending an exp on them.
          for (int c = 0; c < n; ++c) {
            const double d = logw[c] - mx;
            sum += (logw[c] = d > -40.0 ? std::exp(d) : 0.0);
          }
          double x = rng.uniform() * sum;
          pick = n - 1;
          for (int c = 0; c < n; ++c) {
            x -= logw[c];
            if (x < 0) {
              pick = c;
              break;
            }
          }
        }
        ++choices;
      }
      node = g_.target(node, moves[e0[pick]]);
      path.push_back(node);
      pher.onVisit(k, node);  // eq. 11 (IACO) or eq. 10 (ACO)
    }
    return choices;
  }

  const SearchGraph& g_;
  Options o_;
};

/// The paper's improved ant colony with pheromone exclusion.
using Iaco = Colony<ExclusionPheromone>;
/// The paper's classic ant colony baseline.
using Aco = Colony<SharedPheromone>;

}  // namespace iaco3d
