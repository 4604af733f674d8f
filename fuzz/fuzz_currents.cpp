// libFuzzer harness: the NetCDF currents reader (src/currents_netcdf.cpp, readCurrentsNetcdfMemory)
// on an in-memory file. Only the classic formats (CDF1/2/5, "CDF\x01|\x02|\x05") are passed on:
// they are what the harness's corpus holds and libnetcdf parses them itself; netCDF-4 files go
// through HDF5, whose parser is not iaco3d's to fix. What is checked is iaco3d's side: only tier-1
// errors, and an accepted field is a usable one.
#include <cmath>
#include <cstring>

#include "currents_netcdf.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace iaco3d;
  if (size < 4 || std::memcmp(data, "CDF", 3) != 0) return 0;
  CurrentsFile f;
  if (!fuzz::cleanly([&] { f = readCurrentsNetcdfMemory(data, size, "fuzz.nc"); })) return 0;
  const GridCurrents& g = f.field;
  fuzz::check(g.sampleCount() >= 1, "accepted an empty current grid");
  fuzz::check(std::isfinite(g.maxSpeed()) && g.maxSpeed() <= 20, "accepted an implausible speed");
  fuzz::check(g.fillCount() <= g.sampleCount(), "more fill values than samples");
  const CurrentBounds b = g.bounds();
  fuzz::check(!(b.lo.array() > b.hi.array()).any() && !(b.t_lo > b.t_hi), "inverted bounds");
  // sampling anywhere inside returns a known velocity no faster than the bound, or unknown
  const Vec3 lo = b.lo.cwiseMax(Vec3::Constant(-1e9)), hi = b.hi.cwiseMin(Vec3::Constant(1e9));
  const double t = std::isfinite(b.t_lo) ? b.t_lo : 0;
  for (int n = 0; n <= 4; ++n) {
    const Vec3 p = lo + (hi - lo) * (n / 4.0);
    const Vec3 c = g.velocity(p, t);
    if (knownCurrent(c))
      fuzz::check(c.norm() <= g.maxSpeed() * (1 + 1e-6) + 1e-12, "interpolation above maxSpeed");
  }
  return 0;
}
