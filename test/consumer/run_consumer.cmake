# ctest driver of the consumer test: install the build tree into a fresh prefix, then configure,
# build and run test/consumer against that prefix only: main.cpp, and the C++ block of README.md's
# section "Using the library" (extracted here, so the test fails when the README example stops
# compiling or running). With CROSS_CXX (a second compiler, e.g. clang++ when this build uses g++),
# the README example is built with it too and must print the same output, digit for digit: the
# same seeds give the same paths with both compilers.
#   cmake -DIACO3D_BINARY_DIR=... -DIACO3D_SOURCE_DIR=... -DCONSUMER_SOURCE_DIR=... -DWORK_DIR=...
#         [-DCROSS_CXX=clang++-14] -P run_consumer.cmake
foreach(v IACO3D_BINARY_DIR IACO3D_SOURCE_DIR CONSUMER_SOURCE_DIR WORK_DIR)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "run_consumer.cmake needs -D${v}=...")
  endif()
endforeach()

function(step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err
                  WORKING_DIRECTORY "${IACO3D_SOURCE_DIR}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "consumer test: ${what} failed (${rc}):\n${out}\n${err}")
  endif()
  message(STATUS "consumer test: ${what}: ok")
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

# The README's library example: the first ```cpp block after "## Using the library".
function(extract_readme_example out_file)
  file(READ "${IACO3D_SOURCE_DIR}/README.md" readme)
  string(FIND "${readme}" "## Using the library" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "consumer test: README.md has no section \"## Using the library\"")
  endif()
  string(SUBSTRING "${readme}" ${at} -1 readme)
  string(FIND "${readme}" "```cpp\n" begin)
  if(begin EQUAL -1)
    message(FATAL_ERROR "consumer test: README.md's \"Using the library\" has no ```cpp block")
  endif()
  math(EXPR begin "${begin} + 7")
  string(SUBSTRING "${readme}" ${begin} -1 readme)
  string(FIND "${readme}" "\n```" end)
  string(SUBSTRING "${readme}" 0 ${end} code)
  file(WRITE "${out_file}" "${code}\n")
endfunction()

set(prefix "${WORK_DIR}/prefix")
set(example "${WORK_DIR}/readme_example.cpp")
file(REMOVE_RECURSE "${WORK_DIR}")
extract_readme_example("${example}")
step("install into ${prefix}" ${CMAKE_COMMAND} --install "${IACO3D_BINARY_DIR}" --prefix "${prefix}")

# Configures and builds the consumer project in WORK_DIR/build-NAME with the extra cmake ARGN.
function(build_consumer name)
  step("configure (${name})" ${CMAKE_COMMAND} -S "${CONSUMER_SOURCE_DIR}" -B "${WORK_DIR}/build-${name}"
       -DCMAKE_BUILD_TYPE=Release "-DCMAKE_PREFIX_PATH=${prefix}" "-DEXPECTED_PREFIX=${prefix}"
       -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF "-DREADME_EXAMPLE=${example}" ${ARGN})
  step("build (${name})" ${CMAKE_COMMAND} --build "${WORK_DIR}/build-${name}")
endfunction()

build_consumer(default)
step("run main.cpp" "${WORK_DIR}/build-default/consumer")
message(STATUS "${last_output}")
step("run the README example" "${WORK_DIR}/build-default/readme_example")
set(default_output "${last_output}")
message(STATUS "${default_output}")
if(NOT default_output MATCHES "^exact lattice optimum ")
  message(FATAL_ERROR "consumer test: the README example printed no path:\n${default_output}")
endif()

if(CROSS_CXX)
  build_consumer(cross "-DCMAKE_CXX_COMPILER=${CROSS_CXX}")
  step("run the README example built with ${CROSS_CXX}" "${WORK_DIR}/build-cross/readme_example")
  if(NOT last_output STREQUAL default_output)
    message(FATAL_ERROR "consumer test: the README example prints different paths with ${CROSS_CXX}:\n"
                        "default compiler:\n${default_output}\n${CROSS_CXX}:\n${last_output}")
  endif()
  message(STATUS "consumer test: same output with ${CROSS_CXX}")
endif()
file(REMOVE_RECURSE "${WORK_DIR}")
