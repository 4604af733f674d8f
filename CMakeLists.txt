cmake_minimum_required(VERSION 3.16)
project(iaco3d VERSION 0.1.0 LANGUAGES CXX)

# Under catkin (catkin_make / catkin build) the ROS targets are added as well; plain
# `cmake -S . -B build` stays ROS-free (the installed catkin would otherwise be picked up).
if(DEFINED CATKIN_DEVEL_PREFIX OR CATKIN_TOPLEVEL)
  set(IACO3D_ROS ON)
else()
  set(IACO3D_ROS OFF)
endif()

option(IACO3D_BUILD_TESTS "Build the unit tests" ON)
option(IACO3D_BUILD_BENCH "Build the benchmarks" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)  # iaco3d/core/parallel.hpp (std::thread)

# catkin_package() must come before the first target (the ROS targets link those defined below).
if(IACO3D_ROS)
  include(cmake/ros.cmake)
endif()

# --- the header-only core: Eigen only --------------------------------------------------------
add_library(iaco3d_core INTERFACE)
add_library(iaco3d::core ALIAS iaco3d_core)
set_target_properties(iaco3d_core PROPERTIES EXPORT_NAME core)
target_include_directories(iaco3d_core INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(iaco3d_core INTERFACE Eigen3::Eigen Threads::Threads)
target_compile_features(iaco3d_core INTERFACE cxx_std_17)

# --- map file reading for the front ends (GDAL optional) --------------------------------------
find_package(GDAL QUIET)
add_library(iaco3d_io STATIC src/gdal_grid.cpp)
target_link_libraries(iaco3d_io PUBLIC iaco3d_core)
target_include_directories(iaco3d_io PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src>)
set_target_properties(iaco3d_io PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(GDAL_FOUND)
  target_compile_definitions(iaco3d_io PRIVATE IACO3D_HAVE_GDAL)
  target_link_libraries(iaco3d_io PRIVATE GDAL::GDAL)
  message(STATUS "iaco3d: GDAL ${GDAL_VERSION} found: GeoTIFF / NetCDF bathymetry enabled")
endif()

# --- the CLI ----------------------------------------------------------------------------------
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
add_executable(iaco3d_plan src/iaco3d_plan.cpp)
target_link_libraries(iaco3d_plan PRIVATE iaco3d_io CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(iaco3d_plan PRIVATE -Wall -Wextra)

# --- optional parts (OctoMap adapter, ...): each cmake/optional/*.cmake adds its own targets -----
file(GLOB IACO3D_OPTIONAL_CMAKE CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmake/optional/*.cmake)
foreach(f ${IACO3D_OPTIONAL_CMAKE})
  include(${f})
endforeach()

# --- tests -------------------------------------------------------------------------------------
if(IACO3D_BUILD_TESTS AND NOT IACO3D_ROS)
  enable_testing()
  add_subdirectory(test)
endif()

if(IACO3D_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# --- install and export: find_package(iaco3d) gives iaco3d::core --------------------------------
if(NOT IACO3D_ROS)
  include(GNUInstallDirs)
  include(CMakePackageConfigHelpers)
  install(TARGETS iaco3d_core EXPORT iaco3dTargets)
  install(DIRECTORY include/iaco3d DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(TARGETS iaco3d_plan RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(EXPORT iaco3dTargets NAMESPACE iaco3d:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/iaco3d)
  configure_package_config_file(cmake/iaco3dConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/iaco3dConfig.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/iaco3d)
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/iaco3dConfigVersion.cmake
    COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/iaco3dConfig.cmake
                ${CMAKE_CURRENT_BINARY_DIR}/iaco3dConfigVersion.cmake
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/iaco3d)
endif()
