// iaco3d tests — quality regression: IACO's mean gap to the exact lattice optimum on the
// bundled bathymetry, over fixed seeds, must stay below the value measured when the defaults
// were chosen plus a margin (docs/results.md, bench/paper_bench.py). A change in the colony, the
// heuristic or the graph that makes IACO worse fails here rather than only in the benchmark.
#include <gtest/gtest.h>

#include <numeric>
#include <string>
#include <vector>

#include "iaco3d/iaco3d.hpp"
#include "iaco3d/planners/presets.hpp"

namespace {

using namespace iaco3d;

/// One of the paper-like scenarios of docs/results.md on the paper's 21 x 21 x 11 lattice.
struct Scenario {
  const char* map;
  Index3 start, goal;
};
// Simulation 1 (flat shelf) and 3 (diagonal over the continental slope) of docs/results.md.
const Scenario kFlat{"a_flat_shelf_21x21.asc", Index3(0, 9, 4), Index3(20, 3, 5)};
const Scenario kDiagonal{"b_steep_slope_21x21.asc", Index3(0, 17, 4), Index3(20, 4, 8)};

struct Measured {
  double optimum_m = 0;
  std::vector<double> lengths_m;
  double meanGap() const {
    const double mean = std::accumulate(lengths_m.begin(), lengths_m.end(), 0.0) / lengths_m.size();
    return mean / optimum_m - 1;
  }
};

/// Runs `opts` with seeds 1..8 (the paper's eight experiments) and the exact optimum.
Measured run(const Scenario& s, PlannerOptions opts) {
  const BathymetryMap map(readEsriAscii(std::string(IACO3D_SOURCE_DIR) + "/data/" + s.map));
  const Lattice lattice = Lattice::fromMap(map, map.defaultGeometry(11));
  const SearchGraph graph(lattice, map, s.start, s.goal, opts.search);
  Measured m;
  const PlanResult opt = planOptimal(graph);
  EXPECT_TRUE(opt);
  m.optimum_m = opt.length_m;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    opts.colony.seed = seed;
    const PlanResult r = plan(graph, opts);
    EXPECT_TRUE(r) << s.map << " seed " << seed;
    // The optimum is exact on this graph, so no colony can beat it (independent of any run).
    EXPECT_GE(r.length_m, opt.length_m * (1 - 1e-12)) << s.map << " seed " << seed;
    m.lengths_m.push_back(r.length_m);
  }
  return m;
}

// Measured when the defaults were set (seeds 1..8, as `iaco3d_plan --runs 8` in docs/results.md):
// flat shelf +0.002 %, diagonal +1.19 %. Bounds: the measured value plus 1 percentage point.
TEST(Quality, DefaultIacoMeanGapStaysNearTheOptimum) {
  PlannerOptions o;  // the library defaults
  o.algorithm = Algorithm::kIaco;
  const Measured flat = run(kFlat, o), diag = run(kDiagonal, o);
  EXPECT_LE(flat.meanGap(), 0.01) << "flat shelf: IACO mean gap " << 100 * flat.meanGap() << " %";
  EXPECT_LE(diag.meanGap(), 0.0219) << "diagonal: IACO mean gap " << 100 * diag.meanGap() << " %";
}

// The paper-faithful IACO locks every ant onto its first path (eq. 11 adds Q^k = 100 to τ^k = 1
// on the ant's own nodes; with α = 5 it never leaves them), so its mean gap is far larger than the
// default's: measured 22.7 % (flat) and 17.9 % (diagonal) with seeds 1..8. The bound only guards
// against the faithful reading silently getting worse than that (+5 points), while the ordering
// check keeps the default ahead of it.
TEST(Quality, PaperIacoIsReproducedAndTheDefaultBeatsIt) {
  PlannerOptions paper = paperPreset();
  paper.algorithm = Algorithm::kIaco;
  PlannerOptions def;
  def.algorithm = Algorithm::kIaco;
  for (const Scenario* s : {&kFlat, &kDiagonal}) {
    const Measured p = run(*s, paper), d = run(*s, def);
    EXPECT_LE(p.meanGap(), s == &kFlat ? 0.277 : 0.229) << s->map;
    EXPECT_LT(d.meanGap() + 0.05, p.meanGap()) << s->map;
  }
}

}  // namespace

namespace {

// --- colonies at scale: the local search on each iteration's best path (issue 12 item 5) ------

/// Every crossing of the paper-sized lattices that tests and docs use, both grids.
const Scenario kCrossings[] = {
    kFlat,
    kDiagonal,
    {"a_flat_shelf_21x21.asc", Index3(0, 0, 5), Index3(20, 20, 5)},
    {"a_flat_shelf_21x21.asc", Index3(0, 17, 4), Index3(20, 4, 8)},
    {"b_steep_slope_21x21.asc", Index3(0, 18, 5), Index3(20, 16, 8)},
    {"b_steep_slope_21x21.asc", Index3(18, 0, 6), Index3(18, 20, 6)},
    {"b_steep_slope_21x21.asc", Index3(5, 20, 7), Index3(15, 0, 7)},
};

// Measured with local_search 0 (seeds 1..10): worst mean gap +7.06 % (flat shelf corner to
// corner), worst run +7.21 %; with local_search 1: 0.00 % on every crossing and seed. Bound: every
// run of both colonies within 1 % of the optimum (the target of issue 12).
TEST(Quality, DefaultColoniesAreWithinOnePercentOnEveryCrossingAndSeed) {
  for (const Scenario& s : kCrossings)
    for (Algorithm a : {Algorithm::kIaco, Algorithm::kAco}) {
      PlannerOptions o;
      o.algorithm = a;
      const Measured m = run(s, o);
      for (double l : m.lengths_m)
        EXPECT_LE(l / m.optimum_m - 1, 0.01)
            << s.map << " " << s.start.transpose() << " algorithm " << int(a);
    }
}

/// The plane-frame node ids of a planned path (one node a plane, start to goal).
std::vector<int> planeIds(const SearchGraph& g, const PlanResult& r) {
  std::vector<int> ids;
  for (std::size_t n = 0; n < r.indices.size(); ++n) {
    const Index3& x = r.indices[n];
    ids.push_back(g.id(int(n), x[g.axis() == Axis::kX ? 1 : 0], x[2]));
  }
  return ids;
}

// The local search is the exact optimum of a corridor that holds its input, so it never returns
// a longer path, returns its input at radius 0, and only uses edges of the graph; repeated
// (corridorDescent) it runs until a pass no longer shortens the path.
TEST(Quality, CorridorOptimumNeverLengthensAPath) {
  const BathymetryMap map(readEsriAscii(std::string(IACO3D_SOURCE_DIR) + "/data/" + kDiagonal.map));
  const Lattice lattice = Lattice::fromMap(map, map.defaultGeometry(11));
  const SearchGraph g(lattice, map, kDiagonal.start, kDiagonal.goal, SearchOptions{});
  PlannerOptions o = paperPreset();  // poor paths: room to improve
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    o.colony.seed = seed;
    const PlanResult r = plan(g, o);
    ASSERT_TRUE(r);
    const std::vector<int> ids = planeIds(g, r);
    EXPECT_EQ(corridorOptimum(g, ids, 0), ids);
    double previous = g.length(ids);
    for (int radius = 1; radius <= 3; ++radius) {
      const std::vector<int> better = corridorOptimum(g, ids, radius);
      ASSERT_EQ(better.size(), ids.size());
      EXPECT_EQ(better.front(), g.startId());
      EXPECT_EQ(better.back(), g.goalId());
      for (std::size_t n = 1; n < better.size(); ++n) {
        bool edge = false;
        for (auto e = g.successorsBegin(better[n - 1]); e != g.successorsEnd(better[n - 1]); ++e)
          edge = edge || g.target(better[n - 1], g.moves()[*e]) == better[n];
        ASSERT_TRUE(edge) << "seed " << seed << " radius " << radius << " step " << n;
      }
      EXPECT_LE(g.length(better), previous * (1 + 1e-12)) << "a wider corridor holds the narrower";
      previous = g.length(better);
    }
    EXPECT_LT(previous, r.length_m) << "the paper's path is improvable (17.9 % mean gap)";
    // corridorDescent: one round is corridorOptimum; more rounds never lengthen, and the result
    // of many rounds is a fixed point of one more pass (it stops only when a pass gains nothing).
    EXPECT_EQ(corridorDescent(g, ids, 1, 1), corridorOptimum(g, ids, 1));
    const std::vector<int> descended = corridorDescent(g, ids, 1, 100000);
    EXPECT_LE(g.length(descended), g.length(corridorOptimum(g, ids, 1)) * (1 + 1e-12));
    EXPECT_GE(g.length(corridorOptimum(g, descended, 1)), g.length(descended))
        << "seed " << seed << ": the descent stopped before a pass gained nothing";
  }
}

// corridorDescent's passes share one programme that recomputes only the planes from the first
// one whose path node changed (detail::CorridorRows, detail::corridorPass): every pass must give
// exactly what a fresh corridorOptimum gives, whatever the programme solved before, so the descent
// is the plain repetition of corridorOptimum, node for node.
TEST(Quality, CorridorDescentReusesRowsExactly) {
  const BathymetryMap map(readEsriAscii(std::string(IACO3D_SOURCE_DIR) + "/data/" + kDiagonal.map));
  const Lattice lattice = Lattice::fromMap(map, map.defaultGeometry(11));
  const SearchGraph g(lattice, map, kDiagonal.start, kDiagonal.goal, SearchOptions{});
  PlannerOptions o = paperPreset();  // poor paths: many passes, changing from varied planes
  std::vector<std::vector<int>> paths;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    o.colony.seed = seed;
    const PlanResult r = plan(g, o);
    ASSERT_TRUE(r);
    paths.push_back(planeIds(g, r));
  }
  int reused = 0;  // passes whose path kept a prefix of the one before (rows were reused)
  for (int radius = 1; radius <= 3; ++radius) {
    detail::CorridorRows rows;  // one programme for every path and pass
    for (const std::vector<int>& ids : paths) {
      // the plain descent: fresh corridorOptimum passes while they shorten the path
      std::vector<int> cur = corridorOptimum(g, ids, radius), in = ids;
      EXPECT_EQ(detail::corridorPass(g, ids, radius, rows), cur);  // after another path's programme
      double len = g.length(cur);
      for (int pass = 1; pass < 100000; ++pass) {
        std::vector<int> next = corridorOptimum(g, cur, radius);
        reused += cur[1] == in[1];
        in = cur;
        EXPECT_EQ(detail::corridorPass(g, cur, radius, rows), next)
            << "radius " << radius << " pass " << pass;
        if (!(g.length(next) < len)) break;
        len = g.length(next);
        cur = next;
      }
      EXPECT_EQ(corridorDescent(g, ids, radius, 100000), cur) << "radius " << radius;
      for (int rounds = 1; rounds <= 3; ++rounds) {
        std::vector<int> plain = corridorOptimum(g, ids, radius);
        for (int r = 1; r < rounds; ++r) {
          std::vector<int> next = corridorOptimum(g, plain, radius);
          if (!(g.length(next) < g.length(plain))) break;
          plain = next;
        }
        EXPECT_EQ(corridorDescent(g, ids, radius, rounds), plain)
            << "radius " << radius << " rounds " << rounds;
      }
    }
  }
  EXPECT_GT(reused, 0) << "no pass kept the path's first planes: the reuse went untested";
  detail::CorridorRows mixed;  // one programme for the same path at different radii
  for (int radius : {1, 3, 2, 1})
    EXPECT_EQ(detail::corridorPass(g, paths[0], radius, mixed),
              corridorOptimum(g, paths[0], radius))
        << "radius " << radius;
}

// A fine lattice (about 1e5 nodes: 74 × 74 × 18 over the steep slope, bench_scale's series):
// without the local search the default IACO ends +9.9 % above the optimum (seeds 1..3); with it
// 0.00 %. Bound: 3 % (issue 12).
TEST(Quality, DefaultIacoStaysWithinThreePercentOnAFineLattice) {
  const BathymetryMap map(readEsriAscii(std::string(IACO3D_SOURCE_DIR) + "/data/" + kDiagonal.map));
  const LatticeGeometry base = map.defaultGeometry(18);
  const Lattice lattice = Lattice::fromMap(
      map, map.geometryWithSpacing(Vec3(21000.0 / 74, 21000.0 / 74, base.spacing.z())));
  ASSERT_EQ(lattice.shape()[0], 74);
  auto feasibleNear = [&](int i, int j, int k) {  // as bench_scale picks its end points
    for (int d = 0; d < lattice.shape()[2]; ++d)
      for (int kk : {k - d, k + d})
        if (lattice.feasible(Index3(i, j, kk))) return Index3(i, j, kk);
    return Index3(i, j, k);
  };
  const Index3 start = feasibleNear(0, 62, 6), goal = feasibleNear(73, 15, 13);
  ASSERT_TRUE(lattice.feasible(start) && lattice.feasible(goal));
  const SearchGraph g(lattice, map, start, goal, SearchOptions{});
  const double opt = planOptimal(g).length_m;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    PlannerOptions o;
    o.colony.seed = seed;
    EXPECT_LE(plan(g, o).length_m / opt - 1, 0.03) << "seed " << seed;
  }
}

// The paper preset is Table 1 and the literal reading of eq. 1–15 (independent reason: the
// paper's Table 1 and §3.3–3.4); the default differs from it exactly in the three tuned options.
TEST(Presets, PaperIsTable1AndTheDefaultDiffersInTheTunedOptions) {
  const PlannerOptions p = preset("paper"), d = preset("default");
  EXPECT_EQ(p.colony.ants, 10);
  EXPECT_EQ(p.colony.iterations, 100);
  EXPECT_EQ(p.colony.alpha, 5.0);
  EXPECT_EQ(p.colony.rho, 0.5);
  EXPECT_EQ(p.colony.tau0, 1.0);
  EXPECT_EQ(p.iaco.deposit, 100.0);
  EXPECT_EQ(p.iaco.local_factor, 1.0);
  EXPECT_EQ(p.colony.q0, 0.0);
  EXPECT_EQ(p.aco.zeta, 0.2);
  EXPECT_EQ(p.aco.k, 100.0);
  EXPECT_EQ(p.search.w_distance, 1.0);
  EXPECT_EQ(p.search.w_safety, 1.0);
  EXPECT_EQ(p.search.w_goal, 1.0);
  EXPECT_EQ(d.iaco.local_factor, 0.0);
  EXPECT_EQ(d.colony.q0, 0.7);
  EXPECT_EQ(d.search.w_goal, 10.0);
  EXPECT_EQ(p.colony.local_search, 0);  // not in the paper
  EXPECT_EQ(d.colony.local_search, 1);
  // Everything else is shared.
  EXPECT_EQ(d.colony.alpha, p.colony.alpha);
  EXPECT_EQ(d.iaco.deposit, p.iaco.deposit);
  EXPECT_EQ(d.aco.zeta, p.aco.zeta);
}

TEST(Presets, UnknownNameIsRefusedWithTheAllowedNames) {
  try {
    preset("fast");
    FAIL() << "no exception";
  } catch (const InvalidInput& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("'fast'"), std::string::npos) << m;
    EXPECT_NE(m.find("paper, default"), std::string::npos) << m;
  }
}

}  // namespace

namespace {

// --- held out: the canyon grid the defaults were never tuned on (issue 22) -------------------

/// The lowest feasible node of column (i, j), as bench_scale picks the canyon's ends.
Index3 lowestFeasible(const Lattice& lattice, int i, int j) {
  for (int k = 0; k < lattice.shape()[2]; ++k)
    if (lattice.feasible(Index3(i, j, k))) return Index3(i, j, k);
  return Index3(i, j, lattice.shape()[2] - 1);
}

// The Juan de Fuca canyon grid (data/f_juan_de_fuca_canyon_312x291.asc) at its 100 m cells and
// three levels (312 × 291 × 3 nodes), crossed diagonally as bench_scale's canyon_b: the lattice
// optimum mixes straight and one-node-sideways moves, and the ants' paths lie tens of nodes to the
// side of it, further than one local-search pass (radius 1) can move them. Measured (seeds 1..5):
// one pass (local_search_rounds 1, the earlier default) +6.02 % mean, +6.43 % worst; the default
// rounds (the pass repeated while it shortens) +0.00 % on every seed. Bounds: the default within
// 1 % on every seed (issue 22) and its mean at least 3 points below one pass's.
TEST(Quality, RepeatedLocalSearchClosesTheGapOnAHeldOutDiagonal) {
  const BathymetryMap map(
      readEsriAscii(std::string(IACO3D_SOURCE_DIR) + "/data/f_juan_de_fuca_canyon_312x291.asc"));
  const Lattice lattice = Lattice::fromMap(map, map.defaultGeometry(3));
  ASSERT_TRUE((lattice.shape() == Index3(312, 291, 3)).all());
  const Index3 start = lowestFeasible(lattice, 0, 20), goal = lowestFeasible(lattice, 311, 270);
  const SearchGraph g(lattice, map, start, goal, SearchOptions{});
  const double opt = planOptimal(g).length_m;
  double meanOne = 0, meanDefault = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    PlannerOptions o;
    o.colony.seed = seed;
    const double def = plan(g, o).length_m / opt - 1;
    o.colony.local_search_rounds = 1;
    const double one = plan(g, o).length_m / opt - 1;
    EXPECT_LE(def, 0.01) << "seed " << seed;
    meanOne += one / 5;
    meanDefault += def / 5;
  }
  EXPECT_LE(meanDefault + 0.03, meanOne)
      << "mean gap: default " << 100 * meanDefault << " %, one pass " << 100 * meanOne << " %";
}

}  // namespace
