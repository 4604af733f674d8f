<!-- The demo (issue 24 item 4): the planner on the bundled Juan de Fuca coast grid, RViz with
     config/iaco3d.rviz, and a scripted scenario (scripts/ros_demo.py): a crossing of the strait,
     an obstacle cloud dropped across the path (the planner replans round it, say why on ~status),
     then the way back. Frames as planner.launch: utm (the grid) -> map (local, RViz's fixed
     frame). RViz's view is moved onto the whole map (ros_demo.py's rviz mode: config/iaco3d.rviz's
     own view is for the 21 km shelf, and RViz clips beyond 100 km).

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
    <arg name="rviz" value="false"/>
  </include>
  <!-- RViz with config/iaco3d.rviz, its view moved onto the whole coast (ros_demo.py in its rviz mode):
       the config's own view is for planner.launch's 21 km shelf -->
  <node if="$(arg rviz)" pkg="iaco3d" type="ros_demo.py" name="demo_rviz"
        args="--rviz $(find iaco3d)/config/iaco3d.rviz">
    <param name="planner" value="/iaco3d_planner"/>
  </node>
  <!-- after planner.launch's config, which sets it to 1: the coast is 179 km wide, 1.2 km deep -->
  <param name="iaco3d_planner/marker_exaggeration" value="$(arg marker_exaggeration)"/>
  <node pkg="iaco3d" type="ros_demo.py" name="demo_scenario" output="screen">
    <param name="planner" value="/iaco3d_planner"/>
    <param name="pause_s" value="$(arg pause_s)"/>
    <param name="steps" value="$(arg steps)"/>
  </node>
</launch>
