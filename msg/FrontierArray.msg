# Frontiers of a map together with the wavefront distance of every robot to every frontier.
std_msgs/Header header              # frame of the map, stamp of the map the frontiers came from
coexplore/Frontier[] frontiers
string[] robot_names                # robot_0 ... in the order of the rows of distances
geometry_msgs/Pose[] robot_poses    # robots' poses in header.frame_id when the map was processed; NaN position = unknown
# Row-major robots x frontiers: distances[i * len(frontiers) + j] is the wavefront path length
# in metres from robot i to frontiers[j].goal (through the configuration space when
# frontier_node's ~footprint_radius > 0); +inf when unreachable (or the robot's pose unknown).
float64[] distances
