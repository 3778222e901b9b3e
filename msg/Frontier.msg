# One frontier: a connected (8-neighbour) group of frontier cells, i.e. free cells
# with at least one unknown 4-neighbour.
geometry_msgs/Point centroid   # mean of the frontier's cells, in the map frame (m)
geometry_msgs/Point goal       # where robots go (m): with ~footprint_radius > 0 a viewpoint, a reachable
                               # cell from which the target's unknown side can be seen; else = target
geometry_msgs/Point target     # the frontier cell the goal looks at (m): the one nearest the centroid,
                               # or another one of the frontier when that one has no viewpoint
uint32 size                    # number of cells
geometry_msgs/Point[] cells    # the cells' centres (m); empty unless ~publish_cells is true
