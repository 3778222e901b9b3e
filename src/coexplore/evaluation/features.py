"""Measurable features of a world's layout (issue 15): what a strategy ranking may depend on.

All features are computed from the ground-truth grid alone (``World.free_mask``), on the largest
4-connected free component (the part robots started in can reach), with scipy's exact Euclidean
distance transform; lengths are in metres, so they do not depend on the grid's resolution beyond
one cell. Definitions (docs/evaluation.md, *Ranking over many buildings*, repeats them):

- ``area_m2``: free area of that component.
- ``rooms``: a morphological room segmentation (as in Bormann et al., "Room segmentation: survey,
  implementation, and analysis", ICRA 2016): the free space is eroded by ``DOOR_HALF_WIDTH``
  (0.5 m), which cuts every doorway and passage narrower than 1 m; the remaining components with
  at least ``MIN_ROOM_CORE_M2`` (0.25 m^2, a room of about 1.5 x 1.5 m) of eroded area are rooms.
  Corridors wider than 1 m count as rooms, narrower ones and closets do not.
- ``corridor_share``: the share of the free area in passages narrower than ``CORRIDOR_WIDTH``
  (1.5 m): cells not covered by any disc of diameter 1.5 m that fits in the free space (a
  morphological opening). Room corners that such a disc cannot reach add
  (1 - pi/4) * 0.75^2 = 0.12 m^2 per convex corner; doorways count as passage.
- ``loops``: the cycle rank of the navigable free space (cells at least ``robot_radius`` from
  every solid cell; the largest component), i.e. the number of independent ways around an
  obstacle a robot can drive, = the number of its holes. Holes smaller than
  ``MIN_LOOP_OBSTACLE_M`` (1 m along their longer side: pillars, furniture, speckle) are not
  counted. This equals the cycle rank (edges - vertices + 1) of the free-space skeleton.
- ``width_m``, ``height_m``: the bounding box of that component; ``elongation`` their ratio
  (>= 1).
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Dict, Optional

import numpy as np
from scipy import ndimage

__all__ = ["MapFeatures", "map_features", "grid_features", "FEATURE_LABELS",
           "DOOR_HALF_WIDTH", "MIN_ROOM_CORE_M2", "CORRIDOR_WIDTH", "MIN_LOOP_OBSTACLE_M"]

DOOR_HALF_WIDTH = 0.5      # m: erosion that separates rooms (cuts openings < 1 m)
MIN_ROOM_CORE_M2 = 0.25    # m^2 of eroded area for a component to count as a room
CORRIDOR_WIDTH = 1.5       # m: passages narrower than this are corridor
MIN_LOOP_OBSTACLE_M = 1.0  # m: obstacles shorter than this along both axes make no loop
DEFAULT_ROBOT_RADIUS = 0.18

#: Labels of the features used in the report's tables and plots.
FEATURE_LABELS = {
    "area_m2": "free area (m²)",
    "rooms": "rooms (segmentation)",
    "corridor_share": "corridor share (width < 1.5 m)",
    "loops": "loops (cycle rank)",
    "elongation": "elongation (bounding box)",
}


@dataclass(frozen=True)
class MapFeatures:
    """The layout features of one world (see the module docstring)."""

    area_m2: float
    rooms: int
    corridor_share: float
    loops: int
    width_m: float
    height_m: float
    elongation: float

    def as_dict(self) -> Dict[str, float]:
        return asdict(self)


def _largest_component(mask: np.ndarray, structure: Optional[np.ndarray] = None) -> np.ndarray:
    labels, count = ndimage.label(mask, structure=structure)
    if count == 0:
        return np.zeros_like(mask, dtype=bool)
    sizes = np.bincount(labels.ravel())[1:]
    return labels == (int(np.argmax(sizes)) + 1)


def _clearance(free: np.ndarray, resolution: float) -> np.ndarray:
    """Distance (m) from each cell centre to the nearest solid cell centre (the map edge is
    solid)."""
    padded = np.pad(free, 1, constant_values=False)
    return ndimage.distance_transform_edt(padded)[1:-1, 1:-1] * resolution


def _count_rooms(free: np.ndarray, clearance: np.ndarray, resolution: float) -> int:
    core = free & (clearance > DOOR_HALF_WIDTH)
    labels, count = ndimage.label(core, structure=np.ones((3, 3), dtype=bool))
    if count == 0:
        return 0
    sizes = np.bincount(labels.ravel())[1:] * resolution ** 2
    return int(np.sum(sizes >= MIN_ROOM_CORE_M2))


def _corridor_share(free: np.ndarray, clearance: np.ndarray, resolution: float) -> float:
    radius = CORRIDOR_WIDTH / 2.0
    # Opening by a disc: the centres where the disc fits, grown by the disc. A centre fits when
    # its clearance exceeds the radius (clearance is between cell centres, so a cell's half
    # width is added back: a 1.5 m corridor of 30 cells has centres at 0.75 m - half a cell).
    centres = free & (clearance + 0.5 * resolution >= radius)
    if not centres.any():
        return 1.0
    to_centre = ndimage.distance_transform_edt(~centres) * resolution
    covered = free & (to_centre <= radius)
    total = int(free.sum())
    return float(total - int(covered.sum())) / total if total else 0.0


def _count_loops(free: np.ndarray, clearance: np.ndarray, resolution: float,
                 robot_radius: float) -> int:
    navigable = _largest_component(free & (clearance >= robot_radius))
    if not navigable.any():
        return 0
    # Holes: components of the complement (8-connected, the dual of the 4-connected free space)
    # that do not touch the map's edge.
    solid = np.pad(~navigable, 1, constant_values=True)
    labels, count = ndimage.label(solid, structure=np.ones((3, 3), dtype=bool))
    outside = labels[0, 0]
    loops = 0
    for index, box in enumerate(ndimage.find_objects(labels), start=1):
        if box is None or index == outside:
            continue
        extent = max(box[0].stop - box[0].start, box[1].stop - box[1].start) * resolution
        if extent >= MIN_LOOP_OBSTACLE_M:
            loops += 1
    return loops


def grid_features(free_mask: np.ndarray, resolution: float,
                  robot_radius: float = DEFAULT_ROBOT_RADIUS) -> MapFeatures:
    """Features of a boolean free mask (True = free) at ``resolution`` m per cell."""
    free_mask = np.asarray(free_mask, dtype=bool)
    if free_mask.ndim != 2:
        raise ValueError(f"free mask must be 2D, got shape {free_mask.shape}")
    if not (resolution > 0 and math.isfinite(resolution)):
        raise ValueError(f"resolution must be a positive number, got {resolution!r}")
    free = _largest_component(free_mask)
    if not free.any():
        raise ValueError("the map has no free cell")
    clearance = _clearance(free, resolution)
    rows, cols = np.nonzero(free)
    height = (rows.max() - rows.min() + 1) * resolution
    width = (cols.max() - cols.min() + 1) * resolution
    return MapFeatures(
        area_m2=float(free.sum()) * resolution ** 2,
        rooms=_count_rooms(free, clearance, resolution),
        corridor_share=_corridor_share(free, clearance, resolution),
        loops=_count_loops(free, clearance, resolution, robot_radius),
        width_m=float(width), height_m=float(height),
        elongation=float(max(width, height) / min(width, height)))


_CACHE: Dict[tuple, MapFeatures] = {}


def map_features(world_ref, robot_radius: float = DEFAULT_ROBOT_RADIUS) -> MapFeatures:
    """Features of a world (a shipped name, a world file or a ``World``); cached per file."""
    from coexplore.sim.world import World
    from coexplore.sim.importers import load_world
    world = world_ref if isinstance(world_ref, World) else load_world(world_ref)
    key = (str(world.path), world.grid.shape, hash(world.grid.tobytes()), world.resolution,
           robot_radius)
    if key not in _CACHE:
        _CACHE[key] = grid_features(world.free_mask, world.resolution, robot_radius)
    return _CACHE[key]
