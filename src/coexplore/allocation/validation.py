"""Input checks shared by every strategy: bad input raises ``ValueError`` naming the problem."""
from __future__ import annotations

from typing import Optional, Union

import numpy as np

RngLike = Union[np.random.Generator, int, np.integer, None]

#: Seed used when a caller passes ``rng=None``: results stay reproducible even then.
DEFAULT_SEED = 0
#: Largest accepted cost weight. Only the ratios of the weights matter; the bound keeps the cost
#: matrix and the Hungarian penalty (N times the largest cost, plus 1) finite and exact enough.
MAX_WEIGHT = 1e6


def check_distances(distances) -> np.ndarray:
    """Return ``distances`` as an ``(N, M) float64`` array, or raise ``ValueError``.

    Entries must be finite and ``>= 0`` or ``+inf`` (unreachable); NaN and negative values are
    rejected.
    """
    try:
        D = np.asarray(distances, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"distances must be a numeric (N, M) array: {exc}") from None
    if D.ndim != 2:
        raise ValueError(f"distances must be a 2-D (robots x frontiers) array, got shape {D.shape}")
    if np.isnan(D).any():
        bad = tuple(int(v) for v in np.argwhere(np.isnan(D))[0])
        raise ValueError(f"distances contain NaN (first at robot, frontier = {bad}); "
                         "use +inf for unreachable frontiers")
    if (D < 0).any():
        bad = tuple(int(v) for v in np.argwhere(D < 0)[0])
        raise ValueError(f"distances must be >= 0 or +inf, got {D[bad]} at robot, frontier = {bad}")
    return D


def check_sizes(sizes, n_frontiers: int) -> np.ndarray:
    """Return frontier ``sizes`` as an ``(M,) float64`` array matching ``n_frontiers``."""
    try:
        S = np.asarray(sizes, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"sizes must be a numeric (M,) array: {exc}") from None
    if S.ndim != 1:
        raise ValueError(f"sizes must be a 1-D array, got shape {S.shape}")
    if S.shape[0] != n_frontiers:
        raise ValueError(f"sizes has {S.shape[0]} entries but distances has {n_frontiers} "
                         "frontier columns")
    if not np.isfinite(S).all():
        raise ValueError("sizes must be finite (no NaN or inf)")
    if (S < 0).any():
        raise ValueError(f"sizes must be >= 0, got {S[S < 0][0]}")
    return S


def check_positions(positions, count: int, what: str) -> np.ndarray:
    """Return ``positions`` as a finite ``(count, 2) float64`` array of x, y (metres)."""
    try:
        P = np.asarray(positions, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{what} must be a numeric ({count}, 2) array: {exc}") from None
    if P.ndim != 2 or P.shape[0] != count or P.shape[1] < 2:
        raise ValueError(f"{what} must have shape ({count}, 2), got {P.shape}")
    P = P[:, :2]
    if not np.isfinite(P).all():
        raise ValueError(f"{what} must be finite")
    return P


def as_rng(rng: RngLike) -> np.random.Generator:
    """A ``numpy.random.Generator`` from a generator, an integer seed, or ``None`` (seed 0)."""
    if isinstance(rng, np.random.Generator):
        return rng
    if rng is None:
        return np.random.default_rng(DEFAULT_SEED)
    if isinstance(rng, (bool, np.bool_)):
        raise ValueError("rng must be a numpy Generator, an integer seed or None, got a bool")
    if isinstance(rng, (int, np.integer)):
        if rng < 0:
            raise ValueError(f"rng seed must be >= 0, got {rng}")
        return np.random.default_rng(int(rng))
    raise ValueError(f"rng must be a numpy Generator, an integer seed or None, got {type(rng).__name__}")


def check_weight(value, name: str) -> float:
    """A weight must be a finite number in ``[0, MAX_WEIGHT]``."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer,
                                                                      np.floating)):
        raise ValueError(f"weight {name!r} must be a number, got {value!r}")
    value = float(value)
    if not np.isfinite(value) or value < 0 or value > MAX_WEIGHT:
        raise ValueError(f"weight {name!r} must be a finite number in [0, {MAX_WEIGHT:g}] (only "
                         f"ratios matter), got {value!r}")
    return value


def check_positive(value, name: str, allow_zero: bool = False) -> float:
    """A strategy parameter that must be a finite positive (or non-negative) number."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer,
                                                                      np.floating)):
        raise ValueError(f"parameter {name!r} must be a number, got {value!r}")
    value = float(value)
    ok = np.isfinite(value) and (value >= 0 if allow_zero else value > 0)
    if not ok:
        bound = ">= 0" if allow_zero else "> 0"
        raise ValueError(f"parameter {name!r} must be a finite number {bound}, got {value!r}")
    return value


def reachable_mask(D: np.ndarray) -> np.ndarray:
    """``True`` where a robot can reach a frontier (finite distance)."""
    return np.isfinite(D)


def optional_positions(positions: Optional[object], count: int, what: str) -> Optional[np.ndarray]:
    """``check_positions`` for optional arguments (``None`` passes through)."""
    return None if positions is None else check_positions(positions, count, what)
