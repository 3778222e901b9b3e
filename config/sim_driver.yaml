# sim_node as a pure robot driver (~driver_only; loaded after config/sim.yaml by
# launch/real_stack_sim.launch; docs/ros_api.md, sim_node): odometry, tf odom -> base_link ->
# laser, scans and /clock, cmd_vel in; no move_base server, no maps, no map -> odom tf (SLAM and
# move_base from upstream do that).
driver_only: true
time_step: 0.02            # s: /clock at 50 Hz of sim time (move_base's timers need >= 50 Hz)
global_frame: world        # frame of base_pose_ground_truth (the recorder's distances)
odom_at_start: false       # false: every robot_i/odom starts at the world origin (known initial poses, see docs/real_stack.md)
base_watchdog_timeout: 0.5 # s (sim): stop when cmd_vel stops for this long (move_base sends at controller_frequency)
