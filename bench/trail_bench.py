#!/usr/bin/python3
"""frontier_node's trails (``~trail_spacing``) over a long run: the per-map cost of freeing the
robots' mapped bodies along their paths. Prints numbers; asserts nothing.

A 100 m office (2000^2 cells at 0.05 m, fixed seed), known out to a wave of 0.45 of its width
from the centre (the rest unknown: frontiers for the cycle), and N robots at 0.45 m/s in it,
their poses sampled every 0.1 s as the node's trail timer does: for the first ``--lap`` minutes
each drives a random walk, then it drives that path back and forth (2 cm of sideways wobble per
pass), as a team does that keeps driving a building's corridors for an hour. After each span of
driving, the freeing of the bodies (FrontierCycle.cleared with ``robot_clear_radius`` 0.25 m, the
config's: what each map's cycle plans on) is timed in this process for three trails, next to one
whole cycle without a trail for scale:
  - none,
  - old: per robot, a point whenever it is ``spacing`` from the robot's last one, consecutive
    equal cells merged (frontier_node before session 10: grows with the distance driven),
  - new: the same samples offered to coexplore.TrailSet, one point per ``spacing``-wide square,
    distinct cells (never more than old; grows with the area driven).
Run: source build/ws/devel/setup.bash && /usr/bin/python3 bench/trail_bench.py [--quick]
"""
from __future__ import annotations

import argparse
import sys
from typing import List, Sequence

import numpy as np

from coexplore._core import FrontierCycle, TrailSet
from coexplore.errors import main_of
from coexplore.frontiers import distance_field
from coexplore.sim.procedural import free_cells_near, office_grid
from frontier_bench import best_of   # bench/ is the script's directory

SEED = 42
RES = 0.05          # m per cell
SPACING = 0.05      # m: config/frontier.yaml's trail_spacing
CLEAR = 0.25        # m: config/frontier.yaml's robot_clear_radius
FOOTPRINT = 0.18    # m: config/frontier.yaml's footprint_radius
SPEED = 0.45        # m/s
PERIOD = 0.1        # s: the node's trail timer


class Walkers:
    """Robots on random walks through the free cells of ``grid`` (metres, row = y / RES) for
    ``lap_steps`` steps, then back and forth along the path each drove."""

    def __init__(self, grid: np.ndarray, n: int, seed: int, lap_steps: int) -> None:
        self.free = grid == 0
        self.rng = np.random.default_rng(seed)
        cells = free_cells_near(grid, n, seed)
        self.xy = (cells[:, ::-1] + 0.5) * RES
        self.heading = self.rng.uniform(-np.pi, np.pi, n)
        self.lap_steps = lap_steps
        self.path: List[np.ndarray] = []
        self.steps = 0

    def step(self) -> np.ndarray:
        """One PERIOD of driving."""
        self.steps += 1
        if self.steps > self.lap_steps:
            k = (self.steps - 1) % (2 * self.lap_steps)
            at = self.path[k if k < self.lap_steps else 2 * self.lap_steps - 1 - k]
            return at + self.rng.uniform(-0.02, 0.02, at.shape)
        # a robot that would enter a wall turns at random instead
        self.heading += self.rng.normal(0.0, 0.15, self.heading.shape)
        d = SPEED * PERIOD * np.stack([np.cos(self.heading), np.sin(self.heading)], axis=1)
        nxt = self.xy + d
        rows, cols = (nxt[:, 1] / RES).astype(int), (nxt[:, 0] / RES).astype(int)
        h, w = self.free.shape
        ok = (rows >= 0) & (cols >= 0) & (rows < h) & (cols < w)
        ok[ok] = self.free[rows[ok], cols[ok]]
        self.xy[ok] = nxt[ok]
        self.heading[~ok] = self.rng.uniform(-np.pi, np.pi, int((~ok).sum()))
        self.path.append(self.xy.copy())
        return self.xy


class DistanceTrails:
    """frontier_node's trails before session 10: per robot, a point every SPACING driven; the
    samples it keeps are those the node now offers to the TrailSet (``offered``)."""

    def __init__(self, n: int) -> None:
        self.points: List[List[Sequence[float]]] = [[] for _ in range(n)]

    def add(self, xy: np.ndarray) -> List[Sequence[float]]:
        """Adds the robots' poses ``xy``; returns those kept (the samples offered)."""
        offered = []
        for trail, (x, y) in zip(self.points, xy):
            if not trail or np.hypot(x - trail[-1][0], y - trail[-1][1]) >= SPACING:
                trail.append((x, y))
                offered.append((x, y))
        return offered

    def cells(self) -> np.ndarray:
        out = []
        for trail in self.points:
            if not trail:
                continue
            c = np.floor(np.asarray(trail)[:, ::-1] / RES).astype(np.int64)
            keep = np.ones(len(c), dtype=bool)
            keep[1:] = (c[1:] != c[:-1]).any(axis=1)   # consecutive equal cells merged
            out.append(c[keep])
        return np.concatenate(out) if out else np.zeros((0, 2), dtype=np.int64)

    def size(self) -> int:
        return sum(len(t) for t in self.points)


def explored_office(n: int) -> np.ndarray:
    """The office, known within a wave of 0.45 n from its most central free cell."""
    truth = office_grid(n, n, SEED)
    free = np.argwhere(truth == 0)
    start = free[np.argmin(((free - n / 2) ** 2).sum(axis=1))]
    known = distance_field(truth, [start]) < 0.45 * n
    known[1:, :] |= known[:-1, :]
    known[:-1, :] |= known[1:, :]
    known[:, 1:] |= known[:, :-1]
    known[:, :-1] |= known[:, 1:]
    return np.where(known, truth, np.int8(-1)).astype(np.int8)


def _main(argv: Sequence[str]) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="500^2 cells, 5 robots, 10 minutes")
    ap.add_argument("--robots", type=int, default=50)
    ap.add_argument("--lap", type=float, default=5.0, help="minutes of random walk per robot")
    ap.add_argument("--minutes", type=float, nargs="+", default=[5, 15, 30, 60])
    args = ap.parse_args(argv)
    n_cells, robots, spans, lap = (500, 5, [2, 5, 10], 2.0) if args.quick else \
        (2000, args.robots, args.minutes, args.lap)
    grid = explored_office(n_cells)
    walkers = Walkers(grid, robots, SEED, int(round(lap * 60.0 / PERIOD)))
    old, new = DistanceTrails(robots), TrailSet(SPACING)
    cycle = FrontierCycle(min_size=10, downsample=4, footprint_radius=FOOTPRINT / RES,
                          view_distance=2.0 / RES, robot_clear_radius=CLEAR / RES)
    print(f"office {n_cells}^2 cells ({n_cells * RES:g} m), {robots} robots at {SPEED} m/s, "
          f"poses every {PERIOD} s, a {lap:g} min random walk then back and forth along it, "
          f"trail_spacing {SPACING} m, robot_clear_radius {CLEAR} m")
    print(f"{'driven':>8} {'points old':>11} {'points new':>11} {'cells old':>10} {'cells new':>10} "
          f"{'free ms: none':>14} {'old':>8} {'new':>8} {'old/new':>8} {'cycle ms':>9}")
    t = 0.0
    for minutes in spans:
        while t < minutes * 60.0 - 1e-9:
            for x, y in old.add(walkers.step()):
                new.add(float(x), float(y))
            t += PERIOD
        cells_new = new.cells(RES, (0.0, 0.0), grid.shape)
        cells_old = old.cells()
        robot_cells = np.floor(walkers.xy[:, ::-1] / RES).astype(np.int64)
        base = best_of(lambda: cycle.cleared(grid, robot_cells), 5)
        with_old = best_of(lambda: cycle.cleared(grid, robot_cells, cells_old), 5)
        with_new = best_of(lambda: cycle.cleared(grid, robot_cells, cells_new), 5)
        whole = best_of(lambda: cycle.run(grid, robot_cells), 1)
        print(f"{minutes:>6g} m {old.size():>11d} {len(new):>11d} {len(cells_old):>10d} "
              f"{len(cells_new):>10d} {base * 1e3:>14.1f} {with_old * 1e3:>8.1f} {with_new * 1e3:>8.1f} "
              f"{with_old / with_new:>7.1f}x {whole * 1e3:>9.0f}")
    return 0


main = main_of("bench/trail_bench.py", _main)


if __name__ == "__main__":
    sys.exit(main())
