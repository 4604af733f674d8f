iaco3d_add_test(iaco3d_core_tests SOURCES test_core.cpp)
