<?xml version="1.0"?>
<package format="3">
  <name>iaco3d</name>
  <version>0.1.0</version>
  <description>
    3D underwater path planning with the Improved Ant Colony Optimization (IACO) of Yang et al. 2015:
    a ROS-free, Eigen-only C++17 header library, a command-line planner, and a ROS 1 planner
    nodelet / node (start and goal poses in, nav_msgs/Path out).
  </description>
  <maintainer email="iaco3d@example.org">iaco3d maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <!-- the core library and the CLI; every name is a rosdep key (docs/ros.md, "rosdep keys") -->
  <depend>eigen</depend>
  <build_depend>cli11</build_depend>
  <build_depend>nlohmann-json-dev</build_depend>
  <depend>libgdal-dev</depend>
  <depend>liboctomap-dev</depend>

  <!-- the ROS planner -->
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>std_msgs</depend>
  <depend>actionlib</depend>
  <depend>actionlib_msgs</depend>
  <!-- optional (~octomap, cmake/ros.cmake); not in Debian 12: scripts/ros_test.sh builds the
       message from test/ros/octomap_msgs_stub -->
  <depend>octomap_msgs</depend>
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_eigen</depend>
  <exec_depend>rosparam</exec_depend>
  <exec_depend>roslaunch</exec_depend>
  <exec_depend>rviz</exec_depend>  <!-- only for planner.launch rviz:=true -->

  <test_depend>rostest</test_depend>
  <test_depend>gtest</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
