// iaco3d — named configurations of every planner option: the paper's and the library's.
//
//   paper    Table 1 of Yang et al. 2015 and the literal reading of eq. 1–15 (pure roulette,
//            additive local update eq. 11, global deposit eq. 15 only on the best ant's field,
//            H = D^-1 S Q^-1). Kept so that the paper's simulations can be reproduced.
//   default  the library defaults (PlannerOptions{}): the best variant of the ablation in
//            docs/results.md, with IACO's mean length within 2 % of the lattice optimum there.
#pragma once

#include <string>
#include <vector>

#include "iaco3d/planners/plan.hpp"

namespace iaco3d {

/// The paper-faithful configuration (Table 1, eq. 1–15 read literally). The edge check stays on:
/// it only removes unsafe edges from the graph that every planner (and the optimum) shares.
inline PlannerOptions paperPreset() {
  PlannerOptions p;
  SearchOptions& s = p.search;
  s.window_lateral = 2;
  s.window_vertical = 2;
  s.w_distance = 1.0;
  s.w_safety = 1.0;
  s.w_goal = 1.0;
  ColonyOptions& c = p.colony;
  c.ants = 10;             // Table 1
  c.iterations = 100;      // Table 1
  c.alpha = 5.0;           // Table 1
  c.rho = 0.5;             // Table 1
  c.tau0 = 1.0;            // Table 1
  c.q0 = 0.0;              // §3.3.2 (4): pure roulette
  c.cost_unit_m = 1000.0;  // lengths in km, as in Tables 2–7
  c.best_path = BestPath::kIterationBest;
  c.local_search = 0;             // no local search: the paper's colonies only
  c.fitness = Fitness::kLattice;  // f is the lattice path length (eq. 14–15)
  c.stop_at_optimum = false;      // every iteration runs (Table 1's 100), the rows as printed
  ExclusionOptions& i = p.iaco;
  i.deposit = 100.0;     // Q^k (Table 1: ϱ' = 100)
  i.local_factor = 1.0;  // eq. 11 as printed
  i.global_deposit = GlobalDeposit::kBestAnt;
  p.aco.zeta = 0.2;  // Table 1
  p.aco.k = 100.0;   // Table 1
  return p;
}

/// Names accepted by preset().
inline const std::vector<std::string>& presetNames() {
  static const std::vector<std::string> names{"paper", "default"};
  return names;
}

/// The named configuration; throws InvalidInput naming the allowed presets otherwise.
inline PlannerOptions preset(const std::string& name) {
  if (name == "paper") return paperPreset();
  if (name == "default") return PlannerOptions{};
  std::string allowed;
  for (const auto& n : presetNames()) allowed += (allowed.empty() ? "" : ", ") + n;
  throw InvalidInput("preset '" + name + "' is unknown: allowed " + allowed);
}

}  // namespace iaco3d
