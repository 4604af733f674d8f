# Planning in any topology (issue 9): the global route, leg lattices, planAlongRoute on the
# topology fixtures (test/route_fixtures.hpp) and on the real coast (data/e_juan_de_fuca_*.asc),
# the request pipeline and the CLI's JSON.
find_package(nlohmann_json 3 REQUIRED)
if(IACO3D_HAVE_OCTOMAP)
  iaco3d_add_test(iaco3d_test_route SOURCES test_route.cpp
    LIBS iaco3d_octomap nlohmann_json::nlohmann_json)
else()
  iaco3d_add_test(iaco3d_test_route SOURCES test_route.cpp LIBS nlohmann_json::nlohmann_json)
endif()
target_compile_definitions(iaco3d_test_route PRIVATE IACO3D_PLAN_EXE="$<TARGET_FILE:iaco3d_plan>")
add_dependencies(iaco3d_test_route iaco3d_plan)
# The route on a current's objective (issue 21 item 3: planners/cost_route.hpp, the request's
# better of the plane lattice and the route).
iaco3d_add_test(iaco3d_test_route_cost SOURCES test_route_cost.cpp)
# The route's legs on a current's objective (issue 21 item 3 along the route: each leg lattice's
# exact optimum and colonies on the time, on the real coast).
iaco3d_add_test(iaco3d_test_route_legs_cost SOURCES test_route_legs_cost.cpp)
