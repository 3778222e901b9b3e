# The allocator's decision for one planning tick.
std_msgs/Header header              # stamp = the FrontierArray's stamp the decision was made on
string strategy                     # name of the strategy that decided
string[] robot_names
geometry_msgs/Point[] goals         # goal per robot (map frame, m); NaN when the robot has none
int32[] frontier_indices            # index into FrontierArray.frontiers per robot, -1 for none
