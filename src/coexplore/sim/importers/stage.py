"""Stage worlds (``.world``) -> World, with Stage's own geometry rules (libstage model.cc,
blockgroup.cc, stage.cc; docs/worlds.md):

- every ``model``-based entity that is solid (``obstacle_return`` not 0 or ``ranger_return``
  >= 0; zones, with both off, are skipped) is drawn into the grid: its ``bitmap`` (a pixel is
  occupied when its first channel is <= 127), else its ``block`` polygons, else Stage's default
  block (a rectangle of the model's size). As in Stage, the bounding box of the occupied pixels
  (or of the blocks) is stretched to the model's ``size``, centred on its ``pose`` (+ ``origin``)
  and turned by its yaw, so white margins of a bitmap are cropped; ``boundary 1`` adds a wall
  along the model's box. Nested models are placed relative to their parent. A block's ``z``
  range is ignored: the world is 2D, a table is an obstacle;
- top-level ``position`` models (robots) give ``starts`` (x, y, yaw), in file order; what a
  robot carries is not drawn;
- poses are ``[x y z a]`` (Stage 4) or ``[x y a]`` (Stage 3), angles in degrees unless the world
  sets ``unit_angle "radians"``, lengths in metres unless ``unit_length`` says ``cm`` / ``mm``;
- the grid covers every drawn model at the chosen resolution (default 0.05 m; Stage's own
  ``resolution`` is its ray-tracing step, not a map resolution); everything not drawn is free,
  and the map's edge is a wall (the project's rule, Stage's ``boundary``).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np
from PIL import Image, UnidentifiedImageError

from coexplore.sim.importers.raster import fill_polygons, polygon_edges
from coexplore.sim.importers.stage_worldfile import Entity, Property, parse_worldfile
from coexplore.sim.world import (FREE, MAX_ORIGIN_M, MAX_WORLD_CELLS, OCCUPIED, World,
                                 WorldError)

__all__ = ["load_stage", "DEFAULT_RESOLUTION", "STAGE_PIXEL_THRESHOLD"]

DEFAULT_RESOLUTION = 0.05
#: Stage's polys_from_image_file: a pixel whose first channel is above this is blank.
STAGE_PIXEL_THRESHOLD = 127
#: Stage's boundary blocks are 0.01 m thick; ours are at least one cell.
BOUNDARY_THICKNESS = 0.01
MODEL_DEFAULT_SIZE = (0.1, 0.1)        # libstage/model.cc: size [0.1 0.1 0.1]
LENGTH_UNITS = {"m": 1.0, "cm": 0.01, "mm": 0.001}
ANGLE_UNITS = {"degrees": math.pi / 180.0, "radians": 1.0}
#: Built-in Stage types that are not models which can be walls; their subtrees are not drawn.
NOT_DRAWN = {"position", "ranger", "sensor", "laser", "camera", "fiducial", "blobfinder",
             "gripper", "actuator", "blinkenlight", "bumper", "lightindicator", "wifi",
             "ptz", "sonar", "speech", "window", "gui", "block"}

Transform = Tuple[float, float, float]     # x, y, yaw (radians) of a model frame in the world


@dataclass
class _Units:
    length: float = 1.0
    angle: float = math.pi / 180.0


def _numbers(entity: Entity, name: str, counts: Sequence[int], what: str) -> Optional[List[float]]:
    prop = entity.props.get(name)
    if prop is None:
        return None
    value = prop.value
    if (not isinstance(value, list) or len(value) not in counts
            or not all(isinstance(v, float) and math.isfinite(v) for v in value)):
        raise WorldError(f"{prop.where}: field '{name}' of {entity.label()}: expected "
                         f"{what}, got {value!r}")
    return value


def _pose(entity: Entity, name: str, units: _Units) -> Optional[Transform]:
    value = _numbers(entity, name, (3, 4), "[x y z a] (or Stage 3's [x y a]) numbers")
    if value is None:
        return None
    x, y = value[0] * units.length, value[1] * units.length
    yaw = (value[3] if len(value) == 4 else value[2]) * units.angle
    if max(abs(x), abs(y)) > MAX_ORIGIN_M:
        raise WorldError(f"{entity.props[name].where}: field '{name}' of {entity.label()}: "
                         f"must lie within {MAX_ORIGIN_M:g} m of 0, got {value!r}")
    return x, y, yaw


def _size(entity: Entity, units: _Units) -> Tuple[float, float]:
    value = _numbers(entity, "size", (2, 3), "[x y z] (or [x y]) numbers")
    if value is None:
        return MODEL_DEFAULT_SIZE
    sx, sy = value[0] * units.length, value[1] * units.length
    if sx <= 0 or sy <= 0 or max(sx, sy) > MAX_ORIGIN_M:
        raise WorldError(f"{entity.props['size'].where}: field 'size' of {entity.label()}: "
                         f"x and y must be positive, got {value!r}")
    return sx, sy


def _compose(a: Transform, b: Transform) -> Transform:
    c, s = math.cos(a[2]), math.sin(a[2])
    return a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], a[2] + b[2]


def _flag(entity: Entity, name: str, default: float) -> float:
    value = entity.get(name, default)
    if not isinstance(value, float) or not math.isfinite(value):
        raise WorldError(f"{entity.props[name].where}: field '{name}' of {entity.label()}: "
                         f"expected a number, got {value!r}")
    return value


def _solid(entity: Entity) -> bool:
    return _flag(entity, "obstacle_return", 1.0) != 0 or _flag(entity, "ranger_return", 1.0) >= 0


def _bitmap_pixels(entity: Entity, worldfile: Path) -> Tuple[np.ndarray, Path]:
    """Occupied pixels (bool, image rows top first) of the model's bitmap."""
    prop = entity.props["bitmap"]
    if not isinstance(prop.value, str) or not prop.value.strip():
        raise WorldError(f"{prop.where}: field 'bitmap' of {entity.label()}: expected an "
                         f"image file name, got {prop.value!r}")
    image_path = Path(prop.value).expanduser()
    if not image_path.is_absolute():
        # Stage resolves a bitmap against the directory of the world file it was loaded from.
        image_path = worldfile.parent / image_path
    if not image_path.is_file():
        raise WorldError(f"{prop.where}: field 'bitmap' of {entity.label()}: file "
                         f"{image_path} not found")
    try:
        with Image.open(image_path) as img:
            width, height = img.size
            if width * height > MAX_WORLD_CELLS:
                raise WorldError(f"{prop.where}: field 'bitmap': {image_path.name} is "
                                 f"{width}x{height} pixels, more than the limit of "
                                 f"{MAX_WORLD_CELLS}")
            img.load()
            if img.mode in ("I;16", "I;16B", "I;16L", "I", "F"):
                data = np.asarray(img, dtype=np.float64)
                first = data * (255.0 / 65535.0) if data.max() > 255 else data
            else:
                first = np.asarray(img.convert("RGBA" if img.mode not in ("L", "LA") else "L"))
                first = first[:, :, 0] if first.ndim == 3 else first
    except WorldError:
        raise
    except (UnidentifiedImageError, OSError, SyntaxError, ValueError,
            Image.DecompressionBombError) as exc:
        raise WorldError(f"{prop.where}: field 'bitmap' of {entity.label()}: cannot read "
                         f"{image_path}: {exc}") from None
    return np.asarray(first) <= STAGE_PIXEL_THRESHOLD, image_path


def _blocks(entity: Entity, units: _Units) -> List[np.ndarray]:
    """The model's ``block`` polygons in block coordinates."""
    polys = []
    for child in entity.children:
        if child.base != "block":
            continue
        count = child.get("points")
        if not isinstance(count, float) or count != int(count) or not 3 <= count <= 100_000:
            where = child.props["points"].where if "points" in child.props else child.where
            raise WorldError(f"{where}: field 'points' of block in {entity.label()}: expected "
                             f"a whole number >= 3, got {count!r}")
        pts = []
        for k in range(int(count)):
            value = _numbers(child, f"point[{k}]", (2,), "[x y] numbers")
            if value is None:
                raise WorldError(f"{child.where}: block in {entity.label()}: field "
                                 f"'point[{k}]' is missing ({int(count)} points declared)")
            pts.append([value[0] * units.length, value[1] * units.length])
        polys.append(np.asarray(pts))
    return polys


@dataclass
class _Shape:
    """A drawn model: polygons (world frame) or a bitmap placed by a transform."""
    polygons: List[np.ndarray]
    bitmap: Optional[np.ndarray] = None          # occupied pixels, cropped to their bbox
    frame: Transform = (0.0, 0.0, 0.0)
    size: Tuple[float, float] = (0.0, 0.0)
    thin: bool = False                           # a boundary: cover every cell it touches

    def corners(self) -> np.ndarray:
        if self.bitmap is None:
            return np.vstack(self.polygons)
        sx, sy = self.size[0] / 2, self.size[1] / 2
        local = np.array([[-sx, -sy], [sx, -sy], [sx, sy], [-sx, sy]])
        return _to_world(local, self.frame)


def _to_world(points: np.ndarray, frame: Transform) -> np.ndarray:
    c, s = math.cos(frame[2]), math.sin(frame[2])
    x, y = points[:, 0], points[:, 1]
    return np.column_stack([frame[0] + c * x - s * y, frame[1] + s * x + c * y])


def _fit(polys: List[np.ndarray], size: Tuple[float, float]) -> List[np.ndarray]:
    """Stage's BlockGroup::CalcSize: scale and centre the polygons so their bbox is ``size``."""
    allpts = np.vstack(polys)
    lo, hi = allpts.min(axis=0), allpts.max(axis=0)
    extent = np.maximum(hi - lo, np.finfo(float).eps)
    centre = lo + extent / 2
    scale = np.asarray(size) / extent
    return [(p - centre) * scale for p in polys]


def _collect(entity: Entity, parent: Transform, units: _Units, worldfile: Path,
             shapes: List[_Shape], bitmaps: List[Path]) -> None:
    if entity.base in NOT_DRAWN:
        return
    pose = _pose(entity, "pose", units) or (0.0, 0.0, 0.0)
    frame = _compose(parent, pose)
    if _solid(entity):
        origin = _pose(entity, "origin", units) or (0.0, 0.0, 0.0)
        geom = _compose(frame, origin)
        size = _size(entity, units)
        drawn = False
        if "bitmap" in entity.props:
            occupied, image_path = _bitmap_pixels(entity, worldfile)
            bitmaps.append(image_path)
            rows, cols = np.nonzero(occupied)
            if len(rows):
                crop = occupied[rows.min():rows.max() + 1, cols.min():cols.max() + 1]
                shapes.append(_Shape([], crop, geom, size))
            drawn = True
        blocks = _blocks(entity, units)
        if blocks:
            shapes.append(_Shape([_to_world(p, geom) for p in _fit(blocks, size)]))
            drawn = True
        if not drawn and entity.get("noblocks", 0.0) == 0.0:
            sx, sy = size[0] / 2, size[1] / 2
            rect = np.array([[-sx, -sy], [sx, -sy], [sx, sy], [-sx, sy]])
            shapes.append(_Shape([_to_world(rect, geom)]))
        if _flag(entity, "boundary", 0.0) != 0:
            sx, sy = size[0] / 2, size[1] / 2
            t = BOUNDARY_THICKNESS
            for x0, y0, x1, y1 in ((-sx, -sy, -sx + t, sy), (-sx, -sy, sx, -sy + t),
                                   (-sx, sy - t, sx, sy), (sx - t, -sy, sx, sy)):
                rect = np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]])
                shapes.append(_Shape([_to_world(rect, geom)], thin=True))
    for child in entity.children:
        _collect(child, frame, units, worldfile, shapes, bitmaps)


def _draw_bitmap(grid: np.ndarray, shape: _Shape, origin: Tuple[float, float],
                 res: float) -> None:
    """Cells whose centre falls on an occupied pixel of the stretched bitmap."""
    corners = shape.corners()
    lo = np.floor((corners.min(axis=0) - origin) / res).astype(int)
    hi = np.ceil((corners.max(axis=0) - origin) / res).astype(int)
    c0, r0 = max(lo[0], 0), max(lo[1], 0)
    c1, r1 = min(hi[0], grid.shape[1]), min(hi[1], grid.shape[0])
    if c0 >= c1 or r0 >= r1:
        return
    px = origin[0] + (np.arange(c0, c1) + 0.5) * res - shape.frame[0]
    py = origin[1] + (np.arange(r0, r1) + 0.5) * res - shape.frame[1]
    gx, gy = np.meshgrid(px, py)
    c, s = math.cos(shape.frame[2]), math.sin(shape.frame[2])
    lx, ly = c * gx + s * gy, -s * gx + c * gy            # into the model frame
    bh, bw = shape.bitmap.shape
    u = np.floor((lx / shape.size[0] + 0.5) * bw).astype(np.int64)
    v = np.floor((0.5 - ly / shape.size[1]) * bh).astype(np.int64)   # image rows go down
    inside = (u >= 0) & (u < bw) & (v >= 0) & (v < bh)
    hit = np.zeros(inside.shape, dtype=bool)
    hit[inside] = shape.bitmap[v[inside], u[inside]]
    grid[r0:r1, c0:c1] |= hit


def load_stage(path: Path, resolution: Optional[float] = None,
               wall_thickness: Optional[float] = None) -> World:
    """Read a Stage worldfile into a World; ``starts`` from its top-level position models."""
    path = Path(path)
    if wall_thickness is not None:
        raise WorldError(f"{path}: a Stage world has its own walls; wall thickness applies to "
                         "HouseExpo plans")
    res = DEFAULT_RESOLUTION if resolution is None else resolution
    if isinstance(res, bool) or not isinstance(res, (int, float)) or not math.isfinite(res) \
            or res <= 0:
        raise WorldError(f"{path}: resolution must be a positive number of metres, got {res!r}")
    res = float(res)
    props, entities, files = parse_worldfile(path)
    units = _units(props)
    shapes: List[_Shape] = []
    bitmaps: List[Path] = []
    starts: List[Tuple[float, float, float, Entity]] = []
    for entity in entities:
        if entity.base == "position":
            pose = _pose(entity, "pose", units) or (0.0, 0.0, 0.0)
            yaw = math.atan2(math.sin(pose[2]), math.cos(pose[2]))
            starts.append((pose[0], pose[1], yaw, entity))
        else:
            _collect(entity, (0.0, 0.0, 0.0), units, path, shapes, bitmaps)
    if not shapes:
        raise WorldError(f"{path}: no floorplan: expected a model with a 'bitmap' (or blocks), "
                         "e.g. floorplan ( bitmap \"map.png\" size [20 20 1] )")
    corners = np.vstack([s.corners() for s in shapes])
    # (a millionth of a cell of slack: a model turned by 90 degrees has corners at 3.0000000004)
    lo = np.floor(corners.min(axis=0) / res + 1e-6)
    hi = np.ceil(corners.max(axis=0) / res - 1e-6)
    width, height = int(hi[0] - lo[0]), int(hi[1] - lo[1])
    if width * height > MAX_WORLD_CELLS:
        raise WorldError(f"{path}: the world is {width}x{height} cells at {res:g} m, more than "
                         f"the limit of {MAX_WORLD_CELLS} cells (use a coarser resolution)")
    origin = (float(lo[0] * res), float(lo[1] * res))
    solid = np.zeros((height, width), dtype=bool)
    for shape in shapes:
        if shape.bitmap is not None:
            _draw_bitmap(solid, shape, origin, res)
        else:
            # only the cells of the shape's bounding box (a world has many small models)
            corners = shape.corners()
            c0, r0 = np.maximum(np.floor((corners.min(axis=0) - origin) / res).astype(int), 0)
            c1, r1 = np.ceil((corners.max(axis=0) - origin) / res).astype(int) + 1
            c1, r1 = min(c1, width), min(r1, height)
            if c0 >= c1 or r0 >= r1:
                continue
            sub_origin = (origin[0] + c0 * res, origin[1] + r0 * res)
            mask = fill_polygons(polygon_edges(shape.polygons), (r1 - r0, c1 - c0), sub_origin,
                                 res)
            if shape.thin or not mask.any():
                # thin parts (boundaries, 1 cm blocks) still cover the cells they touch
                mask |= _touched(shape.polygons, mask.shape, sub_origin, res)
            solid[r0:r1, c0:c1] |= mask
    grid = np.where(solid, OCCUPIED, FREE).astype(np.int8)
    world = World(name=path.stem, path=path, grid=grid, resolution=res,
                  origin=(origin[0], origin[1], 0.0), starts=[],
                  image_path=bitmaps[0] if bitmaps else None)
    world.start_component = "largest"
    world.inputs = list(dict.fromkeys(files + bitmaps))
    world.meta = {"format": "stage", "models": len(shapes), "bitmaps": [p.name for p in bitmaps],
                  "robots": len(starts)}
    free = world.free_mask
    if not free.any():
        raise WorldError(f"{path}: no free space at {res:g} m")
    for x, y, yaw, entity in starts:
        row, col = world.cell_of(x, y)
        where = entity.props["pose"].where if "pose" in entity.props else entity.where
        if not world.in_bounds(row, col):
            raise WorldError(f"{where}: field 'pose' of {entity.label()}: ({x:g}, {y:g}) is "
                             "outside the floorplan")
        if not free[row, col]:
            raise WorldError(f"{where}: field 'pose' of {entity.label()}: ({x:g}, {y:g}) is "
                             "inside a wall")
        world.starts.append((float(x), float(y), float(yaw)))
    return world


def _touched(polygons: List[np.ndarray], shape: Tuple[int, int], origin: Tuple[float, float],
             res: float) -> np.ndarray:
    """Cells containing a polygon's vertices or points along its edges (every half cell)."""
    out = np.zeros(shape, dtype=bool)
    for poly in polygons:
        ring = np.vstack([poly, poly[:1]])
        for a, b in zip(ring[:-1], ring[1:]):
            steps = max(int(math.ceil(np.hypot(*(b - a)) / (res / 2))), 1)
            t = np.linspace(0.0, 1.0, steps + 1)[:, None]
            pts = a + t * (b - a)
            cols = np.floor((pts[:, 0] - origin[0]) / res).astype(int)
            rows = np.floor((pts[:, 1] - origin[1]) / res).astype(int)
            ok = (rows >= 0) & (rows < shape[0]) & (cols >= 0) & (cols < shape[1])
            out[rows[ok], cols[ok]] = True
    return out


def _units(props: Dict[str, Property]) -> _Units:
    units = _Units()
    for name, table, attr in (("unit_length", LENGTH_UNITS, "length"),
                              ("unit_angle", ANGLE_UNITS, "angle")):
        prop = props.get(name)
        if prop is None:
            continue
        if prop.value not in table:
            raise WorldError(f"{prop.where}: field '{name}': expected one of "
                             f"{', '.join(repr(k) for k in table)}, got {prop.value!r}")
        setattr(units, attr, table[prop.value])
    return units
