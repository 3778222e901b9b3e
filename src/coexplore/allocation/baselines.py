"""Baselines of the paper's evaluation: nearest, MinPos, nextFrontier and Burgard et al.

Formulas are in each class's docstring and in ``docs/strategies.md``. Distances are normalised by
their largest finite entry, so any distance unit works; Burgard's sensor range is in metres and
therefore needs ``frontier_xy`` in metres.
"""
from __future__ import annotations

from typing import Any, Dict

import numpy as np

from coexplore.allocation.assignment import (NO_FRONTIER, hungarian_assignment,
                                             independent_assignment, lexicographic_assignment,
                                             random_fallback)
from coexplore.allocation.cost import (gain_term, nearest_other_robot_distance,  # noqa: F401
                                       normalise_distances, spread_term)
from coexplore.allocation.ranks import robot_ranks
from coexplore.allocation.strategy import Strategy
from coexplore.allocation.validation import check_positive, check_weight

#: Default lidar range of the simulator (coexplore.sim.params) (metres): Burgard's visibility discount radius.
DEFAULT_SENSOR_RANGE_M = 10.6


class NearestStrategy(Strategy):
    """Nearest frontier (Yamauchi 1998/1999): each robot independently takes
    ``argmin_j D[i, j]``; ties go to the lower frontier index. Robots may share a frontier."""

    name = "nearest"

    def _assign(self, D, S, rng, robot_xy, frontier_xy):
        return independent_assignment(D, np.isfinite(D))

    def to_spec(self) -> Dict[str, Any]:
        return self.with_own_rules({"name": self.name, "base": "nearest", "params": {}})


class MinPosStrategy(Strategy):
    """MinPos (Bautin, Simonin & Charpillet 2012): each robot independently takes the frontier
    where its rank ``Ra[i, j]`` (number of robots strictly closer to frontier j) is lowest; ties
    are broken by smaller ``D[i, j]``, then by the lower frontier index."""

    name = "minpos"

    def _assign(self, D, S, rng, robot_xy, frontier_xy):
        return lexicographic_assignment(robot_ranks(D).astype(np.float64), D, np.isfinite(D))

    def to_spec(self) -> Dict[str, Any]:
        return self.with_own_rules({"name": self.name, "base": "minpos", "params": {}})


class NextFrontierStrategy(Strategy):
    """nextFrontier (Colares & Chaimowicz 2016), adjusted as in the coExplore paper (information
    gain = frontier size; the unknown-cell weighting removed), Hungarian with mock columns::

        X[i, j] = w_dist * D[i, j]/Dmax + w_gain * (1 - S[j]/Smax)
                  + w_spread * (1 - min(C[i, j], Dmax)/Dmax)

    with ``C[i, j] = min_{k != i} D[k, j]`` the distance from frontier j to the nearest *other*
    robot (the "reverse distance" term: frontiers far from the other robots are favoured),
    ``Dmax`` the largest finite entry of D and ``Smax`` the largest size. Defaults
    ``w_dist = w_gain = w_spread = 1``.
    """

    name = "nextfrontier"

    def __init__(self, w_dist: float = 1.0, w_gain: float = 1.0, w_spread: float = 1.0) -> None:
        self.w_dist = check_weight(w_dist, "w_dist")
        self.w_gain = check_weight(w_gain, "w_gain")
        self.w_spread = check_weight(w_spread, "w_spread")
        if self.w_dist + self.w_gain + self.w_spread <= 0:
            raise ValueError("nextfrontier: at least one of w_dist, w_gain, w_spread must be > 0")

    def cost(self, D: np.ndarray, S: np.ndarray) -> np.ndarray:
        """The (N, M) cost matrix (unreachable pairs get ``inf``)."""
        reachable = np.isfinite(D)
        if not reachable.any():
            return np.full(D.shape, np.inf)
        d_max = float(D[reachable].max())
        scale = d_max if d_max > 0 else 1.0
        X = (self.w_dist * np.where(reachable, D, 0.0) / scale
             + self.w_gain * gain_term(S)[None, :]
             + self.w_spread * spread_term(D))
        return np.where(reachable, X, np.inf)

    def _assign(self, D, S, rng, robot_xy, frontier_xy):
        reachable = np.isfinite(D)
        goals = hungarian_assignment(self.cost(D, S), reachable)
        return random_fallback(goals, reachable, rng)

    def to_spec(self) -> Dict[str, Any]:
        return self.with_own_rules({"name": self.name, "base": "nextfrontier",
                                    "params": {"w_dist": self.w_dist, "w_gain": self.w_gain,
                                               "w_spread": self.w_spread}})


def overlap_probability(distance: np.ndarray, sensor_range: float) -> np.ndarray:
    """Burgard's ``P(d)``: expected share of a target's view already covered by a robot heading to
    a target ``d`` metres away; linear, 1 at ``d = 0`` and 0 from ``sensor_range`` on."""
    return np.clip(1.0 - np.asarray(distance, dtype=np.float64) / sensor_range, 0.0, 1.0)


class BurgardStrategy(Strategy):
    """Coordinated exploration (Burgard, Moors, Stachniss & Schneider 2005), Table I::

        U[j] = 1 for every frontier
        repeat until every robot that reaches a frontier has one:
            (i, j) = argmax over unassigned robots i and reachable j of U[j] - beta * D[i, j]/Dmax
            assign j to i
            U[k] -= P(|x_k - x_j|) for every frontier k   (P: overlap_probability)

    ``Dmax`` is the largest finite entry of D, ``x`` are ``frontier_xy`` (metres) and
    ``P(d) = max(0, 1 - d / sensor_range)``. A frontier's own utility drops by 1 once chosen, but
    it may still be chosen again when it stays the best (as in the original, robots may share a
    target). Ties: lowest robot index, then lowest frontier index. Defaults ``beta = 1``,
    ``sensor_range = 10.6 m``.
    """

    name = "burgard"
    needs_frontier_xy = True

    def __init__(self, beta: float = 1.0, sensor_range: float = DEFAULT_SENSOR_RANGE_M) -> None:
        self.beta = check_positive(beta, "beta", allow_zero=True)
        self.sensor_range = check_positive(sensor_range, "sensor_range")

    def _assign(self, D, S, rng, robot_xy, frontier_xy):
        n, m = D.shape
        reachable = np.isfinite(D)
        # -beta * V with -inf for unreachable pairs; each round adds the current utilities.
        travel = np.where(reachable, -self.beta * normalise_distances(D), -np.inf)
        utility = np.ones(m)
        goals = np.full(n, NO_FRONTIER, dtype=np.int64)
        pending = list(np.flatnonzero(reachable.any(axis=1)))  # ascending robot indices
        while pending:
            score = travel[pending] + utility
            row, j = np.unravel_index(int(np.argmax(score)), score.shape)
            goals[pending.pop(row)] = j
            gap = np.hypot(frontier_xy[:, 0] - frontier_xy[j, 0],
                           frontier_xy[:, 1] - frontier_xy[j, 1])
            utility -= overlap_probability(gap, self.sensor_range)
        return goals

    def to_spec(self) -> Dict[str, Any]:
        return self.with_own_rules({"name": self.name, "base": "burgard",
                                    "params": {"beta": self.beta,
                                               "sensor_range": self.sensor_range}})
