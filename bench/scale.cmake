add_executable(bench_scale ${CMAKE_CURRENT_LIST_DIR}/bench_scale.cpp)
target_link_libraries(bench_scale PRIVATE iaco3d_core)
target_compile_definitions(bench_scale PRIVATE IACO3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# time_limit_s 0.05–3 s on paper-sized and ~1e6-node lattices (issue 23 item 5): bench_time_limit
add_executable(bench_time_limit ${CMAKE_CURRENT_LIST_DIR}/bench_time_limit.cpp)
target_link_libraries(bench_time_limit PRIVATE iaco3d_core)
target_compile_definitions(bench_time_limit PRIVATE IACO3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
