"""Detects robots that stopped getting closer to their goal (``~progress_timeout``)."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Dict, Hashable

import numpy as np

from coexplore.allocation.validation import check_positive

#: A robot counts as getting closer when its distance to the goal shrinks by more than this (m).
DEFAULT_MIN_IMPROVEMENT_M = 0.05


@dataclass
class _Track:
    best_distance: float
    since: float


class ProgressMonitor:
    """Per robot: the smallest distance to its current goal so far and when it was reached.

    :meth:`update` reports a stall once ``timeout`` seconds pass without the distance dropping
    more than ``min_improvement`` below its best. ``timeout <= 0`` disables the check.
    """

    def __init__(self, timeout: float,
                 min_improvement: float = DEFAULT_MIN_IMPROVEMENT_M) -> None:
        self.timeout = float(timeout)
        self.min_improvement = check_positive(min_improvement, "min_improvement", allow_zero=True)
        self._tracks: Dict[Hashable, _Track] = {}

    def start(self, robot: Hashable, distance: float, now: float) -> None:
        """A new goal was sent to ``robot``, currently ``distance`` away."""
        self._tracks[robot] = _Track(float(distance), float(now))

    def clear(self, robot: Hashable) -> None:
        """``robot`` has no goal any more (or is not observed)."""
        self._tracks.pop(robot, None)

    def tracking(self, robot: Hashable) -> bool:
        """Whether ``robot`` has a goal being watched."""
        return robot in self._tracks

    def update(self, robot: Hashable, distance: float, now: float) -> bool:
        """Record the robot's current distance to its goal; ``True`` when it has stalled."""
        track = self._tracks.get(robot)
        if track is None:
            self.start(robot, distance, now)
            return False
        if distance < track.best_distance - self.min_improvement:
            track.best_distance = float(distance)
            track.since = float(now)
            return False
        return self.timeout > 0 and now - track.since > self.timeout


def progress_distance(robot_xy: np.ndarray, goal_xy: np.ndarray, frontier_xy: np.ndarray,
                      path_distances: np.ndarray, match_radius: float) -> float:
    """The distance the progress check watches for a robot heading to ``goal_xy``.

    The wavefront path distance to the frontier whose goal lies nearest ``goal_xy`` (within
    ``match_radius``), when the robot reaches it; else the straight line. A straight line alone
    grows while a robot follows a detour around a wall (mazes), which would blacklist a goal the
    robot is in fact approaching.

    ``frontier_xy`` (M, 2) frontier goals, ``path_distances`` (M,) the robot's row of D (m).
    """
    straight = float(np.hypot(*(np.asarray(robot_xy, dtype=float) - goal_xy)))
    if frontier_xy.shape[0] == 0:
        return straight
    offsets = np.hypot(frontier_xy[:, 0] - goal_xy[0], frontier_xy[:, 1] - goal_xy[1])
    j = int(np.argmin(offsets))
    if offsets[j] <= match_radius and np.isfinite(path_distances[j]):
        return float(path_distances[j])
    return straight
