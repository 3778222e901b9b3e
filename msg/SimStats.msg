# sim_node's cumulative robot-robot statistics (coexplore.sim.simulator.Simulator.stats), published
# every step on coexplore/sim_stats; recorder_node turns them into the summary keys
# proximity_fraction (near_steps / robot_steps) and robot_blocks.
std_msgs/Header header              # stamp = the step's sim time
uint64 robot_steps                  # live robot-steps so far
uint64 near_steps                   # of those, with another live robot's centre within 1 m
uint32 robot_blocks                 # robot-robot block events so far (0 under fidelity ideal)
