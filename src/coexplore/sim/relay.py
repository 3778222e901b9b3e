"""The communication model between the namespaces of a simulated ROS team (issue 24, item 5).

In the engine every node's knowledge is :class:`~coexplore.sim.knowledge.TeamKnowledge`; over
ROS each robot namespace runs its own nodes and holds what reached it, and ``comm_relay_node``
is the radio between them: at every exchange (each ``planning_period`` of sim time, as the
engine's ticks) it computes the links from the robots' true positions and the ground truth
(:func:`coexplore.sim.comm.links`, the same ``disc`` / ``line_of_sight`` model), who hears whom
(:func:`coexplore.sim.comm.hears`, with or without ``comm_relay``) and applies the engine's
exchange rule (:func:`coexplore.sim.knowledge.take_freshest`): every node takes, per robot, the
freshest report among the nodes it hears. :class:`Radio` decides; the node only converts
messages (a report's payload here is whatever the node attaches: the robot's map and its team
report as messages).

The nodes are the live robots ``0 .. n-1`` and the base station ``n``; a dead robot (``None``
position) is no node: it neither sends nor learns, and what it reported stays with those who
heard it.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np

from coexplore import _core
from coexplore.sim import comm
from coexplore.sim.knowledge import take_freshest
from coexplore.sim.params import SimParams

__all__ = ["Held", "Radio", "CommMeasures", "ground_truth_caster"]


@dataclass(frozen=True)
class Held:
    """A robot's report as the nodes pass it on: made at ``stamp`` (s), carrying ``payload``."""

    robot: int
    stamp: float
    payload: Any


def ground_truth_caster(world, params: SimParams):
    """The ray caster of the ground truth in the grid frame, as the simulator's lidar casts
    (``line_of_sight`` walks the segment between two nodes as a beam)."""
    grid = np.ascontiguousarray(world.grid, dtype=np.int8)
    return _core.RayCaster(grid, float(world.resolution), 0.0, 0.0, params.lidar_beams,
                           params.lidar_fov, params.lidar_range_min, params.lidar_range_max,
                           edge_is_wall=True)


class Radio:
    """Who holds which report across the exchanges of one run (see the module docstring).
    ``base_xy``: the base station in the grid frame (``Episode.base_xy``); ``caster``: the
    ground truth's (:func:`ground_truth_caster`; needed for ``line_of_sight``)."""

    def __init__(self, n_robots: int, params: SimParams, base_xy: Tuple[float, float],
                 caster=None) -> None:
        self.n = int(n_robots)
        self.base = self.n
        self.params = params
        self.base_xy = (float(base_xy[0]), float(base_xy[1]))
        self.caster = caster
        #: heard[node][robot]: the latest report of robot held by node (None: none yet)
        self.heard: List[List[Optional[Held]]] = [[None] * self.n for _ in range(self.n + 1)]
        #: after the last exchange: the live robots' groups (sorted tuples, each robot hearing
        #: the others of its group; without ``comm_relay`` every robot alone, as the engine's
        #: TeamKnowledge.groups), each robot's contact with the base station, the share of
        #: live robot pairs linked directly (None with fewer than two)
        self.groups: List[Tuple[int, ...]] = []
        self.contact = np.zeros(self.n, dtype=bool)
        self.linked_fraction: Optional[float] = None
        #: after the last exchange: per live robot, the nodes that hear it (itself included)
        self.hearers: Dict[int, List[int]] = {}
        #: False from ``comm_base_failure`` on: the base station is no node (as the engine's)
        self.base_alive = True

    def exchange(self, now: float, positions: Sequence[Optional[Tuple[float, float]]],
                 payloads: Sequence[Any]) -> List[Tuple[int, int, Held]]:
        """One exchange at ``now``: ``positions[j]`` robot j's grid-frame (x, y) (None: dead),
        ``payloads[j]`` what it reports (None: nothing yet, it sends no report). Returns the
        reports delivered: ``(node, robot, report)`` for every node that now holds a report of
        ``robot`` newer than before (node ``n`` is the base station)."""
        if len(positions) != self.n or len(payloads) != self.n:
            raise ValueError(f"exchange needs {self.n} positions and payloads, got "
                             f"{len(positions)} and {len(payloads)}")
        for j in range(self.n):
            if positions[j] is not None and payloads[j] is not None:
                self.heard[j][j] = Held(j, float(now), payloads[j])
        p = self.params
        if self.base_alive and now >= p.comm_base_failure - 1e-9:
            self.base_alive = False
        xy, index = comm.nodes_of(list(positions), self.base_xy)
        if not self.base_alive:
            xy, index = xy[:-1], index[:-1]
        live = len(index) - (1 if self.base_alive else 0)   # the robot nodes come first
        adjacency = comm.links(xy, p.comm_range, p.comm_model, self.caster)
        self.linked_fraction = comm.linked_pair_fraction(adjacency[:live, :live])
        hears = comm.hears(adjacency, p.comm_relay)
        nodes = [self.base if i < 0 else i for i in index]
        changes = take_freshest(self.heard, nodes, hears)
        self.hearers = {nodes[b]: [nodes[a] for a in np.flatnonzero(hears[:, b])]
                        for b in range(live)}
        self.contact = np.zeros(self.n, dtype=bool)
        if self.base_alive:
            for b, node in enumerate(nodes[:live]):
                self.contact[node] = bool(hears[live, b])
        if p.comm_relay:
            self.groups = sorted({tuple(nodes[b] for b in np.flatnonzero(hears[a, :live]))
                                  for a in range(live)})
        else:   # direct links only: no two robots hold the same reports (as the engine's)
            self.groups = [(node,) for node in sorted(nodes[:live])]
        return [(node, robot, new) for node, robot, _old, new in changes
                if node != robot]


class CommMeasures:
    """The communication measures of a ROS run under limited communication, with the meaning
    of the engine's summary keys (docs/communication.md, *Metrics*), from what an observer of
    the graph (recorder_node) receives: comm_relay_node's status after every exchange, the maps
    delivered to the base station, each robot's own map and knowledge map. ``explorable``: the
    run's explorable cells (bool mask, coverage's denominator)."""

    def __init__(self, explorable: np.ndarray, n_robots: int) -> None:
        self.explorable = np.asarray(explorable, dtype=bool)
        self.n_explorable = max(1, int(np.count_nonzero(self.explorable)))
        self.n = int(n_robots)
        self.fractions: List[float] = []
        self.bytes_exchanged = 0
        self.dead: List[int] = []
        self.base_ever = np.zeros(self.explorable.shape, dtype=bool)
        self.base_coverage = 0.0
        self.base_reached = {0.90: None, 0.99: None}
        self.base_series: List[List[float]] = []
        self.own: List[Optional[np.ndarray]] = [None] * self.n
        self.knowledge: List[Optional[np.ndarray]] = [None] * self.n

    def on_status(self, linked_fraction: Optional[float], dead: Sequence[int],
                  bytes_exchanged: int) -> None:
        """One exchange: the share of live robot pairs linked (None: fewer than two), the dead
        robots, what the relay delivered so far (bytes, the engine's count)."""
        if linked_fraction is not None:
            self.fractions.append(float(linked_fraction))
        self.dead = sorted(int(d) for d in dead)
        self.bytes_exchanged = int(bytes_exchanged)

    def on_base_map(self, t: float, grid: np.ndarray) -> None:
        """A robot's map reached the base station at sim time ``t``: what the base knows (has
        ever known, as the engine's ``stage`` count) grows by its known cells."""
        np.logical_or(self.base_ever, np.asarray(grid) >= 0, out=self.base_ever)
        self.base_coverage = float(np.count_nonzero(self.base_ever & self.explorable)) \
            / self.n_explorable
        for level, reached in self.base_reached.items():
            if reached is None and self.base_coverage >= level - 1e-12:
                self.base_reached[level] = float(t)
        self.base_series.append([float(t), self.base_coverage])

    def on_own_map(self, robot: int, grid: np.ndarray) -> None:
        self.own[robot] = np.asarray(grid) >= 0

    def on_knowledge_map(self, robot: int, grid: np.ndarray) -> None:
        self.knowledge[robot] = np.asarray(grid) >= 0

    def summary(self) -> dict:
        """The summary keys: ``comm_fraction``, ``bytes_exchanged``, ``overlap``,
        ``knowledge_coverage`` (a robot without a knowledge map: its own map's),
        ``base_coverage_final``, ``t_base_90``, ``t_base_99``, ``base_coverage_series``,
        ``robots_failed``."""
        own = [m for m in self.own if m is not None]
        count = sum(m.astype(np.int32) for m in own) if own else None
        seen = int(np.count_nonzero(count)) if count is not None else 0
        knowledge = []
        for j in range(self.n):
            known = self.knowledge[j] if self.knowledge[j] is not None else self.own[j]
            knowledge.append(0.0 if known is None else
                             float(np.count_nonzero(known & self.explorable)) / self.n_explorable)
        return {
            "comm_fraction": float(np.mean(self.fractions)) if self.fractions else None,
            "bytes_exchanged": self.bytes_exchanged,
            "overlap": float(np.count_nonzero(count > 1)) / seen if seen else None,
            "knowledge_coverage": knowledge,
            "base_coverage_final": self.base_coverage,
            "t_base_90": self.base_reached[0.90],
            "t_base_99": self.base_reached[0.99],
            "base_coverage_series": self.base_series,
            "robots_failed": list(self.dead),
        }
