<!-- A real team of 1-4 robots robot_0 ... (PREFIX0, PREFIX1, ...) on the upstream stack: per robot
     launch/robot_real.launch (SLAM + move_base), the team map /map in `world` from
     multirobot_map_merge or coexplore's map_merge_node, world_frames (tf world -> ROBOT/map from
     each robot's map_merge/init_pose_*), and the explorer: coexplore (explore.launch on /map) or
     explore_lite (m-explore's multi-robot setup: one explore_lite per robot, each on the team
     map /map, sending its own robot's move_base goals). The drivers bring odometry, tf
     ROBOT/odom -> ROBOT/base_link -> laser and ROBOT/base_scan. roslaunch cannot loop: robots
     beyond 4 need another block. Frames and geometry: docs/real_stack.md. -->
<launch>
  <arg name="robots" default="2" doc="number of robots (1-4)"/>
  <arg name="prefix" default="robot_" doc="robot i's namespace is PREFIXi"/>
  <arg name="slam" default="gmapping" doc="gmapping | slam_toolbox | none"/>
  <arg name="move_base" default="true" doc="false: something else serves PREFIXi/move_base"/>
  <arg name="map_merge" default="multirobot_map_merge" doc="multirobot_map_merge | coexplore (map_merge_node)"/>
  <arg name="explorer" default="coexplore" doc="coexplore (frontier_node + allocator_node) | explore_lite (one per robot)"/>
  <arg name="strategy" default="coexplore" doc="coexplore's allocation strategy name or YAML file"/>
  <arg name="seed" default="0" doc="the allocation's random fallback"/>
  <arg name="map_half_size" default="25.6" doc="m: gmapping's map spans -half .. +half about the world's origin"/>
  <arg name="gmapping_overrides" default="" doc="YAML of slam_gmapping params loaded after config/gmapping.yaml"/>
  <arg name="slam_toolbox_overrides" default="" doc="YAML of slam_toolbox params loaded after config/slam_toolbox.yaml"/>
  <arg name="move_base_overrides" default="" doc="YAML of move_base params loaded after config/move_base.yaml"/>
  <arg name="world_frame" default="world" doc="frame of the team map /map and of the goals"/>

  <arg name="r0" value="$(arg prefix)0"/>
  <arg name="r1" value="$(arg prefix)1"/>
  <arg name="r2" value="$(arg prefix)2"/>
  <arg name="r3" value="$(arg prefix)3"/>
  <arg name="names" value="$(eval '[' + ', '.join(map((prefix + '{}').format, range(int(robots)))) + ']')"/>

  <include file="$(find coexplore)/launch/robot_real.launch">
    <arg name="robot" value="$(arg r0)"/> <arg name="slam" value="$(arg slam)"/>
    <arg name="move_base" value="$(arg move_base)"/> <arg name="map_half_size" value="$(arg map_half_size)"/>
    <arg name="gmapping_overrides" value="$(arg gmapping_overrides)"/>
    <arg name="slam_toolbox_overrides" value="$(arg slam_toolbox_overrides)"/>
    <arg name="move_base_overrides" value="$(arg move_base_overrides)"/>
  </include>
  <include if="$(eval int(robots) > 1)" file="$(find coexplore)/launch/robot_real.launch">
    <arg name="robot" value="$(arg r1)"/> <arg name="slam" value="$(arg slam)"/>
    <arg name="move_base" value="$(arg move_base)"/> <arg name="map_half_size" value="$(arg map_half_size)"/>
    <arg name="gmapping_overrides" value="$(arg gmapping_overrides)"/>
    <arg name="slam_toolbox_overrides" value="$(arg slam_toolbox_overrides)"/>
    <arg name="move_base_overrides" value="$(arg move_base_overrides)"/>
  </include>
  <include if="$(eval int(robots) > 2)" file="$(find coexplore)/launch/robot_real.launch">
    <arg name="robot" value="$(arg r2)"/> <arg name="slam" value="$(arg slam)"/>
    <arg name="move_base" value="$(arg move_base)"/> <arg name="map_half_size" value="$(arg map_half_size)"/>
    <arg name="gmapping_overrides" value="$(arg gmapping_overrides)"/>
    <arg name="slam_toolbox_overrides" value="$(arg slam_toolbox_overrides)"/>
    <arg name="move_base_overrides" value="$(arg move_base_overrides)"/>
  </include>
  <include if="$(eval int(robots) > 3)" file="$(find coexplore)/launch/robot_real.launch">
    <arg name="robot" value="$(arg r3)"/> <arg name="slam" value="$(arg slam)"/>
    <arg name="move_base" value="$(arg move_base)"/> <arg name="map_half_size" value="$(arg map_half_size)"/>
    <arg name="gmapping_overrides" value="$(arg gmapping_overrides)"/>
    <arg name="slam_toolbox_overrides" value="$(arg slam_toolbox_overrides)"/>
    <arg name="move_base_overrides" value="$(arg move_base_overrides)"/>
  </include>

  <!-- world -> ROBOT/map for every robot, from the initial poses above -->
  <node pkg="coexplore" type="world_frames" name="world_frames" output="screen">
    <rosparam param="robots" subst_value="true">$(arg names)</rosparam>
    <param name="world_frame" value="$(arg world_frame)"/>
  </node>

  <node if="$(eval map_merge == 'multirobot_map_merge')" pkg="multirobot_map_merge" type="map_merge"
        name="map_merge" output="log" respawn="true" respawn_delay="1.0">
    <!-- respawn: map_merge has died of a segfault at startup (1 of 3 starts here); it rebuilds
         /map from the next robot maps -->
    <param name="robot_map_topic" value="map"/>
    <param name="robot_map_updates_topic" value="map_updates"/>
    <param name="robot_namespace" value="$(arg prefix)"/>
    <param name="merged_map_topic" value="/map"/>
    <param name="world_frame" value="$(arg world_frame)"/>
    <param name="known_init_poses" value="true"/>
    <param name="merging_rate" value="1.0"/>     <!-- Hz (default 4: each merge warps every map) -->
    <param name="discovery_rate" value="0.5"/>   <!-- Hz (default 0.05: robots found 20 s late) -->
  </node>
  <node if="$(eval map_merge == 'coexplore')" pkg="coexplore" type="map_merge_node"
        name="map_merge_node" output="screen">
    <rosparam command="load" file="$(find coexplore)/config/map_merge.yaml"/>
    <rosparam param="robots" subst_value="true">$(arg names)</rosparam>
    <param name="global_frame" value="$(arg world_frame)"/>
    <!-- slam_toolbox's maps grow (size, origin): placed by their origins on gmapping's grid -->
    <rosparam if="$(eval slam == 'slam_toolbox')" param="grid_origin" subst_value="true">$(eval str([-float(map_half_size)] * 2))</rosparam>
    <param if="$(eval slam == 'slam_toolbox')" name="grid_width" value="$(eval 2 * float(map_half_size))"/>
    <param if="$(eval slam == 'slam_toolbox')" name="grid_height" value="$(eval 2 * float(map_half_size))"/>
    <param if="$(eval slam == 'slam_toolbox')" name="grid_resolution" value="0.05"/>
  </node>

  <include if="$(eval explorer == 'coexplore')" file="$(find coexplore)/launch/explore.launch">
    <arg name="robots" value="$(arg names)"/>
    <arg name="map_topic" value="/map"/>
    <arg name="strategy" value="$(arg strategy)"/>
    <arg name="seed" value="$(arg seed)"/>
  </include>

  <group if="$(eval explorer == 'explore_lite')">
    <include file="$(find coexplore)/launch/explore_lite_robot.launch">
      <arg name="robot" value="$(arg r0)"/>
    </include>
    <include if="$(eval int(robots) > 1)" file="$(find coexplore)/launch/explore_lite_robot.launch">
      <arg name="robot" value="$(arg r1)"/>
    </include>
    <include if="$(eval int(robots) > 2)" file="$(find coexplore)/launch/explore_lite_robot.launch">
      <arg name="robot" value="$(arg r2)"/>
    </include>
    <include if="$(eval int(robots) > 3)" file="$(find coexplore)/launch/explore_lite_robot.launch">
      <arg name="robot" value="$(arg r3)"/>
    </include>
  </group>
</launch>
