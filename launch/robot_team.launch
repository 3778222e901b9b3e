<!-- Decentralised exploration (issue 24, docs/communication.md "Over ROS"): the nodes of robot
     robot_<index>, in its namespace, then (roslaunch cannot loop) this file again for the next
     robot until robot_{robots-1}. Each robot plans on its own knowledge:
       knowledge/map_merge_node: its own map /robot_i/map plus what reached it,
         team/robot_j/map, -> knowledge/map
       frontier_node: frontiers and every robot's distances on knowledge/map
       allocator_node: the team's planner on its frontiers, for the robots it hears
         (team/robot_j/coexplore/team_report); it sends goals to its own robot only
         (/robot_i/move_base) and publishes its report, coexplore/team_report.
     In simulation comm_relay_node fills the team/ inboxes as the communication model allows; on
     real robots a bridge does (the same nodes, unchanged). sim.launch includes this under limited
     communication: with planners:=false (centralised) only the knowledge merges, on which
     sim_node's navigation plans (~navigation_maps). -->
<launch>
  <arg name="index" default="0" doc="this robot is robot_INDEX"/>
  <arg name="robots" default="3" doc="team size: robot_0 ... robot_{robots-1}"/>
  <arg name="strategy" default="coexplore" doc="allocation strategy (the same for every robot)"/>
  <arg name="seed" default="0" doc="the allocators' random fallback (the same for every robot)"/>
  <arg name="claim_timeout" default="60.0"
       doc="s: the goal of a teammate out of contact is assigned to nobody else this long after its last report"/>
  <arg name="robot_timeout" default="6.0"
       doc="s: a teammate whose last report is older is out of contact (reports come every 2 s, relayed every 2 s)"/>
  <arg name="look_limit" default="0"
       doc="allocator's ~look_limit (0: off, the engine's default; config/allocator.yaml's 2 is the real stack's)"/>
  <arg name="look_settle" default="0.0" doc="s, allocator's ~look_settle (0.0: the engine's default; config/allocator.yaml's 10.0 is the real stack's)"/>
  <arg name="joint" default="true"
       doc="true: each allocator plans the teammates it hears with its robot (comm_relay true); false: its robot alone, the teammates' goals claimed"/>
  <arg name="planners" default="true"
       doc="true: frontier_node and allocator_node per robot (decentralised); false: the knowledge merge only (centralised under limited communication: the robot's navigation plans on it)"/>
  <arg name="inbox" default="team" doc="where teammates maps and reports reach this robot: robot_i/INBOX/robot_j/..."/>
  <arg name="respawn" default="true" doc="true: roslaunch restarts this robot's nodes when they die"/>
  <arg name="respawn_delay" default="1.0" doc="wall s before a dead node is restarted"/>
  <arg name="comm_return" default="false"
       doc="true: return_node: the robot drives back to the base station when it is idle out of its contact (returning to report)"/>
  <arg name="lockstep" default="false"
       doc="true (sim_node's lockstep, comm_range inf): every merge waits for every teammate's map of the tick, and each allocator plans each tick once its teammates' tick reports of it are in"/>

  <arg name="robot" value="robot_$(arg index)"/>
  <group ns="$(arg robot)">
    <!-- in its own namespace: its output is map (/robot_i/knowledge/map), and a remap of map
         would also move the robot's own /robot_i/map it reads -->
    <node ns="knowledge" pkg="coexplore" type="map_merge_node" name="map_merge_node"
          output="screen" respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)">
      <rosparam command="load" file="$(find coexplore)/config/map_merge.yaml"/>
      <!-- its own map first, then each teammate's as it reached it (robot_i/INBOX/robot_j/map) -->
      <rosparam param="robots" subst_value="true">$(eval ['/' + robot] + list(map(lambda j, b='/' + robot + '/' + inbox: b + '/robot_%d' % j, filter(lambda j, i=int(index): j != i, range(int(robots))))))</rosparam>
      <!-- teammates' maps come every exchange (2 s) with the stamp they were made at: merges
           wait for the robot's own map only, the teammates' join the next one; in lockstep
           the exchange is the tick's: one merge per tick, of every map of the tick -->
      <rosparam unless="$(arg lockstep)" param="wait_for" subst_value="true">[/$(arg robot)]</rosparam>
      <param if="$(arg lockstep)" name="publish_period" value="2.0"/>
      <param if="$(arg lockstep)" name="wait_timeout" value="10.0"/>
      <param name="republish_period" value="0.0"/>
    </node>

    <node if="$(arg planners)" pkg="coexplore" type="frontier_node" name="frontier_node" output="screen"
          respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)">
      <rosparam command="load" file="$(find coexplore)/config/frontier.yaml"/>
      <param name="robots" value="$(arg robots)"/>
      <param name="robot_clear_radius" value="0.0"/>
      <remap from="map" to="knowledge/map"/>
      <remap from="map_updates" to="knowledge/map_updates"/>
    </node>

    <node if="$(arg planners)" pkg="coexplore" type="allocator_node" name="allocator_node" output="screen"
          respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)">
      <rosparam command="load" file="$(find coexplore)/config/allocator.yaml"/>
      <param name="strategy" value="$(arg strategy)"/>
      <param name="seed" value="$(arg seed)"/>
      <param name="lockstep" value="$(arg lockstep)"/>
      <param name="tick_reports" value="$(arg lockstep)"/>
      <param name="robots" value="$(arg robots)"/>
      <param name="own_robot" value="$(arg robot)"/>
      <param unless="$(arg lockstep)" name="team_reports" value="$(arg inbox)/{robot}/coexplore/team_report"/>
      <!-- lockstep: the teammates' reports made at the tick, before planning -->
      <param if="$(arg lockstep)" name="team_reports" value="$(arg inbox)/{robot}/coexplore/tick_report"/>
      <remap from="coexplore/comm_status" to="/coexplore/comm_status"/>
      <param name="move_base_action" value="/{robot}/move_base"/>
      <param name="map_topic" value="knowledge/map"/>
      <param name="claim_timeout" value="$(arg claim_timeout)"/>
      <param name="robot_timeout" value="$(arg robot_timeout)"/>
      <param name="plan_teammates" value="$(arg joint)"/>
      <param name="look_limit" value="$(arg look_limit)"/>
      <param name="look_settle" value="$(arg look_settle)"/>
    </node>

    <node if="$(arg comm_return)" pkg="coexplore" type="return_node" name="return_node" output="screen"
          respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)">
      <param name="robot" value="$(arg robot)"/>
      <remap from="coexplore/comm_status" to="/coexplore/comm_status"/>
    </node>
  </group>

  <include if="$(eval int(index) + 1 &lt; int(robots))" file="$(find coexplore)/launch/robot_team.launch">
    <arg name="index" value="$(eval int(index) + 1)"/>
    <arg name="robots" value="$(arg robots)"/>
    <arg name="strategy" value="$(arg strategy)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="claim_timeout" value="$(arg claim_timeout)"/>
    <arg name="robot_timeout" value="$(arg robot_timeout)"/>
    <arg name="look_limit" value="$(arg look_limit)"/>
    <arg name="look_settle" value="$(arg look_settle)"/>
    <arg name="inbox" value="$(arg inbox)"/>
    <arg name="joint" value="$(arg joint)"/>
    <arg name="planners" value="$(arg planners)"/>
    <arg name="lockstep" value="$(arg lockstep)"/>
    <arg name="comm_return" value="$(arg comm_return)"/>
    <arg name="respawn" value="$(arg respawn)"/>
    <arg name="respawn_delay" value="$(arg respawn_delay)"/>
  </include>
</launch>
