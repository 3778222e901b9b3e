"""Places robots looked from: a frontier that stays after robots reached its viewpoint is seen.

A robot that reached a viewpoint goal saw what can be seen from there. When the frontier it
was sent to look at is still there afterwards, another visit sees no more: on a SLAM map the
small frontiers of a gap in a mapped wall, with the wall block's unseen inside behind them
(issue 21's maze), keep a team going back to the same points until ``max_time``. The memory
counts such *failed looks* per place; once a place has ``limit`` of them, every frontier whose
goal and target match it counts as seen: it is assigned to nobody and does not keep the team
from being done (:class:`coexplore.allocation.team.TeamPlanner`, steps 1, 4 and 5).

A look is judged ``settle`` seconds after the goal was reached, on the frontier data of that
tick, so the map had time to take in the scans from the viewpoint (on ROS: SLAM's update
interval, the map merge, the frontier cycle; the engine's frontiers are current: 0).

Time is passed in explicitly (seconds, any clock), as for :class:`Blacklist`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import List, Optional

import numpy as np

from coexplore.allocation.validation import check_positive

__all__ = ["LookMemory"]


@dataclass
class _Look:
    """A reached goal ``(x, y)`` that looked at ``(tx, ty)``, reached at ``at``, not judged yet."""

    x: float
    y: float
    tx: float
    ty: float
    at: float


@dataclass
class _Place:
    """The first failed look of a place, and how many failed looks it had."""

    x: float
    y: float
    tx: float
    ty: float
    failed: int = 0


class LookMemory:
    """Failed looks per place (``radius`` m around a goal and around its target).

    ``limit`` = k > 0: a place with k failed looks is seen (0: off, nothing is ever seen: the
    planner before issue 21's maze fix). ``settle`` (s >= 0): how long after reaching a goal its
    look is judged.
    """

    def __init__(self, limit: int, settle: float, radius: float) -> None:
        if isinstance(limit, bool) or not isinstance(limit, (int, np.integer)) or limit < 0:
            raise ValueError(f"look_limit must be an integer >= 0 (0: off), got {limit!r}")
        self.limit = int(limit)
        self.settle = check_positive(settle, "look_settle", allow_zero=True)
        self.radius = check_positive(radius, "blacklist_radius", allow_zero=True)
        self._pending: List[_Look] = []
        self._places: List[_Place] = []

    @property
    def seen_places(self) -> int:
        """Places with ``limit`` failed looks."""
        return sum(1 for p in self._places if self._is_seen(p))

    def reached(self, goal_xy, target_xy: Optional[np.ndarray], now: float) -> None:
        """A robot reached ``goal_xy`` (m) at ``now``, looking at ``target_xy`` (``None``: the
        goal itself, a frontier cell goal)."""
        if self.limit <= 0:
            return
        target = goal_xy if target_xy is None else target_xy
        values = [float(goal_xy[0]), float(goal_xy[1]), float(target[0]), float(target[1])]
        if not all(math.isfinite(v) for v in values):
            raise ValueError(f"a reached goal must be finite, got {goal_xy!r} -> {target_xy!r}")
        self._pending.append(_Look(*values, float(now)))

    def judge(self, goals: np.ndarray, targets: Optional[np.ndarray], now: float) -> List[_Place]:
        """Judge the looks reached at least ``settle`` s before ``now`` on this tick's frontiers
        (``goals`` and ``targets`` (M, 2) m; ``targets`` ``None``: the goals): a look whose
        place a frontier still matches failed. Returns the places that became seen."""
        due = [look for look in self._pending if now - look.at >= self.settle]
        if not due:
            return []
        self._pending = [look for look in self._pending if now - look.at < self.settle]
        goals, targets = self._columns(goals, targets)
        newly: List[_Place] = []
        for look in due:
            if not self._matches(look, goals, targets).any():
                continue   # the frontier went: the look saw it
            place = self._place_of(look)
            place.failed += 1
            if place.failed == self.limit:
                newly.append(place)
        return newly

    def seen_mask(self, goals: np.ndarray, targets: Optional[np.ndarray]) -> np.ndarray:
        """(M,) bool: the frontiers (``goals``, ``targets``) that match a seen place."""
        goals, targets = self._columns(goals, targets)
        mask = np.zeros(goals.shape[0], dtype=bool)
        for place in self._places:
            if self._is_seen(place):
                mask |= self._matches(place, goals, targets)
        return mask

    def merge(self, other: "LookMemory") -> None:
        """Take in what ``other`` knows (teammates meet): its looks not judged yet, and each of
        its places' failed looks where it has more of them than this memory."""
        mine = {(p.x, p.y, p.tx, p.ty, p.at) for p in self._pending}
        self._pending.extend(_Look(**vars(p)) for p in other._pending
                             if (p.x, p.y, p.tx, p.ty, p.at) not in mine)
        for theirs in other._places:
            place = self._place_of(theirs)
            place.failed = max(place.failed, theirs.failed)

    # -- helpers -----------------------------------------------------------------------------------
    def _is_seen(self, place: _Place) -> bool:
        return 0 < self.limit <= place.failed

    def _place_of(self, point) -> _Place:
        for place in self._places:
            if math.hypot(place.x - point.x, place.y - point.y) <= self.radius and \
                    math.hypot(place.tx - point.tx, place.ty - point.ty) <= self.radius:
                return place
        self._places.append(_Place(point.x, point.y, point.tx, point.ty))
        return self._places[-1]

    def _matches(self, point, goals: np.ndarray, targets: np.ndarray) -> np.ndarray:
        return (np.hypot(goals[:, 0] - point.x, goals[:, 1] - point.y) <= self.radius) & \
            (np.hypot(targets[:, 0] - point.tx, targets[:, 1] - point.ty) <= self.radius)

    @staticmethod
    def _columns(goals: np.ndarray, targets: Optional[np.ndarray]):
        goals = np.asarray(goals, dtype=np.float64).reshape(-1, 2)
        targets = goals if targets is None else np.asarray(targets, dtype=np.float64).reshape(-1, 2)
        return goals, targets
