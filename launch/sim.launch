<!-- The whole simulated stack: sim_node (world, robots, lidar, mapping, move_base stand-in),
     map_merge_node, frontier_node, allocator_node and recorder_node, on sim time.
     roslaunch cannot loop, so there are no per-robot <group>s: every node handles all robots
     itself under the relative names robot_0/... robot_{N-1}/... (topics, tf frames, the
     robot_i/move_base actions and robot_i/kill services), for any robots:=N.
     headless:=true runs without rviz, in lockstep and as fast as possible; the recorder writes
     the results and ends the launch (docs/ros_api.md). map_merge_node, frontier_node and
     allocator_node are restarted by roslaunch when they die (respawn_map_merge,
     respawn_frontier, respawn_allocator).
     Limited communication (issue 24, docs/communication.md "Over ROS"): comm_range < inf or
     coordination:=decentralised add comm_relay_node (the radio between the namespaces, as the
     communication model allows). centralised: the one planner sits at the base station and
     merges only what reached it (base_station/team/robot_j/...); decentralised: no central
     frontier_node or allocator_node, but each robot's own knowledge merge, frontier_node and
     allocator_node in its namespace (launch/robot_team.launch). At comm_range inf decentralised
     runs in lockstep too (headless): every robot's allocator answers each tick. -->
<launch>
  <arg name="world" default="office" doc="shipped world (maze, office, open) or a world file: map_server YAML, HouseExpo .json, Stage .world"/>
  <arg name="robots" default="3" doc="number of robots robot_0 ... robot_{N-1}"/>
  <arg name="strategy" default="coexplore" doc="allocation strategy name or strategy YAML file"/>
  <arg name="seed" default="0" doc="seed of start poses, noise and the allocation's random fallback"/>
  <arg name="fidelity" default="stage"
       doc="stage: robots are solid, seen by each other's lidar, maps clear; ideal: v1's ghosts"/>
  <arg name="headless" default="false" doc="true: no rviz"/>
  <arg name="coordination" default="centralised"
       doc="centralised: one planner (at the base station under limited comm); decentralised: an allocator per robot namespace, each on its own knowledge"/>
  <arg name="comm_range" default="inf" doc="m: robots (and the base station) farther apart are not linked; inf: every pair (today's team)"/>
  <arg name="comm_model" default="disc" doc="disc: distance only; line_of_sight: and no wall of the ground truth between"/>
  <arg name="comm_relay" default="true" doc="true: messages travel through linked teammates (multi-hop); false: direct links only"/>
  <arg name="comm_base" default="start" doc="the base station: start (robot 0's start) or x,y (map frame, m)"/>
  <arg name="claim_timeout" default="60.0" doc="s: the goal of a robot out of contact is assigned to nobody else this long after it was last heard"/>
  <arg name="robot_failures" default="none" doc="k@t items, comma-separated: robot k dies at t s (it stops; its messages stop)"/>
  <arg name="comm_base_failure" default="inf" doc="s: the base station dies then: it relays nothing more; centralised: its planner (allocator_node's ~fails_at) is gone, the robots keep their last goals"/>
  <arg name="comm_return" default="false" doc="true: returning to report: an idle robot out of the base station's contact drives back until it hears it (return_node per robot; comm_range finite)"/>
  <arg name="finite_range" value="$(eval str(comm_range).strip().lower() not in ('inf', '+inf', 'infinity'))"/>
  <arg name="limited_comm" value="$(eval coordination == 'decentralised' or finite_range)"/>
  <arg name="decentralised" value="$(eval coordination == 'decentralised')"/>
  <arg name="base_knowledge" value="$(eval limited_comm and not decentralised)"/>
  <!-- lockstep reproduces the engine at comm_range inf: centralised, and decentralised with the
       relay and no robot failures (sim_node refuses the rest, saying why) -->
  <arg name="lockstep" default="$(eval headless and not finite_range and (not decentralised or (str(comm_relay).lower() == 'true' and str(robot_failures).strip() == 'none')))"
       doc="true: the clock waits for each planning tick's assignment(s) (deterministic, same goals as coexplore run)"/>
  <arg name="lockstep_timeout" default="30.0"
       doc="wall s a lockstep tick waits for its assignment; ~lockstep_max_missed (3) such ticks in a row end the run as failed"/>
  <arg name="realtime_factor" default="$(eval 0.0 if headless else 1.0)"
       doc="sim seconds per wall second; 0 = as fast as possible"/>
  <arg name="max_time" default="1800" doc="sim seconds after which an unfinished run is recorded and ends"/>
  <arg name="results_dir" default=""
       doc="where the recorder writes summary.json, series.csv, goals.csv, map.png (empty: $ROS_HOME/coexplore_results/...)"/>
  <arg name="record" default="false" doc="true: rosbag record the main topics"/>
  <arg name="required" default="true" doc="true: the launch ends when the recorder has written the results"/>
  <arg name="rviz_config" default=""
       doc="rviz display config; empty: rviz_node generates one for the run's robots and world"/>
  <arg name="respawn_map_merge" default="true"
       doc="true: roslaunch restarts map_merge_node when it dies (it rebuilds /map from the next robot maps)"/>
  <arg name="respawn_frontier" default="true"
       doc="true: roslaunch restarts frontier_node when it dies (fault tolerance)"/>
  <arg name="respawn_allocator" default="true"
       doc="true: roslaunch restarts allocator_node when it dies; the new one starts afresh (no goals, empty blacklist) and sends each active robot its assigned goal"/>
  <arg name="respawn_delay" default="1.0" doc="wall s roslaunch waits before restarting a dead node"/>
  <arg name="slam_like" default="false"
       doc="true: sim_node behaves as the real stack (maps only after motion, teammates mapped, late move_base; docs/ros_api.md, SLAM-like mode); needs lockstep:=false"/>
  <arg name="move_base_start_delay" default="0.0" doc="sim s (slam_like): the move_base servers start this late"/>
  <arg name="stuck_robots" default="[]" doc="(slam_like) robots whose move_base is stuck in recovery, e.g. [robot_1]"/>
  <arg name="look_limit" default="$(eval 2 if slam_like else 0)"
       doc="allocator's ~look_limit: failed looks from a place after which its frontiers are seen; 0 (off) by default, as the engine, whose maps sim_node's are; 2 with slam_like, as the real stack (config/allocator.yaml)"/>
  <arg name="look_settle" default="$(eval 10.0 if slam_like else 0.0)"
       doc="s, allocator's ~look_settle: how much younger than the arrival the data that judge a look are; 0.0 by default, as the engine (its frontiers are current); 10.0 with slam_like (config/allocator.yaml)"/>

  <param name="/use_sim_time" value="true"/>

  <node pkg="coexplore" type="sim_node" name="sim_node" output="screen" required="true">
    <rosparam command="load" file="$(find coexplore)/config/sim.yaml"/>
    <param name="world" value="$(arg world)"/>
    <param name="robots" value="$(arg robots)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="realtime_factor" value="$(arg realtime_factor)"/>
    <param name="lockstep" value="$(arg lockstep)"/>
    <param name="lockstep_timeout" value="$(arg lockstep_timeout)"/>
    <param name="fidelity" value="$(arg fidelity)"/>
    <param name="slam_like" value="$(arg slam_like)"/>
    <param name="move_base_start_delay" value="$(arg move_base_start_delay)"/>
    <rosparam param="stuck_robots" subst_value="true">$(arg stuck_robots)</rosparam>
    <param name="coordination" value="$(arg coordination)"/>
    <param name="comm_range" value="$(arg comm_range)"/>
    <param name="comm_model" value="$(arg comm_model)"/>
    <param name="comm_relay" value="$(arg comm_relay)"/>
    <param name="comm_base" value="$(arg comm_base)"/>
    <param name="claim_timeout" value="$(arg claim_timeout)"/>
    <param name="robot_failures" value="$(arg robot_failures)"/>
    <param name="comm_base_failure" value="$(arg comm_base_failure)"/>
    <param name="comm_return" value="$(arg comm_return)"/>
    <!-- limited communication: each robot navigates on its own knowledge (at comm_range inf it
         holds every current map: the team map, as the engine's robots) -->
    <param if="$(arg finite_range)" name="navigation_maps" value="{robot}/knowledge/map"/>
  </node>

  <!-- limited communication: the radio between the namespaces (and the base station) -->
  <node if="$(arg limited_comm)" pkg="coexplore" type="comm_relay_node" name="comm_relay_node"
        output="screen" respawn="true" respawn_delay="$(arg respawn_delay)">
    <rosparam command="load" file="$(find coexplore)/config/comm_relay.yaml"/>
  </node>

  <node pkg="coexplore" type="map_merge_node" name="map_merge_node" output="screen"
        respawn="$(arg respawn_map_merge)" respawn_delay="$(arg respawn_delay)">
    <rosparam command="load" file="$(find coexplore)/config/map_merge.yaml"/>
    <param unless="$(arg base_knowledge)" name="robots" value="$(arg robots)"/>
    <!-- centralised under limited comm: the base station's planner merges what reached it -->
    <rosparam if="$(arg base_knowledge)" param="robots" subst_value="true">$(eval list(map(lambda j: 'base_station/team/robot_%d' % j, range(int(robots)))))</rosparam>
    <!-- what reaches the base comes when it comes: merge it as it comes -->
    <rosparam if="$(arg base_knowledge)" param="wait_for">[]</rosparam>
    <!-- lockstep: one /map (so one FrontierArray and one plan) per 2 s planning tick -->
    <param if="$(arg lockstep)" name="publish_period" value="2.0"/>
    <!-- lockstep: every /map is a planning tick; nothing but the ticks' merges -->
    <param if="$(arg lockstep)" name="republish_period" value="0.0"/>
  </node>

  <node unless="$(arg decentralised)" pkg="coexplore" type="frontier_node" name="frontier_node" output="screen"
        respawn="$(arg respawn_frontier)" respawn_delay="$(arg respawn_delay)">
    <rosparam command="load" file="$(find coexplore)/config/frontier.yaml"/>
    <param name="robots" value="$(arg robots)"/>
    <!-- sim_node's maps hold no robots (its robot filter), as the engine's: nothing to clear;
         SLAM-like, they do (config/frontier.yaml's radius) -->
    <param unless="$(arg slam_like)" name="robot_clear_radius" value="0.0"/>
  </node>

  <node unless="$(arg decentralised)" pkg="coexplore" type="allocator_node" name="allocator_node" output="screen"
        respawn="$(arg respawn_allocator)" respawn_delay="$(arg respawn_delay)">
    <rosparam command="load" file="$(find coexplore)/config/allocator.yaml"/>
    <param name="strategy" value="$(arg strategy)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="lockstep" value="$(arg lockstep)"/>
    <param name="robots" value="$(arg robots)"/>
    <!-- centralised under limited comm: robots are heard through what reached the base -->
    <param if="$(arg base_knowledge)" name="team_reports" value="base_station/team/{robot}/coexplore/team_report"/>
    <param if="$(arg base_knowledge)" name="claim_timeout" value="$(arg claim_timeout)"/>
    <param if="$(arg base_knowledge)" name="robot_timeout" value="6.0"/>
    <param name="look_limit" value="$(arg look_limit)"/>
    <param name="look_settle" value="$(arg look_settle)"/>
    <!-- the planner sits at the base station: it dies with it -->
    <param name="fails_at" value="$(arg comm_base_failure)"/>
  </node>

  <!-- limited communication: every robot's own knowledge merge; decentralised: and its own
       frontier_node and allocator_node -->
  <include if="$(arg limited_comm)" file="$(find coexplore)/launch/robot_team.launch">
    <arg name="planners" value="$(arg decentralised)"/>
    <arg name="robots" value="$(arg robots)"/>
    <arg name="strategy" value="$(arg strategy)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="claim_timeout" value="$(arg claim_timeout)"/>
    <arg name="look_limit" value="$(arg look_limit)"/>
    <arg name="look_settle" value="$(arg look_settle)"/>
    <arg name="joint" value="$(arg comm_relay)"/>
    <arg name="lockstep" value="$(arg lockstep)"/>
    <arg name="comm_return" value="$(eval comm_return and finite_range)"/>
    <arg name="respawn" value="$(arg respawn_allocator)"/>
    <arg name="respawn_delay" value="$(arg respawn_delay)"/>
  </include>

  <node pkg="coexplore" type="recorder_node" name="recorder_node" output="screen"
        required="$(arg required)">
    <rosparam command="load" file="$(find coexplore)/config/recorder.yaml"/>
    <param name="max_time" value="$(arg max_time)"/>
    <param name="results_dir" value="$(arg results_dir)"/>
    <!-- decentralised: the strategy and allocation parameters are robot_0's allocator's -->
    <param if="$(arg decentralised)" name="allocator_node" value="robot_0/allocator_node"/>
    <param if="$(arg decentralised)" name="frontier_node" value="robot_0/frontier_node"/>
  </node>

  <!-- bag: RESULTS_DIR/run_<date>.bag, or $ROS_HOME/coexplore_<date>.bag without results_dir -->
  <arg name="bag_prefix" value="$(eval results_dir.rstrip('/') + '/run' if results_dir else 'coexplore')"/>
  <!-- the prefix goes through the environment, not args= (split at spaces): any path works;
       `coexplore record-bag` execs rosbag record on coexplore.launcher.BAG_TOPICS -->
  <node if="$(arg record)" pkg="coexplore" type="coexplore" name="rosbag_record" args="record-bag">
    <env name="COEXPLORE_BAG_PREFIX" value="$(arg bag_prefix)"/>
  </node>

  <!-- rviz on a config for this run's robots (a group and a 2D Nav Goal per robot, relative
       topics, the view fitted to the world, a colour legend); the 2D Nav Goals are relayed to
       sim_node's move_base actions, which have no move_base_simple/goal topic of their own -->
  <node unless="$(arg headless)" pkg="coexplore" type="rviz_node" name="rviz_node" output="screen">
    <param name="robots" value="$(arg robots)"/>
    <param name="world" value="$(arg world)"/>
    <param name="config" value="$(arg rviz_config)"/>
    <param name="relay_goals" value="true"/>
  </node>
</launch>
