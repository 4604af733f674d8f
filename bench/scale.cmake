add_executable(bench_scale ${CMAKE_CURRENT_LIST_DIR}/bench_scale.cpp)
target_link_libraries(bench_scale PRIVATE iaco3d_core)
target_compile_definitions(bench_scale PRIVATE IACO3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The scale rows format (bench_scale 1e4 | scale_report.py): the report refuses a row whose whole
# request did not run the default IACO (bench_scale timed the classic ACO's request until
# 2026-12-22, the seed loop having left its options at aco).
if(IACO3D_BUILD_TESTS AND NOT IACO3D_ROS)
  add_test(NAME bench_scale_report
           COMMAND sh -c "\"$<TARGET_FILE:bench_scale>\" 1e4 1 | python3 scale_report.py >/dev/null"
           WORKING_DIRECTORY ${CMAKE_CURRENT_LIST_DIR})
endif()
# time_limit_s 0.05–3 s on paper-sized and ~1e6-node lattices (issue 23 item 5): bench_time_limit
add_executable(bench_time_limit ${CMAKE_CURRENT_LIST_DIR}/bench_time_limit.cpp)
target_link_libraries(bench_time_limit PRIVATE iaco3d_core)
target_compile_definitions(bench_time_limit PRIVATE IACO3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
