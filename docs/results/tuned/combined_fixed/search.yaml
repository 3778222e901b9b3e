command: coexplore tune --family combined --split bench/splits.yaml --worlds-dir build/floorplans --robots
  2,3,4,5 --seeds 0 --trials 14 --seed 0 --rungs 3 --startup-trials 6 --db results/tune_fixed.sqlite --out
  docs/results/tuned/combined_fixed --write-strategy results/combined_fixed_tuned.yaml --workers 1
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
objective: 'mean over worlds of the mean over their instances (robots x seeds) of T / T_ref clipped to
  [1/4, 4]; T = t_complete (sim_time if not completed, max_time if failed or a false done: completed below
  0.9 of the achievable coverage), T_ref = the lowest T of the baselines in the instance; lower is better'
baselines:
- nextfrontier
false_done_share: 0.9
false_dones:
  baselines_train: 0
  trials: 0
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
  complete: 10
  pruned: 4
  cost:
    check:
      runs: 16
      run_wall_time_s: 5.5
    search:
      runs: 2960
      run_wall_time_s: 2494.4
    validation:
      runs: 160
      run_wall_time_s: 79.3
  this_invocation:
    new_runs: 2960
    wall_time_s: 2522.6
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
  train_score: 0.975064
  train_interval_95:
  - 0.958611
  - 0.991462
validation:
  score: 1.015492
  interval_95:
  - 0.98598
  - 1.046526
  percent_faster_than_reference: -1.549
  per_robots:
    2: 1.049813
    3: 0.996034
    4: 1.019844
    5: 0.996277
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
    he_3cfee30b: 0.924479
    he_1bc09701: 1.153209
    he_3f422818: 1.044981
    he_2f4c7e91: 0.953125
    he_93c29e03: 1.064593
    he_15ded3a1: 1.090646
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
  false_dones: 0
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
  false_dones: 0
weights:
  complete_trials: 10
  overall:
    size:
      spearman_rho: 0.745
      p: 0.0133
    rank:
      spearman_rho: 0.683
      p: 0.0295
    gain:
      spearman_rho: 0.164
      p: 0.6515
    spread:
      spearman_rho: 0.127
      p: 0.7261
    assignment:
      hungarian:
        mean_score: 1.0071
        trials: 7
      greedy:
        mean_score: 1.0767
        trials: 3
    switch_cost:
      spearman_rho: 0.788
      p: 0.0068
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
      best_score: 0.9511
      parameters:
        size:
          spearman_rho: 0.745
          p: 0.0133
        rank:
          spearman_rho: 0.823
          p: 0.0034
        gain:
          spearman_rho: 0.297
          p: 0.4047
        spread:
          spearman_rho: -0.139
          p: 0.7009
        assignment:
          hungarian:
            mean_score: 0.9839
            trials: 7
          greedy:
            mean_score: 1.033
            trials: 3
        switch_cost:
          spearman_rho: 0.572
          p: 0.084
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
      best_score: 0.9709
      parameters:
        size:
          spearman_rho: 0.794
          p: 0.0061
        rank:
          spearman_rho: 0.756
          p: 0.0114
        gain:
          spearman_rho: 0.321
          p: 0.3655
        spread:
          spearman_rho: 0.139
          p: 0.7009
        assignment:
          hungarian:
            mean_score: 1.0062
            trials: 7
          greedy:
            mean_score: 1.0955
            trials: 3
        switch_cost:
          spearman_rho: 0.75
          p: 0.0125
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
      best_score: 1.0032
      parameters:
        size:
          spearman_rho: 0.612
          p: 0.06
        rank:
          spearman_rho: 0.543
          p: 0.105
        gain:
          spearman_rho: 0.236
          p: 0.5109
        spread:
          spearman_rho: 0.273
          p: 0.4458
        assignment:
          hungarian:
            mean_score: 1.0312
            trials: 7
          greedy:
            mean_score: 1.1016
            trials: 3
        switch_cost:
          spearman_rho: 0.636
          p: 0.0482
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
      best_score: 0.9784
      parameters:
        size:
          spearman_rho: 0.842
          p: 0.0022
        rank:
          spearman_rho: 0.768
          p: 0.0094
        gain:
          spearman_rho: 0.515
          p: 0.1276
        spread:
          spearman_rho: 0.139
          p: 0.7009
        assignment:
          hungarian:
            mean_score: 1.0098
            trials: 7
          greedy:
            mean_score: 1.0797
            trials: 3
        switch_cost:
          spearman_rho: 0.547
          p: 0.102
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
      best_score: 0.9595
      parameters:
        size:
          spearman_rho: 0.758
          p: 0.0111
        rank:
          spearman_rho: 0.75
          p: 0.0125
        gain:
          spearman_rho: 0.321
          p: 0.3655
        spread:
          spearman_rho: -0.2
          p: 0.5796
        assignment:
          hungarian:
            mean_score: 0.9973
            trials: 7
          greedy:
            mean_score: 1.0392
            trials: 3
        switch_cost:
          spearman_rho: 0.674
          p: 0.0327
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
      best_score: 0.9811
      parameters:
        size:
          spearman_rho: 0.673
          p: 0.033
        rank:
          spearman_rho: 0.646
          p: 0.0435
        gain:
          spearman_rho: 0.03
          p: 0.9338
        spread:
          spearman_rho: 0.139
          p: 0.7009
        assignment:
          hungarian:
            mean_score: 1.0098
            trials: 7
          greedy:
            mean_score: 1.1
            trials: 3
        switch_cost:
          spearman_rho: 0.826
          p: 0.0032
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
      best_score: 0.9937
      parameters:
        size:
          spearman_rho: 0.648
          p: 0.0425
        rank:
          spearman_rho: 0.555
          p: 0.0959
        gain:
          spearman_rho: 0.236
          p: 0.5109
        spread:
          spearman_rho: 0.261
          p: 0.4671
        assignment:
          hungarian:
            mean_score: 1.0131
            trials: 7
          greedy:
            mean_score: 1.1079
            trials: 3
        switch_cost:
          spearman_rho: 0.578
          p: 0.0798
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
      best_score: 0.9713
      parameters:
        size:
          spearman_rho: 0.855
          p: 0.0016
        rank:
          spearman_rho: 0.811
          p: 0.0044
        gain:
          spearman_rho: 0.406
          p: 0.2443
        spread:
          spearman_rho: 0.115
          p: 0.7514
        assignment:
          hungarian:
            mean_score: 1.003
            trials: 7
          greedy:
            mean_score: 1.066
            trials: 3
        switch_cost:
          spearman_rho: 0.636
          p: 0.0482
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
      best_score: 0.9455
      parameters:
        size:
          spearman_rho: 0.673
          p: 0.033
        rank:
          spearman_rho: 0.665
          p: 0.036
        gain:
          spearman_rho: 0.176
          p: 0.6272
        spread:
          spearman_rho: -0.091
          p: 0.8028
        assignment:
          hungarian:
            mean_score: 1.0051
            trials: 7
          greedy:
            mean_score: 1.0561
            trials: 3
        switch_cost:
          spearman_rho: 0.845
          p: 0.0021
