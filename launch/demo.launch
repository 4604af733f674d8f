<!-- The demo (issue 24 item 4): the planner on the bundled Juan de Fuca coast grid, RViz with
     config/iaco3d.rviz, and a scripted scenario (scripts/ros_demo.py): a crossing of the strait,
     an obstacle cloud dropped across the path (the planner replans round it, say why on ~status),
     then the way back. Frames as planner.launch: utm (the grid) -> map (local, RViz's fixed
     frame).

       roslaunch iaco3d demo.launch              # with RViz
       roslaunch iaco3d demo.launch rviz:=false  # headless (test/ros/demo.test)
-->
<launch>
  <arg name="rviz" default="true" doc="start RViz with config/iaco3d.rviz"/>
  <arg name="pause_s" default="4" doc="seconds between the scenario's steps"/>
  <arg name="steps" default="3" doc="how many of the scenario's 3 steps to run (2: stop after the replan)"/>
  <arg name="marker_exaggeration" default="8" doc="vertical exaggeration of the RViz markers"/>
  <include file="$(find iaco3d)/launch/planner.launch">
    <arg name="map_file" value="$(find iaco3d)/data/e_juan_de_fuca_coast_179x106.asc"/>
    <arg name="goal_topic" value="/iaco3d_planner/goal"/>
    <arg name="rviz" value="$(arg rviz)"/>
  </include>
  <!-- after planner.launch's config, which sets it to 1: the coast is 179 km wide, 1.2 km deep -->
  <param name="iaco3d_planner/marker_exaggeration" value="$(arg marker_exaggeration)"/>
  <node pkg="iaco3d" type="ros_demo.py" name="demo_scenario" output="screen">
    <param name="planner" value="/iaco3d_planner"/>
    <param name="pause_s" value="$(arg pause_s)"/>
    <param name="steps" value="$(arg steps)"/>
  </node>
</launch>
