# slam_gmapping for one robot of the real stack, loaded into <ns>/slam_gmapping by
# launch/robot_real.launch (which sets base_frame, odom_frame, map_frame and the map bounds).
# The map is published on <ns>/map in frame <ns>/map.
# Map bounds: gmapping's map has the size xmin..xmax x ymin..ymax from the start (it grows only
# when a scan reaches past it), and its frame <ns>/map is where <ns>/odom was at the first
# scan. With every robot's odometry starting at the world's origin (sim_driver.yaml
# odom_at_start: false; on real robots, odometry initialised with the known start pose) and
# bounds symmetric about it that hold the whole building, every robot's map has one size and
# origin (-half, -half) in a frame that coincides with `world`: coexplore's map_merge_node merges
# such maps cell for cell, and multirobot_map_merge with zero initial poses composes them
# unshifted and puts its origin at minus half the size, which is that same origin
# (docs/real_stack.md).
delta: 0.05                # m per cell, the shipped worlds' resolution
particles: 10              # odometry is good (the simulator's is exact): few particles suffice
linearUpdate: 0.5          # m of travel between processed scans (the paper's slam_toolbox setting)
angularUpdate: 0.5         # rad
temporalUpdate: 3.0        # s: a standing robot still processes a scan (and so republishes its map)
map_update_interval: 2.0   # s between maps (gmapping redraws the whole trajectory each time)
maxUrange: 10.0            # m: usable range (lidar 10.6 m)
maxRange: 10.6             # m
sigma: 0.05
kernelSize: 1
lstep: 0.05
astep: 0.05
iterations: 5
lsigma: 0.075
ogain: 3.0
lskip: 0
minimumScore: 50.0
srr: 0.01                  # odometry error model: small (exact odometry)
srt: 0.02
str: 0.01
stt: 0.02
resampleThreshold: 0.5
occ_thresh: 0.25
transform_publish_period: 0.05
