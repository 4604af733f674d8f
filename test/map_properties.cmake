# Property tests of every map source's checks (issue 10): the bathymetry source and ObstacleMap
# always, the OctoMap source when it is found.
if(IACO3D_HAVE_OCTOMAP)
  iaco3d_add_test(iaco3d_test_map_properties SOURCES test_map_properties.cpp LIBS iaco3d_octomap)
else()
  iaco3d_add_test(iaco3d_test_map_properties SOURCES test_map_properties.cpp)
endif()
