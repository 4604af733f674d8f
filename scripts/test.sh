#!/usr/bin/env bash
# Builds iaco3d with plain CMake (no ROS) and runs every unit test through ctest, then builds the
# catkin package and runs the rostests. Exits non-zero when anything fails.
# Run scripts/install_deps.sh first on a fresh machine (the README's test command does both).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${IACO3D_BUILD_DIR:-build-test}
JOBS=${IACO3D_JOBS:-$(nproc)}

echo "== plain CMake build (core, CLI, tests, benchmarks) in $BUILD"
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DIACO3D_BUILD_BENCH=ON
cmake --build "$BUILD" -j"$JOBS"

echo "== unit tests (ctest)"
ctest --test-dir "$BUILD" --output-on-failure -j"$JOBS" --timeout 600

if [ -f scripts/ros_test.sh ]; then
  echo "== ROS 1 (catkin build, catkin_lint, rostests)"
  bash scripts/ros_test.sh
fi
echo "== all tests passed"
