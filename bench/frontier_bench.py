#!/usr/bin/python3
"""Frontier extraction and wavefront distance benchmark (issue 2). Prints numbers; asserts nothing.

Office-like maps of 400^2, 2000^2 and 4000^2 cells (fixed seed), explored up to a wave of radius
0.45 n from the centre so that a long frontier borders the unknown rest. Timed in one process:
  - frontier extraction: C++ core vs a scipy.ndimage reference,
  - wavefront distances robot -> frontier goals for 1, 5 and 50 robots vs scikit-image's
    graph.MCP_Geometric (what the authors' code used), the reference timed on fewer robots,
  - one full frontier-node cycle (frontiers + distances for 5 robots) on 400^2,
  - the accuracy of distance_downsample 2, 4 and 8 against full resolution (--downsample-only).
Run: source build/ws/devel/setup.bash && /usr/bin/python3 bench/frontier_bench.py [--quick]
"""
from __future__ import annotations

import argparse
import sys
import time
from typing import Optional, Sequence

import numpy as np
from scipy import ndimage

from coexplore.errors import main_of
from coexplore.frontiers import distance_field, find_frontiers, frontiers_with_distances, wavefront_distances
from coexplore.sim.procedural import free_cells_near, office_grid

SEED = 42


def explored_map(n: int) -> np.ndarray:
    truth = office_grid(n, n, SEED)
    centre = np.argwhere(truth == 0)
    start = centre[np.argmin(((centre - n / 2) ** 2).sum(axis=1))]
    field = distance_field(truth, [start])
    known = ndimage.binary_dilation(field < 0.45 * n, structure=np.ones((3, 3)))
    return np.where(known, truth, np.int8(-1)).astype(np.int8)


def scipy_frontiers(grid: np.ndarray, min_size: int):
    free = (grid >= 0) & (grid < 65)
    pad = np.pad(grid < 0, 1, constant_values=False)
    cells = free & (pad[:-2, 1:-1] | pad[2:, 1:-1] | pad[1:-1, :-2] | pad[1:-1, 2:])
    labels, n = ndimage.label(cells, structure=np.ones((3, 3)))
    sizes = ndimage.sum_labels(cells, labels, index=np.arange(1, n + 1))
    centroids = ndimage.center_of_mass(cells, labels, index=np.arange(1, n + 1))
    return [(s, c) for s, c in zip(sizes, centroids) if s >= min_size]


def best_of(fn, repeat: int) -> float:
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def mcp_distances(grid: np.ndarray, sources, targets) -> np.ndarray:
    from skimage.graph import MCP_Geometric
    costs = np.where((grid >= 0) & (grid < 65), 1.0, np.inf)
    out = np.empty((len(sources), len(targets)))
    for i, s in enumerate(sources):
        mcp = MCP_Geometric(costs, fully_connected=True)
        cum, _ = mcp.find_costs(starts=[tuple(s)], ends=[tuple(t) for t in targets], find_all_ends=True)
        out[i] = cum[targets[:, 0], targets[:, 1]]
    return out


def _main(argv: Sequence[str]) -> Optional[int]:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="only 400^2 and 2000^2")
    parser.add_argument("--downsample-only", action="store_true",
                        help="only the distance_downsample accuracy rows")
    args = parser.parse_args(argv)
    sizes = [400, 2000] if args.quick else [400, 2000, 4000]
    if args.downsample_only:
        for n in sizes:
            grid = explored_map(n)
            targets = np.array([f.goal for f in find_frontiers(grid, min_size=10)])
            robots = free_cells_near(np.where(grid == 0, 0, 100).astype(np.int8), 50, SEED)[:5]
            downsample_accuracy(n, grid, robots, targets)
        return
    warm = explored_map(100)
    mcp_distances(warm, np.argwhere(warm == 0)[:1], np.argwhere(warm == 0)[-2:])  # import and warm up skimage
    print(f"{'map':>10} {'what':<34} {'time':>11} {'rate':>16} {'reference':>11} {'ratio':>7}")
    for n in sizes:
        grid = explored_map(n)
        known_free = int(((grid >= 0) & (grid < 65)).sum())
        repeat = 5 if n <= 2000 else 3
        t_core = best_of(lambda: find_frontiers(grid, min_size=10), repeat)
        t_ref = best_of(lambda: scipy_frontiers(grid, 10), max(1, repeat - 2))
        frontiers = find_frontiers(grid, min_size=10)
        print(f"{n:>5}^2    {'frontier extraction':<34} {t_core * 1e3:>8.2f} ms {n * n / t_core / 1e6:>10.1f} Mc/s"
              f" {t_ref * 1e3:>8.1f} ms {t_ref / t_core:>6.1f}x   ({len(frontiers)} frontiers)")
        targets = np.array([f.goal for f in frontiers])
        robots_all = free_cells_near(np.where(grid == 0, 0, 100).astype(np.int8), 50, SEED)
        t_field = best_of(lambda: distance_field(grid, robots_all[:1]), repeat)
        print(f"{n:>5}^2    {'full wave (distance_field, 1 src)':<34} {t_field * 1e3:>8.2f} ms"
              f" {known_free / t_field / 1e6:>10.1f} Mc/s")
        for k in (1, 5, 50):
            robots = robots_all[:k]
            t = best_of(lambda: wavefront_distances(grid, robots, targets), 1 if k == 50 else repeat)
            per = t / k
            ref_k = 1 if n > 400 else min(k, 5)
            if k == 1 or (n == 400 and k == 5):
                t_mcp = best_of(lambda: mcp_distances(grid, robots[:ref_k], targets), 1) / ref_k
                ratio = f"{t_mcp / per:>6.1f}x"
                ref = f"{t_mcp * 1e3:>8.1f} ms"
            else:
                ratio, ref = "", ""
            print(f"{n:>5}^2    {f'wavefront {k:>2} robots x {len(targets)} frontiers':<34} {t * 1e3:>8.2f} ms"
                  f" {known_free / per / 1e6:>10.1f} Mc/s {ref:>11} {ratio:>7}")
        if n == 400:
            robots = robots_all[:5]
            t_cycle = best_of(lambda: frontiers_with_distances(grid, robots, min_size=10), 20)
            print(f"{n:>5}^2    {'full cycle, 5 robots':<34} {t_cycle * 1e3:>8.2f} ms")
        downsample_accuracy(n, grid, robots_all[:5], targets)


def downsample_accuracy(n: int, grid: np.ndarray, robots, targets) -> None:
    """distance_downsample 2, 4, 8 (include/coexplore/block_graph.h) against full resolution:
    the time of one call (the block graph built from scratch, then 5 searches), the excess over
    the fine distances (never negative: the layer's distances are real path lengths) and any
    pair whose reachability differs (must be 0)."""
    full = wavefront_distances(grid, robots, targets)
    for factor in (2, 4, 8):
        t = best_of(lambda: wavefront_distances(grid, robots, targets, downsample=factor), 1)
        coarse = wavefront_distances(grid, robots, targets, downsample=factor)
        differ = int((np.isfinite(full) != np.isfinite(coarse)).sum())
        both = np.isfinite(full) & np.isfinite(coarse) & (full > 20)
        excess = coarse[both] - full[both]
        rel = excess / full[both]
        print(f"{n:>5}^2    {f'downsample {factor}, 5 robots':<34} {t * 1e3:>8.2f} ms"
              f"   excess mean {rel.mean():.4f} p95 {np.percentile(rel, 95):.4f} max {rel.max():.4f}"
              f" ({excess.max():.1f} cells), min {excess.min():.2f}; reachability differs {differ}/{full.size}")


main = main_of("bench/frontier_bench.py", _main)


if __name__ == "__main__":
    sys.exit(main())
