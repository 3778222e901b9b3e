<!-- The whole real stack in simulation: sim_node as the robots' driver only (~driver_only:
     odometry, tf, scans, /clock at 50 Hz, cmd_vel in), per robot SLAM (gmapping or
     slam_toolbox) and move_base from upstream (launch/team_real.launch), the team map from
     multirobot_map_merge or coexplore's map_merge_node, the explorer (coexplore, or explore_lite
     per robot), and recorder_node, which measures coverage against the world's ground truth
     from the robots' SLAM maps, writes summary.json, series.csv, goals.csv and map.png into
     results_dir and ends the launch. The run ends by itself: coexplore's exploration_done,
     idle_timeout (nothing new known and nobody moving: how explore_lite stops) or max_time.
       roslaunch coexplore real_stack_sim.launch robots:=2 world:=office slam:=gmapping \
         map_merge:=multirobot_map_merge results_dir:=/tmp/run
     Needs navigation, slam_gmapping / slam_toolbox and m-explore built (tools/realstack/).
     Frames and map geometry: docs/real_stack.md. -->
<launch>
  <arg name="world" default="office" doc="shipped world (maze, office, open) or a world file"/>
  <arg name="robots" default="2" doc="number of robots robot_0 ... (1-4)"/>
  <arg name="slam" default="gmapping" doc="gmapping | slam_toolbox (none: no SLAM, for launch checks)"/>
  <arg name="map_merge" default="multirobot_map_merge"
       doc="multirobot_map_merge | coexplore (map_merge_node); slam_toolbox needs coexplore (its maps grow, multirobot_map_merge ignores origins)"/>
  <arg name="move_base" default="true" doc="false: no move_base (launch checks without the upstream packages)"/>
  <arg name="explorer" default="coexplore" doc="coexplore | explore_lite (one per robot)"/>
  <arg name="strategy" default="coexplore" doc="coexplore's allocation strategy (explorer:=coexplore)"/>
  <arg name="seed" default="0" doc="start-pose jitter and the allocation's random fallback"/>
  <arg name="realtime_factor" default="1.0"
       doc="sim s per wall s; move_base's 10 Hz loop and SLAM must keep up (0 = as fast as possible: they will not)"/>
  <arg name="max_time" default="1200" doc="sim s after which an unfinished run is recorded and ends"/>
  <arg name="idle_timeout" default="60" doc="sim s without new known cells and without motion after which the run ends (idle)"/>
  <arg name="results_dir" default="" doc="where the recorder writes its results (empty: $ROS_HOME/coexplore_results/...)"/>
  <arg name="range_noise" default="$(eval 0.02 if slam == 'slam_toolbox' else 0.0)"
       doc="m: std of the simulated lidar's range noise (0: exact); slam_toolbox: 0.02, else karto leaves the farthest walls out of its maps (docs/real_stack.md)"/>
  <arg name="map_half_size" default="25.6"
       doc="m: gmapping's map spans -half .. +half about the world's origin: must hold the world (the shipped ones: 23 x 19 m at most), and 2 x half / 0.05 m a multiple of 32 cells (gmapping's patches)"/>

  <param name="/use_sim_time" value="true"/>

  <node pkg="coexplore" type="sim_node" name="sim_node" output="screen" required="true">
    <rosparam command="load" file="$(find coexplore)/config/sim.yaml"/>
    <rosparam command="load" file="$(find coexplore)/config/sim_driver.yaml"/>
    <param name="world" value="$(arg world)"/>
    <param name="robots" value="$(arg robots)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="realtime_factor" value="$(arg realtime_factor)"/>
    <param name="max_time" value="$(arg max_time)"/>
    <param name="range_noise" value="$(arg range_noise)"/>
  </node>

  <include file="$(find coexplore)/launch/team_real.launch">
    <arg name="robots" value="$(arg robots)"/>
    <arg name="slam" value="$(arg slam)"/>
    <arg name="move_base" value="$(arg move_base)"/>
    <arg name="map_merge" value="$(arg map_merge)"/>
    <arg name="explorer" value="$(arg explorer)"/>
    <arg name="strategy" value="$(arg strategy)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="map_half_size" value="$(arg map_half_size)"/>
    <!-- exact simulated odometry: gmapping maps from it (the file says why) -->
    <arg name="gmapping_overrides" value="$(find coexplore)/config/gmapping_sim.yaml"/>
    <!-- the same for slam_toolbox: scans placed at the exact odometry, no scan matching (the file says why) -->
    <arg name="slam_toolbox_overrides" value="$(find coexplore)/config/slam_toolbox_sim.yaml"/>
    <!-- a body the simulator stops flush against a wall: footprints under it (the file says why) -->
    <arg name="move_base_overrides" value="$(find coexplore)/config/move_base_sim.yaml"/>
  </include>

  <node pkg="coexplore" type="recorder_node" name="recorder_node" output="screen" required="true">
    <rosparam command="load" file="$(find coexplore)/config/recorder.yaml"/>
    <param name="max_time" value="$(arg max_time)"/>
    <param name="results_dir" value="$(arg results_dir)"/>
    <param name="place_maps" value="true"/>   <!-- the robots' SLAM maps, on the world's grid -->
    <param name="idle_timeout" value="$(arg idle_timeout)"/>
    <param if="$(eval explorer == 'explore_lite')" name="strategy_name" value="explore_lite"/>
  </node>
</launch>
