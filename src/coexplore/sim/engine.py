"""The in-process engine: one exploration episode, deterministic and far faster than real time.

``Episode(world, strategy, n_robots, seed, **params).run()`` composes the same core functions
the ROS graph uses (README.md: Architecture):

- every ``time_step`` (0.1 s) the :class:`~coexplore.sim.simulator.Simulator` moves the robots,
  casts their scans and integrates them into the maps;
- every ``planning_period`` (2 s) a planning tick runs ``frontiers_with_distances`` on the team
  map (exactly what ``frontier_node`` does: frontiers, wavefront distances, unreachable ones
  dropped), then :class:`~coexplore.sim.allocator.TeamAllocator` decides as ``allocator_node``
  does with that ``FrontierArray`` (blacklist, progress timeout, strategy on distances in
  metres, goal change tolerance) and sends the navigation goals;
- every ``coverage_period`` (1 s) coverage is evaluated (for t_90/t_95/t_99), every
  ``sample_period`` (5 s) a series sample is recorded.

The episode ends when the team planner declares exploration done (``t_complete``; as for
``allocator_node``: no reachable frontier, or every one left blacklisted / dropped for good, or
no coverage gain for ``gain_timeout``; summary ``outcome`` and ``end_reason``) or at
``max_time``. Within
one step the order is: coverage, tick, sample, then the simulator step; so the tick at time t sees
every scan taken up to t.

Determinism: all randomness comes from the seed: start poses for worlds without ``starts`` and
start jitter (``start_jitter``/``start_yaw_jitter``), range and actuation noise, and the
allocation's random fallback. The same world, strategy, robots, seed and parameters give the
identical summary (except ``wall_time`` and the cycle times) and series.
"""
from __future__ import annotations

import csv
import math
import os
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Sequence, Union

import numpy as np

from coexplore import _core
from coexplore.frontiers import FrontierCycle, min_size_cells
from coexplore.sim.allocator import TeamAllocator
from coexplore.sim.comm import parse_base_station
from coexplore.sim.frame import GridFrame
from coexplore.sim.knowledge import TeamKnowledge, check_supported
from coexplore.sim.params import SimParams
from coexplore.sim.preparation import (COVERAGE_LEVELS, PreparedRun, footprint_arguments,
                                       prepare_run, prepare_world)
from coexplore.sim.returning import ReturnToBase
from coexplore.sim.simulator import Simulator

__all__ = ["Episode", "EpisodeResult", "resolve_strategy"]


def resolve_strategy(strategy):
    """A strategy name, dict spec, YAML file path or Strategy object -> Strategy."""
    from coexplore.allocation import Strategy, get_strategy
    if isinstance(strategy, Strategy):
        return strategy
    return get_strategy(strategy)


@dataclass
class EpisodeResult:
    """What an episode produced: :meth:`summary` (docs/evaluation.md: The run summary) and :attr:`series` (5 s samples:
    dicts with ``t``, ``coverage``, ``n_frontiers``, ``distance_total``, ``distance_per_robot``)."""

    summary_data: Dict[str, Any]
    series: List[Dict[str, Any]]
    merged_map: np.ndarray
    trajectories: List[np.ndarray]
    starts: List[tuple]
    final_poses: List[tuple]
    world: Any = field(repr=False, default=None)

    def summary(self) -> Dict[str, Any]:
        """The run summary (a fresh copy; JSON-serialisable)."""
        return _copy(self.summary_data)

    def series_columns(self) -> List[str]:
        """Column names of :meth:`write_series_csv`."""
        n = len(self.summary_data["distance_per_robot"])
        return ["t", "coverage", "n_frontiers", "distance_total"] + \
            [f"distance_{i}" for i in range(n)]

    def write_series_csv(self, path: Union[str, os.PathLike]) -> Path:
        """Writes the series as CSV (one row per sample; per-robot distances as distance_i)."""
        path = Path(path)
        with path.open("w", newline="") as fh:
            writer = csv.writer(fh)
            writer.writerow(self.series_columns())
            for row in self.series:
                writer.writerow([f"{row['t']:.1f}", f"{row['coverage']:.6f}", row["n_frontiers"],
                                 f"{row['distance_total']:.4f}"]
                                + [f"{d:.4f}" for d in row["distance_per_robot"]])
        return path

    def plot(self, path: Union[str, os.PathLike]) -> Path:
        """Writes a PNG of the final team map with each robot's trajectory and start."""
        from coexplore.sim.plot import plot_episode
        return plot_episode(self, path)


def _copy(value):
    if isinstance(value, dict):
        return {k: _copy(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_copy(v) for v in value]
    return value


class Episode:
    """One exploration run. See the module docstring for the schedule.

    ``world``: a World or a shipped world's name / world file. ``strategy``: a registered name,
    a dict spec, a strategy YAML file or a Strategy. ``starts``: optional explicit map-frame start
    poses (else the world's, or seeded ones; then ``start_jitter``). ``params``: any of
    :class:`SimParams`' fields.
    """

    #: Every parameter with its default (read by the evaluation tool).
    DEFAULT_PARAMS = SimParams.defaults()

    @staticmethod
    def param_names() -> List[str]:
        """Names of the parameters ``Episode`` accepts."""
        return list(SimParams.names())

    def __init__(self, world, strategy="coexplore", n_robots: int = 3, seed: int = 0, *,
                 starts: Optional[Sequence[Sequence[float]]] = None, **params: Any) -> None:
        prepared_world = prepare_world(world)   # a bad world is reported first
        self.strategy = resolve_strategy(strategy)
        if isinstance(n_robots, bool) or not isinstance(n_robots, (int, np.integer)) or n_robots < 1:
            raise ValueError(f"n_robots must be a positive integer, got {n_robots!r}")
        if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
            raise ValueError(f"seed must be a non-negative integer, got {seed!r}")
        self.n_robots = int(n_robots)
        self.seed = int(seed)
        self.params = SimParams.from_overrides(params)
        #: the world, start poses and explorable area of this run (coexplore.sim.preparation)
        self.prepared: PreparedRun = prepare_run(prepared_world, self.n_robots, self.seed,
                                                 self.params, starts)
        self.failures = self.params.failures()
        for robot, _ in self.failures:
            if robot >= self.n_robots:
                raise ValueError(f"parameter robot_failures: robot {robot} does not exist "
                                 f"(robots 0..{self.n_robots - 1})")
        check_supported(self.params)
        #: The base station, grid frame (m): robot 0's start or ``comm_base``.
        self.base_xy = self._base_station()
        self._cycle: Optional[FrontierCycle] = None

    def _base_station(self) -> tuple:
        world = self.world
        frame = GridFrame(world.resolution, world.origin)
        given = parse_base_station(self.params.comm_base)
        x, y = given if given is not None else self.starts[0][:2]
        gx, gy = frame.to_grid(float(x), float(y))
        row, col = frame.cell(gx, gy)
        height, width = world.grid.shape
        inside = 0 <= row < height and 0 <= col < width
        if not inside or not 0 <= int(world.grid[row, col]) < 65:
            raise ValueError(f"parameter comm_base: the base station at ({x:g}, {y:g}) must stand "
                             f"in a free cell of world {world.name!r}")
        return gx, gy

    @property
    def world(self):
        """The run's World (at the message resolution)."""
        return self.prepared.world

    @property
    def starts(self) -> List[tuple]:
        """The run's map-frame start poses (after the start jitter)."""
        return self.prepared.starts

    # -- the run -----------------------------------------------------------------------------------
    def run(self) -> EpisodeResult:
        """Runs the episode to completion or ``max_time``."""
        wall_start = time.perf_counter()
        self._cycle = None
        p = self.params
        world = self.world
        res = world.resolution
        sim = Simulator(world, self.starts, p, noise_seed=self.seed)
        allocator = TeamAllocator(self.strategy, self.n_robots, self.seed, p)
        knowledge = TeamKnowledge(sim, p, self.base_xy)
        home = ReturnToBase(sim.frame.to_map(*self.base_xy), sim.n_robots)
        failures = list(self.failures)
        base_reached: Dict[float, Optional[float]] = {0.90: None, 0.99: None}
        base_coverage = 0.0
        base_series: List[List[float]] = []
        explorable, n_explorable = self.prepared.explorable, self.prepared.n_explorable
        n_achievable = self.prepared.n_achievable
        min_size = min_size_cells(p.min_frontier_size, res)
        tick_steps = p.steps(p.planning_period, "planning_period")
        sample_steps = p.steps(p.sample_period, "sample_period")
        coverage_steps = p.steps(p.coverage_period, "coverage_period")
        max_steps = int(math.ceil(p.max_time / p.time_step - 1e-9))

        reached: Dict[float, Optional[float]] = {level: None for level in COVERAGE_LEVELS}
        series: List[Dict[str, Any]] = []
        cycle_ms: List[float] = []
        stats = {"ticks": 0, "frontiers_left": 0}
        n_frontiers = 0
        completed = False
        coverage = 0.0
        while True:
            k = sim.step_count
            t = round(k * p.time_step, 9)
            finished = k >= max_steps
            while failures and failures[0][1] <= t + 1e-9:
                sim.kill(failures.pop(0)[0])
            if knowledge.base_alive and t >= p.comm_base_failure - 1e-9:
                knowledge.base_alive = False
            if k % coverage_steps == 0 or finished:
                coverage = sim.team_map.known_count(explorable) / n_explorable
                for level in COVERAGE_LEVELS:
                    if reached[level] is None and coverage >= level - 1e-12:
                        reached[level] = t
            if k % tick_steps == 0 and not finished:
                tick_start = time.perf_counter()
                knowledge.exchange(sim.time, [sim.goal(i) if sim.robots[i].navigator.active
                                              else None for i in range(sim.n_robots)])
                base_coverage = knowledge.base_known(explorable) / n_explorable
                for level in base_reached:
                    if base_reached[level] is None and base_coverage >= level - 1e-12:
                        base_reached[level] = t
                result = self._tick(sim, allocator, min_size, stats, knowledge)
                sim.navigation_maps = knowledge.navigation_maps()
                if p.comm_return:
                    home.tick(sim, knowledge, allocator)
                    if result is None and allocator.decentralised and not home.all_back(
                            sim, knowledge):
                        result = stats["frontiers_left"]   # done only once everyone reported
                cycle_ms.append((time.perf_counter() - tick_start) * 1e3)
                completed = result is None
                n_frontiers = 0 if result is None else result
            if completed and k % coverage_steps != 0:
                coverage = sim.team_map.known_count(explorable) / n_explorable
                for level in COVERAGE_LEVELS:
                    if reached[level] is None and coverage >= level - 1e-12:
                        reached[level] = t
            if k % sample_steps == 0 or completed or finished:
                series.append({
                    "t": t, "coverage": coverage, "n_frontiers": int(n_frontiers),
                    "distance_total": float(sum(r.distance for r in sim.robots)),
                    "distance_per_robot": [float(r.distance) for r in sim.robots]})
                base_series.append([t, base_coverage])
            if completed or finished:
                break
            sim.step()

        sim_time = round(sim.step_count * p.time_step, 9)
        distances = [float(r.distance) for r in sim.robots]
        navs = [r.navigator for r in sim.robots]
        summary = {
            "world": world.name,
            "strategy": self.strategy.name or str(self.strategy.to_spec().get("name", "")),
            "n_robots": self.n_robots,
            "seed": self.seed,
            "t_90": reached[0.90],
            "t_95": reached[0.95],
            "t_99": reached[0.99],
            "t_complete": sim_time if completed else None,
            "completed": bool(completed),
            "final_coverage": float(coverage),
            # Share of the explorable cells visible from poses the robots can reach at all.
            "achievable_coverage": n_achievable / n_explorable,
            "distance_total": float(sum(distances)),
            "distance_per_robot": distances,
            "sim_time": sim_time,
            "wall_time": time.perf_counter() - wall_start,
            "cycle_ms_p50": float(np.percentile(cycle_ms, 50)) if cycle_ms else None,
            "cycle_ms_p95": float(np.percentile(cycle_ms, 95)) if cycle_ms else None,
            "params": p.as_dict(),
            "strategy_spec": _plain(self.strategy.to_spec()),
            "starts": [list(map(float, s)) for s in self.starts],
            "world_file": str(getattr(world, "path", "")),
            "explorable_cells": int(n_explorable),
            "achievable_cells": int(n_achievable),
            "min_frontier_size_cells": int(min_size),
            "n_ticks": stats["ticks"],
            # Reachable frontiers at the last tick: > 0 on completion means they were all
            # blacklisted (allocator_node's rule), so exploration ended with them open.
            "frontiers_left": int(stats.get("frontiers_left", 0)),
            # How the run ended (TeamPlanner's Decision): completed (no frontier left), gave_up
            # (frontiers left but all blacklisted or dropped for good, or no coverage gain for
            # gain_timeout) or max_time; end_reason says why in one line.
            "outcome": allocator.outcome if completed else "max_time",
            "end_reason": allocator.reason if completed else
            f"max_time ({p.max_time:g} s) reached",
            "goals_sent": allocator.goals_sent,
            "goals_blacklisted": allocator.blacklisted,
            "frontiers_dropped": allocator.dropped,
            "goals_succeeded": int(sum(n.succeeded for n in navs)),
            "goals_aborted": int(sum(n.aborted for n in navs)),
            "plans": int(sum(n.plans for n in navs)),
            "scans_integrated": int(sum(r.scans_integrated for r in sim.robots)),
            # Robot-robot interaction (coexplore.sim.simulator): the fraction of live robot-steps
            # within 1 m of a teammate, and the number of robot-robot block events (stage only).
            "proximity_fraction": float(sim.stats["proximity_fraction"]),
            "robot_blocks": int(sim.stats["robot_blocks"]),
            # Communication (issue 24, docs/communication.md): the mean share of live robot
            # pairs linked at the ticks, what was delivered, the cells more than one robot
            # mapped itself, each robot's knowledge at the end, and what reached the base
            # station (measured at the ticks, when the nodes exchange).
            "comm_fraction": knowledge.comm_fraction(),
            "bytes_exchanged": int(knowledge.bytes_exchanged),
            "overlap": knowledge.overlap(),
            "knowledge_coverage": knowledge.knowledge_coverage(explorable, n_explorable),
            "base_coverage_final": float(base_coverage),
            "t_base_90": base_reached[0.90],
            "t_base_99": base_reached[0.99],
            "base_coverage_series": base_series,
            "robots_failed": [i for i in range(sim.n_robots) if not sim.alive(i)],
        }
        return EpisodeResult(
            summary_data=summary, series=series, merged_map=sim.merged_map.copy(),
            trajectories=[sim.trajectory(i) for i in range(sim.n_robots)],
            starts=list(self.starts), final_poses=[sim.pose(i) for i in range(sim.n_robots)],
            world=world)

    def _tick(self, sim: Simulator, allocator: TeamAllocator, min_size: int,
              stats: Dict[str, int], knowledge: TeamKnowledge) -> Optional[int]:
        """One planning tick: frontier_node's work, then allocator_node's. ``centralised``: at
        the base station, on its knowledge map, for the robots in contact with it;
        ``decentralised``: for every connected group of robots, on the knowledge its members
        share. Returns the number of reachable frontiers (decentralised: the largest group's
        count), or None when exploration is done."""
        stats["ticks"] += 1
        if not allocator.decentralised and not knowledge.base_alive:
            return stats["frontiers_left"]   # the planner died with the base station
        if not allocator.decentralised:
            members = [i for i in range(sim.n_robots) if knowledge.contact[i]]
            decision, count = self._plan(sim, allocator, min_size, knowledge, knowledge.base_map(),
                                         members, knowledge.base, None)
            stats["frontiers_left"] = count   # at the end: the blacklisted ones (if any)
            return None if decision.done else count
        decisions, counts = [], []
        groups = knowledge.groups
        for members, planner in zip(groups, allocator.group_planners(groups)):
            decision, count = self._plan(sim, allocator, min_size, knowledge,
                                         knowledge.knowledge_map(members[0]), members,
                                         members[0], planner)
            decisions.append(decision)
            counts.append(count)
        stats["frontiers_left"] = max(counts, default=0)
        return None if allocator.conclude(decisions) else max(counts, default=0)

    def _plan(self, sim: Simulator, allocator: TeamAllocator, min_size: int,
              knowledge: TeamKnowledge, grid: np.ndarray, members: Sequence[int], viewer: int,
              planner) -> tuple:
        """Frontiers on ``grid`` from the cells of ``members``, then the planner's tick for
        them; returns (the Decision, the number of reachable frontiers)."""
        world = self.world
        res = world.resolution
        cells = np.full((sim.n_robots, 2), -1, dtype=np.int64)
        for i in members:
            cells[i] = sim.robot_cell(i)
        p = self.params
        if self._cycle is None:
            arguments = footprint_arguments(p, res)
            arguments.pop("inflation", None)
            self._cycle = FrontierCycle(min_size=min_size, downsample=p.distance_downsample,
                                        end_open_unknown=p.end_unknown_cells(res),
                                        end_view_distance=p.end_view_distance / res,
                                        **arguments)
        frontiers, dist_cells = self._cycle.run(
            grid, cells, knowledge.inflation_of(grid) if p.footprint_reachability else None)
        sizes = np.array([f.size for f in frontiers], dtype=np.int64)
        goal_cells = np.array([f.goal for f in frontiers], dtype=np.int64).reshape(-1, 2)
        gx, gy = world.point_of(goal_cells[:, 0], goal_cells[:, 1])
        frontier_xy = np.column_stack([np.asarray(gx, dtype=float).reshape(-1),
                                       np.asarray(gy, dtype=float).reshape(-1)])
        known_area = float(_core.count_known(grid)) * res * res
        targets = None
        if p.footprint_reachability:   # the frontier cells the viewpoints look at (goal yaw)
            target_cells = np.array([f.target for f in frontiers], dtype=np.int64).reshape(-1, 2)
            tx, ty = world.point_of(target_cells[:, 0], target_cells[:, 1])
            targets = np.column_stack([np.asarray(tx, dtype=float).reshape(-1),
                                       np.asarray(ty, dtype=float).reshape(-1)])
        decision = allocator.plan(sim, sim.time, frontier_xy, sizes, dist_cells * res, known_area,
                                  targets, knowledge, members, viewer, planner)
        return decision, len(frontiers)


def _plain(value):
    """numpy scalars/arrays inside a spec -> plain Python (JSON-safe)."""
    if isinstance(value, Mapping):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    return value
