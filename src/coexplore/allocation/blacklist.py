"""Goals that failed (aborted, or no progress): frontiers near them are not assigned for a while.

Time is passed in explicitly (seconds, any clock: sim time in ROS, the engine's clock in-process).
"""
from __future__ import annotations

from typing import List, Tuple

import numpy as np

from coexplore.allocation.validation import check_positive


class Blacklist:
    """Points (x, y in metres) with the time they were added.

    A frontier goal is blacklisted while it lies within ``radius`` of an entry; entries expire
    ``timeout`` seconds after they were added (``timeout <= 0``: never).
    """

    def __init__(self, radius: float, timeout: float) -> None:
        self.radius = check_positive(radius, "blacklist_radius", allow_zero=True)
        if not np.isfinite(timeout):
            raise ValueError(f"blacklist_timeout must be finite (<= 0 for never), got {timeout!r}")
        self.timeout = float(timeout)
        self._points: List[Tuple[float, float, float]] = []

    def add(self, xy, now: float) -> None:
        """Blacklist the point ``xy`` from time ``now`` on."""
        x, y = float(xy[0]), float(xy[1])
        if not (np.isfinite(x) and np.isfinite(y)):
            raise ValueError(f"blacklist point must be finite, got {xy!r}")
        self._points.append((x, y, float(now)))

    def prune(self, now: float) -> None:
        """Drop entries older than the timeout."""
        if self.timeout > 0:
            self._points = [p for p in self._points if now - p[2] < self.timeout]

    def entries(self, now: float) -> np.ndarray:
        """The live entries as an (K, 2) array."""
        self.prune(now)
        return np.array([(x, y) for x, y, _ in self._points], dtype=np.float64).reshape(-1, 2)

    def mask(self, points, now: float) -> np.ndarray:
        """(M,) bool: ``True`` for each of ``points`` (M, 2) that is blacklisted at ``now``."""
        P = np.asarray(points, dtype=np.float64).reshape(-1, 2)
        live = self.entries(now)
        if live.shape[0] == 0 or P.shape[0] == 0:
            return np.zeros(P.shape[0], dtype=bool)
        gap = np.hypot(P[:, None, 0] - live[None, :, 0], P[:, None, 1] - live[None, :, 1])
        return (gap <= self.radius).any(axis=1)

    def contains(self, xy, now: float) -> bool:
        """Whether the single point ``xy`` is blacklisted at ``now``."""
        return bool(self.mask([xy], now)[0])

    def __len__(self) -> int:
        return len(self._points)
