#!/usr/bin/env bash
# Builds iaco3d with plain CMake (no ROS) and runs every unit test through ctest; then the
# parsers, map, colony, refinement and bad-input tests under ASan/UBSan with the asserts live
# (scripts/sanitize.sh asan-ci; `scripts/sanitize.sh asan` runs the whole suite), each libFuzzer harness
# for a short time (scripts/fuzz.sh), and the catkin build with the rostests. Exits non-zero when
# anything fails. Run scripts/install_deps.sh first on a fresh machine (the README's test command
# does both).
#
#   IACO3D_FUZZ_SECONDS   seconds per fuzzer (default 20; 0 replays the corpora only)
#   IACO3D_SKIP_SANITIZE=1 / IACO3D_SKIP_FUZZ=1   leave those passes out (local runs only)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${IACO3D_BUILD_DIR:-build-test}
JOBS=${IACO3D_JOBS:-$(nproc)}
export IACO3D_JOBS="$JOBS"
START=$(date +%s)
stamp() { echo "   ($(( $(date +%s) - START )) s since the start of test.sh)"; }

echo "== plain CMake build (core, CLI, tests, benchmarks) in $BUILD"
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DIACO3D_BUILD_BENCH=ON
cmake --build "$BUILD" -j"$JOBS"

echo "== unit tests (ctest)"
ctest --test-dir "$BUILD" --output-on-failure -j"$JOBS" --timeout 600
stamp

if [ "${IACO3D_SKIP_SANITIZE:-0}" != 1 ]; then
  echo "== the unit tests under ASan/UBSan, asserts live (clang 14)"
  IACO3D_ASAN_BUILD_DIR="$BUILD-asan" bash scripts/sanitize.sh asan-ci
  stamp
fi

if [ "${IACO3D_SKIP_FUZZ:-0}" != 1 ]; then
  echo "== libFuzzer harnesses, ${IACO3D_FUZZ_SECONDS:-20} s each"
  IACO3D_FUZZ_BUILD_DIR="$BUILD-fuzz" bash scripts/fuzz.sh "${IACO3D_FUZZ_SECONDS:-20}"
  stamp
fi

if [ -f scripts/ros_test.sh ]; then
  echo "== ROS 1 (catkin build, catkin_lint, rostests)"
  bash scripts/ros_test.sh
  stamp
fi
echo "== all tests passed"
