# map_merge_node defaults (docs/ros_api.md: map_merge_node)
robots: 3                  # robot count (robot_0 ... robot_{N-1}) or a list of names; subscribes <robot>/map
global_frame: ""           # frame_id of /map; empty: that of the robot maps
robot_timeout: 3.0         # s (sim): a robot whose newest map is this much older than the team's newest, and that sent nothing for wait_timeout (wall), is not waited for
wait_timeout: 1.0          # s (wall): publish without robots whose map did not come within this
publish_period: 0.0         # s (sim): skip merges stamped sooner than this after the last published one (0: publish every merge)
republish_period: 5.0       # s (ROS): publish the current merge again, stamped now, when no /map was sent for this long (SLAM maps come only after motion; 0: off)
grid_width: 0.0            # m, > 0: place every robot map by its own origin on a fixed grid (maps that grow: slam_toolbox's); 0: robot maps must share one grid
grid_height: 0.0           # m (0: grid_width)
grid_origin: [0.0, 0.0]    # m: the fixed grid's lower-left corner, in the robot maps' common frame
grid_resolution: 0.05      # m per cell of the fixed grid
