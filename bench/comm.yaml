# Issue 24 item 7: how exploration degrades when contact is lost (docs/results/comm/README.md).
#   /usr/bin/python3 tools/floorplans.py --out build/floorplans      # the two plans (~10 s)
#   nice -n 19 coexplore bench bench/comm.yaml --db results/comm.sqlite --workers 2
#   /usr/bin/python3 -m coexplore.evaluation.comm_report --db results/comm.sqlite --out docs/results/comm
# comm_range {inf, 20, 10, 5, 2 m} x comm_model {disc, line_of_sight} x coordination
# {centralised, decentralised} (inf once: at inf the model and the coordination change nothing,
# test_comm_engine / engine_identity), the plain strategies, and returning to report
# (comm_return, docs/communication.md) at 5 and 2 m under every model and coordination.
# Sized for the shared 2-core machine (load average 13-16 when it ran): the three shipped worlds
# and two HouseExpo plans (the 80th and 90th percentile of the suite's free area: 204 and
# 294 m^2), 3 robots, one seed (start jitter and lidar noise as the paper protocol, so a seed
# is one draw): 500 runs, made with the engine of d34cef2: since the end rule of fdf5566 every
# run's digest differs, so a rerun on main runs all 500 (docs/results/comm/README.md). Team size:
# bench/comm_robots.yaml.
# The base station is robot 0's start.
name: comm
description: >-
  maze, office, open + 2 floor plans x nearest, minpos, nextfrontier, coexplore x 3 robots
  x seed 0 x 25 communication settings (comm_range inf, 20, 10, 5, 2 m x disc, line_of_sight
  x centralised, decentralised; comm_return at 5 and 2 m), fidelity stage.
worlds:
  - maze
  - office
  - open
  - ../build/floorplans/he_cd2b548a.yaml
  - ../build/floorplans/he_5c4be780.yaml
strategies: [nearest, minpos, nextfrontier, coexplore]
robots: [3]
seeds: [0]
params:
  fidelity: stage
  max_time: 1200
  start_jitter: 0.3
  start_yaw_jitter: 0.5
  range_noise: 0.01
variants:
  - {}                                  # comm_range inf: every pair linked (today's team)
  - {comm_range: 20, comm_model: disc, coordination: centralised}
  - {comm_range: 20, comm_model: disc, coordination: decentralised}
  - {comm_range: 20, comm_model: line_of_sight, coordination: centralised}
  - {comm_range: 20, comm_model: line_of_sight, coordination: decentralised}
  - {comm_range: 10, comm_model: disc, coordination: centralised}
  - {comm_range: 10, comm_model: disc, coordination: decentralised}
  - {comm_range: 10, comm_model: line_of_sight, coordination: centralised}
  - {comm_range: 10, comm_model: line_of_sight, coordination: decentralised}
  - {comm_range: 5, comm_model: disc, coordination: centralised}
  - {comm_range: 5, comm_model: disc, coordination: decentralised}
  - {comm_range: 5, comm_model: line_of_sight, coordination: centralised}
  - {comm_range: 5, comm_model: line_of_sight, coordination: decentralised}
  - {comm_range: 2, comm_model: disc, coordination: centralised}
  - {comm_range: 2, comm_model: disc, coordination: decentralised}
  - {comm_range: 2, comm_model: line_of_sight, coordination: centralised}
  - {comm_range: 2, comm_model: line_of_sight, coordination: decentralised}
  - {comm_range: 5, comm_model: disc, coordination: centralised, comm_return: true}
  - {comm_range: 5, comm_model: disc, coordination: decentralised, comm_return: true}
  - {comm_range: 5, comm_model: line_of_sight, coordination: centralised, comm_return: true}
  - {comm_range: 5, comm_model: line_of_sight, coordination: decentralised, comm_return: true}
  - {comm_range: 2, comm_model: disc, coordination: centralised, comm_return: true}
  - {comm_range: 2, comm_model: disc, coordination: decentralised, comm_return: true}
  - {comm_range: 2, comm_model: line_of_sight, coordination: centralised, comm_return: true}
  - {comm_range: 2, comm_model: line_of_sight, coordination: decentralised, comm_return: true}
