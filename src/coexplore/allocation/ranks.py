"""Ranks of Alg. 1 (lines 5-13): robot ranks per frontier (Ra) and frontier size ranks (Rs).

Both use *competition* ("min") ranking: an entry's rank is the number of entries strictly better
than it, so ties share the lower rank, as in MinPos (Bautin et al. 2012), where a robot's rank
for a frontier is the number of robots closer to it.
"""
from __future__ import annotations

import numpy as np
from scipy.stats import rankdata


def min_rank(values: np.ndarray, axis: int = 0) -> np.ndarray:
    """Competition rank of ``values`` along ``axis``, ascending: 0 for the smallest.

    ``rank = number of entries along the axis that are strictly smaller``; equal values
    (including ``+inf`` with ``+inf``) share the lower rank. Returns ``int64`` of the same shape.
    NaN is not a valid input (the cost functions reject it first, ``validation.py``).
    """
    values = np.asarray(values, dtype=np.float64)
    # scipy's "min" method is exactly competition ranking, 1-based
    return rankdata(values, method="min", axis=axis).astype(np.int64) - 1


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
