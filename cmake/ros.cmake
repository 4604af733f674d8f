# The ROS 1 planner: included by the top-level CMakeLists.txt only under catkin (catkin_make /
# catkin build); a plain `cmake -S . -B build` never reads this file.
#
# Targets: iaco3d_nodelet (the iaco3d/PlannerNodelet plugin: all the ROS logic), planner_node (its
# main only loads the nodelet), iaco3d_defaults_yaml (prints config/iaco3d.yaml from the tables);
# tests: iaco3d_defaults_yaml_test (gtest) and the rostests in test/ros/.
# catkin_lint evaluates both branches of every if(): give the GNUInstallDirs names used by the
# plain-CMake install rules of CMakeLists.txt (never run under catkin) values it can follow.
set(CMAKE_INSTALL_BINDIR bin)
set(CMAKE_INSTALL_LIBDIR lib)
set(CMAKE_INSTALL_INCLUDEDIR include)

set(IACO3D_ROS_COMPONENTS
  roscpp nodelet pluginlib geometry_msgs nav_msgs sensor_msgs visualization_msgs diagnostic_msgs
  tf2 tf2_ros tf2_eigen std_msgs diagnostic_updater dynamic_reconfigure actionlib actionlib_msgs)
find_package(catkin REQUIRED COMPONENTS ${IACO3D_ROS_COMPONENTS} message_generation)

# The package's own interfaces: ~map_bounds (msg/MapBounds.msg), ~load_map (srv/LoadMap.srv) and
# ~plan_path (action/PlanPath.action); gencpp and genpy generate them (C++ headers
# iaco3d/MapBounds.h, iaco3d/LoadMap.h, iaco3d/PlanPathAction.h; the Python modules rostopic,
# rosservice and actionlib's clients need).
add_message_files(FILES MapBounds.msg)
add_service_files(FILES LoadMap.srv LoadCurrents.srv)
add_action_files(FILES PlanPath.action)
generate_messages(DEPENDENCIES std_msgs geometry_msgs nav_msgs actionlib_msgs)

# The core is header-only: other catkin packages get its include path and no library
# (scripts/ros_test.sh tells catkin_lint that missing_export_lib is intended).
catkin_package(
  INCLUDE_DIRS include
  CATKIN_DEPENDS ${IACO3D_ROS_COMPONENTS} message_runtime
  DEPENDS EIGEN3)

# --- the nodelet library and the node -------------------------------------------------------------
# PointCloud2 -> points, validated: a library of its own, with no node handle (unit tests and the
# libFuzzer harness call it directly).
add_library(iaco3d_cloud_conversion STATIC src/ros/cloud_conversion.cpp)
set_target_properties(iaco3d_cloud_conversion PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(iaco3d_cloud_conversion SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(iaco3d_cloud_conversion PUBLIC iaco3d_core)
target_compile_options(iaco3d_cloud_conversion PRIVATE -Wall -Wextra)
add_dependencies(iaco3d_cloud_conversion ${catkin_EXPORTED_TARGETS})

add_library(iaco3d_nodelet SHARED src/ros/planner_nodelet.cpp src/ros/parameters.cpp
  src/ros/diagnostics.cpp src/ros/map_loading.cpp src/ros/reconfigure.cpp src/ros/map_markers.cpp
  src/ros/elevation_message.cpp)
target_include_directories(iaco3d_nodelet SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
# OctoMap trees as ~map_file when cmake/optional/octomap.cmake (included later) found OctoMap.
# ~currents_file / ~load_currents read CF NetCDF through iaco3d_currents (cmake/optional/
# currents.cmake, included later: libnetcdf when found, else the reader says it is missing).
target_link_libraries(iaco3d_nodelet PUBLIC iaco3d_cloud_conversion iaco3d_io iaco3d_currents
  $<TARGET_NAME_IF_EXISTS:iaco3d_octomap> ${catkin_LIBRARIES})
target_compile_options(iaco3d_nodelet PRIVATE -Wall -Wextra)
add_dependencies(iaco3d_nodelet ${catkin_EXPORTED_TARGETS} ${${PROJECT_NAME}_EXPORTED_TARGETS})

# ~octomap (octomap_msgs/Octomap) when octomap_msgs is found and OctoMap is (cmake/optional/
# octomap.cmake, included later, defines iaco3d_octomap; here OctoMap is looked for directly).
# Debian 12 has no octomap_msgs: scripts/ros_test.sh builds test/ros/octomap_msgs_stub (the
# message alone) in the test workspace so that CI builds and tests the topic.
find_package(octomap_msgs QUIET)
find_package(octomap QUIET)
if(octomap_msgs_FOUND AND octomap_FOUND)
  target_sources(iaco3d_nodelet PRIVATE src/ros/octomap_message.cpp)
  target_include_directories(iaco3d_nodelet SYSTEM PRIVATE ${octomap_msgs_INCLUDE_DIRS})
  target_compile_definitions(iaco3d_nodelet PUBLIC IACO3D_HAVE_OCTOMAP_MSGS)
  add_dependencies(iaco3d_nodelet ${octomap_msgs_EXPORTED_TARGETS})
  set(IACO3D_OCTOMAP_MSGS ON)
  message(STATUS "iaco3d: ~octomap topic enabled (octomap_msgs found)")
else()
  message(STATUS "iaco3d: no ~octomap topic (octomap_msgs or OctoMap not found)")
endif()

add_executable(planner_node src/ros/planner_node.cpp)
target_include_directories(planner_node SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(planner_node PRIVATE iaco3d_core ${catkin_LIBRARIES})  # core/memory.hpp
target_compile_options(planner_node PRIVATE -Wall -Wextra)
# planner_node finds the nodelet through pluginlib at run time; build both together.
add_dependencies(planner_node iaco3d_nodelet)

add_executable(iaco3d_defaults_yaml src/ros/defaults_yaml_main.cpp)
target_link_libraries(iaco3d_defaults_yaml PRIVATE iaco3d_core $<TARGET_NAME_IF_EXISTS:iaco3d_octomap>)

install(TARGETS iaco3d_nodelet
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS planner_node iaco3d_defaults_yaml RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/iaco3d/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY launch config data DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
# demo.launch's scenario node.
catkin_install_python(PROGRAMS scripts/ros_demo.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# --- tests ----------------------------------------------------------------------------------------
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)

  # (catkin's gtest support provides GTest::gtest and GTest::gtest_main.)
  # config/iaco3d.yaml must equal what the Options tables generate (no ROS master needed).
  catkin_add_gtest(iaco3d_defaults_yaml_test test/ros/test_defaults_yaml.cpp)
  target_link_libraries(iaco3d_defaults_yaml_test iaco3d_core $<TARGET_NAME_IF_EXISTS:iaco3d_octomap> GTest::gtest_main)
  target_compile_definitions(iaco3d_defaults_yaml_test PRIVATE IACO3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  # cloudToPoints on malformed clouds (no ROS master needed).
  catkin_add_gtest(iaco3d_cloud_conversion_test test/ros/test_cloud_conversion.cpp)
  target_link_libraries(iaco3d_cloud_conversion_test iaco3d_cloud_conversion ${catkin_LIBRARIES} GTest::gtest_main)
  target_include_directories(iaco3d_cloud_conversion_test SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})

  # dynamic_reconfigure from the options tables (no ROS master needed).
  catkin_add_gtest(iaco3d_reconfigure_test test/ros/test_reconfigure.cpp)
  target_link_libraries(iaco3d_reconfigure_test iaco3d_nodelet ${catkin_LIBRARIES} GTest::gtest_main)
  target_include_directories(iaco3d_reconfigure_test SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})

  # One gtest client, run against the node and against the nodelet in a manager.
  add_rostest_gtest(iaco3d_ros_tests test/ros/planner_node.test test/ros/test_planner.cpp)
  target_link_libraries(iaco3d_ros_tests iaco3d_nodelet ${catkin_LIBRARIES} GTest::gtest)
  target_include_directories(iaco3d_ros_tests SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_compile_definitions(iaco3d_ros_tests PRIVATE IACO3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             IACO3D_PLAN_EXE="$<TARGET_FILE:iaco3d_plan>")
  target_link_libraries(iaco3d_ros_tests nlohmann_json::nlohmann_json)
  # The CLI: the test compares its path with make_plan's for the same request.
  add_dependencies(iaco3d_ros_tests planner_node iaco3d_nodelet iaco3d_plan)
  add_rostest(test/ros/planner_nodelet.test DEPENDENCIES iaco3d_ros_tests)
  # /diagnostics, ~load_map / ~map_bounds and dynamic_reconfigure (services.test).
  add_rostest_gtest(iaco3d_services_tests test/ros/services.test test/ros/test_services.cpp)
  target_link_libraries(iaco3d_services_tests iaco3d_nodelet ${catkin_LIBRARIES} GTest::gtest)
  target_include_directories(iaco3d_services_tests SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  add_dependencies(iaco3d_services_tests planner_node iaco3d_nodelet)
  add_rostest(test/ros/bad_parameter.test DEPENDENCIES iaco3d_ros_tests)
  # REP 105 frames, the start from tf (a static transform in the launch), the goal pose itself.
  add_rostest(test/ros/planner_frames.test DEPENDENCIES iaco3d_ros_tests)
  # ~elevation + ~elevation_info: images and georeferences checked and converted (no master).
  catkin_add_gtest(iaco3d_elevation_message_test test/ros/test_elevation_message.cpp)
  target_link_libraries(iaco3d_elevation_message_test iaco3d_nodelet ${catkin_LIBRARIES} GTest::gtest_main)
  target_include_directories(iaco3d_elevation_message_test SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_compile_definitions(iaco3d_elevation_message_test PRIVATE IACO3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # The RViz markers: built without a master (seabed bound, colours, voxel coarsening), then
  # received from the node (latched, types, bounded, local frame) on a grid and on a tree.
  catkin_add_gtest(iaco3d_map_markers_unit_test test/ros/test_map_markers_unit.cpp)
  target_link_libraries(iaco3d_map_markers_unit_test iaco3d_nodelet ${catkin_LIBRARIES} GTest::gtest_main)
  target_include_directories(iaco3d_map_markers_unit_test SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  add_rostest_gtest(iaco3d_map_markers_tests test/ros/map_markers.test test/ros/test_map_markers.cpp)
  target_link_libraries(iaco3d_map_markers_tests iaco3d_nodelet ${catkin_LIBRARIES} GTest::gtest)
  target_include_directories(iaco3d_map_markers_tests SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  add_dependencies(iaco3d_map_markers_tests planner_node iaco3d_nodelet)
  # ~plan_path: every outcome code, cancel within 0.1 s in each stage of a 1e6-node request.
  add_rostest(test/ros/plan_path.test DEPENDENCIES planner_node iaco3d_nodelet)
  # ~replan_period_s: the periodic replan follows the robot, an unchanged path is not republished.
  add_rostest(test/ros/replan.test DEPENDENCIES planner_node iaco3d_nodelet)
  # Ocean currents (issue 21): ~currents_file, ~load_currents, ETA stamps, the vehicle options
  # through reconfigure, the action's overrides and costs, the current and ground-speed markers;
  # a map update replans only when it invalidates the path (issue 24).
  add_rostest(test/ros/currents.test DEPENDENCIES planner_node iaco3d_nodelet)
  # launch/demo.launch (without RViz) starts and its scenario plans, replans, returns.
  add_rostest(test/ros/demo.test DEPENDENCIES planner_node iaco3d_nodelet)
  # >= 1,000 hostile messages and calls, then alive, a correct path and bounded RSS.
  add_rostest(test/ros/stress.test DEPENDENCIES iaco3d_nodelet)
  # OctoMap trees as ~map_file, when OctoMap is found (find_package above).
  if(octomap_FOUND)
    add_rostest(test/ros/planner_octomap.test DEPENDENCIES iaco3d_ros_tests)
    add_rostest(test/ros/map_markers_octomap.test DEPENDENCIES iaco3d_map_markers_tests)
  endif()
  if(IACO3D_OCTOMAP_MSGS)
    # octomap_msgs/Octomap messages checked and converted (no ROS master needed).
    catkin_add_gtest(iaco3d_octomap_message_test test/ros/test_octomap_message.cpp)
    target_link_libraries(iaco3d_octomap_message_test iaco3d_nodelet ${catkin_LIBRARIES} GTest::gtest_main)
    target_include_directories(iaco3d_octomap_message_test SYSTEM PRIVATE ${catkin_INCLUDE_DIRS}
                               ${octomap_msgs_INCLUDE_DIRS})
    target_compile_definitions(iaco3d_octomap_message_test PRIVATE IACO3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    # ~octomap: a message planned like the same tree from a file, replacing a file map; a
    # malformed one refused with the map kept.
    add_rostest(test/ros/map_topics.test DEPENDENCIES planner_node iaco3d_nodelet)
  endif()
endif()
