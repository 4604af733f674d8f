<?xml version="1.0"?>
<package format="2">
  <name>octomap_msgs</name>
  <version>0.3.5</version>
  <description>
    The message octomap_msgs/Octomap of OctoMap/octomap_msgs (BSD), for building and testing
    iaco3d's ~octomap topic where octomap_msgs is not packaged (Debian 12): scripts/ros_test.sh
    copies this directory into the test workspace. Only Octomap.msg; no conversions.h.
  </description>
  <maintainer email="iaco3d@example.org">iaco3d</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
</package>
