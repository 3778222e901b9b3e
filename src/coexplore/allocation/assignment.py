"""Assignment methods over a cost matrix: Hungarian with mock columns, greedy, independent.

Every function takes the (N, M) cost ``X`` and the (N, M) boolean ``reachable`` mask and returns an
(N,) ``int64`` array of frontier indices, ``-1`` where a robot got no real frontier. They never
return an unreachable pair. :func:`random_fallback` then sends robots left at ``-1`` to a random
frontier they can reach (Alg. 1 lines 21-27); robots that reach nothing stay ``-1``.
"""
from __future__ import annotations

import numpy as np
from scipy.optimize import linear_sum_assignment

from coexplore.allocation.cost import unreachable_cost

NO_FRONTIER = -1


def pad_with_mock_columns(cost: np.ndarray, mock_value: float) -> np.ndarray:
    """Append ``N - M`` columns of ``mock_value`` when robots outnumber frontiers (Alg. 1 l. 19)."""
    n, m = cost.shape
    if n <= m:
        return cost
    return np.hstack([cost, np.full((n, n - m), mock_value, dtype=np.float64)])


def hungarian_assignment(cost: np.ndarray, reachable: np.ndarray) -> np.ndarray:
    """Minimum-total-cost one-to-one assignment (scipy ``linear_sum_assignment``).

    Robots that reach no frontier are left out. Unreachable pairs and the mock columns get a cost
    above any sum of reachable costs, so the optimum uses as few of them as possible; robots that
    end up on a mock column or on an unreachable frontier get ``-1`` (for :func:`random_fallback`).
    """
    cost = np.asarray(cost, dtype=np.float64)
    n, m = cost.shape
    goals = np.full(n, NO_FRONTIER, dtype=np.int64)
    active = np.flatnonzero(reachable.any(axis=1)) if m else np.empty(0, dtype=np.int64)
    if active.size == 0:
        return goals
    sub_cost = cost[active]
    sub_reach = reachable[active]
    finite_costs = sub_cost[sub_reach]
    # A common shift keeps the optimum (every row is assigned exactly once) and makes costs >= 0,
    # which the penalty bound of unreachable_cost relies on.
    shifted = sub_cost - finite_costs.min()
    penalty = unreachable_cost(active.size, float(finite_costs.max() - finite_costs.min()))
    shifted = np.where(sub_reach, shifted, penalty)
    padded = pad_with_mock_columns(shifted, penalty)
    rows, cols = linear_sum_assignment(padded)
    for row, col in zip(rows, cols):
        if col < m and sub_reach[row, col]:
            goals[active[row]] = col
    return goals


def greedy_assignment(cost: np.ndarray, reachable: np.ndarray) -> np.ndarray:
    """Iterative assignment (Faigl et al. 2012): robots in index order take their cheapest
    frontier not yet taken; ties go to the lower frontier index. A robot whose reachable frontiers
    are all taken gets ``-1``."""
    cost = np.asarray(cost, dtype=np.float64)
    n, m = cost.shape
    goals = np.full(n, NO_FRONTIER, dtype=np.int64)
    taken = np.zeros(m, dtype=bool)
    for i in range(n):
        candidates = reachable[i] & ~taken
        if not candidates.any():
            continue
        j = int(np.argmin(np.where(candidates, cost[i], np.inf)))
        goals[i] = j
        taken[j] = True
    return goals


def independent_assignment(cost: np.ndarray, reachable: np.ndarray) -> np.ndarray:
    """Each robot takes its own cheapest reachable frontier, ignoring the others (several robots
    may share one); ties go to the lower frontier index."""
    cost = np.asarray(cost, dtype=np.float64)
    n, m = cost.shape
    goals = np.full(n, NO_FRONTIER, dtype=np.int64)
    if m == 0:
        return goals
    masked = np.where(reachable, cost, np.inf)
    best = np.argmin(masked, axis=1)
    has_any = reachable.any(axis=1)
    goals[has_any] = best[has_any]
    return goals


def lexicographic_assignment(primary: np.ndarray, secondary: np.ndarray,
                             reachable: np.ndarray) -> np.ndarray:
    """Each robot independently takes the reachable frontier with the smallest ``primary``,
    ties broken by smaller ``secondary``, then by the lower frontier index."""
    n, m = primary.shape
    goals = np.full(n, NO_FRONTIER, dtype=np.int64)
    if m == 0:
        return goals
    first = np.where(reachable, primary, np.inf)
    best_first = first.min(axis=1, keepdims=True)
    tied = reachable & (first == best_first)
    # argmin returns the first (lowest-index) minimum, which is the final tie-break.
    choice = np.argmin(np.where(tied, secondary, np.inf), axis=1)
    has_any = reachable.any(axis=1)
    goals[has_any] = choice[has_any]
    return goals


def random_fallback(goals: np.ndarray, reachable: np.ndarray,
                    rng: np.random.Generator) -> np.ndarray:
    """Send every robot left at ``-1`` that can reach a frontier to a uniformly random one of the
    frontiers it can reach (Alg. 1 lines 21-27), drawing from ``rng`` in robot order."""
    goals = np.array(goals, dtype=np.int64, copy=True)
    for i in np.flatnonzero(goals == NO_FRONTIER):
        candidates = np.flatnonzero(reachable[i])
        if candidates.size:
            goals[i] = candidates[int(rng.integers(candidates.size))]
    return goals
