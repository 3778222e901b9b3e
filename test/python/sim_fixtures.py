"""Hand-made worlds and references for the simulator tests (test_sim_*.py)."""
from __future__ import annotations

import math
from pathlib import Path
from typing import List, Sequence, Tuple

import numpy as np

from coexplore.sim.world import World

RES = 0.05


def make_world(grid: np.ndarray, starts: Sequence[Tuple[float, float, float]] = (),
               resolution: float = RES, origin=(0.0, 0.0, 0.0), name: str = "fixture") -> World:
    """A World from an int8 grid (row 0 at the origin's y)."""
    return World(name=name, path=Path(f"<{name}>"), grid=np.ascontiguousarray(grid, dtype=np.int8),
                 resolution=resolution, origin=tuple(origin), starts=list(starts))


def room(height: int, width: int, wall: int = 2) -> np.ndarray:
    """A closed rectangular room: ``wall``-cell walls around free space."""
    g = np.zeros((height, width), dtype=np.int8)
    g[:wall, :] = g[-wall:, :] = g[:, :wall] = g[:, -wall:] = 100
    return g


def maze_fixture() -> Tuple[np.ndarray, Tuple[float, float], List[Tuple[float, float]]]:
    """A 6 x 6 m serpentine maze with 1 m corridors: (grid, start, goals along the corridors).

    Walls with gaps at alternating ends force the path to wind through every corridor."""
    n = 120
    g = room(n, n, wall=2)
    for k, row in enumerate(range(20, n - 10, 20)):
        g[row:row + 2, :] = 100
        if k % 2 == 0:
            g[row:row + 2, n - 22:n - 2] = 0      # gap at the right end
        else:
            g[row:row + 2, 2:22] = 0              # gap at the left end
    start = (0.6, 0.5)
    goals = [(5.4, 1.5), (0.6, 2.5), (5.4, 5.5), (3.0, 5.5)]
    return g, start, goals


def random_boxes(rng: np.random.Generator, height: int, width: int, n_boxes: int,
                 max_side: int = 12) -> np.ndarray:
    """A closed room with ``n_boxes`` random solid boxes (occupied or unknown-in-the-world)."""
    g = room(height, width)
    for _ in range(n_boxes):
        h, w = rng.integers(2, max_side, size=2)
        r, c = rng.integers(0, height - h), rng.integers(0, width - w)
        g[r:r + h, c:c + w] = 100 if rng.uniform() < 0.8 else -1
    return g


def disc_clear(grid: np.ndarray, x: float, y: float, radius: float, resolution: float = RES) -> bool:
    """Reference: the disc keeps at least ``radius`` (minus 1e-9) from every solid cell's square
    (solid = occupied or unknown; off-grid counts as solid)."""
    cx, cy, rc = x / resolution, y / resolution, radius / resolution
    h, w = grid.shape
    r0, r1 = int(math.floor(cy - rc)) - 1, int(math.floor(cy + rc)) + 1
    c0, c1 = int(math.floor(cx - rc)) - 1, int(math.floor(cx + rc)) + 1
    for r in range(r0, r1 + 1):
        for c in range(c0, c1 + 1):
            solid = not (0 <= r < h and 0 <= c < w) or not (0 <= grid[r, c] < 65)
            if not solid:
                continue
            nx, ny = min(max(cx, c), c + 1), min(max(cy, r), r + 1)
            if math.hypot(nx - cx, ny - cy) < rc - 1e-9:
                return False
    return True


def analytic_room_ranges(x: float, y: float, angles: np.ndarray, x_min: float, x_max: float,
                         y_min: float, y_max: float, range_max: float) -> np.ndarray:
    """Distance from (x, y) inside a box to its boundary along each angle, capped at range_max."""
    dx, dy = np.cos(angles), np.sin(angles)
    with np.errstate(divide="ignore"):
        tx = np.where(dx > 1e-12, (x_max - x) / dx, np.where(dx < -1e-12, (x_min - x) / dx, np.inf))
        ty = np.where(dy > 1e-12, (y_max - y) / dy, np.where(dy < -1e-12, (y_min - y) / dy, np.inf))
    return np.minimum(np.minimum(tx, ty), range_max)


def door_room(gap_cells: int) -> np.ndarray:
    """A 40x100 grid: a free room (cols 1..29), a wall at col 30 with a ``gap_cells`` door, free
    cells behind it (cols 31..79, farther than 2 m from the room) and unknown beyond: the only
    frontier is behind the door. A robot at (0.5 m, 1.0 m) stands in the room."""
    grid = np.full((40, 100), -1, dtype=np.int8)
    grid[1:-1, 1:80] = 0
    grid[0, :80] = grid[-1, :80] = 100
    grid[:, 0] = 100
    grid[:, 30] = 100
    grid[20:20 + gap_cells, 30] = 0
    return grid
