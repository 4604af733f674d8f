// iaco3d — the CLI's ocean-current part (issue 21): --currents FILE read into the map's CRS and
// handed to the request (PlanRequest::currents), which plans on the vehicle's objective; this
// file only formats what the outcome says (PlanOutcome::currents, RunOutcome::motion). The
// vehicle's and the reader's options are in the CLI's one options table (iaco3d_plan.cpp).
// Without --currents nothing changes. Included by src/iaco3d_plan.cpp only.
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <variant>

#include "currents_netcdf.hpp"
#include "iaco3d/planners/travel_cost.hpp"
#include "iaco3d/request.hpp"
#include "map_sources.hpp"

namespace iaco3d {

/// The CLI's currents file, its reader's options and, once loaded, the field.
struct CurrentsCli {
  std::string file;
  std::string depart;  ///< --depart: an ISO 8601 time or seconds ("" : vehicle.depart_s)
  /// --depart-window FROM,TO,COUNT: the departure sweep (FROM, TO as --depart; "": the table's
  /// vehicle.depart_window_s and depart_count)
  std::string window;
  CurrentsFileOptions reader;
  std::shared_ptr<const CurrentsFile> loaded;

  bool enabled() const { return !file.empty(); }
  /// The loaded field for PlanRequest::currents (null before loading or without a file).
  std::shared_ptr<const GridCurrents> field() const {
    return loaded ? std::shared_ptr<const GridCurrents>(loaded, &loaded->field) : nullptr;
  }
};

/// Registers --currents (the vehicle's and the reader's options are in the options table).
template <class Cli>
void addCurrentsFlags(Cli& app, CurrentsCli& c) {
  app.add_option("--currents", c.file,
                 "ocean currents, a CF NetCDF file (issue 21): the request plans on --objective "
                 "(auto: time) through them and reports every path's travel time");
  app.add_option("--depart", c.depart,
                 "departure with --currents: an ISO 8601 time (2020-01-01T06:00:00Z), converted "
                 "with the current field's time origin, or seconds after it (as --depart-s)");
  app.add_option("--depart-window", c.window,
                 "departure sweep with --currents, FROM,TO,COUNT: COUNT departures evenly from "
                 "FROM to TO (each an ISO 8601 time or seconds, as --depart), each the exact "
                 "lattice optimum; the request plans at the best (sets --depart-s, "
                 "--depart-window-s and --depart-count)");
}

namespace detail {

/// --depart-window FROM,TO,COUNT into the vehicle's depart_s, depart_window_s and depart_count
/// (FROM and TO by departSeconds). Throws InvalidInput naming the flag and what is allowed.
inline void applyDepartWindow(const std::string& text, const CurrentsFile& f,
                              const std::string& file, CurrentsOutside outside,
                              VehicleOptions& vehicle) {
  const std::string what = "--depart-window " + text;
  const std::size_t a = text.find(','), b = a == std::string::npos ? a : text.find(',', a + 1);
  if (b == std::string::npos || text.find(',', b + 1) != std::string::npos)
    throw InvalidInput(what + ": allowed FROM,TO,COUNT (three values)");
  const std::string count = text.substr(b + 1);
  char* end = nullptr;
  const long n = std::strtol(count.c_str(), &end, 10);
  if (count.empty() || !end || *end != '\0' || n < 2 || n > 10000)
    throw InvalidInput(what + ": COUNT " + count + " is not an integer in 2 .. 10000");
  const double from = departSeconds(text.substr(0, a), f, file, outside, "--depart-window FROM"),
               to = departSeconds(text.substr(a + 1, b - a - 1), f, file, outside,
                                  "--depart-window TO");
  if (!(to > from))
    throw InvalidInput(what + ": TO is " + str(to) + " s, not after FROM " + str(from) +
                       " s: allowed FROM before TO");
  vehicle.depart_s = from;
  vehicle.depart_window_s = to - from;
  vehicle.depart_count = int(n);
}

}  // namespace detail

/// Reads the currents file (if any) into the map's CRS and checks it covers the lattice and the
/// departure (--depart sets vehicle.depart_s: departSeconds); throws InvalidInput / MapError
/// before any planning.
inline void loadCurrents(CurrentsCli& c, const LoadedMap& m, VehicleOptions& vehicle) {
  if (!c.enabled()) {
    if (!c.depart.empty())
      throw InvalidInput("--depart " + c.depart +
                         " needs --currents (a departure is a time in the current field)");
    if (!c.window.empty())
      throw InvalidInput("--depart-window " + c.window +
                         " needs --currents (a departure is a time in the current field)");
    return;
  }
  if (!c.depart.empty() && vehicle.depart_s != 0)
    throw InvalidInput("--depart " + c.depart + " and --depart-s " + detail::str(vehicle.depart_s) +
                       ": allowed one of them");
  if (!c.window.empty() &&
      (!c.depart.empty() || vehicle.depart_s != 0 || vehicle.depart_window_s != 0))
    throw InvalidInput("--depart-window " + c.window +
                       " and --depart, --depart-s or --depart-window-s: allowed --depart-window "
                       "alone (its FROM is the departure, TO - FROM the window)");
  VehicleOptions v = vehicle;
  v.validate();
  std::string mapCrs;
  if (const auto* b = std::get_if<BathymetryMap>(&m.map)) mapCrs = b->grid().crs;
  const LatticeGeometry& g = m.lattice.geometry();
  const Vec3 hi = g.origin + ((g.shape - 1).cast<double>() * g.spacing.array()).matrix();
  if (!c.depart.empty() || !c.window.empty()) {  // the time origin is the file's: read it first
    auto f =
        std::make_shared<CurrentsFile>(readCurrentsFor(c.file, c.reader, mapCrs, g.origin, hi, 0));
    if (!c.depart.empty()) vehicle.depart_s = departSeconds(c.depart, *f, c.file, c.reader.outside);
    if (!c.window.empty())
      detail::applyDepartWindow(c.window, *f, c.file, c.reader.outside, vehicle);
    vehicle.validate();
    c.loaded = std::move(f);
    return;
  }
  c.loaded = std::make_shared<CurrentsFile>(
      readCurrentsFor(c.file, c.reader, mapCrs, g.origin, hi, v.depart_s));
}

namespace detail {

inline nlohmann::ordered_json finiteOrNull(double x) {
  return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json(nullptr);
}
inline nlohmann::ordered_json numbers(const std::vector<double>& v) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (double x : v) a.push_back(finiteOrNull(x));
  return a;
}

/// A path's motion as JSON fields of `j`: travel time, energy and the per-point arrays.
inline void motionJson(const PathMotion& m, nlohmann::ordered_json& j) {
  j["holdable"] = m.feasible;
  if (!m.feasible) j["not_holdable"] = m.message;
  j["travel_time_s"] = m.feasible ? finiteOrNull(m.travel_time_s) : nlohmann::ordered_json(nullptr);
  j["energy_j"] = m.feasible ? finiteOrNull(m.energy_j) : nlohmann::ordered_json(nullptr);
  j["eta_s"] = m.feasible ? numbers(m.eta_s) : nlohmann::ordered_json(nullptr);
  // seconds waited at each point before leaving it (vehicle.max_wait_s; eta_s includes them)
  j["wait_s"] = m.feasible ? numbers(m.wait_s) : nlohmann::ordered_json(nullptr);
  j["crab_deg"] = m.feasible ? numbers(m.crab_deg) : nlohmann::ordered_json(nullptr);
  j["water_speed_mps"] = m.feasible ? numbers(m.water_speed_mps) : nlohmann::ordered_json(nullptr);
  j["ground_speed_mps"] =
      m.feasible ? numbers(m.ground_speed_mps) : nlohmann::ordered_json(nullptr);
}

/// ", waiting 123.4 s at 2 points" (vehicle.max_wait_s), or "" when the path never waits.
inline std::string waitsNote(const std::vector<double>& wait) {
  double total = 0;
  int points = 0;
  for (double w : wait)
    if (w > 0) total += w, ++points;
  if (points == 0) return "";
  char buf[96];
  std::snprintf(buf, sizeof buf, ", waiting %.1f s at %d point%s", total, points,
                points == 1 ? "" : "s");
  return buf;
}

/// The departure sweep (vehicle.depart_window_s): printed, and `departure_sweep` in doc: each
/// departure and its optimum's travel time (and value: s or J), the best (its ISO time when the
/// field has one), whether the time limit stopped it, and the note.
inline void reportSweep(const DepartureSweep& s, const std::string& timeOrigin,
                        nlohmann::ordered_json& doc) {
  nlohmann::ordered_json j;
  j["objective"] = toString(s.objective);
  j["depart_s"] = numbers(s.depart_s);
  j["travel_time_s"] = numbers(s.travel_time_s);
  j["value"] = numbers(s.value);
  j["best_depart_s"] = s.best_index >= 0 ? finiteOrNull(s.best_depart_s) : nullptr;
  j["best_travel_time_s"] = s.best_index >= 0 ? finiteOrNull(s.best_travel_time_s) : nullptr;
  const std::string iso = s.best_index >= 0 ? isoTimeAfter(timeOrigin, s.best_depart_s) : "";
  if (!iso.empty()) j["best_depart"] = iso;
  j["stopped"] = s.stopped;
  if (!s.message.empty()) j["message"] = s.message;
  doc["departure_sweep"] = j;
  if (s.depart_s.empty()) {
    std::printf("  departure sweep: no departure tried (%s)\n", s.message.c_str());
    return;
  }
  std::printf("  departure sweep: %zu departure%s %.1f .. %.1f s", s.depart_s.size(),
              s.depart_s.size() == 1 ? "" : "s", s.depart_s.front(), s.depart_s.back());
  if (s.best_index >= 0)
    std::printf("; the best leaves at %.1f s%s%s%s, %.1f s to the goal", s.best_depart_s,
                iso.empty() ? "" : " (", iso.c_str(), iso.empty() ? "" : ")", s.best_travel_time_s);
  else
    std::printf("; none has a path the vehicle can hold");
  std::printf("%s%s\n", s.message.empty() ? "" : "; ", s.message.c_str());
}

}  // namespace detail

/// Adds the currents part of the report from the outcome: prints it and fills `doc`.
inline void reportCurrents(const CurrentsCli& c, const PlanOutcome& o,
                           nlohmann::ordered_json& doc) {
  using Json = nlohmann::ordered_json;
  if (!c.loaded || !o.currents) return;
  const CurrentsFile& cf = *c.loaded;
  const CurrentsOutcome& co = *o.currents;
  Json cur;
  cur["file"] = c.file;
  cur["crs"] = cf.crs;
  cur["crs_source"] = cf.crs_source;
  cur["time_origin"] = cf.time_origin;
  cur["fill_values"] = cf.fill_values;
  cur["max_speed_mps"] = co.max_current_mps;
  cur["objective"] = toString(co.objective);
  cur["depart_s"] = co.depart_s;
  cur["infeasible_edges"] = co.infeasible_edges;
  if (!co.message.empty()) cur["message"] = co.message;
  std::printf(
      "  currents %s: %zu samples (%zu fill values: no information), up to %.3f m/s; "
      "planned on %s\n",
      c.file.c_str(), cf.field.sampleCount(), cf.fill_values, co.max_current_mps,
      toString(co.objective));
  const PathMotion& best = co.optimum;
  const PathMotion& shortest = co.shortest;
  doc["optimum_travel_time_s"] =
      best.feasible ? detail::finiteOrNull(best.travel_time_s) : nlohmann::ordered_json(nullptr);
  doc["shortest_path_travel_time_s"] = shortest.feasible
                                           ? detail::finiteOrNull(shortest.travel_time_s)
                                           : nlohmann::ordered_json(nullptr);
  doc["shortest_path_energy_j"] =
      shortest.feasible ? detail::finiteOrNull(shortest.energy_j) : nlohmann::ordered_json(nullptr);
  if (best.feasible) {
    cur["optimum_energy_j"] = best.energy_j;
    cur["optimum_length_m"] = best.length_m;
    Json path = Json::array();
    for (const Vec3& p : o.optimum.positions) path.push_back({p.x(), p.y(), p.z()});
    cur["optimum_path"] = path;
    cur["optimum_eta_s"] = detail::numbers(best.eta_s);
    cur["optimum_wait_s"] = detail::numbers(best.wait_s);
    std::printf("  through the current: %s-optimal lattice path %.1f s, %.0f J, %.4f km%s; ",
                toString(co.objective), best.travel_time_s, best.energy_j, best.length_m / 1000,
                detail::waitsNote(best.wait_s).c_str());
  } else if (!co.message.empty()) {
    std::printf("  through the current: %s; ", co.message.c_str());
  }
  if (shortest.feasible)
    std::printf("the shortest lattice path %.1f s, %.0f J\n", shortest.travel_time_s,
                shortest.energy_j);
  else if (!shortest.eta_s.empty() || o.optimum)
    std::printf("the shortest lattice path cannot be held\n");
  // issue 21 item 3: the 26-connected route on the objective, and which the runs deliver
  cur["planned_on"] = co.planned_on;
  cur["route_value"] = detail::finiteOrNull(co.route_raw_value);
  cur["route_travel_time_s"] =
      co.route.feasible ? detail::finiteOrNull(co.route.travel_time_s) : Json(nullptr);
  cur["route_expanded"] = co.route_expanded;
  if (!co.route_message.empty()) cur["route_message"] = co.route_message;
  if (co.route.feasible)
    std::printf("  the 26-connected route on the %s, refined: %.1f s, %.0f J; delivered: %s\n",
                toString(co.objective), co.route.travel_time_s, co.route.energy_j,
                co.planned_on.c_str());
  if (best.feasible && shortest.feasible)
    std::printf("  time saved by the optimum: %.1f s (%.1f %%)\n",
                shortest.travel_time_s - best.travel_time_s,
                100 * (1 - best.travel_time_s / shortest.travel_time_s));
  if (co.sweep) detail::reportSweep(*co.sweep, cf.time_origin, doc);
  for (std::size_t r = 0; r < o.runs.size() && r < doc["runs"].size(); ++r) {
    const RunOutcome& run = o.runs[r];
    Json& jr = doc["runs"][r];
    if (!run.motion) continue;
    detail::motionJson(*run.motion, jr);
    if (run.motion->feasible)
      std::printf("    run %zu delivered path through the current: %.1f s, %.0f J%s\n", r + 1,
                  run.motion->travel_time_s, run.motion->energy_j,
                  detail::waitsNote(run.motion->wait_s).c_str());
    else
      std::printf("    run %zu delivered path cannot be held: %s\n", r + 1,
                  run.motion->message.c_str());
  }
  doc["currents"] = cur;
}

}  // namespace iaco3d
