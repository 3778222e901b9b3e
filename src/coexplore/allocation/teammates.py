"""What an allocator knows of teammates it hears only through their reports (issue 24).

Under limited communication an allocator does not see the whole team: it hears a teammate
through the *reports* that reach it (docs/communication.md), each saying who the robot is, where
it was, which goal it pursued, what its allocator blacklisted and whether it was done, with the
time it was made (its age is ``now - stamp``). Two drivers of
:class:`~coexplore.allocation.TeamPlanner` use this module (``allocator_node`` with
``~team_reports``):

- **decentralised** (``own`` = the robot the allocator drives): every robot runs the same
  planner with the same strategy on its own knowledge, for the robots it hears, and acts on its
  own row. A teammate's goals are the planner's own computation of them (the teammate computes
  the same from the same inputs): they are *virtual*, never sent; the teammate's reports say
  which goal its own allocator gave it and when it reached it
  (:meth:`Teammates.virtual_goal_events`: the record is the teammate's, as
  :meth:`TeamPlanner.adopt` has it), its progress is watched by its own allocator only
  (``RobotObservation.remote``) and its blacklist is merged into the planner's
  (:meth:`Teammates.merge_blacklists`, :meth:`Blacklist.merge`, the rule teammates that meet
  follow in the engine), so the planners of a connected group converge on one state.
- **centralised** at a base station that hears the robots through reports (``own`` = None):
  the planner sends every robot's goals itself; a robot whose report is older than
  ``robot_timeout`` is out of contact: it is not planned for and keeps its last goal, and its
  goal outcomes wait until it is heard again (:meth:`Teammates.in_contact`).

In both, a robot out of contact is known by its last report (pose, goal, stamp) and its goal
counts as claimed for ``claim_timeout`` (``TeamPlanner`` step 6, :meth:`Teammates.observe`).
Nothing here knows ROS; ``coexplore.ros.conversions`` turns ``coexplore/TeamReport`` messages
into :class:`TeamReport`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np

from coexplore.allocation.blacklist import Blacklist
from coexplore.allocation.team import (GoalEvent, GoalOutcome, RobotObservation, TeamPlanner)

__all__ = ["TeamReport", "Teammates", "GOAL_STATES", "own_report", "tick_report", "team_done"]

#: ``TeamReport.goal_state``: no goal, driving to ``goal``, ``goal`` reached, or (a tick
#: report only, :func:`tick_report`) ``goal`` failed since the last tick (move_base ABORTED or
#: REJECTED).
GOAL_STATES = ("none", "active", "reached", "failed")


@dataclass(frozen=True)
class TeamReport:
    """One robot's report: ``robot`` at map-frame ``xy`` at time ``stamp`` (s), pursuing or
    having reached ``goal`` (``goal_state``), its allocator's blacklist
    (:meth:`Blacklist.to_record`, or None) and whether its allocator was done."""

    robot: str
    stamp: float
    xy: Optional[Tuple[float, float]]
    goal: Optional[Tuple[float, float]] = None
    goal_state: str = "none"
    blacklist: Optional[Mapping[str, Any]] = None
    done: bool = False

    def __post_init__(self) -> None:
        if not math.isfinite(self.stamp):
            raise ValueError(f"report of {self.robot!r}: stamp must be finite, got {self.stamp!r}")
        if self.goal_state not in GOAL_STATES:
            raise ValueError(f"report of {self.robot!r}: goal_state must be one of "
                             f"{', '.join(GOAL_STATES)}, got {self.goal_state!r}")
        if (self.goal is None) != (self.goal_state == "none"):
            raise ValueError(f"report of {self.robot!r}: goal_state {self.goal_state!r} with "
                             f"goal {self.goal!r}")


def own_report(planner: TeamPlanner, robot: str, stamp: float,
               xy: Optional[Sequence[float]]) -> TeamReport:
    """The report an allocator sends about the robot it drives, from its planner's state."""
    goal = planner.goal_of(robot)
    state = "none" if goal is None else \
        "active" if planner.pending_goal_id(robot) is not None else "reached"
    return TeamReport(robot=robot, stamp=float(stamp),
                      xy=None if xy is None else (float(xy[0]), float(xy[1])),
                      goal=None if goal is None else (float(goal[0]), float(goal[1])),
                      goal_state=state, blacklist=planner.blacklist.to_record(),
                      done=bool(planner.done))


def tick_report(planner: TeamPlanner, robot: str, stamp: float, xy: Optional[Sequence[float]],
                outcome: Optional[GoalOutcome]) -> TeamReport:
    """The report an allocator sends about the robot it drives at a tick, *before* it plans
    (lockstep, ``~tick_reports``): its goal as its planner's step 1 will find it, given
    ``outcome``, the navigation's outcome of the pending goal since the last tick (None: none
    came). So teammates that plan at the same tick apply the same outcome in their own step 1
    (:meth:`Teammates.virtual_goal_events`) instead of one tick later, when the blacklist of a
    failure or the record of a reached goal would come with the post-plan report."""
    report = own_report(planner, robot, stamp, xy)
    if outcome is None or report.goal_state != "active":
        return report
    if outcome == GoalOutcome.SUCCEEDED:
        return replace(report, goal_state="reached")
    if outcome == GoalOutcome.FAILED:
        return replace(report, goal_state="failed")
    return replace(report, goal=None, goal_state="none")   # cancelled: forgotten


class Teammates:
    """The latest report of each teammate that reached an allocator (see the module
    docstring). ``robots``: the team (the planner's robots); ``own``: the robot the allocator
    drives (decentralised; its own state is never taken from reports), None at a base station;
    ``tolerance``: ``goal_change_tolerance`` (a reported goal this close is the same goal);
    ``joint``: decentralised, the teammates heard are planned with the own robot (one joint
    assignment); ``False`` (``comm_relay: false``, as the engine's decentralised without the
    relay): the own robot is planned alone and the teammates count only by their claimed goals.
    ``synchronous`` (lockstep, tick reports): a teammate whose report was made at the tick being
    planned (its stamp is the tick's) is watched as the own robot is (its progress too: every
    allocator of the group sees the same poses and goals at the same tick, so they blacklist the
    same stalls at the same tick); otherwise a teammate's progress is its own allocator's."""

    def __init__(self, robots: Sequence[str], own: Optional[str], tolerance: float,
                 joint: bool = True, synchronous: bool = False) -> None:
        self.joint = bool(joint) or own is None
        self.synchronous = bool(synchronous)
        self.robots = tuple(robots)
        self.own = own
        if own is not None and own not in self.robots:
            raise ValueError(f"own robot {own!r} is not one of the robots {list(self.robots)}")
        self.tolerance = float(tolerance)
        self.reports: Dict[str, TeamReport] = {}
        self._merged: Dict[str, float] = {}       # robot -> stamp of the blacklist last merged
        self._virtual: Dict[str, Tuple[int, float]] = {}   # robot -> (goal id, given at)
        self._synced: Dict[str, float] = {}   # robot -> stamp of the report last applied

    def receive(self, report: TeamReport) -> bool:
        """Keep ``report`` if it is the newest of its robot; ``False`` for an older one or the
        own robot's; ``ValueError`` for a robot not in the team."""
        if report.robot not in self.robots:
            raise ValueError(f"report of {report.robot!r}, which is not one of the robots "
                             f"{list(self.robots)}")
        if report.robot == self.own:
            return False
        held = self.reports.get(report.robot)
        if held is not None and report.stamp <= held.stamp:
            return False
        self.reports[report.robot] = report
        return True

    def heard(self, robot: str) -> bool:
        """Whether ``robot``'s state comes from reports (every robot but the own one)."""
        return robot != self.own

    def in_contact(self, robot: str, now: float, timeout: float) -> bool:
        """Whether a report of ``robot`` at most ``timeout`` s old has reached us (the own
        robot always is; ``timeout <= 0``: any report)."""
        if not self.heard(robot):
            return True
        report = self.reports.get(robot)
        return report is not None and (timeout <= 0 or now - report.stamp <= timeout)

    def observe(self, robot: str, seen: RobotObservation,
                now: Optional[float] = None) -> RobotObservation:
        """The planner's observation of a teammate: where the frontier data (``seen``, the
        driver's observation of the robot) placed it, with the freshness of its last report
        (so a teammate out of contact is not live), its reported pose when the frontier data
        has none, and its reported goal while it drives to it (the claims of step 6). ``now``:
        the tick's time (``synchronous``: a report of this very tick is not remote)."""
        report = self.reports.get(robot)
        if report is None:
            return RobotObservation(plan_xy=None, live_xy=None, stamp=None, placed=False,
                                    remote=self.own is not None)
        xy = None if report.xy is None else np.array(report.xy, dtype=np.float64)
        plan_xy = seen.plan_xy if seen.placed and seen.plan_xy is not None else xy
        live_xy = seen.live_xy if seen.live_xy is not None else xy
        goal = np.array(report.goal, dtype=np.float64) if report.goal_state == "active" else None
        current = self.synchronous and now is not None and abs(report.stamp - now) < 1e-6
        return RobotObservation(plan_xy=plan_xy, live_xy=live_xy, stamp=report.stamp,
                                placed=seen.placed and self.joint, goal_xy=goal,
                                remote=self.own is not None and not current)

    # -- decentralised: the teammates' goals are the planner's computation of them --------------
    def sent_virtually(self, robot: str, goal_id: int, now: float) -> None:
        """The planner gave teammate ``robot`` goal ``goal_id`` at ``now`` (not sent: the
        teammate's own allocator sends it the same)."""
        self._virtual[robot] = (int(goal_id), float(now))

    def virtual_goal_events(self, planner: TeamPlanner) -> List[GoalEvent]:
        """Bring the planner's records of the teammates' goals in line with their reports
        made since the planner last gave them a goal (the teammate's own planner holds its
        record right, as :meth:`TeamPlanner.adopt` has it): a goal it drives to becomes the
        record (:meth:`TeamPlanner.assume_goal`) unless the record is that goal already; the
        record's goal reached is SUCCEEDED; no goal while the record is pending is CANCELLED
        (its own allocator dropped it; a failure comes with its blacklist, or, in a tick report,
        as ``failed``: FAILED, the planner blacklists it as the teammate's does). Returns the events
        for the planner's step 1 (call it from the port's ``goal_events``)."""
        events = []
        for robot, report in sorted(self.reports.items()):
            goal_id, since = self._virtual.get(robot, (None, -math.inf))
            if report.stamp < since or self._synced.get(robot) == report.stamp:
                continue
            self._synced[robot] = report.stamp
            record, pending = planner.goal_of(robot), planner.pending_goal_id(robot)
            same = report.goal is not None and record is not None and \
                math.hypot(report.goal[0] - record[0], report.goal[1] - record[1]) <= self.tolerance
            if report.goal_state == "active" and not (same and pending is not None):
                self._virtual[robot] = (planner.assume_goal(robot, report.goal, True),
                                        report.stamp)
            elif report.goal_state == "reached" and same and pending is not None:
                events.append(GoalEvent(robot, pending, GoalOutcome.SUCCEEDED,
                                        "reached (teammate's report)"))
            elif report.goal_state == "failed":   # a tick report: its goal failed since
                if not (same and pending is not None):
                    pending = planner.assume_goal(robot, report.goal, True)
                    self._virtual[robot] = (pending, report.stamp)
                events.append(GoalEvent(robot, pending, GoalOutcome.FAILED,
                                        "FAILED (teammate's tick report)"))
            elif report.goal_state == "reached" and not same:
                planner.assume_goal(robot, report.goal, False)
            elif report.goal_state == "none" and pending is not None:
                events.append(GoalEvent(robot, pending, GoalOutcome.CANCELLED,
                                        "no goal (teammate's report)"))
        return events

    def merge_blacklists(self, planner: TeamPlanner) -> int:
        """Merge into the planner's blacklist every teammate's blacklist not merged yet (from
        reports newer than the last merged one); returns how many were merged. A malformed
        record raises ``ValueError`` naming the robot (nothing of it is merged)."""
        merged = 0
        rules = planner.rules
        for robot, report in sorted(self.reports.items()):
            if report.blacklist is None or self._merged.get(robot, -math.inf) >= report.stamp:
                continue
            self._merged[robot] = report.stamp
            try:
                theirs = Blacklist.from_record(report.blacklist, rules.blacklist_radius,
                                               rules.blacklist_timeout, rules.drop_after)
            except ValueError as exc:
                raise ValueError(f"blacklist of {robot}'s report: {exc}") from None
            planner.blacklist.merge(theirs)
            merged += 1
        return merged


def team_done(reports: Mapping[str, TeamReport], live: Sequence[str], now: float,
              timeout: float) -> Optional[TeamReport]:
    """Decentralised, the end of the run as an observer of the whole team sees it (the engine:
    every group's planner done at once): every robot of ``live`` (the robots that are not dead)
    whose allocator is still heard (its latest report at most ``timeout`` s old at ``now``)
    says it is done, and one does at least. Returns the newest such report (its stamp is the
    run's end), else None. A robot whose allocator died does not hold the run up; its robot
    stays where it stopped."""
    heard = [reports[r] for r in live if r in reports and now - reports[r].stamp <= timeout]
    if not heard or not all(r.done for r in heard):
        return None
    return max(heard, key=lambda r: r.stamp)
