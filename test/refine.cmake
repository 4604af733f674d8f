# Path refinement and vehicle limits (include/iaco3d/refine.hpp).
iaco3d_add_test(iaco3d_refine_tests SOURCES test_refine.cpp)
