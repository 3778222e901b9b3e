"""The one interface every allocation strategy implements."""
from __future__ import annotations

from abc import ABC, abstractmethod
from typing import Any, Dict, Optional

import numpy as np

from coexplore.allocation.assignment import NO_FRONTIER
from coexplore.allocation.validation import (RngLike, as_rng, check_distances, check_sizes,
                                             optional_positions)


class Strategy(ABC):
    """Assigns robots to frontiers.

    Subclasses implement :meth:`_assign` on validated inputs; :meth:`assign` validates, handles the
    empty cases and guarantees the contract: an ``(N,) int64`` array of frontier indices, ``-1``
    for a robot that reaches no frontier, never an unreachable (``inf``) pair.
    """

    #: Name under which the strategy is registered / reported.
    name: str = ""
    #: Whether :meth:`assign` needs ``robot_xy`` (robot positions, metres).
    needs_robot_xy: bool = False
    #: Whether :meth:`assign` needs ``frontier_xy`` (frontier goal positions, metres).
    needs_frontier_xy: bool = False
    #: m: this strategy's own hysteresis (TeamPlanner step 6: a robot pursuing a goal pays this
    #: much more for every other frontier), overriding the engine's / allocator_node's
    #: ``switch_cost``; ``None``: theirs. A spec sets it with a top-level ``switch_cost`` key
    #: (issue 25: a tuned strategy carries the hysteresis it was tuned with).
    switch_cost: Optional[float] = None

    def assign(self, distances, sizes, rng: RngLike = None, *, robot_xy=None,
               frontier_xy=None) -> np.ndarray:
        """Frontier index per robot for one planning tick.

        ``distances``: (N, M) robot-to-frontier path lengths, ``+inf`` when unreachable.
        ``sizes``: (M,) frontier sizes in cells. ``rng``: ``numpy.random.Generator`` or integer
        seed for the random choices (``None`` = seed 0). ``robot_xy`` (N, 2) and ``frontier_xy``
        (M, 2): positions in metres, required by strategies that use geometry (see
        ``needs_robot_xy`` / ``needs_frontier_xy``), ignored by the others.
        Returns an (N,) ``int64`` array; ``-1`` for robots that can reach no frontier (all of
        them when M = 0).
        """
        D = check_distances(distances)
        n, m = D.shape
        S = check_sizes(sizes, m)
        robots = optional_positions(robot_xy, n, "robot_xy")
        frontiers = optional_positions(frontier_xy, m, "frontier_xy")
        generator = as_rng(rng)
        if self.needs_robot_xy and robots is None:
            raise ValueError(f"strategy {self.name!r} needs robot_xy (robot positions, metres)")
        if self.needs_frontier_xy and frontiers is None:
            raise ValueError(f"strategy {self.name!r} needs frontier_xy (frontier positions, metres)")
        if n == 0 or m == 0:
            return np.full(n, NO_FRONTIER, dtype=np.int64)
        goals = np.asarray(self._assign(D, S, generator, robots, frontiers), dtype=np.int64)
        assigned = goals >= 0
        if goals.shape != (n,) or (goals >= m).any() or \
                not np.isfinite(D[np.flatnonzero(assigned), goals[assigned]]).all():
            raise AssertionError(f"strategy {self.name!r} broke the assignment contract: {goals}")
        return goals

    @abstractmethod
    def _assign(self, D: np.ndarray, S: np.ndarray, rng: np.random.Generator,
                robot_xy: Optional[np.ndarray], frontier_xy: Optional[np.ndarray]) -> np.ndarray:
        """Assignment on validated, non-empty inputs (N >= 1, M >= 1)."""

    @abstractmethod
    def to_spec(self) -> Dict[str, Any]:
        """A dict spec that :func:`coexplore.allocation.get_strategy` turns back into an
        equivalent strategy (recorded in run summaries)."""

    def with_own_rules(self, spec: Dict[str, Any]) -> Dict[str, Any]:
        """``spec`` plus the strategy's own planner rules (``switch_cost``) when it has them;
        every :meth:`to_spec` ends with it, so specs without them stay as they were."""
        if self.switch_cost is not None:
            spec["switch_cost"] = self.switch_cost
        return spec

    def __repr__(self) -> str:
        return f"<{type(self).__name__} {self.to_spec()}>"

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Strategy) and type(self) is type(other) and \
            self.to_spec() == other.to_spec()

    def __hash__(self) -> int:
        return hash((type(self).__name__, repr(sorted(self.to_spec().items(), key=str))))
