"""Goals that failed (aborted, or no progress): frontiers near them are not assigned for a while.

Time is passed in explicitly (seconds, any clock: sim time in ROS, the engine's clock in-process).
"""
from __future__ import annotations

import math
from typing import List, Tuple

import numpy as np

from coexplore.allocation.validation import check_positive


class Blacklist:
    """Points (x, y in metres) with the time they were added.

    A frontier goal is blacklisted while it lies within ``radius`` of an entry; entries expire
    ``timeout`` seconds after they were added (``timeout <= 0``: never).

    Dropped for good (``drop_after`` = k > 0): every blacklisting is also counted per *place* (a
    place is the first blacklisted point within ``radius`` of the new one); the k-th blacklisting
    of the same place makes its entry permanent, so a frontier that keeps failing is not recycled
    for ever. ``drop_after = 0``: entries always expire (v1).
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
        self._points: List[Tuple[float, float, float, bool]] = []   # x, y, added, permanent
        self._places: List[List[float]] = []                        # x, y, times blacklisted

    def add(self, xy, now: float) -> bool:
        """Blacklist the point ``xy`` from time ``now`` on; ``True`` when this made its place
        dropped for good (its ``drop_after``-th blacklisting)."""
        x, y = float(xy[0]), float(xy[1])
        if not (np.isfinite(x) and np.isfinite(y)):
            raise ValueError(f"blacklist point must be finite, got {xy!r}")
        count = self._count_place(x, y)
        dropped = self.drop_after > 0 and count == self.drop_after
        self._points.append((x, y, float(now), self.drop_after > 0 and count >= self.drop_after))
        return dropped

    def _count_place(self, x: float, y: float) -> int:
        for place in self._places:
            if math.hypot(place[0] - x, place[1] - y) <= self.radius:
                place[2] += 1
                return int(place[2])
        self._places.append([x, y, 1])
        return 1

    def prune(self, now: float) -> None:
        """Drop entries older than the timeout (permanent ones stay)."""
        if self.timeout > 0:
            self._points = [p for p in self._points if p[3] or now - p[2] < self.timeout]

    def entries(self, now: float, permanent_only: bool = False) -> np.ndarray:
        """The live entries (or only the permanent ones: all when entries never expire) as an
        (K, 2) array."""
        self.prune(now)
        keep_all = not permanent_only or self.timeout <= 0
        return np.array([(p[0], p[1]) for p in self._points if p[3] or keep_all],
                        dtype=np.float64).reshape(-1, 2)

    def mask(self, points, now: float, permanent_only: bool = False) -> np.ndarray:
        """(M,) bool: ``True`` for each of ``points`` (M, 2) that is blacklisted at ``now`` (by
        a permanent entry, with ``permanent_only``)."""
        P = np.asarray(points, dtype=np.float64).reshape(-1, 2)
        live = self.entries(now, permanent_only)
        if live.shape[0] == 0 or P.shape[0] == 0:
            return np.zeros(P.shape[0], dtype=bool)
        gap = np.hypot(P[:, None, 0] - live[None, :, 0], P[:, None, 1] - live[None, :, 1])
        return (gap <= self.radius).any(axis=1)

    def contains(self, xy, now: float) -> bool:
        """Whether the single point ``xy`` is blacklisted at ``now``."""
        return bool(self.mask([xy], now)[0])

    @property
    def dropped(self) -> int:
        """How many places were dropped for good."""
        return sum(1 for place in self._places if self.drop_after > 0 and
                   place[2] >= self.drop_after)

    def __len__(self) -> int:
        return len(self._points)
