# move_base overrides for the simulated real stack (launch/real_stack_sim.launch loads them after
# config/move_base.yaml): costmap footprints under the 0.18 m body, so that a robot whose body
# touches a wall can always plan and drive away. The simulator stops a disc flush against a wall
# (it slides along it, no damage), at 0.18 m from its centre; the wall's laser endpoint is marked
# in a 0.05 m cell whose centre can lie 0.025 m inside the surface, and the robot's own cell
# centre up to 0.025 m further in: 0.13 m, centre to centre, in the worst case.
# - With the 0.18 m global footprint (inscribed radius 0.19 m with the padding) the robot's cell
#   and its neighbours are then inscribed (cost 253, an obstacle for navfn), navfn clears only
#   the robot's own cell, and no plan leaves it: "Aborting because a valid plan could not be
#   found" for every later goal (maze / explore_lite / 2 robots / seed 0: robot_0 stood from 95 s
#   to the end with 19.8 m driven; office / coexplore / 3 robots / seed 1: robot_1 from 33 s,
#   103 goals aborted, 7.4 m driven).
# - With DWA's 0.15 m footprint every trajectory and every in-place rotation touched such a cell
#   (rotate recovery: "potential collision. Cost: -1").
# The inflation (to 0.45 m, cost scaling 5) still keeps the plans on the corridors' and doors'
# centre lines. On a real robot keep config/move_base.yaml: a body that touches a wall is a
# crash, not a slide.
global_costmap:
  robot_radius: 0.12         # + footprint_padding 0.01 = 0.13 m inscribed: at most the robot's own cell (which navfn clears) is inscribed
local_costmap:
  robot_radius: 0.08         # + 0.01: the footprint's outline crosses no cell of a wall the body touches
