"""HouseExpo floor plans (JSON) -> World.

HouseExpo (Li et al. 2019, github.com/TeaganLi/HouseExpo, MIT) stores each house as::

    {"id": "0a1b...", "room_num": 5,
     "bbox": {"min": [x, y], "max": [x, y]},
     "verts": [[x, y], ...],                       # metres
     "room_category": {"kitchen": [[x1, y1, x2, y2], ...], ...}}

``verts`` is one closed outline of the free space. It walks both faces of every inner wall, so an
inner wall is a thin slit of outside space (about 0.1 m in the real plans) cut into the polygon,
and a door is a gap in such a slit. Conversion (docs/worlds.md):

- a cell is free when its centre is inside the outline (even-odd rule) and farther than half the
  wall thickness from it (a centre at exactly that distance stays free on the inside of the
  outline); everything else, the whole outside included, is solid;
- the wall thickness ``W`` is a pen drawn along the outline: each wall face moves ``W / 2`` into
  the free space, so an inner wall becomes its source thickness + ``W`` and a door ``W``
  narrower. ``W`` is at least one cell, so no wall of the source (not even a zero-width slit)
  vanishes at a coarse resolution; doors stay exactly where the source has them;
- the grid covers the outline plus one solid cell on each side, aligned to multiples of the
  resolution in the source's coordinates (the map frame is the plan's frame);
- ``room_category`` boxes are only counted into ``World.meta`` (they overlap and do not describe
  walls).
"""
from __future__ import annotations

import errno

import json
from pathlib import Path
from typing import Any, Dict, Optional

import numpy as np

from coexplore import values

from coexplore.sim.importers.raster import fill_polygons, polygon_edges, stroke_outline
from coexplore.sim.world import (FREE, MAX_ORIGIN_M, MAX_WORLD_CELLS, OCCUPIED, World,
                                 WorldError)

__all__ = ["load_houseexpo", "DEFAULT_RESOLUTION", "MAX_JSON_BYTES"]

DEFAULT_RESOLUTION = 0.05
#: A HouseExpo file is a few kB; refuse to parse more than this (a hostile or wrong file).
MAX_JSON_BYTES = 16 * 1024 * 1024
MAX_VERTS = 1_000_000


def _short(value: Any) -> str:
    return values.shown(value)


def _is_number(value: Any) -> bool:
    # coexplore.values: math.isfinite itself raises on a JSON integer of hundreds of digits
    return values.is_real(value)


def _point(path: Path, value: Any, where: str) -> np.ndarray:
    if (not isinstance(value, (list, tuple)) or len(value) != 2
            or not all(_is_number(v) for v in value)):
        raise WorldError(f"{path}: field '{where}': expected [x, y] (two finite numbers in "
                         f"metres), got {_short(value)}")
    if max(abs(value[0]), abs(value[1])) > MAX_ORIGIN_M:
        raise WorldError(f"{path}: field '{where}': coordinates must lie within "
                         f"{MAX_ORIGIN_M:g} m of 0, got {_short(value)}")
    return np.asarray(value, dtype=np.float64)


def _fast_points(raw: list) -> Optional[np.ndarray]:
    """``raw`` as an ``(N, 2)`` array when every point is two finite, in-range non-bool
    numbers, else None (the slow path then names the offending point)."""
    try:
        if any(type(v) is bool for p in raw for v in p):
            return None
        verts = np.array(raw, dtype=np.float64)
    except (TypeError, ValueError, OverflowError):
        return None
    if verts.ndim != 2 or verts.shape[1] != 2 or not np.isfinite(verts).all() \
            or np.abs(verts).max() > MAX_ORIGIN_M:
        return None
    return verts


def check_options(path: Path, resolution: Optional[float],
                  wall_thickness: Optional[float]) -> tuple:
    """Validated ``(resolution, wall_thickness)`` with defaults (0.05 m, one cell)."""
    res = DEFAULT_RESOLUTION if resolution is None else resolution
    if not _is_number(res) or res <= 0:
        raise WorldError(f"{path}: resolution must be a positive number of metres, got {res!r}")
    wall = res if wall_thickness is None else wall_thickness
    if not _is_number(wall) or wall < 0:
        raise WorldError(f"{path}: wall thickness must be a number of metres >= 0, "
                         f"got {wall!r}")
    return float(res), max(float(wall), float(res))


def _rooms(path: Path, data: Dict[str, Any]) -> Dict[str, int]:
    rooms = data.get("room_category", {})
    if rooms is None:
        return {}
    if not isinstance(rooms, dict):
        raise WorldError(f"{path}: field 'room_category': expected an object "
                         f"{{name: [[x1, y1, x2, y2], ...]}}, got {_short(rooms)}")
    counts: Dict[str, int] = {}
    for name, boxes in rooms.items():
        if not isinstance(boxes, list):
            raise WorldError(f"{path}: field 'room_category.{name}': expected a list of "
                             f"[x1, y1, x2, y2], got {_short(boxes)}")
        for i, box in enumerate(boxes):
            if (not isinstance(box, (list, tuple)) or len(box) != 4
                    or not all(_is_number(v) for v in box)):
                raise WorldError(f"{path}: field 'room_category.{name}[{i}]': expected "
                                 f"[x1, y1, x2, y2] (four numbers), got {_short(box)}")
        counts[str(name)] = len(boxes)
    return counts


def parse_houseexpo(path: Path, text: str) -> Dict[str, Any]:
    """Validated content of a HouseExpo file: ``verts`` as an ``(N, 2)`` array plus metadata."""
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise WorldError(f"{path}: not valid JSON: {exc.msg} at line {exc.lineno} "
                         f"column {exc.colno}") from None
    except RecursionError:
        raise WorldError(f"{path}: not valid JSON: nested too deeply") from None
    if not isinstance(data, dict):
        raise WorldError(f"{path}: expected a HouseExpo JSON object with 'verts', got "
                         f"{type(data).__name__}")
    if "verts" not in data:
        raise WorldError(f"{path}: field 'verts' is missing (expected the outline "
                         "[[x, y], ...] in metres)")
    raw = data["verts"]
    if not isinstance(raw, list) or len(raw) < 3:
        raise WorldError(f"{path}: field 'verts': expected a list of at least 3 [x, y] "
                         f"points, got {_short(raw)}")
    if len(raw) > MAX_VERTS:
        raise WorldError(f"{path}: field 'verts': {len(raw)} points, more than the limit of "
                         f"{MAX_VERTS}")
    verts = _fast_points(raw)
    if verts is None:   # something is wrong: find and name the first bad point
        verts = np.vstack([_point(path, v, f"verts[{i}]") for i, v in enumerate(raw)])
    x, y = verts[:, 0], verts[:, 1]
    area = 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))
    if abs(area) <= 0:
        raise WorldError(f"{path}: field 'verts': the outline encloses no area")
    bbox = data.get("bbox")
    if bbox is not None:
        if not isinstance(bbox, dict) or "min" not in bbox or "max" not in bbox:
            raise WorldError(f"{path}: field 'bbox': expected {{\"min\": [x, y], "
                             f"\"max\": [x, y]}}, got {_short(bbox)}")
        lo, hi = _point(path, bbox["min"], "bbox.min"), _point(path, bbox["max"], "bbox.max")
        if not np.all(lo <= hi):
            raise WorldError(f"{path}: field 'bbox': min {lo.tolist()} exceeds max "
                             f"{hi.tolist()}")
    room_num = data.get("room_num")
    if room_num is not None and (isinstance(room_num, bool) or not isinstance(room_num, int)
                                 or room_num < 0):
        raise WorldError(f"{path}: field 'room_num': expected a whole number >= 0, "
                         f"got {_short(room_num)}")
    plan_id = data.get("id", path.stem)
    if not isinstance(plan_id, (str, int)) or isinstance(plan_id, bool):
        raise WorldError(f"{path}: field 'id': expected a string, got {_short(plan_id)}")
    return {"verts": verts, "id": str(plan_id), "room_num": room_num,
            "rooms": _rooms(path, data), "area": abs(area)}


def rasterise_outline(path: Path, verts: np.ndarray, resolution: float,
                      wall_thickness: float):
    """The outline -> ``(grid, origin)``: int8 grid (0 free, 100 solid), cell (0, 0)'s corner."""
    lo = np.floor(verts.min(axis=0) / resolution) - 1
    hi = np.ceil(verts.max(axis=0) / resolution) + 1
    width, height = int(hi[0] - lo[0]), int(hi[1] - lo[1])
    if width * height > MAX_WORLD_CELLS:
        raise WorldError(f"{path}: the plan is {width}x{height} cells at {resolution:g} m, "
                         f"more than the limit of {MAX_WORLD_CELLS} cells (use a coarser "
                         "resolution)")
    origin = (float(lo[0] * resolution), float(lo[1] * resolution))
    x, y = verts[:, 0], verts[:, 1]
    if np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)) < 0:
        verts = verts[::-1]          # counter-clockwise: the pen's ties fall outside
    edges = polygon_edges([verts])
    inside = fill_polygons(edges, (height, width), origin, resolution)
    inside &= ~stroke_outline(edges, (height, width), origin, resolution, wall_thickness / 2.0)
    grid = np.where(inside, FREE, OCCUPIED).astype(np.int8)
    return grid, origin


def load_houseexpo(path: Path, resolution: Optional[float] = None,
                   wall_thickness: Optional[float] = None) -> World:
    """Read a HouseExpo JSON plan into a World (no starts: they are generated in the largest
    free component, see ``World.starts_for``). Raises :class:`WorldError` naming the file and
    field for malformed content."""
    path = Path(path)
    res, wall = check_options(path, resolution, wall_thickness)
    try:
        from coexplore.paths import read_bytes
        data = read_bytes(path, limit=MAX_JSON_BYTES)
        text = data.decode("utf-8")
    except OSError as exc:
        if exc.errno == errno.EFBIG:
            raise WorldError(f"{path}: more than the limit of {MAX_JSON_BYTES} bytes for a "
                             "HouseExpo plan") from None
        raise WorldError(f"{path}: cannot read world file: {exc.strerror or exc}") from None
    except UnicodeDecodeError as exc:
        raise WorldError(f"{path}: not valid JSON: not UTF-8 text ({exc.reason} at byte "
                         f"{exc.start})") from None
    plan = parse_houseexpo(path, text)
    grid, origin = rasterise_outline(path, plan["verts"], res, wall)
    world = World(name=path.stem, path=path, grid=grid, resolution=res,
                  origin=(origin[0], origin[1], 0.0), starts=[], image_path=None)
    world.start_component = "largest"
    world.meta = {"format": "houseexpo", "id": plan["id"], "room_num": plan["room_num"],
                  "rooms": plan["rooms"], "outline_area_m2": round(plan["area"], 4),
                  "vertices": int(len(plan["verts"])), "wall_thickness": wall}
    if not world.free_mask.any():
        raise WorldError(f"{path}: field 'verts': no free cell at {res:g} m with "
                         f"{wall:g} m walls (the rooms are narrower than the walls)")
    return world
