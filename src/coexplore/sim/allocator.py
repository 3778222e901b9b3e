"""The engine's allocator: :class:`coexplore.allocation.TeamPlanner` driven by the Simulator.

No decision is made here: :class:`TeamAllocator` only turns the engine's arrays into a
:class:`~coexplore.allocation.FrontierSet` and implements the planner's port on a
:class:`~coexplore.sim.simulator.Simulator` (poses, polled navigation states as goal events,
goals). ``allocator_node`` drives the same planner over ROS, so both decide alike.
"""
from __future__ import annotations

from typing import Dict, Iterable, List, Optional

import numpy as np

from coexplore.allocation import (FrontierSet, GoalEvent, GoalOutcome, PlannerRules,
                                  RobotObservation, Strategy, TeamPlanner)
from coexplore.sim.navigation import GoalStatus
from coexplore.sim.params import SimParams

__all__ = ["TeamAllocator", "SimulatorPort"]

#: Navigation states that end a goal, as the planner sees them.
OUTCOMES = {GoalStatus.SUCCEEDED: GoalOutcome.SUCCEEDED, GoalStatus.ABORTED: GoalOutcome.FAILED,
            GoalStatus.PREEMPTED: GoalOutcome.CANCELLED}


class SimulatorPort:
    """The planner's port on a Simulator. Robots are indices; a dead robot is not placed (the
    engine's frontier data has no row for it) and silent (no goal events).

    Under limited communication (``knowledge``, a :class:`~coexplore.sim.knowledge.TeamKnowledge`)
    the planner sits at the base station: a robot out of contact with it is not placed (the
    frontier data has no row for it), is known by its last heard pose and that report's stamp
    (so its age), and its goal outcomes wait until it is heard again; it keeps its last goal (the
    planner sends nothing to a robot that is not live). A cancel for a robot out of contact (the
    end of the exploration) cannot reach it: the planner forgets the goal, the robot does not."""

    def __init__(self) -> None:
        self.sim = None
        self.knowledge = None
        self._sent: Dict[int, int] = {}   # robot -> id of the goal whose outcome is awaited

    def _in_contact(self, robot: int) -> bool:
        return self.knowledge is None or bool(self.knowledge.contact[robot])

    def observe(self, robot: int) -> RobotObservation:
        sim = self.sim
        alive = sim.alive(robot)
        if not self._in_contact(robot):
            report = self.knowledge.last_heard(self.knowledge.base, robot)
            if report is None:
                return RobotObservation(plan_xy=None, live_xy=None, stamp=None, placed=False)
            xy = np.array(sim.frame.to_map(*report.pose), dtype=np.float64)
            return RobotObservation(plan_xy=xy, live_xy=xy, stamp=report.stamp, placed=False)
        xy = np.array(sim.pose(robot)[:2], dtype=np.float64)
        return RobotObservation(plan_xy=xy, live_xy=xy, stamp=sim.time if alive else None,
                                placed=alive)

    def goal_events(self) -> Iterable[GoalEvent]:
        events: List[GoalEvent] = []
        for robot, goal_id in sorted(self._sent.items()):
            if not self.sim.alive(robot) or not self._in_contact(robot):
                continue
            status = self.sim.goal_status(robot)
            if status in OUTCOMES:
                events.append(GoalEvent(robot, goal_id, OUTCOMES[status], status.value))
                del self._sent[robot]
        return events

    def send_goal(self, robot: int, goal_id: int, x: float, y: float, yaw: float) -> bool:
        self.sim.send_goal(robot, x, y, yaw)
        self._sent[robot] = goal_id
        return True

    def cancel_goal(self, robot: int) -> None:
        if self._in_contact(robot):
            self.sim.cancel_goal(robot)
        self._sent.pop(robot, None)

    def report(self, level: str, message: str) -> None:
        pass  # the engine's summary counts what matters (goals_sent, goals_blacklisted)


class TeamAllocator:
    """The planner across the ticks of one episode, with the Simulator as its port."""

    def __init__(self, strategy: Strategy, n_robots: int, seed: int, params: SimParams) -> None:
        self.n_robots = int(n_robots)
        self.port = SimulatorPort()
        # The first tick sees the start scans: no frontier at all then means nothing to explore.
        # The push of reached goals (arrival_tolerance) is for viewpoint goals (a frontier cell
        # goal is seen from anywhere near it): on with footprint_reachability.
        rules = PlannerRules.from_mapping(
            params.as_dict(), require_frontiers_seen=False,
            arrival_tolerance=params.goal_tolerance if params.footprint_reachability else 0.0)
        self.planner = TeamPlanner(strategy, self.port, rules, seed)

    @property
    def goals_sent(self) -> int:
        return self.planner.goals_sent

    @property
    def blacklisted(self) -> int:
        return self.planner.blacklisted

    @property
    def dropped(self) -> int:
        """Places dropped for good (blacklisted ``drop_after`` times)."""
        return self.planner.blacklist.dropped

    @property
    def outcome(self) -> Optional[str]:
        """``completed`` or ``gave_up`` once exploration is done, else ``None``."""
        return self.planner.outcome

    @property
    def reason(self) -> str:
        return self.planner.reason

    def plan(self, sim, now: float, frontier_xy: np.ndarray, sizes: np.ndarray,
             distances_m: np.ndarray, known_area: Optional[float] = None,
             targets: Optional[np.ndarray] = None, knowledge=None) -> Optional[np.ndarray]:
        """One tick. ``sim``: the Simulator. ``frontier_xy`` (M, 2) map-frame goals, ``sizes``
        (M,), ``distances_m`` (N, M) metres, ``known_area`` the team map's known m²,
        ``targets`` (M, 2) the frontier cells viewpoint goals look at (or None). Sends the
        goals and returns the (N,) frontier index per robot (-1: none), or ``None`` when
        exploration is done. ``knowledge``: the TeamKnowledge under limited communication
        (``None``: every robot is in contact)."""
        self.port.sim = sim
        self.port.knowledge = knowledge
        frontiers = FrontierSet(frontier_xy, sizes, distances_m,
                                {i: i for i in range(self.n_robots)}, known_area, targets)
        decision = self.planner.tick(range(self.n_robots), frontiers, now)
        return None if decision.done else decision.frontier_indices
