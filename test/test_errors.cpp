// Every class of bad input gives its documented error (tier 1 of the error model): options out
// of range or NaN (the message names the field, the value and the range), endpoints outside the
// lattice, infeasible, inside the seabed or in one column, bad lattices, malformed .asc files,
// and NODATA columns.
#include <gtest/gtest.h>

#include <set>

#include "fixtures.hpp"
#include "special_files.hpp"

namespace iaco3d::test {
namespace {

/// Runs f, expects it to throw E, and returns the message ("" if nothing or something else was
/// thrown, with a test failure).
template <class E, class F>
std::string thrown(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw the wrong type: " << e.what();
    return "";
  }
  ADD_FAILURE() << "did not throw";
  return "";
}

#define EXPECT_CONTAINS(text, part)                          \
  EXPECT_NE(std::string(text).find(part), std::string::npos) \
      << "'" << (text) << "' lacks '" << (part) << "'"

/// A bad value for one field, as the text the message must quote ("" when none exists).
struct BadValue {
  std::string text;
};

/// For every field of an Options struct and every out-of-range value it can hold (below min,
/// above max, NaN; an index past the last choice for enums), validate() must throw InvalidInput
/// whose message names owner.field, the value and the allowed range.
template <class Opts, class Validate>
int expectEveryFieldIsChecked(const char* owner, Validate validate) {
  Opts probe;
  int fields = 0;
  probe.visit([&](auto&, const FieldInfo&) { ++fields; });
  int checks = 0;
  for (int idx = 0; idx < fields; ++idx)
    for (int kind = 0; kind < 3; ++kind) {
      Opts o;
      bool applies = false;
      std::string name, value, range;
      int n = 0;
      o.visit([&](auto& v, const FieldInfo& f) {
        if (n++ != idx) return;
        using T = std::decay_t<decltype(v)>;
        name = f.name;
        range = detail::str(f.min) + " .. " + detail::str(f.max);
        if constexpr (std::is_same_v<T, bool>) {
          return;
        } else if constexpr (std::is_enum_v<T>) {
          if (kind != 0) return;
          v = T(f.choices.size());
          value = detail::str(f.choices.size());
          range = "allowed choices";
          applies = true;
        } else if constexpr (std::is_floating_point_v<T>) {
          if (kind == 0 && std::isfinite(f.min))
            v = T(f.min - std::max(1.0, std::abs(f.min)));
          else if (kind == 1 && std::isfinite(f.max))
            v = T(f.max + std::max(1.0, std::abs(f.max)));
          else if (kind == 2)
            v = std::numeric_limits<T>::quiet_NaN();
          else
            return;
          value = detail::str(v);
          applies = true;
        } else {
          const long double lo = (long double)f.min - 1, hi = (long double)f.max + 1;
          if (kind == 0 && lo >= (long double)std::numeric_limits<T>::lowest())
            v = T(lo);
          else if (kind == 1 && hi <= (long double)std::numeric_limits<T>::max())
            v = T(hi);
          else
            return;
          value = detail::str(v);
          applies = true;
        }
      });
      if (!applies) continue;
      ++checks;
      const std::string msg = thrown<InvalidInput>([&] { validate(o); });
      SCOPED_TRACE(std::string(owner) + "." + name + " = " + value);
      EXPECT_CONTAINS(msg, std::string(owner) + "." + name);
      EXPECT_CONTAINS(msg, value);
      EXPECT_CONTAINS(msg, range);
    }
  return checks;
}

TEST(BadOptions, SeedsTakeTheFullSixtyFourBitRangeParsedExactly) {
  // Issue 25: 18446744073709551615 was refused ("allowed 0 .. 1.844674407e+19"; the largest
  // accepted was 2^64 - 2048) and 18446744073709551616 was quoted back rounded.
  const std::uint64_t top = std::numeric_limits<std::uint64_t>::max();
  FieldInfo seedInfo{"", "", 0, 0, ""};
  ColonyOptions().visitColony([&](auto&, const FieldInfo& f) {
    if (std::string(f.name) == "seed") seedInfo = f;
  });
  ASSERT_STREQ(seedInfo.name, "seed");
  EXPECT_EQ(detail::rangeText<std::uint64_t>(seedInfo), "0 .. 18446744073709551615");
  for (std::uint64_t s : {std::uint64_t(0), top - 2047, top - 1, top}) {
    PlannerOptions po;
    po.colony.seed = s;
    EXPECT_NO_THROW(po.validate()) << s;
  }
  EXPECT_EQ(detail::parseUnsigned<std::uint64_t>("18446744073709551615", "--seed", seedInfo), top);
  EXPECT_EQ(detail::parseUnsigned<std::uint64_t>("18446744073709549569", "--seed", seedInfo),
            top - 2046);
  EXPECT_EQ(detail::parseUnsigned<std::uint64_t>("007", "--seed", seedInfo), 7u);
  for (const char* bad : {"18446744073709551616", "99999999999999999999999", "-1", "1e3", "1.0", "",
                          " 7", "0x10", "+5"}) {
    const std::string m = thrown<InvalidInput>(
        [&] { detail::parseUnsigned<std::uint64_t>(bad, "--seed", seedInfo); });
    EXPECT_CONTAINS(m, std::string("--seed '") + bad + "'");  // quoted exactly as written
    EXPECT_CONTAINS(m, "0 .. 18446744073709551615");
  }
}

/// Defaults and both ends of every numeric range are accepted; names are unique.
template <class Opts, class Validate>
void expectDefaultsAndBoundsAccepted(Validate validate) {
  Opts o;
  EXPECT_NO_THROW(validate(o));
  std::set<std::string> names;
  int fields = 0;
  o.visit([&](auto& v, const FieldInfo& f) {
    ++fields;
    EXPECT_TRUE(names.insert(f.name).second) << "duplicate option " << f.name;
    using T = std::decay_t<decltype(v)>;
    if constexpr (!std::is_same_v<T, bool> && !std::is_enum_v<T>) {
      EXPECT_GE(double(v), f.min) << f.name << " default below its range";
      EXPECT_LE(double(v), f.max) << f.name << " default above its range";
    }
  });
  for (int idx = 0; idx < fields; ++idx)
    for (int end = 0; end < 2; ++end) {
      Opts b;
      int n = 0;
      std::string name;
      b.visit([&](auto& v, const FieldInfo& f) {
        if (n++ != idx) return;
        using T = std::decay_t<decltype(v)>;
        name = f.name;
        if constexpr (!std::is_same_v<T, bool> && !std::is_enum_v<T>) {
          const double x = end ? f.max : f.min;
          if constexpr (std::is_integral_v<T>)
            v = detail::integerBound<T>(x);  // the seed's 2^64 - 1, which no double holds
          else if (std::isfinite(x))
            v = T(x);
        }
      });
      // An end of one range may be refused by a rule that spans fields (IACO: ants >= 2).
      try {
        validate(b);
      } catch (const InvalidInput& e) {
        EXPECT_EQ(name, "ants") << e.what();
      }
    }
}

TEST(BadOptions, EveryFieldOutOfRangeOrNaNIsRefusedWithNameValueAndRange) {
  int checks = 0;
  checks +=
      expectEveryFieldIsChecked<SearchOptions>("search", [](SearchOptions o) { o.validate(); });
  checks += expectEveryFieldIsChecked<IacoOptions>("iaco", [](IacoOptions o) { o.validate(); });
  checks += expectEveryFieldIsChecked<AcoOptions>("aco", [](AcoOptions o) { o.validate(); });
  checks += expectEveryFieldIsChecked<BathymetryOptions>("map",
                                                         [](BathymetryOptions o) { o.validate(); });
  EXPECT_GT(checks, 60);
}

TEST(BadOptions, DefaultsAndRangeEndsAreAccepted) {
  expectDefaultsAndBoundsAccepted<SearchOptions>([](SearchOptions o) { o.validate(); });
  expectDefaultsAndBoundsAccepted<IacoOptions>([](IacoOptions o) { o.validate(); });
  expectDefaultsAndBoundsAccepted<AcoOptions>([](AcoOptions o) { o.validate(); });
  expectDefaultsAndBoundsAccepted<BathymetryOptions>([](BathymetryOptions o) { o.validate(); });
}

TEST(BadOptions, PlanningEntryPointsValidate) {
  const LatticeGeometry geo = geometry(Index3(4, 3, 3));
  const TensorMap map(geo, allFeasible(geo.shape));
  const Lattice lat = map.lattice();
  const Index3 s(0, 1, 1), g(3, 1, 1);
  {
    PlannerOptions po;
    po.colony.alpha = std::numeric_limits<double>::quiet_NaN();
    EXPECT_CONTAINS(thrown<InvalidInput>([&] { plan(lat, map, s, g, po); }), "colony.alpha = nan");
    po.algorithm = Algorithm::kOptimal;  // the optimum has no colony options to check
    EXPECT_NO_THROW(plan(lat, map, s, g, po));
  }
  {
    PlannerOptions po;
    po.algorithm = Algorithm::kAco;
    po.aco.zeta = 1;
    EXPECT_CONTAINS(thrown<InvalidInput>([&] { plan(lat, map, s, g, po); }), "aco.zeta = 1");
  }
  {
    PlannerOptions po;
    po.colony.ants = 1;  // in range for ACO, but exclusion (eq. 7) needs another ant
    EXPECT_CONTAINS(thrown<InvalidInput>([&] { plan(lat, map, s, g, po); }),
                    "ants = 1 is out of range for IACO");
    po.algorithm = Algorithm::kAco;
    po.colony.ants = 1;
    EXPECT_NO_THROW(plan(lat, map, s, g, po));
  }
  {
    PlannerOptions po;
    po.search.window_lateral = -1;
    EXPECT_CONTAINS(thrown<InvalidInput>([&] { plan(lat, map, s, g, po); }),
                    "search.window_lateral = -1");
    SearchOptions so;
    so.w_goal = -2;
    EXPECT_CONTAINS(thrown<InvalidInput>([&] { SearchGraph(lat, map, s, g, so); }),
                    "search.w_goal = -2");
  }
  {
    const SearchGraph graph(lat, map, s, g, SearchOptions{});
    IacoOptions io;
    io.rho = 1;
    EXPECT_CONTAINS(thrown<InvalidInput>([&] { Iaco(graph, io); }), "iaco.rho = 1");
    AcoOptions ao;
    ao.iterations = 0;
    EXPECT_CONTAINS(thrown<InvalidInput>([&] { Aco(graph, ao); }), "aco.iterations = 0");
  }
  EXPECT_CONTAINS(thrown<InvalidInput>([] { parseAlgorithm("acs"); }), "'acs'");
  EXPECT_EQ(parseAlgorithm("aco"), Algorithm::kAco);
}

// --- endpoints and lattices --------------------------------------------------------------------

TEST(BadEndpoints, OutsideInfeasibleOrInOneColumn) {
  const LatticeGeometry geo = geometry(Index3(4, 3, 3));
  FeasibilityTensor f = allFeasible(geo.shape);
  f(2, 2, 2) = 0;
  const TensorMap map(geo, f);
  const Lattice lat = map.lattice();
  const SearchOptions so;
  auto graph = [&](Index3 s, Index3 g) {
    return [&lat, &map, &so, s, g] { SearchGraph(lat, map, s, g, so); };
  };
  std::string m = thrown<InvalidInput>(graph(Index3(-1, 0, 0), Index3(3, 0, 0)));
  EXPECT_CONTAINS(m, "start index (-1, 0, 0) is outside the lattice");
  EXPECT_CONTAINS(m, "0 .. (3, 2, 2)");
  m = thrown<InvalidInput>(graph(Index3(0, 0, 0), Index3(3, 0, 3)));
  EXPECT_CONTAINS(m, "goal index (3, 0, 3) is outside the lattice");
  m = thrown<InvalidInput>(graph(Index3(0, 0, 0), Index3(2, 2, 2)));
  EXPECT_CONTAINS(m, "goal index (2, 2, 2)");
  EXPECT_CONTAINS(m, "infeasible");
  m = thrown<InvalidInput>(graph(Index3(1, 1, 0), Index3(1, 1, 2)));
  EXPECT_CONTAINS(m, "same vertical column");
}

TEST(BadEndpoints, WorldPositionsSnapOrExplainWhyNot) {
  BathymetryGrid grid = flatGrid(5, 5, -100, 100);  // x, y in 0 .. 500 m, seabed at −100 m
  grid.elevation(4, 4) = -10;
  const BathymetryMap map(grid);
  const Lattice lat = Lattice::fromMap(map, map.defaultGeometry(11));  // levels every 10 m
  EXPECT_TRUE((snapToLattice(lat, map, Vec3(52, 148, -52), "start") == Index3(0, 1, 5)).all());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_CONTAINS(
      thrown<InvalidInput>([&] { snapToLattice(lat, map, Vec3(nan, 0, -50), "start"); }),
      "start (nan, 0, -50) is not a finite position");
  std::string m =
      thrown<InvalidInput>([&] { snapToLattice(lat, map, Vec3(2000, 50, -50), "goal"); });
  EXPECT_CONTAINS(m, "goal (2000, 50, -50) is outside the lattice");
  EXPECT_CONTAINS(m, "allowed x 0 .. 500");
  m = thrown<InvalidInput>([&] { snapToLattice(lat, map, Vec3(250, 250, -120), "start"); });
  EXPECT_CONTAINS(m, "outside the lattice");  // below the lowest level
  m = thrown<InvalidInput>([&] { snapToLattice(lat, map, Vec3(450, 450, -50), "goal"); });
  EXPECT_CONTAINS(m, "goal (450, 450, -50) snaps to node (4, 4, 5)");
  EXPECT_CONTAINS(m, "inside the seabed (seabed at z = -10 m)");
  m = thrown<InvalidInput>([&] { snapToLattice(lat, map, Vec3(250, 250, -100), "start"); });
  EXPECT_CONTAINS(m, "inside the seabed");  // exactly on the seabed is not free
}

TEST(BadLattice, GeometryAndTensorAreChecked) {
  LatticeGeometry g = geometry(Index3(3, 3, 3));
  g.spacing.y() = 0;
  EXPECT_CONTAINS(thrown<InvalidInput>([&] { g.validate(); }), "spacing (1, 0, 1) is invalid");
  g = geometry(Index3(3, 0, 3));
  EXPECT_CONTAINS(thrown<InvalidInput>([&] { g.validate(); }), "shape (3, 0, 3) is invalid");
  g = geometry(Index3(3, 3, 3));
  g.origin.z() = std::numeric_limits<double>::infinity();
  EXPECT_CONTAINS(thrown<InvalidInput>([&] { g.validate(); }), "origin (0, 0, inf) is not finite");
  g = geometry(Index3(3, 3, 3));
  EXPECT_CONTAINS(thrown<InvalidInput>([&] { Lattice(g, allFeasible(Index3(3, 2, 3))); }),
                  "do not match the lattice shape (3, 3, 3)");
  const BathymetryMap map(flatGrid(4, 4, -50));
  EXPECT_CONTAINS(thrown<InvalidInput>([&] { map.defaultGeometry(1); }),
                  "levels = 1 is out of range");
  EXPECT_CONTAINS(thrown<InvalidInput>([&] { map.geometryWithSpacing(Vec3(10, -1, 5)); }),
                  "spacing (10, -1, 5) is invalid");
  EXPECT_CONTAINS(thrown<MapError>([] { BathymetryMap(flatGrid(4, 4, 20)).defaultGeometry(); }),
                  "not below sea level");
  BathymetryOptions bo;
  bo.clearance = -1;
  EXPECT_CONTAINS(thrown<InvalidInput>([&] { BathymetryMap(flatGrid(4, 4, -50), bo); }),
                  "map.clearance = -1");
}

// --- malformed .asc files ----------------------------------------------------------------------

const char* kHeader3x2 =
    "ncols 3\nnrows 2\nxllcorner 1000\nyllcorner 2000\ncellsize 10\nNODATA_value -9999\n";

TEST(BadAscFiles, EachDefectIsAMapErrorNamingFileAndProblem) {
  const TempDir dir("asc");
  struct Bad {
    const char* name;
    std::string content;
    const char* expected;
  };
  const std::string h = kHeader3x2;
  const Bad cases[] = {
      {"no_header.asc", "-1 -2 -3\n-4 -5 -6\n", "no header"},
      {"non_numeric.asc", h + "-1 -2 -3\n-4 abc -6\n",
       "value 'abc' at row 2, column 2 is not a number"},
      {"too_few.asc", h + "-1 -2 -3\n-4 -5\n", "expected 6 values, found 5"},
      {"too_many.asc", h + "-1 -2 -3\n-4 -5 -6 -7\n", "more values than ncols × nrows = 6"},
      {"cellsize_zero.asc",
       "ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 0\n-1 -2 -3\n-4 -5 -6\n",
       "cellsize = 0"},
      {"cellsize_negative.asc",
       "ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize -5\n-1 -2 -3\n-4 -5 -6\n",
       "cellsize = -5"},
      {"cellsize_text.asc",
       "ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize ten\n-1 -2 -3\n-4 -5 -6\n",
       "header 'cellsize' has a non-numeric value 'ten'"},
      {"cellsize_missing.asc", "ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\n-1 -2 -3\n-4 -5 -6\n",
       "cellsize = nan"},
      {"all_nodata.asc", h + "-9999 -9999 -9999\n-9999 -9999 -9999\n", "every cell is NODATA"},
      {"ncols_fraction.asc",
       "ncols 2.5\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n-1 -2\n-3 -4\n", "ncols = 2.5"},
      {"nrows_zero.asc", "ncols 2\nnrows 0\nxllcorner 0\nyllcorner 0\ncellsize 1\n", "nrows = 0"},
      {"no_corner.asc", "ncols 2\nnrows 1\nyllcorner 0\ncellsize 1\n-1 -2\n", "xllcorner"},
      {"unknown_key.asc", "ncols 2\nnrows 1\nzllcorner 0\n", "unknown header key 'zllcorner'"},
      {"infinite.asc", h + "-1 -2 -3\n-4 inf -6\n", "value 'inf' at row 2, column 2 is not finite"},
      {"empty.asc", "", "no header"},
  };
  for (const Bad& c : cases) {
    const std::string path = dir.file(c.name, c.content);
    const std::string m = thrown<MapError>([&] { readEsriAscii(path); });
    SCOPED_TRACE(c.name);
    EXPECT_CONTAINS(m, path);
    EXPECT_CONTAINS(m, c.expected);
  }
  EXPECT_CONTAINS(thrown<MapError>([&] { readEsriAscii(dir.path("missing.asc")); }), "cannot open");
}

TEST(BadAscFiles, SpecialFilesAreRefusedByNameAtOnce) {
  // Issue 25: /dev/zero behind a .asc link was read as one endless header token (3.25 GB in
  // 20 s); a FIFO blocked in open(). Each is refused by kind before a byte is read.
  const TempDir dir("asc_special");
  for (const SpecialFile& f : makeSpecialFiles(dir.path("s"), ".asc")) {
    SCOPED_TRACE(f.path);
    const auto t0 = std::chrono::steady_clock::now();
    const std::string m = thrown<MapError>([&] { readEsriAscii(f.path); });
    EXPECT_CONTAINS(m, f.path);
    EXPECT_CONTAINS(m, f.kind);
    EXPECT_CONTAINS(m, "allowed a regular file");
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.0);
  }
}

TEST(BadAscFiles, TokensAreBoundedAndThePrjMustBeARegularFile) {
  const TempDir dir("asc_tokens");
  // A header key or value, or a cell, of 100,000 characters: refused at 256, never slurped.
  const std::string longText(100000, '7');
  for (const std::string& content :
       {std::string(100000, 'n'), "ncols " + longText + "\n",
        std::string(kHeader3x2) + "-1 -2 " + longText + "\n-4 -5 -6\n"}) {
    const std::string path = dir.file("long.asc", content);
    EXPECT_CONTAINS(thrown<MapError>([&] { readEsriAscii(path); }),
                    "a token longer than 256 characters");
  }
  // A .prj beside the grid that is a device, a directory or too large is refused by name, not
  // skipped (the grid would be planned without the CRS it states).
  const std::string grid = dir.file("g.asc", std::string(kHeader3x2) + "-1 -2 -3\n-4 -5 -6\n");
  std::filesystem::create_symlink("/dev/zero", dir.path("g.prj"));
  std::string m = thrown<MapError>([&] { readEsriAscii(grid); });
  EXPECT_CONTAINS(m, ".prj file '" + dir.path("g.prj") + "' is a character device");
  std::filesystem::remove(dir.path("g.prj"));
  dir.file("g.prj", std::string((1 << 20) + 1, ' '));
  m = thrown<MapError>([&] { readEsriAscii(grid); });
  EXPECT_CONTAINS(m, "bytes: allowed at most 1048576");
}

TEST(AscFiles, ValuesLandWhereTheHeaderSaysAndCentresWork) {
  const TempDir dir("asc");
  // Rows run north -> south: the first row is the northern one (j = nrows - 1).
  const std::string path = dir.file("ok.asc", std::string(kHeader3x2) + "-1 -2 -3\n-4 -5 -6\n");
  const BathymetryGrid g = readEsriAscii(path);
  EXPECT_EQ(g.ncols(), 3);
  EXPECT_EQ(g.nrows(), 2);
  EXPECT_EQ(g.elevation(0, 1), -1);
  EXPECT_EQ(g.elevation(2, 1), -3);
  EXPECT_EQ(g.elevation(0, 0), -4);
  EXPECT_EQ(g.elevation(2, 0), -6);
  EXPECT_EQ(g.xll, 1000);
  EXPECT_EQ(g.yll, 2000);
  EXPECT_EQ(g.seabed(1015, 2005), -5);  // centre of cell (1, 0)
  const std::string centred =
      dir.file("centre.asc", "ncols 2\nnrows 1\nxllcenter 5\nyllcenter 5\ncellsize 10\n-1 -2\n");
  const BathymetryGrid c = readEsriAscii(centred);
  EXPECT_EQ(c.xll, 0);
  EXPECT_EQ(c.yll, 0);
}

TEST(NoData, ColumnsOverNoDataAreInfeasible) {
  const TempDir dir("asc");
  const std::string path =
      dir.file("hole.asc",
               "ncols 5\nnrows 5\nxllcorner 0\nyllcorner 0\ncellsize 100\nNODATA_value -9999\n"
               "-100 -100 -100 -100 -100\n"
               "-100 -100 -100 -100 -100\n"
               "-100 -100 -9999 -100 -100\n"
               "-100 -100 -100 -100 -100\n"
               "-100 -100 -100 -100 -100\n");
  const BathymetryMap map(readEsriAscii(path));
  EXPECT_TRUE(std::isnan(map.grid().elevation(2, 2)));
  const Lattice lat = Lattice::fromMap(map, map.defaultGeometry(6));
  for (int k = 0; k < 6; ++k) {
    EXPECT_FALSE(lat.feasible(Index3(2, 2, k))) << "level " << k;
    // Free water over the cells on every side of the hole.
    if (k > 0) {
      for (const Index3& n : {Index3(0, 0, k), Index3(4, 4, k), Index3(0, 4, k), Index3(4, 0, k)})
        EXPECT_TRUE(lat.feasible(n)) << detail::str(n);
    }
  }
  EXPECT_CONTAINS(map.whyNotFree(lat.position(Index3(2, 2, 3))), "NODATA");
  EXPECT_CONTAINS(
      thrown<InvalidInput>([&] { snapToLattice(lat, map, Vec3(250, 250, -40), "goal"); }),
      "NODATA");
  // A segment over the hole is not free; planning around it still works.
  EXPECT_FALSE(map.isSegmentFree(Vec3(50, 250, -40), Vec3(450, 250, -40)));
  PlannerOptions po;
  po.algorithm = Algorithm::kOptimal;
  const PlanResult r = plan(lat, map, Index3(0, 2, 3), Index3(4, 2, 3), po);
  EXPECT_TRUE(validPath(r, lat, map, po.search, Index3(0, 2, 3), Index3(4, 2, 3)));
  for (const Index3& n : r.indices) EXPECT_FALSE(n[0] == 2 && n[1] == 2);
}

TEST(NoData, NeighboursOfAHoleAreTreatedAlikeOnEverySide) {
  // The seabed at a cell centre is that cell's own value, whichever side the NODATA cell lies on:
  // a hole must not remove the cells to its west and south while keeping those to its east and
  // north.
  BathymetryGrid g = flatGrid(5, 5, -100, 100);
  g.elevation(2, 2) = std::numeric_limits<double>::quiet_NaN();
  const BathymetryMap map(g);
  for (const auto& c :
       std::vector<std::pair<int, int>>{{1, 2}, {3, 2}, {2, 1}, {2, 3}, {1, 1}, {3, 3}}) {
    const double x = 100 * c.first + 50, y = 100 * c.second + 50;
    EXPECT_EQ(g.seabed(x, y), -100) << "cell (" << c.first << ", " << c.second << ")";
    EXPECT_TRUE(map.isFree(Vec3(x, y, -50))) << "cell (" << c.first << ", " << c.second << ")";
  }
  EXPECT_TRUE(std::isnan(g.seabed(250, 250)));
  EXPECT_TRUE(std::isnan(g.seabed(200, 250)));  // between the hole and a neighbour
  EXPECT_TRUE(std::isnan(g.seabed(300, 250)));
}

}  // namespace
}  // namespace iaco3d::test
