"""Navigation like move_base, for one simulated robot.

Global planning is A* (C++ :class:`coexplore._core.PathPlanner`) on the team's merged map with an
inflation layer: cells where the robot's disc would overlap a known obstacle are impassable,
a band of ``inflation_margin`` beyond is passable but penalised, unknown cells are impassable.
The goal region is every passable cell within ``goal_tolerance`` of the goal, so a frontier
next to a wall is still reachable. The robot follows the path with a carrot ``lookahead``
ahead (holonomic: it drives straight at the carrot at up to ``max_speed`` and turns towards
its direction of travel at up to ``max_turn``).

Replanning happens when a goal arrives, every ``replan_period``, and when the robot is
blocked (its move was cut short by a wall the map did not show yet). The goal is ABORTED when
no path exists or when the robot makes no 0.1 m of progress for ``stuck_timeout`` seconds, and
SUCCEEDED once the robot is within ``goal_tolerance`` of it and has turned on the spot to the
goal's yaw (within ``goal_yaw_tolerance``; without a yaw: to face the goal point). The allocator
sends yaw = bearing from the robot to the frontier, so a frontier that lies behind the robot
gets looked at, as with move_base.

Teammates (``fidelity="stage"``; with ``ideal`` robots ignore each other, as in v1). The driver
passes the teammates the robot currently perceives (:mod:`coexplore.sim.traffic`: within
``obstacle_range`` with a line of sight) to :meth:`Navigator.command`. They are a dynamic
obstacle layer over the static inflation, rebuilt from their current positions at every plan and
never written into the map (move_base's local obstacle layer): a path point is *in conflict* with
teammate j when it lies closer than ``r_self + r_j + teammate_margin`` to j's centre (and closer
than the robot is now, so a robot that is already near j may move away). A plan first ignores
teammates; when that path conflicts with one, the robot replans around them (a disc per teammate
blocks the cells, :class:`coexplore._core.PathPlanner` ``obstacles``) from where it is to a point
``REJOIN`` beyond the last conflict (a local search, :meth:`Navigator.find_detour`), and takes the
detour if it costs at most ``teammate_detour`` times that stretch of the direct path plus
``DETOUR_SLACK``. Otherwise it keeps
the direct path, is *blocked by* that teammate (:attr:`Navigator.blocked_by`), drives on until the
conflict is ``STOP_AHEAD`` ahead and waits there, retrying the detour every
``BLOCKED_REPLAN_INTERVAL``; the stuck timer runs, so after ``stuck_timeout`` without progress the
goal is ABORTED as before. Who gives way is decided by :mod:`coexplore.sim.traffic` (the
deadlock rule): a lower-priority robot is asked to yield and moves, through
:meth:`Navigator.start_yield`, to a free cell off the other's path or backs away from it.

All coordinates here are in the grid frame (see :mod:`coexplore.sim.frame`).
"""
from __future__ import annotations

import enum
import math
from typing import Optional, Sequence, Tuple

import numpy as np

from coexplore.sim.params import SimParams

__all__ = ["GoalStatus", "Navigator", "Teammate"]

#: A perceived teammate: (index, x, y, radius), grid frame, metres.
Teammate = Tuple[int, float, float, float]

#: Progress (m) that resets the stuck timer.
PROGRESS_DISTANCE = 0.1
#: A move shorter than this fraction of the commanded one counts as blocked.
BLOCKED_FRACTION = 0.5
#: Minimum time between replans triggered by blocking (s).
BLOCKED_REPLAN_INTERVAL = 0.5
#: Closer than this (m) to its goal point a robot does not turn to face it.
FACING_MIN_DISTANCE = 0.05
#: How far along the path (in path cells) the progress search looks ahead each step.
PROGRESS_WINDOW = 25
#: A robot blocked by a teammate stops when the first conflicting path point is this close (m,
#: along the path): near enough to show it is waiting, far enough not to touch.
STOP_AHEAD = 0.25
#: A detour around teammates may cost this much (m) more than ``teammate_detour`` times the path
#: through them (short paths need room to get round a robot at all).
DETOUR_SLACK = 3.0
#: Masks (cells) reach this far beyond a robot's disc: a lidar hit on a disc lies in a cell that
#: the disc touches, so the robot's marks are exactly the occupied cells its disc overlaps.
MASK_SLACK = 1e-6
#: A detour around teammates rejoins the path this far (m) beyond the last conflicting point.
REJOIN = 0.5
#: A yielding robot holds once it is this close (m) to its yield point.
YIELD_REACHED = 0.03


class GoalStatus(str, enum.Enum):
    """Navigation status, named as actionlib_msgs/GoalStatus."""

    IDLE = "IDLE"              #: no goal was ever sent
    ACTIVE = "ACTIVE"
    SUCCEEDED = "SUCCEEDED"
    ABORTED = "ABORTED"
    PREEMPTED = "PREEMPTED"    #: cancelled, or replaced by a new goal


class Navigator:
    """Goal handling, global planning and path following for one robot."""

    def __init__(self, params: SimParams, resolution: float) -> None:
        self.params = params
        self.resolution = float(resolution)
        self.status = GoalStatus.IDLE
        self.goal: Optional[Tuple[float, float]] = None
        self.goal_yaw: Optional[float] = None
        self.abort_reason = ""
        self.path: Optional[np.ndarray] = None       # (K, 2) grid-frame points (m)
        self._points: list = []                      # the same as tuples (fast to scan)
        self.plans = 0
        self.aborted = 0
        self.succeeded = 0
        self._plan_time = -math.inf
        self._replan = False
        self._index = 0
        self._progress_xy = (0.0, 0.0)
        self._progress_time = 0.0
        self._last_blocked_plan = -math.inf
        self._direct_cost = 0.0                      # planner cost of the last direct plan
        self._no_path = False                        # the last plan failed (stage: retrying)
        self._bodies: Optional[Sequence[Teammate]] = None   # the team's discs (stage)
        #: Index of the teammate whose disc blocks the path ahead with no detour, else None.
        self.blocked_by: Optional[int] = None
        self.teammate_replans = 0     #: plans around teammates (stage)
        self.yields = 0               #: yield manoeuvres started (stage)
        # Yielding (a manoeuvre between goals, see start_yield); None when not yielding.
        self.yield_to: Optional[int] = None
        self._yield_point: Optional[Tuple[float, float]] = None
        self._yield_points: list = []
        self._yield_index = 0
        self._yield_since = 0.0
        self._yield_renewed = 0.0
        self._yield_reached: Optional[float] = None

    # -- goal API (what a move_base action server needs) -----------------------------------------
    def send_goal(self, gx: float, gy: float, now: float, robot_xy: Tuple[float, float],
                  yaw: Optional[float] = None) -> None:
        """Start navigating to grid-frame point (gx, gy), ending at grid-frame ``yaw`` (None: face
        the goal point); a running goal is preempted."""
        if not (math.isfinite(gx) and math.isfinite(gy)):
            raise ValueError(f"navigation goal must be finite, got ({gx}, {gy})")
        if yaw is not None and not math.isfinite(yaw):
            raise ValueError(f"navigation goal yaw must be finite or None, got {yaw}")
        self.goal = (float(gx), float(gy))
        self.goal_yaw = None if yaw is None else float(yaw)
        self.status = GoalStatus.ACTIVE
        self.abort_reason = ""
        self.path = None
        self._no_path = False
        self._replan = True
        self._index = 0
        self._progress_xy = robot_xy
        self._progress_time = now

    def cancel(self) -> None:
        """Stop navigating; an active goal becomes PREEMPTED."""
        if self.status == GoalStatus.ACTIVE:
            self.status = GoalStatus.PREEMPTED
        self.path = None

    def abort(self, reason: str) -> None:
        """End the active goal as ABORTED (also used when the robot is killed)."""
        if self.status == GoalStatus.ACTIVE:
            self.status = GoalStatus.ABORTED
            self.abort_reason = reason
            self.aborted += 1
        self.path = None

    @property
    def active(self) -> bool:
        """Whether a goal is being pursued."""
        return self.status == GoalStatus.ACTIVE

    @property
    def waiting_for_path(self) -> bool:
        """An active goal without a path (``stage``: retried until ``stuck_timeout``)."""
        return self._no_path and self.status == GoalStatus.ACTIVE and self.yield_to is None

    # -- control ---------------------------------------------------------------------------------
    def command(self, x: float, y: float, yaw: float, now: float, team_map,
                planner, teammates: Optional[Sequence[Teammate]] = None,
                bodies: Optional[Sequence[Teammate]] = None
                ) -> Tuple[float, float, Optional[float]]:
        """Desired velocity ``(vx, vy, turn)`` in the grid frame for a robot at (x, y, yaw) at
        time ``now``; ``turn`` None means "turn towards the direction of travel". ``teammates``:
        the robots this one perceives (``(index, x, y, radius)``, grid frame); ``bodies``: every
        robot of the team, this one included (their poses are shared, as over tf), whose discs
        are masked out of the map when planning: both None with ``fidelity="ideal"``."""
        self._bodies = bodies
        if self.yield_to is not None:
            return self._yield_command(x, y, now, team_map, planner, teammates)
        if self.status != GoalStatus.ACTIVE:
            return 0.0, 0.0, 0.0
        p = self.params
        gx, gy = self.goal
        if math.hypot(gx - x, gy - y) <= p.goal_tolerance:
            self.blocked_by = None
            return self._arrive(x, y, yaw)
        if self._replan or now - self._plan_time >= p.replan_period - 1e-9:
            self._plan(x, y, now, team_map, planner, teammates)
            if self.status != GoalStatus.ACTIVE:
                return 0.0, 0.0, 0.0
        if now - self._progress_time > p.stuck_timeout:
            reason = f"no progress for {p.stuck_timeout:g} s" if self.path is not None \
                else f"no path to the goal for {p.stuck_timeout:g} s"
            if self.blocked_by is not None:
                reason += f", blocked by robot_{self.blocked_by}"
            self.abort(reason)
            return 0.0, 0.0, 0.0
        if self.path is None:
            return 0.0, 0.0, 0.0               # no path yet (stage): wait
        if teammates:
            conflict = self._conflict(x, y, teammates)
            if conflict is not None and now - self._last_blocked_plan >= BLOCKED_REPLAN_INTERVAL:
                self._last_blocked_plan = now
                if not self._plan(x, y, now, team_map, planner, teammates):
                    return 0.0, 0.0, 0.0
                conflict = self._conflict(x, y, teammates)
            if conflict is None:
                self.blocked_by = None
            else:
                ahead, index = conflict
                self.blocked_by = index
                if ahead <= STOP_AHEAD:
                    return 0.0, 0.0, 0.0       # wait for the teammate (or for it to yield)
        elif self.blocked_by is not None:
            self.blocked_by = None
        target = self._carrot(x, y)
        dx, dy = target[0] - x, target[1] - y
        dist = math.hypot(dx, dy)
        if dist < 1e-9:
            return 0.0, 0.0, None
        speed = min(p.max_speed, dist / p.time_step)
        return dx / dist * speed, dy / dist * speed, None

    def report_motion(self, x: float, y: float, commanded: float, moved: float, now: float) -> None:
        """After a step: the robot is at (x, y) after moving ``moved`` of ``commanded`` metres."""
        if self.status != GoalStatus.ACTIVE or self.yield_to is not None:
            return
        if math.hypot(x - self._progress_xy[0], y - self._progress_xy[1]) >= PROGRESS_DISTANCE:
            self._progress_xy = (x, y)
            self._progress_time = now
        if commanded > 1e-9 and moved < BLOCKED_FRACTION * commanded \
                and now - self._last_blocked_plan >= BLOCKED_REPLAN_INTERVAL:
            self._replan = True
            self._last_blocked_plan = now

    # -- yielding (stage; decided by coexplore.sim.traffic) ---------------------------------------
    def start_yield(self, requester: int, path: np.ndarray, now: float) -> None:
        """Give way to robot ``requester``: follow ``path`` ((K, 2) grid-frame points from the
        robot to its yield point) and hold there while :meth:`renew_yield` is called. A goal stays
        ACTIVE meanwhile and its stuck timer pauses (yielding is a recovery behaviour)."""
        if self.yield_to is None:
            self.yields += 1
            self._yield_since = now
        self.yield_to = int(requester)
        self.blocked_by = None
        self._yield_points = [tuple(q) for q in np.asarray(path, dtype=np.float64).tolist()]
        self._yield_point = self._yield_points[-1]
        self._yield_index = 0
        self._yield_renewed = now
        self._yield_reached = None

    def renew_yield(self, now: float) -> None:
        """The requester still needs the way kept clear."""
        self._yield_renewed = now

    def end_yield(self, now: float, robot_xy: Tuple[float, float]) -> None:
        """Stop yielding: back to the goal (if any) with a fresh stuck timer and a new plan."""
        if self.yield_to is None:
            return
        self.yield_to = None
        self._yield_point = None
        self._yield_points = []
        self._progress_xy = robot_xy
        self._progress_time = now
        self._replan = True
        self.blocked_by = None

    @property
    def yield_since(self) -> float:
        """When the current yield manoeuvre started (s)."""
        return self._yield_since

    @property
    def yield_renewed(self) -> float:
        """When the current yield was last requested or renewed (s)."""
        return self._yield_renewed

    @property
    def yield_reached(self) -> Optional[float]:
        """When the robot reached its current yield point (s), None before."""
        return self._yield_reached

    @property
    def yield_point(self) -> Optional[Tuple[float, float]]:
        """Where the robot yields to (grid frame), None when not yielding."""
        return self._yield_point

    def _yield_command(self, x: float, y: float, now: float, team_map, planner,
                       teammates) -> Tuple[float, float, Optional[float]]:
        """Drive along the yield path, then hold."""
        px, py = self._yield_point
        if math.hypot(px - x, py - y) <= YIELD_REACHED:
            if self._yield_reached is None:
                self._yield_reached = now
            return 0.0, 0.0, 0.0
        self._yield_index, target = carrot(self._yield_points, self._yield_index, x, y,
                                           self.params.lookahead)
        dx, dy = target[0] - x, target[1] - y
        dist = math.hypot(dx, dy)
        if dist < 1e-9:
            return 0.0, 0.0, 0.0
        speed = min(self.params.max_speed, dist / self.params.time_step)
        return dx / dist * speed, dy / dist * speed, None

    # -- internals -------------------------------------------------------------------------------
    def _arrive(self, x: float, y: float, yaw: float) -> Tuple[float, float, float]:
        """Within tolerance: turn to the goal yaw (or to face the goal point), then succeed."""
        p = self.params
        gx, gy = self.goal
        target = self.goal_yaw
        if target is None and math.hypot(gx - x, gy - y) > FACING_MIN_DISTANCE:
            target = math.atan2(gy - y, gx - x)
        if target is not None:
            error = target - yaw
            error = (error + math.pi) % (2.0 * math.pi) - math.pi
            if abs(error) > p.goal_yaw_tolerance:
                turn = max(-p.max_turn, min(p.max_turn, error / p.time_step))
                return 0.0, 0.0, turn
        self._succeed()
        return 0.0, 0.0, 0.0

    def _succeed(self) -> None:
        self.status = GoalStatus.SUCCEEDED
        self.succeeded += 1
        self.path = None

    def _plan(self, x: float, y: float, now: float, team_map, planner, teammates=None) -> bool:
        res = self.resolution
        row, col = int(math.floor(y / res)), int(math.floor(x / res))
        gx, gy = self.goal
        h, w = team_map.shape
        self._plan_time = now
        self._replan = False
        self.plans += 1
        cells = None
        tolerance = self.params.goal_tolerance / res
        if 0 <= row < h and 0 <= col < w:
            if teammates is None:                              # ideal: v1's call, bit for bit
                cells = planner.plan(team_map.merged, team_map.inflation, row, col, gy / res,
                                     gx / res, tolerance)
            else:                                              # robots' marks taken out
                cells = planner.plan(team_map.merged, team_map.inflation, row, col, gy / res,
                                     gx / res, tolerance,
                                     obstacles=self._discs(teammates, x, y, block=False))
        if cells is None:
            ex = max(0.0, -gx, gx - w * res)
            ey = max(0.0, -gy, gy - h * res)
            outside = math.hypot(ex, ey) > self.params.goal_tolerance   # nothing to wait for
            if teammates is not None and not outside:
                # stage: the way may be shut by a teammate or by where a map last saw one (cleared
                # by later beams): wait and retry, scanning, for stuck_timeout before giving up,
                # as move_base retries for its planner_patience.
                self.path = None
                self._no_path = True
                self.blocked_by = min(teammates, key=lambda t: (t[1] - x) ** 2
                                      + (t[2] - y) ** 2)[0] if teammates else None
                return False
            self.abort("no path to the goal")
            return False
        self._set_path(cells, x, y)
        self._no_path = False
        self._direct_cost = planner.last_cost
        if teammates and self._conflict(x, y, teammates, whole=True) is not None:
            # The direct path runs into a teammate: take a detour around the ones in view if it
            # is not much longer (else keep the direct path and wait, see command()).
            around = self.find_detour(x, y, team_map, planner, teammates)
            self.teammate_replans += 1
            self._last_blocked_plan = now
            if around is not None:
                self.path = around
                self._points = [tuple(q) for q in around.tolist()]
                self._index = 0
        return True

    def find_detour(self, x: float, y: float, team_map, planner,
                    teammates: Sequence[Teammate]) -> Optional[np.ndarray]:
        """A path ((K, 2) grid-frame points from (x, y)) that leaves the current path where it
        first conflicts with ``teammates``, goes round them and rejoins it ``REJOIN`` beyond the
        last conflict (or ends at the goal), costing at most ``teammate_detour`` times that stretch
        of the current path plus ``DETOUR_SLACK``; None when there is no such detour. A local
        search (move_base's local planner around the global plan): the cost bound also bounds the
        search, so a teammate that blocks a corridor costs little to find out about."""
        path = self.path
        if path is None or not teammates:
            return None
        p = self.params
        res = self.resolution
        own = p.robot_radius + p.teammate_margin
        bad = np.zeros(len(path), dtype=bool)
        for _, tx, ty, tr in teammates:
            limit = min((own + tr) ** 2, (x - tx) ** 2 + (y - ty) ** 2 - 1e-12)
            bad |= (path[:, 0] - tx) ** 2 + (path[:, 1] - ty) ** 2 < limit
        hits = np.flatnonzero(bad)
        if len(hits) == 0:
            return None
        h, w = team_map.shape
        row, col = int(math.floor(y / res)), int(math.floor(x / res))
        if not (0 <= row < h and 0 <= col < w):
            return None
        rejoin = int(hits[-1]) + int(math.ceil(REJOIN / res))
        steps = np.hypot(np.diff(path[:, 0]), np.diff(path[:, 1]))
        total = float(np.sum(steps))
        if rejoin >= len(path) - 1:
            gx, gy = self.goal
            target, tolerance, tail = (gy / res, gx / res), p.goal_tolerance / res, path[:0]
            stretch = total
        else:
            tx, ty = path[rejoin]
            target, tolerance, tail = (ty / res, tx / res), 0.5, path[rejoin + 1:]
            stretch = float(np.sum(steps[:rejoin]))
        # The planner's cost of that stretch of the current path (its share of the whole).
        direct = self._direct_cost * stretch / total if total > 0 else 0.0
        bound = direct * p.teammate_detour + DETOUR_SLACK / res
        cells = planner.plan(team_map.merged, team_map.inflation, row, col, target[0], target[1],
                             tolerance, obstacles=self._discs(teammates, x, y), max_cost=bound)
        if cells is None:
            return None
        around = (cells[:, ::-1].astype(np.float64) + 0.5) * res
        around[0] = (x, y)
        return np.concatenate([around, tail]) if len(tail) else around

    def _set_path(self, cells: np.ndarray, x: float, y: float) -> None:
        res = self.resolution
        self.path = (cells[:, ::-1].astype(np.float64) + 0.5) * res   # (row, col) -> (x, y) centres
        if len(self.path) == 1 and self.params.enter_goal_cell:
            # The robot's own cell is in the goal region (its centre lies within the tolerance)
            # while the robot itself may not be: drive to the centre, or it would stand still
            # until stuck_timeout aborts the goal (v1).
            self.path = np.vstack([self.path, self.path])
        self.path[0] = (x, y)                                            # start from where we are
        self._points = [tuple(p) for p in self.path.tolist()]
        self._index = 0

    def _discs(self, teammates, x: float, y: float, block: bool = True) -> np.ndarray:
        """(K, 4) planner discs (row, col, block radius, mask radius; cells): with ``block`` each
        perceived teammate blocks a disc of ``r_self + r_j + teammate_margin``; every robot's
        body (the last ``bodies``, else the teammates and this robot at (x, y)) is masked out of
        the map, where other robots' lidar mapped it (see ``_core.PathPlanner.plan``)."""
        res = self.resolution
        own = self.params.robot_radius + self.params.teammate_margin
        rows = [(ty / res, tx / res, (own + tr) / res, 0.0) for _, tx, ty, tr in teammates] \
            if block else []
        bodies = self._bodies
        if bodies is None:
            bodies = list(teammates) + [(-1, x, y, self.params.robot_radius)]
        rows += [(by / res, bx / res, 0.0, br / res + MASK_SLACK) for _, bx, by, br in bodies]
        return np.array(rows, dtype=np.float64).reshape(-1, 4)

    def _conflict(self, x: float, y: float, teammates,
                  whole: bool = False) -> Optional[Tuple[float, int]]:
        """``(distance along the path, teammate index)`` of the first path point ahead (within
        ``obstacle_range`` of path, or the whole path) that conflicts with a teammate; None."""
        path = self.path
        if path is None:
            return None
        start = self._index
        if not whole:
            return self._conflict_ahead(x, y, teammates)
        pts = path[start:]
        if len(pts) == 0:
            return None
        own = self.params.robot_radius + self.params.teammate_margin
        mates = np.array([(tx, ty, tr) for _, tx, ty, tr in teammates], dtype=np.float64)
        # Only points deeper into a disc than the robot is now count: near a teammate the robot
        # may still move away from it.
        limit = np.minimum((own + mates[:, 2]) ** 2,
                           (x - mates[:, 0]) ** 2 + (y - mates[:, 1]) ** 2 - 1e-12)
        d2 = (pts[:, 0, None] - mates[None, :, 0]) ** 2 + (pts[:, 1, None] - mates[None, :, 1]) ** 2
        bad = np.flatnonzero((d2 < limit).any(axis=1))
        if len(bad) == 0:
            return None
        first = int(bad[0])
        hit = teammates[int(np.argmin(d2[first] - limit))][0]
        seg = pts[:first + 1]
        ahead = math.hypot(seg[0, 0] - x, seg[0, 1] - y)
        if first > 0:
            ahead += float(np.sum(np.hypot(np.diff(seg[:, 0]), np.diff(seg[:, 1]))))
        return ahead, hit

    def _conflict_ahead(self, x: float, y: float, teammates) -> Optional[Tuple[float, int]]:
        """:meth:`_conflict` within the window, every step: plain Python over the few points
        (numpy's per-call overhead dominates at this size), teammates too far from the robot to
        reach the window skipped."""
        pts = self._points
        start = self._index
        stop = min(len(pts), start + self._window_points())
        own = self.params.robot_radius + self.params.teammate_margin
        # The window's points lie within this distance of the robot (a diagonal step per point).
        span = math.hypot(pts[start][0] - x, pts[start][1] - y) if start < stop else 0.0
        span += (stop - start) * self.resolution * math.sqrt(2.0)
        near = []
        for index, tx, ty, tr in teammates:
            reach = own + tr
            d2 = (x - tx) * (x - tx) + (y - ty) * (y - ty)
            if d2 <= (span + reach) ** 2:
                # Only points deeper into a disc than the robot is now count: near a teammate
                # the robot may still move away from it.
                near.append((index, tx, ty, min(reach * reach, d2 - 1e-12)))
        if not near:
            return None
        ahead, px, py = 0.0, x, y
        for j in range(start, stop):
            qx, qy = pts[j]
            ahead += math.hypot(qx - px, qy - py)
            px, py = qx, qy
            for index, tx, ty, limit in near:
                if (qx - tx) * (qx - tx) + (qy - ty) * (qy - ty) < limit:
                    return ahead, index
        return None

    def path_ahead(self, whole: bool = False) -> np.ndarray:
        """(K, 2) grid-frame path points from the robot's progress point on: those within
        ``obstacle_range`` (one point per cell) or, with ``whole``, all; empty without a path."""
        if self.path is None:
            return np.zeros((0, 2))
        stop = len(self.path) if whole else self._index + self._window_points()
        return self.path[self._index:stop]

    def _window_points(self) -> int:
        """Path points within ``obstacle_range`` of the progress point (at one cell per point)."""
        return int(self.params.obstacle_range / self.resolution) + 2

    def _carrot(self, x: float, y: float) -> Tuple[float, float]:
        """The path point ``lookahead`` ahead of the robot's progress along the path."""
        self._index, target = carrot(self._points, self._index, x, y, self.params.lookahead)
        return target


def carrot(pts: list, lo: int, x: float, y: float,
           lookahead: float) -> Tuple[int, Tuple[float, float]]:
    """Path following on ``pts`` ((x, y) tuples) for a robot at (x, y) whose progress point was
    ``lo``: ``(progress index, carrot)``; the progress point is the nearest path point within
    ``PROGRESS_WINDOW`` ahead, the carrot the first point from there ``lookahead`` away (else the
    last point of the window)."""
    k = len(pts)
    best, best_d2 = lo, math.inf
    for j in range(lo, min(k, lo + PROGRESS_WINDOW)):     # progress: nearest path point ahead
        px, py = pts[j]
        d2 = (px - x) * (px - x) + (py - y) * (py - y)
        if d2 < best_d2:
            best, best_d2 = j, d2
    reach2 = lookahead ** 2
    end = min(k, best + PROGRESS_WINDOW)
    for j in range(best, end):
        px, py = pts[j]
        if (px - x) * (px - x) + (py - y) * (py - y) >= reach2:
            return best, (px, py)
    return best, pts[end - 1]
