<!-- A real two-robot team, wired end to end (docs/real_robots.md, docs/real_stack.md): per robot,
     in its namespace, launch/robot_real.launch (slam_gmapping or slam_toolbox: map <ns>/map in
     frame <ns>/map, tf <ns>/map -> <ns>/odom; move_base with config/move_base.yaml, its global
     costmap in <ns>/map on the robot's own map); world_frames (static tf world -> <ns>/map from
     the initial poses <ns>/map_merge/init_pose_*, where each robot's odometry started); the team
     map /map in `world`; explore.launch on /map, so goals are in `world` and each move_base
     transforms them into its own map. Your drivers bring odometry (tf <ns>/odom ->
     <ns>/base_link) and <ns>/base_scan. Copy a robot's block for more robots (or use
     team_real.launch, robots robot_0 ...).

     The team map: map_merge:=coexplore (default) places every robot map on one grid in `world`
     (grid_*) through world -> <ns>/map, whatever the initial poses and however the maps grow.
     multirobot_map_merge with known initial poses shifts each map by its init pose read as a
     number of cells and puts its output's origin at minus half its size (m-explore
     noetic-devel's merging_pipeline.cpp), so its /map is in `world` only when every initial
     pose is 0 and the maps are gmapping's fixed, symmetric ones: use it only with odometry that
     starts at the world's origin (as real_stack_sim.launch does).

     slam, move_base and multirobot_map_merge are not in Debian 12 (tools/realstack/ builds
     them). slam:=false move_base:=false swaps in nothing for SLAM and move_base (something else
     provides the maps and the move_base actions, e.g. sim_node): test/ros/real_team_standin.test
     runs this file so. -->
<launch>
  <arg name="robot_0" default="tb3_0" doc="first robot's namespace"/>
  <arg name="robot_1" default="tb3_1" doc="second robot's namespace"/>
  <arg name="x_0" default="0.0"/> <arg name="y_0" default="0.0"/> <arg name="yaw_0" default="0.0"/>
  <arg name="x_1" default="-1.0"/> <arg name="y_1" default="0.0"/> <arg name="yaw_1" default="0.0"/>
  <arg name="world_frame" default="world" doc="frame of the merged map and of the goals"/>
  <arg name="slam" default="gmapping" doc="gmapping | slam_toolbox | false (no SLAM)"/>
  <arg name="move_base" default="true" doc="true: move_base per robot"/>
  <arg name="map_merge" default="coexplore" doc="coexplore (map_merge_node) | multirobot_map_merge (initial poses 0 only)"/>
  <arg name="map_half_size" default="25.6" doc="m: gmapping's map spans -half .. +half about where the robot started"/>
  <arg name="grid_x0" default="-25.6" doc="m: the team map's lower-left corner in world_frame"/>
  <arg name="grid_y0" default="-25.6"/>
  <arg name="grid_size" default="51.2" doc="m: the team map's side (hold the whole building)"/>
  <arg name="strategy" default="coexplore"/>
  <arg name="autostart" default="true"/>

  <include file="$(find coexplore)/launch/robot_real.launch">
    <arg name="robot" value="$(arg robot_0)"/> <arg name="slam" value="$(arg slam)"/>
    <arg name="move_base" value="$(arg move_base)"/> <arg name="map_half_size" value="$(arg map_half_size)"/>
    <arg name="x" value="$(arg x_0)"/> <arg name="y" value="$(arg y_0)"/> <arg name="yaw" value="$(arg yaw_0)"/>
  </include>
  <include file="$(find coexplore)/launch/robot_real.launch">
    <arg name="robot" value="$(arg robot_1)"/> <arg name="slam" value="$(arg slam)"/>
    <arg name="move_base" value="$(arg move_base)"/> <arg name="map_half_size" value="$(arg map_half_size)"/>
    <arg name="x" value="$(arg x_1)"/> <arg name="y" value="$(arg y_1)"/> <arg name="yaw" value="$(arg yaw_1)"/>
  </include>

  <!-- world -> <ns>/map for every robot, from the initial poses above -->
  <node pkg="coexplore" type="world_frames" name="world_frames" output="screen">
    <rosparam param="robots" subst_value="true">[$(arg robot_0), $(arg robot_1)]</rosparam>
    <param name="world_frame" value="$(arg world_frame)"/>
  </node>

  <node if="$(eval map_merge == 'multirobot_map_merge')" pkg="multirobot_map_merge" type="map_merge"
        name="map_merge" output="screen" respawn="true">
    <param name="robot_map_topic" value="map"/>
    <param name="robot_namespace" value=""/>
    <param name="merged_map_topic" value="/map"/>
    <param name="world_frame" value="$(arg world_frame)"/>
    <param name="known_init_poses" value="true"/>
    <param name="merging_rate" value="1.0"/>
    <param name="discovery_rate" value="0.5"/>
  </node>
  <node if="$(eval map_merge == 'coexplore')" pkg="coexplore" type="map_merge_node"
        name="map_merge_node" output="screen">
    <rosparam command="load" file="$(find coexplore)/config/map_merge.yaml"/>
    <rosparam param="robots" subst_value="true">[$(arg robot_0), $(arg robot_1)]</rosparam>
    <param name="global_frame" value="$(arg world_frame)"/>
    <rosparam param="grid_origin" subst_value="true">[$(arg grid_x0), $(arg grid_y0)]</rosparam>
    <param name="grid_width" value="$(arg grid_size)"/>
    <param name="grid_height" value="$(arg grid_size)"/>
  </node>

  <include file="$(find coexplore)/launch/explore.launch">
    <arg name="robots" value="[$(arg robot_0), $(arg robot_1)]"/>
    <arg name="map_topic" value="/map"/>
    <arg name="strategy" value="$(arg strategy)"/>
    <arg name="autostart" value="$(arg autostart)"/>
  </include>
</launch>
