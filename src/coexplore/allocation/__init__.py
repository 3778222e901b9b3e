"""Frontier allocation: ranks, cost matrices, assignment methods and strategies (no rospy).

>>> import numpy as np
>>> from coexplore.allocation import get_strategy, strategy_names, cost_matrix
>>> strategy = get_strategy("coexplore")
>>> goals = strategy.assign(D, sizes, rng=np.random.default_rng(0))   # (N,) int, -1 = none

Strategies (``strategy_names()``): coexplore, co122, co122_repo, nearest, minpos, nextfrontier,
burgard, greedy; plus dict specs and YAML files (see :mod:`coexplore.allocation.spec`).
:class:`TeamPlanner` (:mod:`coexplore.allocation.team`) runs whole planning ticks around a
strategy: blacklist, progress, done rule, goals; the engine and allocator_node drive it.
Formulas and sources: ``docs/strategies.md``.
"""
from coexplore.allocation.assignment import (NO_FRONTIER, greedy_assignment,
                                             hungarian_assignment, independent_assignment,
                                             random_fallback)
from coexplore.allocation.baselines import (BurgardStrategy, MinPosStrategy, NearestStrategy,
                                            NextFrontierStrategy)
from coexplore.allocation.cost import (cost_matrix, normalise_by_max, normalise_distances,
                                       unreachable_cost)
from coexplore.allocation.ranks import robot_ranks, size_rank_matrix, size_ranks
from coexplore.allocation.registry import register_strategy, strategy_names
from coexplore.allocation.spec import get_strategy, load_strategy_file, strategy_from_spec
from coexplore.allocation.strategy import Strategy
from coexplore.allocation.team import (MIN_GAIN_M2, SHARED_RULES, Decision, FrontierSet,
                                       GoalEvent, GoalOutcome, PlannerRules, RobotObservation,
                                       TeamPlanner, TeamPort)
from coexplore.allocation.weighted import WeightedCostStrategy

__all__ = [
    "NO_FRONTIER", "Strategy", "WeightedCostStrategy", "NearestStrategy", "MinPosStrategy",
    "NextFrontierStrategy", "BurgardStrategy", "cost_matrix", "normalise_by_max",
    "normalise_distances", "unreachable_cost", "robot_ranks", "size_ranks", "size_rank_matrix",
    "hungarian_assignment", "greedy_assignment", "independent_assignment", "random_fallback",
    "get_strategy", "register_strategy", "strategy_names", "strategy_from_spec",
    "load_strategy_file", "TeamPlanner", "TeamPort", "PlannerRules", "RobotObservation",
    "GoalEvent", "GoalOutcome", "FrontierSet", "Decision", "SHARED_RULES", "MIN_GAIN_M2",
]
