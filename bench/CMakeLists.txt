# Benchmarks (report, never assert). Each area adds its programs in its own bench/*.cmake file.
file(GLOB IACO3D_BENCH_CMAKE CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(f ${IACO3D_BENCH_CMAKE})
  include(${f})
endforeach()
