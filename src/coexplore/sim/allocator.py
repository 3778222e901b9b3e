"""The engine's allocator: the decisions of ``allocator_node`` without ROS.

One :meth:`TeamAllocator.plan` call is one planning tick of
:class:`coexplore.ros.allocator_node.AllocatorNode` (its ``plan``), step for step and with the
same building blocks, so the engine and the ROS graph decide alike:

1. goal outcomes since the last tick: an ABORTED goal is blacklisted (``Blacklist``, radius
   ``blacklist_radius``, expiring after ``blacklist_timeout``) and forgotten; a PREEMPTED one is
   forgotten; a SUCCEEDED one is kept as the robot's current goal;
2. progress: a robot that got no 0.05 m closer to its goal for ``progress_timeout`` seconds
   (``ProgressMonitor``; the path distance of the goal's frontier, else the straight line:
   ``progress_distance``) has the goal blacklisted and cancelled;
3. frontiers whose goal lies within ``blacklist_radius`` of a blacklisted goal are left out; with
   none left (and live robots) exploration is done;
4. the strategy assigns the live robots to the open frontiers (distances in metres, one
   ``numpy.random.default_rng(seed)`` for the whole run, as the node's ``~seed``);
5. a robot gets its frontier's goal only when it lies farther than ``goal_change_tolerance``
   from the goal it already has, with the yaw facing the frontier from the robot; a robot
   assigned no frontier keeps its goal.

Kept in step with ``allocator_node.py`` by hand (it mixes these rules with rospy); a shared
ROS-free class in ``coexplore.allocation`` would remove the duplication.
"""
from __future__ import annotations

import math
from typing import List, Optional

import numpy as np

from coexplore.allocation import NO_FRONTIER, Strategy
from coexplore.allocation.blacklist import Blacklist
from coexplore.allocation.progress import ProgressMonitor, progress_distance
from coexplore.sim.navigation import GoalStatus
from coexplore.sim.params import SimParams

__all__ = ["TeamAllocator"]


class TeamAllocator:
    """Allocation state across the ticks of one episode (see the module docstring)."""

    def __init__(self, strategy: Strategy, n_robots: int, seed: int, params: SimParams) -> None:
        self.strategy = strategy
        self.rng = np.random.default_rng(seed)
        self.blacklist = Blacklist(params.blacklist_radius, params.blacklist_timeout)
        self.progress = ProgressMonitor(params.progress_timeout)
        self.goal_change_tolerance = params.goal_change_tolerance
        self.goal_xy: List[Optional[np.ndarray]] = [None] * n_robots
        self._watching = [False] * n_robots     # a goal of ours whose outcome is not handled yet
        self.seen_frontiers = False
        self.goals_sent = 0
        self.blacklisted = 0

    def plan(self, sim, now: float, frontier_xy: np.ndarray, sizes: np.ndarray,
             distances_m: np.ndarray) -> np.ndarray:
        """One tick. ``sim``: the Simulator (poses, goal status, goals). ``frontier_xy`` (M, 2)
        map-frame goals, ``sizes`` (M,), ``distances_m`` (N, M) metres. Sends the goals and
        returns the (N,) frontier index per robot (-1: none), or ``None`` when exploration is done
        (no open frontier while a robot is live)."""
        n = sim.n_robots
        self._handle_outcomes(sim, now)
        active = [i for i in range(n) if sim.alive(i)]
        poses = np.array([sim.pose(i)[:2] for i in range(n)], dtype=np.float64).reshape(-1, 2)
        self._check_progress(sim, active, poses, now, frontier_xy, distances_m)
        if frontier_xy.shape[0]:
            self.seen_frontiers = True
        open_columns = np.flatnonzero(~self.blacklist.mask(frontier_xy, now))
        indices = np.full(n, NO_FRONTIER, dtype=np.int64)
        if active and open_columns.size == 0:
            return None
        if not active:
            return indices
        D = distances_m[np.ix_(active, open_columns)]
        goals = self.strategy.assign(D, sizes[open_columns], self.rng,
                                     robot_xy=poses[active], frontier_xy=frontier_xy[open_columns])
        for robot, goal in zip(active, goals):
            if goal < 0:
                continue
            column = int(open_columns[goal])
            indices[robot] = column
            self._send_if_moved(sim, robot, frontier_xy[column])
        return indices

    # -- the node's rules --------------------------------------------------------------------------
    def _handle_outcomes(self, sim, now: float) -> None:
        for i in range(sim.n_robots):
            if not self._watching[i]:
                continue
            if not sim.alive(i):
                self._forget(i)   # a dead robot is silent: its goal is just dropped
                continue
            status = sim.goal_status(i)
            if status == GoalStatus.ABORTED:
                self.blacklist.add(self.goal_xy[i], now)
                self.blacklisted += 1
                self._forget(i)
            elif status == GoalStatus.PREEMPTED:
                self._forget(i)
            elif status == GoalStatus.SUCCEEDED:
                self._watching[i] = False     # the goal stays the robot's current goal

    def _check_progress(self, sim, active: List[int], poses: np.ndarray, now: float,
                        frontier_xy: np.ndarray, distances_m: np.ndarray) -> None:
        for i in range(sim.n_robots):
            if i not in active or self.goal_xy[i] is None:
                self.progress.clear(i)
                continue
            distance = progress_distance(poses[i], self.goal_xy[i], frontier_xy, distances_m[i],
                                         self.goal_change_tolerance)
            if not self.progress.tracking(i):
                self.progress.start(i, distance, now)
            elif self.progress.update(i, distance, now):
                self.blacklist.add(self.goal_xy[i], now)
                self.blacklisted += 1
                sim.cancel_goal(i)
                self._forget(i)

    def _send_if_moved(self, sim, robot: int, goal_xy: np.ndarray) -> None:
        current = self.goal_xy[robot]
        if current is not None and \
                float(np.hypot(*(goal_xy - current))) <= self.goal_change_tolerance:
            return
        x, y = sim.pose(robot)[:2]
        yaw = math.atan2(goal_xy[1] - y, goal_xy[0] - x)   # as allocator_node: face the frontier
        sim.send_goal(robot, float(goal_xy[0]), float(goal_xy[1]), yaw)
        self.goal_xy[robot] = np.array(goal_xy, dtype=float)
        self._watching[robot] = True
        self.goals_sent += 1
        self.progress.clear(robot)

    def _forget(self, i: int) -> None:
        self.goal_xy[i] = None
        self._watching[i] = False
        self.progress.clear(i)

