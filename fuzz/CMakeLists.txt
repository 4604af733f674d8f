# libFuzzer harnesses of iaco3d (docs/reliability.md, "Fuzzing"). A project of its own, built with
# clang (libFuzzer is a clang feature) and ASan + UBSan, asserts live (no NDEBUG):
#
#   cmake -S fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++-14 && cmake --build build-fuzz -j2
#   scripts/fuzz.sh SECONDS      # builds them, then runs each on its corpus for SECONDS
#
# Harnesses (each fuzz_NAME.cpp, seed corpus in corpus/NAME/):
#   esri_ascii  readEsriAscii (include/iaco3d/maps/bathymetry.hpp)
#   octomap     readOcTree + checkOctreeFile (include/iaco3d/maps/octomap.hpp), when OctoMap is found
#   gdal        readGdalGrid through /vsimem/ (src/gdal_grid.cpp), when GDAL is found
#   currents    readCurrentsNetcdfMemory (src/currents_netcdf.cpp), when libnetcdf is found
#   plan        plan + refine on a fuzzed small grid, with the path invariants checked
#   request     planRequest itself (options, ends, limits, stops, route) on a fuzzed small grid,
#               every delivered path checked by the library's PathValidator
#   cloud       iaco3d::ros1::cloudToPoints (src/ros/cloud_conversion.hpp), when that file exists
#               and the ROS message headers are installed
cmake_minimum_required(VERSION 3.16)
project(iaco3d_fuzz LANGUAGES CXX)

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "iaco3d fuzz: libFuzzer needs clang (-DCMAKE_CXX_COMPILER=clang++-14), not "
                      "${CMAKE_CXX_COMPILER_ID}")
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Fuzz)  # none of the standard types: no -DNDEBUG, flags below only
endif()

set(IACO3D_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/..)
set(IACO3D_FUZZ_FLAGS -O1 -g -fno-omit-frame-pointer -fsanitize=fuzzer,address,undefined
                      -fno-sanitize-recover=undefined)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)

# iaco3d_add_fuzzer(NAME SOURCES... [LIBS ...] [DEFS ...])
function(iaco3d_add_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS;DEFS;INCLUDES" ${ARGN})
  add_executable(fuzz_${name} ${F_SOURCES})
  target_include_directories(fuzz_${name} PRIVATE ${IACO3D_ROOT}/include ${IACO3D_ROOT}/src
                                                  ${CMAKE_CURRENT_SOURCE_DIR})
  target_include_directories(fuzz_${name} SYSTEM PRIVATE ${F_INCLUDES})
  target_compile_options(fuzz_${name} PRIVATE ${IACO3D_FUZZ_FLAGS} -Wall -Wextra)
  target_compile_definitions(fuzz_${name} PRIVATE ${F_DEFS})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_${name} PRIVATE Eigen3::Eigen Threads::Threads ${F_LIBS})
  list(APPEND IACO3D_FUZZERS ${name})
  set(IACO3D_FUZZERS ${IACO3D_FUZZERS} PARENT_SCOPE)
endfunction()

iaco3d_add_fuzzer(esri_ascii SOURCES fuzz_esri_ascii.cpp)
iaco3d_add_fuzzer(plan SOURCES fuzz_plan.cpp)
iaco3d_add_fuzzer(request SOURCES fuzz_request.cpp)

find_package(octomap QUIET)
if(octomap_FOUND AND TARGET octomap)
  iaco3d_add_fuzzer(octomap SOURCES fuzz_octomap.cpp LIBS octomap DEFS IACO3D_HAVE_OCTOMAP)
else()
  message(STATUS "iaco3d fuzz: OctoMap not found: no octomap harness")
endif()

find_package(GDAL QUIET)
if(GDAL_FOUND)
  iaco3d_add_fuzzer(gdal SOURCES fuzz_gdal.cpp ${IACO3D_ROOT}/src/gdal_grid.cpp LIBS GDAL::GDAL
                    DEFS IACO3D_HAVE_GDAL)
else()
  message(STATUS "iaco3d fuzz: GDAL not found: no gdal harness")
endif()

find_package(netCDF QUIET CONFIG)
if(netCDF_FOUND AND TARGET netCDF::netcdf)
  set(IACO3D_CURRENTS_LIBS netCDF::netcdf)
  set(IACO3D_CURRENTS_DEFS IACO3D_HAVE_NETCDF)
  if(GDAL_FOUND)
    list(APPEND IACO3D_CURRENTS_LIBS GDAL::GDAL)
    list(APPEND IACO3D_CURRENTS_DEFS IACO3D_HAVE_GDAL)
  endif()
  iaco3d_add_fuzzer(currents SOURCES fuzz_currents.cpp ${IACO3D_ROOT}/src/currents_netcdf.cpp
                    LIBS ${IACO3D_CURRENTS_LIBS} DEFS ${IACO3D_CURRENTS_DEFS})
else()
  message(STATUS "iaco3d fuzz: netCDF not found: no currents harness")
endif()

# The PointCloud2 conversion of the ROS planner: only its message headers are needed (no ROS
# master, no catkin): sensor_msgs, roscpp_serialization/roscpp_traits, tf2_eigen's Eigen types.
set(IACO3D_CLOUD_HEADER ${IACO3D_ROOT}/src/ros/cloud_conversion.hpp)
find_path(IACO3D_SENSOR_MSGS_INCLUDE sensor_msgs/PointCloud2.h PATHS /usr/include /opt/ros/noetic/include)
if(EXISTS ${IACO3D_CLOUD_HEADER} AND EXISTS ${IACO3D_ROOT}/src/ros/cloud_conversion.cpp
   AND IACO3D_SENSOR_MSGS_INCLUDE)
  find_library(IACO3D_ROSCPP_SERIALIZATION roscpp_serialization)
  find_library(IACO3D_ROSTIME rostime)
  find_library(IACO3D_CPP_COMMON cpp_common)
  iaco3d_add_fuzzer(cloud SOURCES fuzz_cloud.cpp ${IACO3D_ROOT}/src/ros/cloud_conversion.cpp
                    INCLUDES ${IACO3D_SENSOR_MSGS_INCLUDE}
                    LIBS ${IACO3D_ROSCPP_SERIALIZATION} ${IACO3D_ROSTIME} ${IACO3D_CPP_COMMON})
else()
  message(STATUS "iaco3d fuzz: no src/ros/cloud_conversion.hpp (or no sensor_msgs headers): no cloud harness")
endif()

# The list of harnesses built, for scripts/fuzz.sh.
string(REPLACE ";" "\n" IACO3D_FUZZERS_LINES "${IACO3D_FUZZERS}")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/fuzzers.txt "${IACO3D_FUZZERS_LINES}\n")
