"""How far from optimal? A proven lower bound and a full-knowledge reference for a run (issue 14).

For a configuration (world, start poses, parameters) :func:`lower_bound` gives, for every
explorable cell, a time before which *no* strategy in our simulator can have seen it, and from
those times ``t_lb`` (all cells), ``t_lb_90``, ``t_lb_95`` and ``t_lb_99`` (the time by which 90 %,
95 %, 99 % of the explorable cells can at best be known: a lower bound on a run's ``t_90``,
``t_95``, ``t_99``). :func:`reference` drives the same simulated team with the map known (greedy
viewpoint cover, min-max multi-robot routes, the real :class:`~coexplore.sim.simulator.Simulator`
and navigation) and reports when it reached the coverage levels: an achievable time ``t_ref``.
The optimum with full knowledge lies in [``t_lb``, ``t_ref``]; exploration without knowledge needs
at least ``t_lb``. :func:`configuration_bounds` does both for ``coexplore bound`` (cached).

The lower bound
---------------
A cell counts as explored once it is known in the team map (coverage, DESIGN §8). In our
simulator a cell becomes known only when (a) a lidar beam of an integrated scan crosses it or
ends in it, less than ``lidar_range_max`` from the sensor, the beam stopping at the first solid
cell (occupied or unknown in the world image, the map edge), or (b) its centre lies within
``robot_radius`` of a robot's position (the footprint marked free). A robot's centre moves at most
``max_speed`` per second and never to a position where its disc overlaps a solid cell. So a cell
c can be known at time t only if some robot drove from its start along a collision-free path of
length L to a position p and c is visible from p, and then t >= L / max_speed. For every cell

    m(c) = min over robots i and positions p that can see c of  d_i(p) / v

is a lower bound on the time c becomes known, and T_LB = max over explorable cells of m(c)
(T_90 etc.: the order statistics). Relaxations, each of which only lowers m (so the bound stays
a bound):

1. *Field of view*: 360 degrees instead of 240, at every moment (no turning), every scan
   integrated (whatever ``scan_integration``), a continuum of beam directions instead of 683.
2. *Line of sight*: a beam from p to a point q of c is a straight segment of length
   < ``lidar_range_max`` inside the free cells (closed squares; passing through a corner between
   two diagonal solid cells is allowed). It is relaxed to *any curve* of that length inside the
   free cells: a beam may "bend" round corners, so a cell is counted visible from every position
   within that geodesic free-space distance. This makes the whole bound one path-length
   computation: m(c) >= (shortest robot-path-then-sight-curve to c  -  range) / v.
   For a straight corridor this is exact: T_LB = (L - range) / v.
3. *Robots*: alone in the world (teammates neither block motion nor beams), holonomic, with
   infinite acceleration and turn rate, no planning or tick delays.
4. *Footprint*: the robot region is every cell whose square contains *some* point with clearance
   >= r_eff from every solid square (tested with the clearance of the cell centre plus half the
   cell diagonal, an over-estimate), r_eff = ``robot_radius`` minus the sagitta of one time step's
   move (the simulator checks the disc at step ends only, so a step may clip a rounded corner by
   that much: 1.4 mm at 0.45 m/s and 0.1 s).
5. *Discretisation*: robot positions and beam points range over the whole squares of those
   cells; path lengths are bounded from below by the anchor-chain Dijkstra of
   :class:`coexplore._core.PathLengthBound` (proof in include/coexplore/path_length_bound.h: exact
   for axis-parallel paths, at most 1 / (2 R) short in other directions, R = ``hop_radius``).
6. *Noise*: range noise can push a hit past the first solid cell (the integrator then marks the
   cell it lands in, which may be a free cell behind a thin wall); a beam may therefore end up to
   8 sigma (``range_noise``) beyond its last free cell. Actuation noise scales a step by
   1 + sigma N(0, 1): speeds up to ``max_speed`` (1 + 8 sigma) are allowed. An 8-sigma event
   (probability 1e-15 per draw) is the only way to beat the bound.
7. *Time*: continuous; the engine evaluates coverage every ``coverage_period`` and ends at a tick,
   which can only make a run's times later.

8. *Start jitter* (:func:`coexplore.evaluation.bracket.configuration_bounds`): the bound is
   computed once from the unjittered starts and lowered by the largest start move over the speed
   limit (:func:`shifted`), valid for every seed whose jittered starts are reached from the
   unjittered ones by a straight move the disc clears (:func:`segment_clearance`) and keep the
   same explorable area: a robot could drive that move first, so no path from a jittered start
   is shorter by more than the move. (0.3 m of jitter: at most 0.67 s.)

A run's ``t_complete`` is the first tick without reachable frontiers; it may end with a few
cells never seen (``final_coverage`` < 1), so it is compared with the bound at that coverage
(:func:`bound_at`), which :attr:`LowerBound.curve` tabulates.
"""
from __future__ import annotations

import hashlib
import json
import math
import os
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np
from scipy import ndimage

from coexplore import _core
from coexplore.sim.preparation import COVERAGE_LEVELS, explorable_area, prepare_world
from coexplore.sim.frame import GridFrame
from coexplore.sim.params import SimParams

__all__ = ["LowerBound", "lower_bound", "bound_at", "robot_region", "speed_limit",
           "footprint_slack", "lower_bound_params", "segment_clearance", "shifted", "NOISE_SIGMAS", "BLOCK_SIZE", "SIGHT_SPACING",
           "CURVE_LEVELS", "BOUND_VERSION", "LOWER_BOUND_PARAMS"]

#: Bumped whenever a result could change: part of every cache key. 2: the reference's routes no
#: longer depend on the wall clock, its coverage map follows the runs' map_mode and fidelity.
BOUND_VERSION = 2
#: The only parameters the lower bound depends on (motion, footprint, lidar range, noise): it
#: reads them from :func:`lower_bound_params`, so every other parameter (``fidelity``, the
#: planner and allocator switches, ``max_time``) provably leaves it unchanged and the two fidelity
#: profiles share one lower bound per configuration (bodies only slow robots down: relaxation 3).
LOWER_BOUND_PARAMS: Tuple[str, ...] = ("robot_radius", "max_speed", "actuation_noise", "time_step",
                                       "range_noise", "lidar_range_max")
#: Noise draws beyond this many standard deviations are assumed not to happen (relaxation 6).
NOISE_SIGMAS = 8.0
#: Block size S of the path-length bound (cells).
BLOCK_SIZE = 16
#: Line of sight is tested for explorable cells on a lattice of this spacing (cells) ...
SIGHT_SPACING = 6
#: ... and then, twice, for every explorable cell near the this many slowest ones.
SIGHT_REFINE = 12
#: Coverage levels at which the lower-bound curve is tabulated (fine near 1, where runs end).
CURVE_LEVELS: Tuple[float, ...] = tuple(
    [round(0.01 * k, 4) for k in range(1, 100)] + [round(0.99 + 0.001 * k, 4) for k in range(1, 10)]
    + [round(0.999 + 0.0001 * k, 5) for k in range(0, 11)])


def lower_bound_params(params: SimParams) -> SimParams:
    """``params`` with every field but :data:`LOWER_BOUND_PARAMS` at its default: what
    :func:`lower_bound` computes with (and what its cache key holds)."""
    return SimParams().replace(**{name: getattr(params, name) for name in LOWER_BOUND_PARAMS})


def speed_limit(params: SimParams) -> float:
    """Fastest a robot's centre can move (m/s), actuation noise included (relaxation 6)."""
    return params.max_speed * (1.0 + NOISE_SIGMAS * params.actuation_noise)


def footprint_slack(params: SimParams) -> float:
    """How far (m) a straight step between two collision-free positions can cut into an
    obstacle's rounded corner: the sagitta of a chord of one step's length (relaxation 4)."""
    r = params.robot_radius
    half = 0.5 * speed_limit(params) * params.time_step
    return r - math.sqrt(r * r - half * half) if half < r else r


def robot_region(world, radius: float) -> np.ndarray:
    """Boolean (H, W): cells whose square may contain a point at distance >= ``radius`` (m) from
    every solid square (solid: not free in the world, or off the grid). A superset: the test uses
    the distance from the cell centre to the nearest solid square plus half the cell diagonal."""
    res = world.resolution
    free = world.free_mask
    threshold = radius - res * math.sqrt(0.5)     # a centre closer than this: no point qualifies
    if threshold <= 0:
        return free.copy()
    reach = int(math.ceil(threshold / res + 0.5)) + 1
    solid = np.pad(~free, reach, mode="constant", constant_values=True)
    h, w = free.shape
    blocked = np.zeros_like(free)
    for dr in range(-reach, reach + 1):
        for dc in range(-reach, reach + 1):
            # distance from a cell centre to the square of the cell at (dr, dc)
            gap = math.hypot(max(abs(dr) - 0.5, 0.0), max(abs(dc) - 0.5, 0.0)) * res
            if gap < threshold:
                blocked |= solid[reach + dr:reach + dr + h, reach + dc:reach + dc + w]
    return free & ~blocked


def _penetration_footprint(depth_cells: float) -> np.ndarray:
    """Offsets (as a boolean stencil) of cells whose square lies within ``depth_cells`` of a
    cell's square."""
    k = int(math.floor(depth_cells)) + 1
    offsets = np.arange(-k, k + 1)
    dr, dc = np.meshgrid(offsets, offsets, indexing="ij")
    gap = np.hypot(np.maximum(np.abs(dr) - 1, 0), np.maximum(np.abs(dc) - 1, 0))
    return gap <= depth_cells + 1e-12


@dataclass
class LowerBound:
    """The lower bound of one configuration.

    ``cell_times``: float (H, W) seconds, the lower bound m(c) on when each explorable cell can
    first be known (NaN outside the explorable area, inf for cells no robot can ever see);
    ``t_lb``: max over explorable cells; ``levels``: {level: time by which that fraction of the
    explorable cells can at best be known}; ``curve``: the same at :data:`CURVE_LEVELS`.
    """

    t_lb: float
    levels: Dict[float, float]
    curve: List[Tuple[float, float]]
    cell_times: np.ndarray
    n_explorable: int
    wall_time: float
    details: Dict[str, Any]

    def summary(self) -> Dict[str, Any]:
        """JSON-safe numbers (inf -> None)."""
        out = {"t_lb": _num(self.t_lb)}
        for level, value in self.levels.items():
            out[f"t_lb_{int(round(level * 100))}"] = _num(value)
        out["lb_curve"] = [[level, _num(t)] for level, t in self.curve]
        out["lb_wall_time"] = self.wall_time
        out.update(self.details)
        return out


def _num(value: float) -> Optional[float]:
    return float(value) if value is not None and math.isfinite(value) else None


def _order_statistic(sorted_times: np.ndarray, level: float) -> float:
    """The time by which at least ``level`` of the cells can be known: the engine's test
    ``known / n >= level - 1e-12`` needs k = ceil(n (level - 1e-12)) cells."""
    n = len(sorted_times)
    k = max(1, int(math.ceil(n * (level - 1e-12))))
    return float(sorted_times[min(k, n) - 1])


def lower_bound(world, starts: Sequence[Sequence[float]], params: Optional[SimParams] = None,
                block_size: int = BLOCK_SIZE, sight_spacing: int = SIGHT_SPACING) -> LowerBound:
    """The lower bound for ``world`` (a World, a shipped name or a file), map-frame ``starts``
    and ``params`` (see the module docstring for what it bounds and every relaxation)."""
    begin = time.perf_counter()
    p = lower_bound_params(params or SimParams())
    world = prepare_world(world)
    res = world.resolution
    explorable, n_explorable = explorable_area(world, starts)
    radius = p.robot_radius - footprint_slack(p) - 1e-9
    robot = robot_region(world, radius)
    frame = GridFrame(res, world.origin)
    sources = np.array([frame.to_grid(float(s[0]), float(s[1])) for s in starts],
                       dtype=np.float64).reshape(-1, 2) / res
    for i, (x, y) in enumerate(sources):
        row, col = int(math.floor(y)), int(math.floor(x))
        if not (0 <= row < robot.shape[0] and 0 <= col < robot.shape[1]) or not robot[row, col]:
            raise ValueError(f"starts[{i}] = {tuple(starts[i])}: not a position the robot's disc "
                             f"(radius {p.robot_radius} m) fits at")
    solver = _core.PathLengthBound(int(block_size))
    drive, sight = solver.compute(robot, world.free_mask, sources)
    depth = NOISE_SIGMAS * p.range_noise / res
    if depth > 0:
        sight = ndimage.minimum_filter(sight, footprint=_penetration_footprint(depth),
                                       mode="constant", cval=np.inf)
    speed = speed_limit(p)
    seconds = np.maximum(sight * res - p.lidar_range_max, 0.0) / speed
    # Line of sight (relaxation 2b) for a lattice of cells, then around the slowest ones.
    solid = ~world.free_mask
    range_cells = p.lidar_range_max / res

    def in_sight(cells: np.ndarray) -> None:
        cells = np.unique(cells)
        cells = cells[np.isnan(refined.flat[cells])]
        if len(cells):
            times = _core.minimum_in_sight(solid, drive, cells, range_cells, depth) * res / speed
            refined.flat[cells] = times
            seconds.flat[cells] = np.maximum(seconds.flat[cells], times)

    refined = np.full(seconds.shape, np.nan)
    rows, cols = np.nonzero(explorable)
    lattice = (rows % sight_spacing == sight_spacing // 2) & (cols % sight_spacing == sight_spacing // 2)
    in_sight(np.ravel_multi_index((rows[lattice], cols[lattice]), seconds.shape))
    for _ in range(2):
        done = np.flatnonzero(np.isfinite(refined.reshape(-1)) & explorable.reshape(-1))
        if not len(done):
            break
        top = done[np.argsort(-refined.flat[done], kind="stable")[:SIGHT_REFINE]]
        near = []
        for cell in top:
            r, c = np.unravel_index(cell, seconds.shape)
            r0, r1 = max(0, r - sight_spacing), min(seconds.shape[0], r + sight_spacing + 1)
            c0, c1 = max(0, c - sight_spacing), min(seconds.shape[1], c + sight_spacing + 1)
            box = np.zeros(seconds.shape, dtype=bool)
            box[r0:r1, c0:c1] = explorable[r0:r1, c0:c1]
            near.append(np.flatnonzero(box))
        in_sight(np.concatenate(near))
    cell_times = np.where(explorable, seconds, np.nan)
    times = np.sort(seconds[explorable])
    levels = {level: _order_statistic(times, level) for level in COVERAGE_LEVELS}
    curve = [(level, _order_statistic(times, level)) for level in CURVE_LEVELS]
    details = {"lb_block_size": int(block_size), "lb_speed": speed,
               "lb_sight_cells": int(np.count_nonzero(np.isfinite(refined) & explorable)),
               "lb_footprint_radius": radius, "lb_penetration": depth * res,
               "lb_unseeable_cells": int(np.count_nonzero(~np.isfinite(times))),
               "lb_expanded": int(solver.last_expanded)}
    return LowerBound(t_lb=float(times[-1]), levels=levels, curve=curve, cell_times=cell_times,
                      n_explorable=int(n_explorable), wall_time=time.perf_counter() - begin,
                      details=details)


def segment_clearance(world, a: Sequence[float], b: Sequence[float]) -> float:
    """Exact distance (m) from the segment a-b (map-frame points) to the nearest solid cell
    square (not free in the world) or the map edge; 0 when the segment touches one."""
    frame = GridFrame(world.resolution, world.origin)
    res = world.resolution
    ax, ay = (v / res for v in frame.to_grid(float(a[0]), float(a[1])))
    bx, by = (v / res for v in frame.to_grid(float(b[0]), float(b[1])))
    h, w = world.free_mask.shape
    edge = min(ax, ay, bx, by, w - ax, w - bx, h - ay, h - by)  # convex outer boundary: endpoints
    reach = int(math.ceil(max(edge, 0.0))) + 2
    r0, r1 = max(0, int(math.floor(min(ay, by))) - reach), min(h, int(math.floor(max(ay, by))) + reach + 1)
    c0, c1 = max(0, int(math.floor(min(ax, bx))) - reach), min(w, int(math.floor(max(ax, bx))) + reach + 1)
    rows, cols = np.nonzero(~world.free_mask[r0:r1, c0:c1])
    if not len(rows):
        return max(edge, 0.0) * res
    x0, y0 = (cols + c0).astype(float), (rows + r0).astype(float)
    x1, y1 = x0 + 1.0, y0 + 1.0

    def point_box(px, py):
        return np.hypot(np.maximum(np.maximum(x0 - px, px - x1), 0.0),
                        np.maximum(np.maximum(y0 - py, py - y1), 0.0))

    def point_segment(px, py):
        dx, dy = bx - ax, by - ay
        length2 = dx * dx + dy * dy
        t = np.clip(((px - ax) * dx + (py - ay) * dy) / length2, 0.0, 1.0) if length2 > 0 else 0.0
        return np.hypot(px - (ax + t * dx), py - (ay + t * dy))

    # disjoint convex sets: the closest pair has an endpoint of the segment or a box corner
    d = np.minimum(point_box(ax, ay), point_box(bx, by))
    for cx, cy in ((x0, y0), (x0, y1), (x1, y0), (x1, y1)):
        d = np.minimum(d, point_segment(cx, cy))
    # ... unless they intersect (slab test)
    tmin, tmax = np.zeros_like(x0), np.ones_like(x0)
    for p0, dp, lo, hi in ((ax, bx - ax, x0, x1), (ay, by - ay, y0, y1)):
        if abs(dp) < 1e-15:
            outside = (p0 < lo) | (p0 > hi)
            tmin = np.where(outside, 2.0, tmin)
        else:
            t1, t2 = (lo - p0) / dp, (hi - p0) / dp
            tmin = np.maximum(tmin, np.minimum(t1, t2))
            tmax = np.minimum(tmax, np.maximum(t1, t2))
    d = np.where(tmin <= tmax, 0.0, d)
    return float(min(float(d.min()), max(edge, 0.0))) * res


def shifted(summary: Mapping[str, Any], seconds: float) -> Dict[str, Any]:
    """A lower-bound summary with every time lowered by ``seconds`` (clamped at 0): the bound
    for starts that are each within ``seconds * speed`` of the summary's starts by a straight
    collision-free move (a robot can drive there first, so no path from them is shorter by more)."""
    out = dict(summary)
    for key, value in summary.items():
        if (key == "t_lb" or key.startswith("t_lb_")) and isinstance(value, (int, float)):
            out[key] = max(0.0, float(value) - seconds)
    out["lb_curve"] = [[level, None if t is None else max(0.0, float(t) - seconds)]
                       for level, t in summary.get("lb_curve") or []]
    out["lb_start_shift_s"] = float(seconds)
    return out


def bound_at(curve: Sequence[Sequence[Optional[float]]], coverage: float) -> Optional[float]:
    """The lower bound on the time to reach ``coverage`` from a tabulated ``curve`` ([level,
    seconds] pairs): the entry of the largest tabulated level <= coverage (a smaller, so still
    valid, bound), None when coverage is below every level or the entry is unknown."""
    best = None
    for level, seconds in curve:
        if level <= coverage + 1e-12:
            best = seconds
    return best
