// dynamic_reconfigure from the options tables (src/ros/reconfigure.hpp), without a ROS master:
// the description lists every table field once with its type and range, a Config round-trips,
// a partial change touches only what it names, and every bad change is refused naming the value.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "../../src/ros/reconfigure.hpp"

namespace {

namespace dr = dynamic_reconfigure;
using iaco3d::FieldInfo;
using iaco3d::InvalidInput;
using iaco3d::ros1::applyConfig;
using iaco3d::ros1::LiveOptions;
using iaco3d::ros1::toConfig;

const std::string kNs = "/iaco3d_planner";

std::vector<std::string> tableNames() {
  std::vector<std::string> names;
  LiveOptions().visit([&](const auto&, const FieldInfo& f) {
    names.push_back(iaco3d::ros1::parameterName(f.name));
  });
  return names;
}

std::set<std::string> namesIn(const dr::Config& c) {
  std::set<std::string> s;
  for (const auto& p : c.bools) s.insert(p.name);
  for (const auto& p : c.ints) s.insert(p.name);
  for (const auto& p : c.doubles) s.insert(p.name);
  for (const auto& p : c.strs) s.insert(p.name);
  return s;
}

/// The message of the InvalidInput that applyConfig throws ("" when it accepts).
std::string refusal(const dr::Config& c) {
  try {
    applyConfig(c, LiveOptions(), kNs);
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

dr::Config one(const std::string& name, int v) {
  dr::Config c;
  c.ints.resize(1);
  c.ints[0].name = name, c.ints[0].value = v;
  return c;
}
dr::Config oneDouble(const std::string& name, double v) {
  dr::Config c;
  c.doubles.resize(1);
  c.doubles[0].name = name, c.doubles[0].value = v;
  return c;
}
dr::Config oneStr(const std::string& name, const std::string& v) {
  dr::Config c;
  c.strs.resize(1);
  c.strs[0].name = name, c.strs[0].value = v;
  return c;
}

TEST(Reconfigure, DescriptionListsEveryTableFieldOnceWithItsBounds) {
  const dr::ConfigDescription d = iaco3d::ros1::describeOptions(LiveOptions());
  ASSERT_EQ(d.groups.size(), 1u);
  EXPECT_EQ(d.groups[0].name, "Default");
  const std::vector<std::string> names = tableNames();
  ASSERT_EQ(d.groups[0].parameters.size(), names.size());
  for (std::size_t n = 0; n < names.size(); ++n)
    EXPECT_EQ(d.groups[0].parameters[n].name, names[n]);
  const std::set<std::string> all(names.begin(), names.end());
  EXPECT_EQ(all.size(), names.size()) << "a name appears twice";
  EXPECT_EQ(namesIn(d.min), all);
  EXPECT_EQ(namesIn(d.max), all);
  EXPECT_EQ(namesIn(d.dflt), all);
  for (const auto& p : d.groups[0].parameters)
    if (p.name == "algorithm") EXPECT_NE(p.edit_method.find("'optimal'"), std::string::npos);
}

TEST(Reconfigure, AConfigRoundTrips) {
  LiveOptions o;
  o.planner.algorithm = iaco3d::Algorithm::kAco;
  o.planner.colony.iterations = 37;
  o.planner.colony.seed = (std::uint64_t(1) << 40) + 3;  // beyond 32 bits: a string
  o.planner.time_limit_s = 2.5;
  o.refine.shortcut = false;
  const dr::Config c = toConfig(o);
  const LiveOptions back = applyConfig(c, LiveOptions(), kNs);
  EXPECT_EQ(back.planner.algorithm, iaco3d::Algorithm::kAco);
  EXPECT_EQ(back.planner.colony.iterations, 37);
  EXPECT_EQ(back.planner.colony.seed, (std::uint64_t(1) << 40) + 3);
  EXPECT_EQ(back.planner.time_limit_s, 2.5);
  EXPECT_FALSE(back.refine.shortcut);
  EXPECT_EQ(toConfig(back).ints.size(), c.ints.size());
}

TEST(Reconfigure, APartialChangeTouchesOnlyWhatItNames) {
  LiveOptions current;
  current.planner.colony.ants = 12;
  const LiveOptions next = applyConfig(one("iterations", 9), current, kNs);
  EXPECT_EQ(next.planner.colony.iterations, 9);
  EXPECT_EQ(next.planner.colony.ants, 12);
  const LiveOptions inf = applyConfig(oneDouble("time_limit", iaco3d::kInf), current, kNs);
  EXPECT_EQ(inf.planner.time_limit_s, iaco3d::kInf);
  EXPECT_EQ(applyConfig(one("max_pitch_deg", 10), current, kNs).refine.max_pitch_deg, 10.0)
      << "a whole number for a double option";
}

TEST(Reconfigure, EveryBadChangeIsRefusedNamingTheParameter) {
  struct Case {
    dr::Config change;
    std::vector<std::string> named;
  };
  const std::vector<Case> cases = {
      {one("iterations", 0), {"/iaco3d_planner/iterations", "= 0", "1 .. 100000000"}},
      {oneDouble("rho", 1.5), {"rho", "1.5", "out of range"}},
      {oneDouble("alpha", std::nan("")), {"alpha", "out of range"}},
      {oneStr("algorithm", "astar"), {"algorithm", "astar", "iaco, aco, optimal"}},
      {oneStr("seed", "12x"), {"seed", "12x", "decimal digits"}},
      {oneStr("seed", "99999999999999999999"), {"seed", "out of range"}},
      {one("levels", 3), {"levels", "cannot be reconfigured"}},
      {oneDouble("iterations", 3.0), {"iterations", "wrong type"}},
      {one("ants", 1), {"ants", "2 ants"}},
  };
  for (const Case& c : cases) {
    const std::string m = refusal(c.change);
    ASSERT_FALSE(m.empty()) << c.named[0] << " was accepted";
    for (const std::string& s : c.named)
      EXPECT_NE(m.find(s), std::string::npos) << "'" << s << "' not in: " << m;
  }
}

}  // namespace
