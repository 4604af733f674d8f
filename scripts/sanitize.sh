#!/usr/bin/env bash
# Sanitizer runs of iaco3d (docs/reliability.md, "Sanitizers").
#
#   scripts/sanitize.sh asan                 the whole ctest suite built with clang 14 and
#                                            -fsanitize=address,undefined -fno-sanitize-recover=undefined,
#                                            WITHOUT NDEBUG (the core's asserts are live: this is
#                                            also the Debug/assert pass), in build-asan/
#   scripts/sanitize.sh asan-ci              the same build, but only the test executables CI runs
#                                            (CI_TESTS below: parsers, maps, colonies, refinement,
#                                            bad input, the large-block cache)
#   scripts/sanitize.sh tsan                 the ROS planner node under ThreadSanitizer: a catkin
#                                            build with clang 14 and -fsanitize=thread in its own
#                                            workspace (${IACO3D_TSAN_WS:-/tmp/iaco3d_ws_tsan}),
#                                            then the rostests that run planner_node (and the ROS
#                                            stress test when the package has one); a TSan report
#                                            whose racing access or lock is in the planner's code
#                                            (src/, include/iaco3d/) fails the run
#                                            (scripts/tsan/triage.py sorts them)
#   scripts/sanitize.sh all                  both (the default)
#
# Environment: IACO3D_ASAN_BUILD_DIR (default build-asan), IACO3D_JOBS (default: nproc).
# Exits non-zero when a test fails or a sanitizer reports anything.
set -euo pipefail
cd "$(dirname "$0")/.."
REPO="$(pwd)"
MODE="${1:-all}"
JOBS="${IACO3D_JOBS:-$(nproc)}"
CC_BIN="${IACO3D_SAN_CC:-clang-14}"
CXX_BIN="${IACO3D_SAN_CXX:-clang++-14}"
SUPP="$REPO/scripts/sanitizer_suppressions"

# -O1 keeps the colony tests fast enough; no -DNDEBUG, so assert() is compiled in.
ASAN_FLAGS="-O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=undefined"
TSAN_FLAGS="-O1 -g -fno-omit-frame-pointer -fsanitize=thread"

export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1"
export LSAN_OPTIONS="suppressions=$SUPP/lsan.supp:print_suppressions=0"
export ASAN_SYMBOLIZER_PATH="${ASAN_SYMBOLIZER_PATH:-$(command -v llvm-symbolizer-14 || command -v llvm-symbolizer || true)}"

# The unit-test executables CI runs under ASan/UBSan (scripts/test.sh): the parsers, the map
# sources, the colonies, the refinement and the bad-input tests. The rest of the suite (equations,
# safety grade, optimum, core, CLI, quality, consumer, README table) runs under the sanitizers
# only in `scripts/sanitize.sh asan`.
CI_TESTS=(iaco3d_test_bathymetry iaco3d_gdal_tests iaco3d_test_octomap iaco3d_test_obstacle_map
          iaco3d_test_conformance iaco3d_test_map_properties iaco3d_test_planners
          iaco3d_test_request iaco3d_refine_tests iaco3d_refine_stage_tests iaco3d_test_errors
          iaco3d_test_memory)

# The test names of scripts/sanitizer_suppressions/known_failures.txt, joined by ':' (a gtest
# negative filter); each is announced, so a left-out test is never silent.
known_failures() {
  local f="$SUPP/known_failures.txt" names=() line
  [ -f "$f" ] || return 0
  while IFS= read -r line; do
    line="${line%%#*}"; line="${line// /}"
    [ -n "$line" ] && names+=("$line")
  done <"$f"
  [ ${#names[@]} -gt 0 ] || return 0
  echo "sanitize.sh: left out as known failures (scripts/sanitizer_suppressions/known_failures.txt): ${names[*]}" >&2
  local IFS=:
  echo "${names[*]}"
}

configure_asan() {
  local build="$1"
  echo "== ASan/UBSan build (clang 14, asserts live) in $build"
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Sanitize \
    -DCMAKE_C_COMPILER="$CC_BIN" -DCMAKE_CXX_COMPILER="$CXX_BIN" \
    -DCMAKE_CXX_FLAGS_SANITIZE="$ASAN_FLAGS" -DCMAKE_C_FLAGS_SANITIZE="$ASAN_FLAGS" \
    -DCMAKE_EXE_LINKER_FLAGS_SANITIZE="-fsanitize=address,undefined" \
    -DCMAKE_SHARED_LINKER_FLAGS_SANITIZE="-fsanitize=address,undefined" \
    -DIACO3D_BUILD_TESTS=ON -DIACO3D_BUILD_BENCH=OFF -DCMAKE_EXPORT_COMPILE_COMMANDS=ON \
    ${CMAKE_CXX_COMPILER_LAUNCHER:+-DCMAKE_CXX_COMPILER_LAUNCHER="$CMAKE_CXX_COMPILER_LAUNCHER"} >/dev/null
  # The asserts must be live: no compile command of this build may define NDEBUG.
  if grep -q -- '-DNDEBUG' "$build/compile_commands.json"; then
    echo "sanitize.sh: NDEBUG is set in $build: the asserts would be compiled out" >&2
    exit 1
  fi
}

# The whole ctest suite.
run_asan() {
  local build="${IACO3D_ASAN_BUILD_DIR:-build-asan}"
  configure_asan "$build"
  cmake --build "$build" -j"$JOBS"
  echo "== ctest under ASan/UBSan"
  local filter
  filter="$(known_failures)"
  ctest --test-dir "$build" --output-on-failure -j"$JOBS" --timeout 1200 ${filter:+-E "^(${filter//:/|})\$"}
}

# The CI subset: builds only CI_TESTS (and the CLI some of them run) and runs each executable.
run_asan_ci() {
  local build="${IACO3D_ASAN_BUILD_DIR:-build-asan}" t failed=()
  configure_asan "$build"
  local have=() targets
  targets="$(cmake --build "$build" --target help | sed -n 's/^\.\.\. //p')"
  for t in "${CI_TESTS[@]}"; do grep -qx "$t" <<<"$targets" && have+=("$t"); done
  # The CLI (and the io library) first; then the test executables JOBS at a time: make builds
  # several goals of one invocation one after another, and each is one source file.
  cmake --build "$build" -j"$JOBS" --target iaco3d_plan
  printf '%s\n' "${have[@]}" | xargs -P "$JOBS" -I{} cmake --build "$build" --target {}
  local filter
  filter="$(known_failures)"
  for t in "${have[@]}"; do
    echo "== $t under ASan/UBSan"
    (cd "$build/test" && "./$t" --gtest_brief=1 ${filter:+--gtest_filter="-$filter"}) || failed+=("$t")
  done
  if [ ${#failed[@]} -gt 0 ]; then
    echo "sanitize.sh: failed under ASan/UBSan: ${failed[*]}" >&2
    exit 1
  fi
  echo "== ASan/UBSan: ${have[*]} passed"
}

run_tsan() {
  local ws="${IACO3D_TSAN_WS:-/tmp/iaco3d_ws_tsan}"
  local logdir="$ws/tsan_reports"
  local py=(-DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3)
  echo "== ThreadSanitizer catkin build of the ROS planner in $ws"
  mkdir -p "$ws/src" "$ws/ros_home" "$ws/ros_log"
  if [ -L "$ws/src/iaco3d" ] && [ "$(readlink -f "$ws/src/iaco3d")" != "$REPO" ]; then
    rm -rf "$ws/build" "$ws/devel" "$ws/src/CMakeLists.txt"
  fi
  ln -sfn "$REPO" "$ws/src/iaco3d"
  export PATH="/usr/bin:$PATH"
  export ROS_HOME="$ws/ros_home" ROS_LOG_DIR="$ws/ros_log" ROS_HOSTNAME=localhost
  unset ROS_MASTER_URI ROS_IP
  (cd "$ws" && catkin_make -j"$JOBS" "${py[@]}" -DCMAKE_BUILD_TYPE=Sanitize \
    -DCMAKE_C_COMPILER="$CC_BIN" -DCMAKE_CXX_COMPILER="$CXX_BIN" \
    -DCMAKE_CXX_FLAGS_SANITIZE="$TSAN_FLAGS" -DCMAKE_C_FLAGS_SANITIZE="$TSAN_FLAGS" \
    -DCMAKE_EXE_LINKER_FLAGS_SANITIZE="-fsanitize=thread" \
    -DCMAKE_SHARED_LINKER_FLAGS_SANITIZE="-fsanitize=thread" tests)
  set +u
  # shellcheck disable=SC1091
  source "$ws/devel/setup.bash"
  set -u
  rm -rf "$logdir" && mkdir -p "$logdir"
  # Every TSan-built process writes its reports to $logdir/tsan.PID; exitcode 66 makes a raced
  # node fail its test as well.
  export TSAN_OPTIONS="log_path=$logdir/tsan:exitcode=66:second_deadlock_stack=1:suppressions=$SUPP/tsan.supp:history_size=4"
  # Only tests whose nodes are TSan-built executables: the nodelet manager (/usr/lib/nodelet)
  # is not instrumented and cannot load an instrumented plugin, so the nodelet test's settings run
  # in planner_node here (scripts/tsan/planner_node_threads.test).
  local tests=("iaco3d planner_node.test" "iaco3d planner_octomap.test"
               "$REPO/scripts/tsan/planner_node_threads.test")
  for t in stress.test ros_stress.test; do [ -f "test/ros/$t" ] && tests+=("iaco3d $t"); done
  local failed=0 t
  for t in "${tests[@]}"; do
    echo "== rostest $t under ThreadSanitizer"
    # shellcheck disable=SC2086  # "PKG FILE" or one path
    rostest --text $t || failed=1
  done
  if compgen -G "$logdir/tsan.*" >/dev/null; then
    # Debian's roscpp/nodelet/tf2/boost are not instrumented: sort the reports (scripts/tsan/triage.py
    # says how) and fail on those made by the planner's own code.
    echo "== ThreadSanitizer reports (full reports in $logdir):"
    python3 scripts/tsan/triage.py "$logdir" "$REPO" || failed=1
  fi
  [ "$failed" = 0 ] || exit 1
  echo "== ThreadSanitizer: rostests passed, no report in the planner's code"
}

case "$MODE" in
  asan) run_asan ;;
  asan-ci) run_asan_ci ;;
  tsan) run_tsan ;;
  all) run_asan && run_tsan ;;
  *) echo "usage: scripts/sanitize.sh [asan|asan-ci|tsan|all]" >&2; exit 2 ;;
esac
