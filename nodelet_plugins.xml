<library path="lib/libiaco3d_nodelet">
  <class name="iaco3d/PlannerNodelet" type="iaco3d::ros1::PlannerNodelet" base_class_type="nodelet::Nodelet">
    <description>
      3D underwater path planner (IACO of Yang et al. 2015, classic ACO or the exact lattice optimum):
      start/goal poses in, nav_msgs/Path out; live obstacles from sensor_msgs/PointCloud2.
    </description>
  </class>
</library>
