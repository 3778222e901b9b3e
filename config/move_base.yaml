# move_base for one robot of the real stack (navigation, noetic-devel), loaded into
# <ns>/move_base by launch/robot_real.launch, which also sets every frame:
#   global_costmap/global_frame   <ns>/map        (the robot's own SLAM map: the static layer
#                                                  below reads <ns>/map, and costmap_2d copies a
#                                                  map into its grid cell for cell without any
#                                                  transform, so the costmap must be in that
#                                                  map's frame)
#   local_costmap/global_frame    <ns>/odom
#   */robot_base_frame            <ns>/base_link
# Goals may come in any frame tf connects (coexplore and explore_lite send them in `world`, the
# team map's frame); move_base transforms them into <ns>/map. Geometry: the robots of the
# shipped worlds are 0.18 m discs (sim.yaml robot_radius) and the office's doors are 0.9 m,
# the maze's corridors 1 m (docs/real_stack.md).

base_global_planner: navfn/NavfnROS
base_local_planner: dwa_local_planner/DWAPlannerROS
controller_frequency: 10.0     # Hz (ROS time): needs /clock well above it (sim_driver.yaml: 50 Hz)
planner_frequency: 0.5         # Hz: replan as the map grows (0 would plan once per goal)
planner_patience: 5.0          # s without a valid plan before recovery
controller_patience: 10.0      # s without a valid command before recovery
oscillation_timeout: 15.0      # s within oscillation_distance before recovery
oscillation_distance: 0.2      # m
max_planning_retries: 3        # then the goal is ABORTED (explorers react to the abort)
recovery_behavior_enabled: true
clearing_rotation_allowed: true
shutdown_costmaps: false
recovery_behaviors:
  - {name: conservative_reset, type: clear_costmap_recovery/ClearCostmapRecovery}
  - {name: rotate_recovery, type: rotate_recovery/RotateRecovery}
  - {name: aggressive_reset, type: clear_costmap_recovery/ClearCostmapRecovery}
conservative_reset: {reset_distance: 2.0, layer_names: [obstacle_layer]}
aggressive_reset: {reset_distance: 0.5, layer_names: [obstacle_layer]}

NavfnROS:
  allow_unknown: true          # frontiers lie at the unknown's edge: plan through unknown space
  default_tolerance: 0.3       # m: a goal cell that is not free is replaced by the nearest free one this close
  visualize_potential: false

DWAPlannerROS:
  # kinematics of the simulated base (sim.yaml: max_speed 0.45 m/s, max_turn 1.0 rad/s), driven as
  # a differential drive (no sideways motion)
  max_vel_trans: 0.45
  min_vel_trans: 0.05
  max_vel_x: 0.45
  min_vel_x: -0.1
  max_vel_y: 0.0
  min_vel_y: 0.0
  max_vel_theta: 1.0
  min_vel_theta: 0.3
  acc_lim_x: 2.0
  acc_lim_y: 0.0
  acc_lim_theta: 3.0
  acc_lim_trans: 2.0
  # goals: exploration goals have no meaningful heading
  xy_goal_tolerance: 0.3       # m, as the simulator's move_base stand-in (goal_tolerance)
  yaw_goal_tolerance: 6.3      # rad: any heading
  latch_xy_goal_tolerance: true
  # trajectory search (kept small: every robot's move_base shares 2 cores with SLAM)
  sim_time: 1.5
  vx_samples: 8
  vy_samples: 1
  vth_samples: 16
  path_distance_bias: 32.0
  goal_distance_bias: 20.0
  occdist_scale: 0.05          # keep trajectories off the walls (0.02 grazed door corners)
  forward_point_distance: 0.3
  stop_time_buffer: 0.2
  oscillation_reset_dist: 0.05
  publish_traj_pc: false
  publish_cost_grid_pc: false

# both costmaps
footprint_padding: 0.01

global_costmap:
  robot_radius: 0.18           # m: the disc robot; inscribed radius = 0.18, 0.54 m of a 0.9 m door free for the centre
  update_frequency: 2.0        # Hz
  publish_frequency: 0.0       # nobody needs the costmap topic here (rviz: set 1.0)
  transform_tolerance: 0.5     # s
  track_unknown_space: true    # unknown stays unknown (NavfnROS/allow_unknown plans through it)
  plugins:
    - {name: static_layer, type: costmap_2d::StaticLayer}
    - {name: obstacle_layer, type: costmap_2d::ObstacleLayer}
    - {name: inflation_layer, type: costmap_2d::InflationLayer}
  static_layer:
    map_topic: map             # relative: <ns>/map, the robot's own SLAM map (frame <ns>/map)
    subscribe_to_updates: false
    track_unknown_space: true
    trinary_costmap: true
  obstacle_layer: &obstacle_layer
    track_unknown_space: true  # (local costmap: false, below)
    combination_method: 1      # max with the static layer
    observation_sources: scan
    scan:
      topic: base_scan         # relative: <ns>/base_scan
      data_type: LaserScan
      sensor_frame: ""         # the scan's own frame (<ns>/base_laser_link)
      marking: true
      clearing: true
      inf_is_valid: true       # REP 117 +inf = nothing within range: clear along the beam
      obstacle_range: 3.0      # m: marks teammates and walls this close
      raytrace_range: 4.0      # m
      min_obstacle_height: -1.0  # the 2D lidar sits at z = 0
      max_obstacle_height: 2.0
      expected_update_rate: 0.0
  inflation_layer: &inflation_layer
    inflation_radius: 0.45     # m: costs fall off to here (a door's centre line stays cheapest)
    cost_scaling_factor: 5.0

local_costmap:
  # DWA's collision check: a little under the 0.18 m body. A robot that DWA drove past a door
  # corner at 0.2 m, whose next scan then marked a corner cell within 0.18 m (cell
  # quantisation), had every trajectory in collision and never moved again (DWA "failed to
  # produce path" 2900 times, rotate recovery too); the global costmap keeps the full 0.18 m
  # for the plans' clearance. In simulation, where the body stops flush against a wall,
  # config/move_base_sim.yaml goes further (it says why).
  robot_radius: 0.15
  update_frequency: 5.0
  publish_frequency: 0.0
  transform_tolerance: 0.5
  rolling_window: true
  width: 4.0
  height: 4.0
  resolution: 0.05
  plugins:
    - {name: obstacle_layer, type: costmap_2d::ObstacleLayer}
    - {name: inflation_layer, type: costmap_2d::InflationLayer}
  obstacle_layer:
    <<: *obstacle_layer
    track_unknown_space: false # unseen cells around the robot are free for DWA (unknown would stop it)
  inflation_layer: *inflation_layer
