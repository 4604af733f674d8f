# Scale (issue 12): thread-count independence, capacity, live-node memory, termination.
iaco3d_add_test(iaco3d_test_parallel SOURCES test_parallel.cpp)
