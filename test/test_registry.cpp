// The planner table (include/iaco3d/planners/registry.hpp, issue 20 item 6): every entry has a
// name that the option, toString and parseAlgorithm share; its default options validate, each of
// its own options out of range is refused naming it and the options of other planners are not its
// concern; it plans a small lattice through plan() and through the request, once per seed or
// once, as its row says.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <set>
#include <string>
#include <type_traits>

#include "fixtures.hpp"
#include "iaco3d/iaco3d.hpp"

namespace iaco3d {
namespace {

/// What setOutOfRange did.
enum class Set { kNoSuchOption, kNoValueOutOfRange, kSet };

/// Sets the option `name` of `po` to a value outside its range (NaN for a double without an
/// upper bound, one past the largest choice of an enum); kNoValueOutOfRange for a bool or the
/// seed (which takes every uint64_t).
Set setOutOfRange(PlannerOptions& po, const std::string& name) {
  Set set = Set::kNoSuchOption;
  po.visit([&](auto& value, const FieldInfo& f) {
    using T = std::decay_t<decltype(value)>;
    if (name != f.name) return;
    set = Set::kNoValueOutOfRange;
    if constexpr (std::is_same_v<T, bool>) {
      return;
    } else if constexpr (std::is_enum_v<T>) {
      value = static_cast<T>(f.choices.size()), set = Set::kSet;
    } else if constexpr (std::is_integral_v<T>) {
      if (detail::integerBound<T>(f.max) < std::numeric_limits<T>::max())
        value = T(detail::integerBound<T>(f.max) + 1), set = Set::kSet;
      else if (detail::integerBound<T>(f.min) > std::numeric_limits<T>::lowest())
        value = T(detail::integerBound<T>(f.min) - 1), set = Set::kSet;
    } else {
      value = std::isfinite(f.max) ? 2 * f.max + 1 : std::numeric_limits<T>::quiet_NaN();
      set = Set::kSet;
    }
  });
  return set;
}

std::set<std::string> namesOf(const std::vector<FieldInfo>& fields) {
  std::set<std::string> s;
  for (const FieldInfo& f : fields) s.insert(f.name);
  return s;
}

TEST(PlannerTable, EveryEntryHasAUniqueNameThatTheOptionAndParserShare) {
  ASSERT_FALSE(planners().empty());
  std::set<std::string> names;
  for (std::size_t i = 0; i < planners().size(); ++i) {
    const PlannerEntry& e = planners()[i];
    ASSERT_NE(e.name, nullptr);
    EXPECT_GT(std::strlen(e.name), 0u);
    EXPECT_TRUE(names.insert(e.name).second) << "the name " << e.name << " is used twice";
    EXPECT_EQ(std::size_t(e.algorithm), i) << e.name << ": the row is its Algorithm value";
    EXPECT_EQ(&plannerEntry(e.algorithm), &e);
    EXPECT_STREQ(toString(e.algorithm), e.name);
    EXPECT_EQ(parseAlgorithm(e.name), e.algorithm);
    ASSERT_NE(e.options, nullptr);
    ASSERT_NE(e.validate, nullptr);
    ASSERT_NE(e.plan, nullptr);
  }
  // The option's choices (CLI, ROS, YAML, README) are the table's names, in its order.
  PlannerOptions po;
  std::vector<std::string> choices;
  double max = -1;
  po.visit([&](const auto&, const FieldInfo& f) {
    if (std::string(f.name) != "algorithm") return;
    for (const char* c : f.choices) choices.emplace_back(c);
    max = f.max;
  });
  ASSERT_EQ(choices.size(), planners().size());
  for (std::size_t i = 0; i < choices.size(); ++i) EXPECT_EQ(choices[i], planners()[i].name);
  EXPECT_EQ(max, double(planners().size() - 1));
  // A value or a name outside the table is refused naming it and the planners allowed.
  EXPECT_THROW(plannerEntry(Algorithm(planners().size())), InvalidInput);
  po.algorithm = Algorithm(planners().size());
  try {
    po.validate();
    ADD_FAILURE() << "an algorithm outside the table validated";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("algorithm = " + std::to_string(planners().size())),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find(detail::plannerList()), std::string::npos) << e.what();
  }
  EXPECT_THROW(parseAlgorithm("astar"), InvalidInput);
}

TEST(PlannerTable, EveryEntrysOptionsValidateAndEachOutOfRangeOneIsRefusedNamingIt) {
  std::set<std::string> everyOption;
  for (const PlannerEntry& e : planners())
    for (const std::string& n : namesOf(e.options())) everyOption.insert(n);
  for (const PlannerEntry& e : planners()) {
    SCOPED_TRACE(e.name);
    PlannerOptions po;
    po.algorithm = e.algorithm;
    EXPECT_NO_THROW(e.validate(po));
    EXPECT_NO_THROW(po.validate());
    const std::set<std::string> own = namesOf(e.options());
    int refused = 0;
    for (const std::string& name : everyOption) {
      PlannerOptions bad = po;
      const Set set = setOutOfRange(bad, name);
      ASSERT_NE(set, Set::kNoSuchOption) << "the option " << name << " is not in PlannerOptions";
      if (set == Set::kNoValueOutOfRange) continue;
      if (own.count(name)) {
        try {
          e.validate(bad);
          ADD_FAILURE() << name << " out of range validated";
        } catch (const InvalidInput& x) {
          EXPECT_NE(std::string(x.what()).find("." + name + " = "), std::string::npos) << x.what();
          ++refused;
        }
      } else {
        EXPECT_NO_THROW(e.validate(bad)) << "the option " << name << " is not " << e.name << "'s";
      }
    }
    EXPECT_EQ(refused == 0, own.empty()) << "every planner with options refuses a bad one";
  }
}

TEST(PlannerTable, EveryEntryPlansASmallLatticeThroughPlanAndTheRequest) {
  const Index3 shape(9, 7, 5), start(0, 3, 2), goal(8, 2, 2);
  FeasibilityTensor f = test::randomFeasibility(shape, 0.8, 3);
  f(start[0], start[1], start[2]) = f(goal[0], goal[1], goal[2]) = 1;
  const test::TensorMap map(test::geometry(shape), f, 0.1, 5);  // and 10 % of segments blocked
  const Lattice lattice = map.lattice();
  ASSERT_TRUE(lattice.feasible(start) && lattice.feasible(goal));
  SearchOptions so;
  const SearchGraph graph(lattice, map, start, goal, so);
  ASSERT_TRUE(graph.reachable());
  const PlanResult optimum = planOptimal(graph);
  ASSERT_TRUE(optimum);
  for (const PlannerEntry& e : planners()) {
    SCOPED_TRACE(e.name);
    PlannerOptions po;
    po.algorithm = e.algorithm;
    po.colony.ants = 4;
    po.colony.iterations = 10;
    const PlanResult r = plan(graph, po);
    ASSERT_EQ(r.status, Status::kSuccess) << r.message;
    EXPECT_TRUE(test::validPath(r, lattice, map, so, start, goal));
    EXPECT_GE(r.length_m, optimum.length_m - 1e-9) << "no planner beats the exact optimum";
    if (e.exact) {
      EXPECT_DOUBLE_EQ(r.length_m, optimum.length_m);
    }
    const PlanResult again = plan(graph, po);
    EXPECT_EQ(again.length_m, r.length_m) << "the same seed gives the same path";

    // Through the request: once per seed (seeded), or once; an exact planner's run is the
    // request's optimum.
    RequestOptions ro;
    ro.planner = po;
    PlanRequest request;
    request.start = Endpoint::node(start), request.goal = Endpoint::node(goal), request.runs = 3;
    const PlanOutcome out = planRequest(map, lattice, request, ro);
    ASSERT_EQ(out.status, RequestStatus::kSuccess) << out.message;
    ASSERT_EQ(out.runs.size(), e.seeded ? 3u : 1u);
    for (std::size_t k = 0; k < out.runs.size(); ++k) {
      EXPECT_TRUE(test::validPath(out.runs[k].raw, lattice, map, so, start, goal));
      if (e.seeded) {
        EXPECT_EQ(out.runs[k].raw.seed, po.colony.seed + k);
      }
    }
    EXPECT_EQ(out.runs[0].raw.length_m, r.length_m) << "run 0 is plan() on the same graph";
    if (e.exact) {
      EXPECT_EQ(out.runs[0].raw.length_m, out.optimum.length_m);
    }
  }
}

}  // namespace
}  // namespace iaco3d
