add_executable(bench_core ${CMAKE_CURRENT_LIST_DIR}/bench_core.cpp)
target_link_libraries(bench_core PRIVATE iaco3d_core)
target_compile_definitions(bench_core PRIVATE IACO3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
