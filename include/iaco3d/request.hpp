// iaco3d — one planning request, every stage, one outcome: the pipeline that the CLI, the ROS
// node and the benchmarks share (OMPL's SimpleSetup, MoveIt's PlanningPipeline). The front ends
// only build a PlanRequest and format the PlanOutcome.
//
//   snap start and goal -> vehicle limits set the vertical window -> search graph (edge checks,
//   pruning, S) -> exact optimum (and the corridors' backward labels beside it) -> colony runs
//   (in parallel, one seed each; each stops at the optimum's length) -> the corridors, then the
//   refinement and vehicle limits of every run and corridor in parallel -> status
//
// Errors: bad options throw InvalidInput (tier 1: configuration, checked before any work); a bad
// start or goal, no path, limits that cannot be met, a timeout or a cancellation are a
// RequestStatus in the outcome (tier 3), because a vehicle sends them at run time.
#pragma once

#include <atomic>
#include <exception>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "iaco3d/core/parallel.hpp"
#include "iaco3d/core/termination.hpp"
#include "iaco3d/maps/currents.hpp"
#include "iaco3d/planners/alternatives.hpp"
#include "iaco3d/planners/cost_model.hpp"
#include "iaco3d/planners/fitness.hpp"
#include "iaco3d/planners/plan.hpp"
#include "iaco3d/planners/route_planner.hpp"
#include "iaco3d/planners/travel_cost.hpp"
#include "iaco3d/refine/budget.hpp"
#include "iaco3d/refine/ends.hpp"
#include "iaco3d/refine/refine.hpp"
#include "iaco3d/refine/validate.hpp"

namespace iaco3d {

/// One end of a request: a world position [m] or a lattice index. A position in free water is the
/// delivered path's exact end, joined to the nearest lattice node that a free segment within the
/// pitch limit reaches, within `tolerance_m` (0: one lattice cell diagonal); a position that is
/// not free snaps to the nearest feasible node within `tolerance_m` (0: none). See refine/ends.hpp.
struct Endpoint {
  std::optional<Vec3> position;
  std::optional<Index3> index;
  double tolerance_m = 0;

  static Endpoint at(const Vec3& p, double tolerance_m = 0) {
    return {p, std::nullopt, tolerance_m};
  }
  static Endpoint node(const Index3& n) { return {std::nullopt, n, 0}; }
};

/// What to plan: the ends, and how many independent colonies to run (seeds colony.seed,
/// colony.seed + 1, ...; the optimum runs once).
struct PlanRequest {
  Endpoint start, goal;
  int runs = 1;
  /// Issue 21: the ocean currents the vehicle plans through, in the map's frame and CRS (null:
  /// still water). With a field, RequestOptions::vehicle's objective applies (auto: time).
  /// (Initialised, so that `PlanRequest{start, goal, runs}` means still water without a warning.)
  std::shared_ptr<const GridCurrents> currents = nullptr;
};

/// Every option of a request: the planners' and the refinement's (vehicle limits).
struct RequestOptions {
  PlannerOptions planner;
  RefineOptions refine;
  VehicleOptions vehicle;  ///< issue 21: speed through the water and the objective

  /// Throws InvalidInput naming the first option out of range.
  void validate() const {
    planner.validate();
    RefineOptions r = refine;
    r.validate();
    VehicleOptions v = vehicle;
    v.validate();
  }
};

enum class RequestStatus : std::uint8_t {
  kSuccess = 0,        ///< a path (every run finished)
  kTimedOut = 1,       ///< time_limit_s (or the stop's deadline) ran out: the best path so far
  kCancelled = 2,      ///< the termination predicate fired (a newer request, a shutdown)
  kNoPath = 3,         ///< no lattice path joins start and goal
  kLimitsUnmet = 4,    ///< lattice paths exist, but none meets the vehicle limits
  kInvalidStart = 5,   ///< the start is outside the lattice, infeasible or not finite
  kInvalidGoal = 6,    ///< likewise the goal
  kInvalidRequest = 7  ///< start and goal cannot form a request (e.g. the same node column)
};

inline const char* toString(RequestStatus s) {
  switch (s) {
    case RequestStatus::kSuccess: return "success";
    case RequestStatus::kTimedOut: return "timed_out";
    case RequestStatus::kCancelled: return "cancelled";
    case RequestStatus::kNoPath: return "no_path";
    case RequestStatus::kLimitsUnmet: return "limits_unmet";
    case RequestStatus::kInvalidStart: return "invalid_start";
    case RequestStatus::kInvalidGoal: return "invalid_goal";
    case RequestStatus::kInvalidRequest: return "invalid_request";
  }
  return "unknown";
}

/// Which stage a request is in, for progress reports on long requests, in the order they run
/// (the exact optimum before the colonies for any thread count: issue 23 item 5; the corridors
/// of issue 23 item 3 are found inside kRefine).
enum class Stage : std::uint8_t { kGraph, kOptimum, kColony, kRefine };

inline const char* toString(Stage s) {
  switch (s) {
    case Stage::kGraph: return "search graph";
    case Stage::kOptimum: return "exact optimum";
    case Stage::kColony: return "colony";
    case Stage::kRefine: return "refinement";
  }
  return "unknown";
}

/// A progress report: the stage, and in the colony stage the run, the iteration and the best
/// length so far. Called from the planning threads, one call at a time.
struct Progress {
  Stage stage = Stage::kGraph;
  int run = 0, runs = 0;              ///< colony / refinement: this run of `runs`
  int iteration = 0, iterations = 0;  ///< colony: iteration of the cap
  double best_m = 0;                  ///< colony: best length so far [m]
  double elapsed_s = 0;               ///< since the request began
};
using ProgressCallback = std::function<void(const Progress&)>;

/// One colony run (or the optimum) and its refinement.
struct RunOutcome {
  PlanResult raw;       ///< the lattice path
  RefinedPath refined;  ///< the refined, vehicle-feasible path (status says when there is none)
  /// Issue 21: the delivered path through the current (travel time, energy, per-point ETA,
  /// crab angle, water and ground speed); null without a current field or a delivered path.
  std::shared_ptr<const PathMotion> motion;
  /// Issue 23 (the best side of every obstacle): −1 when `refined` is this run's own lattice path
  /// refined; k when it is PlanOutcome::corridors[k]'s refinement, valid and shorter than it.
  int corridor = -1;
};

/// The search graph's figures.
struct GraphSummary {
  Axis axis = Axis::kX;
  int sign = 1;
  long long live_nodes = 0, edges = 0;
  double build_time_s = 0;
};

/// Everything a request produced.
struct PlanOutcome {
  RequestStatus status = RequestStatus::kNoPath;
  std::string message;                                   ///< why, for every status but success
  Index3 start = Index3::Zero(), goal = Index3::Zero();  ///< the lattice nodes used
  EndJoin start_join, goal_join;  ///< issue 23: how the delivered path reaches the requested ends
  SearchOptions search;           ///< the search options used (the pitch window applied)
  GraphSummary graph;
  PlanResult optimum;            ///< the exact optimum on the same graph
  std::vector<RunOutcome> runs;  ///< one per run begun, seeds in order
  /// Issue 23: the best lattice paths through the graph's other corridors (other sides of the
  /// obstacles, planners/alternatives.hpp) and their refinements; a run delivers one of them
  /// (RunOutcome::corridor) when it refines shorter than the run's own path.
  std::vector<RunOutcome> corridors;
  /// Runs never begun because the time limit (or the stop predicate) ended first: a request runs
  /// at most its budget whatever `runs` is (issue 25); runs.size() + runs_skipped = the runs asked.
  int runs_skipped = 0;
  std::string limits_message;   ///< why the vehicle limits rule a path out ("" when they do not)
  bool vehicle_limits = false;  ///< pitch or turning-radius limits were active
  double time_s = 0;            ///< the whole request [s]
  /// Set when the single axis-aligned plane lattice could not join start and goal and the request
  /// was planned along the global route (issue 9): the A* route, the legs, the chained optimum.
  /// `optimum` and `runs` then hold the chained paths (positions only, no lattice indices).
  std::optional<RouteSummary> route;
  /// Issue 21: with a current field, the objective's exact optimum and the shortest lattice path
  /// through it (PlanRequest::currents); nullopt in still water.
  std::optional<CurrentsOutcome> currents;
  /// Issue 21: planned on a current's objective: only a refined path (one the vehicle can hold)
  /// is delivered, never the raw lattice path in its place.
  bool holds_track = false;

  /// True when some run delivers a path (see deliveredPath).
  explicit operator bool() const { return best() != nullptr; }

  /// The path a vehicle gets from a run: the refined path when the refinement succeeded; the raw
  /// lattice path when it failed and no vehicle limit is active; nothing otherwise.
  const std::vector<Vec3>* deliveredPath(const RunOutcome& r) const {
    if (r.refined) return &r.refined.positions;
    if (!vehicle_limits && !holds_track && r.raw) return &r.raw.positions;
    return nullptr;
  }
  /// The run whose delivered path is shortest (nullptr when none delivers one); through a current,
  /// the one of least objective (issue 21: time or energy).
  const RunOutcome* best() const {
    const RunOutcome* b = nullptr;
    double bestLen = kInf;
    for (const RunOutcome& r : runs) {
      const std::vector<Vec3>* p = deliveredPath(r);
      if (!p) continue;
      const double len = holds_track && r.motion ? r.motion->value : polylineLength(*p);
      if (len < bestLen) bestLen = len, b = &r;
    }
    return b;
  }
};

namespace detail {

/// The lattice node of one endpoint; throws InvalidInput naming `what`, the value and the reason.
template <class Map>
Index3 resolveEndpoint(const Lattice& lattice, const Map& map, const Endpoint& e,
                       double maxPitchDeg, const char* what, EndJoin& join) {
  if (e.index) {
    const Index3 n = *e.index;
    if (!lattice.contains(n))
      throw InvalidInput(std::string(what) + " index " + str(n) + " is outside the lattice " +
                         str(lattice.shape()));
    if (!lattice.feasible(n))
      throw InvalidInput(std::string(what) + " index " + str(n) + " at " +
                         str(lattice.position(n)) +
                         " is infeasible: " + map.whyNotFree(lattice.position(n)));
    join = EndJoin{false, lattice.position(n), lattice.position(n), true, 0, ""};
    return n;
  }
  if (!e.position) throw InvalidInput(std::string(what) + " is missing: give a position or index");
  if (!(e.tolerance_m >= 0) || !std::isfinite(e.tolerance_m))
    throw InvalidInput(std::string(what) + " tolerance = " + str(e.tolerance_m) +
                       " m: allowed a finite distance >= 0");
  // issue 23: the exact end and its join (refine/ends.hpp).
  return resolvePositionEnd(lattice, map, *e.position, e.tolerance_m, maxPitchDeg, what, join);
}

/// Elapsed seconds since t0.
inline double secondsSince(Termination::Clock::time_point t0) {
  return std::chrono::duration<double>(Termination::Clock::now() - t0).count();
}

/// A status from how a stage stopped.
inline RequestStatus statusOf(Status s) {
  switch (s) {
    case Status::kSuccess: return RequestStatus::kSuccess;
    case Status::kTimedOut: return RequestStatus::kTimedOut;
    case Status::kCancelled: return RequestStatus::kCancelled;
    case Status::kNoPath: break;
  }
  return RequestStatus::kNoPath;
}

/// The whole request's status from its runs: the worst stop of any run or its refinement
/// (cancelled before timed out before success; `skipped`: why runs were never begun, see
/// skipUnbegunRuns), then whether any run delivers a path within the vehicle limits.
inline void settleStatus(PlanOutcome& o, RequestStatus skipped = RequestStatus::kSuccess) {
  RequestStatus stop = skipped;
  for (const RunOutcome& r : o.runs)
    for (Status st : {r.raw.status, r.refined.status}) {
      const RequestStatus s = statusOf(st);
      if (s == RequestStatus::kCancelled) stop = s;
      if (s == RequestStatus::kTimedOut && stop == RequestStatus::kSuccess) stop = s;
    }
  o.status = stop;
  if (stop == RequestStatus::kCancelled) o.message = "superseded by a newer request";
  if (o) return;
  if (stop != RequestStatus::kSuccess) {
    if (stop == RequestStatus::kTimedOut) o.message = "the time limit ran out before any path";
    return;
  }
  o.status = RequestStatus::kLimitsUnmet;
  for (const RunOutcome& r : o.runs)
    if (!r.refined && !r.refined.message.empty()) o.message = r.refined.message;
  o.message = "no path meets the vehicle limits: " + o.message;
  if (!o.limits_message.empty())
    o.message += " (on the plane lattice, vehicle limits cannot be met: " + o.limits_message + ")";
}

}  // namespace detail

namespace detail {

/// Reports progress, one call at a time, with the time since the request began.
class ProgressReporter {
 public:
  ProgressReporter(const ProgressCallback& cb, Termination::Clock::time_point t0)
      : cb_(cb), t0_(t0) {}
  void operator()(Progress p) {
    if (!cb_) return;
    p.elapsed_s = secondsSince(t0_);
    std::lock_guard<std::mutex> lk(mutex_);
    cb_(p);
  }

 private:
  const ProgressCallback& cb_;
  Termination::Clock::time_point t0_;
  std::mutex mutex_;
};

/// Stage 1: the lattice nodes of start and goal; false (status and message set) when one is bad.
template <class Map>
bool resolveEnds(const Map& map, const Lattice& lattice, const PlanRequest& request,
                 const RefineOptions& refine, PlanOutcome& o) {
  try {
    o.start =
        resolveEndpoint(lattice, map, request.start, refine.max_pitch_deg, "start", o.start_join);
  } catch (const InvalidInput& e) {
    o.status = RequestStatus::kInvalidStart, o.message = e.what();
    return false;
  }
  try {
    o.goal = resolveEndpoint(lattice, map, request.goal, refine.max_pitch_deg, "goal", o.goal_join);
  } catch (const InvalidInput& e) {
    o.status = RequestStatus::kInvalidGoal, o.message = e.what();
    return false;
  }
  return true;
}

/// Why the graph joins no start to goal: the move window, or the pitch limit behind it.
inline void explainNoPath(const Lattice& lattice, const RefineOptions& refine, PlanOutcome& o) {
  if (refine.limitsPitch())
    o.limits_message = pitchConflict(lattice.geometry(), o.start, o.goal, o.search.window_vertical,
                                     refine.max_pitch_deg);
  o.status = RequestStatus::kNoPath;
  o.message = "no lattice path joins start node " + str(o.start) + " and goal node " + str(o.goal) +
              " under the move window (window_lateral " + str(o.search.window_lateral) +
              ", window_vertical " + str(o.search.window_vertical) + ")";
  if (!o.limits_message.empty()) o.message = "vehicle limits cannot be met: " + o.limits_message;
}

/// The threads each of `runs` concurrent runs may use inside its colony, so that the runs and
/// their ants together use `threads` (0: every core) and never more.
inline int threadsPerRun(int threads, int runs) {
  const int t = resolveThreads(threads);
  return std::max(1, t / std::max(1, std::min(runs, t)));
}

/// Issue 25: `time_limit_s` bounds the whole request whatever `runs` is. Each run asks first: a
/// run not begun when the budget (or the stop predicate) has ended is never begun (`begun[r]`
/// stays 0), so 100,000 runs under a 3 s limit take 3 s, not one colony set-up per run. The
/// optimum (algorithm optimal) is always begun: it is computed before the runs anyway.
inline bool beginRun(const Termination& until, std::vector<unsigned char>& begun, std::size_t r,
                     bool always = false) {
  if (!always && until()) return false;
  begun[r] = 1;
  return true;
}

/// Drops the runs never begun from o.runs (their storage is the RunOutcome itself, 256 bytes,
/// reserved for at most the 100,000 runs a request may ask), counts them in o.runs_skipped and
/// returns why they were skipped, for settleStatus: timed out, cancelled, or success (none).
inline RequestStatus skipUnbegunRuns(PlanOutcome& o, const std::vector<unsigned char>& begun,
                                     const Termination& until) {
  std::size_t kept = 0;
  for (std::size_t r = 0; r < o.runs.size(); ++r)
    if (begun[r]) {
      if (kept != r) o.runs[kept] = std::move(o.runs[r]);
      ++kept;
    }
  o.runs_skipped = int(o.runs.size() - kept);
  o.runs.resize(kept);
  o.runs.shrink_to_fit();
  if (o.runs_skipped == 0) return RequestStatus::kSuccess;
  return until.expired() ? RequestStatus::kTimedOut : RequestStatus::kCancelled;
}

/// Stages 3–4 on the single plane lattice: the search graph's exact optimum, and per run a colony
/// on the graph (a "per-run planner": runStages runs it or RouteRuns the same way).
template <class Map>
class LatticeRuns {
 public:
  LatticeRuns(const Map& map, const SearchGraph& graph, const RefineOptions& refine,
              const RequestCost& cost, CurrentsOutcome* currents)
      : map_(map), graph_(graph), refine_(refine), cost_(cost), currents_(currents) {}
  /// The exact optimum, computed before the colonies (issue 23 item 5: they stop at its length).
  /// In still water (or by length) it is read from the corridors' labels (issue 23 item 3), whose
  /// backward sweep runs beside the optimum's forward one on a second thread (issue 22); the
  /// labels stay for corridors() (24 bytes per live node, until releaseLabels()).
  PlanResult optimum(const Termination& until, int threads) {
    if (cost_.onObjective()) {  // issue 21
      PlanResult r = planCostOptimum(graph_, cost_, until, *currents_);
      // the colonies stop at it where it is exact: steady fields, and arrival times (FIFO)
      const TravelCost<GridCurrents>& t = cost_.travel();
      if (r && currents_->optimum.feasible &&
          (t.field().steady() || t.objective() == Objective::kTime))
        objectiveOptimum_ =
            currents_->optimum.value * stillWaterMetresPerUnit(t.options(), t.objective());
      return r;
    }
    const auto t0 = Termination::Clock::now();
    PlanResult r;
    r.graph_time_s = graph_.buildTime();
    if (!graphReady(graph_, r)) return r;
    labels_.emplace();
    const SweepsDone done = viaLabels(graph_, until, *labels_, threads);
    if (!done.forward) {
      optimumStopped(until, r);
      labels_.reset();
      return r;
    }
    r = optimumFromLabels(graph_, *labels_);
    if (!done.backward) labels_.reset();  // stopped: no corridors
    r.time_s = secondsSince(t0);
    optimumLength_ = r.length_m;
    return r;
  }
  /// Issue 23: the best lattice path of each distinct corridor, by length, from the labels of
  /// optimum() (none when it did not finish them).
  std::vector<PlanResult> corridors(const std::vector<std::vector<Index3>>& known,
                                    const Termination& until, int threads) const {
    if (!labels_) return {};
    return corridorPathsFrom(graph_, *labels_, known, until, threads);
  }
  void releaseLabels() { labels_.reset(); }
  /// A colony run; by length it knows the exact optimum's length and stops there (issue 23 item
  /// 5, ColonyOptions::stop_at_optimum).
  PlanResult run(const PlannerOptions& one, const Termination& until,
                 const IterationCallback& onIteration) const {
    if (cost_.onObjective()) {  // issue 21: the ants' fitness and deposits on the objective
      PlannerOptions known = onObjective(one);
      known.colony.known_optimum_m = objectiveOptimum_;  // in the fitness's still-water metres
      known.colony.known_optimum_is_fitness = true;
      return plan(graph_, known, until, onIteration, travelFitness(graph_, cost_.travel()));
    }
    PlannerOptions known = one;
    known.colony.known_optimum_m = optimumLength_;
    return plan(graph_, known, until, onIteration,
                colonyFitness(map_, graph_, one.colony, refine_, until));
  }

 private:
  const Map& map_;
  const SearchGraph& graph_;
  const RefineOptions& refine_;
  const RequestCost& cost_;
  CurrentsOutcome* currents_;
  std::optional<ViaLabels> labels_;
  double optimumLength_ = 0;     // 0: unknown (the colonies run every iteration)
  double objectiveOptimum_ = 0;  // issue 21: the same on the objective, as travelFitness scores
};

/// Stages 3–4 along the global route (issue 9), laid out once (RoutePlan): the exact optimum
/// over the chained legs (issue 21: on a current's objective, each leg's optimum on it), and per
/// run the legs planned with the run's seed.
template <class Map>
class RouteRuns {
 public:
  explicit RouteRuns(const RoutePlan<Map>& route) : route_(route) {}
  PlanResult optimum(const Termination& until, int) const {
    PlannerOptions dp;
    dp.algorithm = Algorithm::kOptimal;
    return asPlanResult(route_.run(dp, until));
  }
  /// Along a route the legs are planned one by one: no corridors are compared (yet), and the
  /// legs' colonies know no optimum of their own (they run every iteration).
  std::vector<PlanResult> corridors(const std::vector<std::vector<Index3>>&, const Termination&,
                                    int) const {
    return {};
  }
  void releaseLabels() {}
  PlanResult run(const PlannerOptions& one, const Termination& until,
                 const IterationCallback& onIteration) const {
    PlanResult r = asPlanResult(route_.run(one, until, onIteration));
    r.seed = one.colony.seed;
    return r;
  }

 private:
  const RoutePlan<Map>& route_;
};

/// The refinement of one run's lattice path (refineRun; issue 21: the route on the objective),
/// on the objective with `threads` for its links (the same path for any count).
template <class Map>
void refineRunPath(const Map& map, const RequestOptions& options, const RequestCost& cost,
                   const Termination& until, const PlanOutcome& o, RunOutcome& run, int threads) {
  // issue 23: the requested ends are the refinement's fixed first and last points.
  const std::vector<Vec3> joined = joinEnds(run.raw.positions, o.start_join, o.goal_join);
  run.refined = cost.onObjective()  // issue 21: the refinement minimises the objective
                    ? refineOnCost(map, joined, options.refine, cost.travel(), until, threads)
                    : refinePath(map, joined, options.refine, until);
  // A stopped refinement keeps its best valid path so far, which may lack its arcs: under
  // vehicle limits a path the validator refuses is not delivered (found by fuzz_request).
  if (run.refined && run.refined.status != Status::kSuccess && options.refine.limitsVehicle())
    if (const std::string why =
            whyPathIsInvalid(map, run.refined.positions, PathLimits::of(options.refine));
        !why.empty()) {
      run.refined.positions.clear();
      run.refined.length_m = kInf;
      run.refined.message += "; not delivered: " + why;
    }
}

/// Stage 4: the refinement of run r's path.
template <class Map>
void refineRun(const Map& map, const RequestOptions& options, const RequestCost& cost,
               const Termination& until, std::size_t r, int threads, PlanOutcome& o) {
  RunOutcome& run = o.runs[r];
  if (run.raw) refineRunPath(map, options, cost, until, o, run, threads);
}

/// Issue 21 item 3, the better of the two: the 26-connected route on the objective (`route`,
/// exact on that graph) is refined on the objective as a run's path is; every run whose
/// delivered path is slower (dearer) delivers the route's instead, and currents.planned_on says
/// "route". The runs are compared by their delivered paths, so the choice does not depend on the
/// thread count either.
template <class Map>
void offerCostRoute(const Map& map, const RequestOptions& options, const RequestCost& cost,
                    const GlobalRoute& route, const Termination& until, PlanOutcome& o) {
  CurrentsOutcome& c = *o.currents;
  c.route_expanded = route.expanded;
  c.route_raw_value = route.cost;
  if (!route) {
    c.route_message = route.message;
    return;
  }
  for (const RunOutcome& r : o.runs)  // the route is a run's own lattice path: refined already
    if (r.raw.positions == route.positions && o.deliveredPath(r)) {
      c.route = motionAlong(cost.travel(), *o.deliveredPath(r));
      c.route_message = "the route is the plane lattice path of run " + str(&r - &o.runs[0] + 1);
      return;
    }
  RunOutcome candidate{asPlanResult(route), {}, nullptr, -1};
  if (!until()) refineRunPath(map, options, cost, until, o, candidate, o.search.threads);
  if (!candidate.refined || candidate.refined.status != Status::kSuccess) {
    c.route_message = "the route's refinement did not finish: " + candidate.refined.message;
    return;
  }
  c.route = motionAlong(cost.travel(), candidate.refined.positions);
  if (!c.route.feasible) return;
  bool replaced = false;
  for (RunOutcome& r : o.runs) {
    const std::vector<Vec3>* p = o.deliveredPath(r);
    if (p && !(c.route.value < motionAlong(cost.travel(), *p).value)) continue;
    r.refined = candidate.refined, r.corridor = -1, replaced = true;
  }
  if (!replaced) return;
  c.planned_on = "route";
  if (o.status == RequestStatus::kNoPath || o.status == RequestStatus::kLimitsUnmet)
    o.status = RequestStatus::kSuccess, o.message.clear();
}

/// Issue 21 item 3: beside the plane lattice's runs, the route on the objective (findRouteOnCost
/// on the request's lattice), offered as the other candidate (offerCostRoute). It needs only the
/// lattice, the map and the cost, so with two threads or more it is searched on a thread of its
/// own from before the graph build, beside the plane lattice's stages; with one, after them. The
/// route does not depend on which, so neither does the outcome. The thread polls the deadline of
/// `until` and its own flag, not the request's stop predicate (which need not be thread safe):
/// take() raises the flag when that predicate has fired, and so does the destructor.
template <class Map>
class CostRouteSearch {
 public:
  CostRouteSearch(const Map& map, const Lattice& lattice, const RequestCost& cost,
                  const PlanOutcome& o, const Termination& until)
      : map_(&map),
        lattice_(&lattice),
        cost_(&cost),
        timed_(onTimeFor(cost)),
        start_(o.start),
        goal_(o.goal),
        search_(o.search) {
    if (resolveThreads(o.search.threads) > 1)
      beside_ = std::async(
          std::launch::async,
          [this, t = until.withStop([this] { return abandon_.load(); })] { return search(t); });
  }
  CostRouteSearch(const CostRouteSearch&) = delete;
  CostRouteSearch& operator=(const CostRouteSearch&) = delete;
  ~CostRouteSearch() {
    abandon_ = true;
    if (beside_.valid()) beside_.wait();
  }

  /// The route, or why there is none (`route_message`).
  struct Found {
    GlobalRoute route;
    std::string error;  ///< a bound of the options (max_edge_checks, route size), or the limit
  };
  Found take(const Termination& until) {
    if (beside_.valid()) {
      if (until.cancelled()) abandon_ = true;
      return beside_.get();
    }
    if (until()) return {{}, "the time limit ran out before the route on the objective"};
    return search(until);
  }

 private:
  /// Energy in a time-varying field: the route's scalar labels cannot carry the time, so the
  /// route is found on arrival times (exact for time, a heuristic for energy) and offered, refined
  /// on energy, by its energy flown at its times (docs/currents.md).
  static std::optional<TravelCost<GridCurrents>> onTimeFor(const RequestCost& cost) {
    if (!cost.travel().twoWays()) return std::nullopt;
    VehicleOptions onTime = cost.travel().options();
    onTime.objective = Objective::kTime;
    return TravelCost<GridCurrents>(cost.travel().field(), onTime);
  }
  Found search(const Termination& until) const {
    try {
      Found f{findRouteOnCost(*lattice_, *map_, start_, goal_, timed_ ? *timed_ : cost_->travel(),
                              search_.edge_check, until, search_.max_edge_checks),
              ""};
      if (timed_ && f.route) f.route.cost = motionAlong(cost_->travel(), f.route.positions).value;
      return f;
    } catch (const InvalidInput& e) {
      return {{}, e.what()};
    }
  }

  const Map* map_;
  const Lattice* lattice_;
  const RequestCost* cost_;
  std::optional<TravelCost<GridCurrents>> timed_;  // energy in a time-varying field: on the time
  Index3 start_, goal_;
  SearchOptions search_;
  std::atomic<bool> abandon_{false};
  std::future<Found> beside_;
};

/// The route on the objective offered as the other candidate, once the plane lattice's stages
/// are done.
template <class Map>
void planRouteOnCost(const Map& map, const RequestOptions& options, const RequestCost& cost,
                     CostRouteSearch<Map>& search, const Termination& until, PlanOutcome& o) {
  typename CostRouteSearch<Map>::Found found = search.take(until);
  if (!found.error.empty()) {
    o.currents->route_message = found.error;
    return;
  }
  offerCostRoute(map, options, cost, found.route, until, o);
}

/// Issue 23 item 3, the best side of every obstacle: the best lattice path of each corridor of
/// the graph (the runs' own corridors too: a run's path through a corridor may refine longer
/// than the corridor's best path), but none a run took already, in o.corridors.
template <class Runs>
void selectCorridors(const Runs& planner, const Termination& until, PlanOutcome& o) {
  if (o.runs.empty() || until()) return;
  for (PlanResult& c : planner.corridors({}, until, o.search.threads))
    if (std::none_of(o.runs.begin(), o.runs.end(),
                     [&](const RunOutcome& r) { return r.raw.positions == c.positions; }))
      o.corridors.push_back(RunOutcome{std::move(c), {}, nullptr, -1});
}

/// Issue 23 item 3: each run delivers the shortest valid refined path among its own and the
/// corridors' (RunOutcome::corridor says which). Runs and corridors do not depend on the thread
/// count, so neither does the choice.
inline void chooseSides(PlanOutcome& o) {
  for (RunOutcome& r : o.runs)
    for (std::size_t k = 0; k < o.corridors.size(); ++k) {
      const RefinedPath& c = o.corridors[k].refined;
      if (c && c.status == Status::kSuccess && c.length_m < r.refined.length_m)
        r.refined = c, r.corridor = int(k);
    }
}

/// Stage 4: the corridors (`bySides`), then the refinement of every run (polished by up to
/// kPolishPasses more refinements of itself when `bySides`, planners/alternatives.hpp) and of
/// every corridor, all in one parallel loop (issue 22: a corridor's refinement runs beside a
/// run's), each item writing only its own slot; then each run's side.
template <class Map, class Runs>
void refineStage(const Map& map, const Runs& planner, const RequestOptions& options,
                 const RequestCost& cost, const Termination& until, bool bySides, PlanOutcome& o) {
  if (bySides) selectCorridors(planner, until, o);
  const std::size_t runs = o.runs.size();
  // the threads one item may use inside (a single run's refinement takes them all)
  const int inside = threadsPerRun(o.search.threads, int(runs + o.corridors.size()));
  parallelFor(runs + o.corridors.size(), o.search.threads, [&](std::size_t i) {
    if (i >= runs) {
      RunOutcome& c = o.corridors[i - runs];
      c.refined = refineCorridor(map, c.raw, o.start_join, o.goal_join, options.refine, until);
      return;
    }
    refineRun(map, options, cost, until, i, inside, o);
    if (bySides) polishRefined(map, o.runs[i].refined, options.refine, until);
  });
  if (bySides) chooseSides(o);
}

/// Stage 3: the colonies, run r with seed colony.seed + r, in parallel (the optimum once, for
/// the optimal algorithm); run r writes only o.runs[r]. `begun[r]`: run r was begun (issue 25).
template <class Runs>
void runColonies(const Runs& planner, const PlannerEntry& entry, const PlannerOptions& po,
                 const Termination& search, int runs, ProgressReporter& report, PlanOutcome& o,
                 std::vector<unsigned char>& begun) {
  o.runs.resize(std::size_t(runs));
  begun.assign(std::size_t(runs), 0);
  parallelFor(std::size_t(runs), o.search.threads, [&](std::size_t r) {
    if (!beginRun(search, begun, r, entry.exact)) return;  // issue 25: the budget bounds the runs
    RunOutcome& run = o.runs[r];
    if (entry.exact) {
      run.raw = o.optimum;
      return;
    }
    PlannerOptions one = po;
    one.search = o.search;  // the pitch window applied
    one.colony.seed = po.colony.seed + std::uint64_t(r);
    one.search.threads = threadsPerRun(po.search.threads, runs);
    run.raw = planner.run(one, search, [&](const IterationRecord& it) {
      if (r == 0)
        report(Progress{Stage::kColony, 0, runs, it.iteration, po.colony.iterations,
                        it.best_length_m});
      return true;
    });
  });
}

/// Stages 3–4 with either per-run planner (LatticeRuns, RouteRuns): the exact optimum first
/// (issue 23 item 5: for any thread count, so every colony knows the length it may stop at),
/// then the independent runs in parallel, then their refinements and the corridors' in parallel
/// (refineStage); any thread count gives the same outcome. Then the status. `search` stops the
/// optimum and the runs, `until` the refinements (issue 23: budget.hpp's share).
template <class Map, class Runs>
void runStages(const Map& map, Runs& planner, const RequestOptions& options,
               const RequestCost& cost, const Termination& search, const Termination& until,
               int requestRuns, ProgressReporter& report, PlanOutcome& o) {
  const PlannerOptions& po = options.planner;
  const PlannerEntry& entry = plannerEntry(po.algorithm);  // the planner table
  report(Progress{Stage::kOptimum});
  o.optimum = planner.optimum(search, o.search.threads);
  const int runs = entry.seeded ? requestRuns : 1;
  std::vector<unsigned char> begun;
  runColonies(planner, entry, po, search, runs, report, o, begun);
  const RequestStatus skipped = skipUnbegunRuns(o, begun, search);
  report(Progress{Stage::kRefine, 0, runs});
  // issue 23: the best side of each obstacle, by length (through a current the refinement on the
  // objective decides instead: corridors and polish compare lengths)
  refineStage(map, planner, options, cost, until, !cost.onObjective(), o);
  planner.releaseLabels();
  settleStatus(o, skipped);
  if (o.status == RequestStatus::kTimedOut && o)
    o.message =
        "the time limit " + str(po.time_limit_s) + " s ran out: this is the best path so far";
}

/// Issue 21: along a route on the objective, the chained legs' optimum on it (o.optimum: each
/// leg's exact optimum, CurrentsOutcome::optimum its motion) and the shortest route through the
/// current; the 26-connected route on the objective itself offered beside the runs (each leg
/// lattice's paths and the route's: the better delivered, as on the plane lattice).
template <class Map>
void finishRouteOnCost(const Map& map, const RequestOptions& options, const RequestCost& cost,
                       const RouteSummary& route, const Termination& until, PlanOutcome& o) {
  o.currents = cost.outcome();
  CurrentsOutcome& c = *o.currents;
  if (o.optimum) c.optimum = motionAlong(cost.travel(), o.optimum.positions);
  if (route.shortest) c.shortest = motionAlong(cost.travel(), route.shortest.positions);
  offerCostRoute(map, options, cost, route.route, until, o);
  c.planned_on = "route";  // no plane lattice joins the ends
}

/// Plans the request along the global route (issue 9): lays out the route and its legs
/// (o.route), then stages 3–4 on them; or kNoPath with the route's diagnostic.
template <class Map>
void planAlongRoute(const Map& map, const Lattice& lattice, const RequestOptions& options,
                    const RequestCost& cost, const Termination& search, const Termination& until,
                    int requestRuns, ProgressReporter& report, PlanOutcome& o) {
  PlannerOptions po = options.planner;
  po.search = o.search;  // the pitch window applied
  std::optional<RoutePlan<Map>> built;
  try {  // issue 21: through a current the route is on the objective
    built.emplace(map, lattice, o.start, o.goal, po, search,
                  cost.hasField() ? &cost.travel() : nullptr);
  } catch (const InvalidInput& e) {  // a bound of the options (max_edge_checks, route size)
    o.status = RequestStatus::kInvalidRequest, o.message = e.what();
    return;
  }
  o.route = built->summary();
  if (!built->reachable()) {
    o.status = statusOf(built->status());
    o.message = built->message();
    if (!o.limits_message.empty())
      o.message +=
          "; the plane lattice is also ruled out by the vehicle limits: " + o.limits_message;
    return;
  }
  RouteRuns<Map> runs(*built);
  runStages(map, runs, options, cost, search, until, requestRuns, report, o);
  if (built->onCost()) finishRouteOnCost(map, options, cost, built->summary(), until, o);
}

/// Stage 2 on the plane lattice, then stages 3–4 (runStages): the search graph between the
/// ends; when it is stopped, the status; when no plane path joins the ends, why, and the route
/// instead (issue 9).
template <class Map>
void planOnPlaneGraph(const Map& map, const Lattice& lattice, const RequestOptions& options,
                      RequestCost& cost, const Termination& search, const Termination& until,
                      int requestRuns, ProgressReporter& report, PlanOutcome& o) {
  report(Progress{Stage::kGraph});
  // issue 21: the route on the objective beside the stages from here on; with a departure sweep
  // from the chosen departure on (the sweep sets the cost's departure)
  std::optional<CostRouteSearch<Map>> costRoute;
  if (cost.onObjective() && !cost.sweeps()) costRoute.emplace(map, lattice, cost, o, until);
  std::optional<SearchGraph> graph;
  try {
    graph.emplace(lattice, map, o.start, o.goal, o.search, search);
  } catch (const InvalidInput& e) {
    o.status = RequestStatus::kInvalidRequest, o.message = e.what();
    return;
  }
  o.graph = GraphSummary{graph->axis(), graph->sign(), graph->liveNodeCount(), graph->edgeCount(),
                         graph->buildTime()};
  if (graph->status() != Status::kSuccess) {  // stopped inside the graph build: no path yet
    o.status = statusOf(graph->status());
    o.message = o.status == RequestStatus::kTimedOut
                    ? "the time limit " + str(options.planner.time_limit_s) +
                          " s ran out in the graph build, before any path"
                    : "superseded by a newer request";
    return;
  }
  if (!graph->reachable()) {
    explainNoPath(lattice, options.refine, o);
    planAlongRoute(map, lattice, options, cost, search, until, requestRuns, report, o);  // issue 9
    return;
  }
  if (cost.hasField()) o.currents = cost.outcome();  // issue 21: filled by the optimum
  // issue 21: the departure sweep (a window, a time-varying field): the best departure, at which
  // every later stage plans
  if (cost.sweeps()) {
    report(Progress{Stage::kOptimum});  // each departure's exact optimum
    chooseDeparture(*graph, cost, search, *o.currents);
  }
  if (cost.onObjective() && !costRoute) costRoute.emplace(map, lattice, cost, o, until);
  // issue 21: every edge priced once on the objective, for the optimum and the colonies' D
  priceGraph(*graph, cost, options.planner.algorithm != Algorithm::kOptimal, search);
  LatticeRuns<Map> runs(map, *graph, options.refine, cost, o.currents ? &*o.currents : nullptr);
  runStages(map, runs, options, cost, search, until, requestRuns, report, o);
  if (costRoute) planRouteOnCost(map, options, cost, *costRoute, until, o);  // issue 21
}

/// Issue 21: through a current, every delivered path's motion (travel time, energy, per point),
/// the summary along a global route or for the length objective, and no_path naming the current
/// when no path the vehicle can hold was found. Still water: nothing changes.
inline void finishCurrents(const RequestCost& cost, PlanOutcome& o) {
  if (!cost.hasField()) return;
  if (!o.currents) o.currents = cost.outcome();
  CurrentsOutcome& c = *o.currents;
  finishSweep(cost, bool(o.route), c);
  if (!cost.onObjective())
    c.message =
        "objective = length: planned by length, the travel times through the current beside";
  if (c.shortest.eta_s.empty() && o.optimum && !cost.onObjective())
    c.shortest = motionAlong(cost.travel(), o.optimum.positions);
  for (RunOutcome& r : o.runs)
    if (const std::vector<Vec3>* p = o.deliveredPath(r))
      r.motion = std::make_shared<const PathMotion>(motionAlong(cost.travel(), *p));
  if (!cost.onObjective() || o || o.status == RequestStatus::kTimedOut ||
      o.status == RequestStatus::kCancelled)
    return;
  std::string why = c.unholdable ? o.optimum.message : "";
  for (const RunOutcome& r : o.runs)
    if (why.empty() && r.refined.message.rfind(kNotHoldablePrefix, 0) == 0) why = r.refined.message;
  if (why.empty()) return;
  o.status = RequestStatus::kNoPath;
  o.message = "no path the vehicle can hold against the current (" +
              std::string(toString(c.objective)) + " objective): " + why;
  if (c.sweep && c.sweep->best_index < 0 && !c.sweep->message.empty())
    o.message += "; departure sweep: " + c.sweep->message;
}

/// The outcome's time, and the notes on its ends (issue 23): ends the path does not reach,
/// and a band too narrow to join them when there is no path.
template <class Map>
void finishOutcome(const Map& map, Termination::Clock::time_point t0, PlanOutcome& o) {
  o.time_s = secondsSince(t0);
  if (const std::string ends = endsNote(o.start_join, o.goal_join); o && !ends.empty())
    o.message = o.message.empty() ? ends : o.message + "; " + ends;  // issue 23
  if (const std::string band = envelopeNote(map);
      o.status == RequestStatus::kNoPath && !band.empty())
    o.message += "; " + band;  // issue 23: a band too narrow to join the ends is named
}

}  // namespace detail

/// Runs every stage of one request on a map and its lattice (see the top of this file).
/// `stop` ends the request early (a deadline or a predicate); options.planner.time_limit_s,
/// read once here, bounds the whole request too: every stage polls the one Termination.
/// Thread-safe for concurrent calls on the same map.
template <class Map>
PlanOutcome planRequest(const Map& map, const Lattice& lattice, const PlanRequest& request,
                        const RequestOptions& options, const Termination& stop = {},
                        const ProgressCallback& progress = {}) {
  options.validate();
  if (request.runs < 1 || request.runs > 100000)
    throw InvalidInput("runs = " + detail::str(request.runs) +
                       " is out of range: allowed 1 .. 100000");
  const auto t0 = Termination::Clock::now();
  const Termination until = options.planner.termination(stop);
  // issue 23: the search stages leave kRefineShare of the time limit to the refinement.
  const Termination searchUntil = searchTermination(until, options.planner.time_limit_s);
  detail::ProgressReporter report(progress, t0);
  // Issue 21: the cost the stages plan on (length in still water), refused before any work when
  // the field does not cover the lattice.
  RequestCost cost(request.currents, options.vehicle);  // the departure sweep may move it
  cost.requireCoverage(lattice);
  PlanOutcome o;
  o.vehicle_limits = options.refine.limitsVehicle();
  o.holds_track = cost.onObjective();
  if (detail::resolveEnds(map, lattice, request, options.refine, o)) {  // stage 1
    // Stage 2: the pitch limit sets the vertical move window, then the search graph.
    o.search = options.planner.search;
    applyPitchWindow(o.search, lattice.geometry(), o.start, o.goal, options.refine);
    const bool column = o.start[0] == o.goal[0] && o.start[1] == o.goal[1];
    if (column && o.start[2] != o.goal[2])
      // One vertical column: no plane lattice joins the ends (the planes lie along x or y), the
      // route does (issue 9: a path whenever one exists).
      detail::planAlongRoute(map, lattice, options, cost, searchUntil, until, request.runs, report,
                             o);
    else
      detail::planOnPlaneGraph(map, lattice, options, cost, searchUntil, until, request.runs,
                               report, o);
  }
  detail::finishCurrents(cost, o);  // issue 21
  detail::finishOutcome(map, t0, o);
  return o;
}

}  // namespace iaco3d
