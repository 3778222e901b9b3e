# Issue 24 item 7, the 20 m check behind bench/comm.yaml's choice to leave 20 m out: the same
# worlds, strategies and team sizes, seed 0, at 20 m x {disc, line_of_sight} x {centralised,
# decentralised} (docs/results/comm/README.md, "20 m"). Its comm_range inf runs are bench/comm.yaml's.
#   nice -n 19 coexplore bench bench/comm_20m.yaml --db build/comm.sqlite --workers 1
name: comm_20m
description: >-
  20 m check: open, 2 floor plans, office, maze x coexplore, nearest x 2, 3, 4, 5 robots x seed 0 x 20 m x disc,
  line_of_sight x centralised, decentralised, fidelity stage.
worlds:
  - open
  - ../build/floorplans/he_1605d751.yaml
  - ../build/floorplans/he_5cd3a21a.yaml
  - office
  - maze
strategies: [coexplore, nearest]
robots: [2, 3, 4, 5]
seeds: [0]
params:
  fidelity: stage
  max_time: 1200
  start_jitter: 0.3
  start_yaw_jitter: 0.5
  range_noise: 0.01
variants:
  - {comm_range: 20, comm_model: disc, coordination: centralised}
  - {comm_range: 20, comm_model: disc, coordination: decentralised}
  - {comm_range: 20, comm_model: line_of_sight, coordination: centralised}
  - {comm_range: 20, comm_model: line_of_sight, coordination: decentralised}
