#!/usr/bin/env bash
# Builds the ROS 1 planner in a catkin workspace outside the source tree, runs catkin_lint and
# every ROS test (the YAML-vs-tables gtest and the rostests of test/ros/), and exits non-zero
# when any of them fails.
#
#   scripts/ros_test.sh            workspace in ${IACO3D_WS:-/tmp/iaco3d_ws}
#   IACO3D_WS=/some/dir scripts/ros_test.sh
set -euo pipefail

REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
WS="${IACO3D_WS:-/tmp/iaco3d_ws}"
JOBS="${IACO3D_JOBS:-2}"
PY=(-DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3)

mkdir -p "$WS/src"
if [ -L "$WS/src/iaco3d" ] && [ "$(readlink -f "$WS/src/iaco3d")" != "$REPO" ]; then
  # A workspace this script made for another checkout: its CMake cache names the other source
  # tree, so start it afresh (only the script's own build products are removed).
  echo "ros_test.sh: $WS was built from $(readlink -f "$WS/src/iaco3d"); rebuilding it for $REPO"
  rm -rf "$WS/build" "$WS/devel" "$WS/ros_home" "$WS/ros_log" "$WS/src/iaco3d" "$WS/src/CMakeLists.txt" \
    "$WS/src/octomap_msgs"
elif [ -e "$WS/src/iaco3d" ] && [ ! -L "$WS/src/iaco3d" ]; then
  echo "ros_test.sh: $WS/src/iaco3d exists and is not a link made by this script; set IACO3D_WS" >&2
  exit 2
fi
mkdir -p "$WS/ros_home" "$WS/ros_log"
ln -sfn "$REPO" "$WS/src/iaco3d"
# octomap_msgs is not packaged in Debian 12: its message alone (test/ros/octomap_msgs_stub, the
# public Octomap.msg) is built in the workspace so that ~octomap is compiled and tested. A real
# octomap_msgs importable by Python (ROS from elsewhere) is used instead.
if ! /usr/bin/python3 -c 'import octomap_msgs' 2>/dev/null; then
  rm -rf "$WS/src/octomap_msgs" && cp -a "$REPO/test/ros/octomap_msgs_stub" "$WS/src/octomap_msgs"
fi

export PATH="/usr/bin:$PATH"  # Debian's python3 (catkin_pkg, rospkg), not a pyenv one
export ROS_HOME="$WS/ros_home" ROS_LOG_DIR="$WS/ros_log" ROS_HOSTNAME=localhost
unset ROS_MASTER_URI ROS_IP

echo "== catkin_lint"
# Lint the package's own files (tracked and new ones, not ignored build directories).
LINT="$WS/lint/iaco3d"
rm -rf "$WS/lint" && mkdir -p "$LINT"
if git -C "$REPO" rev-parse --git-dir >/dev/null 2>&1; then
  (cd "$REPO" && git ls-files -z -co --exclude-standard | xargs -0 cp --parents -t "$LINT" 2>/dev/null || true)
else
  cp -a "$REPO/." "$LINT"
fi
# Ignored on purpose: missing_file (the plain-CMake install of iaco3dConfig*.cmake, generated in the
# build tree, in a branch catkin never runs), uninstalled_script (scripts/ are developer tools) and
# missing_export_lib (the core is header-only: catkin_package exports its include path alone).
catkin_lint -W1 --strict --ignore missing_file --ignore uninstalled_script --ignore missing_export_lib "$LINT" ||
  { echo "ros_test.sh: catkin_lint reported problems" >&2; exit 1; }

cd "$WS"
echo "== catkin_make (workspace $WS)"
# catkin snapshots the environment of devel/setup.sh at configure time (build/catkin_generated/
# setup_cached.sh, the environment of every test): on a fresh workspace devel/lib/python3/
# dist-packages does not exist yet, so the snapshot had PYTHONPATH '' and the Python rostests
# could not import the package's generated messages (iaco3d.msg: the action; octomap_msgs).
# The folders exist before the first configure, and a workspace configured without them is
# configured again.
mkdir -p "$WS/devel/lib/python3/dist-packages"
FORCE=()
if [ -f "$WS/build/catkin_generated/setup_cached.sh" ] &&
   grep -q "^export PYTHONPATH=''" "$WS/build/catkin_generated/setup_cached.sh"; then
  FORCE=(--force-cmake)
fi
catkin_make -j"$JOBS" "${FORCE[@]}" "${PY[@]}"
if grep -q "^export PYTHONPATH=''" "$WS/build/catkin_generated/setup_cached.sh"; then
  echo "ros_test.sh: the tests' environment has no PYTHONPATH (build/catkin_generated/setup_cached.sh)" >&2
  exit 1
fi
echo "== catkin_make tests"
catkin_make -j"$JOBS" "${PY[@]}" tests

set +u  # setup.bash reads unset variables
# shellcheck disable=SC1091
source "$WS/devel/setup.bash"
set -u

echo "== run_tests"
rm -rf "$WS/build/test_results/iaco3d"
# run_tests exits 0 even when a test fails: catkin_test_results below decides.
catkin_make -j1 "${PY[@]}" run_tests_iaco3d || true
echo "== results"
# Every test must have left its result file (a missing one would not count as a failure).
for f in gtest-iaco3d_defaults_yaml_test gtest-iaco3d_cloud_conversion_test gtest-iaco3d_reconfigure_test \
         gtest-iaco3d_map_markers_unit_test gtest-iaco3d_octomap_message_test gtest-iaco3d_elevation_message_test \
         rostest-test_ros_map_topics \
         rostest-test_ros_planner_node rostest-test_ros_planner_nodelet \
         rostest-test_ros_bad_parameter rostest-test_ros_planner_frames rostest-test_ros_planner_octomap \
         rostest-test_ros_stress rostest-test_ros_services rostest-test_ros_plan_path rostest-test_ros_replan rostest-test_ros_demo rostest-test_ros_currents \
         rostest-test_ros_map_markers rostest-test_ros_map_markers_octomap; do
  if [ ! -s "$WS/build/test_results/iaco3d/$f.xml" ]; then
    echo "ros_test.sh: no result file $f.xml: the test did not run" >&2
    exit 1
  fi
done
catkin_test_results --verbose "$WS/build/test_results/iaco3d"
