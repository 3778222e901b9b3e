# bench/tuned_test.yaml under fidelity ideal (v1's ghost robots): the 20 TEST houses of
# bench/splits.yaml (issue 25, docs/results/tuned/README.md), houses no search saw.
#   /usr/bin/python3 tools/floorplans.py --out build/floorplans
#   nice -n 19 coexplore bench bench/tuned_test_ideal.yaml --db results/tune.sqlite --workers 1
#   coexplore rank --db results/tune.sqlite --sweep tuned_test_ideal \
#       --out docs/results/tuned/test_ideal \
#       --worlds-dir build/floorplans
# Engine parameters as bench/tuned_test.yaml but fidelity ideal (the search ran under stage),
# seed 0 only (session 6: CPU for the final test set went first).
name: tuned_test_ideal
description: >-
  The 20 test houses of bench/splits.yaml x nearest, minpos, nextfrontier, coexplore, co122,
  burgard, coexplore_tuned x 2-5 robots x seed 0, fidelity ideal.
worlds:
  - ../build/floorplans/he_1605d751.yaml
  - ../build/floorplans/he_2b2708ca.yaml
  - ../build/floorplans/he_54e1491a.yaml
  - ../build/floorplans/he_5cd3a21a.yaml
  - ../build/floorplans/he_604846b5.yaml
  - ../build/floorplans/he_616b8b90.yaml
  - ../build/floorplans/he_6a8bc0f2.yaml
  - ../build/floorplans/he_7bc43487.yaml
  - ../build/floorplans/he_7e2f110c.yaml
  - ../build/floorplans/he_86f522a2.yaml
  - ../build/floorplans/he_9054307f.yaml
  - ../build/floorplans/he_bf8ba5b6.yaml
  - ../build/floorplans/he_c4513f5d.yaml
  - ../build/floorplans/he_c4febc84.yaml
  - ../build/floorplans/he_cd2b548a.yaml
  - ../build/floorplans/he_e361c5df.yaml
  - ../build/floorplans/he_e3fb5a6f.yaml
  - ../build/floorplans/he_e81c3a06.yaml
  - ../build/floorplans/he_ea1b2b09.yaml
  - ../build/floorplans/he_f841045c.yaml
strategies: [nearest, minpos, nextfrontier, coexplore, co122, burgard, coexplore_tuned]
robots: [2, 3, 4, 5]
seeds: 1
params:
  fidelity: ideal
  max_time: 1200
