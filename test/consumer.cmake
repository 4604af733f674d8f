# Consumer test: `cmake --install` this build into a temporary prefix, then build and run
# test/consumer (find_package(iaco3d) + iaco3d::core) against it.
add_test(NAME iaco3d_consumer
  COMMAND ${CMAKE_COMMAND}
    -DIACO3D_BINARY_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_LIST_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_work
    -P ${CMAKE_CURRENT_LIST_DIR}/consumer/run_consumer.cmake)
set_tests_properties(iaco3d_consumer PROPERTIES TIMEOUT 300 LABELS consumer)
