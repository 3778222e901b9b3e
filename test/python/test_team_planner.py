"""TeamPlanner without ROS or the simulator: every rule of a planning tick on a scripted port.

The engine (coexplore.sim.allocator) and allocator_node drive this same class; these tests pin
its rules: goal outcomes, robots timing out and rejoining, progress blacklisting, the done and
resume rule, the goal-change tolerance, the goal's yaw and the seeded random generator.
"""
import math
from typing import Dict, List

import numpy as np
import pytest

from coexplore.allocation import (FrontierSet, GoalEvent, GoalOutcome, PlannerRules,
                                  RobotObservation, TeamPlanner, get_strategy)


class ScriptedPort:
    """A TeamPort whose robots stand where the test puts them."""

    def __init__(self, robots, ready=True):
        self.xy = {r: np.array(xy, dtype=float) for r, xy in robots.items()}
        self.stamp: Dict[str, float] = {r: 0.0 for r in robots}
        self.placed = {r: True for r in robots}
        self.events: List[GoalEvent] = []
        self.sent: List[tuple] = []         # (robot, goal_id, x, y, yaw)
        self.cancelled: List[str] = []
        self.reports: List[tuple] = []
        self.ready = ready

    def observe(self, robot):
        xy = self.xy[robot]
        return RobotObservation(plan_xy=xy, live_xy=xy, stamp=self.stamp[robot],
                                placed=self.placed[robot])

    def goal_events(self):
        events, self.events = self.events, []
        return events

    def send_goal(self, robot, goal_id, x, y, yaw):
        if not self.ready:
            return False
        self.sent.append((robot, goal_id, x, y, yaw))
        return True

    def cancel_goal(self, robot):
        self.cancelled.append(robot)

    def report(self, level, message):
        self.reports.append((level, message))

    # helpers
    def last_goal(self, robot):
        return [s for s in self.sent if s[0] == robot][-1]

    def finish(self, robot, outcome, status=""):
        goal_id = self.last_goal(robot)[1]
        self.events.append(GoalEvent(robot, goal_id, outcome, status))

    def keep_fresh(self, now):
        for r in self.stamp:
            self.stamp[r] = now


def frontiers(goals, robots_xy, sizes=None):
    """Frontier data with straight-line distances (metres) from each robot."""
    goals = np.array(goals, dtype=float).reshape(-1, 2)
    names = list(robots_xy)
    D = np.array([[math.hypot(*(g - np.asarray(robots_xy[r]))) for g in goals] for r in names],
                 dtype=float).reshape(len(names), goals.shape[0])
    sizes = np.full(goals.shape[0], 10.0) if sizes is None else np.asarray(sizes, dtype=float)
    return FrontierSet(goals, sizes, D, {r: i for i, r in enumerate(names)})


def planner(port, strategy="nearest", seed=0, **rules):
    return TeamPlanner(get_strategy(strategy), port, PlannerRules(**rules), seed)


TWO = {"a": (0.0, 0.0), "b": (10.0, 0.0)}
GOALS = [(2.0, 0.0), (10.0, 3.0)]


def test_goals_go_to_the_nearest_robot_facing_the_frontier():
    port = ScriptedPort(TWO)
    p = planner(port)
    d = p.tick(["a", "b"], frontiers(GOALS, TWO), 0.0)
    assert list(d.frontier_indices) == [0, 1] and not d.done
    assert port.sent == [("a", 1, 2.0, 0.0, 0.0), ("b", 1, 10.0, 3.0, pytest.approx(math.pi / 2))]
    assert p.goals_sent == 2


def test_a_goal_within_the_tolerance_is_not_sent_again_one_beyond_it_is():
    port = ScriptedPort(TWO)
    p = planner(port, goal_change_tolerance=0.5)
    p.tick(["a", "b"], frontiers(GOALS, TWO), 0.0)
    port.keep_fresh(2.0)
    p.tick(["a", "b"], frontiers([(2.4, 0.0), (10.0, 3.0)], TWO), 2.0)
    assert len(port.sent) == 2                       # moved 0.4 m: kept
    port.keep_fresh(4.0)
    p.tick(["a", "b"], frontiers([(3.0, 0.0), (10.0, 3.0)], TWO), 4.0)
    assert port.sent[-1][:4] == ("a", 2, 3.0, 0.0)   # moved 1 m from the goal it has: re-sent


def test_an_aborted_goal_is_blacklisted_until_the_entry_expires():
    robots = {"a": (0.0, 0.0)}
    port = ScriptedPort(robots)
    p = planner(port, blacklist_timeout=10.0, blacklist_radius=0.5)
    goals = [(1.0, 0.0), (5.0, 0.0)]
    p.tick(["a"], frontiers(goals, robots), 0.0)
    port.finish("a", GoalOutcome.FAILED, "ABORTED")
    port.keep_fresh(2.0)
    assert p.poll(["a"], frontiers(goals, robots), 2.0)    # a failure makes a tick due
    d = p.tick(["a"], frontiers(goals, robots), 2.0)
    assert list(d.frontier_indices) == [1] and port.last_goal("a")[2:4] == (5.0, 0.0)
    assert p.blacklisted == 1 and any("came back ABORTED; blacklisted" in m for _, m in port.reports)
    port.keep_fresh(13.0)
    d = p.tick(["a"], frontiers(goals, robots), 13.0)      # 11 s later: the entry expired
    assert list(d.frontier_indices) == [0]


def test_a_preempted_goal_is_forgotten_not_blacklisted():
    robots = {"a": (0.0, 0.0)}
    port = ScriptedPort(robots)
    p = planner(port)
    goals = [(1.0, 0.0)]
    p.tick(["a"], frontiers(goals, robots), 0.0)
    port.finish("a", GoalOutcome.CANCELLED)
    d = p.tick(["a"], frontiers(goals, robots), 0.0)
    assert p.blacklisted == 0 and list(d.frontier_indices) == [0]
    assert [s[1] for s in port.sent] == [1, 2]           # sent again (a new goal id)


def test_a_reached_goal_stays_current_and_stale_events_are_ignored():
    robots = {"a": (0.0, 0.0)}
    port = ScriptedPort(robots)
    p = planner(port)
    p.tick(["a"], frontiers([(1.0, 0.0)], robots), 0.0)
    port.finish("a", GoalOutcome.SUCCEEDED)
    p.tick(["a"], frontiers([(1.0, 0.0)], robots), 0.0)
    assert len(port.sent) == 1 and p.goal_of("a") is not None   # kept, not re-sent
    assert p.pending_goal_id("a") is None
    p.tick(["a"], frontiers([(4.0, 0.0)], robots), 0.0)          # a new goal (id 2)
    port.events.append(GoalEvent("a", 1, GoalOutcome.FAILED, "ABORTED"))   # late, for goal 1
    p.tick(["a"], frontiers([(4.0, 0.0)], robots), 0.0)
    assert p.blacklisted == 0 and p.pending_goal_id("a") == 2


def test_no_progress_for_the_timeout_blacklists_and_cancels_the_goal():
    robots = {"a": (0.0, 0.0)}
    port = ScriptedPort(robots)
    p = planner(port, progress_timeout=5.0)
    goals = [(4.0, 0.0), (0.0, 8.0)]
    for t in (0.0, 2.0, 4.0, 6.0):     # standing still; watched from the tick after the send
        port.keep_fresh(t)
        p.tick(["a"], frontiers(goals, robots), t)
    assert p.blacklisted == 0 and not port.cancelled
    port.keep_fresh(8.0)
    p.tick(["a"], frontiers(goals, robots), 8.0)   # 6 s > 5 s since watching began at t = 2
    assert port.cancelled == ["a"] and p.blacklisted == 1
    assert port.last_goal("a")[2:4] == (0.0, 8.0)  # the same tick gives it the other frontier
    assert any("made no progress" in m for _, m in port.reports)


def test_a_robot_getting_closer_is_not_blacklisted():
    robots = {"a": (0.0, 0.0)}
    port = ScriptedPort(robots)
    p = planner(port, progress_timeout=3.0)
    for k in range(10):
        t = 2.0 * k
        port.xy["a"] = np.array([0.3 * k, 0.0])
        port.keep_fresh(t)
        p.tick(["a"], frontiers([(10.0, 0.0)], {"a": port.xy["a"]}), t)
    assert p.blacklisted == 0 and len(port.sent) == 1


def test_poll_watches_progress_between_ticks():
    robots = {"a": (0.0, 0.0)}
    port = ScriptedPort(robots)
    p = planner(port, progress_timeout=3.0)
    data = frontiers([(4.0, 0.0)], robots)
    p.tick(["a"], data, 0.0)
    port.keep_fresh(0.5)
    assert not p.poll(["a"], data, 0.5)        # starts watching
    port.keep_fresh(4.0)
    assert p.poll(["a"], data, 4.0)            # stalled: a tick is due
    assert port.cancelled == ["a"] and p.blacklisted == 1


def test_a_robot_timing_out_leaves_and_rejoins_keeping_its_goal():
    port = ScriptedPort(TWO)
    p = planner(port, robot_timeout=1.0)
    goals = [(2.0, 0.0), (8.0, 0.0)]
    p.tick(["a", "b"], frontiers(goals, TWO), 0.0)
    assert len(port.sent) == 2
    port.stamp["a"] = 2.0                       # b's pose is 2 s old at t = 2
    assert p.poll(["a", "b"], frontiers(goals, TWO), 2.0)   # the live set changed
    d = p.tick(["a", "b"], frontiers(goals, TWO), 2.0)
    assert not p.is_live("b") and list(d.frontier_indices) == [0, -1]
    assert ("warn", "b left out: no pose newer than 1 s or not in the frontier data") in port.reports
    assert p.goal_of("b") is not None and "b" not in port.cancelled   # kept while away
    port.keep_fresh(4.0)
    d = p.tick(["a", "b"], frontiers(goals, TWO), 4.0)
    assert p.is_live("b") and list(d.frontier_indices) == [0, 1]
    assert ("info", "b (re)joined the assignment") in port.reports
    assert len(port.sent) == 2                  # same frontier: its goal is not sent again


def test_a_robot_missing_from_the_frontier_data_is_left_out():
    port = ScriptedPort(TWO)
    p = planner(port)
    port.placed["b"] = False
    d = p.tick(["a", "b"], frontiers(GOALS, TWO), 0.0)
    assert list(d.frontier_indices) == [0, -1] or list(d.frontier_indices) == [1, -1]
    assert [s[0] for s in port.sent] == ["a"]


def test_robot_timeout_off_needs_no_pose_stamp():
    port = ScriptedPort(TWO)
    port.stamp = {"a": None, "b": None}
    p = planner(port, robot_timeout=0.0)
    d = p.tick(["a", "b"], frontiers(GOALS, TWO), 100.0)
    assert list(d.frontier_indices) == [0, 1]


def test_done_when_every_frontier_is_blacklisted_then_resumed_by_a_new_one():
    robots = {"a": (0.0, 0.0)}
    port = ScriptedPort(robots)
    p = planner(port, blacklist_timeout=0.0)    # entries never expire
    p.tick(["a"], frontiers([(1.0, 0.0)], robots), 0.0)
    port.finish("a", GoalOutcome.FAILED, "ABORTED")
    d = p.tick(["a"], frontiers([(1.0, 0.0)], robots), 0.0)
    assert d.done and d.done_changed and list(d.frontier_indices) == [-1]
    d = p.tick(["a"], frontiers([(1.2, 0.0)], robots), 1.0)   # still within the radius
    assert d.done and not d.done_changed
    d = p.tick(["a"], frontiers([(6.0, 0.0)], robots), 2.0)
    assert not d.done and d.done_changed and list(d.frontier_indices) == [0]
    assert port.last_goal("a")[2:4] == (6.0, 0.0)
    assert ("info", "assignable frontiers again; exploration resumed") in port.reports


def test_done_cancels_every_goal():
    port = ScriptedPort(TWO)
    p = planner(port)
    p.tick(["a", "b"], frontiers(GOALS, TWO), 0.0)
    d = p.tick(["a", "b"], frontiers([], TWO), 2.0)
    assert d.done and sorted(port.cancelled) == ["a", "b"]
    assert p.goal_of("a") is None and p.goal_of("b") is None


def test_done_waits_for_frontiers_unless_told_otherwise():
    robots = {"a": (0.0, 0.0)}
    empty = frontiers([], robots)
    assert not planner(ScriptedPort(robots)).tick(["a"], empty, 0.0).done
    assert planner(ScriptedPort(robots), require_frontiers_seen=False).tick(["a"], empty, 0.0).done


def test_no_live_robot_is_neither_assignment_nor_done():
    port = ScriptedPort(TWO)
    port.placed = {"a": False, "b": False}
    p = planner(port)
    d = p.tick(["a", "b"], frontiers([], TWO), 0.0)
    assert not d.done and list(d.frontier_indices) == [-1, -1] and not port.sent


def test_a_goal_the_port_could_not_send_is_tried_again():
    robots = {"a": (0.0, 0.0)}
    port = ScriptedPort(robots, ready=False)
    p = planner(port)
    p.tick(["a"], frontiers([(1.0, 0.0)], robots), 0.0)
    assert p.goal_of("a") is None and p.goals_sent == 0
    port.ready = True
    p.tick(["a"], frontiers([(1.0, 0.0)], robots), 0.0)
    assert p.goals_sent == 1 and port.sent[0][1] == 1


def test_a_robot_that_reaches_no_frontier_keeps_its_goal():
    robots = {"a": (0.0, 0.0)}
    port = ScriptedPort(robots)
    p = planner(port)
    p.tick(["a"], frontiers([(1.0, 0.0)], robots), 0.0)
    unreachable = frontiers([(5.0, 0.0)], robots)
    unreachable.distances[:] = np.inf
    d = p.tick(["a"], unreachable, 2.0)
    assert list(d.frontier_indices) == [-1] and p.goal_of("a") is not None and not port.cancelled


def test_one_seeded_generator_for_the_planners_life():
    """More robots than frontiers: coexplore's random fallback draws from the planner's rng; the
    same seed gives the same goals tick after tick, another seed (eventually) others."""
    robots = {f"r{i}": (float(i), 0.0) for i in range(6)}

    def goals_of(seed):
        port = ScriptedPort(robots)
        p = planner(port, "coexplore", seed=seed)
        for t in range(8):
            port.keep_fresh(float(t))
            spots = [(float(t % 3), 5.0 + t), (3.0, -5.0 - t)]
            p.tick(list(robots), frontiers(spots, robots), float(t))
        return port.sent

    assert goals_of(3) == goals_of(3)
    assert any(goals_of(3) != goals_of(s) for s in range(4, 12))


def test_rules_from_sim_params_take_the_allocator_fields():
    from coexplore.sim.params import SimParams
    rules = PlannerRules.from_mapping(SimParams(progress_timeout=7.0).as_dict())
    assert rules.progress_timeout == 7.0 and rules.goal_change_tolerance == 0.5
