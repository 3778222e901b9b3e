# The paper's evaluation protocol (coExplore, Scheler & Dietrich; issue 6; docs/evaluation.md):
# 3 worlds x 8 strategies x 2-5 robots x 15 seeds = 1440 runs.
#   coexplore bench bench/paper.yaml --db results/paper.sqlite
#   coexplore report --db results/paper.sqlite --out docs/results
# The paper compares nearest, minpos, nextfrontier, coexplore and co122; burgard, greedy and
# co122_repo (the weighting of the authors' public code) are extra baselines.
name: paper
description: >-
  maze, office, open x nearest, minpos, nextfrontier, coexplore, co122, burgard, greedy,
  co122_repo x 2-5 robots x 15 seeds, with start jitter and sensor noise so that seeds differ.
worlds: [maze, office, open]
strategies: [nearest, minpos, nextfrontier, coexplore, co122, burgard, greedy, co122_repo]
robots: [2, 3, 4, 5]
seeds: 15
# Profile: stage (robots are bodies). v1's results in docs/results (engine 5e553cb) were recorded
# before the fidelity parameter existed, i.e. under fidelity ideal (robots pass through each
# other); `coexplore report` labels such runs ideal. To reproduce them set fidelity: ideal (with
# the other values of coexplore.sim.params.V1_BEHAVIOUR) and use a database of its own.
params:
  fidelity: stage         # stage | ideal (README: Physical fidelity)
  max_time: 1200          # s of sim time; the paper's slowest mean is ~370 s
  start_jitter: 0.3       # m: each start moves uniformly within this radius (seeded)
  start_yaw_jitter: 0.5   # rad
  range_noise: 0.01       # m: std of the lidar's range noise (seeded)
