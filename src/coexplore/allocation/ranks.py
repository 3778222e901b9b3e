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
    NaN is not a valid input (the cost functions reject it first, ``validation.py``).
    """
    values = np.asarray(values, dtype=np.float64)
    if values.ndim == 0:
        raise ValueError("min_rank needs an array of at least one dimension")
    # One sort for the whole array (scipy's rankdata(method="min", axis=...) ranks column by
    # column in Python: 2-3 s per 300 ticks on a big building). In sorted order an entry's rank is
    # the position of the first entry of its run of equal values.
    v = np.moveaxis(values, axis, 0)
    n = v.shape[0]
    if n == 0 or v.size == 0:
        return np.zeros(values.shape, dtype=np.int64)
    order = np.argsort(v, axis=0, kind="stable")
    ordered = np.take_along_axis(v, order, axis=0)
    starts = np.empty(v.shape, dtype=bool)
    starts[0] = True
    np.not_equal(ordered[1:], ordered[:-1], out=starts[1:])
    positions = np.arange(n, dtype=np.int64).reshape((n,) + (1,) * (v.ndim - 1))
    first = np.where(starts, positions, 0)
    np.maximum.accumulate(first, axis=0, out=first)
    ranks = np.empty(v.shape, dtype=np.int64)
    np.put_along_axis(ranks, order, first, axis=0)
    return np.moveaxis(ranks, 0, axis)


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
