"""Detects robots that stopped getting closer to their goal (``~progress_timeout``)."""
from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field
from typing import Dict, Hashable, List, Optional, Tuple

import numpy as np

from coexplore.allocation.validation import check_positive

#: A robot counts as getting closer when its distance to the goal shrinks by more than this (m).
DEFAULT_MIN_IMPROVEMENT_M = 0.05
#: Earlier goals of a streak remembered for :meth:`ProgressMonitor.watch` (the oldest go first).
MAX_REMEMBERED_GOALS = 32


@dataclass
class _Track:
    best_distance: float
    since: float
    goal: Optional[Tuple[float, float]] = None
    #: (x, y, best distance) of the streak's earlier goals
    earlier: List[Tuple[float, float, float]] = field(default_factory=list)


class ProgressMonitor:
    """Per robot: the smallest distance to its current goal so far and when it was reached.

    :meth:`update` reports a stall once ``timeout`` seconds pass without the distance dropping
    more than ``min_improvement`` below its best. ``timeout <= 0`` disables the check.

    :meth:`watch` also follows a robot across goal changes (a *streak*, until :meth:`clear`):
    the clock keeps running when the goal changes, a goal the robot had before in the streak
    (within ``match_radius``) is judged against its best distance then, and only a new goal gets
    a fresh baseline. A robot sent back and forth between goals it never gets closer to than
    before is therefore reported, whatever its goals.
    """

    def __init__(self, timeout: float,
                 min_improvement: float = DEFAULT_MIN_IMPROVEMENT_M,
                 match_radius: float = 0.5) -> None:
        self.timeout = float(timeout)
        self.min_improvement = check_positive(min_improvement, "min_improvement", allow_zero=True)
        self.match_radius = check_positive(match_radius, "match_radius", allow_zero=True)
        self._tracks: Dict[Hashable, _Track] = {}

    def start(self, robot: Hashable, distance: float, now: float) -> None:
        """A new goal was sent to ``robot``, currently ``distance`` away."""
        self._tracks[robot] = _Track(float(distance), float(now))

    def adopt(self, other: "ProgressMonitor", robot: Hashable) -> None:
        """Take ``robot``'s watch from ``other`` (or none, if ``other`` watches it not)."""
        track = other._tracks.get(robot)
        if track is None:
            self._tracks.pop(robot, None)
        else:
            self._tracks[robot] = copy.deepcopy(track)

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

    def restart_clock(self, robot: Hashable, now: float) -> None:
        """The robot has no goal for now: its streak (if any) is kept, its clock restarts."""
        track = self._tracks.get(robot)
        if track is not None:
            track.since = float(now)

    def watch(self, robot: Hashable, goal_xy, distance: float, now: float) -> bool:
        """Record the robot's ``distance`` to its goal ``goal_xy``; ``True`` when it has stalled
        (see the class docstring). Starts a streak when the robot has none."""
        goal = (float(goal_xy[0]), float(goal_xy[1]))
        track = self._tracks.get(robot)
        if track is None:
            self._tracks[robot] = _Track(float(distance), float(now), goal)
            return False
        if track.goal is not None and \
                math.hypot(goal[0] - track.goal[0], goal[1] - track.goal[1]) > self.match_radius:
            track.earlier.append((track.goal[0], track.goal[1], track.best_distance))
            del track.earlier[:-MAX_REMEMBERED_GOALS]
            before = [best for x, y, best in track.earlier
                      if math.hypot(goal[0] - x, goal[1] - y) <= self.match_radius]
            track.goal = goal
            if not before:
                track.best_distance = float(distance)   # a new goal: judged from the next watch
                return False
            track.best_distance = min(before)
        return self.update(robot, distance, now)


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
