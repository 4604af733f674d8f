# bench_currents: the time-optimal lattice path in currents against references (issue 21;
# bench/bench_currents.cpp, drawn by bench/currents_report.py, run by scripts/currents.sh).
add_executable(bench_currents ${CMAKE_CURRENT_LIST_DIR}/bench_currents.cpp)
target_link_libraries(bench_currents PRIVATE iaco3d_core)
target_compile_definitions(bench_currents PRIVATE IACO3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
