"""Mapping with known poses (the SLAM stand-in) and the team's merged map.

Each integrated scan marks the cells along every beam free and the cell at each hit occupied
(C++ :class:`coexplore._core.ScanIntegrator`); the robot's own footprint is marked free, since it
stands there. The team map is the cell-wise maximum of the robots' maps (``-1 < 0 < 100``:
known over unknown, occupied over free, as multirobot_map_merge), kept up to date cell by cell
as the robots' maps change, and so is the navigation's inflation layer: no whole-grid pass per
scan. Two update rules, chosen by ``SimParams.fidelity``:

``ideal`` (v1, bit for bit): monotone updates, unknown -> free -> occupied. The team map is
``numpy.maximum`` of the robot maps, raised cell by cell; the inflation layer only ever stamps.

``stage``: probabilistic mapping as gmapping / slam_toolbox / octomap (with the robot filter,
``filter_teammates``: beams a live teammate returned are flagged ``unmapped`` by the simulator and
map free space up to it, no hit, so teammates never enter the maps). Every robot map keeps an
int16 log-odds per cell (fixed point, ``_core.LOG_ODDS_SCALE`` units); each integrated scan adds
``map_log_odds_hit`` to every cell a beam ended in and ``map_log_odds_miss`` to every other cell a
beam crossed (once per scan per cell, a hit winning), clamped to [``map_log_odds_min``,
``map_log_odds_max``], and the map value is 100 at or above ``map_occupied_threshold``, 0 at or
below ``map_free_threshold``, -1 in between. The footprint is set to ``map_log_odds_min``. So a
teammate seen as an obstacle is erased once enough later beams pass where it stood (from the
clamp ``map_log_odds_max`` 3.5, ten misses of -0.4). Since robot cells may now fall back from
occupied to free or unknown, the team map is kept by :class:`coexplore._core.MapMerge` (per cell,
how many robot maps hold it occupied / known) and the inflation layer is *clearable* (per-cell
stamp counts, so a cell that stops being occupied is unstamped). Coverage counts a cell once the
team map has known it (:attr:`TeamMap.ever_known`): an obstacle that cleared, or a cell whose
log-odds fell back into the unknown band, still counts as explored.

``map_mode="per_robot"`` keeps every robot's own map (what ``robot_i/map`` publishes in ROS);
``map_mode="shared"`` keeps one map for the team (a single grid in memory, for 50 robots on a
4000 x 4000 world). Under ``ideal`` both give the same team map. Under ``stage`` ``shared`` is one
log-odds grid that all robots' scans update, a centralised mapper fusing every scan: a teammate
seen by robot A is cleared as soon as the team's combined evidence says free (e.g. by robot B's
beams), whereas the ``per_robot`` merge keeps it occupied until robot A itself has seen the cell
free again (occupied over free). So under ``stage`` the two modes give different team maps;
``shared`` models a multi-robot SLAM back-end, ``per_robot`` the paper's per-robot SLAM plus
map merge.
"""
from __future__ import annotations

from typing import List, Optional

import numpy as np

from coexplore import _core
from coexplore.sim.params import SimParams

__all__ = ["TeamMap", "known_count", "classify", "UNKNOWN", "FREE", "OCCUPIED"]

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
        #: ``stage`` fidelity: log-odds maps that clear (see the module docstring).
        self.log_odds = params.fidelity == "stage"
        self.robot_maps: List[Optional[np.ndarray]] = [
            np.full(self.shape, UNKNOWN, dtype=np.int8) if self.per_robot else None
            for _ in range(n_robots)]
        self.inflation = _core.InflationLayer(height, width, params.robot_radius / resolution,
                                              params.inflation_radius / resolution,
                                              clearable=self.log_odds)
        self.integrator = _core.ScanIntegrator(resolution, 0.0, 0.0, params.lidar_beams,
                                               params.lidar_fov, params.lidar_range_min,
                                               params.lidar_range_max)
        #: ``stage``: the log-odds grids (int16; one per robot, or one shared), the sensor model,
        #: the incremental merge (per_robot) and the cells the team map has ever known.
        self.robot_log_odds: List[np.ndarray] = []
        self.shared_log_odds: Optional[np.ndarray] = None
        self.model = None
        self.merge = None
        self.ever_known: Optional[np.ndarray] = None
        if self.log_odds:
            if n_robots > 65535:
                raise ValueError(f"TeamMap: at most 65535 robots, got {n_robots}")
            self.model = _core.LogOddsModel(*params.log_odds_model)
            self.ever_known = np.zeros(self.shape, dtype=bool)
            if self.per_robot:
                self.robot_log_odds = [np.zeros(self.shape, dtype=np.int16)
                                       for _ in range(n_robots)]
                self.merge = _core.MapMerge(height, width)
            else:
                self.shared_log_odds = np.zeros(self.shape, dtype=np.int16)
            # per robot: (log-odds, map, (merge, merged, inflation, known)) for the C++ calls;
            # without a merge the map is the team map itself
            self._log_odds_targets = [
                (self.robot_log_odds[i], self.robot_maps[i],
                 (self.merge, self.merged, self.inflation, self.ever_known)) if self.per_robot
                else (self.shared_log_odds, self.merged, (None, None, self.inflation, self.ever_known))
                for i in range(n_robots)]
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

    def integrate(self, index: int, gx: float, gy: float, gyaw: float, ranges: np.ndarray,
                  unmapped: Optional[np.ndarray] = None) -> int:
        """Integrates robot ``index``'s scan taken at grid-frame pose (gx, gy, gyaw) and marks its
        footprint free. Returns the number of cells that changed in the robot's (or team) map.
        ``unmapped`` (``stage`` only; bool per beam, or None): beams whose return is no obstacle of
        the map (a teammate, the robot filter) map free space up to it and no hit."""
        radius = self.params.robot_radius
        if self.log_odds:
            changed = self._integrate_log_odds(index, gx, gy, gyaw, ranges, radius, unmapped)
        elif self.per_robot:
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

    def _integrate_log_odds(self, index: int, gx: float, gy: float, gyaw: float,
                            ranges: np.ndarray, radius: float,
                            unmapped: Optional[np.ndarray] = None) -> int:
        lo, own, targets = self._log_odds_targets[index]
        integ, model = self.integrator, self.model
        changed = integ.integrate_log_odds(lo, own, gx, gy, gyaw, ranges, model, *targets,
                                           unmapped=unmapped)
        changed += integ.clear_disc_log_odds(lo, own, gx, gy, radius, model, *targets)
        return changed

    def log_odds_of(self, index: int) -> np.ndarray:
        """The int16 log-odds grid robot ``index`` maps into (``stage`` only; in ``shared`` mode
        the team's one grid), in units of 1 / ``_core.LOG_ODDS_SCALE``; do not modify it."""
        if not self.log_odds:
            raise ValueError("fidelity 'ideal' maps are monotone and keep no log-odds")
        return self.robot_log_odds[index] if self.per_robot else self.shared_log_odds

    def preload(self, grid: np.ndarray) -> None:
        """Merges a known map (e.g. a prior map, or the ground truth for navigation tests) into
        every robot map and the team map (cell-wise max) and updates the inflation layer.
        Under ``stage`` its known cells get the clamping log-odds (certainly occupied / free)."""
        grid = np.asarray(grid)
        if grid.shape != self.shape:
            raise ValueError(f"preload: map of shape {grid.shape} does not match {self.shape}")
        known = np.where(grid < 0, UNKNOWN, np.where(grid >= 65, OCCUPIED, FREE)).astype(np.int8)
        if self.log_odds:
            self._preload_log_odds(known)
            return
        for own in self.robot_maps:
            if own is not None:
                np.maximum(own, known, out=own)
        np.maximum(self.merged, known, out=self.merged)
        self.inflation.rebuild(self.merged)
        self.version += 1

    def _preload_log_odds(self, known: np.ndarray) -> None:
        m = self.model
        grids = self.robot_log_odds if self.per_robot else [self.shared_log_odds]
        maps = self.robot_maps if self.per_robot else [self.merged]
        for lo, own in zip(grids, maps):
            lo[known == OCCUPIED] = m.max
            lo[known == FREE] = m.min
            own[:] = classify(lo, m)
        if self.per_robot:
            self.merge.rebuild(list(maps), self.merged)
        self.inflation.rebuild(self.merged)
        np.logical_or(self.ever_known, self.merged >= 0, out=self.ever_known)
        self.version += 1

    def costmap(self) -> np.ndarray:
        """The navigation costmap of the team map (uint8 ``_core.COST_*`` classes), for display."""
        return self.inflation.costmap(self.merged)

    def known_count(self, mask: np.ndarray) -> int:
        """How many cells of the boolean ``mask`` (the team map's shape) are known (free or
        occupied) in the team map; under ``stage``: have ever been known (coverage)."""
        values = self.ever_known if self.ever_known is not None else self.merged
        if _countable(mask, values.shape):
            return int(_core.count_known(values, mask))   # one pass, no temporaries
        if self._count_buffer is None:
            self._count_buffer = np.empty(self.shape, dtype=bool)
        if self.ever_known is not None:
            np.logical_and(self.ever_known, mask, out=self._count_buffer)
            return int(np.count_nonzero(self._count_buffer))
        return known_count(self.merged, mask, self._count_buffer)


def _countable(mask, shape) -> bool:
    """``mask`` can go to ``_core.count_known`` as is (C-contiguous bool of ``shape``)."""
    return isinstance(mask, np.ndarray) and mask.dtype == np.bool_ and mask.shape == shape \
        and mask.flags.c_contiguous


def classify(log_odds: np.ndarray, model) -> np.ndarray:
    """Map values (int8 -1 / 0 / 100) of a fixed-point log-odds grid under ``model``
    (a ``_core.LogOddsModel``): the numpy form of the C++ thresholding, for preloads and tests."""
    return np.where(log_odds >= model.occupied_threshold, OCCUPIED,
                    np.where(log_odds <= model.free_threshold, FREE, UNKNOWN)).astype(np.int8)


def known_count(grid: np.ndarray, mask: np.ndarray, buffer: Optional[np.ndarray] = None) -> int:
    """How many cells of the boolean ``mask`` are known (free or occupied) in ``grid``; ``buffer``
    (bool, the grid's shape) saves an allocation. Also used by recorder_node on ROS maps."""
    if isinstance(grid, np.ndarray) and grid.dtype == np.int8 and grid.ndim == 2 \
            and grid.flags.c_contiguous and _countable(mask, grid.shape):
        return int(_core.count_known(grid, mask))
    buf = np.empty(grid.shape, dtype=bool) if buffer is None else buffer
    np.greater_equal(grid, 0, out=buf)
    np.logical_and(buf, mask, out=buf)
    return int(np.count_nonzero(buf))
