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
from typing import Any, List, Optional, Sequence, Tuple

import numpy as np

from coexplore import _core
from coexplore.sim import comm
from coexplore.sim.knowledge import take_freshest
from coexplore.sim.params import SimParams

__all__ = ["Held", "Radio", "ground_truth_caster"]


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
        xy, index = comm.nodes_of(list(positions), self.base_xy)
        p = self.params
        adjacency = comm.links(xy, p.comm_range, p.comm_model, self.caster)
        self.linked_fraction = comm.linked_pair_fraction(adjacency[:-1, :-1])
        hears = comm.hears(adjacency, p.comm_relay)
        nodes = [self.base if i < 0 else i for i in index]
        changes = take_freshest(self.heard, nodes, hears)
        self.contact = np.zeros(self.n, dtype=bool)
        for b, node in enumerate(nodes[:-1]):
            self.contact[node] = bool(hears[len(nodes) - 1, b])
        if p.comm_relay:
            self.groups = sorted({tuple(nodes[b] for b in np.flatnonzero(hears[a, :-1]))
                                  for a in range(len(nodes) - 1)})
        else:   # direct links only: no two robots hold the same reports (as the engine's)
            self.groups = [(node,) for node in sorted(nodes[:-1])]
        return [(node, robot, new) for node, robot, _old, new in changes
                if node != robot]
