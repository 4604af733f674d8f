# Unit tests (plain CMake, no ROS). Each area adds its executables in its own test/*.cmake file,
# so that separate parts of the suite can grow without editing one shared list.
find_package(GTest REQUIRED)
include(GoogleTest)

# iaco3d_add_test(NAME SOURCES... [LIBS ...]): a GoogleTest executable discovered by ctest.
function(iaco3d_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE iaco3d_core GTest::gtest_main ${T_LIBS})
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  target_compile_definitions(${name} PRIVATE
    IACO3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}" IACO3D_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

file(GLOB IACO3D_TEST_CMAKE CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(f ${IACO3D_TEST_CMAKE})
  include(${f})
endforeach()
