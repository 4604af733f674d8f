// iaco3d — the planner table: one entry per planner (its name, the options it reads, how they
// are validated, how it plans a search graph, and how a request runs it), and the options of a
// planning request (PlannerOptions) whose `algorithm` picks an entry.
//
// Everything that chooses by planner reads this table: the option's choices (CLI, ROS, YAML,
// README), toString / parseAlgorithm, PlannerOptions::validate, plan() (planners/plan.hpp), the
// request's runs (request.hpp: runStages) and the route's legs (planners/route_planner.hpp).
// Adding a planner: its Algorithm value and its row in planners() below (and, when it has options
// of its own, their struct as a member of PlannerOptions, visited in visit()); nothing else.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "iaco3d/core/options.hpp"
#include "iaco3d/core/result.hpp"
#include "iaco3d/core/termination.hpp"
#include "iaco3d/planners/colony.hpp"
#include "iaco3d/planners/optimal.hpp"
#include "iaco3d/search/graph.hpp"

namespace iaco3d {

/// The planners, in the order of the table (planners()): the value is the row.
enum class Algorithm : std::uint8_t { kIaco = 0, kAco = 1, kOptimal = 2 };

struct PlannerOptions;

/// One row of the planner table.
struct PlannerEntry {
  Algorithm algorithm;
  const char* name;  ///< the option's value: CLI --algorithm, ROS ~algorithm, YAML
  /// Stochastic: a request runs it once per seed (colony.seed + r, PlanRequest::runs); false:
  /// once, whatever `runs` is.
  bool seeded;
  /// Its result is the search graph's exact optimum: a request (and a route's leg) uses the
  /// optimum it computes anyway instead of planning again.
  bool exact;
  /// The options it reads beside the search options (which every planner reads: the graph).
  std::vector<FieldInfo> (*options)();
  /// Throws InvalidInput naming the first of its options out of range (search options are
  /// checked for every planner by PlannerOptions::validate).
  void (*validate)(const PlannerOptions&);
  /// Plans the graph until `stop` fires (see plan()); options already validated.
  PlanResult (*plan)(const SearchGraph&, const PlannerOptions&, const Termination&,
                     const IterationCallback&, const FitnessFunction&);
};

/// The table, one entry per Algorithm value, in order.
inline const std::vector<PlannerEntry>& planners();

/// The planners' names in table order ("iaco", "aco", "optimal").
inline const std::vector<const char*>& plannerNames() {
  static const std::vector<const char*> names = [] {
    std::vector<const char*> n;
    for (const PlannerEntry& e : planners()) n.push_back(e.name);
    return n;
  }();
  return names;
}

namespace detail {
inline std::string plannerList() {
  std::string s;
  for (const char* n : plannerNames()) s += (s.empty() ? "" : ", ") + std::string(n);
  return s;
}
}  // namespace detail

/// The table's entry of `a`; throws InvalidInput when `a` is no planner.
inline const PlannerEntry& plannerEntry(Algorithm a) {
  const auto i = std::size_t(a);
  if (i >= planners().size())
    throw InvalidInput("algorithm = " + detail::str(i) + " is not a planner: allowed " +
                       detail::plannerList());
  return planners()[i];
}

inline const char* toString(Algorithm a) {
  const auto i = std::size_t(a);
  return i < planners().size() ? planners()[i].name : "unknown";
}

/// Parses a planner's name ("iaco", "aco", "optimal"); throws InvalidInput otherwise.
inline Algorithm parseAlgorithm(const std::string& s) {
  for (const PlannerEntry& e : planners())
    if (s == e.name) return e.algorithm;
  throw InvalidInput("algorithm '" + s + "' is unknown: allowed " + detail::plannerList());
}

/// Everything a planning request needs besides the map, the lattice and the endpoints. The
/// options both colonies share (ants, iterations, seed, ...) are held once, in `colony`; `iaco`
/// and `aco` hold only what is particular to each.
struct PlannerOptions {
  Algorithm algorithm = Algorithm::kIaco;
  /// The request's wall-clock budget [s]: read once, by the entry point (planRequest, plan()
  /// without a Termination, planAlongRoute), into the one Termination its stages then poll
  /// (graph build, route, colony, optimum, refinement). When it runs out the best path so far is
  /// returned with status timed_out. A stage handed a Termination never reads it again.
  double time_limit_s = kInf;
  SearchOptions search;
  ColonyOptions colony;   ///< shared by IACO and the classic ACO
  ExclusionOptions iaco;  ///< IACO only (eq. 11, 15)
  SharedOptions aco;      ///< classic ACO only (eq. 10, 14)

  /// The full option set of IACO (the shared colony options plus the IACO-only ones).
  IacoOptions iacoOptions() const {
    IacoOptions o;
    static_cast<ColonyOptions&>(o) = colony;
    static_cast<ExclusionOptions&>(o) = iaco;
    return o;
  }
  /// The full option set of the classic ACO.
  AcoOptions acoOptions() const {
    AcoOptions o;
    static_cast<ColonyOptions&>(o) = colony;
    static_cast<SharedOptions&>(o) = aco;
    return o;
  }
  /// Visits every option once, for table-driven front ends (CLI, ROS parameters, YAML, docs).
  template <class V>
  void visit(V&& v) {
    v(algorithm,
      FieldInfo{"algorithm", "", 0, double(planners().size() - 1), "planner", plannerNames()});
    v(time_limit_s, timeLimitField());
    search.visit(v);
    colony.visitColony(v);
    iaco.visit(v);
    aco.visit(v);
  }
  /// Throws InvalidInput naming the first option out of range (those of the chosen algorithm).
  void validate() const {
    detail::checkField("planner", time_limit_s, timeLimitField());
    SearchOptions s = search;
    s.validate();
    plannerEntry(algorithm).validate(*this);
  }
  /// The one Termination of a run from this option: `stop`, with a deadline no later than
  /// time_limit_s from now.
  Termination termination(const Termination& stop = {}) const { return stop.within(time_limit_s); }

 private:
  static FieldInfo timeLimitField() {
    return {"time_limit_s", "s", 0, kInf, "wall-clock budget of the whole request (inf: none)"};
  }
};

namespace detail {

/// The FieldInfo of every option of `o` (its visit()).
template <class Opts>
std::vector<FieldInfo> fieldsOf(Opts o) {
  std::vector<FieldInfo> out;
  o.visit([&](const auto&, const FieldInfo& f) { out.push_back(f); });
  return out;
}

/// The options both colonies share, named "colony." in an error.
inline void validateColony(const PlannerOptions& p) {
  ColonyOptions c = p.colony;
  validateFields("colony", c);
}

/// A colony (Colony<Policy>) as a planner: the shared colony options and its own, which
/// `full` gathers from PlannerOptions (iacoOptions, acoOptions).
template <class ColonyT, class Opts, Opts (PlannerOptions::*full)() const>
struct ColonyPlanner {
  static std::vector<FieldInfo> options() { return fieldsOf(Opts{}); }
  static void validate(const PlannerOptions& p) {
    validateColony(p);
    (p.*full)().validate();
  }
  static PlanResult plan(const SearchGraph& g, const PlannerOptions& p, const Termination& stop,
                         const IterationCallback& onIteration, const FitnessFunction& fitness) {
    return ColonyT(g, (p.*full)(), p.search.threads).run(stop, onIteration, fitness);
  }
};

/// IACO (the paper's method) and the classic ACO baseline.
using IacoPlanner = ColonyPlanner<Iaco, IacoOptions, &PlannerOptions::iacoOptions>;
using AcoPlanner = ColonyPlanner<Aco, AcoOptions, &PlannerOptions::acoOptions>;

/// The exact optimum (planOptimal): no options of its own.
struct OptimalPlanner {
  static std::vector<FieldInfo> options() { return {}; }
  static void validate(const PlannerOptions&) {}
  static PlanResult plan(const SearchGraph& g, const PlannerOptions&, const Termination& stop,
                         const IterationCallback&, const FitnessFunction&) {
    return planOptimal(g, stop);
  }
};

/// A table row from a planner struct (options, validate, plan as static functions).
template <class P>
PlannerEntry entry(Algorithm a, const char* name, bool seeded, bool exact) {
  return {a, name, seeded, exact, &P::options, &P::validate, &P::plan};
}

}  // namespace detail

inline const std::vector<PlannerEntry>& planners() {
  using detail::entry;
  // entry<planner>(value, name, seeded, exact), in the order of Algorithm
  static const std::vector<PlannerEntry> table{
      entry<detail::IacoPlanner>(Algorithm::kIaco, "iaco", true, false),
      entry<detail::AcoPlanner>(Algorithm::kAco, "aco", true, false),
      entry<detail::OptimalPlanner>(Algorithm::kOptimal, "optimal", false, true),
  };
  return table;
}

}  // namespace iaco3d
