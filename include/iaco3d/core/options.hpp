// iaco3d — the Options structs of every algorithm, with documented, validated defaults.
//
// Every option is declared once, in the visit() of its struct: name, unit, allowed range and
// help. The CLI, the ROS parameter loader, config/iaco3d.yaml and the README's option table are
// all driven from these tables (ACOTSP's aco-parameters.def idea), so they cannot drift apart.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "iaco3d/core/types.hpp"

namespace iaco3d {

/// Describes one option: its name (snake_case, as in YAML/ROS), unit, allowed range and help.
struct FieldInfo {
  const char* name;
  const char* unit;  ///< "" for dimensionless
  double min;        ///< inclusive bounds (numeric options)
  double max;
  const char* help;
  std::vector<const char*> choices = {};  ///< enum options: names in enum order
};

namespace detail {

/// A bound of an integer option as a T: a double bound at or beyond T's largest value (the
/// seed's 18446744073709551615, which a double rounds up to 2^64) is T's largest value, so every
/// uint64_t seed is allowed and the bound prints exactly.
template <class T>
T integerBound(double b) {
  using L = std::numeric_limits<T>;
  if (static_cast<long double>(b) >= static_cast<long double>(L::max())) return L::max();
  if (static_cast<long double>(b) <= static_cast<long double>(L::lowest())) return L::lowest();
  return static_cast<T>(b);
}

/// "min .. max" of a numeric option, exact for integers (0 .. 18446744073709551615 for a seed).
template <class T>
std::string rangeText(const FieldInfo& f) {
  if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>)
    return std::to_string(integerBound<T>(f.min)) + " .. " + std::to_string(integerBound<T>(f.max));
  else
    return str(f.min) + " .. " + str(f.max);
}

/// Parses an unsigned whole number exactly as written in decimal digits (no sign, no exponent,
/// never through a double): a seed takes 0 .. 2^64 − 1. Throws InvalidInput quoting `text` as
/// the user wrote it, naming `name` and the allowed range.
template <class T>
T parseUnsigned(const std::string& text, const std::string& name, const FieldInfo& f) {
  static_assert(std::is_unsigned_v<T>, "parseUnsigned reads unsigned options");
  const std::string allowed = "allowed a whole number in " + rangeText<T>(f);
  if (!text.empty() && text[0] == '-')
    throw InvalidInput(name + " '" + text + "' is negative: " + allowed);
  if (text.empty() || text.size() > 64 || text.find_first_not_of("0123456789") != std::string::npos)
    throw InvalidInput(name + " '" + text +
                       "' is not a whole number of decimal digits: " + allowed);
  T v = 0;
  const T top = std::numeric_limits<T>::max();
  for (char c : text) {
    const T d = T(c - '0');
    if (v > (top - d) / 10)
      throw InvalidInput(name + " '" + text + "' is out of range: " + allowed);
    v = T(v * 10 + d);
  }
  if (v < integerBound<T>(f.min) || v > integerBound<T>(f.max))
    throw InvalidInput(name + " '" + text + "' is out of range: " + allowed);
  return v;
}

/// Checks a numeric field against its FieldInfo and throws InvalidInput naming it.
template <class T>
void checkField(const char* owner, const T& value, const FieldInfo& f) {
  if constexpr (std::is_same_v<T, bool>) {
    return;
  } else if constexpr (std::is_enum_v<T>) {
    const auto i = static_cast<std::size_t>(value);
    if (i >= f.choices.size())
      throw InvalidInput(std::string(owner) + "." + f.name + " = " + str(i) +
                         " is not one of the allowed choices");
  } else if constexpr (std::is_integral_v<T>) {
    // Integers compare as T against the bounds as T (exact: a seed may be any uint64_t).
    if (value < integerBound<T>(f.min) || value > integerBound<T>(f.max))
      throw InvalidInput(std::string(owner) + "." + f.name + " = " + std::to_string(value) +
                         " is out of range: allowed " + rangeText<T>(f) +
                         (f.unit[0] ? std::string(" ") + f.unit : std::string()));
  } else {
    if (std::isnan(value) || value < f.min || value > f.max) {
      throw InvalidInput(std::string(owner) + "." + f.name + " = " + str(value) +
                         " is out of range: allowed " + str(f.min) + " .. " + str(f.max) +
                         (f.unit[0] ? std::string(" ") + f.unit : std::string()));
    }
  }
}

template <class Opts>
void validateFields(const char* owner, Opts& o) {
  o.visit([owner](const auto& value, const FieldInfo& f) { checkField(owner, value, f); });
}
}  // namespace detail

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Issue 23 item 5: a colony's best equals the known exact optimum when it is at most this much
/// longer, relative. Paths of the same length in exact arithmetic (the same moves in another
/// order, common on large lattices) differ in their rounded sums by ~1e-15 relative a move, far
/// below it; the shortest lattice move over the longest path (1e-5 and below) is far above it.
constexpr double kOptimumTolerance = 1e-9;

/// The largest move-window half-width / half-height (window_lateral, window_vertical): the one
/// capacity limit every per-move buffer and index type is sized from.
constexpr int kMaxWindow = 7;
/// Moves out of one node at most: (2 w_lat + 1) · (2 w_vert + 1) at the maximum window.
constexpr int kMaxMoves = (2 * kMaxWindow + 1) * (2 * kMaxWindow + 1);

/// How an ant's move set and the heuristic are laid out on the lattice (shared by every planner,
/// including the exact optimum, so all of them search the same graph).
struct SearchOptions {
  /// Half-width of the visual domain for moves across the main axis: from node (i, j, k) an ant
  /// may step to plane i+1 with |Δlateral| <= window_lateral (paper: L_y,max / 2).
  int window_lateral = 2;
  /// Half-height of the move window: |Δk| <= window_vertical (paper: L_z,max / 2).
  int window_vertical = 2;
  /// Check the straight segment between consecutive nodes against the map, not only the nodes.
  /// false reproduces the paper (nodes only).
  bool edge_check = true;
  /// L_x,max of Definition 1 for the safety grade S: how many planes ahead of a node its visual
  /// domain reaches. Moves always go exactly one plane ahead (the paper's P_i -> P_{i+1}).
  int safety_lookahead = 1;
  /// Lateral half-width of the visual domain used for S (default: the move window).
  int safety_lateral = 2;
  /// Vertical half-height of the visual domain used for S (default: the move window).
  int safety_vertical = 2;
  /// Exponent of D (eq. 2) in eq. 1, applied as D^-w_distance so that shorter steps are preferred.
  double w_distance = 1.0;
  /// Exponent of S (eq. 3) in eq. 1, applied as S^+w_safety so that safer nodes are preferred.
  double w_safety = 1.0;
  /// Exponent of Q (eq. 4) in eq. 1, applied as Q^-w_goal so that nodes nearer the goal win.
  /// Default 10 (the paper: 1): the best of the ablation and the held-out crossings in
  /// docs/results.md; `paperPreset()` (presets.hpp) restores 1.
  double w_goal = 10.0;
  /// Threads for the parallel stages (graph build, independent runs, ...); 0 = every core.
  /// Never changes a result: the same seed gives the same path for any thread count.
  int threads = 0;
  /// The most segment checks one graph build may need (GraphFootprint::edge_checks: feasible
  /// nodes between the start and goal planes × moves), refused before any work: a bound on the
  /// request's time. The default 5e8 is several times what the 1e7-node lattice of the scale
  /// series needs (1.4e8; docs/performance.md has the time per check) and refuses, e.g., a
  /// 21 × 21 grid with 100,000 levels (7.4e8); the route's A* obeys it too.
  double max_edge_checks = 5e8;

  template <class V>
  void visit(V&& v) {
    v(window_lateral, FieldInfo{"window_lateral", "nodes", 0, kMaxWindow,
                                "lateral half-width of the move window (L_y,max/2)"});
    v(window_vertical, FieldInfo{"window_vertical", "nodes", 0, kMaxWindow,
                                 "vertical half-height of the move window (L_z,max/2)"});
    v(edge_check, FieldInfo{"edge_check", "", 0, 1,
                            "check segments between consecutive nodes against the map"});
    v(safety_lookahead, FieldInfo{"safety_lookahead", "planes", 1, 64,
                                  "planes ahead in the visual domain of S (L_x,max)"});
    v(safety_lateral,
      FieldInfo{"safety_lateral", "nodes", 0, 64, "lateral half-width of the visual domain of S"});
    v(safety_vertical, FieldInfo{"safety_vertical", "nodes", 0, 64,
                                 "vertical half-height of the visual domain of S"});
    v(w_distance, FieldInfo{"w_distance", "", 0, 100, "weight of D (step length), H ~ D^-w"});
    v(w_safety, FieldInfo{"w_safety", "", 0, 100, "weight of S (safety grade), H ~ S^w"});
    v(w_goal, FieldInfo{"w_goal", "", 0, 1000, "weight of Q (distance to goal), H ~ Q^-w"});
    v(threads, FieldInfo{"threads", "", 0, 1024,
                         "threads of every parallel stage (0: all cores); results do not depend "
                         "on it"});
    v(max_edge_checks, FieldInfo{"max_edge_checks", "", 1e3, 4294967295.0,
                                 "most segment checks of one graph build (feasible nodes x "
                                 "moves), refused before any work"});
  }
  void validate() { detail::validateFields("search", *this); }
};

/// Which path receives the global update (eq. 13–15).
enum class BestPath : std::uint8_t { kIterationBest = 0, kGlobalBest = 1 };

/// What an ant path's fitness f (eq. 13–15, the best-so-far and the returned best) measures.
enum class Fitness : std::uint8_t {
  kLattice = 0,  ///< its lattice length (the paper)
  kRefined = 1,  ///< the length of its refined, vehicle-feasible path (refinePath; issue 12)
};

/// Options shared by both colonies (IACO and the classic ACO).
struct ColonyOptions {
  template <class V>
  void visit(V&& v) {
    visitColony(v);
  }
  int ants = 10;         ///< colony size (Table 1: 10)
  int iterations = 100;  ///< iteration cap (Table 1: 100)
  double alpha = 5.0;    ///< pheromone exponent α (Table 1: 5)
  double rho = 0.5;      ///< evaporation / global-update rate ρ (Table 1: 0.5)
  double tau0 = 1.0;     ///< initial pheromone τ0 on every node (Table 1: 1)
  /// ACS "pseudo-random proportional" exploitation: with probability q0 an ant takes the
  /// candidate of highest probability instead of spinning the roulette. 0 = pure roulette,
  /// which is what eq. 9 and Step (4) of §3.3.2 describe (the paper's value, `paperPreset()`).
  /// Default 0.7, chosen on held-out crossings (docs/results.md: with it the default IACO's mean
  /// is within 2 % of the optimum on the paper's three scenarios, not on every held-out crossing).
  double q0 = 0.7;
  /// Path lengths enter K / length (eq. 14) and Q^k / f (eq. 15) in units of this many metres
  /// (1000: kilometres, the unit of the paper's tables).
  double cost_unit_m = 1000.0;
  BestPath best_path = BestPath::kIterationBest;  ///< whose path the global update reinforces
  std::uint64_t seed = 1;  ///< random seed: the same seed gives the same path, bit for bit
  /// Local search on each iteration's best path (not in the paper; `paperPreset()`: 0 = off):
  /// the exact shortest path through the corridor of nodes within this many nodes across and
  /// up/down of it, kept when shorter, before the global update. Default 1: with it the
  /// colonies reach the lattice optimum on the bundled crossings and at 1e5–1e7 nodes
  /// (docs/performance.md, "colonies at scale").
  int local_search = 1;
  /// Passes of the local search on one path (not in the paper; off with local_search = 0): the
  /// corridor search is repeated around its own result while that is shorter, at most this many
  /// times (1: one pass, the default before issue 22), so that an ant path lying tens of nodes
  /// beside a shorter one walks to it, as ACO local searches run to a local optimum. Default 10:
  /// on the held-out Juan de Fuca canyon at 1e6 and 1e7 nodes the default IACO's mean gap falls
  /// from +2.6 % / +6.2 % (one pass, crossings A / B, seeds 1–5) to +0.00 % / +0.02 %; 5 passes
  /// were already enough there (docs/performance.md, bench_scale).
  int local_search_rounds = 10;
  /// The fitness of an ant path (not in the paper; `paperPreset()`: lattice). kRefined scores a
  /// path by the length of refinePath(map, path, the request's RefineOptions) — what the vehicle
  /// flies — so a path whose corridor refines shorter wins even when its lattice length does not
  /// (docs/algorithm.md, "Refined fitness"). Needs the map: planRequest supplies it.
  Fitness fitness = Fitness::kLattice;
  /// With fitness = refined: how many of each iteration's ant paths, the shortest distinct ones
  /// by lattice length, are refined and compared by refined length (results are cached by path).
  int fitness_ants = 3;
  /// Issue 23 item 5 (not in the paper; `paperPreset()`: off): stop a run after the iteration
  /// whose best path's lattice length equals the exact optimum already known for the request
  /// (known_optimum_m, within kOptimumTolerance relative), since no later iteration can find a
  /// shorter one (see Colony::atKnownOptimum and docs/algorithm.md). With fitness = lattice only
  /// (a refined fitness is not the lattice optimum's measure).
  bool stop_at_optimum = true;
  /// The exact optimum's length [m] on the colony's graph, when known: planRequest sets it from
  /// the dynamic programme it runs before the colonies; 0 (the default): unknown, no stop. A fact
  /// of the request, not an option of the table.
  double known_optimum_m = 0;
  /// Issue 21: known_optimum_m is on the fitness's own measure, which scores the lattice path
  /// itself (travelFitness: its time or energy through a current, in still-water metres): the
  /// stop at the optimum applies with fitness = refined too. Set by planRequest, not a table field.
  bool known_optimum_is_fitness = false;

  /// Throws InvalidInput when known_optimum_m is not a finite length >= 0 (it is no table field).
  void validateKnownOptimum() const {
    if (!(known_optimum_m >= 0 && known_optimum_m < kInf))
      throw InvalidInput("colony known_optimum_m = " + detail::str(known_optimum_m) +
                         " m: allowed a finite length >= 0 (0: unknown)");
  }

  template <class V>
  void visitColony(V&& v) {
    v(ants, FieldInfo{"ants", "", 1, 100000, "number of ants"});
    v(iterations, FieldInfo{"iterations", "", 1, 100000000, "iteration cap"});
    v(alpha, FieldInfo{"alpha", "", 0, 100, "pheromone exponent alpha"});
    v(rho,
      FieldInfo{"rho", "", 1e-9, 1 - 1e-9, "evaporation / global-update rate rho, 0 < rho < 1"});
    v(tau0, FieldInfo{"tau0", "", 1e-100, 1e100, "initial pheromone tau0"});
    v(q0, FieldInfo{"q0", "", 0, 1, "probability of taking the best candidate (ACS rule)"});
    v(cost_unit_m,
      FieldInfo{"cost_unit_m", "m", 1e-6, 1e12, "length unit of the fitness in K/length and Q/f"});
    v(best_path, FieldInfo{"best_path",
                           "",
                           0,
                           1,
                           "path reinforced by the global update",
                           {"iteration_best", "global_best"}});
    // 2^64 - 1 (the double rounds it to 2^64; integerBound reads it as the uint64_t maximum)
    v(seed, FieldInfo{"seed", "", 0, 18446744073709551615.0, "random seed"});
    v(local_search, FieldInfo{"local_search", "nodes", 0, kMaxWindow,
                              "corridor half-width of the local search on each iteration's best "
                              "path (0: off, the paper)"});
    v(local_search_rounds,
      FieldInfo{
          "local_search_rounds", "", 1, 100000,
          "passes of the local search, each around the last one's result, while it shortens"});
    v(fitness, FieldInfo{"fitness",
                         "",
                         0,
                         1,
                         "what an ant path's fitness measures: its lattice length (the paper) or "
                         "the length of its refined path",
                         {"lattice", "refined"}});
    v(fitness_ants,
      FieldInfo{"fitness_ants", "", 1, 100000,
                "fitness refined: the iteration's shortest distinct ant paths refined and "
                "compared"});
    v(stop_at_optimum,
      FieldInfo{"stop_at_optimum", "", 0, 1,
                "stop a colony once its best equals the request's exact optimum (fitness "
                "lattice; off: every iteration runs, the paper)"});
  }
};

/// Whose pheromone field receives the global deposit of eq. 15.
enum class GlobalDeposit : std::uint8_t {
  kBestAnt = 0,  ///< only the ant that built the reinforced path (the paper's τ^k with f(x^k))
  kAllAnts = 1,  ///< every ant's field (all ants attracted to the best path)
};

/// The IACO-only options (pheromone exclusion), §3.3–3.4, eq. 5–9, 11, 12, 15.
struct ExclusionOptions {
  double deposit = 100.0;  ///< Q^k, the fixed pheromone amount of eq. 11 and 15 (Table 1: 100)
  /// Scale of the local update (eq. 11): τ^k += local_factor · Q^k when ant k passes a node.
  /// 1 is the paper (`paperPreset()`); 0, the default, switches the local update off: as printed,
  /// it locks every ant onto its first path (Q^k = 100 against τ0 = 1, α = 5; docs/results.md).
  double local_factor = 0.0;
  GlobalDeposit global_deposit = GlobalDeposit::kBestAnt;

  template <class V>
  void visit(V&& v) {
    v(deposit, FieldInfo{"deposit", "", 0, 1e100, "Q^k, pheromone deposit of eq. 11 and 15"});
    v(local_factor,
      FieldInfo{"local_factor", "", 0, 1e6, "scale of the local update eq. 11 (1: the paper)"});
    v(global_deposit, FieldInfo{"global_deposit",
                                "",
                                0,
                                1,
                                "whose field gets the global deposit",
                                {"best_ant", "all_ants"}});
  }
};

/// The classic-ACO-only options (one shared node pheromone), §3.4, eq. 10, 13, 14.
struct SharedOptions {
  double zeta = 0.2;  ///< local decay ζ: τ = (1 − ζ) τ on each node an ant passes (Table 1: 0.2)
  double k = 100.0;  ///< K of eq. 14: Δτ = K / min length (Table 1: 100)

  template <class V>
  void visit(V&& v) {
    v(zeta, FieldInfo{"zeta", "", 0, 1 - 1e-9, "local decay zeta, 0 <= zeta < 1"});
    v(k, FieldInfo{"k", "", 0, 1e100, "K of eq. 14"});
  }
};

/// Everything the paper's IACO takes (what `Iaco` is constructed with).
struct IacoOptions : ColonyOptions, ExclusionOptions {
  template <class V>
  void visit(V&& v) {
    visitColony(v);
    ExclusionOptions::visit(v);
  }
  void validate() {
    detail::validateFields("iaco", *this);
    validateKnownOptimum();
    if (ants < 2)
      throw InvalidInput("ants = " + detail::str(ants) +
                         " is out of range for IACO: pheromone exclusion (eq. 7) needs at least 2 "
                         "ants");
  }
};

/// Everything the paper's classic ACO baseline takes (what `Aco` is constructed with).
struct AcoOptions : ColonyOptions, SharedOptions {
  template <class V>
  void visit(V&& v) {
    visitColony(v);
    SharedOptions::visit(v);
  }
  void validate() {
    detail::validateFields("aco", *this);
    validateKnownOptimum();
  }
};

}  // namespace iaco3d
