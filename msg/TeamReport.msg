# One robot's report to its teammates under limited communication (issue 24,
# docs/communication.md): who it is, where it was, the goal it pursues, what its allocator
# blacklisted and whether it was done. header.stamp: when it was made (its age is now - stamp);
# header.frame_id: the frame of the positions.
Header header
string robot
float64 x            # NaN: pose unknown
float64 y
float64 goal_x       # NaN: no goal
float64 goal_y
string goal_state    # none | active | reached | failed (a tick report: it failed since the last tick)
string blacklist     # JSON of coexplore.allocation.blacklist.Blacklist.to_record(); "": none
bool done            # its allocator declared exploration done
