# stage_defs.inc - defines as in Stage's map.inc and pioneer.inc
define floorplan model
(
  color "gray30"
  boundary 1
  ranger_return 0.5
  obstacle_return 0    # as Stage's own map.inc; ranger_return makes it a wall
)

define zone model
(
  size [ 4 4 0.01 ]
  obstacle_return 0
  ranger_return -1     # transparent: not drawn
)

define bot position
(
  size [ 0.4 0.4 0.3 ]
  ranger( pose [ 0 0 0 0 ] )
)

define box model ( size [ 0.5 0.5 0.5 ] )
