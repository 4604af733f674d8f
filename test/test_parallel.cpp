// Scale (issue 12): every thread count gives the same lattice, graph and paths bit for bit; the
// move capacity is one constant; memory follows the live nodes and is bounded before the build;
// a Termination stops the graph build and the colony.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <limits>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "fixtures.hpp"
#include "iaco3d/iaco3d.hpp"

namespace iaco3d::test {
namespace {

const BathymetryMap& steepSlope() {
  static const BathymetryMap map(readEsriAscii(sourcePath("data/b_steep_slope_21x21.asc")));
  return map;
}

std::vector<int> successorsOf(const SearchGraph& g) {
  std::vector<int> all;
  for (int n = 0; n < g.nodeCount(); ++n) {
    all.push_back(g.liveIndex(n));
    for (auto e = g.successorsBegin(n); e != g.successorsEnd(n); ++e) all.push_back(int(*e));
    all.push_back(-2);
  }
  return all;
}

void expectSameResult(const PlanResult& a, const PlanResult& b, const std::string& what) {
  EXPECT_EQ(a.status, b.status) << what;
  EXPECT_EQ(a.indices.size(), b.indices.size()) << what;
  for (std::size_t n = 0; n < std::min(a.indices.size(), b.indices.size()); ++n)
    EXPECT_TRUE((a.indices[n] == b.indices[n]).all()) << what << " node " << n;
  EXPECT_EQ(a.length_m, b.length_m) << what;  // bit for bit, not within a tolerance
  EXPECT_EQ(a.history, b.history) << what;
  EXPECT_EQ(a.ant_steps, b.ant_steps) << what;
}

TEST(Parallel, AnyThreadCountGivesTheSameLatticeGraphAndPaths) {
  const BathymetryMap& map = steepSlope();
  const LatticeGeometry geo = map.defaultGeometry(31);
  const Lattice ref = Lattice::fromMap(map, geo, 1);
  const Index3 start(0, 17, 12), goal(20, 4, 24);
  for (int preset = 0; preset < 2; ++preset) {
    PlannerOptions o = preset ? paperPreset() : PlannerOptions{};
    o.search.threads = 1;
    const SearchGraph g1(ref, map, start, goal, o.search);
    ASSERT_TRUE(g1.reachable());
    const std::vector<int> succ1 = successorsOf(g1);
    std::vector<PlanResult> r1;
    for (Algorithm a : {Algorithm::kIaco, Algorithm::kAco, Algorithm::kOptimal}) {
      o.algorithm = a;
      r1.push_back(plan(g1, o));
    }
    for (int threads : {2, 3}) {
      const std::string what =
          "preset " + std::to_string(preset) + ", threads " + std::to_string(threads);
      const Lattice lat = Lattice::fromMap(map, geo, threads);
      const Eigen::Tensor<bool, 0> same = (lat.feasibility() == ref.feasibility()).all();
      ASSERT_TRUE(same()) << what;
      o.search.threads = threads;
      const SearchGraph g(lat, map, start, goal, o.search);
      EXPECT_EQ(g.liveNodeCount(), g1.liveNodeCount()) << what;
      EXPECT_EQ(successorsOf(g), succ1) << what;
      for (int n = 0; n < g.nodeCount(); ++n) {
        if (g.liveIndex(n) < 0) continue;
        ASSERT_EQ(g.nodeLogHeur(n), g1.nodeLogHeur(n)) << what;
      }
      int i = 0;
      for (Algorithm a : {Algorithm::kIaco, Algorithm::kAco, Algorithm::kOptimal}) {
        o.algorithm = a;
        expectSameResult(plan(g, o), r1[std::size_t(i++)],
                         what + " algorithm " + std::to_string(int(a)));
      }
    }
  }
}

TEST(Parallel, MoveCapacityIsOneConstant) {
  static_assert(std::numeric_limits<MoveIndex>::max() >= kMaxMoves - 1,
                "every move of the largest window has an index");
  // The largest window on an open lattice: some node has every move, and ants use them all.
  const LatticeGeometry geo = geometry(Index3(6, 2 * kMaxWindow + 3, 2 * kMaxWindow + 3));
  const TensorMap map(geo, allFeasible(geo.shape));
  const Lattice lat = map.lattice();
  SearchOptions so;
  so.window_lateral = so.window_vertical = kMaxWindow;
  const Index3 start(0, kMaxWindow + 1, kMaxWindow + 1), goal(5, kMaxWindow + 1, kMaxWindow + 1);
  const SearchGraph g(lat, map, start, goal, so);
  ASSERT_EQ(int(g.moves().size()), kMaxMoves);
  int most = 0;
  for (int n = 0; n < g.nodeCount(); ++n) most = std::max(most, g.successorCount(n));
  EXPECT_EQ(most, kMaxMoves);
  IacoOptions io;
  io.iterations = 20;
  const PlanResult r = Iaco(g, io).run();
  ASSERT_TRUE(r);
  EXPECT_GE(r.length_m, planOptimal(g).length_m - 1e-9);
  for (std::size_t n = 1; n < r.indices.size(); ++n) {
    const Index3 d = (r.indices[n] - r.indices[n - 1]).abs();
    EXPECT_EQ(d[0], 1);
    EXPECT_LE(d[1], kMaxWindow);
    EXPECT_LE(d[2], kMaxWindow);
  }
}

TEST(Parallel, GraphMemoryIsRefusedBeforeAnyEdgeIsChecked) {
  // 2e7 open nodes with the largest window: up to 4.5e9 edges, far beyond the bound.
  const LatticeGeometry geo = geometry(Index3(200, 1000, 100));
  const Lattice lat(geo, allFeasible(geo.shape));
  struct CountingMap {
    mutable std::atomic<long long> checks{0};
    bool isFree(const Vec3&) const { return true; }
    bool isSegmentFree(const Vec3&, const Vec3&) const { return ++checks, true; }
    std::string whyNotFree(const Vec3&) const { return ""; }
  } map;
  SearchOptions so;
  so.window_lateral = so.window_vertical = kMaxWindow;
  try {
    SearchGraph g(lat, map, Index3(0, 500, 50), Index3(199, 500, 50), so);
    FAIL() << "a graph needing more than SearchGraph::kMaxBytes was built";
  } catch (const InvalidInput& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("20000000 nodes"), std::string::npos) << m;
    EXPECT_NE(m.find("MiB"), std::string::npos) << m;
    EXPECT_NE(m.find("at most"), std::string::npos) << m;
  }
  EXPECT_EQ(map.checks.load(), 0) << "refused before any edge check";
  const GraphFootprint f =
      SearchGraph::footprint(lat, Index3(0, 500, 50), Index3(199, 500, 50), so);
  EXPECT_EQ(f.nodes, 20000000LL);
  EXPECT_EQ(f.feasible_nodes, 20000000LL);
  EXPECT_GT(f.bytes, SearchGraph::kMaxBytes);
}

TEST(Parallel, PheromoneMemoryFollowsTheLiveNodes) {
  // 250,000 nodes of which only a narrow cone is live: 2,000 ants need 12 GB over every node
  // but a few MB over the live ones, so the colony must run.
  const LatticeGeometry geo = geometry(Index3(5, 1000, 50));
  const TensorMap map(geo, allFeasible(geo.shape));
  const Lattice lat = map.lattice();
  SearchOptions so;
  so.window_lateral = so.window_vertical = 1;
  const SearchGraph g(lat, map, Index3(0, 500, 25), Index3(4, 500, 25), so);
  ASSERT_LT(g.liveNodeCount(), 100);
  IacoOptions io;
  io.ants = 2000;
  io.iterations = 2;
  const PlanResult r = Iaco(g, io).run();
  ASSERT_TRUE(r);
  EXPECT_NEAR(r.length_m, planOptimal(g).length_m, 1e-9);
}

struct Fixture {
  const BathymetryMap& map = steepSlope();
  Lattice lat = Lattice::fromMap(map, map.defaultGeometry(11));
  Index3 start{0, 17, 4}, goal{20, 4, 8};
};

TEST(Parallel, TerminationStopsTheGraphBuild) {
  const Fixture f;
  const Termination cancelled([] { return true; }, kInf);
  const SearchGraph gc(f.lat, f.map, f.start, f.goal, SearchOptions{}, cancelled);
  EXPECT_EQ(gc.status(), Status::kCancelled);
  EXPECT_FALSE(gc.reachable());
  EXPECT_EQ(planOptimal(gc).status, Status::kCancelled);
  EXPECT_EQ(Iaco(gc, IacoOptions{}).run().status, Status::kCancelled);
  EXPECT_EQ(Aco(gc, AcoOptions{}).run().status, Status::kCancelled);
  const SearchGraph gt(f.lat, f.map, f.start, f.goal, SearchOptions{}, Termination(0.0));
  EXPECT_EQ(gt.status(), Status::kTimedOut);
  EXPECT_EQ(Iaco(gt, IacoOptions{}).run().status, Status::kTimedOut);
  EXPECT_FALSE(Iaco(gt, IacoOptions{}).run());
  const SearchGraph g(f.lat, f.map, f.start, f.goal, SearchOptions{}, Termination(1e6));
  EXPECT_EQ(g.status(), Status::kSuccess);
  EXPECT_TRUE(g.reachable());
}

TEST(Parallel, TerminationStopsTheColonyWithTheBestPathSoFar) {
  const Fixture f;
  const SearchGraph g(f.lat, f.map, f.start, f.goal, SearchOptions{});
  IacoOptions io;
  io.iterations = 1000;
  int polls = 0;  // fires after 35 ants: 3 iterations and a half
  const Termination stop([&] { return ++polls > 35; }, kInf);
  const PlanResult r = Iaco(g, io).run(stop);
  EXPECT_EQ(r.status, Status::kCancelled);
  EXPECT_EQ(r.iterations, 3);
  ASSERT_TRUE(r);
  EXPECT_LE(r.length_m, r.history.back());
  // The deadline gives timed_out; the callback still works beside the Termination.
  const PlanResult t = Iaco(g, io).run(Termination(0.0));
  EXPECT_EQ(t.status, Status::kTimedOut);
  EXPECT_TRUE(t);  // the first ant's path
  int calls = 0;
  const PlanResult c =
      Aco(g, AcoOptions{}).run(Termination(), [&](const IterationRecord&) { return ++calls < 5; });
  EXPECT_EQ(c.status, Status::kCancelled);
  EXPECT_EQ(c.iterations, 5);
}

/// A pheromone policy that records which threads ask for transition weights, how many at once,
/// and the path of every ant (from the local update, which the colony applies once the ants are
/// built). With `meet`, the first thread to ask waits (once, up to 10 s) for a second one: a
/// colony that offers its ants to several threads passes at once, one that builds them all on
/// one thread cannot.
template <class Policy>
struct Spy : Policy {
  using Options = typename Policy::Options;
  Spy(const SearchGraph& g, const Options& o) : Policy(g, o) {}
  void logWeights(int k, const int* targets, int n, double* out) const {
    const int now = ++log->active;
    {
      std::unique_lock<std::mutex> lock(log->mutex);
      log->most = std::max(log->most, now);
      log->threads.insert(std::this_thread::get_id());
      if (log->threads.size() >= 2) {
        log->met = true;
        log->cv.notify_all();
      } else if (log->meet && !log->waited) {
        log->waited = true;
        log->cv.wait_for(lock, std::chrono::seconds(10), [&] { return log->met; });
      }
    }
    Policy::logWeights(k, targets, n, out);
    --log->active;
  }
  void onVisit(int k, int node) {
    auto& p = log->paths;
    if (p.size() <= std::size_t(k)) p.resize(std::size_t(k) + 1);
    p[std::size_t(k)].push_back(node);
    Policy::onVisit(k, node);
  }
  struct Log {
    bool meet = false;
    std::mutex mutex;
    std::condition_variable cv;
    bool met = false, waited = false;
    std::atomic<int> active{0};
    int most = 0;  // threads asking at the same time, at most
    std::set<std::thread::id> threads;
    std::vector<std::vector<int>> paths;  // every ant's nodes after the start, all iterations
  };
  static inline Log* log = nullptr;
};

/// 60 planes of the steep slope at 350 m: long enough paths that the ants of one iteration are
/// worth several threads.
struct LongCrossing {
  const BathymetryMap& map = steepSlope();
  Lattice lat = Lattice::fromMap(
      map, map.geometryWithSpacing(Vec3(350, 350, map.defaultGeometry(30).spacing.z())));
  Index3 start{0, 48, 12}, goal{59, 12, 24};
};

TEST(Parallel, TheAntsOfOneIterationAreBuiltOnSeveralThreadsWithTheSameResult) {
  const LongCrossing f;
  ASSERT_EQ(f.lat.shape()[0], 60);
  const SearchGraph g(f.lat, f.map, f.start, f.goal, SearchOptions{});
  ASSERT_TRUE(g.reachable());
  IacoOptions io;
  io.ants = 40;
  io.iterations = 20;
  AcoOptions ao;
  static_cast<ColonyOptions&>(ao) = io;
  std::vector<PlanResult> iaco, aco;
  std::vector<std::size_t> threadsSeen;
  for (int threads : {1, 2, 3}) {
    Spy<ExclusionPheromone>::Log li;
    Spy<SharedPheromone>::Log la;
    li.meet = la.meet = threads > 1;
    Spy<ExclusionPheromone>::log = &li;
    Spy<SharedPheromone>::log = &la;
    iaco.push_back(Colony<Spy<ExclusionPheromone>>(g, io, threads).run());
    aco.push_back(Colony<Spy<SharedPheromone>>(g, ao, threads).run());
    for (const auto* log : {&li.threads, &la.threads}) {  // the ants ran on several threads
      if (threads == 1) {
        ASSERT_EQ(log->size(), 1u);
        EXPECT_EQ(*log->begin(), std::this_thread::get_id());
      }
    }
    EXPECT_EQ(li.met, threads > 1) << "IACO, " << threads << " threads";
    EXPECT_EQ(la.met, threads > 1) << "ACO, " << threads << " threads";
    EXPECT_LE(li.most, threads) << "IACO: never more threads at once than asked";
    EXPECT_LE(la.most, threads) << "ACO: never more threads at once than asked";
    ASSERT_TRUE(iaco.back() && aco.back());
    expectSameResult(iaco.back(), iaco.front(), "IACO, " + std::to_string(threads) + " threads");
    expectSameResult(aco.back(), aco.front(), "ACO, " + std::to_string(threads) + " threads");
  }
  Spy<ExclusionPheromone>::log = nullptr;
  Spy<SharedPheromone>::log = nullptr;
}

TEST(Parallel, APaperSizedIterationStaysOnTheCallingThread) {
  const Fixture f;  // 21 planes, 10 ants: 210 choices an iteration
  const SearchGraph g(f.lat, f.map, f.start, f.goal, SearchOptions{});
  Spy<ExclusionPheromone>::Log log;
  Spy<ExclusionPheromone>::log = &log;
  ASSERT_TRUE(Colony<Spy<ExclusionPheromone>>(g, IacoOptions{}, 2).run());
  Spy<ExclusionPheromone>::log = nullptr;
  ASSERT_EQ(log.threads.size(), 1u);
  EXPECT_EQ(*log.threads.begin(), std::this_thread::get_id());
}

// The paper moves all ants one plane at a time (§3.5, Steps 2–4), so a local update (eq. 10,
// eq. 11) lands only on planes every ant has passed: it shapes the next iteration, never the
// paths of its own. Built ant after ant, the later ants of an iteration would avoid (ACO) or be
// pushed off (IACO) the earlier ants' nodes.
TEST(Parallel, TheLocalUpdateNeverChangesThePathsOfItsOwnIteration) {
  const LongCrossing f;
  const SearchGraph g(f.lat, f.map, f.start, f.goal, SearchOptions{});
  ColonyOptions c;
  c.iterations = 1;
  c.local_search = 0;
  c.q0 = 0;  // pure roulette: every choice draws
  for (int threads : {1, 2}) {
    std::vector<std::vector<std::vector<int>>> iacoPaths, acoPaths;
    for (double strength : {0.0, 1.0}) {
      IacoOptions io;
      static_cast<ColonyOptions&>(io) = c;
      io.local_factor = strength;
      io.deposit = 1e3;
      Spy<ExclusionPheromone>::Log li;
      Spy<ExclusionPheromone>::log = &li;
      Colony<Spy<ExclusionPheromone>>(g, io, threads).run();
      AcoOptions ao;
      static_cast<ColonyOptions&>(ao) = c;
      ao.zeta = strength * 0.9;
      Spy<SharedPheromone>::Log la;
      Spy<SharedPheromone>::log = &la;
      Colony<Spy<SharedPheromone>>(g, ao, threads).run();
      iacoPaths.push_back(li.paths);
      acoPaths.push_back(la.paths);
    }
    ASSERT_EQ(iacoPaths[0].size(), 10u);
    ASSERT_EQ(acoPaths[0].size(), 10u);
    EXPECT_EQ(iacoPaths[0], iacoPaths[1]) << threads << " threads";
    EXPECT_EQ(acoPaths[0], acoPaths[1]) << threads << " threads";
    // the ants did explore: their paths are not all one
    EXPECT_NE(acoPaths[0].front(), acoPaths[0].back());
  }
  Spy<ExclusionPheromone>::log = nullptr;
  Spy<SharedPheromone>::log = nullptr;
}

TEST(Parallel, EveryAntDrawsFromItsOwnStream) {
  // Streams of one seed differ from each other and from the plain seed; the same (seed, stream)
  // gives the same draws.
  Rng a(7, 0), b(7, 1), c(7, 0), plain(7);
  const double x = a.uniform(), y = b.uniform(), z = c.uniform(), w = plain.uniform();
  EXPECT_EQ(x, z);
  EXPECT_NE(x, y);
  EXPECT_NE(x, w);
  EXPECT_THROW(Iaco(SearchGraph(Fixture().lat, steepSlope(), Index3(0, 17, 4), Index3(20, 4, 8),
                                SearchOptions{}),
                    IacoOptions{}, -1),
               InvalidInput);
}

}  // namespace
}  // namespace iaco3d::test
