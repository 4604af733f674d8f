// bench_currents — issue 21's "what must be shown" on the current foundation (report, never
// assert): the exact time-optimal lattice path (planOptimalTravel) against
//   - Zermelo's closed form in a uniform current (10 directions x current 0.2 .. 0.9 V),
//   - the continuous optimum of bench/currents_reference.py (Rankine vortex, steady double gyre)
//     at several lattice resolutions,
//   - the departure time over one M2 period on the Juan de Fuca strait (tidal current along it),
// and the fastest against the shortest lattice path's travel time on every fixture, and the
// request's 26-connected route on the time around a vortex (issue 21 item 3). Writes one
// JSON document (paths, field samples for the pictures) to the file given, else stdout.
// Usage: bench_currents [OUT.json]   (bench/currents_report.py draws and tabulates it)
//        bench_currents --speed      (the 1e6-node speed check alone, JSON on stdout)
//        bench_currents --route      (the route around the vortex alone, JSON on stdout)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench_clock.hpp"
#include "iaco3d/iaco3d.hpp"
#include "iaco3d/planners/optimal_cost.hpp"

using namespace iaco3d;
using Json = nlohmann::ordered_json;

namespace {

/// Open water: every node and segment free (the synthetic fixtures have no seabed).
struct OpenWater {
  bool isFree(const Vec3& p) const { return p.allFinite(); }
  bool isSegmentFree(const Vec3& a, const Vec3& b) const { return isFree(a) && isFree(b); }
  std::string whyNotFree(const Vec3& p) const { return isFree(p) ? "" : "not finite"; }
};

/// The eastward jet of test/data/currents/shelf_jet.nc, analytic: u = 0.8 exp(-((y - y0)/4 km)^2).
struct ShelfJet {
  Vec3 velocity(const Vec3& p, double) const {
    const double q = (p.y() - 5418000.0) / 4000.0;
    return Vec3(0.8 * std::exp(-q * q), 0, 0);
  }
  bool steady() const { return true; }
  CurrentBounds bounds() const { return {}; }
  double maxSpeed() const { return 0.8; }
  double cellSize() const { return 1000; }
};

Json path2d(const std::vector<Vec3>& p) {
  Json a = Json::array();
  for (const Vec3& v : p) a.push_back({v.x(), v.y()});
  return a;
}

template <class Field>
Json quiver(const Field& f, double x0, double x1, double y0, double y1, int n, double t) {
  Json q = Json::array();
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      const Vec3 p(x0 + (x1 - x0) * i / n, y0 + (y1 - y0) * j / n, 0);
      const Vec3 c = f.velocity(p, t);
      if (c.allFinite()) q.push_back({p.x(), p.y(), c.x(), c.y()});
    }
  return q;
}

/// The delivered path: the request's refinement on the objective (refineOnCost) of the exact
/// time-optimal lattice path, and its travel time.
template <class Map, class Field>
void delivered(const Map& map, const TravelCost<Field>& cost, const PlanResult& fast, Json& j) {
  const RefinedPath d =
      fast ? refineOnCost(map, fast.positions, RefineOptions{}, cost) : RefinedPath{};
  const PathMotion m = motionAlong(cost, d.positions);
  j["delivered_s"] = d && m.feasible ? m.travel_time_s : INFINITY;
  j["delivered_length_m"] = m.length_m;
  j["delivered_points"] = d.positions.size();
  j["delivered_path"] = path2d(d.positions);
}

/// Fastest (exact time optimum) and shortest (length optimum) lattice paths and their times, and
/// the delivered path (the fastest lattice path refined on the travel time).
template <class Map, class Field>
Json compare(const Map& map, const SearchGraph& g, const Field& f, VehicleOptions o) {
  o.objective = Objective::kTime;
  const TravelCost<Field> cost(f, o);
  const LabelPlanResult fast = planOptimalTravel(g, cost);
  const PlanResult shortest = planOptimal(g);
  const PathTravel st = travelAlong(cost, shortest.positions, o.depart_s);
  Json j;
  j["fastest_s"] = fast.plan ? fast.label - o.depart_s : INFINITY;
  j["fastest_length_m"] = fast.plan.length_m;
  delivered(map, cost, fast.plan, j);
  j["shortest_s"] = st.time_s;
  j["shortest_length_m"] = shortest.length_m;
  j["fastest_path"] = path2d(fast.plan.positions);
  j["shortest_path"] = path2d(shortest.positions);
  return j;
}

SearchOptions planeOptions(int wl) {
  SearchOptions s;
  s.window_lateral = wl;
  s.window_vertical = 0;
  s.threads = 1;
  return s;
}

/// A one-level open-water lattice from (x0, y0) with nx x ny nodes of dx x dy.
LatticeGeometry plane(double x0, double y0, double dx, double dy, int nx, int ny) {
  LatticeGeometry g;
  g.origin = Vec3(x0, y0, 0);
  g.spacing = Vec3(dx, dy, 10);
  g.shape = Index3(nx, ny, 1);
  return g;
}

/// Zermelo's closed form in a uniform current w for the displacement d at water speed V.
double zermelo(const Vec3& d, const Vec3& w, double V) {
  const double dw = d.dot(w), k = V * V - w.squaredNorm();
  return (-dw + std::sqrt(dw * dw + k * d.squaredNorm())) / k;
}

Json uniformTable() {
  // a straight crossing along +x (on the lattice: the start and goal share a row)
  const LatticeGeometry geo = plane(0, 0, 100, 100, 21, 11);
  const Lattice lat = Lattice::fromMap(OpenWater{}, geo);
  const SearchGraph g(lat, OpenWater{}, Index3(0, 5, 0), Index3(20, 5, 0), planeOptions(2));
  VehicleOptions o;
  o.speed_mps = 1.0;
  o.objective = Objective::kTime;
  Json rows = Json::array();
  for (int k = 0; k < 10; ++k)
    for (int r = 2; r <= 9; ++r) {
      const double ang = 2 * M_PI * k / 10, c = 0.1 * r;
      const UniformCurrent f{Vec3(c * std::cos(ang), c * std::sin(ang), 0)};
      const TravelCost<UniformCurrent> cost(f, o);
      const LabelPlanResult fast = planOptimalTravel(g, cost);
      const double ref = zermelo(Vec3(2000, 0, 0), f.c, o.speed_mps);
      Json row = {{"angle_deg", 36.0 * k},
                  {"ratio", c},
                  {"lattice_s", fast.label},
                  {"zermelo_s", ref},
                  {"straight",
                   fast.plan.positions.size() == 21 && std::abs(fast.plan.length_m - 2000) < 1e-6}};
      delivered(OpenWater{}, cost, fast.plan, row);
      row.erase("delivered_path");
      rows.push_back(row);
    }
  return rows;
}

struct Case {
  std::string name;
  double x0, y0, x1, y1;  // domain
  Vec3 start, goal;
};

template <class Field>
Json resolutionTable(const Field& f, const Case& c, double V) {
  Json rows = Json::array();
  VehicleOptions o;
  o.speed_mps = V;
  for (double dx : {100.0, 50.0, 25.0, 12.5, 6.25})
    for (int m : {1, 2, 3}) {
      const double dy = dx / m;
      const int nx = int(std::lround((c.x1 - c.x0) / dx)) + 1,
                ny = int(std::lround((c.y1 - c.y0) / dy)) + 1;
      const LatticeGeometry geo = plane(c.x0, c.y0, dx, dy, nx, ny);
      const Lattice lat = Lattice::fromMap(OpenWater{}, geo);
      const Index3 s = geo.nearest(c.start), t = geo.nearest(c.goal);
      const SearchGraph g(lat, OpenWater{}, s, t, planeOptions(2 * m));
      Json j = compare(OpenWater{}, g, f, o);
      j["dx_m"] = dx;
      j["dy_m"] = dy;
      j["window_lateral"] = 2 * m;
      j["nodes"] = nx * ny;
      if (!(dx == 25 && m == 3)) {  // the paths of the pictures' lattice only
        j.erase("shortest_path");
        j.erase("fastest_path");
        j.erase("delivered_path");
      }
      rows.push_back(j);
    }
  return rows;
}

/// Issue 21's speed check: one request on a 1e6-node lattice (a flat seabed, 1000 x 1000 nodes of
/// 100 m on one level) planned by length and through a steady current (the double gyre with
/// L = 50 km, U = 0.5 m/s, sampled every 500 m into a GridCurrents), both the exact optimum
/// (algorithm optimal) and its refinement, on 1 and on 2 threads, in this one run, each request
/// three times (interleaved) and its median. Timings: the machine's, wall and CPU (user + system
/// of the whole process); ratio = currents / length.
Json speedCheck() {
  BathymetryGrid grid;
  grid.elevation = Eigen::ArrayXXd::Constant(1000, 1000, -200.0);
  grid.cell = 100;
  const BathymetryMap map(grid);
  LatticeGeometry geo;
  geo.origin = Vec3(50, 50, -100);
  geo.spacing = Vec3(100, 100, 50);
  geo.shape = Index3(1000, 1000, 1);
  const Lattice lat = Lattice::fromMap(map, geo);
  const GridAxis axis = regularAxis(0, 100000, 500);
  auto field = std::make_shared<const GridCurrents>(
      sampleCurrents(DoubleGyre::shadden2005(50000, 0.5, false), axis, axis));
  Json j;
  j["nodes"] = lat.shape().prod();
  for (int threads : {1, 2}) {
    PlanRequest req{Endpoint::node(Index3(0, 500, 0)), Endpoint::node(Index3(999, 250, 0)), 1};
    RequestOptions o;
    o.planner.algorithm = Algorithm::kOptimal;
    o.planner.search.threads = threads;
    PlanOutcome byLength, byTime;
    // three runs of each, interleaved; the median of each's wall and CPU time
    std::vector<double> tls, tts, cls, cts;
    for (int rep = 0; rep < 3; ++rep) {
      req.currents = nullptr;
      double c0 = bench::cpuSeconds();
      tls.push_back(bench::seconds([&] { byLength = planRequest(map, lat, req, o); }));
      cls.push_back(bench::cpuSeconds() - c0);
      req.currents = field;
      c0 = bench::cpuSeconds();
      tts.push_back(bench::seconds([&] { byTime = planRequest(map, lat, req, o); }));
      cts.push_back(bench::cpuSeconds() - c0);
    }
    const auto median = [](std::vector<double> v) {
      std::sort(v.begin(), v.end());
      return v[v.size() / 2];
    };
    const double tl = median(tls), tt = median(tts), cl = median(cls), ct = median(cts);
    Json k;
    k["threads"] = threads;
    k["edges"] = byTime.graph.edges;
    k["length_request_s"] = tl;
    k["currents_request_s"] = tt;
    k["ratio"] = tt / tl;
    k["length_request_cpu_s"] = cl;
    k["currents_request_cpu_s"] = ct;
    k["cpu_ratio"] = ct / cl;
    k["length_status"] = toString(byLength.status);
    if (byTime.currents) {
      k["edges_priced"] = byTime.currents->edges_priced;
      k["route_expanded"] = byTime.currents->route_expanded;
    }
    k["currents_status"] = toString(byTime.status);
    if (byTime.currents && byTime.runs.size() == 1 && byTime.runs[0].motion) {
      k["optimum_travel_time_s"] = byTime.currents->optimum.travel_time_s;
      k["shortest_path_travel_time_s"] = byTime.currents->shortest.travel_time_s;
      k["delivered_travel_time_s"] = byTime.runs[0].motion->travel_time_s;
    }
    j["runs"].push_back(k);
  }
  return j;
}

}  // namespace

/// Issue 21 item 3 (test_route_cost's case): the flat shelf, a counter-clockwise Rankine vortex
/// (R = 3 km, 1.2 m/s, sampled every 500 m), a 1.5 m/s vehicle from 4 km north of its centre to
/// 4 km east of it, the request's exact optimum (algorithm optimal): the plane lattice's exact
/// time optimum and its refinement on the time, the 26-connected route on the time and its
/// refinement, which the request delivers, and how far back against the main axis it goes.
Json routeAroundVortex(const std::string& data) {
  const BathymetryMap map(readEsriAscii(data + "a_flat_shelf_21x21.asc"));
  const Lattice lat = Lattice::fromMap(map, map.defaultGeometry(11));
  const auto over = [&](int i, int j) {  // 4 levels over the lowest feasible node
    for (int k = 0; k < lat.shape()[2]; ++k)
      if (lat.feasible(Index3(i, j, k))) return Index3(i, j, std::min(k + 4, lat.shape()[2] - 1));
    return Index3(i, j, lat.shape()[2] - 1);
  };
  const RankineVortex v{Vec3(293200, 5416800, 0), 3000, 1.2};
  const auto field = std::make_shared<const GridCurrents>(
      sampleCurrents([v](const Vec3& q, double) { return v.velocity(Vec3(q.x(), q.y(), 0), 0); },
                     regularAxis(280000, 306000, 500), regularAxis(5404000, 5430000, 500),
                     regularAxis(0, 0, 1), CurrentsOutside::kError));
  const PlanRequest req{Endpoint::node(over(10, 14)), Endpoint::node(over(14, 10)), 1, field};
  RequestOptions o;
  o.planner.algorithm = Algorithm::kOptimal;
  const PlanOutcome out = planRequest(map, lat, req, o);
  Json j;
  j["status"] = toString(out.status);
  if (!out.currents || !out.best()) return j;
  const CurrentsOutcome& c = *out.currents;
  const TravelCost<GridCurrents> cost(*field, o.vehicle);
  const RefinedPath lr = refineOnCost(
      map, joinEnds(out.optimum.positions, out.start_join, out.goal_join), o.refine, cost);
  const std::vector<Vec3>& delivered = *out.deliveredPath(*out.best());
  double ahead = -INFINITY, back = 0;  // the largest retreat along the main axis
  for (const Vec3& q : delivered) {
    const double s = out.graph.sign * q[int(out.graph.axis)];
    ahead = std::max(ahead, s);
    back = std::max(back, ahead - s);
  }
  j["lattice_optimum_s"] = c.optimum.travel_time_s;
  j["lattice_refined_s"] = motionAlong(cost, lr.positions).travel_time_s;
  j["route_s"] = c.route_raw_value;
  j["route_refined_s"] = c.route.travel_time_s;
  j["route_expanded"] = c.route_expanded;
  j["nodes"] = lat.shape().prod();
  j["delivered_s"] = out.best()->motion->travel_time_s;
  j["planned_on"] = c.planned_on;
  j["retreat_m"] = back;
  j["shortest_s"] = c.shortest.travel_time_s;
  return j;
}

int main(int argc, char** argv) {
  iaco3d::keepFreedMemoryForReuse();  // as iaco3d_plan and planner_node do
  Json doc;
  if (argc > 1 && std::string(argv[1]) == "--speed") {  // the speed check alone
    std::cout << speedCheck().dump(1) << "\n";
    return 0;
  }
  if (argc > 1 && std::string(argv[1]) == "--route") {  // the route around the vortex alone
    std::cout << routeAroundVortex(std::string(IACO3D_SOURCE_DIR) + "/data/").dump(1) << "\n";
    return 0;
  }
  doc["uniform"] = uniformTable();

  // Rankine vortex (the lattice test's: R = 150 m, 0.7 m/s, centre on the line, V = 1 m/s)
  const RankineVortex vortex{Vec3(700, 300, 0), 150, 0.7};
  const Case vc{"vortex", 0, 0, 1400, 600, Vec3(0, 300, 0), Vec3(1400, 300, 0)};
  doc["vortex"] = {{"resolutions", resolutionTable(vortex, vc, 1.0)},
                   {"quiver", quiver(vortex, 0, 1400, 0, 600, 20, 0)}};
  // steady double gyre (L = 600 m, U = 0.5 m/s, V = 1 m/s), across both gyres
  const DoubleGyre steady = DoubleGyre::shadden2005(600, 0.5, false);
  const Case gc{"gyre", 0, 0, 1200, 600, Vec3(100, 300, 0), Vec3(1100, 300, 0)};
  doc["gyre"] = {{"resolutions", resolutionTable(steady, gc, 1.0)},
                 {"quiver", quiver(steady, 0, 1200, 0, 600, 20, 0)}};

  // time saved on every fixture (the finest lattice that is cheap: dx 25 m, dy 8.33 m, w 6)
  Json saved;
  {
    const UniformCurrent u{Vec3(-0.3, 0.4, 0)};  // 0.5 V against and across an oblique track
    const LatticeGeometry geo = plane(0, 0, 25, 25 / 3.0, 81, 121);
    const Lattice lat = Lattice::fromMap(OpenWater{}, geo);
    const SearchGraph g(lat, OpenWater{}, Index3(0, 20, 0), Index3(80, 100, 0), planeOptions(6));
    VehicleOptions o;
    o.speed_mps = 1.0;
    saved["uniform"] = compare(OpenWater{}, g, u, o);
    saved["uniform"]["quiver"] = quiver(u, 0, 2000, 0, 1000, 10, 0);
  }
  saved["vortex"] = doc["vortex"]["resolutions"][8];  // dx 25, m 3
  saved["vortex"]["quiver"] = doc["vortex"]["quiver"];
  saved["gyre_steady"] = doc["gyre"]["resolutions"][8];
  saved["gyre_steady"]["quiver"] = doc["gyre"]["quiver"];
  {
    const DoubleGyre unsteady = DoubleGyre::shadden2005(600, 0.5, true);
    const LatticeGeometry geo = plane(0, 0, 25, 25 / 3.0, 49, 73);
    const Lattice lat = Lattice::fromMap(OpenWater{}, geo);
    const SearchGraph g(lat, OpenWater{}, geo.nearest(gc.start), geo.nearest(gc.goal),
                        planeOptions(6));
    VehicleOptions o;
    o.speed_mps = 1.0;
    saved["gyre_unsteady"] = compare(OpenWater{}, g, unsteady, o);
    saved["gyre_unsteady"]["quiver"] = quiver(unsteady, 0, 1200, 0, 600, 20, 0);
    saved["gyre_unsteady"]["note"] = "departure 0 s, period 3770 s; arrows at t = 0";
  }
  const std::string data = std::string(IACO3D_SOURCE_DIR) + "/data/";
  {  // the shelf jet over the flat shelf (docs/currents.md's CLI example, analytic field)
    const BathymetryMap map(readEsriAscii(data + "a_flat_shelf_21x21.asc"));
    const LatticeGeometry geo = map.defaultGeometry(11);
    const Lattice lat = Lattice::fromMap(map, geo);
    const SearchGraph g(lat, map, Index3(0, 10, 5), Index3(20, 4, 6), SearchOptions());
    VehicleOptions o;
    saved["shelf_jet"] = compare(map, g, ShelfJet{}, o);
    const Vec3 lo = geo.origin, hi = geo.position(geo.shape - 1);
    saved["shelf_jet"]["quiver"] = quiver(ShelfJet{}, lo.x(), hi.x(), lo.y(), hi.y(), 20, 0);
  }
  {  // the tidal strait: Juan de Fuca, current along the strait, 1.5 m/s, M2
    BathymetryOptions mo;
    mo.clearance = 20;
    const BathymetryMap map(readEsriAscii(data + "e_juan_de_fuca_coast_179x106.asc"), mo);
    const LatticeGeometry geo = map.defaultGeometry(31);
    const Lattice lat = Lattice::fromMap(map, geo);
    const auto level = [&](int i, int j) {  // the middle feasible level of a column
      std::vector<int> ks;
      for (int k = 0; k < geo.shape[2]; ++k)
        if (lat.feasible(Index3(i, j, k))) ks.push_back(k);
      return ks.empty() ? -1 : ks[ks.size() / 2];
    };
    const int si = 125, sj = 20, gi = 175, gj = 14;
    const Index3 s(si, sj, level(si, sj)), t(gi, gj, level(gi, gj));
    const SearchGraph g(lat, map, s, t, SearchOptions());
    TidalCurrent tide;
    const Vec3 a = geo.position(s), b = geo.position(t);
    tide.axis = Vec3(b.x() - a.x(), b.y() - a.y(), 0).normalized();
    tide.amplitude_mps = 1.5;
    tide.period_s = 44712;
    VehicleOptions o;
    o.speed_mps = 2.0;
    const int count = 49;
    const DepartureSweep sw = sweepDepartures(g, tide, o, 0, tide.period_s, count);
    const PlanResult shortest = planOptimal(g);
    Json curve = Json::array();
    for (int n = 0; n < count; ++n) {
      o.depart_s = sw.depart_s[n];
      o.objective = Objective::kTime;
      const PathTravel st =
          travelAlong(TravelCost<TidalCurrent>(tide, o), shortest.positions, o.depart_s);
      curve.push_back({{"depart_s", sw.depart_s[n]},
                       {"fastest_s", sw.travel_time_s[n]},
                       {"shortest_s", st.time_s}});
    }
    Json j;
    j["start"] = {s[0], s[1], s[2]};
    j["goal"] = {t[0], t[1], t[2]};
    j["axis"] = {tide.axis.x(), tide.axis.y()};
    j["speed_mps"] = o.speed_mps;
    j["curve"] = curve;
    j["best_depart_s"] = sw.best_depart_s;
    j["best_s"] = sw.best_travel_time_s;
    j["shortest_length_m"] = shortest.length_m;
    j["best_path"] = path2d(sw.best.plan.positions);
    j["shortest_path"] = path2d(shortest.positions);
    doc["tidal"] = j;
    o.depart_s = sw.best_depart_s;
    saved["tidal_strait"] = compare(map, g, tide, o);
    saved["tidal_strait"]["note"] = "the best departure of the sweep";
  }
  doc["saved"] = saved;
  doc["route"] = routeAroundVortex(data);
  doc["speed"] = speedCheck();
  if (argc > 1) {
    std::ofstream(argv[1]) << doc.dump(1) << "\n";
  } else {
    std::cout << doc.dump(1) << "\n";
  }
  return 0;
}
