# coexplore_tuned: the best point of a coexplore tune search (issue 25; docs/tuning.md).
# Reproduce: coexplore tune --family nextfrontier --split bench/splits.yaml --worlds-dir build/floorplans --robots 2,3,4,5 --seeds 0 --max-worlds 18 --trials 16 --seed 0 --rungs 3 --startup-trials 6 --db results/tune.sqlite --out docs/results/tuned/nextfrontier --write-strategy config/strategies/coexplore_tuned.yaml --workers 1
# Its record (budget, trials, train / validation scores): search.yaml of --out.
name: coexplore_tuned
base: nextfrontier
params:
  w_dist: 1.0
  w_gain: 0.95
  w_spread: 3.25
description: 'tuned nextfrontier family (coexplore tune, trial 10): validation score 1.0311 (T / T_ref)'
