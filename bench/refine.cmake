# bench_refine: refinePath's time and length against the length of the path (bench_refine.cpp).
add_executable(bench_refine ${CMAKE_CURRENT_LIST_DIR}/bench_refine.cpp)
target_link_libraries(bench_refine PRIVATE iaco3d_core)
target_compile_definitions(bench_refine PRIVATE IACO3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
