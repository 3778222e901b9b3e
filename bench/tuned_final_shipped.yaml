# coexplore_tuned against every baseline on the FINAL TEST set's shipped worlds (issue 25,
# docs/results/tuned/README.md): maze, office, open, which no search and no choice of a
# strategy saw (bench/splits.yaml's final_test). The paper's protocol (bench/paper.yaml: start
# jitter and lidar noise so that seeds differ), 3 seeds.
#   nice -n 19 coexplore bench bench/tuned_final_shipped.yaml --db results/tune.sqlite --workers 2
#   coexplore rank --db results/tune.sqlite --sweep tuned_final_shipped \
#       --out docs/results/tuned/final_shipped
name: tuned_final_shipped
description: >-
  maze, office, open x nearest, minpos, nextfrontier, coexplore, co122, burgard,
  coexplore_tuned x 2-5 robots x 3 seeds, fidelity stage, the paper's jitter and noise.
worlds: [maze, office, open]
strategies: [nearest, minpos, nextfrontier, coexplore, co122, burgard, coexplore_tuned]
robots: [2, 3, 4, 5]
seeds: 3
params:
  fidelity: stage
  max_time: 1200
  start_jitter: 0.3
  start_yaw_jitter: 0.5
  range_noise: 0.01
