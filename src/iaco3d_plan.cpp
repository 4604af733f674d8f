// iaco3d_plan — plan on a map file from the command line; print a summary, write JSON.
//
// Exit codes: 0 a path was found (status success, or timed_out with the best path so far),
// 1 internal error, 2 bad input, 3 no path, 4 output not written, 5 the time limit ended
// before any path (docs/reliability.md).
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <optional>
#include <sstream>

#include <unistd.h>

#include "currents_cli.hpp"  // issue 21
#include "iaco3d/iaco3d.hpp"
#include "map_sources.hpp"

namespace {

using iaco3d::Index3;
using iaco3d::Vec3;
using Json = nlohmann::ordered_json;

/// Exit codes: 0 a path, 1 an internal error (a bug: please report it), 2 bad input (options,
/// endpoints, map files), 3 no path, 4 the output could not be written, 5 the time limit ran
/// out before any path (status timed_out with no path: not "no path exists", which is 3; a
/// timed_out request with a path exits 0).
constexpr int kExitOk = 0, kExitInternal = 1, kExitBadInput = 2, kExitNoPath = 3, kExitIo = 4,
              kExitTimedOut = 5;

/// Output that cannot be written (tier 1, but not the user's input: exit 4).
struct IoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The command line, parsed. The front end only parses and formats: every stage of the request
/// is iaco3d::planRequest (request.hpp), every map file goes through the registry
/// (map_sources.hpp).
struct Args {
  std::string start, goal, startIndex, goalIndex, spacing, json;
  double toleranceM = 0;  ///< --tolerance-m: how far an end may be from its lattice node
  int runs = 1;
  bool optionsTable = false;
  iaco3d::MapSourceOptions map;      ///< the file and every map source's options
  iaco3d::RequestOptions request;    ///< planner options, refinement, vehicle limits, vehicle
  std::string boundsMin, boundsMax;  ///< OctoMap planning region (default: the tree's known box)
  iaco3d::CurrentsCli currents;      ///< --currents and its reader (issue 21, currents_cli.hpp)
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

/// The choices of an enum option, for help and errors: "iaco, aco, optimal".
std::string choiceList(const iaco3d::FieldInfo& f) {
  std::string s;
  for (std::size_t i = 0; i < f.choices.size(); ++i) s += std::string(i ? ", " : "") + f.choices[i];
  return s;
}

/// Registers one option of an Options table as a CLI flag; a switch that defaults to on
/// (edge_check, smoothing, ...) becomes --no-NAME.
template <class T>
void addTableOption(CLI::App& app, T& value, const iaco3d::FieldInfo& f) {
  std::string help = f.help;
  if (f.unit[0]) help += std::string(" [") + f.unit + "]";
  if constexpr (std::is_same_v<T, bool>) {
    if (value)  // a switch that defaults to on: --no-NAME
      app.add_flag_callback(
          switchName(f.name), [&value] { value = false; }, "do not " + help);
    else
      app.add_flag_callback(
          flagName(f.name), [&value] { value = true; }, help);
  } else if constexpr (std::is_enum_v<T>) {
    const iaco3d::FieldInfo info = f;
    app.add_option_function<std::string>(
           flagName(f.name),
           [&value, info](const std::string& text) {
             for (std::size_t i = 0; i < info.choices.size(); ++i)
               if (text == info.choices[i]) {
                 value = T(i);
                 return;
               }
             throw iaco3d::InvalidInput(flagName(info.name) + " '" + text +
                                        "' is not allowed: allowed " + choiceList(info));
           },
           help + " (" + choiceList(f) + ")")
        ->default_str(f.choices[std::size_t(value)]);
  } else if constexpr (std::is_unsigned_v<T>) {
    // Read exactly from the digits (CLI11 would wrap "-1" round to 2^64 - 1 and clamp
    // 2^64 to 2^64 - 1): the full range 0 .. 2^64 - 1, a refused value quoted as written.
    const iaco3d::FieldInfo info = f;
    app.add_option_function<std::string>(
           flagName(f.name),
           [&value, info](const std::string& text) {
             value = iaco3d::detail::parseUnsigned<T>(text, flagName(info.name), info);
           },
           help)
        ->default_str(std::to_string(value));
  } else {
    app.add_option(flagName(f.name), value, help)->capture_default_str();
  }
}

/// Every option a request takes, in the order of the README table: planner, map, refinement,
/// then the vehicle and the currents file's reader (issue 21: used with --currents only).
template <class V>
void visitOptions(iaco3d::PlannerOptions& po, iaco3d::MapSourceOptions& mo,
                  iaco3d::RefineOptions& ro, iaco3d::VehicleOptions& vo,
                  iaco3d::CurrentsFileOptions& co, V&& v) {
  po.visit(v);
  mo.visit(v);
  ro.visit(v);
  vo.visit(v);
  co.visit(v);
}

/// Markdown table of every option, generated from the Options structs (README).
void printOptionsTable() {
  iaco3d::PlannerOptions po;
  iaco3d::MapSourceOptions mo;
  iaco3d::RefineOptions ro;
  iaco3d::VehicleOptions vo;
  iaco3d::CurrentsFileOptions co;
  std::cout << "| option | default | unit | allowed | meaning |\n|---|---|---|---|---|\n";
  visitOptions(po, mo, ro, vo, co, [](auto& value, const iaco3d::FieldInfo& f) {
    using T = std::decay_t<decltype(value)>;
    std::string def, allowed, flag = flagName(f.name);
    if constexpr (std::is_same_v<T, bool>) {
      def = value ? "on" : "off";
      allowed = "on/off";
      if (value) flag = switchName(f.name);
    } else if constexpr (std::is_enum_v<T>) {
      def = f.choices[std::size_t(value)];
      allowed = choiceList(f);
    } else {
      def = std::is_integral_v<T> ? std::to_string(value) : iaco3d::detail::str(value);
      allowed = iaco3d::detail::rangeText<T>(f);
    }
    std::cout << "| `" << flag << "` (`" << f.name << "`) | " << def << " | " << f.unit << " | "
              << allowed << " | " << f.help << " |\n";
  });
}

Json vecJson(const Vec3& p) { return {p.x(), p.y(), p.z()}; }

Json pathJson(const iaco3d::PlanResult& r) {
  Json path = Json::array();
  for (std::size_t n = 0; n < r.positions.size(); ++n) {
    Json point = {{"position", vecJson(r.positions[n])}};
    if (n < r.indices.size())  // a path along a route has positions only (off the lattice)
      point["index"] = {r.indices[n][0], r.indices[n][1], r.indices[n][2]};
    path.push_back(point);
  }
  return path;
}

/// The global route of a request the plane lattice could not join (issue 9): the A* route and
/// its length (the route optimum, exact on the 26-connected lattice), the legs with their plane
/// directions and junctions, the exact optimum over the chained legs; or why no path exists.
/// `objective` (issue 21: a request on a current's time or energy, else null): each leg's exact
/// optimum's value in its units (s or J; null where it cannot be held) and its departure [s], and
/// their sum, the chained optimum's value.
Json routeJson(const iaco3d::RouteSummary& r, const char* objective) {
  Json j;
  j["status"] = iaco3d::toString(r.route.status);
  j["length_m"] = r.route ? Json(r.route.length_m) : Json(nullptr);
  j["chained_optimum_length_m"] = r.route ? Json(r.optimum_length_m) : Json(nullptr);
  j["time_s"] = r.build_time_s;
  Json legs = Json::array();
  for (const iaco3d::RouteLeg& leg : r.legs)
    legs.push_back(
        {{"kind", leg.plane_lattice ? "plane_lattice" : "straight"},
         {"direction", vecJson(leg.direction)},
         {"heading_deg", std::atan2(leg.direction.y(), leg.direction.x()) * 180 / iaco3d::kPi},
         {"from", vecJson(leg.from)},
         {"to", vecJson(leg.to)},
         {"lattice_shape", {leg.shape[0], leg.shape[1], leg.shape[2]}},
         {"optimum_m", leg.optimum_m}});
  if (objective) {  // issue 21: the legs' optima on the objective, each leaving as the chain does
    j["objective"] = objective;
    j["chained_optimum_value"] = iaco3d::detail::finiteOrNull(r.optimum_value);
    for (std::size_t k = 0; k < r.legs.size(); ++k) {
      legs[k]["optimum_value"] = iaco3d::detail::finiteOrNull(r.legs[k].optimum_value);
      legs[k]["depart_s"] = r.legs[k].depart_s;
    }
  }
  j["legs"] = legs;
  Json path = Json::array();
  for (const Vec3& p : r.route.positions) path.push_back(vecJson(p));
  j["path"] = path;
  if (!r.route) {
    j["message"] = r.route.message;
    j["component_nodes"] = r.route.component;
    if (r.route.component > 0)
      j["nearest_reachable_index"] = {r.route.nearest[0], r.route.nearest[1], r.route.nearest[2]};
    j["nearest_gap_m"] = iaco3d::detail::finiteOrNull(r.route.nearest_gap_m);
    j["blocked_by"] = r.route.blocked_by;
  }
  return j;
}

/// Checks that `path` can be written before any work is done (exit 4 otherwise).
void checkWritable(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(path, ec))
    throw IoError("cannot write --json '" + path + "': it is a directory");
  const fs::path dir = fs::absolute(path, ec).parent_path();
  if (!fs::is_directory(dir, ec))
    throw IoError("cannot write --json '" + path + "': the directory " + dir.string() +
                  " does not exist");
  if (::access(dir.c_str(), W_OK) != 0)
    throw IoError("cannot write --json '" + path + "': the directory " + dir.string() +
                  " is not writable");
}

/// Writes a file atomically (temporary file, then rename), so a failure loses no earlier result
/// and leaves no temporary file behind.
void writeFileAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  std::error_code ec;
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw IoError("cannot write --json '" + path + "': cannot create " + tmp);
    out << text;
    out.flush();
    if (!out) {
      std::filesystem::remove(tmp, ec);
      throw IoError("cannot write --json '" + path + "': write failed");
    }
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    const std::string why = ec.message();
    std::filesystem::remove(tmp, ec);
    throw IoError("cannot write --json '" + path + "': " + why);
  }
}

/// The options actually used, as JSON (null for an infinite time limit).
Json optionsJson(const Args& a, const iaco3d::PlanOutcome& o) {
  Json options;
  auto put = [&options](auto& value, const iaco3d::FieldInfo& f) {
    using T = std::decay_t<decltype(value)>;
    if constexpr (std::is_enum_v<T>)
      options[f.name] = f.choices[std::size_t(value)];
    else if constexpr (std::is_floating_point_v<T>)
      options[f.name] = iaco3d::detail::finiteOrNull(value);
    else
      options[f.name] = value;
  };
  iaco3d::PlannerOptions po = a.request.planner;
  po.search = o.search;  // with the pitch window applied
  iaco3d::MapSourceOptions mo = a.map;
  iaco3d::RefineOptions ro = a.request.refine;
  po.visit(put);
  mo.visit(put);
  ro.visit(put);
  if (a.currents.enabled()) {  // issue 21: the vehicle's options are used with a current only
    iaco3d::VehicleOptions vo = a.request.vehicle;
    iaco3d::CurrentsFileOptions co = a.currents.reader;
    vo.visit(put);
    co.visit(put);
  }
  return options;
}

/// The request's header: map, lattice, ends, graph, options.
Json requestJson(const Args& a, const iaco3d::LoadedMap& m, const iaco3d::PlanOutcome& o) {
  const auto& geo = m.lattice.geometry();
  Json doc;
  doc["algorithm"] = iaco3d::toString(a.request.planner.algorithm);
  doc["map"] = a.map.file;
  doc["map_source"] = m.source;
  if (const auto* b = std::get_if<iaco3d::BathymetryMap>(&m.map)) {
    doc["crs"] = b->grid().crs;
    doc["crs_source"] = b->grid().crs_source;
  }
  doc["lattice"] = {{"shape", {geo.shape[0], geo.shape[1], geo.shape[2]}},
                    {"origin", vecJson(geo.origin)},
                    {"spacing", vecJson(geo.spacing)}};
  doc["start_index"] = {o.start[0], o.start[1], o.start[2]};
  doc["goal_index"] = {o.goal[0], o.goal[1], o.goal[2]};
  const auto joinJson = [](const iaco3d::EndJoin& e) {  // issue 23: how the path reaches an end
    return Json{{"requested", vecJson(e.requested)},
                {"node", vecJson(e.node)},
                {"joined", e.joined},
                {"gap_m", e.gap_m},
                {"why", e.why}};
  };
  doc["start_join"] = joinJson(o.start_join);
  doc["goal_join"] = joinJson(o.goal_join);
  const bool oneColumn = o.start[0] == o.goal[0] && o.start[1] == o.goal[1];
  doc["main_axis"] =  // one vertical column has none: it is planned along the route only
      oneColumn ? std::string(o.goal[2] > o.start[2] ? "+z" : "-z")
                : std::string(o.graph.sign > 0 ? "+" : "-") +
                      (o.graph.axis == iaco3d::Axis::kX ? "x" : "y");
  doc["graph"] = {{"live_nodes", o.graph.live_nodes},
                  {"edges", o.graph.edges},
                  {"build_time_s", o.graph.build_time_s},
                  {"edge_check", o.search.edge_check}};
  doc["options"] = optionsJson(a, o);
  doc["status"] = iaco3d::toString(o.status);
  doc["message"] = o.message;
  doc["limits_message"] = o.limits_message;
  doc["time_s"] = o.time_s;
  // Issue 25: the runs begun, and those the time limit ended before they began (not listed).
  doc["runs_requested"] = o.runs.size() + std::size_t(o.runs_skipped);
  doc["runs_begun"] = o.runs.size();
  doc["runs_skipped"] = o.runs_skipped;
  Json corridors = Json::array();  // issue 23 item 3: the other corridors the request refined
  for (const iaco3d::RunOutcome& c : o.corridors)
    corridors.push_back(
        {{"length_m", c.raw.length_m},
         {"refined_status", iaco3d::toString(c.refined.status)},
         {"refined_length_m", c.refined ? Json(c.refined.length_m) : Json(nullptr)}});
  doc["corridors"] = corridors;
  if (o.route)
    doc["route"] = routeJson(
        *o.route, o.holds_track && o.currents ? toString(o.currents->objective) : nullptr);
  return doc;
}

/// One run as JSON: the lattice path and its refinement.
Json runJson(const iaco3d::RunOutcome& run, double optimum) {
  const iaco3d::PlanResult& res = run.raw;
  const iaco3d::RefinedPath& ref = run.refined;
  Json jr;
  jr["seed"] = res.seed;
  jr["status"] = iaco3d::toString(res.status);
  jr["length_m"] = res.length_m;
  jr["gap"] = res.length_m / optimum - 1.0;
  jr["time_s"] = res.time_s;
  jr["iterations"] = res.iterations;
  jr["stopped_at_optimum"] = res.stopped_at_optimum;  // issue 23 item 5
  jr["ant_steps"] = res.ant_steps;
  jr["path"] = pathJson(res);
  Json refined = Json::array();  // same point form, no lattice index (off the lattice)
  for (const Vec3& p : ref.positions) refined.push_back({{"position", vecJson(p)}});
  jr["refined_status"] = iaco3d::toString(ref.status);
  if (!ref.message.empty()) jr["refined_message"] = ref.message;
  jr["refined_length_m"] = ref ? Json(ref.length_m) : Json(nullptr);
  jr["refine_time_s"] = ref.time_s;
  jr["refined_path"] = refined;
  jr["refined_from"] = run.corridor < 0 ? Json("run") : Json(run.corridor);  // issue 23 item 3
  jr["history"] = res.history;
  return jr;
}

/// Prints one run's line (and its refinement's).
void printRun(std::size_t r, const iaco3d::RunOutcome& run, double optimum) {
  const iaco3d::PlanResult& res = run.raw;
  const iaco3d::RefinedPath& ref = run.refined;
  std::printf("  run %zu seed %llu: %s, length %.4f km, gap to optimum %+.3f %%, %.3f ms\n", r + 1,
              (unsigned long long)res.seed, iaco3d::toString(res.status), res.length_m / 1000,
              100 * (res.length_m / optimum - 1), 1000 * res.time_s);
  if (res.stopped_at_optimum)  // issue 23 item 5
    std::printf("    stopped after %d iterations: its best equals the exact optimum\n",
                res.iterations);
  if (ref && ref.status != iaco3d::Status::kSuccess)  // stopped: say so, never just "refined"
    std::printf("    refinement %s: %.4f km (%+.3f %% vs lattice path), %zu points: %s\n",
                iaco3d::toString(ref.status), ref.length_m / 1000,
                100 * (ref.length_m / res.length_m - 1), ref.positions.size(), ref.message.c_str());
  else if (ref)
    std::printf("    refined: %.4f km (%+.3f %% vs lattice path), %zu points, %.3f ms\n",
                ref.length_m / 1000, 100 * (ref.length_m / res.length_m - 1), ref.positions.size(),
                1000 * ref.time_s);
  else if (res)
    std::printf("    refined: none: %s\n", ref.message.c_str());
  if (ref && run.corridor >= 0)  // issue 23: another side of an obstacle refined shorter
    std::printf(
        "    (the refined path is the lattice's corridor %d on another side of an obstacle: "
        "it refines shorter than this run's own path)\n",
        run.corridor + 1);
}

/// The summary over the runs that have a path.
Json summaryJson(const iaco3d::PlanOutcome& o) {
  std::vector<double> lengths, times, refined;
  for (const auto& run : o.runs) {
    if (run.raw) lengths.push_back(run.raw.length_m), times.push_back(run.raw.time_s);
    if (run.refined) refined.push_back(run.refined.length_m);
  }
  auto mean = [](const std::vector<double>& v) {
    return v.empty() ? Json(nullptr) : Json(std::accumulate(v.begin(), v.end(), 0.0) / v.size());
  };
  Json s;
  s["mean_length_m"] = mean(lengths);
  s["min_length_m"] =
      lengths.empty() ? Json(nullptr) : Json(*std::min_element(lengths.begin(), lengths.end()));
  s["max_length_m"] =
      lengths.empty() ? Json(nullptr) : Json(*std::max_element(lengths.begin(), lengths.end()));
  s["mean_time_s"] = mean(times);
  s["mean_gap"] = lengths.empty() ? Json(nullptr)
                                  : Json(s["mean_length_m"].get<double>() / o.optimum.length_m - 1);
  s["mean_refined_length_m"] = mean(refined);
  return s;
}

/// Shows the stage of a long request on stderr when it is a terminal (nothing when piped).
iaco3d::ProgressCallback terminalProgress() {
  if (!::isatty(STDERR_FILENO)) return {};
  return [](const iaco3d::Progress& p) {
    if (p.elapsed_s < 1.0) return;  // short requests print nothing
    if (p.stage == iaco3d::Stage::kColony)
      std::fprintf(stderr, "\r  %5.1f s  colony iteration %d of %d, best %.1f m      ", p.elapsed_s,
                   p.iteration, p.iterations, p.best_m);
    else
      std::fprintf(stderr, "\r  %5.1f s  %s ...                                   ", p.elapsed_s,
                   iaco3d::toString(p.stage));
  };
}

iaco3d::PlanRequest buildRequest(const Args& a) {
  iaco3d::PlanRequest req;
  req.runs = a.runs;
  req.start = a.startIndex.empty()
                  ? iaco3d::Endpoint::at(parseVec(a.start, "--start"), a.toleranceM)
                  : iaco3d::Endpoint::node(parseIndex(a.startIndex, "--start-index"));
  req.goal = a.goalIndex.empty() ? iaco3d::Endpoint::at(parseVec(a.goal, "--goal"), a.toleranceM)
                                 : iaco3d::Endpoint::node(parseIndex(a.goalIndex, "--goal-index"));
  return req;
}

/// Prints the outcome and writes the JSON; returns the exit code.
int report(const Args& a, const iaco3d::LoadedMap& m, const iaco3d::PlanOutcome& o) {
  using iaco3d::RequestStatus;
  Json doc = requestJson(a, m, o);
  const bool invalid = o.status == RequestStatus::kInvalidStart ||
                       o.status == RequestStatus::kInvalidGoal ||
                       o.status == RequestStatus::kInvalidRequest;
  if (invalid) throw iaco3d::InvalidInput(o.message);
  doc["runs"] = Json::array();
  doc["optimum_length_m"] = o.optimum ? Json(o.optimum.length_m) : Json(nullptr);
  doc["optimum_time_s"] = o.optimum.time_s;
  // No path because the budget ended first is not "no path exists" (exit 3): exit 5.
  const bool stopped =
      o.status == RequestStatus::kTimedOut || o.status == RequestStatus::kCancelled;
  const int noPath = stopped ? kExitTimedOut : kExitNoPath;
  if (!o.optimum) {
    std::cout << (stopped ? std::string(toString(o.status)) : std::string("no path")) << ": "
              << o.message << "\n";
    if (!o.limits_message.empty())
      std::cout << "the vehicle's pitch limit rules it out: " << o.limits_message << "\n";
    if (a.currents.loaded && o.currents && o.currents->sweep)  // issue 21: every departure failed
      iaco3d::detail::reportSweep(*o.currents->sweep, a.currents.loaded->time_origin, doc);
    if (!a.json.empty()) writeFileAtomically(a.json, doc.dump(1) + "\n");
    return noPath;
  }
  const auto& geo = m.lattice.geometry();
  std::cout << "iaco3d_plan: " << doc["algorithm"].get<std::string>() << " on " << a.map.file
            << ", lattice " << geo.shape[0] << "x" << geo.shape[1] << "x" << geo.shape[2]
            << ", start " << iaco3d::detail::str(o.start) << " -> goal "
            << iaco3d::detail::str(o.goal) << " along " << doc["main_axis"].get<std::string>()
            << "\n";
  if (o.route) {  // the plane lattice could not join them: planned along the global route
    std::printf(
        "  the plane lattice cannot join them: along the global route (A* %.4f km), "
        "%zu leg(s), exact optimum over the legs %.4f km\n",
        o.route->route.length_m / 1000, o.route->legs.size(), o.route->optimum_length_m / 1000);
    const bool onObjective = o.holds_track && o.currents;
    for (const iaco3d::RouteLeg& leg : o.route->legs) {
      std::printf("    leg %s -> %s, heading %.1f deg, %s", iaco3d::detail::str(leg.from).c_str(),
                  iaco3d::detail::str(leg.to).c_str(),
                  std::atan2(leg.direction.y(), leg.direction.x()) * 180 / iaco3d::kPi,
                  leg.plane_lattice ? "plane lattice" : "straight segment");
      if (onObjective)  // issue 21: its optimum on the objective, leaving as the chain does
        std::printf(", optimum %.6g %s leaving at %.1f s", leg.optimum_value,
                    o.currents->objective == iaco3d::Objective::kEnergy ? "J" : "s", leg.depart_s);
      std::printf("\n");
    }
  }
  for (std::size_t r = 0; r < o.runs.size(); ++r) {
    doc["runs"].push_back(runJson(o.runs[r], o.optimum.length_m));
    printRun(r, o.runs[r], o.optimum.length_m);
  }
  doc["summary"] = summaryJson(o);
  if (a.currents.enabled()) iaco3d::reportCurrents(a.currents, o, doc);  // issue 21
  const Json& s = doc["summary"];
  if (!s["mean_length_m"].is_null())
    std::printf(
        "%s mean length %.4f km over %zu run(s); exact optimum on this lattice %.4f km "
        "(gap %+.3f %%); mean time %.3f ms\n",
        doc["algorithm"].get<std::string>().c_str(), s["mean_length_m"].get<double>() / 1000,
        o.runs.size(), o.optimum.length_m / 1000, 100 * s["mean_gap"].get<double>(),
        1000 * s["mean_time_s"].get<double>());
  if (o.runs_skipped > 0)
    std::printf("%zu of %zu run(s) begun: the time limit ended before the other %d began\n",
                o.runs.size(), o.runs.size() + std::size_t(o.runs_skipped), o.runs_skipped);
  if (o.status != RequestStatus::kSuccess)
    std::cout << toString(o.status) << ": " << o.message << "\n";
  if (!o && !o.limits_message.empty())  // the plane lattice, then the route's refinement
    std::cout << "the vehicle's pitch limit rules it out: " << o.limits_message << "\n";
  if (!a.json.empty()) {
    writeFileAtomically(a.json, doc.dump(1) + "\n");
    std::cout << "wrote " << a.json << "\n";
  }
  return o ? kExitOk : noPath;
}

int run(Args a) {
  if (a.map.file.empty()) throw iaco3d::InvalidInput("--map is required");
  if (a.start.empty() == a.startIndex.empty())
    throw iaco3d::InvalidInput("give exactly one of --start X,Y,Z or --start-index I,J,K");
  if (a.goal.empty() == a.goalIndex.empty())
    throw iaco3d::InvalidInput("give exactly one of --goal X,Y,Z or --goal-index I,J,K");
  if (a.runs < 1 || a.runs > 100000)
    throw iaco3d::InvalidInput("--runs " + std::to_string(a.runs) +
                               " is out of range: allowed 1 .. 100000");
  if (a.boundsMin.empty() != a.boundsMax.empty())
    throw iaco3d::InvalidInput("give both --bounds-min and --bounds-max, or neither");
  if (!a.boundsMin.empty())
    a.map.bounds =
        iaco3d::Box3{parseVec(a.boundsMin, "--bounds-min"), parseVec(a.boundsMax, "--bounds-max")};
  if (!a.spacing.empty()) a.map.spacing = parseVec(a.spacing, "--spacing");
  a.request.validate();
  iaco3d::PlanRequest req = buildRequest(a);
  if (!a.json.empty()) checkWritable(a.json);
  const iaco3d::LoadedMap m = iaco3d::loadMap(a.map);
  iaco3d::loadCurrents(a.currents, m, a.request.vehicle);  // issue 21: refused before planning
  req.currents = a.currents.field();
  const iaco3d::ProgressCallback progress = terminalProgress();
  const iaco3d::PlanOutcome o = iaco3d::visitMap(m, [&](const auto& map, const auto& lattice) {
    return iaco3d::planRequest(map, lattice, req, a.request, iaco3d::Termination(), progress);
  });
  if (progress) std::fprintf(stderr, "\r%70s\r", "");
  return report(a, m, o);
}

}  // namespace

int main(int argc, char** argv) {
  iaco3d::keepFreedMemoryForReuse();  // runs reuse the pages of the runs before
  Args a;
  CLI::App app{
      "iaco3d_plan: 3D underwater path planning with IACO, classic ACO or the exact "
      "lattice optimum.\nExit codes: 0 path found, 1 internal error, 2 bad input, 3 no path, "
      "4 output not written, 5 the time limit ended before any path."};
  app.add_option("--map", a.map.file,
                 "bathymetry grid (.asc; .tif/.nc through GDAL) or OctoMap tree (.bt, .ot)");
  app.add_option("--start", a.start, "start X,Y,Z in the map's CRS [m], z = elevation (up)");
  app.add_option("--goal", a.goal, "goal X,Y,Z [m]");
  app.add_option("--start-index", a.startIndex, "start as lattice index I,J,K");
  app.add_option("--tolerance-m", a.toleranceM,
                 "a --start/--goal in free water is joined to a lattice node within this "
                 "distance [m] (0: one lattice cell diagonal); one that is not free snaps to "
                 "the nearest feasible node within it (0: not at all)")
      ->capture_default_str();
  app.add_option("--goal-index", a.goalIndex, "goal as lattice index I,J,K");
  app.add_option("--spacing", a.spacing,
                 "lattice spacing DX,DY,DZ [m] (default: the map's cells, --levels)");
  app.add_option("--runs", a.runs, "colonies to run, with seeds S, S+1, ...")
      ->capture_default_str();
  app.add_option("--json", a.json, "write the result as JSON to this file");
  app.add_flag("--options-table", a.optionsTable,
               "print every option as a Markdown table and exit");
  // --preset is defined first: CLI11 runs the callbacks of the given options in the order they
  // were defined, so the preset sets every planner option and the flags below override it.
  app.add_option_function<std::string>(
         "--preset", [&a](const std::string& name) { a.request.planner = iaco3d::preset(name); },
         "named configuration applied before the other options: paper (Table 1, eq. 1-15 as "
         "printed) or default (the library defaults)")
      ->default_str("default");
  visitOptions(a.request.planner, a.map, a.request.refine, a.request.vehicle, a.currents.reader,
               [&app](auto& value, const iaco3d::FieldInfo& f) { addTableOption(app, value, f); });
  iaco3d::addCurrentsFlags(app, a.currents);
  app.add_option("--bounds-min", a.boundsMin,
                 "OctoMap maps: planning region corner XMIN,YMIN,ZMIN [m] (default: the tree's "
                 "known box)");
  app.add_option("--bounds-max", a.boundsMax,
                 "OctoMap maps: planning region corner XMAX,YMAX,ZMAX [m]");
  try {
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
    return run(a);
  } catch (const iaco3d::InvalidInput& e) {
    std::cerr << "iaco3d_plan: bad input: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const iaco3d::MapError& e) {
    std::cerr << "iaco3d_plan: bad map: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const IoError& e) {
    std::cerr << "iaco3d_plan: " << e.what() << "\n";
    return kExitIo;
  } catch (const std::exception& e) {
    std::cerr << "iaco3d_plan: internal error (please report it): " << e.what() << "\n";
    return kExitInternal;
  }
}
