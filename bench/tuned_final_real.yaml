# coexplore_tuned against every baseline on the FINAL TEST set's real SLAM maps (issue 25,
# docs/results/tuned/README.md; tools/real_maps.py, docs/results/real_maps.md), which no search
# and no choice of a strategy saw (bench/splits.yaml's final_test). Seed 0 (the maps' generated
# starts), max_time 3600 s (Willow Garage's building takes ~1500 s of sim time). willow05 (the
# same building as willow10 at 0.05 m, five times the CPU per run) is left out.
#   /usr/bin/python3 tools/real_maps.py --out build/real_maps
#   nice -n 19 coexplore bench bench/tuned_final_real.yaml --db results/tune.sqlite --workers 2
#   coexplore rank --db results/tune.sqlite --sweep tuned_final_real \
#       --out docs/results/tuned/final_real
name: tuned_final_real
description: >-
  Five of the six real SLAM maps of tools/real_maps.py (not willow05) x nearest, minpos, nextfrontier, coexplore,
  co122, burgard, coexplore_tuned x 2-5 robots x seed 0, fidelity stage.
worlds:
  - ../build/real_maps/lse_arena.yaml
  - ../build/real_maps/tb3_world.yaml
  - ../build/real_maps/aws_bookstore.yaml
  - ../build/real_maps/aws_small-house.yaml
  - ../build/real_maps/willow10.yaml
strategies: [nearest, minpos, nextfrontier, coexplore, co122, burgard, coexplore_tuned]
robots: [2, 3, 4, 5]
seeds: 1
params:
  fidelity: stage
  max_time: 3600
