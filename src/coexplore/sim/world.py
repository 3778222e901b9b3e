"""Worlds: ground-truth occupancy grids (docs/simulation.md: World files; docs/worlds.md).

A world file is a map_server map YAML (``image`` PGM/PNG/..., ``resolution``, ``origin``,
``negate``, ``occupied_thresh``, ``free_thresh``, optional ``mode``) plus an optional
``starts: [[x, y, yaw], ...]`` list in metres/radians in the map frame. Any map_server map is
therefore a world; the shipped ones are ``maze``, ``office`` and ``open`` in ``worlds/``.

:class:`World` is a plain type: it knows nothing of files. Reading a world file of any format
(map_server YAML, HouseExpo JSON, Stage ``.world``) and finding the shipped worlds is
:mod:`coexplore.sim.importers` (``load_world``), which builds Worlds; preparing one for a run
(message resolution, start poses, explorable area) is :mod:`coexplore.sim.preparation`.

Grid conventions follow ``nav_msgs/OccupancyGrid`` and map_server exactly: the image's top row is
the grid's last row (row 0 is at the origin's y), values are ``-1`` unknown, ``0`` free and
``100`` occupied. Pixels that map_server would turn into intermediate values (``mode: scale`` or
``raw``) are classified with the project-wide rule: occupied when ``>= 65``, free otherwise. For
the simulator and for coverage, unknown cells of the world count as solid (docs/evaluation.md: The run summary, coverage).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Dict, Iterable, List, Optional, Tuple, Union

import numpy as np
from scipy import ndimage

__all__ = ["World", "WorldError", "OCCUPIED_THRESHOLD", "START_SPACING", "START_CLEARANCE"]

UNKNOWN, FREE, OCCUPIED = -1, 0, 100
OCCUPIED_THRESHOLD = 65          # grid value from which a cell is occupied (docs/frontiers.md)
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
        and every robot lie in the largest 4-connected free component (the one a lidar
        explores). ``rng`` is a numpy Generator or an int seed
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
