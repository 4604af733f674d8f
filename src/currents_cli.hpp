// iaco3d — the CLI's ocean-current part (issue 21, first step): --currents FILE and the vehicle's
// options; after the request, the exact time- (or energy-) optimal lattice path through the
// current, the travel time of the shortest lattice path and of every delivered path. The request
// itself (colonies, refinement) still plans lengths: without --currents nothing changes.
// Included by src/iaco3d_plan.cpp only.
#pragma once

#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <variant>

#include "currents_netcdf.hpp"
#include "iaco3d/planners/optimal_cost.hpp"
#include "iaco3d/planners/travel_cost.hpp"
#include "iaco3d/request.hpp"
#include "map_sources.hpp"

namespace iaco3d {

/// The CLI's currents options and, once loaded, the field.
struct CurrentsCli {
  std::string file;
  VehicleOptions vehicle;
  CurrentsFileOptions reader;
  std::shared_ptr<const CurrentsFile> loaded;

  bool enabled() const { return !file.empty(); }
};

/// Registers --currents and the vehicle's and reader's tables (`add` registers one table field).
template <class Cli, class Add>
void addCurrentsFlags(Cli& app, CurrentsCli& c, Add&& add) {
  app.add_option("--currents", c.file,
                 "ocean currents, a CF NetCDF file (issue 21): reports the time-optimal lattice "
                 "path and the travel time of every path through it");
  c.vehicle.visit(add);
  c.reader.visit(add);
}

/// Reads the currents file (if any) into the map's CRS and checks it covers the lattice and the
/// departure; throws InvalidInput / MapError before any planning.
inline void loadCurrents(CurrentsCli& c, const LoadedMap& m) {
  if (!c.enabled()) return;
  c.vehicle.validate();
  std::string mapCrs;
  if (const auto* b = std::get_if<BathymetryMap>(&m.map)) mapCrs = b->grid().crs;
  const LatticeGeometry& g = m.lattice.geometry();
  const Vec3 hi = g.origin + ((g.shape - 1).cast<double>() * g.spacing.array()).matrix();
  c.loaded = std::make_shared<CurrentsFile>(
      readCurrentsFor(c.file, c.reader, mapCrs, g.origin, hi, c.vehicle.depart_s));
}

/// Adds the currents part of the report: prints it and fills `doc`.
inline void reportCurrents(const CurrentsCli& c, const LoadedMap& m, const PlanOutcome& o,
                           nlohmann::ordered_json& doc) {
  using Json = nlohmann::ordered_json;
  if (!c.loaded) return;
  const CurrentsFile& cf = *c.loaded;
  const TravelCost<GridCurrents> cost(cf.field, c.vehicle);
  const double depart = c.vehicle.depart_s;
  auto num = [](double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); };
  Json cur;
  cur["file"] = c.file;
  cur["crs"] = cf.crs;
  cur["crs_source"] = cf.crs_source;
  cur["time_origin"] = cf.time_origin;
  cur["fill_values"] = cf.fill_values;
  cur["max_speed_mps"] = cf.field.maxSpeed();
  cur["objective"] = toString(cost.objective());
  cur["depart_s"] = depart;
  std::printf(
      "  currents %s: %zu samples (%zu fill values: no information), up to %.3f m/s; "
      "vehicle %.3f m/s through the water\n",
      c.file.c_str(), cf.field.sampleCount(), cf.fill_values, cf.field.maxSpeed(),
      c.vehicle.speed_mps);
  // the shortest lattice path through the current
  const PathTravel shortest =
      o.optimum ? travelAlong(cost, o.optimum.positions, depart) : PathTravel{};
  doc["shortest_path_travel_time_s"] = o.optimum ? num(shortest.time_s) : Json(nullptr);
  doc["shortest_path_energy_j"] = o.optimum ? num(shortest.energy_j) : Json(nullptr);
  // the exact optimum of the objective on the same graph (the request's plane lattice)
  doc["optimum_travel_time_s"] = nullptr;
  if (o.route) {
    cur["optimum_message"] =
        "planned along a global route: the current's optimum is not computed there yet";
  } else if (o.optimum && cost.objective() != Objective::kLength) {
    const LabelPlanResult best = visitMap(m, [&](const auto& map, const auto& lattice) {
      const SearchGraph g(lattice, map, o.start, o.goal, o.search);
      return planOptimalTravel(g, cost);
    });
    cur["optimum_status"] = toString(best.plan.status);
    cur["infeasible_edges"] = best.infeasible_edges;
    if (best.plan) {
      const PathTravel t = travelAlong(cost, best.plan.positions, depart);
      doc["optimum_travel_time_s"] = num(t.time_s);
      cur["optimum_energy_j"] = num(t.energy_j);
      cur["optimum_length_m"] = best.plan.length_m;
      Json path = Json::array();
      for (const Vec3& p : best.plan.positions) path.push_back({p.x(), p.y(), p.z()});
      cur["optimum_path"] = path;
      cur["optimum_eta_s"] = t.eta_s;
      std::printf(
          "  through the current: %s-optimal lattice path %.1f s, %.0f J, %.4f km; the "
          "shortest path %s",
          toString(cost.objective()), t.time_s, t.energy_j, best.plan.length_m / 1000,
          shortest.feasible ? "" : "cannot be held\n");
      if (shortest.feasible)
        std::printf("%.1f s, %.0f J (time saved %.1f s, %.1f %%)\n", shortest.time_s,
                    shortest.energy_j, shortest.time_s - t.time_s,
                    100 * (1 - t.time_s / shortest.time_s));
    } else {
      cur["optimum_message"] = best.plan.message;
      std::printf("  through the current: no holdable lattice path: %s\n",
                  best.plan.message.c_str());
    }
  } else if (o.optimum) {
    std::printf("  through the current: the shortest path takes %.1f s\n", shortest.time_s);
  }
  // every delivered path's travel time, energy and ETA per refined point
  for (std::size_t r = 0; r < o.runs.size() && r < doc["runs"].size(); ++r) {
    const RefinedPath& ref = o.runs[r].refined;
    Json& jr = doc["runs"][r];
    if (!ref) continue;
    const PathTravel t = travelAlong(cost, ref.positions, depart);
    jr["travel_time_s"] = t.feasible ? num(t.time_s) : Json(nullptr);
    jr["energy_j"] = t.feasible ? num(t.energy_j) : Json(nullptr);
    jr["eta_s"] = t.feasible ? Json(t.eta_s) : Json(nullptr);
    if (t.feasible)
      std::printf("    run %zu refined path through the current: %.1f s, %.0f J\n", r + 1, t.time_s,
                  t.energy_j);
    else
      std::printf("    run %zu refined path cannot be held against the current\n", r + 1);
  }
  doc["currents"] = cur;
}

}  // namespace iaco3d
