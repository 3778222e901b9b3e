<!-- frontier_node alone: frontiers and robot-to-frontier distances of a merged map. -->
<launch>
  <arg name="map_topic" default="map" doc="nav_msgs/OccupancyGrid to extract frontiers from"/>
  <arg name="robots" default="1" doc="a count N (robot_0 ... robot_{N-1}, looked up in tf as robot_i/base_link) or a YAML list of namespaces"/>
  <arg name="distance_downsample" default="1" doc="compute distances on a k-times coarser grid"/>
  <node pkg="coexplore" type="frontier_node" name="frontier_node" output="screen">
    <rosparam command="load" file="$(find coexplore)/config/frontier.yaml"/>
    <rosparam param="robots" subst_value="true">$(arg robots)</rosparam>
    <param name="distance_downsample" value="$(arg distance_downsample)"/>
    <remap from="map" to="$(arg map_topic)"/>
  </node>
</launch>
