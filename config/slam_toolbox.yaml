# slam_toolbox (noetic-devel, async_slam_toolbox_node) for one robot of the real stack, loaded
# into <ns>/slam_toolbox by launch/robot_real.launch (which sets the frames, the absolute
# map_name /<ns>/map and scan_topic /<ns>/base_scan). Its map grows with what it saw (its size
# and origin change): coexplore's map_merge_node and recorder_node place it on the world's grid
# by its origin (~place_maps); multirobot_map_merge cannot (it ignores origins), so slam_toolbox
# runs with map_merge:=coexplore (docs/real_stack.md). Values from slam_toolbox's
# mapper_params_online_async.yaml unless commented.
solver_plugin: solver_plugins::CeresSolver
ceres_linear_solver: SPARSE_NORMAL_CHOLESKY
ceres_preconditioner: SCHUR_JACOBI
ceres_trust_strategy: LEVENBERG_MARQUARDT
ceres_dogleg_type: TRADITIONAL_DOGLEG
ceres_loss_function: None
mode: mapping
debug_logging: false
throttle_scans: 1
transform_publish_period: 0.05     # s (sim): map -> odom
map_update_interval: 2.0           # s: a map every 2 s, whether the robot moves or not
resolution: 0.05                   # m, the shipped worlds' resolution
max_laser_range: 10.6              # m: the simulated lidar's
minimum_time_interval: 0.5
transform_timeout: 0.2
tf_buffer_duration: 30.0
stack_size_to_use: 40000000
enable_interactive_mode: false     # no rviz plugin here
use_scan_matching: true
use_scan_barycenter: true
minimum_travel_distance: 0.5       # m: the paper's setting
minimum_travel_heading: 0.5        # rad
scan_buffer_size: 10
scan_buffer_maximum_scan_distance: 10.0
link_match_minimum_response_fine: 0.1
link_scan_maximum_distance: 1.5
loop_search_maximum_distance: 3.0
do_loop_closing: true
loop_match_minimum_chain_size: 10
loop_match_maximum_variance_coarse: 3.0
loop_match_minimum_response_coarse: 0.35
loop_match_minimum_response_fine: 0.45
correlation_search_space_dimension: 0.5
correlation_search_space_resolution: 0.01
correlation_search_space_smear_deviation: 0.1
loop_search_space_dimension: 8.0
loop_search_space_resolution: 0.05
loop_search_space_smear_deviation: 0.03
distance_variance_penalty: 0.5
angle_variance_penalty: 1.0
fine_search_angle_offset: 0.00349
coarse_search_angle_offset: 0.349
coarse_angle_resolution: 0.0349
minimum_angle_penalty: 0.9
minimum_distance_penalty: 0.5
use_response_expansion: true
