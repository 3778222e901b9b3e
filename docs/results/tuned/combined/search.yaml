command: coexplore tune --family combined --split bench/splits.yaml --worlds-dir build/floorplans --robots
  2,3,4,5 --seeds 0 --trials 14 --seed 0 --rungs 3 --startup-trials 6 --db results/tune.sqlite --out docs/results/tuned/combined
  --write-strategy config/strategies/coexplore_tuned.yaml --workers 2
family: combined
parameters:
  size: size in [0, 4] (step 0.05)
  rank: rank in [0, 4] (step 0.05)
  gain: gain in [0, 4] (step 0.05)
  spread: spread in [0, 4] (step 0.05)
  assignment: assignment in {hungarian, greedy}
  switch_cost: switch_cost in [0, 6] (step 0.5)
anchors:
- coexplore
- nextfrontier w_gain 0.95 w_spread 3.25 (the nextfrontier search's best)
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
  trials: 14
  complete: 11
  pruned: 3
  cost:
    check:
      runs: 16
      run_wall_time_s: 10.6
    search:
      runs: 3677
      run_wall_time_s: 5858.1
    validation:
      runs: 160
      run_wall_time_s: 127.2
  this_invocation:
    new_runs: 0
    wall_time_s: 25.9
train:
  worlds:
  - he_ead424c4
  - he_8ab95392
  - he_06a0e96d
  - he_6815f907
  - he_9ce9ab50
  - he_60be0f23
  - he_1dfb7bd5
  - he_18ba005a
  - he_1ee1491a
  - he_65af9a4e
  - he_4debe413
  - he_5a5ec7bd
  - he_96f2aec8
  - he_dbbb5210
  - he_de4dbed7
  - he_afa1539b
  - he_34a61b6a
  - he_9c877717
  - he_61b1d655
  - he_08d4ecc4
  - he_00922f91
  - he_9acd13c0
  - he_caeb961c
  - he_5d141b82
  - he_0786ca70
  - he_e34451ea
  - he_e4de1d1a
  - he_237f8013
  - he_276998d4
  - he_49a664d9
  - he_807255ea
  - he_7d782cd8
  - he_c9e513fa
  - he_a13f74d4
  - he_bedbbcf6
  - he_7ac87bcd
  - he_64c52b00
  - he_9cea230f
  - he_b7e31389
  - he_17bed9df
  - he_98740d07
  - he_76ef973a
  - he_9179523a
  - he_f692458e
  - he_854a08a4
  - he_4b85e003
  - he_4c2c2164
  - he_34112309
  - he_4f6576b7
  - he_20ec9ec7
  - he_4e7034e3
  - he_95144b9b
  - he_68a29567
  - he_4fe59c03
  - he_690efad6
  - he_4244ce90
  - he_b483e3de
  - he_985ab986
  - he_1eb932a2
  - he_84537130
  robots:
  - 2
  - 3
  - 4
  - 5
  seeds:
  - 0
best:
  trial: 6
  values:
    size: 0.05
    rank: 0.05
    gain: 1.35
    spread: 2.0
    assignment: hungarian
    switch_cost: 0.0
  spec:
    name: combined_d671c09a
    weights:
      size: 0.05
      rank: 0.05
      dist: 1.0
      gain: 1.35
      spread: 2.0
    assignment: hungarian
    switch_cost: 0.0
  train_score: 0.979693
  train_interval_95:
  - 0.96197
  - 0.996383
validation:
  score: 1.017281
  interval_95:
  - 0.989202
  - 1.046156
  percent_faster_than_reference: -1.728
  per_robots:
    2: 1.057043
    3: 0.996034
    4: 1.019844
    5: 0.996204
  per_world:
    he_c39479aa: 1.0
    he_9f3a3b49: 1.0
    he_51891573: 0.960714
    he_bac4dcda: 1.103535
    he_9a23603e: 1.027778
    he_de905db7: 0.947917
    he_90a44c11: 1.110615
    he_f65c82a9: 1.002845
    he_a76db2d9: 1.113095
    he_06bc4317: 0.926587
    he_e4f49a18: 0.905792
    he_448e9d32: 1.002083
    he_3cfee30b: 1.013258
    he_1bc09701: 1.153209
    he_3f422818: 1.044981
    he_2f4c7e91: 0.953125
    he_93c29e03: 1.064593
    he_15ded3a1: 1.037652
    he_5c4be780: 0.941336
    he_76d71987: 1.036507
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
  score: 0.953938
  interval_95:
  - 0.905792
  - 1.002083
  percent_faster_than_reference: 4.606
  per_robots:
    2: 0.870513
    3: 0.980952
    4: 1.1875
    5: 0.776786
  per_world:
    he_e4f49a18: 0.905792
    he_448e9d32: 1.002083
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
  complete_trials: 11
  overall:
    size:
      spearman_rho: 0.793
      p: 0.0036
    rank:
      spearman_rho: 0.849
      p: 0.0009
    gain:
      spearman_rho: 0.278
      p: 0.408
    spread:
      spearman_rho: -0.091
      p: 0.7904
    assignment:
      hungarian:
        mean_score: 1.0101
        trials: 8
      greedy:
        mean_score: 1.0721
        trials: 3
    switch_cost:
      spearman_rho: 0.719
      p: 0.0126
  by_feature:
    area_m2:
    - range: 10.8–73.7
      buildings: 20
      best_trial: 6
      best_values:
        size: 0.05
        rank: 0.05
        gain: 1.35
        spread: 2.0
        assignment: hungarian
        switch_cost: 0.0
      best_score: 0.9574
      parameters:
        size:
          spearman_rho: 0.888
          p: 0.0003
        rank:
          spearman_rho: 0.913
          p: 0.0001
        gain:
          spearman_rho: 0.424
          p: 0.1941
        spread:
          spearman_rho: -0.364
          p: 0.2716
        assignment:
          hungarian:
            mean_score: 0.9861
            trials: 8
          greedy:
            mean_score: 1.0336
            trials: 3
        switch_cost:
          spearman_rho: 0.446
          p: 0.1696
    - range: 78.2–166
      buildings: 20
      best_trial: 6
      best_values:
        size: 0.05
        rank: 0.05
        gain: 1.35
        spread: 2.0
        assignment: hungarian
        switch_cost: 0.0
      best_score: 0.97
      parameters:
        size:
          spearman_rho: 0.779
          p: 0.0047
        rank:
          spearman_rho: 0.854
          p: 0.0008
        gain:
          spearman_rho: 0.405
          p: 0.216
        spread:
          spearman_rho: 0.018
          p: 0.9577
        assignment:
          hungarian:
            mean_score: 1.0054
            trials: 8
          greedy:
            mean_score: 1.078
            trials: 3
        switch_cost:
          spearman_rho: 0.71
          p: 0.0143
    - range: 170–812
      buildings: 20
      best_trial: 6
      best_values:
        size: 0.05
        rank: 0.05
        gain: 1.35
        spread: 2.0
        assignment: hungarian
        switch_cost: 0.0
      best_score: 1.0116
      parameters:
        size:
          spearman_rho: 0.688
          p: 0.0193
        rank:
          spearman_rho: 0.767
          p: 0.0059
        gain:
          spearman_rho: 0.269
          p: 0.4242
        spread:
          spearman_rho: -0.009
          p: 0.9788
        assignment:
          hungarian:
            mean_score: 1.0387
            trials: 8
          greedy:
            mean_score: 1.1046
            trials: 3
        switch_cost:
          spearman_rho: 0.71
          p: 0.0143
    rooms:
    - range: 1–3
      buildings: 30
      best_trial: 6
      best_values:
        size: 0.05
        rank: 0.05
        gain: 1.35
        spread: 2.0
        assignment: hungarian
        switch_cost: 0.0
      best_score: 0.9824
      parameters:
        size:
          spearman_rho: 0.888
          p: 0.0003
        rank:
          spearman_rho: 0.932
          p: 0.0
        gain:
          spearman_rho: 0.478
          p: 0.1367
        spread:
          spearman_rho: -0.2
          p: 0.5554
        assignment:
          hungarian:
            mean_score: 1.0119
            trials: 8
          greedy:
            mean_score: 1.0735
            trials: 3
        switch_cost:
          spearman_rho: 0.557
          p: 0.0751
    - range: 4–5
      buildings: 13
      best_trial: 6
      best_values:
        size: 0.05
        rank: 0.05
        gain: 1.35
        spread: 2.0
        assignment: hungarian
        switch_cost: 0.0
      best_score: 0.9634
      parameters:
        size:
          spearman_rho: 0.588
          p: 0.0573
        rank:
          spearman_rho: 0.68
          p: 0.0212
        gain:
          spearman_rho: 0.214
          p: 0.5272
        spread:
          spearman_rho: 0.073
          p: 0.8317
        assignment:
          hungarian:
            mean_score: 0.9947
            trials: 8
          greedy:
            mean_score: 1.0383
            trials: 3
        switch_cost:
          spearman_rho: 0.775
          p: 0.0051
    - range: 6–11
      buildings: 17
      best_trial: 6
      best_values:
        size: 0.05
        rank: 0.05
        gain: 1.35
        spread: 2.0
        assignment: hungarian
        switch_cost: 0.0
      best_score: 0.9875
      parameters:
        size:
          spearman_rho: 0.674
          p: 0.0229
        rank:
          spearman_rho: 0.712
          p: 0.0139
        gain:
          spearman_rho: 0.164
          p: 0.6299
        spread:
          spearman_rho: 0.118
          p: 0.7293
        assignment:
          hungarian:
            mean_score: 1.0187
            trials: 8
          greedy:
            mean_score: 1.0954
            trials: 3
        switch_cost:
          spearman_rho: 0.817
          p: 0.0021
    corridor_share:
    - range: 0.000419–0.0138
      buildings: 20
      best_trial: 6
      best_values:
        size: 0.05
        rank: 0.05
        gain: 1.35
        spread: 2.0
        assignment: hungarian
        switch_cost: 0.0
      best_score: 1.0013
      parameters:
        size:
          spearman_rho: 0.706
          p: 0.0152
        rank:
          spearman_rho: 0.749
          p: 0.008
        gain:
          spearman_rho: 0.2
          p: 0.5545
        spread:
          spearman_rho: -0.009
          p: 0.9788
        assignment:
          hungarian:
            mean_score: 1.0287
            trials: 8
          greedy:
            mean_score: 1.0997
            trials: 3
        switch_cost:
          spearman_rho: 0.766
          p: 0.006
    - range: 0.014–0.028
      buildings: 20
      best_trial: 1
      best_values:
        size: 0.0
        rank: 0.0
        gain: 0.95
        spread: 3.25
        assignment: hungarian
        switch_cost: 2.0
      best_score: 0.979
      parameters:
        size:
          spearman_rho: 0.729
          p: 0.0109
        rank:
          spearman_rho: 0.849
          p: 0.0009
        gain:
          spearman_rho: 0.46
          p: 0.1544
        spread:
          spearman_rho: 0.064
          p: 0.8525
        assignment:
          hungarian:
            mean_score: 1.0064
            trials: 8
          greedy:
            mean_score: 1.0672
            trials: 3
        switch_cost:
          spearman_rho: 0.682
          p: 0.0207
    - range: 0.0311–0.298
      buildings: 20
      best_trial: 6
      best_values:
        size: 0.05
        rank: 0.05
        gain: 1.35
        spread: 2.0
        assignment: hungarian
        switch_cost: 0.0
      best_score: 0.9465
      parameters:
        size:
          spearman_rho: 0.747
          p: 0.0082
        rank:
          spearman_rho: 0.826
          p: 0.0017
        gain:
          spearman_rho: 0.314
          p: 0.3465
        spread:
          spearman_rho: -0.227
          p: 0.5015
        assignment:
          hungarian:
            mean_score: 0.9952
            trials: 8
          greedy:
            mean_score: 1.0494
            trials: 3
        switch_cost:
          spearman_rho: 0.664
          p: 0.026
