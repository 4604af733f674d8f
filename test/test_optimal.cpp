// The exact optimum (planOptimal) and the search graph against brute-force enumeration of every
// lattice path on small random lattices, with the edge check on and off.
#include <gtest/gtest.h>

#include <set>

#include "fixtures.hpp"

namespace iaco3d::test {
namespace {

/// Every start–goal path under the move rules, enumerated depth first straight from the lattice
/// and the map (no SearchGraph involved).
template <class Map>
struct BruteForce {
  const Lattice& lat;
  const Map& map;
  SearchOptions so;
  Index3 goal;
  int a = 0, l = 1, sign = 1;
  double best = kInf;
  long long paths = 0;
  std::set<std::array<int, 3>> onSomePath;
  std::vector<Index3> stack;

  BruteForce(const Lattice& lattice, const Map& m, const SearchOptions& o, const Index3& start,
             const Index3& g)
      : lat(lattice), map(m), so(o), goal(g) {
    const Index3 d = g - start;
    a = std::abs(d[0]) >= std::abs(d[1]) ? 0 : 1;
    l = 1 - a;
    sign = d[a] > 0 ? 1 : -1;
    stack.push_back(start);
    walk(start, 0.0);
  }

  void walk(const Index3& n, double length) {
    if (n[a] == goal[a]) {
      if ((n != goal).any()) return;
      ++paths;
      best = std::min(best, length);
      for (const Index3& p : stack) onSomePath.insert({p[0], p[1], p[2]});
      return;
    }
    for (int du = -so.window_lateral; du <= so.window_lateral; ++du)
      for (int dv = -so.window_vertical; dv <= so.window_vertical; ++dv) {
        Index3 m = n;
        m[a] += sign;
        m[l] += du;
        m[2] += dv;
        if (!lat.feasible(m)) continue;
        const Vec3 pa = lat.position(n), pb = lat.position(m);
        if (so.edge_check && !map.isSegmentFree(pa, pb)) continue;
        stack.push_back(m);
        walk(m, length + (pb - pa).norm());
        stack.pop_back();
      }
  }
};

struct Case {
  Index3 shape;
  Vec3 spacing;
  int lateral, vertical;
  double density, blocked;
  bool edgeCheck;
};

TEST(Optimal, MatchesBruteForceOnRandomLattices) {
  const std::vector<Case> cases{
      {{5, 4, 3}, {1, 1, 1}, 1, 1, 0.75, 0.0, true},
      {{5, 4, 3}, {1, 1, 1}, 1, 1, 0.75, 0.3, true},
      {{5, 4, 3}, {1, 1, 1}, 1, 1, 0.75, 0.3, false},
      {{4, 6, 3}, {2, 1, 0.5}, 2, 1, 0.7, 0.25, true},
      {{6, 3, 4}, {1, 3, 2}, 1, 2, 0.8, 0.2, true},
      {{5, 5, 2}, {1, 1, 1}, 0, 1, 0.9, 0.1, true},
      {{5, 5, 3}, {1, 1, 1}, 2, 0, 0.7, 0.2, false},
      {{3, 3, 3}, {1, 1, 1}, 1, 1, 0.5, 0.4, true},
  };
  int withPath = 0, withoutPath = 0, blockedMattered = 0;
  std::uint64_t seed = 11;
  for (const Case& c : cases)
    for (int rep = 0; rep < 12; ++rep) {
      ++seed;
      const LatticeGeometry geo = geometry(c.shape, c.spacing, Vec3(10, -3, -7));
      const TensorMap map(geo, randomFeasibility(c.shape, c.density, seed), c.blocked, seed);
      const Lattice lat = map.lattice();
      // Random feasible endpoints in different columns.
      std::vector<Index3> free;
      for (int k = 0; k < c.shape[2]; ++k)
        for (int j = 0; j < c.shape[1]; ++j)
          for (int i = 0; i < c.shape[0]; ++i)
            if (lat.feasible(Index3(i, j, k))) free.emplace_back(i, j, k);
      if (free.size() < 2) continue;
      const Index3 s = free[std::size_t(unit(seed * 3) * free.size())];
      const Index3 g = free[std::size_t(unit(seed * 3 + 1) * free.size())];
      if (s[0] == g[0] && s[1] == g[1]) continue;
      SearchOptions so;
      so.window_lateral = c.lateral;
      so.window_vertical = c.vertical;
      so.edge_check = c.edgeCheck;
      const BruteForce<TensorMap> brute(lat, map, so, s, g);
      const SearchGraph graph(lat, map, s, g, so);
      const PlanResult r = planOptimal(graph);
      SCOPED_TRACE("shape " + detail::str(c.shape) + " start " + detail::str(s) + " goal " +
                   detail::str(g) + " seed " + std::to_string(seed));
      EXPECT_EQ(graph.reachable(), brute.paths > 0);
      EXPECT_EQ(graph.liveNodeCount(), (long long)brute.onSomePath.size());
      if (brute.paths == 0) {
        ++withoutPath;
        EXPECT_EQ(r.status, Status::kNoPath);
        EXPECT_FALSE(r);
        continue;
      }
      ++withPath;
      ASSERT_EQ(r.status, Status::kSuccess);
      EXPECT_NEAR(r.length_m, brute.best, 1e-9 * brute.best);
      EXPECT_TRUE(validPath(r, lat, map, so, s, g));
      if (c.edgeCheck && c.blocked > 0) {
        // Without the edge check the optimum can only get shorter (fewer constraints).
        SearchOptions loose = so;
        loose.edge_check = false;
        const BruteForce<TensorMap> nodesOnly(lat, map, loose, s, g);
        EXPECT_LE(nodesOnly.best, brute.best + 1e-12);
        blockedMattered += nodesOnly.best < brute.best - 1e-9 || nodesOnly.paths != brute.paths;
      }
      // Deterministic tie-breaking: the same path again.
      const PlanResult again = planOptimal(graph);
      ASSERT_EQ(again.indices.size(), r.indices.size());
      for (std::size_t n = 0; n < r.indices.size(); ++n)
        EXPECT_TRUE((again.indices[n] == r.indices[n]).all());
    }
  // The random cases exercise both outcomes and edge checks that change the answer.
  EXPECT_GE(withPath, 30);
  EXPECT_GE(withoutPath, 3);
  EXPECT_GE(blockedMattered, 3);
}

TEST(Optimal, EveryLiveSuccessorLeadsToTheGoal) {
  // Pruning: an ant that follows successors never gets stuck, so every successor of a live node
  // is live again, down to the goal plane.
  const LatticeGeometry geo = geometry(Index3(8, 6, 4));
  const TensorMap map(geo, randomFeasibility(geo.shape, 0.6, 5), 0.2, 5);
  const Lattice lat = map.lattice();
  SearchOptions so;
  so.window_lateral = so.window_vertical = 1;
  std::vector<Index3> free;
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 6; ++j) {
      if (lat.feasible(Index3(0, j, k))) free.emplace_back(0, j, k);
    }
  int graphs = 0;
  for (const Index3& s : free)
    for (int j = 0; j < 6; ++j)
      for (int k = 0; k < 4; ++k) {
        const Index3 g(7, j, k);
        if (!lat.feasible(g)) continue;
        const SearchGraph graph(lat, map, s, g, so);
        if (!graph.reachable()) continue;
        ++graphs;
        std::vector<int> todo{graph.startId()};
        std::set<int> seen;
        while (!todo.empty()) {
          const int n = todo.back();
          todo.pop_back();
          if (!seen.insert(n).second) continue;
          if (n == graph.goalId()) continue;
          ASSERT_GT(graph.successorCount(n), 0) << detail::str(graph.index(n));
          for (auto e = graph.successorsBegin(n); e != graph.successorsEnd(n); ++e)
            todo.push_back(graph.target(n, graph.moves()[*e]));
        }
        EXPECT_EQ((long long)seen.size(), graph.liveNodeCount());
      }
  EXPECT_GT(graphs, 10);
}

TEST(Optimal, NoPathIsShorterThanTheOptimumNotEvenByRounding) {
  // At UTM coordinates a difference of node positions carries a few ulp of |x| a step, so the
  // same moves in another order used to sum to another length, a few 1e-11 m below the
  // optimum's (fuzz_plan found it). A path's length is the sum of its moves' D, the sum the DP
  // minimises: every reordering of the optimum's moves is a path no shorter than the optimum,
  // and the optimum's length is the sum of its moves.
  const Index3 shape(41, 24, 12);
  const LatticeGeometry geo =
      geometry(shape, Vec3(37.3, 41.9, 13.7), Vec3(424137.7, 5346311.3, -613.1));
  const TensorMap map(geo, allFeasible(shape));
  const Lattice lat = map.lattice();
  SearchOptions so;
  so.window_lateral = 2;
  so.window_vertical = 1;
  const SearchGraph graph(lat, map, Index3(0, 2, 1), Index3(40, 21, 10), so);
  const PlanResult r = planOptimal(graph);
  ASSERT_EQ(r.status, Status::kSuccess);
  std::vector<int> ids;
  for (const Index3& n : r.indices) ids.push_back(graph.id(n[0], n[1], n[2]));
  ASSERT_EQ(graph.length(ids), r.length_m);
  double sum = 0;
  std::vector<Move> steps;  // the optimum's moves, in order
  for (std::size_t n = 1; n < ids.size(); ++n)
    for (const Move& m : graph.moves())
      if (graph.target(ids[n - 1], m) == ids[n]) steps.push_back(m), sum += m.length;
  ASSERT_EQ(steps.size() + 1, ids.size());
  EXPECT_EQ(r.length_m, sum);  // bit for bit
  int differentOrders = 0;
  for (std::uint64_t rep = 0; rep < 3000; ++rep) {
    std::vector<Move> order = steps;
    for (std::size_t n = order.size() - 1; n > 0; --n)  // Fisher-Yates from the fixture's hash
      std::swap(order[n], order[std::size_t(unit(rep * 131 + n) * double(n + 1))]);
    std::vector<int> path{graph.startId()};
    for (const Move& m : order) path.push_back(graph.target(path.back(), m));
    ASSERT_EQ(path.back(), graph.goalId());
    differentOrders += path != ids;
    EXPECT_GE(graph.length(path), r.length_m) << "reordering " << rep;
  }
  EXPECT_GT(differentOrders, 2900);
}

}  // namespace
}  // namespace iaco3d::test
