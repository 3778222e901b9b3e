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
gets looked at, as with move_base. Robots do not see each other as
obstacles (they are not in the map and do not block each other's motion).

All coordinates here are in the grid frame (see :mod:`coexplore.sim.frame`).
"""
from __future__ import annotations

import enum
import math
from typing import Optional, Tuple

import numpy as np

from coexplore.sim.params import SimParams

__all__ = ["GoalStatus", "Navigator"]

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

    # -- control ---------------------------------------------------------------------------------
    def command(self, x: float, y: float, yaw: float, now: float, team_map,
                planner) -> Tuple[float, float, Optional[float]]:
        """Desired velocity ``(vx, vy, turn)`` in the grid frame for a robot at (x, y, yaw) at
        time ``now``; ``turn`` None means "turn towards the direction of travel"."""
        if self.status != GoalStatus.ACTIVE:
            return 0.0, 0.0, 0.0
        p = self.params
        gx, gy = self.goal
        if math.hypot(gx - x, gy - y) <= p.goal_tolerance:
            return self._arrive(x, y, yaw)
        if self._replan or now - self._plan_time >= p.replan_period - 1e-9:
            if not self._plan(x, y, now, team_map, planner):
                return 0.0, 0.0, 0.0
        if now - self._progress_time > p.stuck_timeout:
            self.abort(f"no progress for {p.stuck_timeout:g} s")
            return 0.0, 0.0, 0.0
        target = self._carrot(x, y)
        dx, dy = target[0] - x, target[1] - y
        dist = math.hypot(dx, dy)
        if dist < 1e-9:
            return 0.0, 0.0, None
        speed = min(p.max_speed, dist / p.time_step)
        return dx / dist * speed, dy / dist * speed, None

    def report_motion(self, x: float, y: float, commanded: float, moved: float, now: float) -> None:
        """After a step: the robot is at (x, y) after moving ``moved`` of ``commanded`` metres."""
        if self.status != GoalStatus.ACTIVE:
            return
        if math.hypot(x - self._progress_xy[0], y - self._progress_xy[1]) >= PROGRESS_DISTANCE:
            self._progress_xy = (x, y)
            self._progress_time = now
        if commanded > 1e-9 and moved < BLOCKED_FRACTION * commanded \
                and now - self._last_blocked_plan >= BLOCKED_REPLAN_INTERVAL:
            self._replan = True
            self._last_blocked_plan = now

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

    def _plan(self, x: float, y: float, now: float, team_map, planner) -> bool:
        res = self.resolution
        row, col = int(math.floor(y / res)), int(math.floor(x / res))
        gx, gy = self.goal
        h, w = team_map.shape
        self._plan_time = now
        self._replan = False
        self.plans += 1
        cells = None
        if 0 <= row < h and 0 <= col < w:
            cells = planner.plan(team_map.merged, team_map.inflation, row, col, gy / res, gx / res,
                                 self.params.goal_tolerance / res)
        if cells is None:
            self.abort("no path to the goal")
            return False
        self.path = (cells[:, ::-1].astype(np.float64) + 0.5) * res   # (row, col) -> (x, y) centres
        self.path[0] = (x, y)                                            # start from where we are
        self._points = [tuple(p) for p in self.path.tolist()]
        self._index = 0
        return True

    def _carrot(self, x: float, y: float) -> Tuple[float, float]:
        """The path point ``lookahead`` ahead of the robot's progress along the path."""
        pts = self._points
        k = len(pts)
        lo = self._index
        best, best_d2 = lo, math.inf
        for j in range(lo, min(k, lo + PROGRESS_WINDOW)):     # progress: nearest path point ahead
            px, py = pts[j]
            d2 = (px - x) * (px - x) + (py - y) * (py - y)
            if d2 < best_d2:
                best, best_d2 = j, d2
        self._index = best
        reach2 = self.params.lookahead ** 2
        end = min(k, best + PROGRESS_WINDOW)
        for j in range(best, end):
            px, py = pts[j]
            if (px - x) * (px - x) + (py - y) * (py - y) >= reach2:
                return px, py
        return pts[end - 1]
