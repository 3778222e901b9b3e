"""Mapping with known poses (the SLAM stand-in) and the team's merged map.

Each integrated scan marks the cells along every beam free and the cell at each hit occupied
(C++ :class:`coexplore._core.ScanIntegrator`); the robot's own footprint is marked free, since it
stands there. Updates are monotone (unknown -> free -> occupied), so the team map, the cell-wise
maximum of the robots' maps (``-1 < 0 < 100``, i.e. ``numpy.maximum`` on int8, occupied > free >
unknown), can be kept up to date cell by cell as the robots' maps change, and so can the
navigation's inflation layer.

``map_mode="per_robot"`` keeps every robot's own map too (what ``robot_i/map`` publishes in
ROS); ``map_mode="shared"`` integrates straight into the team map, which gives the same team map
with a single grid in memory (for 50 robots on a 4000 x 4000 world).
"""
from __future__ import annotations

from typing import List, Optional

import numpy as np

from coexplore import _core
from coexplore.sim.params import SimParams

__all__ = ["TeamMap", "known_count", "UNKNOWN", "FREE", "OCCUPIED"]

UNKNOWN, FREE, OCCUPIED = -1, 0, 100


class TeamMap:
    """Robot maps, the merged team map and its inflation layer, all of one grid geometry."""

    def __init__(self, shape, resolution: float, n_robots: int, params: SimParams) -> None:
        height, width = int(shape[0]), int(shape[1])
        self.shape = (height, width)
        self.resolution = float(resolution)
        self.params = params
        self.merged = np.full(self.shape, UNKNOWN, dtype=np.int8)
        self.per_robot = params.map_mode == "per_robot"
        self.robot_maps: List[Optional[np.ndarray]] = [
            np.full(self.shape, UNKNOWN, dtype=np.int8) if self.per_robot else None
            for _ in range(n_robots)]
        self.inflation = _core.InflationLayer(height, width, params.robot_radius / resolution,
                                              params.inflation_radius / resolution)
        self.integrator = _core.ScanIntegrator(resolution, 0.0, 0.0, params.lidar_beams,
                                               params.lidar_fov, params.lidar_range_min,
                                               params.lidar_range_max)
        #: Incremented whenever a robot map changes (per robot) / the team map changes.
        self.robot_versions = [0] * n_robots
        self.version = 0
        self.integrations = 0
        self._count_buffer: Optional[np.ndarray] = None

    def robot_map(self, index: int) -> np.ndarray:
        """Robot ``index``'s own map (``map_mode="per_robot"`` only; do not modify it)."""
        grid = self.robot_maps[index]
        if grid is None:
            raise ValueError("map_mode 'shared' keeps no per-robot maps; use map_mode=per_robot")
        return grid

    def integrate(self, index: int, gx: float, gy: float, gyaw: float, ranges: np.ndarray) -> int:
        """Integrates robot ``index``'s scan taken at grid-frame pose (gx, gy, gyaw) and marks its
        footprint free. Returns the number of cells that changed in the robot's (or team) map."""
        radius = self.params.robot_radius
        if self.per_robot:
            own = self.robot_maps[index]
            changed = self.integrator.integrate(own, gx, gy, gyaw, ranges, self.merged, self.inflation)
            changed += self.integrator.mark_disc_free(own, gx, gy, radius, self.merged)
        else:
            changed = self.integrator.integrate(self.merged, gx, gy, gyaw, ranges, None, self.inflation)
            changed += self.integrator.mark_disc_free(self.merged, gx, gy, radius)
        self.integrations += 1
        if changed:
            self.robot_versions[index] += 1
            self.version += 1
        return changed

    def preload(self, grid: np.ndarray) -> None:
        """Merges a known map (e.g. a prior map, or the ground truth for navigation tests) into
        every robot map and the team map (cell-wise max) and updates the inflation layer."""
        grid = np.asarray(grid)
        if grid.shape != self.shape:
            raise ValueError(f"preload: map of shape {grid.shape} does not match {self.shape}")
        known = np.where(grid < 0, UNKNOWN, np.where(grid >= 65, OCCUPIED, FREE)).astype(np.int8)
        for own in self.robot_maps:
            if own is not None:
                np.maximum(own, known, out=own)
        np.maximum(self.merged, known, out=self.merged)
        self.inflation.rebuild(self.merged)
        self.version += 1

    def costmap(self) -> np.ndarray:
        """The navigation costmap of the team map (uint8 ``_core.COST_*`` classes), for display."""
        return self.inflation.costmap(self.merged)

    def known_count(self, mask: np.ndarray) -> int:
        """How many cells of the boolean ``mask`` (the team map's shape) are known (free or
        occupied) in the team map."""
        if self._count_buffer is None:
            self._count_buffer = np.empty(self.shape, dtype=bool)
        return known_count(self.merged, mask, self._count_buffer)


def known_count(grid: np.ndarray, mask: np.ndarray, buffer: Optional[np.ndarray] = None) -> int:
    """How many cells of the boolean ``mask`` are known (free or occupied) in ``grid``; ``buffer``
    (bool, the grid's shape) saves an allocation. Also used by recorder_node on ROS maps."""
    buf = np.empty(grid.shape, dtype=bool) if buffer is None else buffer
    np.greater_equal(grid, 0, out=buf)
    np.logical_and(buf, mask, out=buf)
    return int(np.count_nonzero(buf))
