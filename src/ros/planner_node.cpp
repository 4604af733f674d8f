// iaco3d ROS front end — planner_node: loads the iaco3d/PlannerNodelet, which holds all the logic.
#include <nodelet/loader.h>
#include <ros/ros.h>

#include "iaco3d/core/memory.hpp"

int main(int argc, char** argv) {
  iaco3d::keepFreedMemoryForReuse();  // requests reuse the pages of the ones before
  ros::init(argc, argv, "iaco3d_planner");
  nodelet::Loader loader(false);  // no load/unload services: this process runs one nodelet
  const nodelet::M_string remappings(ros::names::getRemappings());
  const nodelet::V_string args(argv + 1, argv + argc);
  if (!loader.load(ros::this_node::getName(), "iaco3d/PlannerNodelet", remappings, args)) {
    ROS_FATAL("planner_node: the iaco3d/PlannerNodelet could not start (see the error above)");
    return 1;
  }
  ros::spin();
  return 0;
}
