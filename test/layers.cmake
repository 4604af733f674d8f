# The layers of include/iaco3d hold (docs/architecture.md): no header includes one of a higher
# layer (core < search < maps < planners, refine < request.hpp, planner.hpp < iaco3d.hpp).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME header_layers
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_layers.py
                   ${PROJECT_SOURCE_DIR}/include)
endif()
