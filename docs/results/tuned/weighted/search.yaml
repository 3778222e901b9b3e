command: coexplore tune --family weighted --split bench/splits.yaml --worlds-dir build/floorplans --robots
  2,3,4,5 --seeds 0 --max-worlds 18 --trials 24 --seed 0 --rungs 3 --startup-trials 6 --db results/tune.sqlite
  --out docs/results/tuned/weighted --write-strategy results/weighted_tuned.yaml --workers 1
family: weighted
parameters:
  size: size in [0, 4] (step 0.05)
  rank: rank in [0, 4] (step 0.05)
  assignment: assignment in {hungarian, greedy}
objective: mean over worlds of the mean over their instances (robots x seeds) of T / T_ref; T = t_complete
  (sim_time if not completed, max_time if failed), T_ref = the lowest T of the baselines in the instance;
  lower is better
baselines:
- nextfrontier
split: bench/splits.yaml
engine_params:
  fidelity: stage
  max_time: 1200
sampler:
  name: optuna TPESampler
  seed: 0
  startup_trials: 6
pruner:
  name: optuna MedianPruner
  rungs: 3
  order: worlds by ascending free area
budget:
  trials: 24
  complete: 11
  pruned: 13
  cost:
    check:
      runs: 16
      run_wall_time_s: 8.8
    search:
      runs: 1258
      run_wall_time_s: 1421.4
    validation:
      runs: 160
      run_wall_time_s: 100.9
  this_invocation:
    new_runs: 0
    wall_time_s: 2.8
train:
  worlds:
  - he_ead424c4
  - he_6815f907
  - he_18ba005a
  - he_4debe413
  - he_de4dbed7
  - he_9c877717
  - he_9acd13c0
  - he_0786ca70
  - he_276998d4
  - he_7d782cd8
  - he_7ac87bcd
  - he_b7e31389
  - he_9179523a
  - he_4b85e003
  - he_20ec9ec7
  - he_68a29567
  - he_b483e3de
  - he_84537130
  robots:
  - 2
  - 3
  - 4
  - 5
  seeds:
  - 0
best:
  trial: 2
  values:
    size: 3.9
    rank: 1.55
    assignment: hungarian
  spec:
    name: weighted_22efad77
    weights:
      size: 3.9
      rank: 1.55
      dist: 1.0
    assignment: hungarian
  train_score: 0.999414
validation:
  score: 1.079082
  percent_faster_than_reference: -7.908
  per_robots:
    2: 1.048136
    3: 1.115883
    4: 1.079846
    5: 1.072463
  per_world:
    he_c39479aa: 1.0
    he_9f3a3b49: 1.0
    he_51891573: 1.075893
    he_bac4dcda: 1.027778
    he_9a23603e: 1.121528
    he_de905db7: 0.979167
    he_90a44c11: 1.392857
    he_f65c82a9: 1.044118
    he_a76db2d9: 1.029762
    he_06bc4317: 1.047772
    he_e4f49a18: 0.992216
    he_448e9d32: 1.083333
    he_3cfee30b: 1.1125
    he_1bc09701: 1.123529
    he_3f422818: 0.986269
    he_2f4c7e91: 1.015625
    he_93c29e03: 1.080623
    he_15ded3a1: 1.396293
    he_5c4be780: 1.081639
    he_76d71987: 0.990741
  worlds:
  - he_c39479aa
  - he_9f3a3b49
  - he_51891573
  - he_bac4dcda
  - he_9a23603e
  - he_de905db7
  - he_90a44c11
  - he_f65c82a9
  - he_a76db2d9
  - he_06bc4317
  - he_e4f49a18
  - he_448e9d32
  - he_3cfee30b
  - he_1bc09701
  - he_3f422818
  - he_2f4c7e91
  - he_93c29e03
  - he_15ded3a1
  - he_5c4be780
  - he_76d71987
  robots:
  - 2
  - 3
  - 4
  - 5
  seeds:
  - 0
  instances: 80
  incomplete: 0
  failed: 0
check:
  score: 1.037775
  percent_faster_than_reference: -3.777
  per_robots:
    2: 0.898718
    3: 1.27619
    4: 0.958333
    5: 1.017857
  per_world:
    he_e4f49a18: 0.992216
    he_448e9d32: 1.083333
  worlds:
  - he_e4f49a18
  - he_448e9d32
  robots:
  - 2
  - 3
  - 4
  - 5
  seeds:
  - 0
  instances: 8
  incomplete: 0
  failed: 0
