// iaco3d benchmarks — OMPL as a peer on an iaco3d map: states valid under the map's isFree,
// motions under its isSegmentFree, in a box; and the dense check every peer's path must pass
// (bench/peers_topology.cpp, bench/peers_sides.cpp).
#pragma once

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

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <utility>
#include <vector>

#include "iaco3d/core/types.hpp"
#include "iaco3d/refine/validate.hpp"

namespace iaco3d::bench {

namespace ob = ompl::base;
namespace og = ompl::geometric;

inline Vec3 asVec(const ob::State* s) {
  const auto* r = s->as<ob::RealVectorStateSpace::StateType>();
  return Vec3(r->values[0], r->values[1], r->values[2]);
}

/// OMPL motions checked with the map's own segment test.
template <class Map>
class MapMotions : public ob::MotionValidator {
 public:
  MapMotions(const ob::SpaceInformationPtr& si, const Map& map)
      : ob::MotionValidator(si), map_(map) {}
  bool checkMotion(const ob::State* a, const ob::State* b) const override {
    return map_.isSegmentFree(asVec(a), asVec(b));
  }
  bool checkMotion(const ob::State* a, const ob::State* b,
                   std::pair<ob::State*, double>& last) const override {
    if (checkMotion(a, b)) return true;
    last.second = 0;  // the planners used here only need the verdict
    if (last.first) si_->copyState(last.first, a);
    return false;
  }

 private:
  const Map& map_;
};

enum class Peer { kRrtConnect, kRrtStar, kBitStar };
inline const char* name(Peer p) {
  return p == Peer::kRrtConnect ? "RRT-Connect + simplify" : p == Peer::kRrtStar ? "RRT*" : "BIT*";
}

/// One OMPL run in the box [lo, hi] with a wall-clock budget [s]: its path (empty when it found
/// none). RRT-Connect's path is simplified in the rest of the budget.
template <class Map>
std::vector<Vec3> omplPath(const Map& map, const Vec3& lo, const Vec3& hi, const Vec3& s,
                           const Vec3& g, Peer peer, double budget) {
  auto space = std::make_shared<ob::RealVectorStateSpace>(3);
  ob::RealVectorBounds b(3);
  for (int a = 0; a < 3; ++a) b.setLow(a, lo[a]), b.setHigh(a, hi[a]);
  space->setBounds(b);
  og::SimpleSetup ss(space);
  const ob::SpaceInformationPtr si = ss.getSpaceInformation();
  ss.setStateValidityChecker(
      [&map, si](const ob::State* st) { return si->satisfiesBounds(st) && map.isFree(asVec(st)); });
  si->setMotionValidator(std::make_shared<MapMotions<Map>>(si, map));
  ob::ScopedState<> from(space), to(space);
  for (int a = 0; a < 3; ++a) from[a] = s[a], to[a] = g[a];
  ss.setStartAndGoalStates(from, to);
  auto obj = std::make_shared<ob::PathLengthOptimizationObjective>(si);
  obj->setCostThreshold(ob::Cost(0.0));
  ss.setOptimizationObjective(obj);
  if (peer == Peer::kRrtConnect) ss.setPlanner(std::make_shared<og::RRTConnect>(si));
  if (peer == Peer::kRrtStar) ss.setPlanner(std::make_shared<og::RRTstar>(si));
  if (peer == Peer::kBitStar) ss.setPlanner(std::make_shared<og::BITstar>(si));
  const auto t0 = std::chrono::steady_clock::now();
  if (ss.solve(budget) != ob::PlannerStatus::EXACT_SOLUTION) return {};
  og::PathGeometric path = ss.getSolutionPath();
  if (peer == Peer::kRrtConnect) {
    const double used =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    og::PathSimplifier(si).simplify(path, std::max(0.0, budget - used));
  }
  std::vector<Vec3> out;
  for (std::size_t n = 0; n < path.getStateCount(); ++n) out.push_back(asVec(path.getState(n)));
  return out;
}

/// Valid under the library's path validator (every point and segment free under the map's
/// checks), and every segment free under dense sampling too (a point every `step` metres).
template <class Map>
bool validPath(const Map& map, const std::vector<Vec3>& p, double step) {
  if (p.empty() || !whyPathIsInvalid(map, p).empty()) return false;
  for (std::size_t n = 1; n < p.size(); ++n) {
    const int k = int(std::ceil((p[n] - p[n - 1]).norm() / step));
    for (int t = 0; t <= k; ++t)
      if (!map.isFree(p[n - 1] + (p[n] - p[n - 1]) * (double(t) / std::max(k, 1)))) return false;
  }
  return true;
}

}  // namespace iaco3d::bench
