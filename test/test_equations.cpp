// The paper's equations against hand-computed values on tiny lattices: D (eq. 2), S (eq. 3),
// Q (eq. 4), H (eq. 1), the IACO transition probability (eq. 5–9) and the updates (eq. 10–15).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numeric>

#include "fixtures.hpp"

namespace iaco3d::test {
namespace {

/// Normalised probabilities from ln-weights (eq. 9's division by the sum).
std::vector<double> normalise(const std::vector<double>& logw) {
  const double mx = *std::max_element(logw.begin(), logw.end());
  std::vector<double> p(logw.size());
  double sum = 0;
  for (std::size_t c = 0; c < p.size(); ++c) sum += (p[c] = std::exp(logw[c] - mx));
  for (double& x : p) x /= sum;
  return p;
}

/// The candidates of a node and their transition probabilities from the colony's own seam.
template <class Colony, class Pheromone>
std::map<std::string, double> transition(const Colony& colony, const Pheromone& pher,
                                         const SearchGraph& g, int k, int node) {
  const int n = g.successorCount(node);
  std::vector<int> targets(n);
  std::vector<double> logw(n);
  colony.logTransitionWeights(pher, k, node, targets.data(), logw.data());
  const std::vector<double> p = normalise(logw);
  std::map<std::string, double> out;
  for (int c = 0; c < n; ++c) out[detail::str(g.index(targets[c]))] = p[c];
  return out;
}

// --- D, eq. 2 -----------------------------------------------------------------------------------

TEST(EquationD, StepLengthsAndTheirWeightOnBothAxes) {
  // Spacing 3 × 4 × 12 m: a step one plane ahead and one node across is a 3-4-5 triangle, plus
  // one level up a 3-4-12-13 box.
  const LatticeGeometry geo = geometry(Index3(5, 5, 3), Vec3(3, 4, 12));
  const TensorMap map(geo, allFeasible(geo.shape));
  const Lattice lat = map.lattice();
  SearchOptions so;
  so.window_lateral = 2;
  so.window_vertical = 1;
  so.w_distance = 2;
  for (const bool alongY : {false, true}) {
    const Index3 start(0, 0, 1), goal = alongY ? Index3(0, 4, 1) : Index3(4, 0, 1);
    const SearchGraph g(lat, map, start, goal, so);
    ASSERT_EQ(g.axis(), alongY ? Axis::kY : Axis::kX);
    // main-axis step, lateral step, vertical step [m]
    const double m = alongY ? 4 : 3, l = alongY ? 3 : 4, v = 12;
    ASSERT_EQ(g.moves().size(), 5u * 3u);
    for (const Move& mv : g.moves()) {
      const double D = std::sqrt(m * m + mv.du * mv.du * l * l + mv.dv * mv.dv * v * v);
      EXPECT_DOUBLE_EQ(mv.length, D) << mv.du << "," << mv.dv;
      EXPECT_NEAR(mv.logHeur, -2 * std::log(D), 1e-12);
      if (std::abs(mv.du) == 1 && mv.dv == 0) {
        EXPECT_DOUBLE_EQ(mv.length, 5.0);
      }
      if (std::abs(mv.du) == 1 && std::abs(mv.dv) == 1) {
        EXPECT_DOUBLE_EQ(mv.length, 13.0);
      }
      if (mv.du == 0 && mv.dv == 0) {
        EXPECT_DOUBLE_EQ(mv.length, m);
      }
    }
  }
}

// --- Q, eq. 4 -----------------------------------------------------------------------------------

TEST(EquationQ, DistanceToTheGoalEntersAsQToTheMinusW3) {
  const LatticeGeometry geo = geometry(Index3(5, 4, 2), Vec3(3, 4, 12));
  const TensorMap map(geo, allFeasible(geo.shape));
  const Lattice lat = map.lattice();
  SearchOptions so;
  so.window_lateral = 3;
  so.window_vertical = 1;
  so.w_safety = 0;  // isolate Q
  so.w_goal = 1.5;
  const SearchGraph g(lat, map, Index3(0, 0, 0), Index3(4, 3, 0), so);
  auto nodeId = [&](const Index3& n) { return g.id(n[0], n[1], n[2]); };
  // Goal at (12, 12, 0) m.
  EXPECT_NEAR(g.nodeLogHeur(nodeId(Index3(1, 0, 0))), -1.5 * std::log(15.0), 1e-12);  // 9,12,0
  EXPECT_NEAR(g.nodeLogHeur(nodeId(Index3(2, 3, 0))), -1.5 * std::log(6.0), 1e-12);   // 6,0,0
  EXPECT_NEAR(g.nodeLogHeur(nodeId(Index3(1, 3, 1))), -1.5 * std::log(15.0), 1e-12);  // 9,0,12
  EXPECT_NEAR(g.nodeLogHeur(nodeId(Index3(2, 3, 1))), -1.5 * std::log(std::sqrt(180.0)), 1e-12);
  // Q = 0 at the goal itself: floored, so the goal gets the largest finite weight.
  const double atGoal = g.nodeLogHeur(g.goalId());
  EXPECT_TRUE(std::isfinite(atGoal));
  EXPECT_GT(atGoal, g.nodeLogHeur(nodeId(Index3(3, 3, 0))));
}

// --- S, eq. 3 -----------------------------------------------------------------------------------

/// 3 × 3 × 3 lattice, every node feasible except the centre (1, 1, 1).
FeasibilityTensor holedCube() {
  FeasibilityTensor f = allFeasible(Index3(3, 3, 3));
  f(1, 1, 1) = 0;
  return f;
}

TEST(EquationS, HandComputedOnAHoledCube) {
  const FeasibilityTensor f = holedCube();
  VisualDomain d;  // +x, lookahead 1, lateral 1, vertical 1
  d.lateral = 1;
  d.vertical = 1;
  FieldTensor s = safetyGrade(f, d);
  EXPECT_FLOAT_EQ(s(0, 1, 1), 8.f / 9);  // 3 × 3 window on plane 1 holds the hole
  EXPECT_FLOAT_EQ(s(0, 0, 0), 3.f / 4);  // clipped to 2 × 2, still holds it
  EXPECT_FLOAT_EQ(s(0, 0, 2), 3.f / 4);
  EXPECT_FLOAT_EQ(s(0, 2, 2), 3.f / 4);
  EXPECT_FLOAT_EQ(s(1, 1, 0), 1.f);  // plane 2 is all free
  EXPECT_FLOAT_EQ(s(2, 1, 1), 1.f);  // nothing ahead: S = 1
  EXPECT_FLOAT_EQ(s(1, 1, 1), 0.f);  // infeasible node: S = 0 ("cannot choose")

  d.sign = -1;  // travelling towards −x: the hole is ahead of plane 2
  s = safetyGrade(f, d);
  EXPECT_FLOAT_EQ(s(2, 1, 1), 8.f / 9);
  EXPECT_FLOAT_EQ(s(2, 0, 0), 3.f / 4);
  EXPECT_FLOAT_EQ(s(1, 0, 0), 1.f);
  EXPECT_FLOAT_EQ(s(0, 1, 1), 1.f);

  d.sign = +1;
  d.axis = Axis::kY;  // along y: the plane ahead of (i, 0, k) is j = 1
  s = safetyGrade(f, d);
  EXPECT_FLOAT_EQ(s(1, 0, 1), 8.f / 9);
  EXPECT_FLOAT_EQ(s(0, 0, 0), 3.f / 4);
  EXPECT_FLOAT_EQ(s(1, 1, 0), 1.f);

  d.axis = Axis::kX;
  d.lookahead = 2;  // planes 1 and 2: 18 nodes, one hole
  s = safetyGrade(f, d);
  EXPECT_FLOAT_EQ(s(0, 1, 1), 17.f / 18);

  d.lookahead = 1;
  d.lateral = 0;
  d.vertical = 0;  // the domain is the single node ahead
  s = safetyGrade(f, d);
  EXPECT_FLOAT_EQ(s(0, 1, 1), 0.f);
  EXPECT_FLOAT_EQ(s(0, 0, 1), 1.f);
}

TEST(EquationS, GraphUsesTheSafetyOfItsDirectionAndWeightW2) {
  const LatticeGeometry geo = geometry(Index3(3, 3, 3));
  const TensorMap map(geo, holedCube());
  const Lattice lat = map.lattice();
  SearchOptions so;
  so.window_lateral = so.window_vertical = 1;
  so.safety_lateral = so.safety_vertical = 1;
  so.w_goal = 0;  // isolate S
  so.w_safety = 2.5;
  const SearchGraph fwd(lat, map, Index3(0, 1, 1), Index3(2, 1, 2), so);
  const SearchGraph back(lat, map, Index3(2, 1, 2), Index3(0, 1, 1), so);
  // (0, 1, 1) towards +x sees plane 1: 9 nodes, one hole.
  EXPECT_FLOAT_EQ(fwd.safety(fwd.startId()), 8.f / 9);
  EXPECT_NEAR(fwd.nodeLogHeur(fwd.startId()), 2.5 * std::log(double(8.f / 9)), 1e-12);
  // (2, 1, 2) towards −x sees plane 1, rows 0..2, levels 1..2: 6 nodes, one hole.
  EXPECT_FLOAT_EQ(back.safety(back.startId()), 5.f / 6);
  EXPECT_NEAR(back.nodeLogHeur(back.startId()), 2.5 * std::log(double(5.f / 6)), 1e-12);
  // Plane-1 nodes of the forward graph see plane 2, all free: ln S = 0.
  EXPECT_NEAR(fwd.nodeLogHeur(fwd.id(1, 1, 2)), 0.0, 1e-12);
  EXPECT_NEAR(fwd.nodeLogHeur(fwd.id(1, 0, 0)), 0.0, 1e-12);
}

// --- H, eq. 1, and the transition probability, eq. 5–9 -------------------------------------------

/// 3 × 3 × 1 lattice, 1 m spacing, node (2, 2, 0) infeasible; start (0, 0, 0), goal (2, 0, 0),
/// window ±1 across, no vertical moves, visual domain 1 plane × ±1 × 0. The start has two
/// candidates: a = (1, 0, 0) with D = 1, Q = 1, S = 2/2 = 1 and b = (1, 1, 0) with D = √2,
/// Q = √2, S = 2/3 (its domain on plane 2 holds the infeasible node).
struct TwoChoices {
  LatticeGeometry geo = geometry(Index3(3, 3, 1));
  FeasibilityTensor f = [] {
    FeasibilityTensor t = allFeasible(Index3(3, 3, 1));
    t(2, 2, 0) = 0;
    return t;
  }();
  TensorMap map{geo, f};
  Lattice lat = map.lattice();
  SearchOptions so = [] {
    SearchOptions s;
    s.window_lateral = 1;
    s.window_vertical = 0;
    s.safety_lateral = 1;
    s.safety_vertical = 0;
    return s;
  }();
  SearchGraph graph(double w1, double w2, double w3) const {
    SearchOptions s = so;
    s.w_distance = w1;
    s.w_safety = w2;
    s.w_goal = w3;
    return SearchGraph(lat, map, Index3(0, 0, 0), Index3(2, 0, 0), s);
  }
  static constexpr const char* a = "(1, 0, 0)";
  static constexpr const char* b = "(1, 1, 0)";
};

TEST(EquationH, UniformPheromoneGivesPProportionalToH) {
  const TwoChoices fx;
  IacoOptions io;
  io.ants = 3;
  {
    const SearchGraph g = fx.graph(1, 1, 1);
    ASSERT_EQ(g.successorCount(g.startId()), 2);
    EXPECT_FLOAT_EQ(g.safety(g.id(1, 0, 0)), 1.f);
    EXPECT_FLOAT_EQ(g.safety(g.id(1, 1, 0)), 2.f / 3);
    // H(a) = 1, H(b) = (1/√2)(2/3)(1/√2) = 1/3: P = 3/4, 1/4.
    const Iaco colony(g, io);
    const ExclusionPheromone pher(g, io);
    for (int k = 0; k < io.ants; ++k) {
      auto p = transition(colony, pher, g, k, g.startId());
      EXPECT_NEAR(p[TwoChoices::a], 0.75, 1e-7);
      EXPECT_NEAR(p[TwoChoices::b], 0.25, 1e-7);
    }
  }
  {
    // Exponents applied as D^-w1 · S^w2 · Q^-w3: H(b) = 2^-1 · (2/3)^3 · 2^-0.25.
    const SearchGraph g = fx.graph(2, 3, 0.5);
    const double hb = 0.5 * (8.0 / 27) * std::pow(2.0, -0.25);
    const Aco colony(g, AcoOptions{});
    const SharedPheromone pher(g, AcoOptions{});
    auto p = transition(colony, pher, g, 0, g.startId());
    EXPECT_NEAR(p[TwoChoices::a], 1 / (1 + hb), 1e-7);
    EXPECT_NEAR(p[TwoChoices::b], hb / (1 + hb), 1e-7);
  }
}

TEST(EquationH, ZeroWeightsGiveAUniformChoice) {
  const TwoChoices fx;
  const SearchGraph g = fx.graph(0, 0, 0);
  const Aco colony(g, AcoOptions{});
  const SharedPheromone pher(g, AcoOptions{});
  auto p = transition(colony, pher, g, 0, g.startId());
  EXPECT_NEAR(p[TwoChoices::a], 0.5, 1e-12);
  EXPECT_NEAR(p[TwoChoices::b], 0.5, 1e-12);
}

TEST(EquationIaco, AttractionOverExclusionHandComputed) {
  // 3 ants, τ0 = 1, α = 2; ant 0 passes a, so τ^0(a) = 1 + Q^k = 3 (eq. 11).
  const TwoChoices fx;
  const SearchGraph g = fx.graph(1, 1, 1);
  IacoOptions io;
  io.ants = 3;
  io.alpha = 2;
  io.deposit = 2;
  io.local_factor = 1;  // eq. 11 as printed (the library default is 0: off)
  const Iaco colony(g, io);
  ExclusionPheromone pher(g, io);
  const int a = g.id(1, 0, 0), b = g.id(1, 1, 0);
  pher.onVisit(0, a);
  ASSERT_DOUBLE_EQ(pher.tau(0, a), 3.0);
  // Ant 0: τ^0/Π^0 = 3/2 at a, 1/2 at b; squared 2.25, 0.25: η = 0.9, 0.1 (eq. 5–8).
  // With H = 1, 1/3: P ∝ 0.9, 0.1/3, so P(a) = 27/28.
  auto p0 = transition(colony, pher, g, 0, g.startId());
  EXPECT_NEAR(p0[TwoChoices::a], 27.0 / 28, 1e-7);
  EXPECT_NEAR(p0[TwoChoices::b], 1.0 / 28, 1e-7);
  // Ant 1 is repelled by ant 0's pheromone: τ^1/Π^1 = 1/4 at a, 1/2 at b; squared 1/16, 1/4:
  // η = 0.2, 0.8; P ∝ 0.2, 0.8/3, so P(a) = 3/7.
  auto p1 = transition(colony, pher, g, 1, g.startId());
  EXPECT_NEAR(p1[TwoChoices::a], 3.0 / 7, 1e-7);
  EXPECT_NEAR(p1[TwoChoices::b], 4.0 / 7, 1e-7);
  // The raw policy weights are α ln(τ^k / Π^k) (eq. 7–8 before normalisation).
  const int targets[2] = {a, b};
  double w[2];
  pher.logWeights(1, targets, 2, w);
  EXPECT_NEAR(w[0], 2 * std::log(1.0 / 4), 1e-12);
  EXPECT_NEAR(w[1], 2 * std::log(1.0 / 2), 1e-12);
}

TEST(EquationIaco, LogWeightsMatchTheLiteralNormalisedEquations) {
  // A random pheromone state; η from eq. 5–8 computed literally (Λ and Φ each normalised over
  // the candidates) must equal the normalised exp(logWeights).
  const LatticeGeometry geo = geometry(Index3(4, 5, 3));
  const TensorMap map(geo, allFeasible(geo.shape));
  const Lattice lat = map.lattice();
  SearchOptions so;
  so.window_lateral = so.window_vertical = 1;
  const SearchGraph g(lat, map, Index3(0, 2, 1), Index3(3, 2, 1), so);
  IacoOptions io;
  io.ants = 4;
  io.alpha = 1.7;
  io.deposit = 1;
  io.local_factor = 1;  // deposits make the fields differ
  ExclusionPheromone pher(g, io);
  std::vector<int> live;  // the pheromone lives on the live nodes only
  for (int nid = 0; nid < g.nodeCount(); ++nid)
    if (g.liveIndex(nid) >= 0) live.push_back(nid);
  for (int r = 0; r < 60; ++r)
    pher.onVisit(int(unit(2 * r) * io.ants), live[std::size_t(unit(2 * r + 1) * live.size())]);
  const int node = g.startId();
  const int n = g.successorCount(node);
  ASSERT_EQ(n, 9);
  std::vector<int> targets;
  for (auto e = g.successorsBegin(node); e != g.successorsEnd(node); ++e)
    targets.push_back(g.target(node, g.moves()[*e]));
  for (int k = 0; k < io.ants; ++k) {
    std::vector<double> lam(n), phi(n), eta(n);
    double sl = 0, sp = 0, se = 0;
    for (int c = 0; c < n; ++c) {
      lam[c] = pher.tau(k, targets[c]);
      for (int m = 0; m < io.ants; ++m)
        if (m != k) phi[c] += pher.tau(m, targets[c]);  // eq. 7
      sl += lam[c];
      sp += phi[c];
    }
    for (int c = 0; c < n; ++c) se += (eta[c] = std::pow((lam[c] / sl) / (phi[c] / sp), io.alpha));
    std::vector<double> w(n);
    pher.logWeights(k, targets.data(), n, w.data());
    const std::vector<double> p = normalise(w);
    for (int c = 0; c < n; ++c) EXPECT_NEAR(p[c], eta[c] / se, 1e-12) << "ant " << k;
  }
}

TEST(EquationAco, WeightsAreTauToTheAlpha) {
  const TwoChoices fx;
  const SearchGraph g = fx.graph(1, 1, 1);
  AcoOptions ao;
  ao.alpha = 3;
  ao.zeta = 0.5;
  const Aco colony(g, ao);
  SharedPheromone pher(g, ao);
  const int a = g.id(1, 0, 0);
  pher.onVisit(0, a);  // τ(a) = 0.5: weight 0.125 against 1; with H = 1, 1/3: P(a) = 3/11
  auto p = transition(colony, pher, g, 0, g.startId());
  EXPECT_NEAR(p[TwoChoices::a], 0.125 / (0.125 + 1.0 / 3), 1e-7);
}

TEST(Roulette, SeededFrequenciesFollowP) {
  // One ant, one iteration: the path is fixed by the first choice, made with P(b) = 1/4.
  const TwoChoices fx;
  const SearchGraph g = fx.graph(1, 1, 1);
  AcoOptions ao;
  ao.ants = 1;
  ao.iterations = 1;
  ao.q0 = 0;            // pure roulette (the paper; the library default is 0.7)
  ao.local_search = 0;  // the roulette's own choice, not the local search's
  constexpr int kRuns = 4000;
  int b = 0;
  for (int s = 0; s < kRuns; ++s) {
    ao.seed = std::uint64_t(s);
    const PlanResult r = Aco(g, ao).run();
    ASSERT_EQ(r.indices.size(), 3u);
    b += r.indices[1][1] == 1;
  }
  // Binomial(4000, 1/4): mean 1000, sd 27.4; ±5 sd.
  EXPECT_NEAR(b, 1000, 137);
  // q0 = 1: always the candidate of highest probability, a.
  ao.q0 = 1;
  for (int s = 0; s < 50; ++s) {
    ao.seed = std::uint64_t(s);
    EXPECT_EQ(Aco(g, ao).run().indices[1][1], 0);
  }
}

// --- the updates, eq. 10–15 ----------------------------------------------------------------------

TEST(EquationUpdates, IacoLocalEvaporationAndGlobal) {
  const TwoChoices fx;
  const SearchGraph g = fx.graph(1, 1, 1);
  IacoOptions io;
  io.ants = 3;
  io.tau0 = 1;
  io.deposit = 2;
  io.local_factor = 1.5;
  io.rho = 0.25;
  io.cost_unit_m = 1000;
  ExclusionPheromone pher(g, io);
  const int s = g.startId(), a = g.id(1, 0, 0), b = g.id(1, 1, 0), goal = g.goalId();
  pher.onVisit(1, b);  // eq. 11: τ^1(b) = 1 + 1.5 · 2
  EXPECT_DOUBLE_EQ(pher.tau(1, b), 4.0);
  EXPECT_DOUBLE_EQ(pher.tau(0, b), 1.0);
  EXPECT_DOUBLE_EQ(pher.tau(2, b), 1.0);
  // Eq. 12 then 15: every field × 0.75, then ant 2's field on the reinforced path (start
  // excluded) + Q^k / f with f = 500 m / 1000 m = 0.5: + 4.
  const std::vector<std::vector<int>> paths{{s, a, goal}, {s, b, goal}, {s, a, goal}};
  const std::vector<double> lengths{500, 900, 500};
  pher.onIterationEnd(ColonyPaths{paths, lengths, paths[2], 500.0, 2});
  EXPECT_DOUBLE_EQ(pher.tau(2, a), 0.75 + 4);
  EXPECT_DOUBLE_EQ(pher.tau(2, goal), 0.75 + 4);
  EXPECT_DOUBLE_EQ(pher.tau(2, s), 0.75);
  EXPECT_DOUBLE_EQ(pher.tau(0, a), 0.75);
  EXPECT_DOUBLE_EQ(pher.tau(1, b), 3.0);
  EXPECT_DOUBLE_EQ(pher.tau(2, b), 0.75);

  io.global_deposit = GlobalDeposit::kAllAnts;  // every ant's field on the reinforced path
  ExclusionPheromone all(g, io);
  all.onIterationEnd(ColonyPaths{paths, lengths, paths[0], 500.0, 0});
  for (int k = 0; k < 3; ++k) {
    EXPECT_DOUBLE_EQ(all.tau(k, a), 4.75);
    EXPECT_DOUBLE_EQ(all.tau(k, b), 0.75);
  }

  io.local_factor = 0;  // local update off
  ExclusionPheromone off(g, io);
  off.onVisit(0, a);
  EXPECT_DOUBLE_EQ(off.tau(0, a), 1.0);
}

TEST(EquationUpdates, AcoLocalDecayAndGlobal) {
  const TwoChoices fx;
  const SearchGraph g = fx.graph(1, 1, 1);
  AcoOptions ao;
  ao.tau0 = 1;
  ao.zeta = 0.2;
  ao.rho = 0.5;
  ao.k = 100;
  ao.cost_unit_m = 1000;
  SharedPheromone pher(g, ao);
  const int s = g.startId(), a = g.id(1, 0, 0), b = g.id(1, 1, 0), goal = g.goalId();
  pher.onVisit(0, a);  // eq. 10: τ = (1 − 0.2) · 1
  EXPECT_NEAR(pher.tau(0, a), 0.8, 1e-14);
  EXPECT_NEAR(pher.tau(3, a), 0.8, 1e-14);  // one field shared by every ant
  // Eq. 13–14: Δτ = K / (2000 m / 1000 m) = 50; τ = 0.5 τ + 0.5 · 50 on the path (start excluded).
  const std::vector<std::vector<int>> paths{{s, a, goal}};
  const std::vector<double> lengths{2000};
  pher.onIterationEnd(ColonyPaths{paths, lengths, paths[0], 2000.0, 0});
  EXPECT_NEAR(pher.tau(0, a), 0.5 * 0.8 + 25, 1e-12);
  EXPECT_NEAR(pher.tau(0, goal), 0.5 + 25, 1e-12);
  EXPECT_NEAR(pher.tau(0, s), 1.0, 1e-14);
  EXPECT_NEAR(pher.tau(0, b), 1.0, 1e-14);
  // Weights are α ln τ.
  const int targets[2] = {a, b};
  double w[2];
  pher.logWeights(0, targets, 2, w);
  EXPECT_NEAR(w[0], ao.alpha * std::log(25.4), 1e-12);
  EXPECT_NEAR(w[1], 0.0, 1e-12);
}

TEST(EquationUpdates, RepeatedUpdatesReachTheirFixedPointsAndStayFinite) {
  // With ρ = 0.9 the IACO field of the reinforced ant on the path converges to the fixed point
  // of τ = (1 − ρ) τ + Q/f, i.e. (Q/f)/ρ, while every other field decays towards 0 (rescaled and
  // floored on the way); the ACO field converges to Δτ = K/f (eq. 13).
  const TwoChoices fx;
  const SearchGraph g = fx.graph(1, 1, 1);
  IacoOptions io;
  io.ants = 3;
  io.alpha = 5;
  io.rho = 0.9;
  io.deposit = 100;
  io.local_factor = 1;
  AcoOptions ao;
  ao.alpha = 5;
  ao.rho = 0.9;
  ao.k = 100;
  ExclusionPheromone ip(g, io);
  SharedPheromone ap(g, ao);
  const int s = g.startId(), a = g.id(1, 0, 0), b = g.id(1, 1, 0), goal = g.goalId();
  const std::vector<std::vector<int>> paths{{s, a, goal}, {s, a, goal}, {s, a, goal}};
  const std::vector<double> lengths{2000, 2000, 2000};
  for (int it = 0; it < 5000; ++it) {
    ip.onVisit(1, b);
    ip.onIterationEnd(ColonyPaths{paths, lengths, paths[0], 2000.0, 0});
    ap.onVisit(0, b);
    ap.onIterationEnd(ColonyPaths{paths, lengths, paths[0], 2000.0, 0});
  }
  EXPECT_NEAR(ip.tau(0, a), (100 / 2.0) / 0.9, 1e-9);
  EXPECT_NEAR(ap.tau(0, a), 100 / 2.0, 1e-9);
  const int targets[2] = {a, b};
  for (int k = 0; k < io.ants; ++k)
    for (int node = 0; node < g.nodeCount(); ++node) {
      if (g.liveIndex(node) < 0) continue;  // the pheromone lives on the live nodes only
      EXPECT_TRUE(std::isfinite(ip.tau(k, node)) && ip.tau(k, node) >= 0) << k << " " << node;
      EXPECT_TRUE(std::isfinite(ap.tau(k, node)) && ap.tau(k, node) >= 0) << k << " " << node;
    }
  for (int k = 0; k < io.ants; ++k) {
    double w[2];
    ip.logWeights(k, targets, 2, w);
    EXPECT_TRUE(std::isfinite(w[0]) && std::isfinite(w[1])) << "ant " << k;
    ap.logWeights(k, targets, 2, w);
    EXPECT_TRUE(std::isfinite(w[0]) && std::isfinite(w[1])) << "ant " << k;
  }
  // Ant 0 stays attracted to its own reinforced node a over b, ant 1 to b (its local deposit).
  double w0[2], w1[2];
  ip.logWeights(0, targets, 2, w0);
  ip.logWeights(1, targets, 2, w1);
  EXPECT_GT(w0[0], w0[1]);
  EXPECT_GT(w1[1], w1[0]);
}

}  // namespace
}  // namespace iaco3d::test
