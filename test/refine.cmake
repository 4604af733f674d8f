# Path refinement and vehicle limits (include/iaco3d/refine/refine.hpp), and their CLI flags / JSON.
iaco3d_add_test(iaco3d_refine_tests SOURCES test_refine.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(iaco3d_refine_tests PRIVATE IACO3D_PLAN_EXE="$<TARGET_FILE:iaco3d_plan>")
add_dependencies(iaco3d_refine_tests iaco3d_plan)
# The refinement's stages one by one, on analytic maps (test_refine_stages.cpp).
iaco3d_add_test(iaco3d_refine_stage_tests SOURCES test_refine_stages.cpp)
# The exact ends of a request: joins, snapping, what the outcome says (issue 23).
iaco3d_add_test(iaco3d_test_ends SOURCES test_ends.cpp)
# The one path validator (include/iaco3d/refine/validate.hpp).
iaco3d_add_test(iaco3d_test_validate SOURCES test_validate.cpp)
# The best side of every obstacle: corridor paths and the request's choice (issue 23 item 3).
iaco3d_add_test(iaco3d_test_sides SOURCES test_sides.cpp)
