"""Worlds: ground-truth occupancy grids loaded from map_server map files (README: World files).

A world file is a map_server map YAML (``image`` PGM/PNG/..., ``resolution``, ``origin``,
``negate``, ``occupied_thresh``, ``free_thresh``, optional ``mode``) plus an optional
``starts: [[x, y, yaw], ...]`` list in metres/radians in the map frame. Any map_server map is
therefore a world; the shipped ones are ``maze``, ``office`` and ``open`` in ``worlds/``.

Grid conventions follow ``nav_msgs/OccupancyGrid`` and map_server exactly: the image's top row is
the grid's last row (row 0 is at the origin's y), values are ``-1`` unknown, ``0`` free and
``100`` occupied. Pixels that map_server would turn into intermediate values (``mode: scale`` or
``raw``) are classified with the project-wide rule: occupied when ``>= 65``, free otherwise. For
the simulator and for coverage, unknown cells of the world count as solid (docs/evaluation.md: The run summary, coverage).
"""
from __future__ import annotations

import math
import os
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Dict, Iterable, List, Optional, Tuple, Union

import numpy as np
import yaml
from PIL import Image, UnidentifiedImageError
from scipy import ndimage

from coexplore import safe_yaml

__all__ = ["World", "WorldError", "load_world", "load_map_server", "shipped_worlds", "worlds_dir",
           "OCCUPIED_THRESHOLD", "START_SPACING", "START_CLEARANCE"]

UNKNOWN, FREE, OCCUPIED = -1, 0, 100
OCCUPIED_THRESHOLD = 65          # grid value from which a cell is occupied (README: The frontier core)
START_SPACING = 1.0              # metres between generated start poses
START_CLEARANCE = 0.5            # metres from any solid cell to the generated group's centre
ROBOT_START_CLEARANCE = 0.3      # metres from any solid cell to each generated start
MODES = ("trinary", "scale", "raw")
START_COMPONENTS = ("any", "largest")
MAX_ORIGIN_M = 1e9               # |origin x, y| bound (metres)
#: Largest world image (pixels = cells), checked from the image header before any pixel is
#: decoded: a 60 kB PNG can claim 100000 x 100000 white pixels (a decompression bomb), and the
#: simulator keeps several grids of the world's size. 16 M cells is 200 x 200 m at 5 cm.
MAX_WORLD_CELLS = 16_000_000

Pose = Tuple[float, float, float]
Cell = Tuple[int, int]


class WorldError(ValueError):
    """A world file (or a request on a world) is invalid; the message names the file and field."""


def worlds_dir() -> Path:
    """The directory holding the shipped worlds.

    ``$COEXPLORE_WORLDS_DIR`` if set, else the package's ``worlds/`` (the repository root is the
    catkin package, three levels above this file), else ``share/coexplore/worlds`` of an
    installed package found through rospkg (optional; rospkg is not rospy).
    """
    env = os.environ.get("COEXPLORE_WORLDS_DIR")
    if env:
        return Path(env)
    local = Path(__file__).resolve().parents[3] / "worlds"
    if local.is_dir():
        return local
    try:  # pragma: no cover - only in an install space
        import rospkg
        return Path(rospkg.RosPack().get_path("coexplore")) / "worlds"
    except Exception:  # noqa: BLE001 - any failure means "not installed"
        return local


def shipped_worlds() -> List[str]:
    """Names of the shipped worlds (YAML files in :func:`worlds_dir`)."""
    directory = worlds_dir()
    return sorted(p.stem for p in directory.glob("*.yaml")) if directory.is_dir() else []


@dataclass
class World:
    """A ground-truth world.

    Attributes:
        name: world name (the YAML file's stem).
        path: the YAML file.
        grid: ``int8`` array ``(H, W)`` of -1 / 0 / 100, row 0 at ``origin``'s y.
        resolution: metres per cell.
        origin: ``(x, y, yaw)`` of cell (0, 0)'s lower-left corner in the map frame.
        starts: the file's start poses ``(x, y, yaw)`` (may be empty).
        image_path: the image the grid was read from.
        start_component: where generated starts go: ``"any"`` (a seeded free point anywhere)
            or ``"largest"`` (only in the largest 4-connected free component: imported plans,
            whose outside or closets may be free too; YAML field ``start_component``).
        meta: what an importer knows about the source (format, rooms, ...), else empty.
        inputs: every file the world was read from (YAML, image, includes, bitmaps), so a
            run's inputs digest changes when any of them does; empty = ``path`` + ``image_path``.
    """

    name: str
    path: Path
    grid: np.ndarray
    resolution: float
    origin: Pose = (0.0, 0.0, 0.0)
    starts: List[Pose] = field(default_factory=list)
    image_path: Optional[Path] = None
    start_component: str = "any"
    meta: Dict[str, Any] = field(default_factory=dict)
    inputs: List[Path] = field(default_factory=list)

    # -- shape and masks -----------------------------------------------------------------------
    @property
    def height(self) -> int:
        """Number of rows."""
        return int(self.grid.shape[0])

    @property
    def width(self) -> int:
        """Number of columns."""
        return int(self.grid.shape[1])

    @property
    def size_m(self) -> Tuple[float, float]:
        """``(width, height)`` in metres."""
        return self.width * self.resolution, self.height * self.resolution

    @property
    def free_mask(self) -> np.ndarray:
        """Boolean ``(H, W)``: ground-truth free cells."""
        return (self.grid >= 0) & (self.grid < OCCUPIED_THRESHOLD)

    @property
    def solid_mask(self) -> np.ndarray:
        """Boolean ``(H, W)``: cells robots and beams cannot pass (occupied or unknown)."""
        return ~self.free_mask

    # -- coordinates ---------------------------------------------------------------------------
    def _to_map_frame(self, x, y):
        """World (map-frame) coordinates -> coordinates in the grid's frame, in metres."""
        ox, oy, yaw = self.origin
        dx, dy = np.asarray(x, dtype=float) - ox, np.asarray(y, dtype=float) - oy
        if yaw == 0.0:
            return dx, dy
        c, s = math.cos(yaw), math.sin(yaw)
        return c * dx + s * dy, -s * dx + c * dy

    def cell_of(self, x, y):
        """Map-frame point -> ``(row, col)`` of the cell containing it (may be out of bounds).

        Scalars give Python ints; arrays give integer arrays of the same shape.
        """
        gx, gy = self._to_map_frame(x, y)
        col = np.floor(gx / self.resolution).astype(np.int64)
        row = np.floor(gy / self.resolution).astype(np.int64)
        if np.ndim(row) == 0:
            return int(row), int(col)
        return row, col

    def point_of(self, row, col):
        """``(row, col)`` -> map-frame ``(x, y)`` of the cell's centre."""
        gx = (np.asarray(col, dtype=float) + 0.5) * self.resolution
        gy = (np.asarray(row, dtype=float) + 0.5) * self.resolution
        ox, oy, yaw = self.origin
        if yaw != 0.0:
            c, s = math.cos(yaw), math.sin(yaw)
            gx, gy = c * gx - s * gy, s * gx + c * gy
        x, y = gx + ox, gy + oy
        if np.ndim(x) == 0:
            return float(x), float(y)
        return x, y

    def in_bounds(self, row: int, col: int) -> bool:
        """Whether ``(row, col)`` lies inside the grid."""
        return 0 <= row < self.height and 0 <= col < self.width

    def is_free_point(self, x: float, y: float) -> bool:
        """Whether the map-frame point lies in a free ground-truth cell."""
        row, col = self.cell_of(x, y)
        return self.in_bounds(row, col) and bool(self.free_mask[row, col])

    # -- explorable space ----------------------------------------------------------------------
    def explorable_mask(self, start_cells: Optional[Iterable[Cell]] = None) -> np.ndarray:
        """Free cells 4-connected (through free cells) to any of ``start_cells``: the
        connectivity a lidar ray has (it steps from a cell to a side neighbour), so cells inside a
        furniture outline drawn with 1-pixel diagonal lines, which 8-connectivity reaches through
        the diagonal gaps between its pixels, are not explorable. (4-connectivity equals
        8-connectivity without corner cutting: a diagonal step between two free side neighbours.)

        ``start_cells`` defaults to the cells of the file's ``starts``. Raises :class:`WorldError`
        for a start cell outside the grid or not free.
        """
        if start_cells is None:
            if not self.starts:
                raise WorldError(f"{self.path}: field 'starts': no starts given, "
                                 "pass start_cells to explorable_mask()")
            start_cells = [self.cell_of(x, y) for x, y, _ in self.starts]
        free = self.free_mask
        labels, _ = ndimage.label(free)   # the default structure: 4-connected
        wanted = set()
        for row, col in start_cells:
            row, col = int(row), int(col)
            if not self.in_bounds(row, col):
                raise WorldError(f"{self.path}: start cell ({row}, {col}) is outside the "
                                 f"{self.height}x{self.width} grid")
            if not free[row, col]:
                raise WorldError(f"{self.path}: start cell ({row}, {col}) is not free")
            wanted.add(int(labels[row, col]))
        return np.isin(labels, sorted(wanted))

    # -- start poses ---------------------------------------------------------------------------
    def starts_for(self, n_robots: int,
                   rng: Union[np.random.Generator, int, None] = None,
                   robot_radius: Optional[float] = None) -> List[Pose]:
        """Start poses for ``n_robots``.

        With ``starts`` in the file: the first ``n_robots`` of them (an error when there are
        fewer). Without: a seeded free point with at least ``START_CLEARANCE`` to any solid cell
        is chosen and the robots are put on a lattice ``START_SPACING`` apart around it (nearest
        lattice points first, each free, ``ROBOT_START_CLEARANCE`` from solid cells and connected
        to the centre), all with one seeded yaw. With ``start_component == "largest"`` the centre
        and every robot lie in the largest 4-connected free component (the one a lidar explores). ``rng`` is a numpy Generator or an int seed
        (default seed 0), so the same seed always gives the same poses.

        Generated starts always fit: the map's edge counts as a wall, and with ``robot_radius``
        each robot's disc keeps clear of every solid cell and of the edge (the clearances grow
        beyond ``ROBOT_START_CLEARANCE`` / ``START_CLEARANCE`` and the spacing beyond
        ``START_SPACING`` when a large radius or a coarse grid needs it).
        """
        if isinstance(n_robots, bool) or not isinstance(n_robots, (int, np.integer)) \
                or n_robots < 1:
            raise WorldError(f"{self.path}: n_robots must be a positive integer, "
                             f"got {n_robots!r}")
        n_robots = int(n_robots)
        if self.starts:
            if n_robots > len(self.starts):
                raise WorldError(f"{self.path}: field 'starts': {n_robots} robots requested "
                                 f"but only {len(self.starts)} starts given")
            return [tuple(map(float, s)) for s in self.starts[:n_robots]]
        if rng is None or isinstance(rng, (int, np.integer)):
            rng = np.random.default_rng(0 if rng is None else int(rng))
        if robot_radius is not None and not (isinstance(robot_radius, (int, float))
                                             and math.isfinite(robot_radius) and robot_radius > 0):
            raise WorldError(f"{self.path}: robot_radius must be a positive number, "
                             f"got {robot_radius!r}")
        return self._generated_starts(n_robots, rng, robot_radius)

    def _generated_starts(self, n_robots: int, rng: np.random.Generator,
                          robot_radius: Optional[float]) -> List[Pose]:
        free = self.free_mask
        # The border counts as a wall: distances are taken on the grid padded with solid cells
        # (else a map white to the edge puts robots half outside it).
        padded = np.pad(free, 1, constant_values=False)
        clearance = ndimage.distance_transform_edt(padded)[1:-1, 1:-1] * self.resolution
        if self.start_component == "largest":
            labels4, count = ndimage.label(free)   # 4-connected, as explorable_mask
            sizes = np.bincount(labels4.ravel(), minlength=count + 1)
            sizes[0] = 0
            labels = np.where(labels4 == int(np.argmax(sizes)), 1, 0)
        else:
            labels, _ = ndimage.label(free, structure=np.ones((3, 3), dtype=bool))
        # Clearance is measured between cell centres, and a lattice point lies anywhere in its
        # cell: a disc there stays off every solid cell's square when the clearance exceeds the
        # radius by two half-diagonals of a cell (plus a rounding margin).
        robot_clearance, centre_clearance, spacing = (ROBOT_START_CLEARANCE, START_CLEARANCE,
                                                      START_SPACING)
        if robot_radius is not None:
            needed = robot_radius + self.resolution * (math.sqrt(2.0) + 0.01)
            robot_clearance = max(robot_clearance, needed)
            centre_clearance = max(centre_clearance, needed)
            spacing = max(spacing, 2.0 * robot_radius + 2.0 * self.resolution)
        candidates = np.argwhere((clearance >= centre_clearance) & (labels > 0))
        if len(candidates) == 0:
            where = (" in the largest free component" if self.start_component == "largest"
                     else "")
            raise WorldError(f"{self.path}: no free point{where} with {centre_clearance:g} m "
                             "clearance to place robots (add 'starts' to the world file)")
        # Lattice offsets (in spacings), nearest first, ties broken by angle for determinism.
        reach = int(math.ceil(math.sqrt(n_robots))) + 2
        offsets = [(i, j) for i in range(-reach, reach + 1) for j in range(-reach, reach + 1)]
        offsets.sort(key=lambda o: (o[0] ** 2 + o[1] ** 2, math.atan2(o[1], o[0])))
        for _ in range(100):
            row, col = candidates[rng.integers(len(candidates))]
            cx, cy = self.point_of(row, col)
            label = labels[row, col]
            poses: List[Pose] = []
            for i, j in offsets:
                x, y = cx + i * spacing, cy + j * spacing
                r, c = self.cell_of(x, y)
                if (self.in_bounds(r, c) and labels[r, c] == label
                        and clearance[r, c] >= robot_clearance):
                    poses.append((float(x), float(y)))
                    if len(poses) == n_robots:
                        yaw = float(rng.uniform(-math.pi, math.pi))
                        return [(x, y, yaw) for x, y in poses]
        raise WorldError(f"{self.path}: could not find room for {n_robots} robots "
                         f"{spacing:g} m apart (add 'starts' to the world file)")


# ---------------------------------------------------------------------------------------------
# loading

def _resolve(name_or_path: Union[str, os.PathLike]) -> Path:
    text = os.fspath(name_or_path)
    candidate = Path(text).expanduser()
    if candidate.is_file():
        return candidate
    shipped = worlds_dir() / f"{text}.yaml"
    if os.sep not in text and not text.endswith((".yaml", ".yml")) and shipped.is_file():
        return shipped
    names = ", ".join(shipped_worlds()) or "none found"
    raise WorldError(f"unknown world {text!r}: not a shipped world ({names}) "
                     "and no such world file")


def _yaml_number(value):
    """A string that reads as a number becomes that number: PyYAML (YAML 1.1) loads exponents
    without a dot or sign, such as ``1e-3`` or ``1.0e6``, as strings, where map_server's yaml-cpp
    reads numbers (also quoted ones)."""
    if isinstance(value, str):
        try:
            return float(value.strip())
        except ValueError:
            return value
    return value


def _number(path: Path, meta: dict, key: str, default=None, positive: bool = False) -> float:
    if key not in meta or meta[key] is None:
        if default is None:
            raise WorldError(f"{path}: field '{key}' is missing")
        return float(default)
    value = _yaml_number(meta[key])
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise WorldError(f"{path}: field '{key}' must be a number, got {value!r}")
    if positive and value <= 0:
        raise WorldError(f"{path}: field '{key}' must be positive, got {value!r}")
    return float(value)


def _pose_list(path: Path, value, key: str, index: Optional[int] = None) -> Pose:
    where = f"'{key}'" if index is None else f"'{key}[{index}]'"
    if isinstance(value, (list, tuple)):
        value = [_yaml_number(v) for v in value]
    if (not isinstance(value, (list, tuple)) or len(value) not in (2, 3)
            or not all(isinstance(v, (int, float)) and not isinstance(v, bool)
                       and math.isfinite(v) for v in value)):
        raise WorldError(f"{path}: field {where} must be [x, y, yaw] (numbers), got {value!r}")
    x, y = float(value[0]), float(value[1])
    yaw = float(value[2]) if len(value) == 3 else 0.0
    return x, y, yaw


def _read_image(path: Path, image_path: Path) -> np.ndarray:
    """Image -> (H, W, C) float array of 0..255 channel values, C in {1, 2, 3, 4}."""
    if not image_path.is_file():
        raise WorldError(f"{path}: field 'image': file {image_path} not found")
    try:
        with warnings.catch_warnings(), Image.open(image_path) as img:
            # PIL warns from 89 M pixels; our own, lower limit below reports it properly.
            warnings.simplefilter("ignore", Image.DecompressionBombWarning)
            width, height = img.size
            if width * height > MAX_WORLD_CELLS:
                raise WorldError(f"{path}: field 'image': {image_path.name} is {width}x{height} "
                                 f"pixels, more than the limit of {MAX_WORLD_CELLS} cells")
            img.load()
            if img.mode in ("I;16", "I;16B", "I;16L", "I"):
                # 16-bit greyscale (e.g. PGM with maxval 65535): scale to 8 bits.
                data = np.asarray(img, dtype=np.float64)
                peak = 65535.0 if data.max() > 255 else 255.0
                return (data * (255.0 / peak))[:, :, None]
            if img.mode == "F":
                return np.asarray(img, dtype=np.float64)[:, :, None]
            if img.mode not in ("L", "LA", "RGB", "RGBA"):
                img = img.convert("RGBA" if "A" in img.getbands() or "transparency" in img.info
                                  else "RGB")
            data = np.asarray(img, dtype=np.float64)
    except WorldError:
        raise
    except Image.DecompressionBombError as exc:   # PIL's own limit, checked in Image.open
        raise WorldError(f"{path}: field 'image': {image_path.name}: more than the limit of "
                         f"{MAX_WORLD_CELLS} cells ({exc})") from None
    except (UnidentifiedImageError, OSError, SyntaxError, ValueError, MemoryError) as exc:
        raise WorldError(f"{path}: field 'image': cannot read {image_path}: {exc}") from None
    if data.ndim == 2:
        data = data[:, :, None]
    return data


def _occupancy(pixels: np.ndarray, mode: str, negate: bool, occupied_thresh: float,
               free_thresh: float) -> np.ndarray:
    """map_server's image_loader rules -> int8 grid in image row order (top row first)."""
    channels = pixels.shape[2]
    has_alpha = channels in (2, 4)
    colour = pixels[:, :, :channels - 1] if has_alpha else pixels
    mean = colour.mean(axis=2)
    alpha = pixels[:, :, -1] if has_alpha else np.full(mean.shape, 255.0)
    if negate:
        mean = 255.0 - mean
    if mode == "raw":
        # raw: the pixel value is the occupancy; values above 100 have no meaning -> unknown.
        values = np.where(mean > 100, UNKNOWN, np.round(mean))
    else:
        occ = (255.0 - mean) / 255.0
        values = np.full(mean.shape, UNKNOWN, dtype=np.float64)
        values[occ > occupied_thresh] = OCCUPIED
        values[occ < free_thresh] = FREE
        if mode == "scale":
            between = (occ <= occupied_thresh) & (occ >= free_thresh) & (alpha >= 1.0)
            ratio = (occ - free_thresh) / max(occupied_thresh - free_thresh, 1e-12)
            values[between] = np.floor(1 + 98 * ratio[between])
    # Project-wide classification: ground truth is -1 / 0 / 100.
    out = np.full(values.shape, UNKNOWN, dtype=np.int8)
    out[(values >= 0) & (values < OCCUPIED_THRESHOLD)] = FREE
    out[values >= OCCUPIED_THRESHOLD] = OCCUPIED
    return out


def load_world(name_or_path: Union[str, os.PathLike], *, resolution: Optional[float] = None,
               wall_thickness: Optional[float] = None) -> World:
    """Load a shipped world by name (``maze``, ``office``, ``open``) or a world file of any
    supported format: map_server YAML, HouseExpo JSON, Stage ``.world`` (README: World sources;
    the format is told by the extension, else by the content, see
    :func:`coexplore.sim.importers.detect_format`).

    ``resolution`` (m per cell, default 0.05) and ``wall_thickness`` (m, default one cell) apply
    to the formats that are rasterised on import (HouseExpo, Stage); a map_server map keeps its
    own resolution and passing them for one is an error. Raises :class:`WorldError` (a
    ``ValueError``) naming the file and field of anything malformed.
    """
    path = _resolve(name_or_path)
    from coexplore.sim.importers import load_source
    return load_source(path, resolution=resolution, wall_thickness=wall_thickness)


def load_map_server(path: Union[str, os.PathLike]) -> World:
    """Load a map_server map YAML (+ optional ``starts`` and ``start_component``).

    Raises :class:`WorldError` (a ``ValueError``) naming the file and field for: a missing or
    unreadable image, missing or non-positive resolution, an invalid origin / thresholds / mode,
    malformed starts, a start outside the map or inside an obstacle, and a map without free space.
    ``negate``, ``occupied_thresh``, ``free_thresh`` and ``mode`` default to map_server's usual
    0, 0.65, 0.196 and ``trinary``.
    """
    path = Path(path)
    try:
        meta = safe_yaml.load_file(path)
    except OSError as exc:
        raise WorldError(f"{path}: cannot read world file: {exc.strerror or exc}") from None
    except safe_yaml.YAMLLimitError as exc:
        raise WorldError(f"{path}: cannot read world file: {exc}") from None
    except yaml.YAMLError as exc:
        raise WorldError(f"{path}: not valid YAML: {exc}") from None
    if not isinstance(meta, dict):
        raise WorldError(f"{path}: expected a map_server YAML mapping with 'image', "
                         "'resolution' and 'origin'")

    image = meta.get("image")
    if not isinstance(image, str) or not image.strip():
        raise WorldError(f"{path}: field 'image' is missing (expected an image file name)")
    resolution = _number(path, meta, "resolution", positive=True)
    if "origin" not in meta:
        raise WorldError(f"{path}: field 'origin' is missing (expected [x, y, yaw])")
    origin = _pose_list(path, meta["origin"], "origin")
    if max(abs(origin[0]), abs(origin[1])) > MAX_ORIGIN_M:
        # beyond this a cell's offset (resolution) is lost in the origin's float precision
        raise WorldError(f"{path}: field 'origin' must lie within {MAX_ORIGIN_M:g} m of 0, "
                         f"got {list(origin)}")
    negate = meta.get("negate", 0)
    if negate not in (0, 1, True, False):
        raise WorldError(f"{path}: field 'negate' must be 0 or 1, got {negate!r}")
    occupied_thresh = _number(path, meta, "occupied_thresh", default=0.65)
    free_thresh = _number(path, meta, "free_thresh", default=0.196)
    if not 0.0 <= free_thresh <= occupied_thresh <= 1.0:
        raise WorldError(f"{path}: fields 'free_thresh'/'occupied_thresh' must satisfy "
                         f"0 <= free_thresh <= occupied_thresh <= 1, got {free_thresh}, "
                         f"{occupied_thresh}")
    mode = meta.get("mode", "trinary")
    if mode not in MODES:
        raise WorldError(f"{path}: field 'mode' must be one of {', '.join(MODES)}, "
                         f"got {mode!r}")

    image_path = Path(image).expanduser()
    if not image_path.is_absolute():
        image_path = path.parent / image_path
    pixels = _read_image(path, image_path)
    grid = np.ascontiguousarray(np.flipud(
        _occupancy(pixels, mode, bool(negate), occupied_thresh, free_thresh)))

    start_component = meta.get("start_component", "any")
    if start_component not in START_COMPONENTS:
        raise WorldError(f"{path}: field 'start_component' must be one of "
                         f"{', '.join(START_COMPONENTS)}, got {start_component!r}")
    source = meta.get("source")
    world = World(name=path.stem, path=path, grid=grid, resolution=resolution,
                  origin=origin, starts=[], image_path=image_path,
                  start_component=start_component,
                  meta=dict(source) if isinstance(source, dict) else {})
    if not world.free_mask.any():
        raise WorldError(f"{path}: field 'image': {image_path.name} has no free space")

    raw_starts = meta.get("starts")
    if raw_starts is not None:
        if not isinstance(raw_starts, (list, tuple)):
            raise WorldError(f"{path}: field 'starts' must be a list of [x, y, yaw], "
                             f"got {raw_starts!r}")
        for index, entry in enumerate(raw_starts):
            x, y, yaw = _pose_list(path, entry, "starts", index)
            row, col = world.cell_of(x, y)
            if not world.in_bounds(row, col):
                w, h = world.size_m
                raise WorldError(f"{path}: field 'starts[{index}]': ({x}, {y}) is outside the "
                                 f"map ({w:g} x {h:g} m from origin {origin[0]:g}, "
                                 f"{origin[1]:g})")
            if not world.free_mask[row, col]:
                what = "an obstacle" if world.grid[row, col] > 0 else "unknown space"
                raise WorldError(f"{path}: field 'starts[{index}]': ({x}, {y}) is inside "
                                 f"{what}")
            world.starts.append((x, y, yaw))
    return world
