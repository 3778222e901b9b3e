"""Returning to report: robots out of contact come back to the base station (issue 24, item 7's
strategy option ``comm_return``; docs/communication.md: Returning to report).

The plain strategies assign frontiers; under limited communication a robot whose goal took it
out of the base station's range reports nothing until chance brings it back. With
``comm_return`` a robot that is out of contact with the base station and has no goal (its goal
ended and no planner it hears gave it another) drives back towards the base station, on its own
knowledge, and stops as soon as it hears it again (at a planning tick): what it mapped reaches
the base, and (``centralised``) the base's planner can use it again. Any goal a planner sends
meanwhile takes over (a group that finds new frontiers keeps exploring). A robot whose way back
fails waits ``RETRY_AFTER`` seconds before it tries again. The rule is the robot's own (it knows
whether it hears the base station and whether it has a goal), so it needs no extra messages.
"""
from __future__ import annotations

import math
from typing import List, Optional, Tuple

from coexplore.sim.navigation import GoalStatus

__all__ = ["ReturnToBase", "RETRY_AFTER"]

#: s a robot waits after its way back to the base station failed before it tries again.
RETRY_AFTER = 30.0


class ReturnToBase:
    """The ``comm_return`` rule across the ticks of one episode, for ``n_robots`` robots and the
    base station at map-frame ``home`` (x, y)."""

    def __init__(self, home: Tuple[float, float], n_robots: int) -> None:
        self.home = (float(home[0]), float(home[1]))
        #: per robot: it is on its way back (the goal it drives to is ``home``)
        self.returning: List[bool] = [False] * n_robots
        #: per robot: when its way back failed last (it retries RETRY_AFTER later)
        self.failed_at: List[Optional[float]] = [None] * n_robots
        self.returns = 0   #: goals home sent

    def _heading_home(self, sim, robot: int) -> bool:
        goal = sim.goal(robot)
        return goal is not None and math.hypot(goal[0] - self.home[0],
                                               goal[1] - self.home[1]) < 1e-6

    def tick(self, sim, knowledge, allocator) -> None:
        """After the tick's planning: stop the robots that hear the base station again, send
        back the idle ones that do not."""
        now = sim.time
        for robot in range(sim.n_robots):
            if not sim.alive(robot) or not knowledge.base_alive:
                self.returning[robot] = False
                continue
            nav = sim.robots[robot].navigator
            mine = self.returning[robot] and self._heading_home(sim, robot)
            if knowledge.contact[robot]:
                if mine and nav.active:
                    sim.cancel_goal(robot)   # heard again: the planners take it from here
                self.returning[robot], self.failed_at[robot] = False, None
                continue
            if mine and nav.status == GoalStatus.ABORTED:
                self.failed_at[robot] = now     # no way back for now
            if not mine or nav.status == GoalStatus.ABORTED:
                self.returning[robot] = False   # failed, or a planner sent it elsewhere
            if nav.active:
                continue
            failed = self.failed_at[robot]
            if failed is not None and now - failed < RETRY_AFTER - 1e-9:
                continue
            allocator.take_over(sim, robot)
            sim.send_goal(robot, *self.home)
            self.returning[robot] = True
            self.returns += 1

    def all_back(self, sim, knowledge) -> bool:
        """Whether every live robot hears the base station, or its way back failed (a dead base
        station: nothing to come back to)."""
        if not knowledge.base_alive:
            return True
        return all(knowledge.contact[r] or self.failed_at[r] is not None
                   for r in range(sim.n_robots) if sim.alive(r))
