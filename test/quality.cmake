# Quality regression of the colonies against the exact optimum on the bundled bathymetry
# (issue 3): fails when IACO's mean gap rises above the measured bound plus a margin.
iaco3d_add_test(iaco3d_test_quality SOURCES test_quality.cpp)
