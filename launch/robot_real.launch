<!-- One robot of a real team, in its namespace ROBOT: SLAM (slam_gmapping or slam_toolbox) and
     move_base (config/move_base.yaml), from upstream (navigation noetic-devel, slam_gmapping,
     slam_toolbox: not in Debian 12; tools/realstack/ builds them). The robot's driver brings
     tf ROBOT/odom -> ROBOT/base_link -> laser and ROBOT/base_scan. Out: the robot's map
     ROBOT/map (frame ROBOT/map), tf ROBOT/map -> ROBOT/odom, the action ROBOT/move_base.
     The team frame: each robot's SLAM map frame is where its odometry started, and
     ROBOT/map_merge/init_pose_* (set here, read by multirobot_map_merge and world_frames) place
     that frame in `world`. With odometry that starts at the world's origin (the known initial
     pose put into the odometry) they are 0 and every SLAM map frame coincides with `world`
     (docs/real_stack.md says why that is the geometry multirobot_map_merge can merge). -->
<launch>
  <arg name="robot" doc="the robot's namespace (also its tf prefix: ROBOT/base_link, ROBOT/odom, ROBOT/map)"/>
  <arg name="slam" default="gmapping" doc="gmapping | slam_toolbox | none (something else publishes ROBOT/map and ROBOT/map -> ROBOT/odom)"/>
  <arg name="move_base" default="true" doc="false: no move_base (something else serves ROBOT/move_base)"/>
  <arg name="base_frame" default="base_link" doc="the robot's base frame without prefix"/>
  <arg name="scan_topic" default="base_scan" doc="the lidar's LaserScan topic, relative to ROBOT"/>
  <arg name="map_half_size" default="25.6"
       doc="m: gmapping's map spans -half .. +half in x and y about the odometry's origin (hold the whole building)"/>
  <arg name="x" default="0.0" doc="m: where ROBOT/map lies in `world` (multirobot_map_merge's init_pose_x)"/>
  <arg name="y" default="0.0"/>
  <arg name="yaw" default="0.0"/>
  <arg name="move_base_overrides" default=""
       doc="a YAML file of move_base params loaded after config/move_base.yaml (real_stack_sim.launch: config/move_base_sim.yaml)"/>
  <arg name="gmapping_overrides" default=""
       doc="a YAML file of slam_gmapping params loaded after config/gmapping.yaml (real_stack_sim.launch: config/gmapping_sim.yaml)"/>
  <arg name="slam_toolbox_overrides" default=""
       doc="a YAML file of slam_toolbox params loaded after config/slam_toolbox.yaml (real_stack_sim.launch: config/slam_toolbox_sim.yaml)"/>

  <group ns="$(arg robot)">
    <param name="map_merge/init_pose_x" value="$(arg x)"/>
    <param name="map_merge/init_pose_y" value="$(arg y)"/>
    <param name="map_merge/init_pose_z" value="0.0"/>
    <param name="map_merge/init_pose_yaw" value="$(arg yaw)"/>

    <node if="$(eval slam == 'gmapping')" pkg="gmapping" type="slam_gmapping" name="slam_gmapping"
          output="log">
      <rosparam command="load" file="$(find coexplore)/config/gmapping.yaml"/>
      <rosparam if="$(eval gmapping_overrides != '')" command="load" file="$(arg gmapping_overrides)"/>
      <param name="base_frame" value="$(arg robot)/$(arg base_frame)"/>
      <param name="odom_frame" value="$(arg robot)/odom"/>
      <param name="map_frame" value="$(arg robot)/map"/>
      <param name="xmin" value="$(eval -float(map_half_size))"/>
      <param name="ymin" value="$(eval -float(map_half_size))"/>
      <param name="xmax" value="$(arg map_half_size)"/>
      <param name="ymax" value="$(arg map_half_size)"/>
      <remap from="scan" to="$(arg scan_topic)"/>
    </node>

    <node if="$(eval slam == 'slam_toolbox')" pkg="slam_toolbox" type="async_slam_toolbox_node"
          name="slam_toolbox" output="log">
      <rosparam command="load" file="$(find coexplore)/config/slam_toolbox.yaml"/>
      <rosparam if="$(eval slam_toolbox_overrides != '')" command="load" file="$(arg slam_toolbox_overrides)"/>
      <param name="base_frame" value="$(arg robot)/$(arg base_frame)"/>
      <param name="odom_frame" value="$(arg robot)/odom"/>
      <param name="map_frame" value="$(arg robot)/map"/>
      <!-- slam_toolbox resolves both in its private namespace (ROBOT/slam_toolbox/map), where
           no map merge looks: absolute names -->
      <param name="map_name" value="/$(arg robot)/map"/>
      <param name="scan_topic" value="/$(arg robot)/$(arg scan_topic)"/>
    </node>

    <node if="$(arg move_base)" pkg="move_base" type="move_base" name="move_base" output="log">
      <rosparam command="load" file="$(find coexplore)/config/move_base.yaml"/>
      <rosparam if="$(eval move_base_overrides != '')" command="load" file="$(arg move_base_overrides)"/>
      <param name="global_costmap/global_frame" value="$(arg robot)/map"/>
      <param name="global_costmap/robot_base_frame" value="$(arg robot)/$(arg base_frame)"/>
      <param name="local_costmap/global_frame" value="$(arg robot)/odom"/>
      <param name="local_costmap/robot_base_frame" value="$(arg robot)/$(arg base_frame)"/>
      <param name="global_costmap/obstacle_layer/scan/topic" value="$(arg scan_topic)"/>
      <param name="local_costmap/obstacle_layer/scan/topic" value="$(arg scan_topic)"/>
    </node>
  </group>
</launch>
