command: coexplore tune --family burgard --split bench/splits.yaml --worlds-dir build/floorplans --robots
  2,3,4,5 --seeds 0 --max-worlds 30 --trials 8 --seed 0 --rungs 3 --startup-trials 4 --db results/tune.sqlite
  --out docs/results/tuned/burgard --workers 2
family: burgard
parameters:
  beta: beta in [0.05, 8] (log scale)
  sensor_range: sensor_range in [2, 20] (step 0.2)
  switch_cost: switch_cost in [0, 6] (step 0.5)
anchors:
- burgard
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
  startup_trials: 4
pruner:
  name: optuna MedianPruner
  rungs: 3
  order: worlds by ascending free area
budget:
  trials: 8
  complete: 5
  pruned: 3
  cost:
    check:
      runs: 16
      run_wall_time_s: 17.0
    search:
      runs: 840
      run_wall_time_s: 1147.9
    validation:
      runs: 160
      run_wall_time_s: 290.6
  this_invocation:
    new_runs: 720
    wall_time_s: 559.2
train:
  worlds:
  - he_ead424c4
  - he_06a0e96d
  - he_9ce9ab50
  - he_1dfb7bd5
  - he_1ee1491a
  - he_4debe413
  - he_96f2aec8
  - he_de4dbed7
  - he_34a61b6a
  - he_61b1d655
  - he_00922f91
  - he_caeb961c
  - he_0786ca70
  - he_e4de1d1a
  - he_276998d4
  - he_7d782cd8
  - he_a13f74d4
  - he_7ac87bcd
  - he_9cea230f
  - he_17bed9df
  - he_76ef973a
  - he_f692458e
  - he_4b85e003
  - he_34112309
  - he_20ec9ec7
  - he_95144b9b
  - he_4fe59c03
  - he_4244ce90
  - he_985ab986
  - he_84537130
  robots:
  - 2
  - 3
  - 4
  - 5
  seeds:
  - 0
best:
  trial: 7
  values:
    beta: 0.2069
    sensor_range: 5.8
    switch_cost: 1.5
  spec:
    name: burgard_c7b9b4b8
    base: burgard
    params:
      beta: 0.2069
      sensor_range: 5.8
    switch_cost: 1.5
  train_score: 1.047053
  train_interval_95:
  - 1.015752
  - 1.080622
validation:
  score: 1.089275
  interval_95:
  - 1.003695
  - 1.18856
  percent_faster_than_reference: -8.928
  per_robots:
    2: 1.000307
    3: 1.09268
    4: 1.190729
    5: 1.073385
  per_world:
    he_c39479aa: 1.0
    he_9f3a3b49: 1.75
    he_51891573: 0.83125
    he_bac4dcda: 1.084596
    he_9a23603e: 1.099306
    he_de905db7: 1.064583
    he_90a44c11: 1.224206
    he_f65c82a9: 0.846963
    he_a76db2d9: 1.154762
    he_06bc4317: 1.039683
    he_e4f49a18: 0.882727
    he_448e9d32: 0.967708
    he_3cfee30b: 1.248864
    he_1bc09701: 0.951337
    he_3f422818: 1.33428
    he_2f4c7e91: 0.966912
    he_93c29e03: 1.37196
    he_15ded3a1: 0.855548
    he_5c4be780: 1.163736
    he_76d71987: 0.947082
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
  score: 0.925217
  interval_95:
  - 0.882727
  - 0.967708
  percent_faster_than_reference: 7.478
  per_robots:
    2: 0.837179
    3: 1.057143
    4: 0.927083
    5: 0.879464
  per_world:
    he_e4f49a18: 0.882727
    he_448e9d32: 0.967708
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
weights:
  complete_trials: 5
  overall:
    beta:
      spearman_rho: 0.1
      p: 0.8729
    sensor_range:
      spearman_rho: 0.6
      p: 0.2848
    switch_cost:
      spearman_rho: 0.9
      p: 0.0374
  by_feature:
    area_m2:
    - range: 10.8–72.6
      buildings: 10
      best_trial: 7
      best_values:
        beta: 0.2069
        sensor_range: 5.8
        switch_cost: 1.5
      best_score: 1.0124
      parameters:
        beta:
          spearman_rho: 0.1
          p: 0.8729
        sensor_range:
          spearman_rho: 0.4
          p: 0.5046
        switch_cost:
          spearman_rho: 0.9
          p: 0.0374
    - range: 78.2–166
      buildings: 10
      best_trial: 1
      best_values:
        beta: 0.8103
        sensor_range: 15.0
        switch_cost: 3.5
      best_score: 1.0242
      parameters:
        beta:
          spearman_rho: -0.2
          p: 0.7471
        sensor_range:
          spearman_rho: 0.3
          p: 0.6238
        switch_cost:
          spearman_rho: 0.7
          p: 0.1881
    - range: 173–812
      buildings: 10
      best_trial: 7
      best_values:
        beta: 0.2069
        sensor_range: 5.8
        switch_cost: 1.5
      best_score: 1.0836
      parameters:
        beta:
          spearman_rho: 0.0
          p: 1.0
        sensor_range:
          spearman_rho: 0.7
          p: 0.1881
        switch_cost:
          spearman_rho: 1.0
          p: 0.0
    rooms:
    - range: 1–3
      buildings: 17
      best_trial: 1
      best_values:
        beta: 0.8103
        sensor_range: 15.0
        switch_cost: 3.5
      best_score: 1.0236
      parameters:
        beta:
          spearman_rho: -0.6
          p: 0.2848
        sensor_range:
          spearman_rho: 0.1
          p: 0.8729
        switch_cost:
          spearman_rho: 0.6
          p: 0.2848
    - range: 4–5
      buildings: 5
      best_trial: 7
      best_values:
        beta: 0.2069
        sensor_range: 5.8
        switch_cost: 1.5
      best_score: 1.0683
      parameters:
        beta:
          spearman_rho: 0.1
          p: 0.8729
        sensor_range:
          spearman_rho: 0.6
          p: 0.2848
        switch_cost:
          spearman_rho: 0.9
          p: 0.0374
    - range: 6–8
      buildings: 8
      best_trial: 7
      best_values:
        beta: 0.2069
        sensor_range: 5.8
        switch_cost: 1.5
      best_score: 1.0399
      parameters:
        beta:
          spearman_rho: 0.0
          p: 1.0
        sensor_range:
          spearman_rho: 0.7
          p: 0.1881
        switch_cost:
          spearman_rho: 1.0
          p: 0.0
    corridor_share:
    - range: 0.000419–0.0116
      buildings: 10
      best_trial: 1
      best_values:
        beta: 0.8103
        sensor_range: 15.0
        switch_cost: 3.5
      best_score: 1.0923
      parameters:
        beta:
          spearman_rho: -0.2
          p: 0.7471
        sensor_range:
          spearman_rho: 0.3
          p: 0.6238
        switch_cost:
          spearman_rho: 0.7
          p: 0.1881
    - range: 0.0118–0.0184
      buildings: 10
      best_trial: 0
      best_values:
        beta: 1.0
        sensor_range: 10.6
        switch_cost: 2.0
      best_score: 1.0211
      parameters:
        beta:
          spearman_rho: -0.8
          p: 0.1041
        sensor_range:
          spearman_rho: 0.3
          p: 0.6238
        switch_cost:
          spearman_rho: 0.3
          p: 0.6238
    - range: 0.0207–0.163
      buildings: 10
      best_trial: 7
      best_values:
        beta: 0.2069
        sensor_range: 5.8
        switch_cost: 1.5
      best_score: 1.0009
      parameters:
        beta:
          spearman_rho: 0.1
          p: 0.8729
        sensor_range:
          spearman_rho: 0.4
          p: 0.5046
        switch_cost:
          spearman_rho: 0.9
          p: 0.0374
