# frontier_node defaults (loaded by launch/*.launch into the node's private namespace)
min_frontier_size: 0.5     # m: frontiers spanning fewer cells than this length are dropped
end_unknown_area: 1.0      # m²: with no frontier of min_frontier_size left, a smaller one a robot reaches and sees past
                           # is still explored when this much open unknown (not a wall's unseen cells) lies behind it
                           # (a doorway seen at a grazing angle); .inf: off (v1: done once none of min_frontier_size is left)
occupied_threshold: 65     # OccupancyGrid values >= this are occupied
publish_cells: false       # include every frontier cell in coexplore/frontiers
publish_markers: true      # publish coexplore/frontier_markers (only when someone subscribes)
footprint_radius: 0.18     # m: the robot's (move_base: its inscribed radius); reachability, distances and
                           # goals in the cells where that disc fits; 0 = v1 (free cells, goal = frontier cell)
robot_clear_radius: 0.25   # m: occupied cells this near a robot's tf pose are free for planning (SLAM maps the
                           # teammates as obstacles); below sqrt(2) x footprint_radius; 0 = off (sim.launch: its maps have no robots)
trail_spacing: 0.05        # m: the robots' paths (tf, every 0.1 s) kept as points this far apart, one per square this wide, and occupied cells within
                           # robot_clear_radius of them freed too: a teammate's lidar maps a robot where it stood and
                           # nothing may see that place again (a stale body closed a dead end's only exit, issue 21); in a
                           # static world a cell a robot's body passed holds no wall; 0 = off (also off with robot_clear_radius 0)
view_distance: 2.0         # m: farthest a frontier's goal (viewpoint) may be from the unknown cell it looks at
end_view_distance: 5.3     # m: at the end (no frontier of min_frontier_size left), a frontier without a viewpoint is retried
                           # on every cell, within view_distance, then within this (used as view_distance: half the lidar's
                           # range, so what the viewpoint reveals is within the range); 0: off
distance_downsample: 1     # >1: distances on a k-times coarser layer (very large maps; reachability stays exact)
robot_base_frame: base_link   # robots are looked up as <robot>/<robot_base_frame> (<robot_base_frame> for robot ''), or a pattern with {robot}
# robot_base_frames: [tb3_0/base_footprint, tb3_1/base_footprint]   # full frame per robot (wins)
transform_timeout: 0.2     # s to wait for a robot's transform
robots: 1                  # a count N (robot_0 ... robot_{N-1}) or a list of namespaces; [''] = one robot without namespace
