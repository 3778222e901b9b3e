"""Weighted-rank strategies: coExplore, co122, co122_repo, greedy and user-defined specs.

Cost (docs/strategies.md, paper Alg. 1 lines 3-18)::

    X = w_size * Rs/max(Rs) + w_rank * Ra/max(Ra) + w_dist * D/max_finite(D)
        [+ w_gain * (1 - S/Smax) + w_spread * (1 - min(C, Dmax)/Dmax)]

(the bracket: nextFrontier's gain and spread terms, 0 unless a spec weights them; issue 25)

assigned by the Hungarian method with mock columns (Alg. 1 lines 19-27), by greedy iterative
assignment, or independently per robot.
"""
from __future__ import annotations

from typing import Any, Callable, Dict, Optional

import numpy as np

from coexplore.allocation.assignment import (greedy_assignment, hungarian_assignment,
                                             independent_assignment, random_fallback)
from coexplore.allocation.cost import weighted_cost
from coexplore.allocation.strategy import Strategy
from coexplore.allocation.validation import check_weight

#: Assignment methods a weighted strategy may use.
ASSIGNMENTS: Dict[str, Callable[[np.ndarray, np.ndarray], np.ndarray]] = {
    "hungarian": hungarian_assignment,
    "greedy": greedy_assignment,
    "independent": independent_assignment,
}
#: Distance measures a weighted strategy may use.
DISTANCES = ("wavefront", "euclidean")
#: Names of the weights in a spec's ``weights`` mapping.
WEIGHT_NAMES = ("size", "rank", "dist", "gain", "spread")
#: Weights a spec records only when they are > 0 (coExplore's own specs never had them).
OPTIONAL_WEIGHTS = ("gain", "spread")


def euclidean_distances(robot_xy: np.ndarray, frontier_xy: np.ndarray,
                        reachable: np.ndarray) -> np.ndarray:
    """Straight-line robot-to-frontier distances; pairs unreachable on the map stay ``inf``."""
    diff = robot_xy[:, None, :] - frontier_xy[None, :, :]
    E = np.hypot(diff[..., 0], diff[..., 1])
    return np.where(reachable, E, np.inf)


class WeightedCostStrategy(Strategy):
    """``X = w_size*Rs + w_rank*Ra + w_dist*D`` (each normalised by its maximum), optionally
    ``+ w_gain*(1 - S/Smax) + w_spread*(1 - min(C, Dmax)/Dmax)`` (nextFrontier's terms, see
    :class:`coexplore.allocation.baselines.NextFrontierStrategy`), then assignment.

    Source: Scheler & Dietrich, *coExplore*, Alg. 1. With ``assignment="hungarian"`` robots that
    land on a mock column (robots outnumber frontiers) or on a frontier they cannot reach go to a
    random frontier they can reach (seeded). ``distance="euclidean"`` replaces D by straight-line
    distances between ``robot_xy`` and ``frontier_xy`` (reachability still comes from D).
    """

    def __init__(self, name: str, w_size: float = 1.0, w_rank: float = 1.0, w_dist: float = 1.0,
                 assignment: str = "hungarian", distance: str = "wavefront",
                 description: str = "", w_gain: float = 0.0, w_spread: float = 0.0) -> None:
        if not isinstance(name, str) or not name.strip():
            raise ValueError(f"strategy name must be a non-empty string, got {name!r}")
        self.name = name
        self.w_size = check_weight(w_size, "size")
        self.w_rank = check_weight(w_rank, "rank")
        self.w_dist = check_weight(w_dist, "dist")
        self.w_gain = check_weight(w_gain, "gain")
        self.w_spread = check_weight(w_spread, "spread")
        if self.w_size + self.w_rank + self.w_dist + self.w_gain + self.w_spread <= 0:
            raise ValueError(f"strategy {name!r}: at least one of the weights "
                             f"{', '.join(WEIGHT_NAMES)} must be > 0")
        if assignment not in ASSIGNMENTS:
            raise ValueError(f"strategy {name!r}: unknown assignment {assignment!r}; "
                             f"valid: {', '.join(ASSIGNMENTS)}")
        if distance not in DISTANCES:
            raise ValueError(f"strategy {name!r}: unknown distance {distance!r}; "
                             f"valid: {', '.join(DISTANCES)}")
        self.assignment = assignment
        self.distance = distance
        self.description = description
        self.needs_robot_xy = self.needs_frontier_xy = distance == "euclidean"

    def cost(self, D: np.ndarray, S: np.ndarray, robot_xy: Optional[np.ndarray] = None,
             frontier_xy: Optional[np.ndarray] = None) -> np.ndarray:
        """The (N, M) cost matrix X this strategy assigns on (validated inputs)."""
        if self.distance == "euclidean":
            D = euclidean_distances(robot_xy, frontier_xy, np.isfinite(D))
        return weighted_cost(D, S, self.w_size, self.w_rank, self.w_dist, self.w_gain,
                             self.w_spread)

    def _assign(self, D, S, rng, robot_xy, frontier_xy):
        reachable = np.isfinite(D)
        X = self.cost(D, S, robot_xy, frontier_xy)
        goals = ASSIGNMENTS[self.assignment](X, reachable)
        return random_fallback(goals, reachable, rng)

    def to_spec(self) -> Dict[str, Any]:
        weights = {"size": self.w_size, "rank": self.w_rank, "dist": self.w_dist}
        weights.update({k: w for k, w in (("gain", self.w_gain), ("spread", self.w_spread))
                        if w > 0})
        spec: Dict[str, Any] = {
            "name": self.name,
            "weights": weights,
            "assignment": self.assignment,
            "distance": self.distance,
        }
        if self.description:
            spec["description"] = self.description
        return self.with_own_rules(spec)


def coexplore() -> WeightedCostStrategy:
    """coExplore: ``X = Rs + Ra + D``, Hungarian (Scheler & Dietrich, Alg. 1 line 18)."""
    return WeightedCostStrategy("coexplore", 1, 1, 1, "hungarian",
                                description="Rs + Ra + D, Hungarian (paper Alg. 1)")


def co122() -> WeightedCostStrategy:
    """co122 as printed in the paper: ``X = 2*Rs + Ra + 2*D``, Hungarian (Alg. 1 line 18, blue)."""
    return WeightedCostStrategy("co122", 2, 1, 2, "hungarian",
                                description="2 Rs + Ra + 2 D, Hungarian (paper Alg. 1, blue)")


def co122_repo() -> WeightedCostStrategy:
    """co122 as weighted in the authors' public code: ``X = Rs + 2*Ra + 2*D``, Hungarian."""
    return WeightedCostStrategy("co122_repo", 1, 2, 2, "hungarian",
                                description="Rs + 2 Ra + 2 D, Hungarian (authors' code)")


def greedy() -> WeightedCostStrategy:
    """Greedy iterative assignment (Faigl et al.) under the coExplore cost ``Rs + Ra + D``:
    robots in index order take their cheapest frontier not yet taken."""
    return WeightedCostStrategy("greedy", 1, 1, 1, "greedy",
                                description="Rs + Ra + D, robots in turn take their cheapest "
                                            "remaining frontier (Faigl et al.)")
