// Plans on a tiny bathymetry lattice with the installed iaco3d; exit 0 when IACO finds a valid
// path no shorter than the exact optimum.
#include <iaco3d/iaco3d.hpp>
#include <iostream>

int main() {
  iaco3d::BathymetryGrid grid;
  grid.elevation = Eigen::ArrayXXd::Constant(6, 4, -50.0);  // 6 × 4 cells of 100 m, seabed −50 m
  grid.elevation(3, 1) = -5;                                // a pinnacle
  grid.cell = 100;
  const iaco3d::BathymetryMap map(grid);
  const iaco3d::Lattice lattice = iaco3d::Lattice::fromMap(map, map.defaultGeometry(6));
  iaco3d::PlannerOptions opts;
  opts.colony.seed = 1;
  opts.colony.ants = 4;
  opts.colony.iterations = 20;
  opts.time_limit_s = iaco3d::kInf;
  const iaco3d::Index3 start(0, 1, 2), goal(5, 2, 3);
  const iaco3d::PlanResult r = iaco3d::plan(lattice, map, start, goal, opts);
  opts.algorithm = iaco3d::Algorithm::kOptimal;
  const iaco3d::PlanResult best = iaco3d::plan(lattice, map, start, goal, opts);
  std::cout << "iaco3d consumer: " << iaco3d::toString(r.status) << ", " << r.indices.size()
            << " nodes, " << r.length_m << " m (optimum " << best.length_m << " m)\n";
  const bool ok = r && best && r.indices.size() == 6 && r.length_m >= best.length_m * (1 - 1e-12);
  return ok ? 0 : 1;
}
