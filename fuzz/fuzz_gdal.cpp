// libFuzzer harness: the GDAL raster path (src/gdal_grid.cpp, readGdalGrid) on an in-memory file
// (/vsimem/), so any format GDAL recognises by content (GeoTIFF, Esri ASCII, XYZ, ...) reaches
// the checks of readGdalGrid. GDAL itself is not instrumented; the harness checks iaco3d's side.
#include <cpl_conv.h>
#include <cpl_vsi.h>
#include <gdal.h>

#include "fuzz_common.hpp"
#include "map_io.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  GDALAllRegister();
  CPLSetConfigOption("GDAL_PAM_ENABLED", "NO");  // no .aux.xml side files
  CPLSetConfigOption("GDAL_DISABLE_READDIR_ON_OPEN", "EMPTY_DIR");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace iaco3d;
  static const char* kPath = "/vsimem/iaco3d_fuzz_input";
  VSILFILE* f = VSIFileFromMemBuffer(kPath, const_cast<GByte*>(data), vsi_l_offset(size), FALSE);
  if (!f) fuzz::violated("VSIFileFromMemBuffer failed");
  VSIFCloseL(f);
  BathymetryGrid grid;
  const bool ok = fuzz::cleanly([&] { grid = readGdalGrid(kPath); });
  VSIUnlink(kPath);
  if (!ok) return 0;
  fuzz::check(grid.ncols() >= 1 && grid.nrows() >= 1, "accepted an empty grid");
  fuzz::check(grid.cell > 0 && std::isfinite(grid.cell), "accepted a bad cell size");
  fuzz::check(std::isfinite(grid.xll) && std::isfinite(grid.yll), "accepted a non-finite corner");
  return 0;
}
