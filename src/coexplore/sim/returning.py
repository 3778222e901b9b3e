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

__all__ = ["ReturnToBase", "ReturnRule", "RETRY_AFTER", "HOME", "CANCEL"]

#: s a robot waits after its way back to the base station failed before it tries again.
RETRY_AFTER = 30.0
#: :meth:`ReturnRule.tick`'s actions: send the robot home; cancel its way home (heard again).
HOME, CANCEL = "home", "cancel"


class ReturnRule:
    """One robot's ``comm_return`` rule across the ticks, for any driver (the engine's
    :class:`ReturnToBase`, ``return_node`` over ROS): at each tick, after planning, it says what
    the robot does given whether it hears the base station and what its navigation does."""

    def __init__(self) -> None:
        #: it is on its way back (the goal it drives to is the base station)
        self.returning = False
        #: when its way back failed last (it retries RETRY_AFTER later), None: it did not
        self.failed_at: Optional[float] = None

    def tick(self, now: float, contact: bool, heading_home: bool, active: bool,
             aborted: bool) -> Optional[str]:
        """``contact``: the robot hears the base station at this tick; ``heading_home``: its
        goal is the base station; ``active``: it drives to a goal; ``aborted``: its last goal
        ended ABORTED. Returns :data:`CANCEL` (heard again: the planners take it from here),
        :data:`HOME` (idle out of contact: drive back) or None."""
        mine = self.returning and heading_home
        if contact:
            self.returning, self.failed_at = False, None
            return CANCEL if mine and active else None
        if mine and aborted:
            self.failed_at = now     # no way back for now
        if not mine or aborted:
            self.returning = False   # failed, or a planner sent it elsewhere
        if active:
            return None
        if self.failed_at is not None and now - self.failed_at < RETRY_AFTER - 1e-9:
            return None
        self.returning = True
        return HOME

    def back(self, contact: bool) -> bool:
        """Whether the robot hears the base station, or its way back failed."""
        return contact or self.failed_at is not None


class ReturnToBase:
    """The ``comm_return`` rule across the ticks of one episode, for ``n_robots`` robots and the
    base station at map-frame ``home`` (x, y)."""

    def __init__(self, home: Tuple[float, float], n_robots: int) -> None:
        self.home = (float(home[0]), float(home[1]))
        #: per robot: its rule (:class:`ReturnRule`)
        self.rules: List[ReturnRule] = [ReturnRule() for _ in range(n_robots)]
        self.returns = 0   #: goals home sent

    def _heading_home(self, sim, robot: int) -> bool:
        goal = sim.goal(robot)
        return goal is not None and math.hypot(goal[0] - self.home[0],
                                               goal[1] - self.home[1]) < 1e-6

    def tick(self, sim, knowledge, allocator) -> None:
        """After the tick's planning: stop the robots that hear the base station again, send
        back the idle ones that do not."""
        now = sim.time
        for robot, rule in enumerate(self.rules):
            if not sim.alive(robot) or not knowledge.base_alive:
                rule.returning = False
                continue
            nav = sim.robots[robot].navigator
            action = rule.tick(now, bool(knowledge.contact[robot]),
                               self._heading_home(sim, robot), nav.active,
                               nav.status == GoalStatus.ABORTED)
            if action == CANCEL:
                sim.cancel_goal(robot)
            elif action == HOME:
                allocator.take_over(sim, robot)
                sim.send_goal(robot, *self.home)
                self.returns += 1

    def all_back(self, sim, knowledge) -> bool:
        """Whether every live robot hears the base station, or its way back failed (a dead base
        station: nothing to come back to)."""
        if not knowledge.base_alive:
            return True
        return all(self.rules[r].back(bool(knowledge.contact[r]))
                   for r in range(sim.n_robots) if sim.alive(r))
