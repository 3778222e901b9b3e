# coexplore_tuned: the best point of a coexplore tune search (issue 25; docs/tuning.md).
# Reproduce: coexplore tune --family combined --split bench/splits.yaml --worlds-dir build/floorplans --robots 2,3,4,5 --seeds 0 --trials 14 --seed 0 --rungs 3 --startup-trials 6 --db results/tune.sqlite --out docs/results/tuned/combined --write-strategy config/strategies/coexplore_tuned.yaml --workers 2
# Its record (budget, trials, train / validation scores): search.yaml of --out.
name: coexplore_tuned
weights:
  size: 0.05
  rank: 0.05
  dist: 1.0
  gain: 1.35
  spread: 2.0
assignment: hungarian
switch_cost: 0.0
description: 'tuned combined family (coexplore tune, trial 6): validation score 1.0173 (T / T_ref)'
