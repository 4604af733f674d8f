# The core's unit tests (issue 2, item 11). One executable per topic so that they build in
# parallel and ctest lists each GoogleTest case on its own.
iaco3d_add_test(iaco3d_test_equations SOURCES test_equations.cpp)
iaco3d_add_test(iaco3d_test_safety SOURCES test_safety.cpp)
iaco3d_add_test(iaco3d_test_optimal SOURCES test_optimal.cpp)
iaco3d_add_test(iaco3d_test_planners SOURCES test_planners.cpp)
iaco3d_add_test(iaco3d_test_errors SOURCES test_errors.cpp)
iaco3d_add_test(iaco3d_test_core SOURCES test_core.cpp)
iaco3d_add_test(iaco3d_test_request SOURCES test_request.cpp)
# The CLI tests run the built iaco3d_plan.
iaco3d_add_test(iaco3d_test_cli SOURCES test_cli.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(iaco3d_test_cli PRIVATE IACO3D_PLAN_EXE="$<TARGET_FILE:iaco3d_plan>")
add_dependencies(iaco3d_test_cli iaco3d_plan)
iaco3d_add_test(iaco3d_test_bathymetry SOURCES test_bathymetry.cpp)
iaco3d_add_test(iaco3d_test_registry SOURCES test_registry.cpp)
