# Ocean currents (issue 21): the fields, the vehicle's travel cost, the time-optimal lattice path.
iaco3d_add_test(iaco3d_test_currents SOURCES test_currents.cpp)
