# recorder_node defaults (docs/ros_api.md: recorder_node)
results_dir: ""            # where summary.json, series.csv, goals.csv, map.png go; empty: $ROS_HOME/coexplore_results/<world>_<strategy>_<N>robots_seed<seed>
max_time: 1800.0           # s (sim): the run ends here when exploration is not done before
sim_node: sim_node         # node whose private parameters describe the run (world, robots, seed, engine parameters)
allocator_node: allocator_node  # strategy and allocation parameters are read from here
frontier_node: frontier_node    # min_frontier_size and distance_downsample are read from here
robot_timeout: 3.0         # s (sim): as map_merge_node's, for the recorder's merge (live metrics, map.png; coverage counts every robot map at its own stamp)
wait_timeout: 1.0          # s (wall): as map_merge_node's
place_maps: false          # true: robot maps on another grid (SLAM's own size and origin, in a frame that coincides with the world's) are resampled onto the world's grid; false: they are dropped with an error
idle_timeout: 0.0          # s (sim), > 0: the run ends (outcome idle) once the team's known area has not grown and no robot moved 0.1 m for this long (an explorer that stops silently: explore_lite); 0 = off
strategy_name: ""          # the summary's strategy; empty: allocator_node's (set it for another explorer, e.g. explore_lite)
false_done_share: 0.9     # the summary's false_done: a run that ended completed (done declared) below this share of its achievable ground-truth coverage (coexplore.evaluation.false_done's FALSE_DONE_SHARE)
