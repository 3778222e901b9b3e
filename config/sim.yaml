# sim_node defaults (loaded into the node's private namespace by launch/sim.launch; docs/ros_api.md: sim_node)
world: office              # shipped world name (maze, office, open) or a map_server world YAML path
robots: 3                  # robots robot_0 ... robot_{N-1}
seed: 0                    # start poses/jitter and noise (the allocator's ~seed seeds the allocation)
realtime_factor: 1.0       # sim seconds per wall second; 0 = as fast as possible
lockstep: false            # true: hold /clock at each planning tick until its coexplore/assignment and goals are in
lockstep_timeout: 30.0     # wall s a lockstep tick waits before it logs and continues
lockstep_max_missed: 3     # ticks in a row without their assignment that end the run as failed (coexplore/run_failed)
lockstep_settle: 0.003     # wall s a lockstep tick waits before its maps (results, tf, /clock get a head start)
startup_timeout: 30.0      # wall s the first lockstep tick waits for map merge, frontier_node, allocator and recorder
startup_settle: 1.0        # wall s after that, for the connections to finish both ways
map_update_interval: 1.0   # s (sim): robot_i/map period when not in lockstep (lockstep: every planning tick)
base_watchdog_timeout: 0.2 # s (sim): a robot_i/cmd_vel command overrides navigation this long
feedback_period: 0.5       # s (sim): robot_i/move_base feedback (the robot's pose) period
global_frame: map          # frame of the maps, ground truth and goals
odom_at_start: false       # false: robot_i/odom coincides with map (exact lockstep); true: it starts at the robot's start pose
driver_only: false         # true: a pure robot driver for an upstream navigation stack (config/sim_driver.yaml; docs/ros_api.md)
slam_like: false           # true: the real stack's timing and faults (maps only after motion, teammates mapped, late move_base; not with lockstep)
slam_min_travel: 0.5       # m (slam_like): a robot's map goes out only after it moved this far since its last one (slam_toolbox minimum_travel_distance)
slam_min_heading: 0.5      # rad (slam_like): ... or turned this much (minimum_travel_heading)
move_base_start_delay: 0.0 # s (sim, slam_like): the move_base action servers start this late
stuck_robots: []           # (slam_like) robots whose move_base is stuck in recovery: goals accepted, never driven, ABORTED after stuck_abort_after
stuck_abort_after: 5.0     # s (sim, slam_like): how long a stuck robot's goal stays ACTIVE
# Engine parameters (any name of `coexplore run --list-params` may be set here; defaults shown):
fidelity: stage            # stage: robots are bodies (block, seen by lidar, maps clear); ideal: v1's ghosts
time_step: 0.1             # s per simulation step (/clock advances by this)
planning_period: 2.0       # s: the lockstep planning tick (the allocator's ~rate is 1 / this)
scan_period: 0.1           # s: robot_i/base_scan period (10 Hz)
robot_radius: 0.18         # m
max_speed: 0.45            # m/s
max_turn: 1.0              # rad/s
lidar_beams: 683
lidar_range_max: 10.6      # m
range_noise: 0.0           # m: std of the range noise
actuation_noise: 0.0       # fraction: std of the multiplicative speed error
scan_integration: travel   # travel (0.5 m / 0.5 rad, like slam_toolbox) or every_scan
# Probabilistic mapping under fidelity stage (docs/mapping.md; log-odds, octomap's sensor model):
map_log_odds_hit: 0.85     # added to the cell a beam ends in
map_log_odds_miss: -0.4    # added to each cell beams only cross
map_log_odds_min: -2.0     # clamp below (how free a cell can get)
map_log_odds_max: 3.5      # clamp above (how sticky an obstacle is: 9 clearing scans)
map_free_threshold: -0.1   # free (0) at or below
map_occupied_threshold: 0.1  # occupied (100) at or above; unknown (-1) in between
filter_teammates: true     # (stage) the robot filter: beams returned by live teammates map free space up to them, no hit
goal_tolerance: 0.3        # m: move_base goal tolerance
stuck_timeout: 5.0         # s: a goal without 0.1 m of progress this long is ABORTED (also while waiting for a teammate)
obstacle_range: 2.5        # m (stage): teammates this close, in line of sight, are obstacles for planning and following
teammate_margin: 0.05      # m (stage): planning keeps robot centres r_i + r_j + this apart
teammate_detour: 2.0       # (stage): a detour round teammates may cost this times the direct stretch (+3 m), else wait
yield_radius: 2.0          # m (stage): a robot asked to give way looks for a free cell within this radius
yield_timeout: 10.0        # s (stage): longest yield per request (docs/navigation.md, the deadlock rule)
