# Scale (issue 12): thread-count independence, capacity, live-node memory, termination.
iaco3d_add_test(iaco3d_test_parallel SOURCES test_parallel.cpp)
# The fast graph build equals the plain exact one (SegmentFan, nodes out of reach).
iaco3d_add_test(iaco3d_test_scale_graph SOURCES test_scale_graph.cpp)
# Memory kept between requests (LargeBlockCache): a process-wide cache, so a binary of its own.
iaco3d_add_test(iaco3d_test_memory SOURCES test_memory.cpp)
