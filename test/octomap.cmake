# OctoMap adapter tests, and the conformance suite every map source runs (bathymetry always,
# OctoMap when it is found).
if(IACO3D_HAVE_OCTOMAP)
  find_package(nlohmann_json 3 REQUIRED)
  iaco3d_add_test(iaco3d_test_octomap SOURCES test_octomap.cpp
    LIBS iaco3d_octomap nlohmann_json::nlohmann_json)
  add_dependencies(iaco3d_test_octomap iaco3d_plan)  # the CLI tests run it
  iaco3d_add_test(iaco3d_test_conformance SOURCES test_conformance.cpp LIBS iaco3d_octomap)
else()
  iaco3d_add_test(iaco3d_test_conformance SOURCES test_conformance.cpp)
endif()

# Layering: include/iaco3d/maps/octomap.hpp is the only core header that includes octomap/.
add_test(NAME only_octomap_hpp_includes_octomap
  COMMAND bash -c "! grep -l -E '#include *[<\"]octomap/' \"${PROJECT_SOURCE_DIR}\"/include/iaco3d/*/*.hpp \"${PROJECT_SOURCE_DIR}\"/include/iaco3d/*.hpp | grep -v '/octomap.hpp$'")
