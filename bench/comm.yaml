# Issue 24 item 7: how exploration degrades when contact is lost, at 2-5 robots
# (docs/results/comm/README.md).
#   /usr/bin/python3 tools/floorplans.py --out build/floorplans      # the two plans (~10 s)
#   nice -n 19 coexplore bench bench/comm.yaml --db build/comm.sqlite --workers 1
#   /usr/bin/python3 -m coexplore.evaluation.comm_report --db build/comm.sqlite --out docs/results/comm
# The settings that carry the findings: comm_range inf (once: at inf the model and the
# coordination change nothing, test_comm_engine / engine_identity); 10, 5, 2 m x comm_model
# {disc, line_of_sight} x coordination {centralised, decentralised}; returning to report
# (comm_return, docs/communication.md) at 5 and 2 m, disc, decentralised. 20 m is left out (a
# 20 m disc links 99 % of the pairs in these buildings: today's team, run for run; line of sight
# at 20 m behaves as at 10 m: bench/comm_20m.yaml on this engine, and the 500-run sweep of the
# engine of d34cef2, git show 2718061:bench/comm.yaml).
# docs/results/comm/ holds 900 of the 1200 runs (nearest seed 1 not yet run: rerunning resumes).
# Sized for about 50 CPU-minutes on the shared 2-core machine: 15 settings x 80 instances
# (5 worlds x 2 strategies x 4 team sizes x 2 seeds) = 1200 runs. The strategies: coexplore and
# nearest (the plain greedy baseline; the 500-run sweep found minpos and nextfrontier in between
# and comm_return helping all four alike). The worlds are the
# three shipped ones and two small floor plans of the test split (bench/splits.yaml): he_1605d751
# (72 m^2) and he_5cd3a21a (98 m^2). Worlds and team sizes are listed cheapest first and seeds are
# outermost (Sweep.runs), so a sweep cut off early still leaves whole instances.
# The base station is robot 0's start. A cheaper 126-run look at nearest and coexplore on the
# shipped worlds at 2, 3, 5 robots: bench/comm_robots.yaml (its coexplore and nearest runs are this sweep's
# where the settings agree: the same keys and inputs, stored once).
name: comm
description: >-
  open, 2 floor plans, office, maze x coexplore, nearest x 2, 3, 4, 5 robots x seeds 0, 1 x 15
  communication settings (comm_range inf; 10, 5, 2 m x disc, line_of_sight x centralised,
  decentralised; comm_return at 5 and 2 m disc decentralised), fidelity stage.
worlds:
  - open
  - ../build/floorplans/he_1605d751.yaml
  - ../build/floorplans/he_5cd3a21a.yaml
  - office
  - maze
strategies: [coexplore, nearest]
robots: [2, 3, 4, 5]
seeds: [0, 1]
params:
  fidelity: stage
  max_time: 1200
  start_jitter: 0.3
  start_yaw_jitter: 0.5
  range_noise: 0.01
variants:
  - {}                                  # comm_range inf: every pair linked (today's team)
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
  - {comm_range: 5, comm_model: disc, coordination: decentralised, comm_return: true}
  - {comm_range: 2, comm_model: disc, coordination: decentralised, comm_return: true}
