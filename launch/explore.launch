<!-- Exploration for real robots: only frontier_node and allocator_node. The team brings its own
     drivers, SLAM, map merge (publishing map_topic in the frame of the robots' tf) and one
     move_base per robot, each under its namespace: <ns>/move_base action and the tf frame
     <ns>/base_link. Use with sim time or wall time as the rest of the system does.
     Example: roslaunch coexplore explore.launch robots:="[tb3_0, tb3_1]" map_topic:=/map
     (README.md, "Using it on real robots"). -->
<launch>
  <arg name="robots" default="[robot_0, robot_1, robot_2]" doc="YAML list of robot namespaces"/>
  <arg name="map_topic" default="/map" doc="merged nav_msgs/OccupancyGrid of the team"/>
  <arg name="strategy" default="coexplore" doc="allocation strategy name or strategy YAML file"/>
  <arg name="seed" default="0" doc="seed of the allocation's random fallback"/>
  <arg name="robot_base_frame" default="base_link" doc="robots are looked up in tf as NAMESPACE/ROBOT_BASE_FRAME"/>
  <arg name="rate" default="0.5" doc="planning ticks per second"/>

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
  </node>
</launch>
