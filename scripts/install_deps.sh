#!/usr/bin/env bash
# Installs every Debian 12 package iaco3d needs to build, test and benchmark (run as root).
set -euo pipefail
export DEBIAN_FRONTEND=noninteractive
APT="apt-get install -y -q -o DPkg::Lock::Timeout=600 --no-install-recommends"
# clang-14, libclang-rt-14-dev, libfuzzer-14-dev, llvm-14: the sanitizer and fuzzing passes
# (scripts/sanitize.sh, scripts/fuzz.sh): clang, its ASan/UBSan/TSan runtimes, libFuzzer, llvm-symbolizer.
# universal-ctags: the function-length table of docs/architecture.md (scripts/update_architecture.sh).
if [ "${IACO3D_SKIP_APT_UPDATE:-0}" != 1 ]; then apt-get update -q; fi
$APT build-essential cmake git libeigen3-dev libgtest-dev libgmock-dev libcli11-dev \
  nlohmann-json3-dev libgdal-dev liboctomap-dev octomap-tools libbenchmark-dev libompl-dev \
  python3-numpy python3-matplotlib clang-format universal-ctags \
  clang-14 libclang-rt-14-dev libfuzzer-14-dev llvm-14 \
  catkin ros-cmake-modules libroscpp-dev libgeometry-msgs-dev libnav-msgs-dev \
  libvisualization-msgs-dev libsensor-msgs-dev libnodeletlib-dev libnodeletlib-tools pluginlib-dev \
  librostest-dev python3-rostest python3-roslaunch rospack-tools rosbash catkin-lint \
  libtf2-ros-dev libtf2-eigen-dev libtf2-geometry-msgs-dev libdiagnostic-updater-dev tf2-tools \
  python3-rostopic python3-rosnode python3-geometry-msgs python3-nav-msgs \
  python3-rosservice python3-diagnostic-msgs \
  python3-sensor-msgs python3-tf2-msgs python3-visualization-msgs python3-nodelet
# Ocean currents (issue 21, src/currents_netcdf.cpp): libnetcdf-dev reads CF NetCDF files;
# netcdf-bin's ncgen writes the test fixtures (test/data/currents/make_currents_fixtures.py).
$APT libnetcdf-dev netcdf-bin
# tf2-tools: tf2_ros/static_transform_publisher, the robot's pose in tf for the frames rostest.
# The ROS node's own msg/srv (message_generation: gencpp, genpy; the std_msgs / geometry_msgs
# definitions they include), /diagnostics (diagnostic_updater, above) and dynamic_reconfigure
# (its messages, C++ headers and Python client dynparam); docs/ros.md.
$APT ros-message-generation ros-message-runtime python3-gencpp python3-genmsg python3-genpy \
  ros-std-msgs ros-geometry-msgs libstd-msgs-dev \
  libdynamic-reconfigure-config-init-mutex-dev python3-dynamic-reconfigure
# ~plan_path (actionlib): the C++ server, the Python client of the rostests, and the definitions
# of actionlib_msgs and nav_msgs the action's generated messages include.
$APT libactionlib-dev python3-actionlib libactionlib-msgs-dev python3-actionlib-msgs \
  ros-actionlib-msgs ros-nav-msgs
# RViz and its screenshot (scripts/rviz_snapshot.sh): rviz under Xvfb (xvfb-run needs xauth), the
# screen grab (python3-pil's ImageGrab over XCB), rospy and tf2 for the script's client.
$APT rviz xvfb xauth python3-pil python3-rospy python3-tf2-ros python3-yaml
