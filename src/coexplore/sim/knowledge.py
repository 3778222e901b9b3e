"""Knowledge per robot and at the base station under the communication model (issue 24, item 2).

Every node (each robot, and the base station) holds, for every robot j, the latest *report* of j
that reached it: j's map as it was then, j's pose and current goal, and the report's time (its
age is ``now - stamp``). A robot's own report is fresh at each planning tick. At each tick the
nodes exchange over the links of :mod:`coexplore.sim.comm`: every node takes, for each robot, the
freshest report among the nodes it hears (synchronously, from what they held before the tick;
with ``comm_relay`` everything held in a connected component reaches the whole component at once,
without it one hop per tick). A dead robot is no node: it neither sends nor learns, and what it
reported before dying stays with whoever heard it. A node's *knowledge map* is the cell-wise
maximum of the maps of the reports it holds (``-1 < 0 < 100``, as the team map), so a node that
holds every robot's current report knows exactly the team map: with ``comm_range = inf`` the
base station's knowledge *is* ``Simulator.merged_map`` (the same array, not a copy).

Reports share their map snapshots (a robot's map is copied once per tick, and only when it
changed since its last copy), so N robots cost at most N copies of the grid per tick plus what is
held of older reports. ``bytes_exchanged`` counts what a relay would deliver: per report a node
receives that is newer than what it held, ``REPORT_BYTES`` (pose, goal, stamp) plus, when its map
changed, the map as a ``nav_msgs/OccupancyGrid`` (one byte per cell plus ``MAP_HEADER_BYTES``);
one copy per receiving node (multi-hop forwarding is not counted per hop).

Under ``map_mode=shared`` there are no robot maps to exchange: limited communication is refused
(:func:`check_supported`), and with ``comm_range = inf`` every node's knowledge is the team map.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np

from coexplore import _core
from coexplore.sim import comm
from coexplore.sim.params import SimParams

__all__ = ["Report", "TeamKnowledge", "NavigationMap", "take_freshest", "REPORT_BYTES",
           "MAP_HEADER_BYTES", "check_supported"]

#: A report's pose, goal and stamp as a message (geometry_msgs/PoseStamped-like, plus a goal).
REPORT_BYTES = 96
#: nav_msgs/OccupancyGrid's header and MapMetaData around the cells.
MAP_HEADER_BYTES = 80


def check_supported(params: SimParams) -> None:
    """ValueError when these parameters ask for limited communication without robot maps."""
    if params.limited_comm and params.map_mode != "per_robot":
        raise ValueError("parameter comm_range < inf needs map_mode per_robot (robots exchange "
                         "their own maps; map_mode shared keeps none)")


def take_freshest(heard: List[List[Optional[Any]]], nodes: Sequence[int],
                  hears: np.ndarray) -> List[Tuple[int, int, Optional[Any], Any]]:
    """The exchange rule of one tick, for any driver (the engine's :class:`TeamKnowledge`, the
    ROS relay ``comm_relay_node``): every node of ``nodes`` (indices into ``heard``, where
    ``heard[node][robot]`` is the latest report of ``robot`` held by ``node``, anything with a
    ``stamp``, or None) takes, for each robot, the freshest report among the nodes it hears
    (``hears``: (K, K) bool over ``nodes``, :func:`coexplore.sim.comm.hears`), from what they
    held before the tick (synchronous). Updates ``heard`` in place and returns the changes as
    ``(node, robot, old report, new report)``."""
    before = {node: list(heard[node]) for node in nodes}
    changes = []
    for a, node in enumerate(nodes):
        sources = [nodes[b] for b in np.flatnonzero(hears[a])]
        row = heard[node]
        for j in range(len(row)):
            best = before[node][j]
            for source in sources:
                report = before[source][j]
                if report is not None and (best is None or report.stamp > best.stamp):
                    best = report
            if best is not row[j]:
                changes.append((node, j, row[j], best))
                row[j] = best
    return changes


@dataclass(frozen=True)
class Report:
    """What robot ``robot`` told about itself at ``stamp``: its grid-frame ``pose`` (x, y), its
    map-frame ``goal`` (None: none), its map (``snapshot``, shared, never modified; None under
    ``map_mode=shared``) and that map's ``version`` (``TeamMap.robot_versions``)."""

    robot: int
    stamp: float
    pose: Tuple[float, float]
    goal: Optional[Tuple[float, float]]
    snapshot: Optional[np.ndarray]
    version: int


@dataclass(frozen=True)
class NavigationMap:
    """A knowledge map as a robot's navigation plans on it (``TeamMap``'s ``merged``,
    ``inflation`` and ``shape``, which ``Navigator`` and ``Traffic`` read)."""

    merged: np.ndarray
    inflation: object

    @property
    def shape(self) -> Tuple[int, int]:
        return self.merged.shape


class TeamKnowledge:
    """What every node knows, across the ticks of one episode (see the module docstring).

    Nodes ``0 .. n-1`` are the robots, node ``n`` the base station at grid-frame ``base_xy``.
    """

    def __init__(self, sim, params: SimParams, base_xy: Tuple[float, float]) -> None:
        self.sim = sim
        self.params = params
        self.n = sim.n_robots
        self.base = self.n
        self.base_xy = (float(base_xy[0]), float(base_xy[1]))
        check_supported(params)
        self.maps = sim.team_map.per_robot
        #: heard[node][robot]: the latest report of robot that reached node (None: none yet)
        self.heard: List[List[Optional[Report]]] = [[None] * self.n for _ in range(self.n + 1)]
        self._snapshots: List[Optional[np.ndarray]] = [None] * self.n
        self._snapshot_versions = [-1] * self.n
        height, width = sim.team_map.shape
        self.map_bytes = height * width + MAP_HEADER_BYTES
        self.bytes_exchanged = 0
        #: per tick with >= 2 live robots: the share of their pairs that are linked
        self.pair_fractions: List[float] = []
        #: per robot: whether the base station heard it at the last exchange
        self.contact = np.zeros(self.n, dtype=bool)
        #: False once the base station died (``comm_base_failure``): it is then no node
        self.base_alive = True
        #: the live robots in groups that hear each other (sorted tuples, by lowest index)
        self.groups: List[Tuple[int, ...]] = []
        self._base_map: Optional[np.ndarray] = None
        self._base_ever: Optional[np.ndarray] = None   # stage: cells the base ever knew
        #: this tick's knowledge maps, by the stamps of the reports they merge (the nodes of a
        #: group hold the same reports: one map for all of them), and their inflation layers
        #: (by the map's id; layers are reused across ticks from the pool)
        self._held_maps: Dict[Tuple, np.ndarray] = {}
        self._layers: Dict[int, object] = {}
        self._layer_pool: List[object] = []

    # -- the exchange ------------------------------------------------------------------------------
    def exchange(self, now: float, goals: Sequence[Optional[Tuple[float, float]]]) -> np.ndarray:
        """One tick's exchange at time ``now``; ``goals[j]``: robot j's current map-frame goal.
        Returns the (n,) bool contact of each robot with the base station."""
        sim = self.sim
        alive = [sim.alive(j) for j in range(self.n)]
        for j in range(self.n):
            if alive[j]:
                robot = sim.robots[j]
                snapshot, version = self._snapshot(j)
                self.heard[j][j] = Report(j, now, (robot.x, robot.y), goals[j], snapshot, version)
        xy = [(sim.robots[j].x, sim.robots[j].y) if alive[j] else None for j in range(self.n)]
        positions, index = comm.nodes_of(xy, self.base_xy)
        if not self.base_alive:   # a dead base station is no node
            positions, index = positions[:-1], index[:-1]
        p = self.params
        adjacency = comm.links(positions, p.comm_range, p.comm_model, sim.caster)
        live = len(index) - (1 if self.base_alive else 0)   # the robot nodes come first
        fraction = comm.linked_pair_fraction(adjacency[:live, :live])
        if fraction is not None:
            self.pair_fractions.append(fraction)
        hears = comm.hears(adjacency, p.comm_relay)
        nodes = [self.base if i < 0 else i for i in index]
        for _node, _robot, old, best in take_freshest(self.heard, nodes, hears):
            self.bytes_exchanged += REPORT_BYTES
            if self.maps and (old is None or best.snapshot is not old.snapshot):
                self.bytes_exchanged += self.map_bytes
        self.contact = np.zeros(self.n, dtype=bool)
        if self.base_alive:
            base_row = hears[live]
            for b, node in enumerate(nodes[:live]):
                self.contact[node] = bool(base_row[b])
        if p.comm_relay:
            groups = {tuple(nodes[b] for b in np.flatnonzero(hears[a, :live]))
                      for a in range(live)}
        else:   # direct links only: no two robots hold the same reports, each plans alone
            groups = {(node,) for node in nodes[:live]}
        self.groups = sorted(groups)
        self._base_map = None
        self._held_maps, self._layers = {}, {}
        self._update_base_ever()
        return self.contact.copy()

    def _snapshot(self, j: int) -> Tuple[Optional[np.ndarray], int]:
        version = self.sim.team_map.robot_versions[j]
        if not self.maps:
            return None, version
        if self._snapshot_versions[j] != version:
            self._snapshots[j] = self.sim.team_map.robot_map(j).copy()
            self._snapshot_versions[j] = version
        return self._snapshots[j], version

    # -- what a node knows ---------------------------------------------------------------------
    def holds_current(self, node: int) -> bool:
        """Whether ``node`` holds every robot's map as it is now (its knowledge is the team map)."""
        return self._holds_every_current_map(node)

    def _holds_every_current_map(self, node: int) -> bool:
        versions = self.sim.team_map.robot_versions
        return all(r is not None and r.version == versions[j]
                   for j, r in enumerate(self.heard[node]))

    def knowledge_map(self, node: int, own_current: bool = False) -> np.ndarray:
        """``node``'s knowledge map (do not modify it): the team map itself when it holds every
        current map, else the cell-wise max of the maps it holds (``own_current``: a robot's own
        map as it is now, not as of its last report). Without ``own_current`` one array per set
        of held reports and tick: the members of a group get the same array."""
        if self.holds_current(node) or not self.maps:
            return self.sim.merged_map
        if own_current:
            return self.merge_held(node, own_current)
        key = tuple(None if r is None else r.stamp for r in self.heard[node])
        grid = self._held_maps.get(key)
        if grid is None:
            grid = self._held_maps[key] = self.merge_held(node)
        return grid

    def navigation_maps(self) -> List[Optional[NavigationMap]]:
        """Per robot, the map its navigation plans on until the next tick: its knowledge map
        (its own map and the reports it holds, as of this tick) with an inflation layer of its
        own, or None (the team map, which the simulator keeps current step by step) when it
        holds every robot's current map, and for a dead robot. So a robot never plans a path
        through what has not reached it; with every pair linked (``comm_range: inf``) every
        robot navigates on the team map, as before issue 24."""
        out: List[Optional[NavigationMap]] = [None] * self.n
        if not self.maps:
            return out
        for j in range(self.n):
            if self.sim.alive(j) and not self._holds_every_current_map(j):
                grid = self.knowledge_map(j)
                out[j] = NavigationMap(grid, self.inflation_of(grid))
        return out

    def merge_held(self, node: int, own_current: bool = False) -> np.ndarray:
        """The cell-wise max of the maps of the reports ``node`` holds (a new array)."""
        team = self.sim.team_map
        merged = np.full(team.shape, -1, dtype=np.int8)
        for j, report in enumerate(self.heard[node]):
            grid = team.robot_map(j) if own_current and j == node else \
                None if report is None else report.snapshot
            if grid is not None:
                np.maximum(merged, grid, out=merged)
        return merged

    def base_map(self) -> np.ndarray:
        """The base station's knowledge map as of the last exchange."""
        if self._base_map is None:
            self._base_map = self.knowledge_map(self.base)
        return self._base_map

    def inflation_of(self, grid: np.ndarray):
        """The inflation layer of a knowledge map ``grid`` (the team map's own when ``grid`` is
        the team map; else a layer rebuilt for it once per tick, valid until the next tick)."""
        team = self.sim.team_map
        if grid is self.sim.merged_map:
            return team.inflation
        layer = self._layers.get(id(grid))
        if layer is not None:
            return layer
        if len(self._layers) == len(self._layer_pool):
            height, width = team.shape
            p, res = self.params, team.resolution
            self._layer_pool.append(_core.InflationLayer(height, width, p.robot_radius / res,
                                                         p.inflation_radius / res))
        layer = self._layer_pool[len(self._layers)]
        layer.rebuild(grid)
        self._layers[id(grid)] = layer
        return layer

    def _update_base_ever(self) -> None:
        if not self.sim.team_map.log_odds:
            return   # monotone maps: what the base knows only grows
        grid = self.base_map()
        if self._base_ever is None:
            self._base_ever = np.zeros(grid.shape, dtype=bool)
        np.logical_or(self._base_ever, grid >= 0, out=self._base_ever)

    def base_known(self, mask: np.ndarray) -> int:
        """Cells of ``mask`` the base station knows (``stage``: has ever known)."""
        if self._base_ever is not None:
            return int(np.count_nonzero(self._base_ever & mask))
        if not any(self.heard[self.base]):
            return 0
        return int(_core.count_known(self.base_map(), mask))

    def last_heard(self, node: int, robot: int) -> Optional[Report]:
        """The latest report of ``robot`` that reached ``node`` (its age: now - stamp)."""
        return self.heard[node][robot]

    # -- end-of-run measures -------------------------------------------------------------------
    def knowledge_coverage(self, mask: np.ndarray, n_explorable: int) -> List[float]:
        """Per robot: the share of the explorable cells its knowledge map holds now (its own
        current map and the reports it holds)."""
        out = []
        for j in range(self.n):
            grid = self.knowledge_map(j, own_current=True)
            out.append(float(_core.count_known(np.ascontiguousarray(grid), mask)) / n_explorable)
        return out

    def overlap(self) -> Optional[float]:
        """Cells known in more than one robot's own map / cells known in any (``None`` under
        ``map_mode=shared`` or with no cell known)."""
        if not self.maps:
            return None
        team = self.sim.team_map
        count = np.zeros(team.shape, dtype=np.int32)
        for j in range(self.n):
            count += team.robot_map(j) >= 0
        seen = int(np.count_nonzero(count))
        return float(np.count_nonzero(count > 1)) / seen if seen else None

    def comm_fraction(self) -> Optional[float]:
        """Mean over the ticks with two or more live robots of the share of their pairs linked."""
        return float(np.mean(self.pair_fractions)) if self.pair_fractions else None
