"""The engine's allocator: :class:`coexplore.allocation.TeamPlanner` driven by the Simulator.

No decision is made here: :class:`TeamAllocator` only turns the engine's arrays into a
:class:`~coexplore.allocation.FrontierSet` and implements the planner's port on a
:class:`~coexplore.sim.simulator.Simulator` (poses, polled navigation states as goal events,
goals). ``allocator_node`` drives the same planner over ROS, so both decide alike.
"""
from __future__ import annotations

from typing import Dict, FrozenSet, Iterable, List, Optional, Sequence, Tuple

import numpy as np

from coexplore.allocation import (Decision, FrontierSet, GoalEvent, GoalOutcome, PlannerRules,
                                  RobotObservation, Strategy, TeamPlanner)
from coexplore.allocation.blacklist import Blacklist
from coexplore.sim.navigation import GoalStatus
from coexplore.sim.params import SimParams

__all__ = ["TeamAllocator", "SimulatorPort"]

#: Navigation states that end a goal, as the planner sees them.
OUTCOMES = {GoalStatus.SUCCEEDED: GoalOutcome.SUCCEEDED, GoalStatus.ABORTED: GoalOutcome.FAILED,
            GoalStatus.PREEMPTED: GoalOutcome.CANCELLED}


class SimulatorPort:
    """The planner's port on a Simulator. Robots are indices; a dead robot is not placed (the
    engine's frontier data has no row for it) and silent (no goal events).

    Under the communication model (``knowledge``, a :class:`~coexplore.sim.knowledge.TeamKnowledge`)
    the planner sits at a node (``viewer``: the base station, or a group's lowest-index robot)
    and reaches the robots in ``members`` only: a robot out of contact is not placed (the
    frontier data has no row for it), is known by the viewer's last report of it (pose, goal and
    the report's stamp, so its age), and its goal outcomes wait until it is heard again; it keeps
    its last goal (the planner sends nothing to a robot that is not live). A cancel for a robot
    out of contact (the end of the exploration) cannot reach it: the planner forgets the goal,
    the robot does not. The ports of one team share the record of awaited goal ids (``sent``)."""

    def __init__(self, sent: Optional[Dict[int, int]] = None,
                 ended: Optional[Dict[int, GoalStatus]] = None) -> None:
        self.sim = None
        self.knowledge = None
        self.members: Optional[FrozenSet[int]] = None   #: None: every robot
        self.viewer = 0
        # robot -> id of the goal whose outcome is awaited
        self._sent: Dict[int, int] = {} if sent is None else sent
        # robot -> how its awaited goal ended, when the robot has driven another goal since
        # (comm_return sent it back to the base station before any planner heard the outcome)
        self._ended: Dict[int, GoalStatus] = {} if ended is None else ended

    def _in_contact(self, robot: int) -> bool:
        return self.members is None or robot in self.members

    def observe(self, robot: int) -> RobotObservation:
        sim = self.sim
        alive = sim.alive(robot)
        if not self._in_contact(robot):
            report = self.knowledge.last_heard(self.viewer, robot)
            if report is None:
                return RobotObservation(plan_xy=None, live_xy=None, stamp=None, placed=False)
            xy = np.array(sim.frame.to_map(*report.pose), dtype=np.float64)
            goal = None if report.goal is None else np.array(report.goal, dtype=np.float64)
            return RobotObservation(plan_xy=xy, live_xy=xy, stamp=report.stamp, placed=False,
                                    goal_xy=goal)
        xy = np.array(sim.pose(robot)[:2], dtype=np.float64)
        return RobotObservation(plan_xy=xy, live_xy=xy, stamp=sim.time if alive else None,
                                placed=alive)

    def goal_events(self) -> Iterable[GoalEvent]:
        events: List[GoalEvent] = []
        for robot, goal_id in sorted(self._sent.items()):
            if not self.sim.alive(robot) or not self._in_contact(robot):
                continue
            status = self._ended.get(robot) or self.sim.goal_status(robot)
            if status in OUTCOMES:
                events.append(GoalEvent(robot, goal_id, OUTCOMES[status], status.value))
                del self._sent[robot]
                self._ended.pop(robot, None)
        return events

    def send_goal(self, robot: int, goal_id: int, x: float, y: float, yaw: float) -> bool:
        self.sim.send_goal(robot, x, y, yaw)
        self._sent[robot] = goal_id
        self._ended.pop(robot, None)
        return True

    def cancel_goal(self, robot: int) -> None:
        if self._in_contact(robot):   # else it cannot be told (its own planner still waits)
            self.sim.cancel_goal(robot)
            self._sent.pop(robot, None)

    def report(self, level: str, message: str) -> None:
        pass  # the engine's summary counts what matters (goals_sent, goals_blacklisted)


class TeamAllocator:
    """The planner across the ticks of one episode, with the Simulator as its port.

    ``coordination: centralised``: one planner (:attr:`planner`), at the base station.
    ``decentralised``: one planner per connected group of robots (:meth:`group_planners`): the
    members of a group compute the same assignment from the same inputs and planner state, so
    one computation stands for theirs. When groups change, a group's planner is its lowest-index
    member's (a copy, when an earlier group keeps that one), which adopts what the planners of
    the other members knew (:meth:`TeamPlanner.adopt`: blacklists merged, each robot's own goal
    and progress record). A group that never changes (every pair linked) keeps one planner for
    the whole run, so the run is the centralised one."""

    def __init__(self, strategy: Strategy, n_robots: int, seed: int, params: SimParams) -> None:
        self.n_robots = int(n_robots)
        self.decentralised = params.coordination == "decentralised"
        self._sent: Dict[int, int] = {}
        self._ended: Dict[int, GoalStatus] = {}
        self.port = SimulatorPort(self._sent, self._ended)
        # The first tick sees the start scans: no frontier at all then means nothing to explore.
        # The push of reached goals (arrival_tolerance) is for viewpoint goals (a frontier cell
        # goal is seen from anywhere near it): on with footprint_reachability.
        rules = PlannerRules.from_mapping(
            params.as_dict(), require_frontiers_seen=False,
            arrival_tolerance=params.goal_tolerance if params.footprint_reachability else 0.0)
        self.planner = TeamPlanner(strategy, self.port, rules, seed)
        #: every planner of the run, with its (goals_sent, blacklisted) when it was made
        self._planners: List[Tuple[TeamPlanner, Tuple[int, int]]] = [(self.planner, (0, 0))]
        #: decentralised: the planner of each live robot's group at the last tick
        self._group_of: Dict[int, TeamPlanner] = {i: self.planner for i in range(self.n_robots)}
        self._outcome: Optional[str] = None
        self._reason = ""

    @property
    def goals_sent(self) -> int:
        return sum(p.goals_sent - base[0] for p, base in self._planners)

    @property
    def blacklisted(self) -> int:
        return sum(p.blacklisted - base[1] for p, base in self._planners)

    @property
    def dropped(self) -> int:
        """Places dropped for good (blacklisted ``drop_after`` times): decentralised, in the
        union of the current groups' blacklists."""
        if not self.decentralised:
            return self.planner.blacklist.dropped
        union = Blacklist(self.planner.blacklist.radius, self.planner.blacklist.timeout,
                          self.planner.blacklist.drop_after)
        for planner in self._current():
            union.merge(planner.blacklist)
        return union.dropped

    @property
    def outcome(self) -> Optional[str]:
        """``completed`` or ``gave_up`` once exploration is done, else ``None``."""
        return self._outcome if self.decentralised else self.planner.outcome

    @property
    def reason(self) -> str:
        return self._reason if self.decentralised else self.planner.reason

    def _current(self) -> List[TeamPlanner]:
        seen: List[TeamPlanner] = []
        for planner in self._group_of.values():
            if all(planner is not p for p in seen):
                seen.append(planner)
        return seen

    # -- decentralised ---------------------------------------------------------------------------
    def group_planners(self, groups: Sequence[Tuple[int, ...]]) -> List[TeamPlanner]:
        """The planner of each of this tick's ``groups`` (sorted robot tuples, in order of their
        lowest index; see the class docstring)."""
        taken: List[TeamPlanner] = []
        out: List[TeamPlanner] = []
        group_of: Dict[int, TeamPlanner] = {}
        for members in groups:
            previous = [self._group_of[m] for m in members]
            planner = previous[0]
            if any(planner is p for p in taken):
                planner = planner.fork(SimulatorPort(self._sent, self._ended))
                self._planners.append((planner, (planner.goals_sent, planner.blacklisted)))
            taken.append(planner)
            others: List[TeamPlanner] = []
            for other in previous:
                if other is not previous[0] and all(other is not o for o in others):
                    others.append(other)
            for other in others:
                planner.adopt(other, [m for m in members if self._group_of[m] is other])
            for m in members:
                group_of[m] = planner
            out.append(planner)
        self._group_of = group_of
        return out

    def take_over(self, sim, robot: int) -> None:
        """The robot is about to drive a goal of its own (``comm_return``): the outcome of the
        planners' goal it has finished is kept for whichever planner hears it next."""
        if robot in self._sent and robot not in self._ended:
            status = sim.goal_status(robot)
            if status in OUTCOMES:
                self._ended[robot] = status

    def conclude(self, decisions: Sequence[Decision]) -> bool:
        """Decentralised: exploration is done when every group's planner says so (and some
        group exists); ``completed`` when every one completed, else the first group's reason."""
        done = bool(decisions) and all(d.done for d in decisions)
        self._outcome, self._reason = None, ""
        if done:
            gave_up = [d for d in decisions if d.outcome != "completed"]
            first = gave_up[0] if gave_up else decisions[0]
            self._outcome, self._reason = first.outcome, first.reason
        return done

    def plan(self, sim, now: float, frontier_xy: np.ndarray, sizes: np.ndarray,
             distances_m: np.ndarray, known_area: Optional[float] = None,
             targets: Optional[np.ndarray] = None, knowledge=None,
             members: Optional[Sequence[int]] = None, viewer: Optional[int] = None,
             planner: Optional[TeamPlanner] = None) -> Decision:
        """One tick. ``sim``: the Simulator. ``frontier_xy`` (M, 2) map-frame goals, ``sizes``
        (M,), ``distances_m`` (N, M) metres, ``known_area`` the team map's known m²,
        ``targets`` (M, 2) the frontier cells viewpoint goals look at (or None). Sends the
        goals and returns the planner's :class:`Decision` (``frontier_indices``: the frontier per
        robot, -1: none; ``done``). ``knowledge``: the run's TeamKnowledge; ``members``: the
        robots the planner reaches (``None``: every robot), ``viewer``: the node whose reports
        stand for the others, ``planner``: a group's planner (``None``: :attr:`planner`)."""
        planner = planner or self.planner
        port = planner.port
        port.sim, port.knowledge = sim, knowledge
        port.members = None if members is None else frozenset(members)
        port.viewer = self.n_robots if viewer is None else viewer
        frontiers = FrontierSet(frontier_xy, sizes, distances_m,
                                {i: i for i in range(self.n_robots)}, known_area, targets)
        return planner.tick(range(self.n_robots), frontiers, now)
