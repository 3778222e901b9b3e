<!-- explore_lite (m-explore noetic-devel) for one robot of a team, as m-explore's multi-robot
     setup runs it: in the robot's namespace, on the team map /map (frame `world`; the robot
     looked up as ROBOT/base_link), goals to ROBOT/move_base. Parameters: m-explore's
     explore/launch/explore.launch (the map-topic setup). -->
<launch>
  <arg name="robot" doc="the robot's namespace"/>
  <arg name="map_topic" default="/map"/>
  <group ns="$(arg robot)">
    <node pkg="explore_lite" type="explore" name="explore" output="log">
      <param name="robot_base_frame" value="$(arg robot)/base_link"/>
      <param name="costmap_topic" value="$(arg map_topic)"/>
      <param name="costmap_updates_topic" value="$(arg map_topic)_updates"/>
      <param name="visualize" value="false"/>
      <param name="planner_frequency" value="0.33"/>
      <param name="progress_timeout" value="30.0"/>
      <param name="potential_scale" value="3.0"/>
      <param name="orientation_scale" value="0.0"/>
      <param name="gain_scale" value="1.0"/>
      <param name="transform_tolerance" value="0.3"/>
      <param name="min_frontier_size" value="0.75"/>
    </node>
  </group>
</launch>
