"""Normalisation and the weighted cost matrix X of Alg. 1 (lines 14-18).

``X = w_size * Rs/max(Rs) + w_rank * Ra/max(Ra) + w_dist * D/max_finite(D)``, optionally plus
nextFrontier's two terms (:func:`gain_term`, :func:`spread_term`; issue 25's combined family):
``+ w_gain * (1 - S/Smax) + w_spread * (1 - min(C, Dmax)/Dmax)``.

Every reachable entry of X lies in ``[0, w_size + w_rank + w_dist]``. Unreachable entries
(``D = inf``) get :func:`unreachable_cost`, a finite value larger than the total of any set of
at most N reachable entries, so a minimum-cost assignment uses as few of them as possible (and
the strategies never send a robot to one).
"""
from __future__ import annotations

import numpy as np

from coexplore.allocation.ranks import robot_ranks, size_rank_matrix
from coexplore.allocation.validation import check_distances, check_sizes, check_weight


def normalise_by_max(values: np.ndarray) -> np.ndarray:
    """``values / max(values)`` when that maximum is > 0, else ``values`` unchanged (as float)."""
    values = np.asarray(values, dtype=np.float64)
    if values.size == 0:
        return values.copy()
    peak = float(values.max())
    return values / peak if peak > 0 else values.copy()


def normalise_distances(distances: np.ndarray) -> np.ndarray:
    """``D / (largest finite entry of D)`` when that is > 0; ``inf`` entries stay ``inf``."""
    D = np.asarray(distances, dtype=np.float64)
    finite = np.isfinite(D)
    if not finite.any():
        return D.copy()
    peak = float(D[finite].max())
    return D / peak if peak > 0 else D.copy()


def unreachable_cost(n_robots: int, max_entry: float) -> float:
    """Cost given to unreachable pairs and mock columns.

    Strictly larger than any sum of ``n_robots`` entries each at most ``max_entry``, so
    minimising the total first minimises how many of these entries an assignment uses.
    """
    return float(max(n_robots, 1) * max(max_entry, 0.0) + 1.0)


def penalise_unreachable(cost: np.ndarray, reachable: np.ndarray, max_entry: float) -> np.ndarray:
    """Replace entries where ``reachable`` is False by :func:`unreachable_cost` (a copy)."""
    out = np.array(cost, dtype=np.float64, copy=True)
    out[~reachable] = unreachable_cost(out.shape[0], max_entry)
    return out


def nearest_other_robot_distance(D: np.ndarray) -> np.ndarray:
    """``C[i, j] = min_{k != i} D[k, j]``: how far frontier j is from the closest *other* robot
    (``inf`` with a single robot or when no other robot reaches j)."""
    n, m = D.shape
    if n < 2:
        return np.full((n, m), np.inf)
    two_smallest = np.partition(D, 1, axis=0)[:2]
    closest_robot = np.argmin(D, axis=0)
    C = np.broadcast_to(two_smallest[0], (n, m)).copy()
    C[closest_robot, np.arange(m)] = two_smallest[1]
    return C


def gain_term(S: np.ndarray) -> np.ndarray:
    """nextFrontier's information-gain cost ``1 - S/Smax`` per frontier (0 for the largest; all
    0 when every size is 0)."""
    s_max = float(S.max()) if S.size else 0.0
    return 1.0 - (S / s_max if s_max > 0 else np.zeros_like(S, dtype=np.float64))


def spread_term(D: np.ndarray) -> np.ndarray:
    """nextFrontier's coordination cost ``1 - min(C, Dmax)/Dmax`` (N, M), C from
    :func:`nearest_other_robot_distance`: 0 for a frontier as far from the other robots as
    anything is, 1 for one another robot stands on. ``Dmax``: the largest finite entry of D."""
    reachable = np.isfinite(D)
    d_max = float(D[reachable].max()) if reachable.any() else 0.0
    scale = d_max if d_max > 0 else 1.0
    return 1.0 - np.minimum(nearest_other_robot_distance(D), d_max) / scale


def cost_matrix(distances, sizes, w_size: float = 1.0, w_rank: float = 1.0,
                w_dist: float = 1.0) -> np.ndarray:
    """The (N, M) cost matrix X of Alg. 1 before padding with mock columns.

    ``distances``: (N, M) path lengths (any unit), ``+inf`` unreachable. ``sizes``: (M,) frontier
    sizes (cells). Ra ranks robots per frontier (unreachable ranks last), Rs ranks frontiers by
    size (0 = largest); D, Ra and Rs are each divided by their maximum when it is > 0 (D by its
    largest finite entry). ``X = w_size*Rs + w_rank*Ra + w_dist*D``; unreachable entries get
    :func:`unreachable_cost`. coExplore is (1, 1, 1), co122 of the paper is (2, 1, 2).
    """
    D = check_distances(distances)
    S = check_sizes(sizes, D.shape[1])
    weights = (check_weight(w_size, "size"), check_weight(w_rank, "rank"),
               check_weight(w_dist, "dist"))
    return weighted_cost(D, S, *weights)


def weighted_cost(D: np.ndarray, S: np.ndarray, w_size: float, w_rank: float,
                  w_dist: float, w_gain: float = 0.0, w_spread: float = 0.0) -> np.ndarray:
    """:func:`cost_matrix` on already validated inputs, plus ``w_gain`` times
    :func:`gain_term` and ``w_spread`` times :func:`spread_term` when they are > 0."""
    n, m = D.shape
    if n == 0 or m == 0:
        return np.zeros((n, m), dtype=np.float64)
    reachable = np.isfinite(D)
    Ra = normalise_by_max(robot_ranks(D))
    Rs = normalise_by_max(size_rank_matrix(S, n))
    Dn = np.where(reachable, normalise_distances(D), 0.0)
    X = w_size * Rs + w_rank * Ra + w_dist * Dn
    if w_gain > 0:
        X = X + w_gain * gain_term(S)[None, :]
    if w_spread > 0:
        X = X + w_spread * np.where(reachable, spread_term(D), 0.0)
    return penalise_unreachable(X, reachable, w_size + w_rank + w_dist + w_gain + w_spread)
