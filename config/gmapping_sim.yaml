# slam_gmapping overrides for the simulated real stack (launch/real_stack_sim.launch loads them
# after config/gmapping.yaml): the simulator's odometry is exact, so the map is built from it.
# On the maze, gmapping with config/gmapping.yaml pulled the pose along the repetitive 1 m
# corridors (scan matches scoring above minimumScore 50 at a wrong offset): maps rotated by
# several degrees, coverage against the ground truth capped at 0.85-0.97 and a `completed` at
# 0.887 (docs/real_stack.md). Real robots keep config/gmapping.yaml.
minimumScore: 1000.0       # above any score (at most one per beam: 683): the scan match never replaces the odometry pose
srr: 0.0                   # no motion noise: the particle follows the odometry exactly
srt: 0.0
str: 0.0
stt: 0.0
particles: 1               # identical particles would all be the same trajectory
