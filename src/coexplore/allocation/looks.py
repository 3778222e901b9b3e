"""Places robots looked from: a frontier that stays after robots reached its viewpoint is seen.

A robot that reached a viewpoint goal saw what can be seen from there. When the frontier it
was sent to look at is still there afterwards, another visit sees no more: on a SLAM map the
small frontiers of a gap in a mapped wall, with the wall block's unseen inside behind them
(issue 21's maze), keep a team going back to the same points until ``max_time``. The memory
counts such *failed looks* per place; once a place has ``limit`` of them, every frontier whose
goal and target match it, and which did not grow beyond ``LOOK_GROWTH`` times the largest
frontier seen failing there, counts as seen: it is assigned to nobody and does not keep the team
from being done (:class:`coexplore.allocation.team.TeamPlanner`, steps 1, 4 and 5). A frontier
that grew (a door opened, a teammate that hid it moved) is open again.

A look is judged on the first frontier data at least ``settle`` seconds younger than the
arrival, so the map had time to take in the scans from the viewpoint (on ROS: SLAM's update
interval, the map merge; the engine's frontiers are current: 0).

Time is passed in explicitly (seconds, any clock), as for :class:`Blacklist`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import List, Optional, Set, Tuple

import numpy as np

from coexplore.allocation.validation import check_positive

__all__ = ["LookMemory", "LookPlace", "Look", "LOOK_GROWTH"]

#: A frontier matching a seen place is seen only while it has at most this many times the cells
#: of the largest frontier that matched the place at a failed look (SLAM maps redraw a frontier
#: a few cells larger or smaller from map to map; a door that opens adds many).
LOOK_GROWTH = 1.5

Point = Tuple[float, float]


@dataclass
class Look:
    """A reached goal ``(x, y)`` that looked at ``(tx, ty)``, reached at ``at``."""

    x: float
    y: float
    tx: float
    ty: float
    at: float

    @property
    def key(self) -> Tuple[float, float, float, float, float]:
        return (self.x, self.y, self.tx, self.ty, self.at)


@dataclass
class LookPlace:
    """Where looks failed: the first failed look's goal and target, how many failed there, and
    the largest frontier (cells) that matched the place at a failed look."""

    x: float
    y: float
    tx: float
    ty: float
    failed: int = 0
    size: float = 0.0


class LookMemory:
    """Failed looks per place (``radius`` m around a goal and around its target).

    ``limit`` = k > 0: a place with k failed looks is seen (0: off, nothing is ever seen: the
    planner before issue 21's maze fix). ``settle`` (s >= 0): how much younger than the arrival
    the frontier data that judge a look must be.
    """

    def __init__(self, limit: int, settle: float, radius: float) -> None:
        if isinstance(limit, bool) or not isinstance(limit, (int, np.integer)) or limit < 0:
            raise ValueError(f"parameter 'look_limit' must be an integer >= 0 (0: off), got "
                             f"{limit!r}")
        self.limit = int(limit)
        self.settle = check_positive(settle, "look_settle", allow_zero=True)
        self.radius = check_positive(radius, "blacklist_radius", allow_zero=True)
        self._pending: List[Look] = []
        self._judged: Set[Tuple[float, float, float, float, float]] = set()
        self._places: List[LookPlace] = []

    @property
    def places(self) -> List[LookPlace]:
        """Every place with a failed look (copies)."""
        return [LookPlace(**vars(p)) for p in self._places]

    @property
    def seen_places(self) -> int:
        """Places with ``limit`` failed looks."""
        return sum(1 for p in self._places if self._is_seen(p))

    def reached(self, goal_xy: Point, target_xy: Optional[Point], now: float) -> Optional[Look]:
        """A robot reached ``goal_xy`` (m) at ``now``, looking at ``target_xy`` (``None``: the
        goal itself, a frontier cell goal). Returns the look to be judged (``None``: off)."""
        if self.limit <= 0:
            return None
        target = goal_xy if target_xy is None else target_xy
        values = [float(goal_xy[0]), float(goal_xy[1]), float(target[0]), float(target[1])]
        if not all(math.isfinite(v) for v in values):
            raise ValueError(f"a reached goal must be finite, got {goal_xy!r} -> {target_xy!r}")
        look = Look(*values, float(now))
        self._pending.append(look)
        return look

    def renew(self, look: Optional[Look], now: float) -> bool:
        """The robot of ``look`` got closer to its point in the same visit (the push of a reached
        viewpoint): its look is judged from ``now`` on instead. ``False`` when ``look`` was
        already judged (or is not this memory's): the visit's look stands as judged."""
        for pending in self._pending:
            if pending is look:
                pending.at = float(now)
                return True
        return False

    def judge(self, goals: np.ndarray, targets: Optional[np.ndarray], sizes: np.ndarray,
              stamp: float) -> List[LookPlace]:
        """Judge the looks reached at least ``settle`` s before ``stamp`` (the time of the
        frontier data ``goals`` and ``targets`` (M, 2) m, ``targets`` ``None``: the goals, and
        ``sizes`` (M,) cells): a look whose place a frontier still matches failed. Returns the
        places that became seen (copies)."""
        due = [look for look in self._pending if stamp - look.at >= self.settle]
        if not due:
            return []
        self._pending = [look for look in self._pending if stamp - look.at < self.settle]
        goals, targets = self._columns(goals, targets)
        sizes = np.asarray(sizes, dtype=np.float64).reshape(-1)
        newly: List[LookPlace] = []
        for look in due:
            self._judged.add(look.key)
            matching = self._matches(look, goals, targets)
            if not matching.any():
                continue   # the frontier went: the look saw it
            place = self._place_of(look)
            place.failed += 1
            place.size = max(place.size, float(sizes[matching].max()))
            if place.failed == self.limit:
                newly.append(LookPlace(**vars(place)))
        return newly

    def seen_mask(self, goals: np.ndarray, targets: Optional[np.ndarray],
                  sizes: np.ndarray) -> np.ndarray:
        """(M,) bool: the frontiers (``goals``, ``targets``, ``sizes``) that match a seen place
        and did not grow beyond ``LOOK_GROWTH`` times its largest failed frontier."""
        goals, targets = self._columns(goals, targets)
        sizes = np.asarray(sizes, dtype=np.float64).reshape(-1)
        mask = np.zeros(goals.shape[0], dtype=bool)
        for place in self._places:
            if self._is_seen(place):
                mask |= self._matches(place, goals, targets) & (sizes <= LOOK_GROWTH * place.size)
        return mask

    def merge(self, other: "LookMemory") -> None:
        """Take in what ``other`` knows (teammates meet): its looks that neither memory judged
        yet, and each of its places' failed looks and size where it has more than this one."""
        self._judged |= other._judged
        self._pending = [look for look in self._pending if look.key not in self._judged]
        mine = {look.key for look in self._pending}
        self._pending.extend(Look(**vars(look)) for look in other._pending
                             if look.key not in mine and look.key not in self._judged)
        for theirs in other._places:
            place = self._place_of(theirs)
            place.failed = max(place.failed, theirs.failed)
            place.size = max(place.size, theirs.size)

    # -- helpers -----------------------------------------------------------------------------------
    def _is_seen(self, place: LookPlace) -> bool:
        return 0 < self.limit <= place.failed

    def _place_of(self, point) -> LookPlace:
        """The place within ``radius`` of ``point`` (a Look or a LookPlace), a new one if none."""
        for place in self._places:
            if math.hypot(place.x - point.x, place.y - point.y) <= self.radius and \
                    math.hypot(place.tx - point.tx, place.ty - point.ty) <= self.radius:
                return place
        self._places.append(LookPlace(point.x, point.y, point.tx, point.ty))
        return self._places[-1]

    def _matches(self, point, goals: np.ndarray, targets: np.ndarray) -> np.ndarray:
        """(M,) bool: goals within ``radius`` of the point's goal and targets of its target."""
        return (np.hypot(goals[:, 0] - point.x, goals[:, 1] - point.y) <= self.radius) & \
            (np.hypot(targets[:, 0] - point.tx, targets[:, 1] - point.ty) <= self.radius)

    @staticmethod
    def _columns(goals: np.ndarray,
                 targets: Optional[np.ndarray]) -> Tuple[np.ndarray, np.ndarray]:
        goals = np.asarray(goals, dtype=np.float64).reshape(-1, 2)
        targets = goals if targets is None else np.asarray(targets, dtype=np.float64).reshape(-1, 2)
        return goals, targets
