"""A world prepared for a run: the one owner of what every driver does before the first step.

The engine (:class:`~coexplore.sim.engine.Episode`), the ROS graph (``sim_node`` and
``recorder_node`` build their run through the engine's :class:`Episode`) and the evaluation
(bounds, bracket, reference) all prepare a run the same way, here:

- :func:`resolve_world`: a World, a shipped world's name or a world file -> World;
- :func:`with_message_resolution`: the resolution as ``nav_msgs/MapMetaData`` carries it
  (:func:`prepare_world` does both: the world as every driver runs it);
- :func:`start_poses`: the world's or seeded start poses, then the seeded start jitter;
- :func:`explorable_area`: the cells coverage counts (ground-truth free cells 4-connected to the
  start cells) and :func:`coverage_of` a team map over them, at :data:`COVERAGE_LEVELS`;
- :func:`footprint_arguments`: the frontier core's footprint arguments for the run's robot;
- :func:`prepare_run` / :class:`PreparedRun`: all of it for one configuration.

Everything here is deterministic in its arguments, so two drivers given the same world, robots,
seed and parameters prepare the identical run.
"""
from __future__ import annotations

import dataclasses
import math
import os
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np

from coexplore import _core
from coexplore.sim.achievable import achievable_area
from coexplore.sim.frame import GridFrame
from coexplore.sim.mapping import known_count
from coexplore.sim.params import SimParams
from coexplore.sim.world import World

__all__ = ["COVERAGE_LEVELS", "PreparedRun", "prepare_run", "prepare_world", "resolve_world",
           "with_message_resolution", "start_poses", "explorable_area", "coverage_of",
           "footprint_arguments"]

#: Coverage levels whose first reaching time is reported as t_90, t_95, t_99.
COVERAGE_LEVELS = (0.90, 0.95, 0.99)
#: Extra clearance (m) a jittered start keeps from walls beyond the robot radius.
JITTER_CLEARANCE = 0.02
JITTER_TRIES = 100


def resolve_world(world) -> World:
    """A World, or a shipped world's name / a world file path -> World."""
    if isinstance(world, World):
        return world
    if isinstance(world, (str, os.PathLike)):
        from coexplore.sim.importers import load_world
        return load_world(world)
    raise ValueError(f"world must be a World, a shipped world name or a world file path, "
                     f"got {type(world).__name__}")


def with_message_resolution(world: World) -> World:
    """``world`` with its resolution rounded to float32, the precision ``nav_msgs/MapMetaData``
    carries. frontier_node computes goals, distances and robot cells with the resolution of the
    ROS map it gets; computing with that same number in-process makes a lockstep ROS run
    bit-identical to ``coexplore run`` (0.05 becomes 0.05000000074505806)."""
    resolution = float(np.float32(world.resolution))
    if resolution == world.resolution:
        return world
    return dataclasses.replace(world, resolution=resolution)


def prepare_world(world) -> World:
    """The world as every driver runs it: resolved (:func:`resolve_world`) at the message
    resolution (:func:`with_message_resolution`)."""
    return with_message_resolution(resolve_world(world))


def explorable_area(world: World, starts) -> Tuple[np.ndarray, int]:
    """The explorable cells of a run (docs/evaluation.md: The run summary): ground-truth free
    cells 4-connected (the connectivity of a ray, see ``World.explorable_mask``) to the cells of
    the start poses ``starts`` ((x, y, ...) in the map frame), as a boolean mask, and
    their number (at least 1)."""
    mask = world.explorable_mask([world.cell_of(s[0], s[1]) for s in starts])
    return mask, max(1, int(np.count_nonzero(mask)))


def coverage_of(grid: np.ndarray, explorable: np.ndarray, n_explorable: int) -> float:
    """Coverage of a team map ``grid`` (docs/evaluation.md: The run summary): its known cells
    among the explorable ones (:func:`explorable_area`), as a fraction; what the engine records,
    for other drivers."""
    return known_count(grid, explorable) / n_explorable


def footprint_arguments(params: SimParams, resolution: float, inflation=None) -> Dict[str, Any]:
    """``frontiers_with_distances`` keyword arguments for ``params`` (what frontier_node's
    ``~footprint_radius`` / ``~view_distance`` are set to): the robot's radius and the view
    distance in cells, or v1's footprint-free frontiers when ``footprint_reachability`` is off.
    ``inflation``: the navigation's layer (inscribed radius = the robot's), reused as is."""
    if not params.footprint_reachability:
        return {"footprint_radius": 0.0}
    return {"footprint_radius": params.robot_radius / resolution,
            "view_distance": params.view_distance / resolution, "inflation": inflation}


def start_poses(world: World, n_robots: int, seed: int, params: SimParams,
                starts: Optional[Sequence[Sequence[float]]] = None) -> List[tuple]:
    """The map-frame start poses of a run: ``starts`` if given, else the world's (or, for a world
    without ``starts``, seeded ones, see ``World.starts_for``), then moved by the seeded start
    jitter (``start_jitter`` m, ``start_yaw_jitter`` rad; a moved start keeps clear of walls and is
    reachable from the original by a straight collision-free move, so it stays in the same free
    space; under ``fidelity=stage`` it also keeps clear of the other robots' discs). The same
    arguments always give the same poses (a ROS driver can call this too)."""
    # The allocation uses numpy.random.default_rng(seed) itself, as allocator_node's ~seed does.
    start_seed, jitter_seed = np.random.SeedSequence(int(seed)).spawn(2)
    if starts is not None:
        if len(starts) != n_robots:
            raise ValueError(f"starts: {len(starts)} poses given for {n_robots} robots")
        base = [tuple(float(v) for v in s) + ((0.0,) if len(s) == 2 else ()) for s in starts]
    else:
        generated = world.starts_for(n_robots, np.random.default_rng(start_seed),
                                     robot_radius=params.robot_radius)
        base = [tuple(map(float, s)) for s in generated]
    if params.start_jitter <= 0 and params.start_yaw_jitter <= 0:
        return base
    rng = np.random.default_rng(jitter_seed)
    frame = GridFrame(world.resolution, world.origin)
    checker = _core.FootprintChecker(np.ascontiguousarray(world.grid, dtype=np.int8), world.resolution)
    clearance = params.robot_radius + JITTER_CLEARANCE

    def reachable(x0, y0, x1, y1) -> bool:
        steps = max(1, int(math.ceil(math.hypot(x1 - x0, y1 - y0) / 0.02)))
        for k in range(1, steps + 1):
            gx, gy = frame.to_grid(x0 + (x1 - x0) * k / steps, y0 + (y1 - y0) * k / steps)
            if checker.collides(gx, gy, clearance):
                return False
        return True

    # Solid robots (fidelity stage): a moved start keeps clear of the starts chosen before it and
    # of the unmoved ones after it, so falling back to an unmoved start stays clear too.
    apart = 2 * params.robot_radius + JITTER_CLEARANCE if params.fidelity == "stage" else None

    def clear_of_others(k: int, cx: float, cy: float) -> bool:
        others = out[:k] + base[k + 1:]
        return apart is None or all(math.hypot(cx - o[0], cy - o[1]) >= apart for o in others)

    out = []
    for k, (x, y, yaw) in enumerate(base):
        chosen = (x, y, yaw)
        for _ in range(JITTER_TRIES):
            r = params.start_jitter * math.sqrt(rng.uniform())
            a = rng.uniform(-math.pi, math.pi)
            dyaw = rng.uniform(-params.start_yaw_jitter, params.start_yaw_jitter) \
                if params.start_yaw_jitter > 0 else 0.0
            cx, cy = x + r * math.cos(a), y + r * math.sin(a)
            if reachable(x, y, cx, cy) and clear_of_others(k, cx, cy):
                chosen = (cx, cy, math.atan2(math.sin(yaw + dyaw), math.cos(yaw + dyaw)))
                break
        out.append(chosen)
    return out


class PreparedRun:
    """One configuration's world made ready: the world at the message resolution, the start
    poses and the parameters; the explorable area and the achievable cells are computed on first
    use (the drivers that only need the starts, as sim_node, never pay for them)."""

    def __init__(self, world: World, starts: List[tuple], params: SimParams) -> None:
        self.world = world
        self.starts = starts
        self.params = params
        self._explorable: Optional[Tuple[np.ndarray, int]] = None
        self._n_achievable: Optional[int] = None

    @property
    def explorable(self) -> np.ndarray:
        """The explorable cells (:func:`explorable_area`) as a boolean mask."""
        return self._explorable_area()[0]

    @property
    def n_explorable(self) -> int:
        """Their number (at least 1): coverage's denominator."""
        return self._explorable_area()[1]

    @property
    def n_achievable(self) -> int:
        """Explorable cells visible from poses the robots can reach at all
        (:func:`coexplore.sim.achievable.achievable_area`: the summary's achievable_coverage)."""
        if self._n_achievable is None:
            _, self._n_achievable = achievable_area(self.world, self.starts, self.explorable,
                                                    self.params.robot_radius,
                                                    self.params.lidar_range_max)
        return self._n_achievable

    def coverage(self, grid: np.ndarray) -> float:
        """:func:`coverage_of` a team map over this run's explorable cells."""
        return coverage_of(grid, self.explorable, self.n_explorable)

    def _explorable_area(self) -> Tuple[np.ndarray, int]:
        if self._explorable is None:
            self._explorable = explorable_area(self.world, self.starts)
        return self._explorable


def prepare_run(world, n_robots: int, seed: int, params: Optional[SimParams] = None,
                starts: Optional[Sequence[Sequence[float]]] = None) -> PreparedRun:
    """The run of ``n_robots`` robots with ``seed`` and ``params`` (default: the defaults) in
    ``world`` (a World, a shipped name or a file): :func:`prepare_world`, then
    :func:`start_poses` (``starts``: explicit start poses instead of the world's)."""
    p = params if params is not None else SimParams()
    w = prepare_world(world)
    return PreparedRun(w, start_poses(w, int(n_robots), int(seed), p, starts), p)
