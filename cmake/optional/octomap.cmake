# OctoMap adapter (include/iaco3d/maps/octomap.hpp), optional: without OctoMap the CLI reads
# bathymetry only and says so for .bt / .ot files.
# OctoMap 1.9's config defines the un-namespaced imported targets `octomap` and `octomath`: link
# the target (not ${OCTOMAP_INCLUDE_DIRS}) and never name a target of ours `octomap`.
find_package(octomap QUIET)
if(octomap_FOUND AND TARGET octomap)
  set(IACO3D_HAVE_OCTOMAP ON)
  add_library(iaco3d_octomap INTERFACE)
  add_library(iaco3d::octomap ALIAS iaco3d_octomap)
  target_link_libraries(iaco3d_octomap INTERFACE iaco3d_core octomap)
  target_compile_definitions(iaco3d_octomap INTERFACE IACO3D_HAVE_OCTOMAP)
  target_link_libraries(iaco3d_plan PRIVATE iaco3d_octomap)
  # Writes the bundled example trees of data/ (scripts/make_octomap_examples.sh runs it).
  add_executable(iaco3d_make_octomap_examples scripts/make_octomap_examples.cpp)
  target_link_libraries(iaco3d_make_octomap_examples PRIVATE iaco3d_octomap)
  target_include_directories(iaco3d_make_octomap_examples PRIVATE ${PROJECT_SOURCE_DIR}/test)
  target_compile_options(iaco3d_make_octomap_examples PRIVATE -Wall -Wextra)
  message(STATUS "iaco3d: OctoMap ${octomap_VERSION} found: .bt / .ot maps enabled")
else()
  set(IACO3D_HAVE_OCTOMAP OFF)
  message(STATUS "iaco3d: OctoMap not found: .bt / .ot maps disabled")
endif()
