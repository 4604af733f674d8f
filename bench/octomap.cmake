# OctoMap adapter benchmark: the lattice from a tree of about one million occupied leaves.
# Run: build with -DIACO3D_BUILD_BENCH=ON, then bench_octomap (figures in docs/octomap.md).
find_package(benchmark QUIET)
if(IACO3D_HAVE_OCTOMAP AND benchmark_FOUND)
  add_executable(bench_octomap ${CMAKE_CURRENT_LIST_DIR}/bench_octomap.cpp)
  target_link_libraries(bench_octomap PRIVATE iaco3d_octomap benchmark::benchmark)
  target_compile_options(bench_octomap PRIVATE -Wall -Wextra)
else()
  message(STATUS "iaco3d: bench_octomap disabled (needs OctoMap and Google Benchmark)")
endif()

# The OctoMap scale series (issue 12): one harbour size a run, scripts/performance.sh runs them.
if(IACO3D_HAVE_OCTOMAP)
  add_executable(bench_octoscale ${CMAKE_CURRENT_LIST_DIR}/bench_octoscale.cpp)
  target_link_libraries(bench_octoscale PRIVATE iaco3d_octomap)
  target_compile_options(bench_octoscale PRIVATE -Wall -Wextra)
endif()
