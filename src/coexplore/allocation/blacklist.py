"""Goals that failed (aborted, or no progress): frontiers near them are not assigned for a while.

Time is passed in explicitly (seconds, any clock: sim time in ROS, the engine's clock in-process).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Dict, Hashable, List, Mapping, Set

import numpy as np

from coexplore.allocation.validation import check_positive

#: ``for_robot`` of :meth:`Blacklist.mask` when the team's view is asked for (any robot key,
#: ``None`` included, is a robot).
TEAM: Hashable = object()


@dataclass
class _Place:
    """Where failures happened: the first failed point, and who failed there how often."""

    x: float
    y: float
    count: int = 0                     #: failures that count for the team
    robots: Set[Hashable] = field(default_factory=set)   #: distinct robots among those
    per_robot: Dict[Hashable, int] = field(default_factory=dict)   #: every failure, per robot
    team: bool = False                 #: failed by enough distinct robots: blacklisted for all
    dropped: bool = False              #: dropped for good for the team


@dataclass
class _Entry:
    x: float
    y: float
    added: float
    robot: Hashable
    place: _Place
    permanent: bool         #: for the team (its place dropped for good)
    permanent_own: bool     #: for its robot (the robot failed there ``drop_after`` times)


class Blacklist:
    """Points (x, y in metres) with the time they were added and the robot that failed there.

    A frontier goal is blacklisted while it lies within ``radius`` of an entry; entries expire
    ``timeout`` seconds after they were added (``timeout <= 0``: never).

    Dropped for good (``drop_after`` = k > 0): every blacklisting is also counted per *place* (a
    place is the first blacklisted point within ``radius`` of the new one); the k-th blacklisting
    of the same place makes its entry permanent, so a frontier that keeps failing is not recycled
    for ever. ``drop_after = 0``: entries always expire (v1).

    Whose failure (:meth:`add`'s ``robot``, ``need`` and ``counts``): an entry blacklists its
    place for its own robot at once, and for the whole team once ``need`` distinct robots failed
    there (``need = 1``, the default: every failure is the team's, as before issue 21). Only
    failures with ``counts`` make a place the team's and count towards dropping it for the team;
    a robot's own ``drop_after`` failures of a place drop it for good for that robot only.
    """

    def __init__(self, radius: float, timeout: float, drop_after: int = 0) -> None:
        self.radius = check_positive(radius, "blacklist_radius", allow_zero=True)
        if not np.isfinite(timeout):
            raise ValueError(f"blacklist_timeout must be finite (<= 0 for never), got {timeout!r}")
        if isinstance(drop_after, bool) or not isinstance(drop_after, (int, np.integer)) or \
                drop_after < 0:
            raise ValueError(f"drop_after must be an integer >= 0 (0: never), got {drop_after!r}")
        self.timeout = float(timeout)
        self.drop_after = int(drop_after)
        self._points: List[_Entry] = []
        self._places: List[_Place] = []

    def add(self, xy, now: float, robot: Hashable = None, need: int = 1,
            counts: bool = True) -> bool:
        """Blacklist the point ``xy`` from time ``now`` on, a failure of ``robot``; the place
        becomes the team's once ``need`` distinct robots failed it with ``counts``. ``True`` when
        this dropped its place for good for the team (its ``drop_after``-th counting failure, the
        place being the team's)."""
        x, y = float(xy[0]), float(xy[1])
        if not (np.isfinite(x) and np.isfinite(y)):
            raise ValueError(f"blacklist point must be finite, got {xy!r}")
        place = self._place(x, y)
        place.per_robot[robot] = place.per_robot.get(robot, 0) + 1
        if counts:
            place.count += 1
            place.robots.add(robot)
            place.team = place.team or len(place.robots) >= need
        dropping = self.drop_after > 0
        permanent = dropping and place.team and place.count >= self.drop_after
        newly_dropped = permanent and not place.dropped
        place.dropped = place.dropped or permanent
        self._points.append(_Entry(x, y, float(now), robot, place, permanent,
                                   dropping and place.per_robot[robot] >= self.drop_after))
        return newly_dropped

    def _place(self, x: float, y: float) -> _Place:
        for place in self._places:
            if math.hypot(place.x - x, place.y - y) <= self.radius:
                return place
        self._places.append(_Place(x, y))
        return self._places[-1]

    def prune(self, now: float) -> None:
        """Drop entries older than the timeout (permanent ones stay)."""
        if self.timeout > 0:
            self._points = [p for p in self._points if p.permanent or p.permanent_own or
                            now - p.added < self.timeout]

    def entries(self, now: float, permanent_only: bool = False,
                for_robot: Hashable = TEAM) -> np.ndarray:
        """The live entries (or only the permanent ones: all when entries never expire) as an
        (K, 2) array: the team's (its places' entries), or, ``for_robot``, the team's and that
        robot's own."""
        self.prune(now)
        never_expire = self.timeout <= 0

        def applies(p: _Entry) -> bool:
            # an entry kept for its robot (permanent_own) is the team's only while it is live
            live = not permanent_only and (never_expire or now - p.added < self.timeout)
            if p.place.team and (p.permanent or never_expire or live):
                return True
            return for_robot is not TEAM and p.robot == for_robot and \
                (p.permanent_own or never_expire or live)

        return np.array([(p.x, p.y) for p in self._points if applies(p)],
                        dtype=np.float64).reshape(-1, 2)

    def mask(self, points, now: float, permanent_only: bool = False,
             for_robot: Hashable = TEAM) -> np.ndarray:
        """(M,) bool: ``True`` for each of ``points`` (M, 2) that is blacklisted at ``now`` (by
        a permanent entry, with ``permanent_only``) for the team, or ``for_robot``."""
        P = np.asarray(points, dtype=np.float64).reshape(-1, 2)
        live = self.entries(now, permanent_only, for_robot)
        if live.shape[0] == 0 or P.shape[0] == 0:
            return np.zeros(P.shape[0], dtype=bool)
        gap = np.hypot(P[:, None, 0] - live[None, :, 0], P[:, None, 1] - live[None, :, 1])
        return (gap <= self.radius).any(axis=1)

    def contains(self, xy, now: float, for_robot: Hashable = TEAM) -> bool:
        """Whether the single point ``xy`` is blacklisted at ``now``."""
        return bool(self.mask([xy], now, for_robot=for_robot)[0])

    def merge(self, other: "Blacklist") -> None:
        """Adds what ``other`` (a blacklist with the same rules, kept by teammates apart from
        this one's) holds and this one does not: its places (one within ``radius`` is the same
        place: counts and per-robot counts by maximum, robots by union, the team and dropped
        flags by or) and its entries (the same point, time and robot is the same entry)."""
        places = {}
        for theirs in other._places:
            mine = next((p for p in self._places
                         if math.hypot(p.x - theirs.x, p.y - theirs.y) <= self.radius), None)
            if mine is None:
                mine = _Place(theirs.x, theirs.y)
                self._places.append(mine)
            mine.count = max(mine.count, theirs.count)
            mine.robots |= theirs.robots
            for robot, count in theirs.per_robot.items():
                mine.per_robot[robot] = max(mine.per_robot.get(robot, 0), count)
            mine.team = mine.team or theirs.team
            mine.dropped = mine.dropped or theirs.dropped
            places[id(theirs)] = mine
        held = {(e.x, e.y, e.added, e.robot) for e in self._points}
        for e in other._points:
            if (e.x, e.y, e.added, e.robot) not in held:
                self._points.append(_Entry(e.x, e.y, e.added, e.robot, places[id(e.place)],
                                           e.permanent, e.permanent_own))

    def to_record(self) -> Dict[str, list]:
        """Everything this blacklist holds as plain JSON-serialisable data (robots must be
        strings, numbers or None), for teammates that merge it (:meth:`from_record`,
        :meth:`merge`): ``places`` as ``[x, y, count, robots, per_robot, team, dropped]``
        (``per_robot`` a list of ``[robot, count]``), ``entries`` as ``[x, y, added, robot,
        place index, permanent, permanent_own]``."""
        index = {id(place): k for k, place in enumerate(self._places)}
        return {
            "places": [[p.x, p.y, p.count, sorted(p.robots, key=repr),
                        [[r, c] for r, c in sorted(p.per_robot.items(), key=lambda i: repr(i[0]))],
                        p.team, p.dropped] for p in self._places],
            "entries": [[e.x, e.y, e.added, e.robot, index[id(e.place)], e.permanent,
                         e.permanent_own] for e in self._points]}

    @classmethod
    def from_record(cls, record: Mapping[str, Any], radius: float, timeout: float,
                    drop_after: int = 0) -> "Blacklist":
        """The blacklist :meth:`to_record` described, under these rules; ``ValueError`` naming
        the field when ``record`` is not such a description."""
        out = cls(radius, timeout, drop_after)
        try:
            for x, y, count, robots, per_robot, team, dropped in _rows(record, "places", 7):
                out._places.append(_Place(_finite(x, "places.x"), _finite(y, "places.y"),
                                          int(count), set(robots),
                                          {r: int(c) for r, c in per_robot}, bool(team),
                                          bool(dropped)))
            for x, y, added, robot, place, permanent, permanent_own in _rows(record, "entries", 7):
                if isinstance(place, bool) or not 0 <= int(place) < len(out._places):
                    raise ValueError(f"entries: place index {place!r} out of range")
                out._points.append(_Entry(_finite(x, "entries.x"), _finite(y, "entries.y"),
                                          _finite(added, "entries.added"), robot,
                                          out._places[int(place)], bool(permanent),
                                          bool(permanent_own)))
        except (KeyError, TypeError) as exc:
            raise ValueError(f"not a blacklist record: {type(exc).__name__}: {exc}") from None
        return out

    @property
    def dropped(self) -> int:
        """How many places were dropped for good for the team."""
        return sum(1 for place in self._places if place.dropped)

    def __len__(self) -> int:
        return len(self._points)


def _rows(record: Mapping[str, Any], field: str, width: int) -> list:
    rows = record[field]
    if not isinstance(rows, list) or not all(isinstance(r, list) and len(r) == width
                                             for r in rows):
        raise TypeError(f"{field} must be a list of {width}-item lists")
    return rows


def _finite(value: Any, field: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ValueError(f"{field} must be a finite number, got {value!r}")
    return float(value)
