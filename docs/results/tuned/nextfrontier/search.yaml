command: coexplore tune --family nextfrontier --split bench/splits.yaml --worlds-dir build/floorplans
  --robots 2,3,4,5 --seeds 0 --max-worlds 18 --trials 16 --seed 0 --rungs 3 --startup-trials 6 --db results/tune.sqlite
  --out docs/results/tuned/nextfrontier --write-strategy config/strategies/coexplore_tuned.yaml --workers
  1
family: nextfrontier
parameters:
  gain: gain in [0, 4] (step 0.05)
  spread: spread in [0, 4] (step 0.05)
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
  trials: 16
  complete: 12
  pruned: 4
  cost:
    check:
      runs: 16
      run_wall_time_s: 9.7
    search:
      runs: 1032
      run_wall_time_s: 1045.8
    validation:
      runs: 160
      run_wall_time_s: 110.7
  this_invocation:
    new_runs: 0
    wall_time_s: 2.6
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
  trial: 10
  values:
    gain: 0.95
    spread: 3.25
  spec:
    name: nextfrontier_323eab8e
    base: nextfrontier
    params:
      w_dist: 1.0
      w_gain: 0.95
      w_spread: 3.25
  train_score: 0.977253
validation:
  score: 1.031094
  percent_faster_than_reference: -3.109
  per_robots:
    2: 1.002332
    3: 1.09081
    4: 0.994235
    5: 1.037
  per_world:
    he_c39479aa: 1.0
    he_9f3a3b49: 0.875
    he_51891573: 0.858036
    he_bac4dcda: 1.237374
    he_9a23603e: 1.065972
    he_de905db7: 1.09375
    he_90a44c11: 1.199901
    he_f65c82a9: 0.97663
    he_a76db2d9: 1.22619
    he_06bc4317: 1.062118
    he_e4f49a18: 0.881353
    he_448e9d32: 0.991667
    he_3cfee30b: 1.035227
    he_1bc09701: 1.175668
    he_3f422818: 1.179451
    he_2f4c7e91: 0.96875
    he_93c29e03: 0.866527
    he_15ded3a1: 1.005153
    he_5c4be780: 0.989583
    he_76d71987: 0.933533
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
  score: 0.93651
  percent_faster_than_reference: 6.349
  per_robots:
    2: 0.798718
    3: 0.978571
    4: 0.96875
    5: 1.0
  per_world:
    he_e4f49a18: 0.881353
    he_448e9d32: 0.991667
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
