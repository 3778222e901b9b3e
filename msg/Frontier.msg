# One frontier: a connected (8-neighbour) group of frontier cells, i.e. free cells
# with at least one unknown 4-neighbour.
geometry_msgs/Point centroid   # mean of the frontier's cells, in the map frame (m)
geometry_msgs/Point goal       # the frontier cell nearest the centroid (m): where robots go
uint32 size                    # number of cells
geometry_msgs/Point[] cells    # the cells' centres (m); empty unless ~publish_cells is true
