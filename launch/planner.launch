<!-- The iaco3d planner on a bathymetry grid.
     roslaunch iaco3d planner.launch [map_file:=...] [currents_file:=...] [config:=...] [preset:=paper] [goal_topic:=...] [rviz:=true]
     Goals: RViz's "2D Nav Goal" tool publishes /move_base_simple/goal, remapped to ~goal below
     (RViz's tool sets z = 0, the sea surface, which is free water when min_depth is 0).
     Frames (REP 105, docs/ros.md): the grid's coordinates are the frame utm (~grid_frame auto:
     utm for a grid, octomap for a tree), every output is in the local frame map (~frame_id, origin ~map_origin: by default the grid's
     lower-left corner at z = 0), and the node publishes the static transform utm -> map. With no
     ~start or ~odom, a goal plans from the robot's pose in tf (~robot_frame base_link). -->
<launch>
  <arg name="map_file" default="$(find iaco3d)/data/a_flat_shelf_21x21.asc" doc="bathymetry grid (.asc, or a raster GDAL reads)"/>
  <arg name="currents_file" default="" doc="ocean currents, a CF NetCDF file ('': still water; ~load_currents changes it)"/>
  <arg name="config" default="$(find iaco3d)/config/iaco3d.yaml" doc="planner parameters (defaults: the library's)"/>
  <arg name="goal_topic" default="/move_base_simple/goal" doc="where goals come from: remapped to ~goal"/>
  <arg name="algorithm" default="iaco" doc="iaco, aco or optimal"/>
  <arg name="preset" default="" doc="paper or default: start from iaco3d::preset(preset) and the library's defaults instead of loading config"/>
  <arg name="rviz" default="false" doc="also start RViz with config/iaco3d.rviz"/>

  <node pkg="iaco3d" type="planner_node" name="iaco3d_planner" output="screen" required="true">
    <!-- config sets every planner parameter, which would override the preset: with a preset the
         node starts from the library's defaults and the preset instead. -->
    <rosparam if="$(eval preset == '')" command="load" file="$(arg config)"/>
    <param if="$(eval preset != '')" name="preset" value="$(arg preset)"/>
    <param name="map_file" value="$(arg map_file)"/>
    <param name="currents_file" value="$(arg currents_file)"/>
    <param name="algorithm" value="$(arg algorithm)"/>
    <remap from="~goal" to="$(arg goal_topic)"/>
  </node>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find iaco3d)/config/iaco3d.rviz"/>
</launch>
