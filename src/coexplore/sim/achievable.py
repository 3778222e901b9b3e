"""Achievable coverage: the share of a run's explorable cells that its robots can see at all.

Coverage (DESIGN §8) counts the known cells among the *explorable* ones: the ground-truth free
cells 8-connected to the starts. Part of that area may be out of the robots' sight for good:
behind a gap narrower than the robot, at the back of a niche, in SLAM speckle. The *achievable*
cells are the explorable cells visible from a pose the robot can reach: a cell of the ground
truth's configuration space (where the robot's disc fits, ``include/coexplore/configuration_space.h``)
connected to the starts, within the lidar's range along a line crossing no solid cell
(``include/coexplore/achievable.h``, which documents the two approximations). A run's summary
carries ``achievable_coverage`` (achievable / explorable cells) next to ``final_coverage``, so
``final_coverage / achievable_coverage`` reads "this share of what this robot could see".

It is computed once per (world, starts, robot radius, lidar range) and cached in the process.
"""
from __future__ import annotations

import hashlib
from collections import OrderedDict
from typing import Sequence, Tuple

import numpy as np

from coexplore import _core

__all__ = ["achievable_area"]

_CACHE: "OrderedDict[tuple, Tuple[np.ndarray, int]]" = OrderedDict()
_CACHE_SIZE = 8


def achievable_area(world, starts: Sequence[Sequence[float]], explorable: np.ndarray,
                    robot_radius: float, lidar_range: float) -> Tuple[np.ndarray, int]:
    """The achievable cells (boolean mask, a subset of ``explorable``) and their number for
    robots of ``robot_radius`` m with a lidar of ``lidar_range`` m starting at ``starts``
    (map-frame (x, y, ...) poses)."""
    grid = np.ascontiguousarray(world.grid, dtype=np.int8)
    cells = np.array([world.cell_of(s[0], s[1]) for s in starts], dtype=np.int64).reshape(-1, 2)
    res = float(world.resolution)
    key = (hashlib.sha1(grid.tobytes()).hexdigest(), grid.shape, cells.tobytes(),
           hashlib.sha1(np.ascontiguousarray(explorable).tobytes()).hexdigest(),
           float(robot_radius), float(lidar_range), res)
    hit = _CACHE.get(key)
    if hit is None:
        mask = _core.visible_from_reachable(grid, cells, robot_radius / res, lidar_range / res,
                                            np.ascontiguousarray(explorable, dtype=bool))
        mask &= explorable
        hit = (mask, int(np.count_nonzero(mask)))
        _CACHE[key] = hit
        while len(_CACHE) > _CACHE_SIZE:
            _CACHE.popitem(last=False)
    else:
        _CACHE.move_to_end(key)
    return hit
