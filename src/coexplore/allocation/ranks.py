"""Ranks of Alg. 1 (lines 5-13): robot ranks per frontier (Ra) and frontier size ranks (Rs).

Both use *competition* ("min") ranking: an entry's rank is the number of entries strictly better
than it, so ties share the lower rank, as in MinPos (Bautin et al. 2012), where a robot's rank
for a frontier is the number of robots closer to it.
"""
from __future__ import annotations

import numpy as np


def min_rank(values: np.ndarray, axis: int = 0) -> np.ndarray:
    """Competition rank of ``values`` along ``axis``, ascending: 0 for the smallest.

    ``rank = number of entries along the axis that are strictly smaller``; equal values
    (including ``+inf`` with ``+inf``) share the lower rank. Returns ``int64`` of the same shape.
    """
    values = np.asarray(values, dtype=np.float64)
    # Rank along the last axis of a contiguous copy: sorting contiguous rows is several times
    # faster than sorting strided columns.
    rows = np.ascontiguousarray(np.moveaxis(values, axis, -1))
    shape = rows.shape
    rows = rows.reshape(-1, shape[-1]) if rows.size else rows.reshape(0, shape[-1])
    n_rows, n = rows.shape
    ranks = np.empty((n_rows, n), dtype=np.int64)
    if n and n_rows:
        order = np.argsort(rows, axis=1, kind="stable")
        ordered = np.take_along_axis(rows, order, axis=1)
        # A run of equal values starts where the sorted value changes; every member of the run
        # gets the position of its first element.
        starts_run = np.ones((n_rows, n), dtype=bool)
        starts_run[:, 1:] = ordered[:, 1:] != ordered[:, :-1]
        run_start = np.where(starts_run, np.arange(n, dtype=np.int64), 0)
        np.maximum.accumulate(run_start, axis=1, out=run_start)
        ranks[np.arange(n_rows)[:, None], order] = run_start
    return np.moveaxis(ranks.reshape(shape), -1, axis)


def robot_ranks(distances: np.ndarray) -> np.ndarray:
    """Ra (N x M): for each frontier j the rank of robot i among the robots by ``D[:, j]``.

    0 = closest robot; ties share the lower rank; an unreachable entry (``inf``) ranks behind
    every reachable one of its column (all unreachable robots of a column share that rank).
    """
    return min_rank(distances, axis=0)


def size_ranks(sizes: np.ndarray) -> np.ndarray:
    """Fs (M,): rank of each frontier by size, descending: 0 = largest, ties share the lower rank."""
    sizes = np.asarray(sizes, dtype=np.float64)
    return min_rank(-sizes, axis=0)


def size_rank_matrix(sizes: np.ndarray, n_robots: int) -> np.ndarray:
    """Rs (N x M): every row equals :func:`size_ranks` (Alg. 1 lines 11-13)."""
    fs = size_ranks(sizes)
    return np.broadcast_to(fs, (n_robots, fs.shape[0])).copy()
