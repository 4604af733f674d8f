# Ocean currents (issue 21): the fields, the vehicle's travel cost, the time-optimal lattice path.
iaco3d_add_test(iaco3d_test_currents SOURCES test_currents.cpp test_travel_cost.cpp)
# The NetCDF reader, when libnetcdf was found (cmake/optional/currents.cmake).
if(IACO3D_HAVE_NETCDF)
  iaco3d_add_test(iaco3d_test_currents_netcdf SOURCES test_currents_netcdf.cpp LIBS iaco3d_currents)
endif()
# The exact optimum on edge costs (planners/optimal_cost.hpp).
iaco3d_add_test(iaco3d_test_optimal_cost SOURCES test_optimal_cost.cpp)
# The request through a current (request.hpp, planners/cost_model.hpp, refine/cost_refine.hpp).
iaco3d_add_test(iaco3d_test_request_currents SOURCES test_request_currents.cpp)
# The CLI's --currents (src/currents_cli.hpp), when libnetcdf was found.
if(IACO3D_HAVE_NETCDF)
  iaco3d_add_test(iaco3d_test_cli_currents SOURCES test_cli_currents.cpp
                  LIBS nlohmann_json::nlohmann_json)
  target_compile_definitions(iaco3d_test_cli_currents PRIVATE
                             IACO3D_PLAN_EXE="$<TARGET_FILE:iaco3d_plan>")
  add_dependencies(iaco3d_test_cli_currents iaco3d_plan)
endif()
# The time bounds, the lazy exact optimum and the route's heuristic (planners/cost_bounds.hpp,
# lazy_optimum.hpp, cost_route.hpp).
iaco3d_add_test(iaco3d_test_cost_bounds SOURCES test_cost_bounds.cpp)
