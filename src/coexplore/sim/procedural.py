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


def corridor_grid(height: int, width: int, seed: int, *, corridor: int = 20, wall: int = 20) -> np.ndarray:
    """A maze of ``corridor``-cell corridors between ``wall``-cell walls (randomised depth-first
    carving on a lattice of ``corridor + wall`` cells, plus a few extra openings for loops)."""
    pitch = corridor + wall
    rows, cols = (height - wall) // pitch, (width - wall) // pitch
    if rows < 1 or cols < 1:
        raise ValueError(f"corridor_grid needs at least {pitch + wall} cells per side, got {height}x{width}")
    rng = np.random.default_rng(seed)
    grid = np.full((height, width), 100, dtype=np.int8)

    def carve(r0: int, c0: int, r1: int, c1: int) -> None:
        grid[r0:r1, c0:c1] = 0

    def cell_box(r: int, c: int):
        top, left = wall + r * pitch, wall + c * pitch
        return top, left, top + corridor, left + corridor

    visited = np.zeros((rows, cols), dtype=bool)
    stack = [(int(rng.integers(rows)), int(rng.integers(cols)))]
    visited[stack[0]] = True
    carve(*cell_box(*stack[0]))
    while stack:
        r, c = stack[-1]
        options = [(r + dr, c + dc) for dr, dc in ((1, 0), (-1, 0), (0, 1), (0, -1))
                   if 0 <= r + dr < rows and 0 <= c + dc < cols and not visited[r + dr, c + dc]]
        if not options:
            stack.pop()
            continue
        nr, nc = options[int(rng.integers(len(options)))]
        a, b = cell_box(r, c), cell_box(nr, nc)
        carve(min(a[0], b[0]), min(a[1], b[1]), max(a[2], b[2]), max(a[3], b[3]))
        visited[nr, nc] = True
        stack.append((nr, nc))
    for _ in range(max(1, rows * cols // 8)):  # loops
        r, c = int(rng.integers(rows)), int(rng.integers(cols))
        nr, nc = (r + 1, c) if rng.uniform() < 0.5 else (r, c + 1)
        if nr < rows and nc < cols:
            a, b = cell_box(r, c), cell_box(nr, nc)
            carve(min(a[0], b[0]), min(a[1], b[1]), max(a[2], b[2]), max(a[3], b[3]))
    return grid


def cave_grid(height: int, width: int, seed: int, *, fill: float = 0.45, smoothing: int = 5,
              scale: int = 10) -> np.ndarray:
    """A cave: cellular-automaton smoothing of random rock on a ``scale``-times coarser lattice,
    upsampled, with a closed outer wall. Only the component connected to the largest open area
    stays free (the rest becomes rock) so that every free cell is explorable."""
    from scipy import ndimage

    rng = np.random.default_rng(seed)
    h, w = max(3, height // scale), max(3, width // scale)
    rock = rng.uniform(size=(h, w)) < fill
    for _ in range(smoothing):
        neighbours = ndimage.convolve(rock.astype(np.int8), np.ones((3, 3), dtype=np.int8), mode="constant", cval=1)
        rock = neighbours >= 5
    rock[0, :] = rock[-1, :] = rock[:, 0] = rock[:, -1] = True
    labels, n = ndimage.label(~rock)
    if n == 0:
        raise ValueError(f"cave_grid(seed={seed}) produced no open space; try a lower fill")
    largest = 1 + int(np.argmax(ndimage.sum_labels(np.ones_like(labels), labels, index=np.arange(1, n + 1))))
    open_coarse = labels == largest
    grid = np.where(np.kron(open_coarse, np.ones((scale, scale), dtype=bool)), 0, 100).astype(np.int8)
    out = np.full((height, width), 100, dtype=np.int8)
    out[:min(height, grid.shape[0]), :min(width, grid.shape[1])] = grid[:height, :width]
    out[:2, :] = out[-2:, :] = 100
    out[:, :2] = out[:, -2:] = 100
    return out


#: Generators of :func:`random_grid`, by name.
KINDS = {"rooms": office_grid, "corridors": corridor_grid, "caves": cave_grid}


def random_grid(kind: str, height: int, width: int, seed: int) -> np.ndarray:
    """A procedurally generated ground-truth grid of the given ``kind`` (rooms, corridors, caves)."""
    try:
        generator = KINDS[kind]
    except KeyError:
        raise ValueError(f"unknown world kind {kind!r}; valid: {', '.join(KINDS)}") from None
    return generator(height, width, seed)
