"""Frontier extraction and wavefront distances (thin wrappers over the C++ core, docs/frontiers.md).

Grids are ``int8`` arrays of shape ``(H, W)`` laid out like ``nav_msgs/OccupancyGrid``: ``-1``
unknown, ``0..100`` occupancy, occupied when ``>= occupied_threshold`` (65). Cells are
``(row, col)`` pairs. Distances are in cells.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import List, Optional, Tuple

import numpy as np

from coexplore import _core

#: Frontiers smaller than this many metres' worth of cells are dropped by default.
DEFAULT_MIN_FRONTIER_SIZE_M = 0.5
#: Default map resolution (m/cell).
DEFAULT_RESOLUTION = 0.05
#: Values at and above this are occupied.
DEFAULT_OCCUPIED_THRESHOLD = 65
#: Largest relative overestimate of a wavefront distance (integer 70/99 step costs).
WAVEFRONT_RELATIVE_ERROR = float(_core.WAVEFRONT_RELATIVE_ERROR)


@dataclass(frozen=True)
class Frontier:
    """A connected (8-neighbour) group of frontier cells.

    ``cells`` is ``(K, 2) int32`` in row-major order, ``centroid`` the mean of the cells,
    ``goal`` where robots are sent and what distances are measured to, ``target`` the frontier
    cell the goal looks at. From :func:`find_frontiers` (and :func:`frontiers_with_distances`
    without a footprint) both are the frontier cell nearest the centroid; with a footprint the
    goal is a *viewpoint*: a reachable cell from which an unknown neighbour of the target can be
    seen (``include/coexplore/frontier_cycle.h``).
    """

    cells: np.ndarray
    centroid: np.ndarray
    goal: np.ndarray
    target: Optional[np.ndarray] = None

    def __post_init__(self) -> None:
        if self.target is None:
            object.__setattr__(self, "target", self.goal)

    @property
    def size(self) -> int:
        """Number of cells."""
        return int(self.cells.shape[0])


def min_size_cells(min_size_m: float = DEFAULT_MIN_FRONTIER_SIZE_M,
                   resolution: float = DEFAULT_RESOLUTION) -> int:
    """Number of cells that ``min_size_m`` metres of frontier span at ``resolution`` m/cell."""
    if not (resolution > 0 and math.isfinite(resolution)):
        raise ValueError(f"resolution must be a positive number of metres per cell, got {resolution!r}")
    if not (min_size_m >= 0 and math.isfinite(min_size_m)):
        raise ValueError(f"min_size must be a non-negative length in metres, got {min_size_m!r}")
    return int(math.ceil(min_size_m / resolution - 1e-9))


def _frontier(raw) -> Frontier:
    cells, centroid, goal, target = raw
    return Frontier(cells=cells, centroid=np.asarray(centroid, dtype=float),
                    goal=np.asarray(goal, dtype=int), target=np.asarray(target, dtype=int))


def _as_grid(grid: np.ndarray) -> np.ndarray:
    if not isinstance(grid, np.ndarray):
        raise ValueError(f"grid must be a numpy int8 array of shape (H, W), got {type(grid).__name__}")
    return grid


def _as_cells(cells, name: str) -> np.ndarray:
    arr = np.asarray(cells)
    if arr.size == 0:
        return np.zeros((0, 2), dtype=np.int64)
    if arr.ndim == 1 and arr.shape[0] == 2:
        raise ValueError(f"{name} must have shape (N, 2); wrap a single cell as [[row, col]]")
    return arr


#: The C++ core takes these as ``int`` / ``size_t``: larger Python ints were pybind11 TypeErrors.
_INT_MAX = 2**31 - 1
_SIZE_MAX = 2**63 - 1


def _check_min_size(min_size) -> int:
    if isinstance(min_size, (bool, np.bool_)) or not isinstance(min_size, (int, np.integer)) \
            or not 0 <= min_size <= _SIZE_MAX:
        raise ValueError(f"min_size must be a non-negative number of cells, got {min_size!r}")
    return int(min_size)


def _check_int(value, name: str, low: int, high: int = _INT_MAX) -> int:
    """``value`` as an int in ``[low, high]`` (what the core's ``int`` argument can hold)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)) \
            or not low <= value <= high:
        raise ValueError(f"{name} must be an integer in {low}..{high}, got {value!r}")
    return int(value)


def find_frontiers(grid: np.ndarray, min_size: Optional[int] = None, *,
                   resolution: float = DEFAULT_RESOLUTION,
                   occupied_threshold: int = DEFAULT_OCCUPIED_THRESHOLD) -> List[Frontier]:
    """Frontiers of ``grid``: free cells with an unknown 4-neighbour, grouped by 8-connectivity.

    ``min_size`` is in cells; ``None`` means 0.5 m worth of cells at ``resolution``. Frontiers
    come in the row-major order of their first cell.
    """
    size = min_size_cells(DEFAULT_MIN_FRONTIER_SIZE_M, resolution) if min_size is None else _check_min_size(min_size)
    return [_frontier(f) for f in _core.find_frontiers(_as_grid(grid), size,
                                                       _check_int(occupied_threshold, "occupied_threshold", 1, 101))]


def wavefront_distances(grid: np.ndarray, sources, targets, *,
                        occupied_threshold: int = DEFAULT_OCCUPIED_THRESHOLD,
                        unknown_is_traversable: bool = False, downsample: int = 1) -> np.ndarray:
    """``(N, M) float64`` wavefront distances in cells from each source to each target cell.

    8-connected through free cells, cost 1 straight and sqrt(2) diagonal (to within
    ``WAVEFRONT_RELATIVE_ERROR``), no cutting of occupied corners (unknown side cells do not block
    a diagonal step), ``inf`` when unreachable. A
    source on an occupied cell reaches nothing. ``downsample`` > 1 computes on a k-times coarser
    layer (``include/coexplore/block_graph.h``; built from scratch per call): the same ``inf``
    pattern, distances never shorter and slightly longer.
    """
    return _core.wavefront_distances(_as_grid(grid), _as_cells(sources, "sources"),
                                     _as_cells(targets, "targets"),
                                     _check_int(occupied_threshold, "occupied_threshold", 1, 101),
                                     bool(unknown_is_traversable), _check_int(downsample, "downsample", 1))


def distance_field(grid: np.ndarray, sources, *, occupied_threshold: int = DEFAULT_OCCUPIED_THRESHOLD,
                   unknown_is_traversable: bool = False) -> np.ndarray:
    """``(H, W) float32`` wavefront distance in cells from the nearest source; ``inf`` where unreachable."""
    return _core.distance_field(_as_grid(grid), _as_cells(sources, "sources"),
                                _check_int(occupied_threshold, "occupied_threshold", 1, 101),
                                bool(unknown_is_traversable))


def _end_rule(end_open_unknown: Optional[int], end_view_distance: float) -> dict:
    """The core's ``end_open_unknown`` (``None``: off, the core's default) and
    ``end_view_distance`` keywords."""
    rule = {"end_view_distance": float(end_view_distance)}
    if end_open_unknown is None:
        return rule
    if isinstance(end_open_unknown, (bool, np.bool_)) or \
            not isinstance(end_open_unknown, (int, np.integer)) or not 0 <= end_open_unknown <= _SIZE_MAX:
        raise ValueError("end_open_unknown must be a non-negative number of cells or None (off), got "
                         f"{end_open_unknown!r}")
    return {**rule, "end_open_unknown": int(end_open_unknown)}


def frontiers_with_distances(grid: np.ndarray, robot_cells, *, min_size: int,
                             occupied_threshold: int = DEFAULT_OCCUPIED_THRESHOLD,
                             downsample: int = 1, footprint_radius: float = 0.0,
                             view_distance: float = 40.0,
                             inflation=None, end_open_unknown: Optional[int] = None,
                             end_view_distance: float = 0.0) -> Tuple[List[Frontier], np.ndarray]:
    """One planning tick's frontier work, exactly as ``frontier_node`` does it.

    Returns the frontiers and the ``(N, M)`` distance matrix in cells. Robots outside the grid or
    on occupied cells get an all-``inf`` row. Frontiers no robot reaches are dropped, unless no
    robot has a usable cell at all (then every frontier is kept with ``inf`` distances).

    ``footprint_radius`` (cells) > 0 works in the robot's configuration space, the one the
    navigation plans in (``include/coexplore/configuration_space.h``): robots start from a cell
    where their disc fits (else an all-``inf`` row), each frontier's goal is a reachable viewpoint
    within ``view_distance`` cells of what it sees, frontiers without one are dropped, and the
    distances run through the configuration space. ``inflation``: the navigation's
    ``_core.InflationLayer`` of ``grid`` (its inscribed radius must equal ``footprint_radius``)
    to take the inscribed cells from instead of rebuilding them. ``0`` is v1's behaviour.

    ``end_open_unknown`` (cells): when no frontier of ``min_size`` is left (after the
    reachability and viewpoint filters), the frontiers of any size with at least this many cells
    of *open unknown* behind them (unknown cells more than 2 cells from every occupied one,
    4-connected to the frontier's unknown side) are returned instead
    (``include/coexplore/frontier_cycle.h``: the end of an exploration); ``None``: off (v1).
    ``end_view_distance`` (cells): a frontier of that end pass without a viewpoint at its sampled
    cells is tried on every cell, within ``view_distance`` and then within this, before it is
    dropped (a strip seen through a doorway; frontier_cycle.h); ``0``: no retry.
    """
    raw, dist = _core.frontiers_with_distances(_as_grid(grid), _as_cells(robot_cells, "robot_cells"),
                                               _check_min_size(min_size),
                                               _check_int(occupied_threshold, "occupied_threshold", 1, 101),
                                               _check_int(downsample, "downsample", 1),
                                               float(footprint_radius), float(view_distance), inflation,
                                               **_end_rule(end_open_unknown, end_view_distance))
    return [_frontier(f) for f in raw], dist


class FrontierCycle:
    """:func:`frontiers_with_distances` with fixed options and buffers kept between calls (what
    the engine runs every planning tick)."""

    def __init__(self, *, min_size: int, occupied_threshold: int = DEFAULT_OCCUPIED_THRESHOLD,
                 downsample: int = 1, footprint_radius: float = 0.0,
                 view_distance: float = 40.0, end_open_unknown: Optional[int] = None,
                 end_view_distance: float = 0.0) -> None:
        self._cycle = _core.FrontierCycle(_check_min_size(min_size), int(occupied_threshold),
                                          int(downsample), float(footprint_radius),
                                          float(view_distance),
                                          **_end_rule(end_open_unknown, end_view_distance))

    def run(self, grid: np.ndarray, robot_cells, inflation=None) -> Tuple[List[Frontier], np.ndarray]:
        """Frontiers and the ``(N, M)`` distances in cells, as :func:`frontiers_with_distances`."""
        raw, dist = self._cycle.run(_as_grid(grid), _as_cells(robot_cells, "robot_cells"), inflation)
        return [_frontier(f) for f in raw], dist

    def timings(self) -> dict:
        """CPU seconds spent per phase of :meth:`run` so far (``frontiers``, ``cspace``,
        ``viewpoints``, ``distances``, ``rest``) and the number of ``runs``: for benchmarks."""
        return self._cycle.timings()
