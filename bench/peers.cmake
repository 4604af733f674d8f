# Peer benchmark: iaco3d (IACO, ACO, exact lattice optimum, each raw and refined) beside OMPL's
# RRT*, BIT* and RRT-Connect + simplifier on the same maps. Debian's libompl-dev 1.5 gives
# OMPL_INCLUDE_DIRS / OMPL_LIBRARIES (no imported target). Run: scripts/peers.sh
find_package(ompl QUIET)
if(ompl_FOUND OR OMPL_FOUND)
  add_executable(iaco3d_peers peers_ompl.cpp)
  target_include_directories(iaco3d_peers SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(iaco3d_peers PRIVATE iaco3d_core ${OMPL_LIBRARIES})
  target_compile_options(iaco3d_peers PRIVATE -Wall -Wextra)
  target_compile_definitions(iaco3d_peers PRIVATE IACO3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  message(STATUS "iaco3d: OMPL ${OMPL_VERSION} found: peer benchmark iaco3d_peers enabled")
else()
  message(STATUS "iaco3d: OMPL not found: peer benchmark iaco3d_peers disabled")
endif()
# The OctoMap scenario when the adapter is built (cmake/optional/octomap.cmake).
if(TARGET iaco3d_peers AND TARGET iaco3d_octomap)
  target_link_libraries(iaco3d_peers PRIVATE iaco3d_octomap)
endif()
