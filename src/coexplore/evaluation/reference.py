"""The full-knowledge reference ``t_ref`` (issue 14): how long the same simulated team takes when it
knows the map, so that a strategy's time can be read against an *achievable* one.

1. *Viewpoints*: candidate robot positions on a lattice (``VIEWPOINT_SPACING``) where the
   navigation can stand and that it can reach from a start, plus, for cells no lattice point
   sees, the reachable position nearest to them; what a 360-degree scan from each would map (the
   simulator's own ray caster and scan integrator, so hits and range are exactly the lidar's).
   A greedy set cover picks viewpoints until every explorable cell some candidate sees is covered.
2. *Routes*: wavefront path lengths between starts and viewpoints; a min-max multi-robot routing
   heuristic: cheapest insertion by makespan (each robot's open path from its start), then 2-opt
   inside routes and or-opt moves of 1-3 consecutive viewpoints between and within routes while
   the longest route (then the total) shrinks, for at most ``ROUTE_PASSES`` passes (a count, not
   a time limit: the routes, hence ``t_ref``, must not depend on the machine's load).
3. *Driving*: the real :class:`~coexplore.sim.simulator.Simulator` and navigation with the ground
   truth preloaded into the team map (``TeamMap.preload``: planning knows every wall), each robot
   sent to its viewpoints in order. Coverage is measured from the scans only (a second map fed the
   very scans the simulator integrates, kept with the runs' own ``fidelity`` and ``map_mode``,
   so a cell counts when it would count in a run), with the engine's explorable area and coverage
   period. The drive runs under the configuration's ``fidelity``: under ``stage`` the robots are
   bodies that block and avoid each other, as in the runs the reference is compared with (a
   reference driven with ghosts could be a time no bodily team achieves).
   What the 240-degree lidar missed is covered in up to ``repair_rounds`` more rounds (cover and
   routes for the cells still unseen, from where the robots stand). Each viewpoint's goal yaw
   faces the centroid of the cells it was chosen for.

The result is the time the team actually needed in the simulator: an upper bound on the optimum
with full knowledge (the heuristic is not optimal), hence the name reference, not bound.
"""
from __future__ import annotations

import hashlib
import heapq
import math
import time
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np
from scipy import ndimage

from coexplore import _core
from coexplore.frontiers import distance_field
from coexplore.sim.preparation import COVERAGE_LEVELS, explorable_area, prepare_world
from coexplore.sim.frame import GridFrame
from coexplore.sim.mapping import TeamMap
from coexplore.sim.navigation import GoalStatus
from coexplore.sim.params import SimParams
from coexplore.sim.simulator import Simulator

__all__ = ["reference", "plan_routes", "route_costs", "greedy_cover", "pack_sets"]

#: Lattice spacing of candidate viewpoints (m).
VIEWPOINT_SPACING = 0.5
#: Beams of the 360-degree scans that decide what a viewpoint sees.
COVER_BEAMS = 1440
REPAIR_ROUNDS = 3
#: Improvement passes (2-opt + or-opt) of the routes at most.
ROUTE_PASSES = 50
#: At most this many candidates are added for cells no lattice point sees.
MAX_EXTRA_VIEWPOINTS = 400


#: Set bits per byte value (popcount of packed bit sets).
_POPCOUNT = np.array([bin(i).count("1") for i in range(256)], dtype=np.uint16)


def pack_sets(seen: Sequence[np.ndarray], size: int) -> np.ndarray:
    """(len(seen), ceil(size / 8)) uint8: each set (flat cell indices < size) as packed bits."""
    out = np.zeros((len(seen), (size + 7) // 8), dtype=np.uint8)
    row = np.zeros(size, dtype=bool)
    for i, cells in enumerate(seen):
        row[cells] = True
        out[i] = np.packbits(row)
        row[cells] = False
    return out


def greedy_cover(seen: Sequence[np.ndarray], wanted: np.ndarray,
                 gains: Optional[List[np.ndarray]] = None,
                 packed: Optional[np.ndarray] = None) -> List[int]:
    """Lazy greedy set cover: indices of sets (flat cell index arrays) covering every wanted cell
    any set contains, largest gain first (ties: lowest index). ``gains``, when given, receives
    the cells each chosen set newly covered. ``packed``: the sets as :func:`pack_sets` gives
    them (computed when not given); gains are counted on the bits."""
    if packed is None:
        packed = pack_sets(seen, wanted.size)
    covered = ~wanted.copy()
    left = np.packbits(wanted)               # wanted and not yet covered, as bits
    initial = _POPCOUNT[packed & left].sum(axis=1, dtype=np.int64)
    heap = [(-int(g), i) for i, g in enumerate(initial) if g > 0]   # no wanted cell: never chosen
    heapq.heapify(heap)
    chosen: List[int] = []
    while heap:
        neg, i = heapq.heappop(heap)
        gain = int(_POPCOUNT[packed[i] & left].sum(dtype=np.int64))
        if gain == 0:
            continue
        if heap and gain < -heap[0][0]:
            heapq.heappush(heap, (-gain, i))
            continue
        chosen.append(i)
        if gains is not None:
            gains.append(seen[i][~covered[seen[i]]])
        covered[seen[i]] = True
        left &= ~packed[i]
    return chosen


def route_costs(routes: Sequence[Sequence[int]], start_cost: np.ndarray, cost: np.ndarray) -> List[float]:
    """Length of each robot's open path: start -> its viewpoints in order."""
    out = []
    for r, route in enumerate(routes):
        if not route:
            out.append(0.0)
            continue
        total = start_cost[r, route[0]]
        for a, b in zip(route, route[1:]):
            total += cost[a, b]
        out.append(float(total))
    return out


def _key(routes, start_cost, cost) -> Tuple[float, float]:
    c = route_costs(routes, start_cost, cost)
    return (max(c), sum(c))


def plan_routes(start_cost: np.ndarray, cost: np.ndarray,
                max_passes: int = ROUTE_PASSES) -> List[List[int]]:
    """Min-max routes for K robots over M viewpoints: ``start_cost`` (K, M) and ``cost`` (M, M)
    path lengths. Cheapest insertion by makespan, then up to ``max_passes`` passes of 2-opt and
    or-opt improvement (deterministic)."""
    k, m = start_cost.shape
    routes: List[List[int]] = [[] for _ in range(k)]
    lengths = [0.0] * k
    left = set(range(m))
    while left:
        best = None
        for v in left:
            for r in range(k):
                route = routes[r]
                for pos in range(len(route) + 1):
                    prev = start_cost[r, v] if pos == 0 else cost[route[pos - 1], v]
                    if pos == 0:
                        delta = start_cost[r, v] + (cost[v, route[0]] - start_cost[r, route[0]]
                                                    if route else 0.0)
                    elif pos == len(route):
                        delta = prev
                    else:
                        delta = prev + cost[v, route[pos]] - cost[route[pos - 1], route[pos]]
                    span = max(max(lengths[q] for q in range(k) if q != r) if k > 1 else 0.0,
                               lengths[r] + delta)
                    cand = (span, delta, v, r, pos)
                    if best is None or cand < best:
                        best = cand
        _, delta, v, r, pos = best
        routes[r].insert(pos, v)
        lengths[r] += delta
        left.remove(v)
    current = _key(routes, start_cost, cost)
    improved = True
    passes = 0
    while improved and passes < max_passes:
        passes += 1
        improved = False
        # 2-opt inside each route (open path: reverse a segment)
        for r in range(k):
            route = routes[r]
            for i in range(len(route) - 1):
                for j in range(i + 1, len(route)):
                    trial = [list(x) for x in routes]
                    trial[r] = route[:i] + route[i:j + 1][::-1] + route[j + 1:]
                    key = _key(trial, start_cost, cost)
                    if key < current:
                        routes, current, improved = trial, key, True
                        route = routes[r]
        # or-opt: move 1-3 consecutive viewpoints anywhere
        for r in range(k):
            for seg in (1, 2, 3):
                i = 0
                while i + seg <= len(routes[r]):
                    piece = routes[r][i:i + seg]
                    rest = routes[r][:i] + routes[r][i + seg:]
                    done = False
                    for q in range(k):
                        base = rest if q == r else routes[q]
                        for pos in range(len(base) + 1):
                            for chunk in (piece, piece[::-1]):
                                trial = [list(x) for x in routes]
                                trial[r] = rest
                                trial[q] = base[:pos] + chunk + base[pos:] if q != r else \
                                    rest[:pos] + chunk + rest[pos:]
                                key = _key(trial, start_cost, cost)
                                if key < current:
                                    routes, current, improved, done = trial, key, True, True
                                    break
                            if done:
                                break
                        if done:
                            break
                    i += 1
    return routes


class _Planner:
    """Candidate viewpoints, what each sees, and path lengths between positions."""

    def __init__(self, world, params: SimParams, starts, explorable: np.ndarray,
                 candidates: bool = True) -> None:
        self.world = world
        self.params = params
        res = world.resolution
        self.frame = GridFrame(res, world.origin)
        # Where the navigation may stand: the planner's passable cells on the full map.
        full = np.ascontiguousarray(np.where(world.free_mask, 0, 100).astype(np.int8))
        self.full = full
        layer = _core.InflationLayer(full.shape[0], full.shape[1], params.robot_radius / res,
                                     params.inflation_radius / res)
        layer.rebuild(full)
        costmap = layer.costmap(full)
        passable = costmap <= _core.COST_INFLATED
        self.nav_grid = np.ascontiguousarray(np.where(passable, 0, 100).astype(np.int8))
        start_cells = np.array([world.cell_of(s[0], s[1]) for s in starts], dtype=np.int64)
        reach = distance_field(self.nav_grid, start_cells)
        self.reachable = np.isfinite(reach)
        if not candidates:
            return      # only the navigable cells (the memo's key)
        step = max(1, int(round(VIEWPOINT_SPACING / res)))
        rows, cols = np.nonzero(self.reachable)
        keep = (rows % step == step // 2) & (cols % step == step // 2)
        self.cells = np.column_stack([rows[keep], cols[keep]])
        caster = _core.RayCaster(full, res, 0.0, 0.0, COVER_BEAMS, 2 * math.pi,
                                 params.lidar_range_min, params.lidar_range_max)
        integrator = _core.ScanIntegrator(res, 0.0, 0.0, COVER_BEAMS, 2 * math.pi,
                                          params.lidar_range_min, params.lidar_range_max)
        blank = np.full(full.shape, -1, dtype=np.int8)
        flat_explorable = explorable.reshape(-1)
        self.seen: List[np.ndarray] = []

        def look(r: int, c: int) -> np.ndarray:
            gx, gy = (c + 0.5) * res, (r + 0.5) * res
            blank.fill(-1)
            integrator.integrate(blank, gx, gy, 0.0, caster.scan(gx, gy, 0.0))
            integrator.mark_disc_free(blank, gx, gy, params.robot_radius)
            idx = np.flatnonzero(blank.reshape(-1) >= 0)
            return idx[flat_explorable[idx]]

        for r, c in self.cells:
            self.seen.append(look(int(r), int(c)))
        # Cells no lattice point sees (e.g. inside a corridor longer than the range): add the
        # reachable cell nearest to one of them as a candidate, until none is left.
        covered = np.zeros(flat_explorable.shape, dtype=bool)
        for idx in self.seen:
            covered[idx] = True
        if self.reachable.any():
            _, (near_r, near_c) = ndimage.distance_transform_edt(~self.reachable,
                                                                 return_indices=True)
            extra = [tuple(map(int, cell)) for cell in self.cells]
            for _ in range(MAX_EXTRA_VIEWPOINTS):
                left = np.flatnonzero(flat_explorable & ~covered)
                if not len(left):
                    break
                r, c = np.unravel_index(left[0], explorable.shape)
                cell = (int(near_r[r, c]), int(near_c[r, c]))
                idx = look(*cell)
                if cell in extra or covered[idx].all():
                    covered[left[0]] = True      # not seen from its nearest position: give up
                    continue
                extra.append(cell)
                self.seen.append(idx)
                covered[idx] = True
            self.cells = np.array(extra, dtype=np.int64).reshape(-1, 2)
        self.packed = pack_sets(self.seen, flat_explorable.size)

    def point(self, cell) -> Tuple[float, float]:
        return self.world.point_of(int(cell[0]), int(cell[1]))

    def distances(self, sources: np.ndarray, targets: np.ndarray) -> np.ndarray:
        """(len(sources), len(targets)) path lengths (m) on the navigation grid."""
        out = np.empty((len(sources), len(targets)))
        for i, s in enumerate(sources):
            field = distance_field(self.nav_grid, np.asarray([s], dtype=np.int64))
            out[i] = field[targets[:, 0], targets[:, 1]]
        out = np.where(np.isfinite(out), out, 1e9) * self.world.resolution
        return out


def _nav_cell(planner: _Planner, cell) -> np.ndarray:
    """A robot's cell, moved to the nearest navigable one if it stands in an inscribed cell."""
    r, c = int(cell[0]), int(cell[1])
    if planner.reachable[r, c]:
        return np.array([r, c])
    rows, cols = np.nonzero(planner.reachable)
    k = int(np.argmin((rows - r) ** 2 + (cols - c) ** 2))
    return np.array([rows[k], cols[k]])


def _planner(world, params: SimParams, starts, explorable: np.ndarray) -> _Planner:
    """The planner of a configuration; the last one is kept, since what it computes (candidates
    and what each sees) depends on the starts only through the navigable cells they reach and
    the explorable area, and not on fidelity: the two profiles of one configuration, and the
    robot counts of one seed, share it."""
    planner = _Planner(world, params, starts, explorable, candidates=False)
    key = (hashlib.sha256(np.ascontiguousarray(world.grid).tobytes()).hexdigest(),
           world.grid.shape, world.resolution, tuple(world.origin), params.robot_radius,
           params.inflation_radius, params.lidar_range_min, params.lidar_range_max,
           hashlib.sha256(np.packbits(explorable)).hexdigest(),
           hashlib.sha256(np.packbits(planner.reachable)).hexdigest())
    if _LAST_PLANNER and _LAST_PLANNER[0] == key:
        return _LAST_PLANNER[1]
    planner = _Planner(world, params, starts, explorable)
    _LAST_PLANNER[:] = [key, planner]
    return planner


_LAST_PLANNER: List[Any] = []


def reference(world, starts: Sequence[Sequence[float]], params: Optional[SimParams] = None,
              seed: int = 0, route_passes: int = ROUTE_PASSES) -> Dict[str, Any]:
    """Drives the team with the map known (module docstring); returns ``t_ref`` (time the
    reference reached its final coverage), ``t_ref_90``/``_95``/``_99``, ``ref_coverage``,
    ``ref_viewpoints``, ``ref_distance`` and ``ref_wall_time``. Times are None when not reached
    within ``max_time``."""
    begin = time.perf_counter()
    p = params or SimParams()
    world = prepare_world(world)
    explorable, n_explorable = explorable_area(world, starts)
    planner = _planner(world, p, starts, explorable)
    sim = Simulator(world, starts, p, noise_seed=seed)
    sim.team_map.preload(planner.full)
    seen = TeamMap(world.grid.shape, world.resolution, len(starts), p)
    integrated = [0] * sim.n_robots

    def absorb() -> None:
        for i, robot in enumerate(sim.robots):
            if robot.scans_integrated != integrated[i]:
                integrated[i] = robot.scans_integrated
                gx, gy, gyaw = robot.integrated_pose
                seen.integrate(i, gx, gy, gyaw, robot.last_scan)

    absorb()
    coverage_steps = p.steps(p.coverage_period, "coverage_period")
    max_steps = int(math.ceil(p.max_time / p.time_step - 1e-9))
    reached: Dict[float, Optional[float]] = {level: None for level in COVERAGE_LEVELS}
    coverage, best_t, best_cov = 0.0, 0.0, 0.0
    flat_explorable = explorable.reshape(-1)
    viewpoints_used = 0
    for _round in range(1 + REPAIR_ROUNDS):
        known = seen.ever_known if seen.ever_known is not None else seen.merged >= 0
        unseen = flat_explorable & ~known.reshape(-1)
        if not unseen.any():
            break
        gains: List[np.ndarray] = []
        chosen = greedy_cover(planner.seen, unseen, gains, planner.packed)
        if not chosen:
            break
        targets = planner.cells[chosen]
        # face what the viewpoint is for: the centroid of the cells it newly covers
        h, w = explorable.shape
        yaws = []
        for (r, c), cells in zip(targets, gains):
            rows, cols = np.divmod(cells, w)
            yaws.append(math.atan2(float(rows.mean()) - r, float(cols.mean()) - c)
                        + world.origin[2])
        robot_cells = np.array([_nav_cell(planner, sim.robot_cell(i)) for i in range(sim.n_robots)])
        routes = plan_routes(planner.distances(robot_cells, targets),
                             planner.distances(targets, targets), route_passes)
        viewpoints_used += len(chosen)
        queues = [[planner.point(targets[v]) + (yaws[v],) for v in route] for route in routes]
        while sim.step_count < max_steps:
            busy = False
            for i in range(sim.n_robots):
                status = sim.goal_status(i)
                if status == GoalStatus.ACTIVE:
                    busy = True
                elif queues[i]:
                    x, y, yaw = queues[i].pop(0)
                    sim.send_goal(i, x, y, yaw)
                    busy = True
            k = sim.step_count
            if k % coverage_steps == 0:
                coverage = seen.known_count(explorable) / n_explorable
                t = round(k * p.time_step, 9)
                for level in COVERAGE_LEVELS:
                    if reached[level] is None and coverage >= level - 1e-12:
                        reached[level] = t
                if coverage > best_cov + 1e-12:
                    best_cov, best_t = coverage, t
            if not busy:
                break
            sim.step()
            absorb()
    coverage = seen.known_count(explorable) / n_explorable
    t = round(sim.step_count * p.time_step, 9)
    if coverage > best_cov + 1e-12:
        # the last moments (between coverage evaluations) count at the next evaluation
        best_cov, best_t = coverage, math.ceil(t / p.coverage_period - 1e-9) * p.coverage_period
        for level in COVERAGE_LEVELS:
            if reached[level] is None and coverage >= level - 1e-12:
                reached[level] = best_t
    out = {"t_ref": best_t if best_cov > 0 else None, "ref_coverage": best_cov,
           "ref_viewpoints": viewpoints_used,
           "ref_distance": float(sum(r.distance for r in sim.robots)),
           "ref_wall_time": time.perf_counter() - begin}
    for level in COVERAGE_LEVELS:
        out[f"t_ref_{int(round(level * 100))}"] = reached[level]
    return out
