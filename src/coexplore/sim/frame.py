"""Conversions between the map frame and a grid's own frame.

A map_server origin is the map-frame pose ``(x, y, yaw)`` of the lower-left corner of cell
``(0, 0)``. The simulator works internally in the grid's frame (origin at that corner, axes
along the columns and rows), where cell ``(row, col)`` spans ``[col, col + 1) x [row, row + 1)``
times the resolution; the C++ core is given those coordinates with a zero origin. With the
usual zero origin yaw the two frames differ by a translation only.
"""
from __future__ import annotations

import math
from typing import Tuple

__all__ = ["GridFrame", "wrap_angle"]


def wrap_angle(angle: float) -> float:
    """``angle`` wrapped into ``[-pi, pi)``."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


class GridFrame:
    """Map frame <-> grid frame for a grid with ``resolution`` and ``origin`` ``(x, y, yaw)``."""

    def __init__(self, resolution: float, origin: Tuple[float, float, float]) -> None:
        if not (resolution > 0 and math.isfinite(resolution)):
            raise ValueError(f"resolution must be a positive number of metres per cell, got {resolution!r}")
        self.resolution = float(resolution)
        self.origin = (float(origin[0]), float(origin[1]), float(origin[2]) if len(origin) > 2 else 0.0)
        self._cos = math.cos(self.origin[2])
        self._sin = math.sin(self.origin[2])

    def to_grid(self, x: float, y: float) -> Tuple[float, float]:
        """Map-frame point -> grid-frame point (metres)."""
        dx, dy = x - self.origin[0], y - self.origin[1]
        return self._cos * dx + self._sin * dy, -self._sin * dx + self._cos * dy

    def to_map(self, gx: float, gy: float) -> Tuple[float, float]:
        """Grid-frame point -> map-frame point (metres)."""
        return (self.origin[0] + self._cos * gx - self._sin * gy,
                self.origin[1] + self._sin * gx + self._cos * gy)

    def pose_to_grid(self, x: float, y: float, yaw: float) -> Tuple[float, float, float]:
        """Map-frame pose -> grid-frame pose."""
        gx, gy = self.to_grid(x, y)
        return gx, gy, wrap_angle(yaw - self.origin[2])

    def pose_to_map(self, gx: float, gy: float, gyaw: float) -> Tuple[float, float, float]:
        """Grid-frame pose -> map-frame pose."""
        x, y = self.to_map(gx, gy)
        return x, y, wrap_angle(gyaw + self.origin[2])

    def cell(self, gx: float, gy: float) -> Tuple[int, int]:
        """Grid-frame point -> ``(row, col)`` of the cell containing it (may lie outside)."""
        return int(math.floor(gy / self.resolution)), int(math.floor(gx / self.resolution))

    def centre(self, row: int, col: int) -> Tuple[float, float]:
        """``(row, col)`` -> grid-frame point of the cell's centre."""
        return (col + 0.5) * self.resolution, (row + 0.5) * self.resolution
