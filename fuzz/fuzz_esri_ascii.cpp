// libFuzzer harness: the ESRI ASCII grid reader (include/iaco3d/maps/bathymetry.hpp,
// readEsriAscii), then the map and its default lattice geometry built from what it accepts.
#include "fuzz_common.hpp"
#include "iaco3d/maps/bathymetry.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace iaco3d;
  const std::string path = fuzz::writeInput(data, size, ".asc");
  BathymetryGrid grid;
  if (!fuzz::cleanly([&] { grid = readEsriAscii(path); })) return 0;
  // What the reader accepts is a usable grid.
  fuzz::check(grid.ncols() >= 1 && grid.nrows() >= 1, "accepted an empty grid");
  fuzz::check(grid.cell > 0 && std::isfinite(grid.cell), "accepted a bad cell size");
  fuzz::check(std::isfinite(grid.xll) && std::isfinite(grid.yll), "accepted a non-finite corner");
  fuzz::cleanly([&] {
    const BathymetryMap map(grid);
    const LatticeGeometry g = map.defaultGeometry(3);
    g.validate();
    // A point over the first cell centre, halfway down the water column, and a segment across.
    const Vec3 p = g.position(Index3(0, 0, 1));
    const Vec3 q = g.position(g.shape - 1);
    fuzz::check(map.isFree(p) == map.whyNotFree(p).empty(), "isFree and whyNotFree disagree");
    if (map.isSegmentFree(p, q))
      fuzz::check(map.isFree(p) && map.isFree(q), "free segment, blocked end");
  });
  return 0;
}
