# A project that uses an installed iaco3d, as a user would (run by test/consumer.cmake).
cmake_minimum_required(VERSION 3.16)
project(iaco3d_consumer LANGUAGES CXX)
find_package(iaco3d REQUIRED)
if(DEFINED EXPECTED_PREFIX AND NOT iaco3d_DIR MATCHES "^${EXPECTED_PREFIX}/")
  message(FATAL_ERROR "iaco3d found at ${iaco3d_DIR}, not in the install prefix ${EXPECTED_PREFIX}")
endif()
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE iaco3d::core)
if(DEFINED README_EXAMPLE)  # the C++ block of README.md's "Using the library"
  add_executable(readme_example ${README_EXAMPLE})
  target_link_libraries(readme_example PRIVATE iaco3d::core)
endif()
