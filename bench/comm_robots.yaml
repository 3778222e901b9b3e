# Issue 24 item 7, team size: the main communication settings at 2, 3 and 5 robots
# (docs/results/comm/robots.md). bench/comm.yaml has every setting at 3 robots; this grows the
# team size at the most informative ones: full contact, 5 m (disc) under both coordinations,
# with and without returning to report, and 2 m decentralised with and without it.
#   nice -n 19 coexplore bench bench/comm_robots.yaml --db results/comm_robots.sqlite --workers 1
#   /usr/bin/python3 tools/comm_robots_table.py results/comm_robots.sqlite
name: comm_robots
description: >-
  maze, office, open x nearest, coexplore x 2, 3, 5 robots x seed 0 x 7 communication settings
  (inf; 5 m disc centralised / decentralised, each with and without comm_return; 2 m disc
  decentralised with and without comm_return), fidelity stage.
worlds: [maze, office, open]
strategies: [nearest, coexplore]
robots: [2, 3, 5]
seeds: [0]
params:
  fidelity: stage
  max_time: 1200
  start_jitter: 0.3
  start_yaw_jitter: 0.5
  range_noise: 0.01
variants:
  - {}
  - {comm_range: 5, comm_model: disc, coordination: centralised}
  - {comm_range: 5, comm_model: disc, coordination: decentralised}
  - {comm_range: 5, comm_model: disc, coordination: centralised, comm_return: true}
  - {comm_range: 5, comm_model: disc, coordination: decentralised, comm_return: true}
  - {comm_range: 2, comm_model: disc, coordination: decentralised}
  - {comm_range: 2, comm_model: disc, coordination: decentralised, comm_return: true}
