# allocator_node defaults (load into the node's private namespace; docs/ros_api.md: allocator_node)
strategy: coexplore        # coexplore | co122 | co122_repo | nearest | minpos | nextfrontier | burgard | greedy, or a YAML file path
strategy_spec: ""          # optional: a spec mapping ({name, weights, assignment, distance} or {name, base, params}) or a YAML file path; wins over strategy
seed: 0                    # seeds the random fallback (robots beyond the frontiers); one generator for the node's lifetime
rate: 0.5                  # Hz (ROS/sim time): planning ticks, as in the paper
lockstep: false            # true: plan once per received coexplore/frontiers message instead of on the timer (simulator lockstep)
robots: []                 # robot names, or a count N (robot_0 ... robot_{N-1}); [''] = one robot without namespace; empty: the names in coexplore/frontiers
goal_change_tolerance: 0.5 # m: a robot's goal is re-sent only when the new goal is farther than this from the current one
progress_timeout: 30.0     # s without getting >= 0.05 m closer to the goal -> blacklist it (<= 0: off)
blacklist_radius: 0.5      # m: frontiers whose goal lies within this of a blacklisted goal are not assigned
blacklist_timeout: 60.0    # s until a blacklist entry expires (<= 0: never)
robot_timeout: 5.0         # s: a robot whose map -> robot_i/base_link transform is older is left out (<= 0: off)
robot_base_frame: base_link  # robots' frames are <robot>/<robot_base_frame> (<robot_base_frame> for robot ''), or a pattern with {robot}
# robot_base_frames: [tb3_0/base_footprint, tb3_1/base_footprint]   # full frame per robot of ~robots (wins)
move_base_action: move_base  # goals go to <robot>/<move_base_action> (<move_base_action> for robot ''), or a pattern with {robot}
autostart: true            # false: wait for coexplore/start_exploration
global_frame: ""           # frame of goals and tf lookups; empty: the FrontierArray's header.frame_id
switch_cost: 2.0           # m: a robot pursuing a goal pays this much more for every other frontier (hysteresis; 0: off, v1)
progress_across_goals: true  # the progress watch survives reassignments: a robot switching goals without getting closer to any is caught (false: v1)
drop_after: 3              # the k-th blacklisting of the same place drops it for good (0: never, v1)
failures_per_robot: true   # a failed goal counts against its robot; a frontier is the team's (blacklisted, dropped) only once 2 robots failed it; a robot failing drop_after goals in a row is the problem, not the frontiers (false: every failure is the team's, v1)
gain_timeout: 300.0        # s without >= 1 m² newly known in map_topic: exploration done as gave_up (<= 0: off, v1)
arrival_tolerance: 0.3     # m: move_base's xy_goal_tolerance; a robot that reached a viewpoint goal whose frontier stays is sent on to the point (0: off; set 0 with frontier_node ~footprint_radius 0, v1)
look_limit: 2              # failed looks (visits; a push of a reached viewpoint is the same visit) from a place (a reached goal whose frontier is still there look_settle s later) after which its frontiers are seen: assigned to nobody, not keeping the team from done (0: off, the engine's default; SLAM leaves gaps in mapped walls with a wall block's unseen inside behind)
look_settle: 10.0          # s: a look is judged on the first FrontierArray stamped this long after the arrival: SLAM's scan and map intervals (config/gmapping.yaml: 3 s + 2 s; slam_toolbox adds no scan while a robot stands), the merge
map_topic: map             # the team map whose known area gain_timeout watches (empty: no fail-safe)
claim_timeout: 0.0         # s: the goal of a robot out of contact (its report older than robot_timeout) is assigned to nobody else this long after that report (0: no claims: a fully linked team)
own_robot: ""              # decentralised: the robot this allocator drives (one of robots; teammates' goals are virtual); empty: it drives every robot
team_reports: ""           # limited communication: topic pattern with {robot} of each teammate's coexplore/TeamReport as it reaches this allocator, e.g. team/{robot}/coexplore/team_report; empty: every robot is heard (tf)
team_report_topic: coexplore/team_report   # with own_robot: where this allocator's own report goes every tick
plan_teammates: true       # with own_robot: plan the teammates heard with the own robot (one joint assignment); false: the own robot alone, the teammates' reported goals claimed (comm_relay false)
tick_reports: false        # lockstep, with own_robot: publish the own robot's report at each tick before planning (coexplore/tick_report) and plan once the group's tick reports of the tick are in
# fails_at (default inf): sim s at which the station this allocator runs at fails (simulation of comm_base_failure): it plans nothing more
