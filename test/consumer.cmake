# Consumer test: `cmake --install` this build into a temporary prefix, then build and run
# test/consumer (find_package(iaco3d) + iaco3d::core) against it, with README.md's library example;
# the example is built a second time with the other compiler (clang++ when this build uses g++,
# g++ otherwise) and must print the same paths (test/consumer/run_consumer.cmake).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  find_program(IACO3D_CROSS_CXX NAMES clang++-14 clang++ DOC "second compiler of the consumer test")
else()
  find_program(IACO3D_CROSS_CXX NAMES g++-12 g++ DOC "second compiler of the consumer test")
endif()
if(NOT IACO3D_CROSS_CXX)
  message(WARNING "iaco3d_consumer: no second C++ compiler found; the cross-compiler comparison is "
                  "skipped (install clang-14: scripts/install_deps.sh)")
  set(IACO3D_CROSS_CXX "")
endif()
add_test(NAME iaco3d_consumer
  COMMAND ${CMAKE_COMMAND}
    -DIACO3D_BINARY_DIR=${PROJECT_BINARY_DIR}
    -DIACO3D_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_LIST_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_work
    -DCROSS_CXX=${IACO3D_CROSS_CXX}
    -P ${CMAKE_CURRENT_LIST_DIR}/consumer/run_consumer.cmake)
set_tests_properties(iaco3d_consumer PROPERTIES TIMEOUT 900 LABELS consumer)
