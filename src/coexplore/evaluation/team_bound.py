"""A multi-robot lower bound (issue 14, item 4): cells that one robot cannot see close together.

The single-cell bound of :mod:`coexplore.evaluation.bounds` is the time to *see the last cell*; it
hardly depends on the number of robots. This one counts that the robots must share the work.
(A work bound "explorable area / (robots x 2 x range x speed)" says nothing here: the lidar's
disc, pi * 10.6^2 = 353 m^2 per robot, is larger than any shipped world's explorable area, so
the area a team can have seen at t = 0 already exceeds what there is.)

Witnesses. Take explorable cells c_1 .. c_M and, for each, m_j: a lower bound on the time any
robot can first see it (the single-cell bound). Let Y_j be the free cells whose squares lie
within the penetration depth (``NOISE_SIGMAS * range_noise``) of c_j's square. Whenever a robot at
p makes c_j known, there is a curve through free squares from p to the square of some cell of
Y_j shorter than R = ``lidar_range_max``: the beam runs straight through free squares (range
below R) and at most the penetration depth on into solid ones (relaxations 2 and 6 of the
single-cell bound), or the footprint marks c_j, whose centre is then within ``robot_radius`` < R
of p inside the free disc. So if a robot makes c_j known at p and c_k known at q, any path
between p and q (robot paths run inside free squares) is at least G_jk - 2R long, G_jk a lower
bound on the length of a curve through free squares from a Y_j square to a Y_k square, and the
two moments are at least d_jk = max(0, G_jk - 2R) / v apart (v: ``speed_limit``).

The bound. Every witness is first made known by one robot; a robot's witnesses in the order it
made them known form a chain with times t_1 >= m_1 and t_{i+1} >= max(m_{i+1}, t_i + d_{i,i+1}).
A run that saw every explorable cell ends no earlier than its latest witness, so

    T >= min over assignments of the witnesses to the N robots, and orders,
         of the largest chain end,

minimised exactly (Held-Karp over the subsets for one robot, a subset DP over the team). With one
witness per robot or fewer it is max_j m_j (<= the single-cell bound); it rises when N + 1 or more
witnesses lie pairwise more than 2R apart (geodesically), so that some robot must see two of
them one after the other. Any choice of witnesses gives a valid bound; the witnesses are picked
greedily (the slowest cell first, then the cell that adds most to the pairwise separations), and
the bound is the best over the witness sets tried.

G_jk comes from :class:`coexplore._core.PathLengthBound` on a grid coarser by ``coarsen``: a coarse
cell is in the region when any of its fine cells is free (every free curve lies in it), the
sources are the centres of the coarse cells holding Y_j cells and the coarse half-diagonal is
subtracted (a curve may start anywhere in them); the larger of G_jk and G_kj is used (both bound
the same curves, reversed).

It bounds a run's time to see *every* explorable cell (a run that left cells unseen may have left
a witness unseen), so it only raises the full-coverage entry of the lower-bound curve
(:func:`combine`).
"""
from __future__ import annotations

import math
from itertools import combinations
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np
from scipy import ndimage

from coexplore import _core
from coexplore.evaluation.bounds import (NOISE_SIGMAS, _penetration_footprint, lower_bound_params,
                                         speed_limit)
from coexplore.sim.preparation import prepare_world
from coexplore.sim.params import SimParams

__all__ = ["team_bound", "team_time", "chain_time", "combine", "MAX_WITNESSES", "COARSEN"]

#: Witness sets of up to this many cells are evaluated (the DP grows as 3^M).
MAX_WITNESSES = 9
#: Coarsening factor of the grid the witness separations are bounded on.
COARSEN = 2


def chain_time(order: Sequence[int], m: Sequence[float], d: np.ndarray) -> float:
    """Earliest time one robot can have seen the witnesses in ``order``: t_1 >= m_1,
    t_{i+1} >= max(m_{i+1}, t_i + d_{i,i+1})."""
    t = -math.inf
    prev = None
    for j in order:
        t = max(m[j], (t + d[prev, j]) if prev is not None else m[j])
        prev = j
    return t if order else 0.0


def _single_robot(m: Sequence[float], d: np.ndarray) -> np.ndarray:
    """f[S]: the smallest chain time of one robot over the witness subset S (bit mask), over
    every order (Held-Karp)."""
    k = len(m)
    full = 1 << k
    h = np.full((full, k), math.inf)
    for j in range(k):
        h[1 << j, j] = m[j]
    for mask in range(1, full):
        for last in range(k):
            value = h[mask, last]
            if not math.isfinite(value) or not mask >> last & 1:
                continue
            for nxt in range(k):
                if mask >> nxt & 1:
                    continue
                t = max(m[nxt], value + d[last, nxt])
                if t < h[mask | 1 << nxt, nxt]:
                    h[mask | 1 << nxt, nxt] = t
    f = h.min(axis=1)
    f[0] = 0.0
    return f


def team_time(m: Sequence[float], d: np.ndarray, n_robots: int) -> float:
    """min over assignments of the witnesses to ``n_robots`` robots (and orders) of the largest
    chain time: a lower bound on the time to see them all."""
    k = len(m)
    if k == 0:
        return 0.0
    f = _single_robot(m, d)
    full = (1 << k) - 1
    g = f.copy()                      # one robot
    for _ in range(1, min(n_robots, k)):
        nxt = g.copy()
        for mask in range(1, full + 1):
            best = nxt[mask]
            sub = (mask - 1) & mask
            while sub:                # the last robot takes `sub`, the others the rest
                value = max(g[mask ^ sub], f[sub])
                if value < best:
                    best = value
                sub = (sub - 1) & mask
            nxt[mask] = best
        g = nxt
    return float(g[full])


class _Separation:
    """Lower bounds G (cells of the fine grid) on free-curve lengths between witness sets Y."""

    def __init__(self, free: np.ndarray, depth_cells: float, coarsen: int) -> None:
        self.free = free
        self.f = max(1, int(coarsen))
        h, w = free.shape
        self.hc, self.wc = -(-h // self.f), -(-w // self.f)
        pad = np.zeros((self.hc * self.f, self.wc * self.f), dtype=bool)
        pad[:h, :w] = free
        self.coarse = pad.reshape(self.hc, self.f, self.wc, self.f).any(axis=(1, 3))
        self.footprint = _penetration_footprint(depth_cells) if depth_cells > 0 else None
        self.solver = _core.PathLengthBound(16)
        self.slack = math.sqrt(0.5) * self.f     # the coarse half-diagonal, in fine cells

    def nearby(self, cell: int) -> np.ndarray:
        """Y: flat indices of the free cells whose squares lie within the penetration depth of
        ``cell``'s square (the cell itself included)."""
        h, w = self.free.shape
        r, c = divmod(int(cell), w)
        if self.footprint is None:
            return np.array([cell])
        k = self.footprint.shape[0] // 2
        rows, cols = np.nonzero(self.footprint)
        rows, cols = rows - k + r, cols - k + c
        ok = (rows >= 0) & (rows < h) & (cols >= 0) & (cols < w)
        rows, cols = rows[ok], cols[ok]
        ok = self.free[rows, cols]
        return rows[ok] * w + cols[ok]

    def coarse_cells(self, cells: np.ndarray) -> np.ndarray:
        w = self.free.shape[1]
        rows, cols = np.divmod(cells, w)
        return np.unique((rows // self.f) * self.wc + cols // self.f)

    def field(self, cells: np.ndarray) -> np.ndarray:
        """Per fine cell: a lower bound (fine cells) on a free curve from a square of ``cells``
        to the cell's square (through its coarse cell)."""
        coarse = self.coarse_cells(cells)
        sources = np.column_stack([coarse % self.wc + 0.5, coarse // self.wc + 0.5]).astype(float)
        drive, _ = self.solver.compute(self.coarse, self.coarse, sources)
        fine = np.repeat(np.repeat(drive, self.f, axis=0), self.f, axis=1)
        h, w = self.free.shape
        return np.maximum(fine[:h, :w] * self.f - self.slack, 0.0)


def team_bound(world, starts: Sequence[Sequence[float]], params: Optional[SimParams],
               cell_times: np.ndarray, max_witnesses: int = MAX_WITNESSES,
               coarsen: int = COARSEN) -> Dict[str, Any]:
    """The multi-robot bound (module docstring) for ``len(starts)`` robots, from ``cell_times``
    (per cell a lower bound on when it can first be seen, NaN outside the explorable area, as
    :attr:`LowerBound.cell_times`). Returns ``t_lb_team`` (seconds), the witnesses (flat cells),
    their times and separations."""
    p = lower_bound_params(params or SimParams())
    world = prepare_world(world)
    res = world.resolution
    n = len(starts)
    times = np.where(np.isfinite(cell_times), cell_times, np.nan).reshape(-1)
    explorable = ~np.isnan(times)
    if not explorable.any() or not np.isfinite(np.nanmax(times)):
        return {"t_lb_team": None, "team_witnesses": []}
    depth = NOISE_SIGMAS * p.range_noise / res
    sep = _Separation(world.free_mask, depth, coarsen)
    range_cells = p.lidar_range_max / res
    speed = speed_limit(p)
    pool = np.flatnonzero(explorable)
    chosen: List[int] = [int(pool[np.argmax(times[pool])])]
    fields = [sep.field(sep.nearby(chosen[0]))]
    while len(chosen) < max(max_witnesses, 1):
        # how much each cell would add: its smallest pigeonhole value against the chosen ones
        gaps = np.min([np.maximum(f.reshape(-1)[pool] - 2 * range_cells, 0.0) for f in fields],
                      axis=0) * res / speed
        score = np.minimum(times[pool], np.min(times[chosen])) + gaps
        score[np.isin(pool, chosen)] = -np.inf
        best = int(np.argmax(score))
        if not np.isfinite(score[best]):
            break
        chosen.append(int(pool[best]))
        fields.append(sep.field(sep.nearby(chosen[-1])))
    near = [sep.nearby(c) for c in chosen]
    k = len(chosen)
    g = np.zeros((k, k))
    for a in range(k):
        for b in range(k):
            if a != b:
                g[a, b] = float(np.min(fields[a].reshape(-1)[near[b]]))
    g = np.maximum(g, g.T)
    d = np.maximum(g - 2 * range_cells, 0.0) * res / speed
    m = [float(times[c]) for c in chosen]
    best_t, best_k = max(m), 1
    for size in range(2, k + 1):            # every prefix is a witness set: take the best
        if size <= n:
            continue                        # one witness per robot: just max m
        t = team_time(m[:size], d[:size, :size], n)
        if t > best_t:
            best_t, best_k = t, size
    return {"t_lb_team": best_t, "team_witnesses": chosen[:best_k], "team_witness_times": m[:best_k],
            "team_separation_m": (g[:best_k, :best_k] * res).round(3).tolist()}


def combine(bounds: Dict[str, Any], team: Dict[str, Any]) -> Dict[str, Any]:
    """``bounds`` (a lower-bound summary) with the team bound merged in: ``t_lb_single`` keeps the
    single-cell value, ``t_lb`` and the full-coverage entry of ``lb_curve`` become the larger of
    the two (only full coverage: see the module docstring)."""
    out = dict(bounds)
    out.update(team)
    single = bounds.get("t_lb_single", bounds.get("t_lb"))
    out["t_lb_single"] = single
    value = team.get("t_lb_team")
    if value is None or single is None:
        return out
    out["t_lb"] = max(single, value)
    out["lb_curve"] = [[level, max(t, value) if level >= 1.0 and t is not None else t]
                       for level, t in bounds.get("lb_curve") or []]
    return out
