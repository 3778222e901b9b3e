"""rospy nodes and message conversions: the only users of rospy in coexplore."""
