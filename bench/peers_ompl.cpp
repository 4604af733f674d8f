// iaco3d_peers — iaco3d beside OMPL on the same maps, the same validity rule and the same
// start and goal. Prints the Markdown body of docs/peers.md (scripts/peers.sh adds the header).
//
// Validity, for every planner: BathymetryMap::isFree for states and BathymetryMap::isSegmentFree
// (exact: bilinear seabed + clearance, minimum depth) for motions. OMPL plans in the box
// [grid x] × [grid y] × [deepest seabed, −min_depth]; path length is Euclidean for everyone.
//
// Usage: iaco3d_peers [--seeds N] [--budget S] [--data DIR]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <iostream>
#include <memory>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "iaco3d/iaco3d.hpp"
#include "iaco3d/refine/refine.hpp"
#include "paper_scenes.hpp"
#include "peer_flags.hpp"
#ifdef IACO3D_HAVE_OCTOMAP
#include "iaco3d/maps/octomap.hpp"
#endif

namespace ob = ompl::base;
namespace og = ompl::geometric;
using namespace iaco3d;
using Clock = std::chrono::steady_clock;

namespace {

/// CPU time of this thread [s]: robust to other processes on a shared machine.
double cpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

double seconds(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

Vec3 toVec(const ob::State* s) {
  const auto* r = s->as<ob::RealVectorStateSpace::StateType>();
  return Vec3(r->values[0], r->values[1], r->values[2]);
}

/// OMPL motions checked with the map's exact segment test (the same rule iaco3d uses).
template <class Map>
class SegmentValidator : public ob::MotionValidator {
 public:
  SegmentValidator(const ob::SpaceInformationPtr& si, const Map& map)
      : ob::MotionValidator(si), map_(map) {}
  bool checkMotion(const ob::State* a, const ob::State* b) const override {
    const bool ok = map_.isSegmentFree(toVec(a), toVec(b));
    (ok ? valid_ : invalid_)++;
    return ok;
  }
  bool checkMotion(const ob::State* a, const ob::State* b,
                   std::pair<ob::State*, double>& last) const override {
    if (checkMotion(a, b)) return true;
    // Last valid fraction along a→b, to 1/256 of the motion.
    const Vec3 pa = toVec(a), pb = toVec(b);
    double lo = 0, hi = 1;
    for (int n = 0; n < 8; ++n) {
      const double mid = 0.5 * (lo + hi);
      if (map_.isSegmentFree(pa, pa + mid * (pb - pa)))
        lo = mid;
      else
        hi = mid;
    }
    if (last.first) si_->getStateSpace()->interpolate(a, b, lo, last.first);
    last.second = lo;
    return false;
  }

 private:
  const Map& map_;
};

using bench::Scenario;

/// Mean, min, max of a sample (NaN when empty).
struct Stats {
  double mean = NAN, min = NAN, max = NAN;
  int n = 0;
};
Stats stats(const std::vector<double>& v) {
  Stats s;
  s.n = int(v.size());
  if (v.empty()) return s;
  s.mean = std::accumulate(v.begin(), v.end(), 0.0) / v.size();
  s.min = *std::min_element(v.begin(), v.end());
  s.max = *std::max_element(v.begin(), v.end());
  return s;
}

/// One method's runs on one scenario.
struct Row {
  std::string method;
  int tries = 0;
  std::vector<double> raw, refined, time_s;  // lengths [m] of found paths, total time [s]
  std::vector<double> refine_s;              // of which the refinement [s]
  std::vector<double> cpu_s;                 // CPU time of planner + refinement [s]
};

/// One timed request through the pipeline every front end uses (planRequest: graph, optimum,
/// colony, refinement), recorded in the row when it delivers a refined path.
template <class Map>
PlanOutcome timedRequest(const Map& map, const Lattice& lattice, const Index3& start,
                         const Index3& goal, const RequestOptions& ro, Row& row) {
  const PlanRequest req{Endpoint::node(start), Endpoint::node(goal), 1};
  const double c0 = cpuSeconds();
  PlanOutcome o = planRequest(map, lattice, req, ro);
  const double tc = cpuSeconds() - c0;
  ++row.tries;
  if (o.runs.empty() || !o.runs[0].raw || !o.runs[0].refined) return o;
  const RunOutcome& r = o.runs[0];
  row.raw.push_back(r.raw.length_m);
  row.refined.push_back(r.refined.length_m);
  row.time_s.push_back(o.time_s);  // the whole request, graph build included
  row.refine_s.push_back(r.refined.time_s);
  row.cpu_s.push_back(tc);
  return o;
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

enum class Peer { kRrtStar, kBitStar, kRrtConnect };
const char* peerName(Peer p) {
  switch (p) {
    case Peer::kRrtStar: return "OMPL RRT*";
    case Peer::kBitStar: return "OMPL BIT*";
    case Peer::kRrtConnect: return "OMPL RRT-Connect + simplifier";
  }
  return "?";
}

/// One OMPL run with a wall-clock budget [s]; returns the length [m] or NaN.
template <class Map>
double runOmpl(const Map& map, const Vec3& lo, const Vec3& hi, const Vec3& start, const Vec3& goal,
               Peer peer, double budget, double& time_s) {
  auto space = std::make_shared<ob::RealVectorStateSpace>(3);
  ob::RealVectorBounds bounds(3);
  for (int a = 0; a < 3; ++a) {
    bounds.setLow(a, lo[a]);
    bounds.setHigh(a, hi[a]);
  }
  space->setBounds(bounds);
  og::SimpleSetup ss(space);
  const ob::SpaceInformationPtr si = ss.getSpaceInformation();
  ss.setStateValidityChecker(
      [&map, si](const ob::State* s) { return si->satisfiesBounds(s) && map.isFree(toVec(s)); });
  si->setMotionValidator(std::make_shared<SegmentValidator<Map>>(si, map));
  ob::ScopedState<> s(space), t(space);
  for (int a = 0; a < 3; ++a) s[a] = start[a], t[a] = goal[a];
  ss.setStartAndGoalStates(s, t);
  auto obj = std::make_shared<ob::PathLengthOptimizationObjective>(si);
  obj->setCostThreshold(ob::Cost(0.0));  // never "good enough": use the whole budget
  ss.setOptimizationObjective(obj);
  switch (peer) {
    case Peer::kRrtStar: ss.setPlanner(std::make_shared<og::RRTstar>(si)); break;
    case Peer::kBitStar: ss.setPlanner(std::make_shared<og::BITstar>(si)); break;
    case Peer::kRrtConnect: ss.setPlanner(std::make_shared<og::RRTConnect>(si)); break;
  }
  const auto t0 = Clock::now();
  const ob::PlannerStatus st = ss.solve(budget);
  if (st != ob::PlannerStatus::EXACT_SOLUTION) {
    time_s = seconds(t0);
    return NAN;
  }
  og::PathGeometric path = ss.getSolutionPath();
  if (peer == Peer::kRrtConnect) {
    // The simplifier gets what is left of the budget.
    const double left = std::max(0.0, budget - seconds(t0));
    og::PathSimplifier simp(si);
    simp.simplify(path, left);
  }
  time_s = seconds(t0);
  return path.length();
}

/// Length unit of the scenario being printed: km for the bathymetry grids, m for small maps.
double gUnitM = 1000;
std::string gUnit = "km";
std::string km(double m) {
  if (std::isnan(m)) return "—";
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", m / gUnitM);
  return b;
}
std::string pct(double x) {
  if (std::isnan(x)) return "—";
  char b[32];
  std::snprintf(b, sizeof b, "%+.2f %%", 100 * x);
  return b;
}
std::string ms(double s) {
  if (std::isnan(s)) return "—";
  char b[32];
  std::snprintf(b, sizeof b, s < 0.01 ? "%.2f" : "%.1f", 1000 * s);
  return b;
}
std::string lengthCell(const Stats& s) {
  if (s.n == 0) return "—";
  if (s.min == s.max) return km(s.mean);
  return km(s.mean) + " (" + km(s.min) + " – " + km(s.max) + ")";
}

struct Summary {
  std::string name, unit = "km";
  bool paperLattice = true;
  double unitM = 1000;
  bool blocked = false;
  double straight = 0, bestOmpl1s = NAN, iacoRefinedMean = NAN, iacoRefinedMax = NAN;
  double iacoTotalMedian = NAN, iacoTotalMax = NAN, graphTime = NAN, iacoCpuMedian = NAN;
  double bestOmplEqual = NAN, equalBudget = NAN;
  int omplEqualFound = 0, omplEqualTries = 0;
  /// colony.fitness: the refined exact lattice optimum (exact DP, then refinePath) beside the
  /// refined colony paths per seed under the lattice and the refined fitness, and their times.
  double dpRefined = NAN, dpTime = NAN;
  std::vector<double> refinedBy[2][2];  // [IACO, ACO][lattice, refined fitness]: refined lengths
  double timeBy[2][2] = {{NAN, NAN}, {NAN, NAN}};  // median request time [s]
};

/// One scenario: iaco3d's three lattice planners (raw and refined) and OMPL's three peers on the
/// same map, validity rule, start and goal; OMPL samples the box lo .. hi.
template <class Map>
void runScenario(const Scenario& sc, const Map& map, const Lattice& lattice, const Vec3& lo,
                 const Vec3& hi, int seeds, double budget, std::vector<Summary>& summaries) {
  const Vec3 s = lattice.position(sc.start), g = lattice.position(sc.goal);
  RequestOptions base;
  base.planner.search.threads = 1;  // one core, as OMPL's planners use
  Summary sum;
  sum.name = sc.name;
  sum.unitM = gUnitM;
  sum.paperLattice = (lattice.shape() == Index3(21, 21, 11)).all();
  sum.unit = gUnit;
  sum.straight = (g - s).norm();
  sum.blocked = !map.isSegmentFree(s, g);
  std::vector<Row> rows;
  for (Algorithm alg : {Algorithm::kOptimal, Algorithm::kIaco, Algorithm::kAco}) {
    Row row;
    row.method = alg == Algorithm::kOptimal ? "iaco3d exact lattice optimum"
                 : alg == Algorithm::kIaco  ? "iaco3d IACO (defaults: 10 ants, 100 iterations)"
                                            : "iaco3d ACO (defaults: 10 ants, 100 iterations)";
    const int n = alg == Algorithm::kOptimal ? 1 : seeds;
    for (int k = 0; k < n; ++k) {
      RequestOptions run = base;
      run.planner.algorithm = alg;
      run.planner.colony.seed = std::uint64_t(k + 1);
      const PlanOutcome o = timedRequest(map, lattice, sc.start, sc.goal, run, row);
      if (!std::isnan(sum.graphTime)) continue;
      sum.graphTime = o.graph.build_time_s;
      if (o.status == RequestStatus::kNoPath) break;
    }
    if (alg == Algorithm::kOptimal && !row.refined.empty()) {
      sum.dpRefined = row.refined[0];
      sum.dpTime = median(row.time_s);
    }
    if (alg != Algorithm::kOptimal) {
      sum.refinedBy[alg == Algorithm::kAco][0] = row.refined;
      sum.timeBy[alg == Algorithm::kAco][0] = median(row.time_s);
    }
    if (alg == Algorithm::kIaco) {
      const Stats L = stats(row.refined);
      sum.iacoRefinedMean = L.mean;
      sum.iacoRefinedMax = L.max;
      sum.iacoTotalMedian = median(row.time_s);
      sum.iacoTotalMax = stats(row.time_s).max;
      sum.iacoCpuMedian = median(row.cpu_s);
    }
    rows.push_back(row);
  }
  const Index3 shape = lattice.shape();
  std::printf(
      "### %s\n\n%s; start %s → goal %s (lattice %d×%d×%d, %s), straight line %s %s, %s. "
      "Lengths in %s. Graph build %s ms (inside every request's time below).\n\n",
      sc.name.c_str(), sc.note.c_str(), detail::str(sc.start).c_str(), detail::str(sc.goal).c_str(),
      shape[0], shape[1], shape[2], sc.file.substr(sc.file.rfind('/') + 1).c_str(),
      km(sum.straight).c_str(), gUnit.c_str(), sum.blocked ? "**blocked**" : "free", gUnit.c_str(),
      ms(sum.graphTime).c_str());
  if (rows[0].raw.empty()) {
    std::printf("No lattice path: skipped.\n\n");
    return;
  }
  // The colonies with colony.fitness = refined (issue 12 item 6): scored by refined length.
  for (Algorithm alg : {Algorithm::kIaco, Algorithm::kAco}) {
    Row row;
    row.method = std::string("iaco3d ") + (alg == Algorithm::kIaco ? "IACO" : "ACO") +
                 ", fitness refined (otherwise defaults)";
    for (int k = 0; k < seeds; ++k) {
      RequestOptions run = base;
      run.planner.algorithm = alg;
      run.planner.colony.fitness = Fitness::kRefined;
      run.planner.colony.seed = std::uint64_t(k + 1);
      timedRequest(map, lattice, sc.start, sc.goal, run, row);
    }
    sum.refinedBy[alg == Algorithm::kAco][1] = row.refined;
    sum.timeBy[alg == Algorithm::kAco][1] = median(row.time_s);
    rows.push_back(row);
  }
  // What the vehicle limits cost: IACO with a 10 deg pitch limit (the request derives the
  // vertical window from it) and 100 m turns (not part of the verdicts: OMPL runs without limits).
  {
    RequestOptions lim = base;
    lim.refine.max_pitch_deg = 10;
    lim.refine.min_turn_radius_m = 100;
    Row row;
    std::string window = "—";
    for (int k = 0; k < seeds; ++k) {
      lim.planner.colony.seed = std::uint64_t(k + 1);
      const PlanOutcome o = timedRequest(map, lattice, sc.start, sc.goal, lim, row);
      window = detail::str(o.search.window_vertical);
    }
    row.method = "iaco3d IACO, limits: pitch 10° (window_vertical " + window + "), turns ≥ 100 m";
    rows.push_back(row);
  }
  // OMPL with the full budget, then with iaco3d's time (IACO + refinement + graph build).
  const double equal = sum.iacoTotalMedian;  // the request time includes the graph build
  sum.equalBudget = equal;
  for (int pass = 0; pass < 2; ++pass) {
    const double b = pass == 0 ? budget : equal;
    for (Peer p : {Peer::kRrtStar, Peer::kBitStar, Peer::kRrtConnect}) {
      Row row;
      row.method = std::string(peerName(p)) + ", " + ms(b) + " ms budget";
      for (int k = 0; k < seeds; ++k) {
        double t = 0;
        const double L = runOmpl(map, lo, hi, s, g, p, b, t);
        ++row.tries;
        if (std::isnan(L)) continue;
        row.raw.push_back(L);
        row.time_s.push_back(t);
        if (pass == 0)
          sum.bestOmpl1s = std::isnan(sum.bestOmpl1s) ? L : std::min(sum.bestOmpl1s, L);
        else
          sum.bestOmplEqual = std::isnan(sum.bestOmplEqual) ? L : std::min(sum.bestOmplEqual, L);
      }
      if (pass == 1) {
        sum.omplEqualFound += int(row.raw.size());
        sum.omplEqualTries += row.tries;
      }
      rows.push_back(row);
    }
  }
  std::printf(
      "| method | found | raw length | refined length | gap to straight | time [ms], "
      "median | of which refinement [ms] |\n|---|---|---|---|---|---|---|\n");
  std::printf("| straight line (lower bound%s) | — | %s | — | — | — | — |\n",
              sum.blocked ? ", not a valid path here" : ", valid here", km(sum.straight).c_str());
  for (const Row& r : rows) {
    const Stats raw = stats(r.raw), ref = stats(r.refined);
    const double best = ref.n ? ref.mean : raw.mean;
    std::printf("| %s | %d/%d | %s | %s | %s | %s | %s |\n", r.method.c_str(), raw.n, r.tries,
                lengthCell(raw).c_str(), lengthCell(ref).c_str(),
                pct(best / sum.straight - 1).c_str(), ms(median(r.time_s)).c_str(),
                r.refine_s.empty() ? "—" : ms(median(r.refine_s)).c_str());
  }
  std::printf("\n");
  summaries.push_back(sum);
}

/// Seeds whose refined length is below `ref` by more than 0.005 % (a real gain, not rounding).
int seedsBelow(const std::vector<double>& v, double ref) {
  int n = 0;
  for (double x : v) n += x < ref * (1 - 5e-5);
  return n;
}

/// colony.fitness = refined against exact-DP-then-refine (issue 12 item 6), per scenario and
/// over all: how often (seeds) and by how much the refined colony path is shorter.
void printFitness(const std::vector<Summary>& summaries) {
  std::printf("## Refined fitness against exact-DP-then-refine\n\n");
  std::printf(
      "`colony.fitness = refined` scores each iteration's 3 shortest distinct ant paths by the "
      "length of their refined path (`refinePath`, the request's options) instead of their "
      "lattice length. *DP then refine* is the exact lattice optimum refined. Per colony: the "
      "refined length, mean (min – max) over the seeds, against DP then refine; *beats* counts "
      "the seeds more than 0.005 %% shorter than DP then refine, *loses* those more than "
      "0.005 %% longer. Times are the median whole request (graph, optimum, colony, "
      "refinement).\n\n");
  std::printf(
      "| scenario | DP then refine | colony | fitness lattice: vs DP, mean (best – worst) | beats "
      "/ "
      "loses | fitness refined: vs DP, mean (best – worst) | beats / loses | request [ms] "
      "lattice → refined |\n|---|---|---|---|---|---|---|---|\n");
  int beats[2][2] = {}, loses[2][2] = {}, runs[2][2] = {};
  double sumGap[2][2] = {}, bestGap[2][2] = {};
  for (const Summary& s : summaries) {
    if (std::isnan(s.dpRefined)) continue;
    gUnitM = s.unitM;
    for (int c = 0; c < 2; ++c) {
      std::string cells[2];
      for (int f = 0; f < 2; ++f) {
        const std::vector<double>& v = s.refinedBy[c][f];
        const Stats st = stats(v);
        const int b = seedsBelow(v, s.dpRefined);
        int l = 0;
        for (double x : v) l += x > s.dpRefined * (1 + 5e-5);
        beats[c][f] += b, loses[c][f] += l, runs[c][f] += int(v.size());
        for (double x : v) {
          sumGap[c][f] += x / s.dpRefined - 1;
          bestGap[c][f] = std::min(bestGap[c][f], x / s.dpRefined - 1);
        }
        cells[f] = pct(st.mean / s.dpRefined - 1) + " (" + pct(st.min / s.dpRefined - 1) + " – " +
                   pct(st.max / s.dpRefined - 1) + ") | " + std::to_string(b) + "/" +
                   std::to_string(st.n) + " / " + std::to_string(l) + "/" + std::to_string(st.n);
      }
      std::printf("| %s | %s %s | %s | %s | %s | %s → %s |\n", c == 0 ? s.name.c_str() : "",
                  c == 0 ? km(s.dpRefined).c_str() : "", c == 0 ? s.unit.c_str() : "",
                  c == 0 ? "IACO" : "ACO", cells[0].c_str(), cells[1].c_str(),
                  ms(s.timeBy[c][0]).c_str(), ms(s.timeBy[c][1]).c_str());
    }
  }
  std::printf(
      "\n| colony | fitness | runs | beat DP then refine | lost to it | mean vs DP | best vs "
      "DP |\n|---|---|---|---|---|---|---|\n");
  for (int c = 0; c < 2; ++c)
    for (int f = 0; f < 2; ++f)
      std::printf("| %s | %s | %d | %d | %d | %s | %s |\n", c == 0 ? "IACO" : "ACO",
                  f == 0 ? "lattice" : "refined", runs[c][f], beats[c][f], loses[c][f],
                  pct(runs[c][f] ? sumGap[c][f] / runs[c][f] : NAN).c_str(),
                  pct(bestGap[c][f]).c_str());
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  int seeds = 5;
  double budget = 1.0;
  std::string data = std::string(IACO3D_SOURCE_DIR) + "/data";
  if (!bench::parsePeerFlags(argc, argv, seeds, budget, [&](const std::string& k, const char* v) {
        if (k != "--data") return false;
        data = v;
        return true;
      })) {
    std::fprintf(stderr, "usage: iaco3d_peers [--seeds N] [--budget S] [--data DIR]\n");
    return 2;
  }
  if (!bench::peerFlagsValid("iaco3d_peers", seeds, budget)) return 2;
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  ompl::RNG::setSeed(1);  // OMPL's seed can be set once per process: runs follow from it

  const std::vector<Scenario> scenarios = bench::paperScenarios(data);

  std::vector<Summary> summaries;
  std::printf("## Results per scenario\n\n");
  std::printf(
      "Lengths in km: mean (min – max) over the seeds. *raw* is the lattice path, *refined* the "
      "same path after `refinePath` (default options: taut shortcuts, no vehicle limits). Time "
      "is the median per run in ms: for iaco3d the planner plus the refinement (the graph build, "
      "shared by all three, is listed per scenario), for OMPL the whole `solve` (+ simplification "
      "for RRT-Connect). *gap* is the refined (or OMPL) length against the straight line. The "
      "equal-time OMPL rows get the median IACO + refinement + graph-build time as budget.\n\n");
  for (const Scenario& sc : scenarios) {
    BathymetryOptions bo;
    bo.min_depth = sc.min_depth;
    bo.clearance = sc.clearance;
    const BathymetryMap map(readEsriAscii(sc.file), bo);
    const Lattice lattice = Lattice::fromMap(map, map.defaultGeometry(11));
    const BathymetryGrid& grid = map.grid();
    runScenario(sc, map, lattice, Vec3(grid.xll, grid.yll, grid.minElevation()),
                Vec3(grid.xmax(), grid.ymax(), -map.options().min_depth), seeds, budget, summaries);
  }
#ifdef IACO3D_HAVE_OCTOMAP
  {
    // The OctoMap example of data/ (docs/octomap.md): walls with a 1 m gap and an overhang.
    const std::string file = data + "/octomap_gap_and_overhang.bt";
    const OctomapMap map(readOcTree(file));  // (OctoMap reports the read on stderr)
    const Lattice lattice = map.lattice(map.defaultGeometry());
    Scenario sc{
        "OctoMap gap and overhang",
        file,
        "OctoMap tree: a wall with a 1 m gap, an overhang; unknown space counts as occupied",
        0,
        0,
        Index3(),
        Index3()};
    sc.start = snapToLattice(lattice, map, Vec3(0.5, 6.5, 3.5), "start");
    sc.goal = snapToLattice(lattice, map, Vec3(40.5, 6.5, 6.5), "goal");
    gUnitM = 1;
    gUnit = "m";
    runScenario(sc, map, lattice, map.bounds().min, map.bounds().max, seeds, budget, summaries);
    gUnitM = 1000;
    gUnit = "km";
  }
#endif

  std::printf("## Targets\n\n");
  std::printf(
      "| scenario | straight line | best OMPL in %s s | refined IACO mean (worst) | vs best "
      "OMPL mean (worst) | within 1 %%? | IACO + refine [ms] wall median (worst) | CPU median | < "
      "10 ms (CPU)? | "
      "+ graph build [ms] | OMPL at equal time: best (found) | IACO (worst seed) ahead at "
      "equal time? |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n",
      detail::str(budget).c_str());
  for (const Summary& s : summaries) {
    gUnitM = s.unitM;
    const double gapMean = s.iacoRefinedMean / s.bestOmpl1s - 1,
                 gapWorst = s.iacoRefinedMax / s.bestOmpl1s - 1;
    const bool within = gapWorst <= 0.01;
    const bool fast = s.iacoCpuMedian < 0.010;
    std::string ahead = "—";
    if (s.blocked) {
      const double d = s.iacoRefinedMax - s.bestOmplEqual;
      char b[96];
      if (std::isnan(s.bestOmplEqual))
        std::snprintf(b, sizeof b, "yes (OMPL found none)");
      else if (d < 0)
        std::snprintf(b, sizeof b, "yes, by %.2f m (%.3f %%)", -d, -100 * d / s.bestOmplEqual);
      else if (d == 0)
        std::snprintf(b, sizeof b, "**tie**");
      else
        std::snprintf(b, sizeof b, "**no**, behind by %.2f m (%+.3f %%)", d,
                      100 * d / s.bestOmplEqual);
      ahead = b;
    }
    std::printf(
        "| %s | %s | %s %s | %s (%s) %s | %s (%s) | %s | %s (%s) | %s | %s | %s | %s %s (%d/%d) "
        "| %s |\n",
        s.name.c_str(), s.blocked ? "blocked" : "free", km(s.bestOmpl1s).c_str(), s.unit.c_str(),
        km(s.iacoRefinedMean).c_str(), km(s.iacoRefinedMax).c_str(), s.unit.c_str(),
        pct(gapMean).c_str(), pct(gapWorst).c_str(), within ? "yes" : "**no**",
        ms(s.iacoTotalMedian).c_str(), ms(s.iacoTotalMax).c_str(), ms(s.iacoCpuMedian).c_str(),
        !s.paperLattice ? "(not the paper's lattice)"
        : fast          ? "yes"
                        : "**no**",
        ms(s.iacoTotalMedian + s.graphTime).c_str(), km(s.bestOmplEqual).c_str(), s.unit.c_str(),
        s.omplEqualFound, s.omplEqualTries, ahead.c_str());
  }
  std::printf("\n");
  printFitness(summaries);
  return 0;
}
