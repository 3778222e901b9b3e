# slam_toolbox overrides for the simulated real stack (launch/real_stack_sim.launch loads them
# after config/slam_toolbox.yaml): the simulator's odometry is exact, so the map is built from it,
# as config/gmapping_sim.yaml does for gmapping. Real robots keep config/slam_toolbox.yaml.
# Why: with config/slam_toolbox.yaml alone, office / 2 robots / seed 0 (map_merge:=coexplore)
# ended `completed` at 0.734 of the ground truth, a false done, with the upper rooms' walls
# doubled: karto's scan matcher and loop closure moved scans off their exact odometry pose (the
# office's rooms and corridors repeat, so a match a few cells off, or a loop closed against a
# look-alike room, scores as well as the right one). With these overrides the same run's maps
# have single walls (docs/results/real_stack.md). What no slam_toolbox parameter fixes: karto
# leaves the hits within half a cell of its farthest ones in +x and +y out of its map, which with
# exact ranges is the whole outer wall; real_stack_sim.launch gives the simulated lidar range
# noise for slam_toolbox runs (its range_noise argument, 0.02 m; docs/real_stack.md, slam_toolbox).
use_scan_matching: false   # every scan at its odometry pose (karto then builds no pose graph either)
do_loop_closing: false     # loop closure runs only with scan matching; off here so the file says it
