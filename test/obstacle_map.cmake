# ObstacleMap (include/iaco3d/maps/obstacle_map.hpp): base map + live obstacle points, used by the
# ROS planner for ~cloud_in; tested here without ROS.
iaco3d_add_test(iaco3d_test_obstacle_map SOURCES test_obstacle_map.cpp)
