# The floor-plan suite (issue 15): strategies ranked over 100 real house layouts.
#   /usr/bin/python3 tools/floorplans.py --out build/floorplans      # the worlds (HouseExpo, ~15 s)
#   nice -n 10 coexplore bench bench/floorplans.yaml --db results/floorplans.sqlite --workers 2
#   coexplore rank --db results/floorplans.sqlite --out docs/results/floorplans \
#       --worlds-dir build/floorplans --manifest build/floorplans/manifest.csv
# 100 plans x 6 strategies x 2-5 robots x 2 seeds = 4800 runs: 13 min on 2 cores at a load
# average of 2-3 (docs/results/floorplans/README.md has the measured wall time and load).
# The plans have no starts: each seed places the team at another point of the plan
# (World.starts_for), so seeds differ without start jitter or sensor noise. Engine defaults
# (fidelity stage) otherwise; max_time caps a run that never completes.
# The world list is the manifest's plans with status ok, in the manifest's order.
name: floorplans
description: >-
  100 HouseExpo floor plans (tools/floorplans.py) x nearest, minpos, nextfrontier,
  coexplore, co122, burgard x 2-5 robots x 2 seeds, fidelity stage, engine defaults.
worlds:
  - ../build/floorplans/he_276998d4.yaml
  - ../build/floorplans/he_4f6576b7.yaml
  - ../build/floorplans/he_86f522a2.yaml
  - ../build/floorplans/he_17bed9df.yaml
  - ../build/floorplans/he_64c52b00.yaml
  - ../build/floorplans/he_4c2c2164.yaml
  - ../build/floorplans/he_34a61b6a.yaml
  - ../build/floorplans/he_f65c82a9.yaml
  - ../build/floorplans/he_49a664d9.yaml
  - ../build/floorplans/he_ead424c4.yaml
  - ../build/floorplans/he_08d4ecc4.yaml
  - ../build/floorplans/he_06bc4317.yaml
  - ../build/floorplans/he_5c4be780.yaml
  - ../build/floorplans/he_6a8bc0f2.yaml
  - ../build/floorplans/he_18ba005a.yaml
  - ../build/floorplans/he_237f8013.yaml
  - ../build/floorplans/he_51891573.yaml
  - ../build/floorplans/he_a76db2d9.yaml
  - ../build/floorplans/he_84537130.yaml
  - ../build/floorplans/he_7ac87bcd.yaml
  - ../build/floorplans/he_9cea230f.yaml
  - ../build/floorplans/he_76d71987.yaml
  - ../build/floorplans/he_5cd3a21a.yaml
  - ../build/floorplans/he_bac4dcda.yaml
  - ../build/floorplans/he_96f2aec8.yaml
  - ../build/floorplans/he_9054307f.yaml
  - ../build/floorplans/he_a13f74d4.yaml
  - ../build/floorplans/he_9a23603e.yaml
  - ../build/floorplans/he_9c877717.yaml
  - ../build/floorplans/he_4b85e003.yaml
  - ../build/floorplans/he_c4513f5d.yaml
  - ../build/floorplans/he_c4febc84.yaml
  - ../build/floorplans/he_1eb932a2.yaml
  - ../build/floorplans/he_7e2f110c.yaml
  - ../build/floorplans/he_dbbb5210.yaml
  - ../build/floorplans/he_95144b9b.yaml
  - ../build/floorplans/he_76ef973a.yaml
  - ../build/floorplans/he_90a44c11.yaml
  - ../build/floorplans/he_93c29e03.yaml
  - ../build/floorplans/he_00922f91.yaml
  - ../build/floorplans/he_5a5ec7bd.yaml
  - ../build/floorplans/he_0786ca70.yaml
  - ../build/floorplans/he_1bc09701.yaml
  - ../build/floorplans/he_e361c5df.yaml
  - ../build/floorplans/he_bf8ba5b6.yaml
  - ../build/floorplans/he_de905db7.yaml
  - ../build/floorplans/he_65af9a4e.yaml
  - ../build/floorplans/he_1dfb7bd5.yaml
  - ../build/floorplans/he_f692458e.yaml
  - ../build/floorplans/he_34112309.yaml
  - ../build/floorplans/he_68a29567.yaml
  - ../build/floorplans/he_9179523a.yaml
  - ../build/floorplans/he_ea1b2b09.yaml
  - ../build/floorplans/he_1605d751.yaml
  - ../build/floorplans/he_e4f49a18.yaml
  - ../build/floorplans/he_2f4c7e91.yaml
  - ../build/floorplans/he_1ee1491a.yaml
  - ../build/floorplans/he_c39479aa.yaml
  - ../build/floorplans/he_9f3a3b49.yaml
  - ../build/floorplans/he_854a08a4.yaml
  - ../build/floorplans/he_06a0e96d.yaml
  - ../build/floorplans/he_c9e513fa.yaml
  - ../build/floorplans/he_3cfee30b.yaml
  - ../build/floorplans/he_985ab986.yaml
  - ../build/floorplans/he_9acd13c0.yaml
  - ../build/floorplans/he_807255ea.yaml
  - ../build/floorplans/he_4debe413.yaml
  - ../build/floorplans/he_61b1d655.yaml
  - ../build/floorplans/he_cd2b548a.yaml
  - ../build/floorplans/he_4244ce90.yaml
  - ../build/floorplans/he_de4dbed7.yaml
  - ../build/floorplans/he_60be0f23.yaml
  - ../build/floorplans/he_b7e31389.yaml
  - ../build/floorplans/he_afa1539b.yaml
  - ../build/floorplans/he_e4de1d1a.yaml
  - ../build/floorplans/he_616b8b90.yaml
  - ../build/floorplans/he_54e1491a.yaml
  - ../build/floorplans/he_4fe59c03.yaml
  - ../build/floorplans/he_e34451ea.yaml
  - ../build/floorplans/he_8ab95392.yaml
  - ../build/floorplans/he_7bc43487.yaml
  - ../build/floorplans/he_448e9d32.yaml
  - ../build/floorplans/he_604846b5.yaml
  - ../build/floorplans/he_7d782cd8.yaml
  - ../build/floorplans/he_98740d07.yaml
  - ../build/floorplans/he_690efad6.yaml
  - ../build/floorplans/he_20ec9ec7.yaml
  - ../build/floorplans/he_4e7034e3.yaml
  - ../build/floorplans/he_b483e3de.yaml
  - ../build/floorplans/he_e81c3a06.yaml
  - ../build/floorplans/he_5d141b82.yaml
  - ../build/floorplans/he_2b2708ca.yaml
  - ../build/floorplans/he_15ded3a1.yaml
  - ../build/floorplans/he_6815f907.yaml
  - ../build/floorplans/he_caeb961c.yaml
  - ../build/floorplans/he_bedbbcf6.yaml
  - ../build/floorplans/he_9ce9ab50.yaml
  - ../build/floorplans/he_3f422818.yaml
  - ../build/floorplans/he_f841045c.yaml
  - ../build/floorplans/he_e3fb5a6f.yaml
strategies: [nearest, minpos, nextfrontier, coexplore, co122, burgard]
robots: [2, 3, 4, 5]
seeds: 2
params:
  fidelity: stage
  max_time: 1200
