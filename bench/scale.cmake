add_executable(bench_scale ${CMAKE_CURRENT_LIST_DIR}/bench_scale.cpp)
target_link_libraries(bench_scale PRIVATE iaco3d_core)
target_compile_definitions(bench_scale PRIVATE IACO3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
