// iaco3d_plan — plan on a map file from the command line; print a summary, write JSON.
//
// Exit codes: 0 a path was found, 2 bad input, 3 no path.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <optional>
#include <sstream>

#include "iaco3d/iaco3d.hpp"
#include "iaco3d/planners/presets.hpp"
#include "iaco3d/refine/refine.hpp"
#include "map_io.hpp"
#ifdef IACO3D_HAVE_OCTOMAP
#include "iaco3d/maps/octomap.hpp"
#endif

namespace {

using iaco3d::Index3;
using iaco3d::Vec3;
using Json = nlohmann::ordered_json;

constexpr int kExitOk = 0, kExitBadInput = 2, kExitNoPath = 3;

/// The command line, parsed.
struct Args {
  std::string map;
  std::string start, goal, startIndex, goalIndex, spacing, json;
  int levels = 11;
  int runs = 1;
  bool optionsTable = false;
  iaco3d::PlannerOptions planner;
  iaco3d::BathymetryOptions bathy;
  iaco3d::RefineOptions refine;      ///< path refinement and vehicle limits (refine.hpp)
  std::string boundsMin, boundsMax;  ///< OctoMap planning region (default: the tree's known box)
#ifdef IACO3D_HAVE_OCTOMAP
  iaco3d::OctomapOptions octomap;
#endif
};

/// Parses "a,b,c" into three numbers; throws InvalidInput naming the option.
template <class T>
std::array<T, 3> parseTriple(const std::string& text, const char* option) {
  std::array<T, 3> out{};
  std::stringstream ss(text);
  std::string part;
  int n = 0;
  while (std::getline(ss, part, ',')) {
    if (n == 3) break;
    std::size_t used = 0;
    try {
      if constexpr (std::is_integral_v<T>)
        out[n] = T(std::stoll(part, &used));
      else
        out[n] = T(std::stod(part, &used));
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != part.size())
      throw iaco3d::InvalidInput(std::string(option) + " '" + text + "': '" + part +
                                 "' is not a number");
    ++n;
  }
  if (n != 3 || ss.rdbuf()->in_avail() > 0 || std::count(text.begin(), text.end(), ',') != 2)
    throw iaco3d::InvalidInput(std::string(option) + " '" + text +
                               "' must be three comma-separated numbers X,Y,Z");
  return out;
}

Vec3 parseVec(const std::string& t, const char* o) {
  const auto a = parseTriple<double>(t, o);
  const Vec3 v(a[0], a[1], a[2]);
  if (!v.allFinite()) throw iaco3d::InvalidInput(std::string(o) + " '" + t + "' is not finite");
  return v;
}
Index3 parseIndex(const std::string& t, const char* o) {
  const auto a = parseTriple<long long>(t, o);
  for (long long x : a)
    if (x < -1000000000LL || x > 1000000000LL)
      throw iaco3d::InvalidInput(std::string(o) + " '" + t + "' is out of range");
  return Index3(int(a[0]), int(a[1]), int(a[2]));
}

std::string flagName(const char* field) {
  std::string s = field;
  std::replace(s.begin(), s.end(), '_', '-');
  if (s == "time-limit-s") s = "time-limit";
  return "--" + s;
}

/// The flag that turns off a switch which defaults to on: edge_check -> --no-edge-check.
std::string switchName(const char* field) { return "--no-" + flagName(field).substr(2); }

/// Registers one option of an Options table as a CLI flag; a switch that defaults to on
/// (edge_check, smoothing, ...) becomes --no-NAME.
template <class T>
void addTableOption(CLI::App& app, T& value, const iaco3d::FieldInfo& f,
                    const std::string& helpPrefix = "") {
  std::string help = helpPrefix + f.help;
  if (f.unit[0]) help += std::string(" [") + f.unit + "]";
  if constexpr (std::is_same_v<T, bool>) {
    app.add_flag_callback(
        switchName(f.name), [&value] { value = false; }, "do not " + help);
  } else if constexpr (std::is_enum_v<T>) {
    std::map<std::string, T> m;
    for (std::size_t i = 0; i < f.choices.size(); ++i) m[f.choices[i]] = T(i);
    app.add_option(flagName(f.name), value, help)
        ->transform(CLI::CheckedTransformer(m, CLI::ignore_case))
        ->default_str(f.choices[std::size_t(value)]);
  } else {
    app.add_option(flagName(f.name), value, help)->capture_default_str();
  }
}

/// Registers every planner option from the Options tables.
void addPlannerOptions(CLI::App& app, iaco3d::PlannerOptions& po, iaco3d::BathymetryOptions& bo,
                       iaco3d::RefineOptions& ro) {
  auto add = [&app](auto& value, const iaco3d::FieldInfo& f) { addTableOption(app, value, f); };
  po.visit(add);
  bo.visit(add);
  ro.visit(add);
}

/// Markdown table of every option, generated from the Options structs (README).
void printOptionsTable() {
  iaco3d::PlannerOptions po;
  iaco3d::BathymetryOptions bo;
  std::cout << "| option | default | unit | allowed | meaning |\n|---|---|---|---|---|\n";
  auto row = [](auto& value, const iaco3d::FieldInfo& f) {
    using T = std::decay_t<decltype(value)>;
    std::string def, allowed, flag = flagName(f.name);
    if constexpr (std::is_same_v<T, bool>) {
      def = value ? "on" : "off";
      allowed = "on/off";
      flag = switchName(f.name);
    } else if constexpr (std::is_enum_v<T>) {
      def = f.choices[std::size_t(value)];
      for (std::size_t i = 0; i < f.choices.size(); ++i)
        allowed += std::string(i ? ", " : "") + f.choices[i];
    } else {
      def = iaco3d::detail::str(value);
      allowed = iaco3d::detail::str(f.min) + " .. " + iaco3d::detail::str(f.max);
    }
    std::cout << "| `" << flag << "` (`" << f.name << "`) | " << def << " | " << f.unit << " | "
              << allowed << " | " << f.help << " |\n";
  };
  po.visit(row);
  bo.visit(row);
  iaco3d::RefineOptions ro;
  ro.visit(row);
#ifdef IACO3D_HAVE_OCTOMAP
  iaco3d::OctomapOptions oo;
  oo.visit([&row](auto& value, const iaco3d::FieldInfo& f) {
    if (std::string(f.name) != "clearance") row(value, f);  // shared with bathymetry
  });
#endif
}

Json pathJson(const iaco3d::PlanResult& r) {
  Json path = Json::array();
  for (std::size_t n = 0; n < r.indices.size(); ++n)
    path.push_back({{"index", {r.indices[n][0], r.indices[n][1], r.indices[n][2]}},
                    {"position", {r.positions[n].x(), r.positions[n].y(), r.positions[n].z()}}});
  return path;
}

/// Writes a file atomically (temporary file, then rename), so a failure loses no earlier result.
void writeFileAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out)
      throw iaco3d::InvalidInput("cannot write --json '" + path + "': cannot create " + tmp);
    out << text;
    out.flush();
    if (!out) throw iaco3d::InvalidInput("cannot write --json '" + path + "': write failed");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw iaco3d::InvalidInput("cannot write --json '" + path + "': " + ec.message());
}

template <class Map>
int runOnMap(const Args& a, const Map& map, const iaco3d::Lattice& lattice) {
  Index3 s, g;
  if (!a.startIndex.empty())
    s = parseIndex(a.startIndex, "--start-index");
  else
    s = iaco3d::snapToLattice(lattice, map, parseVec(a.start, "--start"), "start");
  if (!a.goalIndex.empty())
    g = parseIndex(a.goalIndex, "--goal-index");
  else
    g = iaco3d::snapToLattice(lattice, map, parseVec(a.goal, "--goal"), "goal");

  iaco3d::PlannerOptions po = a.planner;

  iaco3d::RefineOptions ro = a.refine;
  ro.validate();
  // The pitch limit sets the vertical move window, so every lattice step respects it.
  iaco3d::applyPitchWindow(po.search, lattice.geometry(), s, g, ro);
  po.validate();
  const iaco3d::SearchGraph graph(lattice, map, s, g, po.search);
  const iaco3d::PlanResult opt = iaco3d::planOptimal(graph);
  const auto& geo = lattice.geometry();

  Json doc;
  doc["algorithm"] = iaco3d::toString(po.algorithm);
  doc["map"] = a.map;
  doc["lattice"] = {{"shape", {geo.shape[0], geo.shape[1], geo.shape[2]}},
                    {"origin", {geo.origin.x(), geo.origin.y(), geo.origin.z()}},
                    {"spacing", {geo.spacing.x(), geo.spacing.y(), geo.spacing.z()}}};
  doc["start_index"] = {s[0], s[1], s[2]};
  doc["goal_index"] = {g[0], g[1], g[2]};
  doc["main_axis"] =
      std::string(graph.sign() > 0 ? "+" : "-") + (graph.axis() == iaco3d::Axis::kX ? "x" : "y");
  doc["graph"] = {{"live_nodes", graph.liveNodeCount()},
                  {"edges", graph.edgeCount()},
                  {"build_time_s", graph.buildTime()},
                  {"edge_check", po.search.edge_check}};
  Json options;
  po.visit([&options](auto& value, const iaco3d::FieldInfo& f) {
    using T = std::decay_t<decltype(value)>;
    if constexpr (std::is_enum_v<T>)
      options[f.name] = f.choices[std::size_t(value)];
    else if constexpr (std::is_floating_point_v<T>) {
      if (std::isfinite(value))
        options[f.name] = value;
      else
        options[f.name] = nullptr;  // no time limit
    } else
      options[f.name] = value;
  });
  iaco3d::BathymetryOptions bo = a.bathy;
  bo.visit([&options](auto& value, const iaco3d::FieldInfo& f) { options[f.name] = value; });
  ro.visit([&options](auto& value, const iaco3d::FieldInfo& f) { options[f.name] = value; });
  doc["options"] = options;

  if (!graph.reachable()) {
    std::cout << "no path: " << opt.message << " (start " << iaco3d::detail::str(s) << ", goal "
              << iaco3d::detail::str(g) << ")\n";
    const std::string pitch =
        ro.limitsPitch()
            ? iaco3d::pitchConflict(geo, s, g, po.search.window_vertical, ro.max_pitch_deg)
            : std::string();
    if (!pitch.empty()) std::cout << "the vehicle's pitch limit rules it out: " << pitch << "\n";
    doc["limits_message"] = pitch;
    doc["runs"] = Json::array();
    doc["status"] = "no_path";
    doc["optimum_length_m"] = nullptr;
    if (!a.json.empty()) writeFileAtomically(a.json, doc.dump(1) + "\n");
    return kExitNoPath;
  }

  const int runs = po.algorithm == iaco3d::Algorithm::kOptimal ? 1 : a.runs;
  Json jruns = Json::array();
  std::vector<double> lengths, times, refinedLengths;
  std::cout << "iaco3d_plan: " << iaco3d::toString(po.algorithm) << " on " << a.map << ", lattice "
            << geo.shape[0] << "x" << geo.shape[1] << "x" << geo.shape[2] << ", start "
            << iaco3d::detail::str(s) << " -> goal " << iaco3d::detail::str(g) << " along "
            << doc["main_axis"].get<std::string>() << "\n";
  for (int r = 0; r < runs; ++r) {
    iaco3d::PlannerOptions run = po;
    const std::uint64_t seed = po.colony.seed + std::uint64_t(r);
    run.colony.seed = seed;
    const iaco3d::PlanResult res =
        po.algorithm == iaco3d::Algorithm::kOptimal ? opt : iaco3d::plan(graph, run);
    lengths.push_back(res.length_m);
    times.push_back(res.time_s);
    Json jr;
    jr["seed"] = seed;
    jr["status"] = iaco3d::toString(res.status);
    jr["length_m"] = res.length_m;
    jr["gap"] = res.length_m / opt.length_m - 1.0;
    jr["time_s"] = res.time_s;
    jr["iterations"] = res.iterations;
    jr["ant_steps"] = res.ant_steps;
    jr["path"] = pathJson(res);
    // The refined path: same point form, no lattice index (its points are off the lattice).
    const iaco3d::RefinedPath ref =
        res ? iaco3d::refinePath(map, res.positions, ro) : iaco3d::RefinedPath{};
    Json refined = Json::array();
    for (const Vec3& p : ref.positions) refined.push_back({{"position", {p.x(), p.y(), p.z()}}});
    jr["refined_status"] = iaco3d::toString(ref.status);
    if (!ref.message.empty()) jr["refined_message"] = ref.message;
    if (ref)
      jr["refined_length_m"] = ref.length_m;
    else
      jr["refined_length_m"] = nullptr;
    jr["refine_time_s"] = ref.time_s;
    jr["refined_path"] = refined;
    if (ref) refinedLengths.push_back(ref.length_m);
    jr["history"] = res.history;
    jruns.push_back(jr);
    std::printf("  run %d seed %llu: %s, length %.4f km, gap to optimum %+.3f %%, %.3f ms\n", r + 1,
                (unsigned long long)seed, iaco3d::toString(res.status), res.length_m / 1000,
                100 * (res.length_m / opt.length_m - 1), 1000 * res.time_s);
    if (ref)
      std::printf("    refined: %.4f km (%+.3f %% vs lattice path), %zu points, %.3f ms\n",
                  ref.length_m / 1000, 100 * (ref.length_m / res.length_m - 1),
                  ref.positions.size(), 1000 * ref.time_s);
    else
      std::printf("    refined: none: %s\n", ref.message.c_str());
  }
  const double mean = std::accumulate(lengths.begin(), lengths.end(), 0.0) / lengths.size();
  const double meanT = std::accumulate(times.begin(), times.end(), 0.0) / times.size();
  doc["runs"] = jruns;
  doc["summary"] = {{"mean_length_m", mean},
                    {"min_length_m", *std::min_element(lengths.begin(), lengths.end())},
                    {"max_length_m", *std::max_element(lengths.begin(), lengths.end())},
                    {"mean_time_s", meanT},
                    {"mean_gap", mean / opt.length_m - 1}};
  if (!refinedLengths.empty())
    doc["summary"]["mean_refined_length_m"] =
        std::accumulate(refinedLengths.begin(), refinedLengths.end(), 0.0) / refinedLengths.size();
  else
    doc["summary"]["mean_refined_length_m"] = nullptr;
  doc["optimum_length_m"] = opt.length_m;
  doc["optimum_time_s"] = opt.time_s;
  std::printf(
      "%s mean length %.4f km over %d run(s); exact optimum on this lattice %.4f km "
      "(gap %+.3f %%); mean time %.3f ms\n",
      iaco3d::toString(po.algorithm), mean / 1000, runs, opt.length_m / 1000,
      100 * (mean / opt.length_m - 1), 1000 * meanT);
  if (!a.json.empty()) {
    writeFileAtomically(a.json, doc.dump(1) + "\n");
    std::cout << "wrote " << a.json << "\n";
  }
  // With vehicle limits set, a lattice path that no refinement can bring within them is no path.
  if (refinedLengths.empty() && (ro.limitsPitch() || (ro.smoothing && ro.min_turn_radius_m > 0))) {
    std::cout << "no path meets the vehicle limits (max_pitch_deg " << ro.max_pitch_deg
              << ", min_turn_radius_m " << ro.min_turn_radius_m << ")\n";
    return kExitNoPath;
  }
  return kExitOk;
}

#ifdef IACO3D_HAVE_OCTOMAP
/// Registers the OctoMap options (those a map source shares, --clearance, are registered once).
void addOctomapOptions(CLI::App& app, iaco3d::OctomapOptions& oo) {
  oo.visit([&app](auto& value, const iaco3d::FieldInfo& f) {
    if (!app.get_option_no_throw(flagName(f.name))) addTableOption(app, value, f, "OctoMap maps: ");
  });
}

/// Plans on an OctoMap tree (.bt / .ot): --clearance applies to it, --min-depth and --levels
/// do not (a tree has no sea surface); the lattice covers --bounds-min/--bounds-max or the tree's
/// known box, every --spacing metres or at the tree's resolution.
int runOnOctomap(const Args& a) {
  if (a.bathy.min_depth != 0)
    throw iaco3d::InvalidInput("--min-depth applies to bathymetry maps only, not to the octree '" +
                               a.map + "'");
  iaco3d::OctomapOptions oo = a.octomap;
  oo.clearance = a.bathy.clearance;
  oo.validate();
  std::optional<iaco3d::Box3> bounds;
  if (a.boundsMin.empty() != a.boundsMax.empty())
    throw iaco3d::InvalidInput("give both --bounds-min and --bounds-max, or neither");
  if (!a.boundsMin.empty())
    bounds =
        iaco3d::Box3{parseVec(a.boundsMin, "--bounds-min"), parseVec(a.boundsMax, "--bounds-max")};
  const iaco3d::OctomapMap map(iaco3d::readOcTree(a.map), oo, bounds);
  const iaco3d::LatticeGeometry geo =
      a.spacing.empty() ? map.defaultGeometry()
                        : map.geometryWithSpacing(parseVec(a.spacing, "--spacing"));
  return runOnMap(a, map, map.lattice(geo));
}
#endif

int run(const Args& a) {
  if (a.map.empty()) throw iaco3d::InvalidInput("--map is required");
  if (a.start.empty() == a.startIndex.empty())
    throw iaco3d::InvalidInput("give exactly one of --start X,Y,Z or --start-index I,J,K");
  if (a.goal.empty() == a.goalIndex.empty())
    throw iaco3d::InvalidInput("give exactly one of --goal X,Y,Z or --goal-index I,J,K");
  if (a.runs < 1 || a.runs > 100000)
    throw iaco3d::InvalidInput("--runs " + std::to_string(a.runs) +
                               " is out of range: allowed 1 .. 100000");
  const std::string ext = iaco3d::lowerExtension(a.map);
  if (ext == "bt" || ext == "ot") {
#ifdef IACO3D_HAVE_OCTOMAP
    return runOnOctomap(a);
#else
    throw iaco3d::InvalidInput("'" + a.map +
                               "' is an OctoMap tree, but this iaco3d_plan was built "
                               "without OctoMap (install liboctomap-dev and rebuild)");
#endif
  }
  if (!a.boundsMin.empty() || !a.boundsMax.empty())
    throw iaco3d::InvalidInput("--bounds-min/--bounds-max apply to OctoMap trees (.bt, .ot) only");
  iaco3d::BathymetryOptions bo = a.bathy;
  bo.validate();
  const iaco3d::BathymetryMap map(iaco3d::readBathymetry(a.map), bo);
  iaco3d::LatticeGeometry geo;
  if (a.spacing.empty())
    geo = map.defaultGeometry(a.levels);
  else
    geo = map.geometryWithSpacing(parseVec(a.spacing, "--spacing"));
  const iaco3d::Lattice lattice = iaco3d::Lattice::fromMap(map, geo);
  return runOnMap(a, map, lattice);
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  CLI::App app{
      "iaco3d_plan: 3D underwater path planning with IACO, classic ACO or the exact "
      "lattice optimum.\nExit codes: 0 path found, 2 bad input, 3 no path."};
  app.add_option("--map", a.map,
                 "bathymetry grid (.asc; .tif/.nc through GDAL) or OctoMap tree (.bt, .ot)");
  app.add_option("--start", a.start, "start X,Y,Z in the map's CRS [m], z = elevation (up)");
  app.add_option("--goal", a.goal, "goal X,Y,Z [m]");
  app.add_option("--start-index", a.startIndex, "start as lattice index I,J,K");
  app.add_option("--goal-index", a.goalIndex, "goal as lattice index I,J,K");
  app.add_option("--spacing", a.spacing,
                 "lattice spacing DX,DY,DZ [m] (default: the map's cells, --levels)");
  app.add_option("--levels", a.levels, "depth levels NZ of the default lattice")
      ->capture_default_str();
  app.add_option("--runs", a.runs, "colonies to run, with seeds S, S+1, ...")
      ->capture_default_str();
  app.add_option("--json", a.json, "write the result as JSON to this file");
  app.add_flag("--options-table", a.optionsTable,
               "print every option as a Markdown table and exit");
  // --preset sets every planner option first; the other flags then override single options.
  std::string presetName = "default";
  for (int n = 1; n < argc; ++n) {
    const std::string arg = argv[n];
    if (arg == "--preset" && n + 1 < argc)
      presetName = argv[n + 1];
    else if (arg.rfind("--preset=", 0) == 0)
      presetName = arg.substr(9);
  }
  try {
    a.planner = iaco3d::preset(presetName);
  } catch (const iaco3d::InvalidInput& e) {
    std::cerr << "iaco3d_plan: bad input: " << e.what() << "\n";
    return kExitBadInput;
  }
  app.add_option("--preset", presetName,
                 "named configuration applied before the other options: paper (Table 1, eq. 1-15 "
                 "as printed) or default (the library defaults)")
      ->capture_default_str();
  addPlannerOptions(app, a.planner, a.bathy, a.refine);
  app.add_option("--bounds-min", a.boundsMin,
                 "OctoMap maps: planning region corner XMIN,YMIN,ZMIN [m] (default: the tree's "
                 "known box)");
  app.add_option("--bounds-max", a.boundsMax,
                 "OctoMap maps: planning region corner XMAX,YMAX,ZMAX [m]");
#ifdef IACO3D_HAVE_OCTOMAP
  addOctomapOptions(app, a.octomap);
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : kExitBadInput;
  }
  if (a.optionsTable) {
    printOptionsTable();
    return kExitOk;
  }
  try {
    return run(a);
  } catch (const iaco3d::InvalidInput& e) {
    std::cerr << "iaco3d_plan: bad input: " << e.what() << "\n";
  } catch (const iaco3d::MapError& e) {
    std::cerr << "iaco3d_plan: bad map: " << e.what() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "iaco3d_plan: error: " << e.what() << "\n";
  }
  return kExitBadInput;
}
