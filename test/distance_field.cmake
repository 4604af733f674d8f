# The distance field of the OctoMap source's quick answers (issue 12 item 4); the tree cases
# when OctoMap is found.
if(IACO3D_HAVE_OCTOMAP)
  iaco3d_add_test(iaco3d_test_distance_field SOURCES test_distance_field.cpp LIBS iaco3d_octomap)
else()
  iaco3d_add_test(iaco3d_test_distance_field SOURCES test_distance_field.cpp)
endif()
