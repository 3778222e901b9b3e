#!/usr/bin/env python3
"""Generate the shipped worlds (maze, office, open) as map_server YAML + PNG.

Deterministic: the same ``--seed`` (default 7) always writes byte-identical files. Every world is
0.05 m per cell, closed by outer walls, with interior walls at least 2 cells thick, and lists
``starts`` for 10 robots (x, y, yaw in metres / radians, map frame; the first N are used for N
robots).

- **maze** (23 x 19 m): a block maze on a 1 m lattice, i.e. 1 m wide corridors separated by 1 m
  thick walls (11 x 9 maze cells), carved by a seeded depth-first search, with a few extra openings
  so that some places can be reached by more than one route, and a 3 x 3 m start hall in the middle.
- **office** (20 x 20 m): two 1.6 m corridors crossing in the middle; each quadrant is split into
  3 x 3 small rooms (about 3 x 3 m, 0.15 m walls). Doors are 0.9 m wide; every room is reachable
  (a seeded spanning tree over rooms and corridors) and extra doors give many rooms several paths.
- **open** (20 x 20 m): open space with small boxes and cylinders (like the "potholes" benchmark
  map), at least 1.2 m apart from each other and 1 m from the walls, start corner kept clear.

Usage: ``/usr/bin/python3 worlds/generate_worlds.py [--seed 7] [--out worlds] [--picture
docs/worlds.png]``
"""
from __future__ import annotations

import argparse
import math
from pathlib import Path
from typing import Callable, Dict, List, Sequence, Tuple

import numpy as np
from PIL import Image

RESOLUTION = 0.05          # metres per cell
FREE, OCCUPIED = 0, 100    # grid values (row 0 at the map origin's y, like nav_msgs)
PIXEL_FREE, PIXEL_OCCUPIED = 254, 0   # what map_saver writes
DEFAULT_SEED = 7

Start = Tuple[float, float, float]


def cells(metres: float) -> int:
    """Length in metres -> number of cells (rounded to the nearest cell)."""
    return int(round(metres / RESOLUTION))


# ---------------------------------------------------------------------------------------------
# maze

def make_maze(rng: np.random.Generator) -> Tuple[np.ndarray, List[Start]]:
    """Block maze 23 x 19 m: 1 m corridors, 1 m walls, seeded DFS plus loops and a start hall."""
    n_cols, n_rows = 11, 9          # maze cells; the lattice has 2n+1 blocks of 1 m per axis
    lattice = np.ones((2 * n_rows + 1, 2 * n_cols + 1), dtype=bool)   # True = wall block

    def open_cell(r: int, c: int) -> None:
        lattice[2 * r + 1, 2 * c + 1] = False

    def open_between(a: Tuple[int, int], b: Tuple[int, int]) -> None:
        lattice[a[0] + b[0] + 1, a[1] + b[1] + 1] = False

    # Iterative depth-first search (recursive backtracker) from the centre cell.
    start = (n_rows // 2, n_cols // 2)
    visited = np.zeros((n_rows, n_cols), dtype=bool)
    visited[start] = True
    open_cell(*start)
    stack = [start]
    while stack:
        r, c = stack[-1]
        neighbours = [(r + dr, c + dc) for dr, dc in ((1, 0), (-1, 0), (0, 1), (0, -1))
                      if 0 <= r + dr < n_rows and 0 <= c + dc < n_cols
                      and not visited[r + dr, c + dc]]
        if not neighbours:
            stack.pop()
            continue
        nxt = neighbours[rng.integers(len(neighbours))]
        visited[nxt] = True
        open_cell(*nxt)
        open_between((r, c), nxt)
        stack.append(nxt)

    # A few loops: remove interior walls between adjacent cells (chosen among the closed ones).
    closed = []
    for r in range(n_rows):
        for c in range(n_cols):
            for dr, dc in ((1, 0), (0, 1)):
                r2, c2 = r + dr, c + dc
                if r2 < n_rows and c2 < n_cols and lattice[r + r2 + 1, c + c2 + 1]:
                    closed.append(((r, c), (r2, c2)))
    for idx in rng.choice(len(closed), size=8, replace=False):
        open_between(*closed[idx])

    # Start hall: the 2 x 2 maze cells around the centre become one 3 x 3 m room.
    r0, c0 = n_rows // 2 - 1, n_cols // 2 - 1
    lattice[2 * r0 + 1:2 * r0 + 4, 2 * c0 + 1:2 * c0 + 4] = False

    block = cells(1.0)
    walls = np.kron(lattice, np.ones((block, block), dtype=bool))
    grid = np.where(walls, OCCUPIED, FREE).astype(np.int8)

    # The hall spans lattice rows/cols [2*r0+1, 2*r0+4) -> metres; 3 x 3 lattice points 1 m apart.
    x0, y0 = 2 * c0 + 1 + 0.5, 2 * r0 + 1 + 0.5
    order = [(1, 1), (0, 1), (2, 1), (1, 0), (1, 2), (0, 0), (2, 2), (2, 0), (0, 2)]
    starts = [(x0 + i, y0 + j, 0.0) for i, j in order]
    return grid, starts


# ---------------------------------------------------------------------------------------------
# office

def make_office(rng: np.random.Generator) -> Tuple[np.ndarray, List[Start]]:
    """Office 20 x 20 m: a corridor cross and 4 x (3 x 3) small rooms with 0.9 m doors."""
    size = cells(20.0)
    outer = cells(0.2)
    wall = 3                              # 0.15 m
    door = cells(0.9)
    corridor_lo, corridor_hi = cells(9.2), cells(10.8)   # both corridors span [9.2, 10.8) m
    grid = np.zeros((size, size), dtype=np.int8)

    def fill(r0: int, r1: int, c0: int, c1: int, value: int) -> None:
        grid[max(r0, 0):min(r1, size), max(c0, 0):min(c1, size)] = value

    # Walls are lines of `wall` cells, given by their first index. Per axis, each half (below and
    # above the corridor) has 4 lines: its outer boundary, two jittered inner splits and the
    # corridor wall; the 3 rooms lie between consecutive lines.
    def split_lines(first: int, last: int) -> List[int]:
        inner = [int(round(first + (last - first) * k / 3.0
                           + rng.uniform(-0.25, 0.25) / RESOLUTION)) for k in (1, 2)]
        return [first, inner[0], inner[1], last]

    lines = {axis: [split_lines(outer - wall, corridor_lo - wall),   # low half
                    split_lines(corridor_hi, size - outer)]           # high half
             for axis in ("x", "y")}

    # Outer walls.
    fill(0, outer, 0, size, OCCUPIED)
    fill(size - outer, size, 0, size, OCCUPIED)
    fill(0, size, 0, outer, OCCUPIED)
    fill(0, size, size - outer, size, OCCUPIED)

    # Rooms: room (quadrant qy, qx, row i, col j) spans between wall lines.
    rooms: Dict[Tuple[int, int, int, int], Tuple[int, int, int, int]] = {}
    for qy in range(2):
        ys = lines["y"][qy]
        for qx in range(2):
            xs = lines["x"][qx]
            for y_line in ys:
                fill(y_line, y_line + wall, xs[0], xs[3] + wall, OCCUPIED)
            for x_line in xs:
                fill(ys[0], ys[3] + wall, x_line, x_line + wall, OCCUPIED)
            for i in range(3):
                for j in range(3):
                    rooms[(qy, qx, i, j)] = (ys[i] + wall, ys[i + 1], xs[j] + wall, xs[j + 1])
    # Door candidates: (node_a, node_b, carve function). Nodes: room keys and "corridor".
    Edge = Tuple[object, object, Callable[[], None]]
    edges: List[Edge] = []

    def door_in_horizontal_wall(row: int, c_lo: int, c_hi: int) -> Callable[[], None]:
        def carve() -> None:
            margin = cells(0.3)
            c = int(rng.integers(c_lo + margin, c_hi - margin - door + 1))
            fill(row, row + wall, c, c + door, FREE)
        return carve

    def door_in_vertical_wall(col: int, r_lo: int, r_hi: int) -> Callable[[], None]:
        def carve() -> None:
            margin = cells(0.3)
            r = int(rng.integers(r_lo + margin, r_hi - margin - door + 1))
            fill(r, r + door, col, col + wall, FREE)
        return carve

    for qy in range(2):
        ys = lines["y"][qy]
        for qx in range(2):
            xs = lines["x"][qx]
            for i in range(3):
                for j in range(3):
                    key = (qy, qx, i, j)
                    r0, r1, c0, c1 = rooms[key]
                    if i < 2:   # wall above room (i, j) towards (i + 1, j)
                        edges.append((key, (qy, qx, i + 1, j),
                                      door_in_horizontal_wall(ys[i + 1], c0, c1)))
                    if j < 2:
                        edges.append((key, (qy, qx, i, j + 1),
                                      door_in_vertical_wall(xs[j + 1], r0, r1)))
                    # Sides facing a corridor: the horizontal corridor is above the low half
                    # (qy == 0, i == 2) and below the high half (qy == 1, i == 0); same for x.
                    if (qy == 0 and i == 2) or (qy == 1 and i == 0):
                        row = ys[3] if qy == 0 else ys[0]
                        edges.append((key, "corridor", door_in_horizontal_wall(row, c0, c1)))
                    if (qx == 0 and j == 2) or (qx == 1 and j == 0):
                        col = xs[3] if qx == 0 else xs[0]
                        edges.append((key, "corridor", door_in_vertical_wall(col, r0, r1)))

    # Seeded spanning tree (randomised Kruskal) guarantees every room is reachable ...
    parent: Dict[object, object] = {}

    def find(a: object) -> object:
        while parent.setdefault(a, a) != a:
            a = parent[a]
        return a

    chosen = np.zeros(len(edges), dtype=bool)
    for idx in rng.permutation(len(edges)):
        a, b, _ = edges[idx]
        ra, rb = find(a), find(b)
        if ra != rb:
            parent[ra] = rb
            chosen[idx] = True
    # ... and extra doors give many rooms more than one way in.
    chosen |= rng.random(len(edges)) < 0.2
    for idx in np.flatnonzero(chosen):
        edges[idx][2]()

    # Starts: along the horizontal corridor's centre line, 1 m apart, nearest the crossing first.
    y = (corridor_lo + corridor_hi) / 2 * RESOLUTION
    xs_m = [10.0, 9.0, 11.0, 8.0, 12.0, 7.0, 13.0, 6.0, 14.0, 5.0]
    starts = [(x, y, 0.0) for x in xs_m]
    return grid, starts


# ---------------------------------------------------------------------------------------------
# open

def make_open(rng: np.random.Generator) -> Tuple[np.ndarray, List[Start]]:
    """Open 20 x 20 m area with small boxes and cylinders scattered (seeded, non-overlapping)."""
    size_m = 20.0
    size = cells(size_m)
    outer = cells(0.2)
    grid = np.zeros((size, size), dtype=np.int8)
    grid[:outer, :] = OCCUPIED
    grid[-outer:, :] = OCCUPIED
    grid[:, :outer] = OCCUPIED
    grid[:, -outer:] = OCCUPIED

    # Starts: two rows of five near the lower-left corner, facing the middle of the map.
    yaw = math.pi / 4
    starts = [(1.5 + i, 1.5 + j, yaw) for i in range(5) for j in range(2)]
    start_zone = (0.0, 0.0, 7.0, 4.0)   # x0, y0, x1, y1 kept free of obstacles

    centres_y, centres_x = (np.indices((size, size)) + 0.5) * RESOLUTION
    placed: List[Tuple[float, float, float]] = []   # (x, y, bounding radius)
    n_target, gap, wall_gap = 32, 1.2, 1.0
    attempts = 0
    while len(placed) < n_target and attempts < 20000:
        attempts += 1
        kind = "box" if rng.random() < 0.5 else "cylinder"
        if kind == "box":
            half_w, half_h = rng.uniform(0.2, 0.45, size=2)
            angle = rng.uniform(0, math.pi)
            radius = math.hypot(half_w, half_h)
        else:
            radius = rng.uniform(0.15, 0.4)
        x, y = rng.uniform(0, size_m, size=2)
        if min(x, y, size_m - x, size_m - y) - radius < 0.2 + wall_gap:
            continue
        zx0, zy0, zx1, zy1 = start_zone
        if zx0 - radius <= x <= zx1 + radius and zy0 - radius <= y <= zy1 + radius:
            continue
        if any(math.hypot(x - px, y - py) < radius + pr + gap for px, py, pr in placed):
            continue
        placed.append((x, y, radius))
        if kind == "box":
            dx, dy = centres_x - x, centres_y - y
            u = dx * math.cos(angle) + dy * math.sin(angle)
            v = -dx * math.sin(angle) + dy * math.cos(angle)
            mask = (np.abs(u) <= half_w) & (np.abs(v) <= half_h)
        else:
            mask = (centres_x - x) ** 2 + (centres_y - y) ** 2 <= radius ** 2
        grid[mask] = OCCUPIED
    return grid, starts


# ---------------------------------------------------------------------------------------------

WORLDS: Dict[str, Callable[[np.random.Generator], Tuple[np.ndarray, List[Start]]]] = {
    "maze": make_maze,
    "office": make_office,
    "open": make_open,
}

DESCRIPTIONS = {
    "maze": "Block maze 23 x 19 m: 1 m corridors, 1 m walls, a few loops, 3 x 3 m start hall.",
    "office": "Office 20 x 20 m: corridor cross, 36 small rooms, 0.9 m doors, several paths.",
    "open": "Open 20 x 20 m space with small boxes and cylinders (like the potholes map).",
}


def write_world(name: str, grid: np.ndarray, starts: Sequence[Start], out_dir: Path,
                seed: int) -> Path:
    """Write ``name.png`` (image row 0 = top = largest y) and ``name.yaml`` into ``out_dir``."""
    pixels = np.where(grid >= 65, PIXEL_OCCUPIED, PIXEL_FREE).astype(np.uint8)
    Image.fromarray(np.flipud(pixels), mode="L").save(out_dir / f"{name}.png", optimize=True)
    height_m, width_m = grid.shape[0] * RESOLUTION, grid.shape[1] * RESOLUTION
    lines = [
        f"# {DESCRIPTIONS[name]}",
        f"# {width_m:g} x {height_m:g} m. Generated by worlds/generate_worlds.py --seed {seed};"
        " regenerate rather than edit.",
        f"image: {name}.png",
        f"resolution: {RESOLUTION}",
        "origin: [0.0, 0.0, 0.0]",
        "negate: 0",
        "occupied_thresh: 0.65",
        "free_thresh: 0.196",
        "mode: trinary",
        "# Robot start poses [x, y, yaw] in the map frame; robot i uses starts[i].",
        "starts:",
    ]
    lines += [f"  - [{x:.2f}, {y:.2f}, {yaw:.4f}]" for x, y, yaw in starts]
    path = out_dir / f"{name}.yaml"
    path.write_text("\n".join(lines) + "\n")
    return path


def draw_picture(grids: Dict[str, Tuple[np.ndarray, List[Start]]], path: Path) -> None:
    """A small side-by-side picture of the worlds with their start poses."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(grids), figsize=(4.0 * len(grids), 4.0))
    for ax, (name, (grid, starts)) in zip(axes, grids.items()):
        h, w = grid.shape
        ax.imshow(grid >= 65, cmap="gray_r", origin="lower",
                  extent=(0, w * RESOLUTION, 0, h * RESOLUTION), interpolation="nearest")
        xs, ys = [s[0] for s in starts], [s[1] for s in starts]
        ax.plot(xs, ys, "o", color="tab:red", markersize=3)
        ax.set_title(f"{name} ({w * RESOLUTION:g} x {h * RESOLUTION:g} m)")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=80)
    plt.close(fig)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=DEFAULT_SEED)
    parser.add_argument("--out", type=Path, default=Path(__file__).resolve().parent,
                        help="output directory (default: this script's directory)")
    parser.add_argument("--picture", type=Path, default=None,
                        help="also draw the worlds into this PNG (e.g. docs/worlds.png)")
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    generated = {}
    for index, (name, make) in enumerate(WORLDS.items()):
        # One independent stream per world, so changing one generator leaves the others alone.
        rng = np.random.default_rng([args.seed, index])
        grid, starts = make(rng)
        generated[name] = (grid, starts)
        print(write_world(name, grid, starts, args.out, args.seed))
    if args.picture is not None:
        draw_picture(generated, args.picture)
        print(args.picture)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
