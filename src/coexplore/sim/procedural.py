"""Procedurally generated ground-truth grids (office-like rooms and doors) for benchmarks, soak
tests and scale experiments. Deterministic for a given seed; values are 0 (free) and 100 (wall)."""
from __future__ import annotations

import numpy as np


def office_grid(height: int, width: int, seed: int, *, room: int = 80, wall: int = 2, door: int = 20,
                merge_probability: float = 0.15) -> np.ndarray:
    """An ``(height, width) int8`` office: a lattice of ``room``-cell rooms with ``wall``-thick walls,
    one ``door``-cell opening in every inner wall segment (so rooms are reachable by several paths),
    some walls removed to form larger rooms, and a closed outer wall.

    At 0.05 m/cell the defaults give 4 m rooms with 1 m doors.
    """
    if height < 2 * wall + 1 or width < 2 * wall + 1:
        raise ValueError(f"office_grid needs at least {2 * wall + 1} cells per side, got {height}x{width}")
    if room <= door + 2 * wall:
        raise ValueError(f"room ({room}) must exceed door ({door}) plus two walls ({2 * wall})")
    rng = np.random.default_rng(seed)
    grid = np.zeros((height, width), dtype=np.int8)
    rows = list(range(room, height - wall, room))
    cols = list(range(room, width - wall, room))
    for r in rows:
        grid[r:r + wall, :] = 100
    for c in cols:
        grid[:, c:c + wall] = 100
    # Openings: one door per wall segment between two lattice lines; some segments removed entirely.
    edges_r = [0] + rows + [height]
    edges_c = [0] + cols + [width]
    for r in rows:
        for c0, c1 in zip(edges_c[:-1], edges_c[1:]):
            lo, hi = c0 + wall + 1, c1 - door - 1
            if rng.uniform() < merge_probability:
                grid[r:r + wall, c0 + wall:c1] = 0
            elif hi > lo:
                start = int(rng.integers(lo, hi))
                grid[r:r + wall, start:start + door] = 0
    for c in cols:
        for r0, r1 in zip(edges_r[:-1], edges_r[1:]):
            lo, hi = r0 + wall + 1, r1 - door - 1
            if rng.uniform() < merge_probability:
                grid[r0 + wall:r1, c:c + wall] = 0
            elif hi > lo:
                start = int(rng.integers(lo, hi))
                grid[start:start + door, c:c + wall] = 0
    # Lattice crossings stay solid so merged rooms keep their corners.
    for r in rows:
        for c in cols:
            grid[r:r + wall, c:c + wall] = 100
    grid[:wall, :] = 100
    grid[-wall:, :] = 100
    grid[:, :wall] = 100
    grid[:, -wall:] = 100
    return grid


def free_cells_near(grid: np.ndarray, count: int, seed: int) -> np.ndarray:
    """``(count, 2)`` distinct free cells of ``grid`` drawn with ``seed`` (for robot placement)."""
    free = np.argwhere(grid == 0)
    if len(free) < count:
        raise ValueError(f"grid has {len(free)} free cells, fewer than the {count} requested")
    rng = np.random.default_rng(seed)
    return free[rng.choice(len(free), size=count, replace=False)]
