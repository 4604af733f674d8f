# Planning in any topology (issue 9): the global route, leg lattices, planAlongRoute on the
# topology fixtures (test/route_fixtures.hpp) and on the real coast (data/e_juan_de_fuca_*.asc).
if(IACO3D_HAVE_OCTOMAP)
  iaco3d_add_test(iaco3d_test_route SOURCES test_route.cpp LIBS iaco3d_octomap)
else()
  iaco3d_add_test(iaco3d_test_route SOURCES test_route.cpp)
endif()
