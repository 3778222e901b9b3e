"""Teammates as obstacles, and who gives way: perception and the deadlock rule (``fidelity="stage"``).

**Perception.** Robot i sees teammate j (alive or dead: a dead robot stays an obstacle) when j's
disc comes within ``obstacle_range`` of i's centre (costmap_2d's ``obstacle_range``) and the
ground-truth ray from i's centre towards j's reaches j's disc before a wall: what i's lidar would
show it, all around. As costmap_2d's obstacle layer keeps a mark until a beam clears it, i
remembers where it last saw j while j is out of view, and forgets it once that spot is in view
(within range, line of sight) and j is not there, or once it sees j elsewhere. Seen and remembered
teammates are handed to each :class:`~coexplore.sim.navigation.Navigator` every step; nothing is
written into a map. (Without the memory a robot that loses sight of a teammate in a doorway while
detouring round it turns back to the doorway, sees it again, and oscillates.) Only a teammate i
sees now can be asked to yield.

**Deadlock rule.** Robots are ranked: one with an active goal outranks one without (idle, done,
aborted), and among equals the lower index wins (``robot_0`` first). When robot i is *blocked* by
teammate j (:attr:`Navigator.blocked_by`: j's disc lies on i's path ahead and no detour of at
most ``teammate_detour`` times the length exists):

- if j ranks below i, is alive and is not driven by an external ``cmd_vel``, j *yields* to i: it
  leaves its goal aside and drives to a free cell within ``yield_radius`` chosen, in this order
  of preference, (1) off i's path (every point of i's remaining path at least
  ``r_i + r_j + teammate_margin`` away, so i can go on as planned), (2) beside i's path, at the
  largest clearance from it within ``DODGE_RADIUS``, when i then has a path around j (checked with
  i's own planner), the nearer of (1) and (2) winning, (3) otherwise as far from i as the window allows (backing off, as
  move_base's recovery would; in a corridor narrower than two robots this is repeated until j
  is out of the corridor). j holds there while i still needs the way (i still blocked by j, or i's
  remaining path passing within ``HOLD_MARGIN`` of j's disc) and resumes its own goal
  ``YIELD_RELEASE`` s after that, or after ``yield_timeout`` s at the latest (then j does not yield to
  i again for another ``yield_timeout``). While yielding j's stuck timer pauses.
- otherwise i waits (j will move on, or j is dead or remote-controlled and never will).

A waiting robot's stuck timer runs: without 0.1 m of progress for ``stuck_timeout`` its goal is
ABORTED ("..., blocked by robot_j"), as any stuck goal is. So nobody waits for ever: in any cycle
of blocked robots the highest-ranked one is blocked by a lower-ranked one, which yields; a robot
that cannot be made to yield holds the others up for ``stuck_timeout`` at most; and an aborted
robot ranks below every robot with a goal, so it yields to them next.
"""
from __future__ import annotations

import math
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np
from scipy.spatial import cKDTree

from coexplore import _core
from coexplore.frontiers import distance_field
from coexplore.sim.navigation import Teammate
from coexplore.sim.params import SimParams

__all__ = ["Traffic", "HOLD_MARGIN", "YIELD_RELEASE"]

#: A yielding robot holds while the requester's remaining path passes this close (m) beyond
#: touching distance plus ``teammate_margin``: the requester has not got past yet.
HOLD_MARGIN = 0.3
#: A yielding robot resumes its goal this long (s) after the last request or renewal.
YIELD_RELEASE = 0.5
#: A yielding robot whose requester is still blocked this long (s) after it reached its yield point
#: (or three times as long after the point was chosen, if it does not get there) looks for a better
#: one.
RECOMPUTE_PERIOD = 1.0
#: Extra clearance (m) a yield point keeps beyond the requester's conflict distance.
PARK_EXTRA = 0.02
#: A yielding robot steps aside (preference 2) within this distance (m) of where it is.
DODGE_RADIUS = 0.75
#: Teams larger than this find the pairs within reach with numpy (smaller ones: a plain loop is
#: faster).
NUMPY_PAIRS = 12
#: Clearance (m) beyond touching that a yielding robot keeps from its teammates on the way.
YIELD_CONTACT_MARGIN = 0.01


class Traffic:
    """Perception of teammates and the yield protocol for one :class:`Simulator`."""

    def __init__(self, params: SimParams, resolution: float, caster) -> None:
        self.params = params
        self.resolution = float(resolution)
        self.caster = caster
        self.requests = 0                                 #: yield requests granted
        self._computed: Dict[int, float] = {}             # yielder -> when its point was chosen
        self._cooldown: Dict[Tuple[int, int], float] = {}  # (yielder, requester) -> until
        self._memory: List[Dict[int, Tuple[float, float]]] = []   # robot -> {teammate: last seen}
        #: For every robot, the teammates it sees now (the others it perceives are remembered).
        self.visible: List[set] = []
        self._map_of = None   # set by coordinate(): robot index -> the map it navigates on

    # -- perception ------------------------------------------------------------------------------
    def perceive(self, robots: Sequence) -> List[List[Teammate]]:
        """For every robot, its teammate obstacles: ``(index, x, y, radius)``, those it sees now
        where they are, then those it remembers where it saw them last."""
        n = len(robots)
        seen = self._visible_now(robots)
        if len(self._memory) != n:
            self._memory = [dict() for _ in range(n)]
            self.visible = [set() for _ in range(n)]
        radius = self.params.robot_radius
        reach = self.params.obstacle_range + radius
        for i, robot in enumerate(robots):
            memory, now = self._memory[i], seen[i]
            visible = {t[0] for t in now}
            self.visible[i] = visible
            for j, x, y, _ in now:
                memory[j] = (x, y)
            for j, (x, y) in list(memory.items()):
                if j in visible:
                    continue
                if not robot.alive or self._in_view(robot, x, y, reach):
                    del memory[j]                       # the spot is in view and empty: cleared
                else:
                    now.append((j, x, y, radius))
        return seen

    def _in_view(self, robot, x: float, y: float, reach: float) -> bool:
        """Whether a disc at (x, y) would be within ``reach`` of ``robot`` and in line of sight."""
        dist = math.hypot(x - robot.x, y - robot.y)
        if dist > reach:
            return False
        if dist <= 1e-9:
            return True
        free = self.caster.cast_beam(robot.x, robot.y, math.atan2(y - robot.y, x - robot.x), dist)
        return free >= dist - self.params.robot_radius - 1e-6

    def _visible_now(self, robots: Sequence) -> List[List[Teammate]]:
        """For every robot, the teammates it sees now (range and line of sight)."""
        n = len(robots)
        seen: List[List[Teammate]] = [[] for _ in range(n)]
        if n < 2:
            return seen
        radius = self.params.robot_radius
        reach = self.params.obstacle_range + radius
        reach2 = reach * reach
        if n <= NUMPY_PAIRS:
            pairs = []
            for i in range(n):
                a = robots[i]
                for j in range(i + 1, n):
                    b = robots[j]
                    d2 = (a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y)
                    if d2 <= reach2:
                        pairs.append((i, j, d2))
        else:
            xy = np.array([(r.x, r.y) for r in robots], dtype=np.float64)
            upper = np.triu_indices(n, 1)
            d2 = np.sum((xy[upper[0]] - xy[upper[1]]) ** 2, axis=1)
            close = np.flatnonzero(d2 <= reach2)
            pairs = zip(upper[0][close].tolist(), upper[1][close].tolist(), d2[close].tolist())
        for i, j, d2 in pairs:
            a, b = robots[i], robots[j]
            if not (a.alive or b.alive):
                continue
            if not self._in_view(a, b.x, b.y, math.inf):
                continue                                  # a wall between them
            if a.alive:
                seen[i].append((j, b.x, b.y, radius))
            if b.alive:
                seen[j].append((i, a.x, a.y, radius))
        return seen

    # -- the deadlock rule -----------------------------------------------------------------------
    @staticmethod
    def rank(robot) -> Tuple[int, int]:
        """Smaller ranks first: an active goal before none, then the lower index."""
        return (0 if robot.navigator.active else 1, robot.index)

    def coordinate(self, robots: Sequence, now: float, team_map, planner,
                   seen: List[List[Teammate]], map_of=None) -> None:
        """After the robots moved: grant, renew and end yields. ``map_of(i)``: the map robot i
        navigates on (None: every robot on ``team_map``); a yield path is planned on the
        yielder's, the requester's detour on the requester's."""
        self._map_of = map_of if map_of is not None else (lambda i: team_map)
        # Requests from blocked robots to lower-ranked blockers; the highest-ranked wins.
        wanted: Dict[int, object] = {}
        for robot in robots:
            nav = robot.navigator
            j = nav.blocked_by
            if not robot.alive or j is None or not nav.active or nav.yield_to is not None:
                continue
            other = robots[j]
            if j not in self.visible[robot.index]:
                continue                      # blocked where j was last seen: j is elsewhere
            if not self._can_yield(other) or self.rank(other) < self.rank(robot):
                continue
            if self._cooldown.get((j, robot.index), -math.inf) > now:
                continue
            if j not in wanted or self.rank(robot) < self.rank(wanted[j]):
                wanted[j] = robot
        for j, requester in wanted.items():
            self._grant(robots, robots[j], requester, now, team_map, planner, seen)
        # Renewals and ends.
        for robot in robots:
            nav = robot.navigator
            if nav.yield_to is None:
                continue
            requester = robots[nav.yield_to]
            if not self._can_yield(robot) or not requester.alive:
                nav.end_yield(now, (robot.x, robot.y))
                continue
            if self._still_needed(requester, robot):
                nav.renew_yield(now)
            if now - nav.yield_since > self.params.yield_timeout:
                self._cooldown[(robot.index, requester.index)] = now + self.params.yield_timeout
                nav.end_yield(now, (robot.x, robot.y))
            elif now - nav.yield_renewed > YIELD_RELEASE:
                nav.end_yield(now, (robot.x, robot.y))

    def _can_yield(self, robot) -> bool:
        return robot.alive and robot.cmd_vel is None

    def _grant(self, robots, yielder, requester, now: float, team_map, planner, seen) -> None:
        nav = yielder.navigator
        if nav.yield_to == requester.index:
            nav.renew_yield(now)
            # The requester is still blocked although the yielder has held its point for a while
            # (or did not get there): look for a better one.
            reached = nav.yield_reached
            if reached is not None:
                if now - reached < RECOMPUTE_PERIOD:
                    return
            elif now - self._computed.get(yielder.index, -math.inf) < 3 * RECOMPUTE_PERIOD:
                return
        path = self._yield_path(robots, yielder, requester, self._map_of(yielder.index), planner,
                                seen)
        self._computed[yielder.index] = now
        if path is None:
            return
        if nav.yield_to != requester.index:
            self.requests += 1
        nav.start_yield(requester.index, path, now)

    def _still_needed(self, requester, yielder) -> bool:
        rnav = requester.navigator
        if not rnav.active:
            return False
        if rnav.blocked_by == yielder.index:
            return True
        p = self.params
        ahead = rnav.path_ahead()
        if len(ahead) == 0:
            return False
        near = 2 * p.robot_radius + p.teammate_margin + HOLD_MARGIN
        d2 = (ahead[:, 0] - yielder.x) ** 2 + (ahead[:, 1] - yielder.y) ** 2
        return bool(np.any(d2 < near * near))

    # -- the yield point -------------------------------------------------------------------------
    def _yield_path(self, robots, yielder, requester, team_map, planner,
                    seen) -> Optional[np.ndarray]:
        """Grid-frame path from the yielder to its yield point, or None (no room to yield)."""
        p = self.params
        res = self.resolution
        h, w = team_map.shape
        radius = p.robot_radius
        n = int(math.ceil(p.yield_radius / res))
        rj, cj = int(math.floor(yielder.y / res)), int(math.floor(yielder.x / res))
        if not (0 <= rj < h and 0 <= cj < w):
            return None
        r0, r1, c0, c1 = max(0, rj - n), min(h, rj + n + 1), max(0, cj - n), min(w, cj + n + 1)
        # The others, at their current positions: the requester always, the rest if perceived.
        others = {requester.index: requester}
        for k, _, _, _ in seen[yielder.index]:
            others[k] = robots[k]
        passable = self._window_costmap(team_map, (r0, r1, c0, c1),
                                        [yielder] + list(others.values()))
        ys = (np.arange(r0, r1, dtype=np.float64) + 0.5) * res
        xs = (np.arange(c0, c1, dtype=np.float64) + 0.5) * res
        cx, cy = np.meshgrid(xs, ys)
        contact = 2 * radius + YIELD_CONTACT_MARGIN
        conflict = 2 * radius + p.teammate_margin
        park = passable.copy()
        for k, other in others.items():
            d2 = (cx - other.x) ** 2 + (cy - other.y) ** 2
            passable &= d2 >= contact * contact
            if k != requester.index:
                park &= d2 >= conflict * conflict
        park &= passable
        grid = np.where(passable, 0, 100).astype(np.int8)
        grid[rj - r0, cj - c0] = 0
        dist = distance_field(grid, np.array([[rj - r0, cj - c0]]))
        reach = np.isfinite(dist) & park
        reach[rj - r0, cj - c0] = False                  # staying put is no yield
        if not reach.any():
            return None
        rows, cols = np.nonzero(reach)
        px, py, d = cx[rows, cols], cy[rows, cols], dist[rows, cols]
        has_path = requester.navigator.path is not None
        clearance = self._clearance(requester, px, py, cx, cy)
        choice = None
        off = clearance >= conflict + PARK_EXTRA                    # (1) off the path
        if has_path and off.any():
            k = np.flatnonzero(off)[np.argmin(d[off])]
            choice = (k, d[k])
        close = np.flatnonzero(d <= DODGE_RADIUS / res)             # (2) beside the path
        if has_path and len(close) and (choice is None or choice[1] > d[close].min()):
            best = clearance[close].max()
            here = self._clearance(requester, np.array([yielder.x]), np.array([yielder.y]),
                                   cx, cy)[0]
            side = close[clearance[close] >= best - 0.5 * res]
            k = side[np.argmin(d[side])]
            if best > here + res and (choice is None or d[k] < choice[1]) and \
                    self._requester_gets_round(requester, px[k], py[k], yielder, team_map,
                                               planner, seen):
                choice = (k, d[k])
        if choice is None:                                         # (3) back off
            away = np.hypot(px - requester.x, py - requester.y)
            now_away = math.hypot(yielder.x - requester.x, yielder.y - requester.y)
            if away.max() > now_away + 2 * res:
                far = np.flatnonzero(away >= away.max() - 0.5 * res)
                k = far[np.argmin(d[far])]
                choice = (k, d[k])
        if choice is None:
            return None
        k = choice[0]
        tr, tc = rows[k] + r0, cols[k] + c0
        mask = radius / res + 1e-6
        discs = np.array([(o.y / res, o.x / res, contact / res, mask) for o in others.values()]
                         + [(yielder.y / res, yielder.x / res, 0.0, mask)])
        cells = planner.plan(team_map.merged, team_map.inflation, rj, cj, tr + 0.5, tc + 0.5, 0.5,
                             obstacles=discs)
        if cells is None:
            return None
        path = (cells[:, ::-1].astype(np.float64) + 0.5) * res
        path[0] = (yielder.x, yielder.y)
        return path

    def _window_costmap(self, team_map, window, bodies) -> np.ndarray:
        """Cells of ``window`` (r0, r1, c0, c1) a robot's centre may pass, with the occupied cells
        under the ``bodies``' discs taken out of the map (other robots' lidar marks them; see
        ``_core.PathPlanner.plan`` masks): a local inflation layer over the window padded by the
        inflation radius, so walls just outside still count."""
        p = self.params
        res = self.resolution
        h, w = team_map.shape
        r0, r1, c0, c1 = window
        pad = int(math.ceil(p.inflation_radius / res)) + 1
        q0, q1, d0, d1 = max(0, r0 - pad), min(h, r1 + pad), max(0, c0 - pad), min(w, c1 + pad)
        sub = team_map.merged[q0:q1, d0:d1].copy()
        rr = np.arange(q0, q1, dtype=np.float64)[:, None]
        cc = np.arange(d0, d1, dtype=np.float64)[None, :]
        for body in bodies:
            by, bx = body.y / res, body.x / res
            ey = np.maximum(np.maximum(rr - by, by - (rr + 1.0)), 0.0)
            ex = np.maximum(np.maximum(cc - bx, bx - (cc + 1.0)), 0.0)
            under = (ey ** 2 + ex ** 2 < (p.robot_radius / res) ** 2) & (sub >= 65)
            sub[under] = 0
        layer = _core.InflationLayer(sub.shape[0], sub.shape[1], p.robot_radius / res,
                                     p.inflation_radius / res)
        layer.rebuild(sub)
        cost = layer.costmap(sub)[r0 - q0:r1 - q0, c0 - d0:c1 - d0]
        return (cost == _core.COST_FREE) | (cost == _core.COST_INFLATED)

    def _clearance(self, requester, px: np.ndarray, py: np.ndarray, cx, cy) -> np.ndarray:
        """Distance from each point to the requester's remaining path (near the window)."""
        path = requester.navigator.path_ahead(whole=True)
        pad = 2 * self.params.robot_radius + self.params.teammate_margin + HOLD_MARGIN
        inside = ((path[:, 0] >= cx[0, 0] - pad) & (path[:, 0] <= cx[0, -1] + pad)
                  & (path[:, 1] >= cy[0, 0] - pad) & (path[:, 1] <= cy[-1, 0] + pad))
        pts = path[inside]
        if len(pts) == 0:
            return np.full(px.shape, np.inf)
        d, _ = cKDTree(pts).query(np.column_stack([px, py]))
        return np.asarray(d, dtype=np.float64)

    def _requester_gets_round(self, requester, x: float, y: float, yielder, team_map, planner,
                              seen) -> bool:
        """Whether the requester finds a detour with the yielder at (x, y)."""
        radius = self.params.robot_radius
        mates = [(yielder.index, x, y, radius)]
        mates += [m for m in seen[requester.index] if m[0] != yielder.index]
        return requester.navigator.find_detour(requester.x, requester.y,
                                               self._map_of(requester.index), planner,
                                               mates) is not None
