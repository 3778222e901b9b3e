<!-- A real two-robot team, wired end to end (docs/real_robots.md): per robot, in its
     namespace, slam_toolbox (map in <ns>/map, tf <ns>/map -> <ns>/odom) and move_base (goals in
     any frame tf reaches); multirobot_map_merge with known initial poses (the per-robot maps
     merged into /map in `world`); world_frames (the static tf world -> <ns>/map from the same
     initial poses, which multirobot_map_merge needs but does not publish); explore.launch.
     Your drivers bring odometry (tf <ns>/odom -> <ns>/base_link) and <ns>/base_scan.
     roslaunch cannot loop: copy a robot's block for more robots.

     slam_toolbox, move_base and multirobot_map_merge are not in Debian 12 (build them from
     source, docs/real_robots.md). slam:=false move_base:=false map_merge:=coexplore swaps in nothing for
     SLAM and move_base (something else provides maps and move_base actions, e.g. sim_node) and
     coexplore's map_merge_node for the merge: test/ros/real_team_standin.test runs this file so. -->
<launch>
  <arg name="robot_0" default="tb3_0" doc="first robot's namespace"/>
  <arg name="robot_1" default="tb3_1" doc="second robot's namespace"/>
  <arg name="x_0" default="0.0"/> <arg name="y_0" default="0.0"/> <arg name="yaw_0" default="0.0"/>
  <arg name="x_1" default="-1.0"/> <arg name="y_1" default="0.0"/> <arg name="yaw_1" default="0.0"/>
  <arg name="world_frame" default="world" doc="frame of the merged map and of the goals"/>
  <arg name="slam" default="true" doc="true: slam_toolbox per robot"/>
  <arg name="move_base" default="true" doc="true: move_base per robot"/>
  <arg name="map_merge" default="multirobot_map_merge" doc="multirobot_map_merge | coexplore (map_merge_node)"/>
  <arg name="strategy" default="coexplore"/>
  <arg name="autostart" default="true"/>

  <group ns="$(arg robot_0)">
    <!-- read by multirobot_map_merge (known_init_poses) and by world_frames -->
    <param name="map_merge/init_pose_x" value="$(arg x_0)"/>
    <param name="map_merge/init_pose_y" value="$(arg y_0)"/>
    <param name="map_merge/init_pose_z" value="0.0"/>
    <param name="map_merge/init_pose_yaw" value="$(arg yaw_0)"/>
    <node if="$(arg slam)" pkg="slam_toolbox" type="async_slam_toolbox_node" name="slam_toolbox" output="screen">
      <param name="mode" value="mapping"/>
      <param name="odom_frame" value="$(arg robot_0)/odom"/>
      <param name="map_frame" value="$(arg robot_0)/map"/>
      <param name="base_frame" value="$(arg robot_0)/base_link"/>
      <param name="scan_topic" value="base_scan"/>
      <param name="map_name" value="map"/>   <!-- relative: /$(arg robot_0)/map -->
      <param name="map_update_interval" value="1.0"/>
      <param name="minimum_travel_distance" value="0.5"/>   <!-- the paper's settings -->
      <param name="minimum_travel_heading" value="0.5"/>
    </node>
    <node if="$(arg move_base)" pkg="move_base" type="move_base" name="move_base" output="screen">
      <param name="global_costmap/global_frame" value="$(arg robot_0)/map"/>
      <param name="global_costmap/robot_base_frame" value="$(arg robot_0)/base_link"/>
      <param name="global_costmap/static_map" value="true"/>
      <param name="global_costmap/map_topic" value="/map"/>   <!-- the team map: plan into what teammates saw -->
      <param name="global_costmap/track_unknown_space" value="true"/>
      <param name="local_costmap/global_frame" value="$(arg robot_0)/odom"/>
      <param name="local_costmap/robot_base_frame" value="$(arg robot_0)/base_link"/>
      <param name="local_costmap/rolling_window" value="true"/>
      <param name="NavfnROS/allow_unknown" value="true"/>   <!-- frontiers lie at the unknown's edge -->
    </node>
  </group>

  <group ns="$(arg robot_1)">
    <param name="map_merge/init_pose_x" value="$(arg x_1)"/>
    <param name="map_merge/init_pose_y" value="$(arg y_1)"/>
    <param name="map_merge/init_pose_z" value="0.0"/>
    <param name="map_merge/init_pose_yaw" value="$(arg yaw_1)"/>
    <node if="$(arg slam)" pkg="slam_toolbox" type="async_slam_toolbox_node" name="slam_toolbox" output="screen">
      <param name="mode" value="mapping"/>
      <param name="odom_frame" value="$(arg robot_1)/odom"/>
      <param name="map_frame" value="$(arg robot_1)/map"/>
      <param name="base_frame" value="$(arg robot_1)/base_link"/>
      <param name="scan_topic" value="base_scan"/>
      <param name="map_name" value="map"/>
      <param name="map_update_interval" value="1.0"/>
      <param name="minimum_travel_distance" value="0.5"/>
      <param name="minimum_travel_heading" value="0.5"/>
    </node>
    <node if="$(arg move_base)" pkg="move_base" type="move_base" name="move_base" output="screen">
      <param name="global_costmap/global_frame" value="$(arg robot_1)/map"/>
      <param name="global_costmap/robot_base_frame" value="$(arg robot_1)/base_link"/>
      <param name="global_costmap/static_map" value="true"/>
      <param name="global_costmap/map_topic" value="/map"/>
      <param name="global_costmap/track_unknown_space" value="true"/>
      <param name="local_costmap/global_frame" value="$(arg robot_1)/odom"/>
      <param name="local_costmap/robot_base_frame" value="$(arg robot_1)/base_link"/>
      <param name="local_costmap/rolling_window" value="true"/>
      <param name="NavfnROS/allow_unknown" value="true"/>
    </node>
  </group>

  <!-- world -> <ns>/map for every robot, from the initial poses above -->
  <node pkg="coexplore" type="world_frames" name="world_frames" output="screen">
    <rosparam param="robots" subst_value="true">[$(arg robot_0), $(arg robot_1)]</rosparam>
    <param name="world_frame" value="$(arg world_frame)"/>
  </node>

  <node if="$(eval map_merge == 'multirobot_map_merge')" pkg="multirobot_map_merge" type="map_merge"
        name="map_merge" output="screen">
    <param name="robot_map_topic" value="map"/>
    <param name="robot_namespace" value=""/>
    <param name="merged_map_topic" value="/map"/>
    <param name="world_frame" value="$(arg world_frame)"/>
    <param name="known_init_poses" value="true"/>
    <param name="merging_rate" value="1.0"/>
  </node>
  <node if="$(eval map_merge == 'coexplore')" pkg="coexplore" type="map_merge_node"
        name="map_merge_node" output="screen">
    <rosparam command="load" file="$(find coexplore)/config/map_merge.yaml"/>
    <rosparam param="robots" subst_value="true">[$(arg robot_0), $(arg robot_1)]</rosparam>
    <param name="global_frame" value="$(arg world_frame)"/>
  </node>

  <include file="$(find coexplore)/launch/explore.launch">
    <arg name="robots" value="[$(arg robot_0), $(arg robot_1)]"/>
    <arg name="map_topic" value="/map"/>
    <arg name="strategy" value="$(arg strategy)"/>
    <arg name="autostart" value="$(arg autostart)"/>
  </include>
</launch>
