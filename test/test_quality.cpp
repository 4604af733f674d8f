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
