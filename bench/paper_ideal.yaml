# The paper's evaluation protocol (coExplore, Scheler & Dietrich; issue 6; docs/evaluation.md):
# 3 worlds x 8 strategies x 2-5 robots x 15 seeds = 1440 runs.
#   coexplore bench bench/paper.yaml --db results/paper.sqlite
#   coexplore report --db results/paper.sqlite --out docs/results
# The paper compares nearest, minpos, nextfrontier, coexplore and co122; burgard, greedy and
# co122_repo (the weighting of the authors' public code) are extra baselines.
name: paper_ideal
description: >-
  maze, office, open x nearest, minpos, nextfrontier, coexplore, co122, burgard, greedy,
  co122_repo x 2-5 robots x 15 seeds, with start jitter and sensor noise so that seeds differ.
worlds: [maze, office, open]
strategies: [nearest, minpos, nextfrontier, coexplore, co122, burgard, greedy, co122_repo]
robots: [2, 3, 4, 5]
seeds: 15
# Profile: ideal (robots pass through each other and are invisible to each other's lidar) with
# every other parameter as in bench/paper.yaml, i.e. with the planner rules of issue 16 on
# (footprint reachability, switch_cost, progress across goals, drop_after, gain_timeout). It
# separates the effect of bodies (paper.yaml, stage) from the effect of the new planner rules
# (this sweep vs v1's docs/results, which used coexplore.sim.params.V1_BEHAVIOUR).
#   coexplore bench bench/paper_ideal.yaml --db results/paper_ideal.sqlite
params:
  fidelity: ideal         # robots pass through each other; every other switch at its current default
  max_time: 1200          # s of sim time; the paper's slowest mean is ~370 s
  start_jitter: 0.3       # m: each start moves uniformly within this radius (seeded)
  start_yaw_jitter: 0.5   # rad
  range_noise: 0.01       # m: std of the lidar's range noise (seeded)
