<!-- Exploration for real robots: only frontier_node and allocator_node. The team brings its own
     drivers, SLAM, map merge (publishing map_topic in the frame of the robots' tf) and one
     move_base per robot. The defaults are explore_lite's: one robot without namespace, tf frame
     base_link, the move_base action, the map on /map. A team: robots:="[tb3_0, tb3_1]" gives
     tb3_i/base_link and the tb3_i/move_base actions (docs/real_robots.md). -->
<launch>
  <arg name="robots" default="['']"
       doc="YAML list of robot namespaces (or a count N: robot_0 ...); [''] = one robot without namespace"/>
  <arg name="map_topic" default="/map"
       doc="merged nav_msgs/OccupancyGrid of the team (or a move_base global costmap; its _updates are applied)"/>
  <arg name="strategy" default="coexplore" doc="allocation strategy name or strategy YAML file"/>
  <arg name="seed" default="0" doc="seed of the allocation's random fallback"/>
  <arg name="robot_base_frame" default="base_link"
       doc="robots are looked up in tf as NAMESPACE/ROBOT_BASE_FRAME (ROBOT_BASE_FRAME without namespace), or a pattern with {robot}"/>
  <arg name="move_base_action" default="move_base"
       doc="each robot's goals go to NAMESPACE/MOVE_BASE_ACTION (MOVE_BASE_ACTION without namespace), or a pattern with {robot}"/>
  <arg name="rate" default="0.5" doc="planning ticks per second"/>
  <arg name="autostart" default="true"
       doc="false: wait for coexplore/start_exploration before sending goals"/>

  <node pkg="coexplore" type="frontier_node" name="frontier_node" output="screen">
    <rosparam command="load" file="$(find coexplore)/config/frontier.yaml"/>
    <rosparam param="robots" subst_value="true">$(arg robots)</rosparam>
    <param name="robot_base_frame" value="$(arg robot_base_frame)"/>
    <remap from="map" to="$(arg map_topic)"/>
  </node>

  <node pkg="coexplore" type="allocator_node" name="allocator_node" output="screen">
    <rosparam command="load" file="$(find coexplore)/config/allocator.yaml"/>
    <rosparam param="robots" subst_value="true">$(arg robots)</rosparam>
    <param name="strategy" value="$(arg strategy)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="rate" value="$(arg rate)"/>
    <param name="robot_base_frame" value="$(arg robot_base_frame)"/>
    <param name="move_base_action" value="$(arg move_base_action)"/>
    <param name="autostart" value="$(arg autostart)"/>
    <param name="map_topic" value="$(arg map_topic)"/>   <!-- gain_timeout's fail-safe -->
  </node>
</launch>
