command: (rerun, not shipped; --out was docs/results/tuned/combined) coexplore tune --family combined --split bench/splits.yaml --worlds-dir build/floorplans --robots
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
objective: 'mean over worlds of the mean over their instances (robots x seeds) of T / T_ref; T = t_complete
  (sim_time if not completed, max_time if failed or a false done: completed below 0.9 of the achievable
  coverage), T_ref = the lowest T of the baselines in the instance; lower is better'
baselines:
- nextfrontier
false_done_share: 0.9
false_dones:
  baselines_train: 1
  trials: 4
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
      runs: 24
      run_wall_time_s: 11.0
    search:
      runs: 4957
      run_wall_time_s: 6287.4
    validation:
      runs: 400
      run_wall_time_s: 280.3
  this_invocation:
    new_runs: 2960
    wall_time_s: 1621.2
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
    gain: 0.05
    spread: 3.75
    assignment: greedy
    switch_cost: 0.0
  spec:
    name: combined_46cb5016
    weights:
      size: 0.05
      rank: 0.05
      dist: 1.0
      gain: 0.05
      spread: 3.75
    assignment: greedy
    switch_cost: 0.0
  train_score: 0.990137
  train_interval_95:
  - 0.963514
  - 1.019102
validation:
  score: 1.068056
  interval_95:
  - 0.979877
  - 1.168485
  percent_faster_than_reference: -6.806
  per_robots:
    2: 1.009562
    3: 1.142953
    4: 1.125845
    5: 0.993863
  per_world:
    he_c39479aa: 1.0
    he_9f3a3b49: 1.0
    he_51891573: 1.016071
    he_bac4dcda: 0.936869
    he_9a23603e: 1.646528
    he_de905db7: 0.866667
    he_90a44c11: 1.169643
    he_f65c82a9: 0.897283
    he_a76db2d9: 1.184524
    he_06bc4317: 1.022436
    he_e4f49a18: 0.853766
    he_448e9d32: 0.942708
    he_3cfee30b: 1.218703
    he_1bc09701: 1.512433
    he_3f422818: 0.972064
    he_2f4c7e91: 0.983456
    he_93c29e03: 0.890577
    he_15ded3a1: 0.853371
    he_5c4be780: 0.967242
    he_76d71987: 1.426773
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
  score: 0.898237
  interval_95:
  - 0.853766
  - 0.942708
  percent_faster_than_reference: 10.176
  per_robots:
    2: 0.784615
    3: 1.052381
    4: 0.947917
    5: 0.808036
  per_world:
    he_e4f49a18: 0.853766
    he_448e9d32: 0.942708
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
      spearman_rho: 0.515
      p: 0.1276
    rank:
      spearman_rho: 0.527
      p: 0.1173
    gain:
      spearman_rho: 0.334
      p: 0.345
    spread:
      spearman_rho: -0.188
      p: 0.6032
    assignment:
      hungarian:
        mean_score: 1.04
        trials: 6
      greedy:
        mean_score: 1.0513
        trials: 4
    switch_cost:
      spearman_rho: 0.711
      p: 0.0213
  by_feature:
    area_m2:
    - range: 10.8–73.7
      buildings: 20
      best_trial: 6
      best_values:
        size: 0.05
        rank: 0.05
        gain: 0.05
        spread: 3.75
        assignment: greedy
        switch_cost: 0.0
      best_score: 0.9702
      parameters:
        size:
          spearman_rho: 0.903
          p: 0.0003
        rank:
          spearman_rho: 0.915
          p: 0.0002
        gain:
          spearman_rho: 0.644
          p: 0.0443
        spread:
          spearman_rho: -0.515
          p: 0.1276
        assignment:
          hungarian:
            mean_score: 0.9927
            trials: 6
          greedy:
            mean_score: 1.0173
            trials: 4
        switch_cost:
          spearman_rho: 0.549
          p: 0.1006
    - range: 78.2–166
      buildings: 20
      best_trial: 1
      best_values:
        size: 0.0
        rank: 0.0
        gain: 0.95
        spread: 3.25
        assignment: hungarian
        switch_cost: 2.0
      best_score: 0.9834
      parameters:
        size:
          spearman_rho: 0.721
          p: 0.0186
        rank:
          spearman_rho: 0.733
          p: 0.0158
        gain:
          spearman_rho: 0.59
          p: 0.0728
        spread:
          spearman_rho: 0.018
          p: 0.9602
        assignment:
          hungarian:
            mean_score: 1.0145
            trials: 6
          greedy:
            mean_score: 1.073
            trials: 4
        switch_cost:
          spearman_rho: 0.623
          p: 0.0542
    - range: 170–812
      buildings: 20
      best_trial: 10
      best_values:
        size: 0.8
        rank: 0.85
        gain: 0.7
        spread: 1.1
        assignment: hungarian
        switch_cost: 1.0
      best_score: 0.9879
      parameters:
        size:
          spearman_rho: 0.176
          p: 0.6272
        rank:
          spearman_rho: 0.2
          p: 0.5796
        gain:
          spearman_rho: 0.231
          p: 0.5208
        spread:
          spearman_rho: -0.079
          p: 0.8287
        assignment:
          hungarian:
            mean_score: 1.1129
            trials: 6
          greedy:
            mean_score: 1.0635
            trials: 4
        switch_cost:
          spearman_rho: 0.573
          p: 0.0831
    rooms:
    - range: 1–3
      buildings: 30
      best_trial: 6
      best_values:
        size: 0.05
        rank: 0.05
        gain: 0.05
        spread: 3.75
        assignment: greedy
        switch_cost: 0.0
      best_score: 0.9916
      parameters:
        size:
          spearman_rho: 0.285
          p: 0.425
        rank:
          spearman_rho: 0.297
          p: 0.4047
        gain:
          spearman_rho: 0.298
          p: 0.4032
        spread:
          spearman_rho: -0.139
          p: 0.7009
        assignment:
          hungarian:
            mean_score: 1.0712
            trials: 6
          greedy:
            mean_score: 1.0509
            trials: 4
        switch_cost:
          spearman_rho: 0.623
          p: 0.0542
    - range: 4–5
      buildings: 13
      best_trial: 12
      best_values:
        size: 0.5
        rank: 0.4
        gain: 0.45
        spread: 1.2
        assignment: hungarian
        switch_cost: 1.0
      best_score: 0.9603
      parameters:
        size:
          spearman_rho: 0.612
          p: 0.06
        rank:
          spearman_rho: 0.624
          p: 0.0537
        gain:
          spearman_rho: 0.426
          p: 0.2202
        spread:
          spearman_rho: -0.042
          p: 0.9074
        assignment:
          hungarian:
            mean_score: 0.9943
            trials: 6
          greedy:
            mean_score: 1.026
            trials: 4
        switch_cost:
          spearman_rho: 0.723
          p: 0.0181
    - range: 6–11
      buildings: 17
      best_trial: 6
      best_values:
        size: 0.05
        rank: 0.05
        gain: 0.05
        spread: 3.75
        assignment: greedy
        switch_cost: 0.0
      best_score: 0.9906
      parameters:
        size:
          spearman_rho: 0.794
          p: 0.0061
        rank:
          spearman_rho: 0.818
          p: 0.0038
        gain:
          spearman_rho: 0.541
          p: 0.1063
        spread:
          spearman_rho: -0.248
          p: 0.4888
        assignment:
          hungarian:
            mean_score: 1.0199
            trials: 6
          greedy:
            mean_score: 1.0713
            trials: 4
        switch_cost:
          spearman_rho: 0.773
          p: 0.0088
    corridor_share:
    - range: 0.000419–0.0138
      buildings: 20
      best_trial: 4
      best_values:
        size: 0.25
        rank: 0.35
        gain: 0.05
        spread: 3.35
        assignment: greedy
        switch_cost: 6.0
      best_score: 1.0019
      parameters:
        size:
          spearman_rho: 0.152
          p: 0.6761
        rank:
          spearman_rho: 0.188
          p: 0.6032
        gain:
          spearman_rho: 0.231
          p: 0.5208
        spread:
          spearman_rho: -0.115
          p: 0.7514
        assignment:
          hungarian:
            mean_score: 1.1137
            trials: 6
          greedy:
            mean_score: 1.0753
            trials: 4
        switch_cost:
          spearman_rho: 0.15
          p: 0.68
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
          spearman_rho: 0.794
          p: 0.0061
        rank:
          spearman_rho: 0.806
          p: 0.0049
        gain:
          spearman_rho: 0.45
          p: 0.1921
        spread:
          spearman_rho: -0.042
          p: 0.9074
        assignment:
          hungarian:
            mean_score: 0.9991
            trials: 6
          greedy:
            mean_score: 1.0472
            trials: 4
        switch_cost:
          spearman_rho: 0.692
          p: 0.0266
    - range: 0.0311–0.298
      buildings: 20
      best_trial: 6
      best_values:
        size: 0.05
        rank: 0.05
        gain: 0.05
        spread: 3.75
        assignment: greedy
        switch_cost: 0.0
      best_score: 0.9615
      parameters:
        size:
          spearman_rho: 0.758
          p: 0.0111
        rank:
          spearman_rho: 0.77
          p: 0.0092
        gain:
          spearman_rho: 0.547
          p: 0.1017
        spread:
          spearman_rho: -0.345
          p: 0.3282
        assignment:
          hungarian:
            mean_score: 1.0072
            trials: 6
          greedy:
            mean_score: 1.0313
            trials: 4
        switch_cost:
          spearman_rho: 0.823
          p: 0.0035
