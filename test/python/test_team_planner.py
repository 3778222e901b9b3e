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
    stalled = [m for _, m in port.reports if "made no progress" in m]
    assert len(stalled) == 1
    assert "(4.00, 0.00) for 5 s" in stalled[0]
    assert "standing at (0.00, 0.00), 4.00 m from it" in stalled[0]   # where it stalled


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


def test_ticks_on_the_same_data_watch_progress_and_send_what_could_not_be_sent():
    """A timer-driven driver ticks on the last frontier data when no new data comes (SLAM sends
    no map while the team stands still): goals are sent once they can be, stalls are caught."""
    robots = {"a": (0.0, 0.0)}
    port = ScriptedPort(robots, ready=False)     # move_base not up yet
    p = planner(port, progress_timeout=3.0)
    data = frontiers([(4.0, 0.0)], robots)
    p.tick(["a"], data, 0.0)
    assert port.sent == [] and p.goal_of("a") is None
    port.ready = True
    port.keep_fresh(0.5)
    p.tick(["a"], data, 0.5)                     # the same data: the goal goes out now
    assert [s[:4] for s in port.sent] == [("a", 1, 4.0, 0.0)]
    for t in (1.0, 3.0):                         # the watch starts at the first tick with a goal
        port.keep_fresh(t)
        p.tick(["a"], data, t)
    assert port.cancelled == [] and p.blacklisted == 0
    port.keep_fresh(4.5)
    p.tick(["a"], data, 4.5)                     # no closer for 3.5 s: stalled
    assert port.cancelled == ["a"] and p.blacklisted == 1


def test_a_robot_timing_out_leaves_and_rejoins_keeping_its_goal():
    port = ScriptedPort(TWO)
    p = planner(port, robot_timeout=1.0)
    goals = [(2.0, 0.0), (8.0, 0.0)]
    p.tick(["a", "b"], frontiers(goals, TWO), 0.0)
    assert len(port.sent) == 2
    port.stamp["a"] = 2.0                       # b's pose is 2 s old at t = 2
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


# --- issue 16: no oscillation, an end that comes ----------------------------------------------
V1 = dict(switch_cost=0.0, progress_across_goals=False, drop_after=0, gain_timeout=0.0)


def test_v1_rules_are_the_sim_params_v1_behaviour():
    from coexplore.sim.params import V1_BEHAVIOUR
    assert {k: V1_BEHAVIOUR[k] for k in V1} == V1


def scene(goals, rows, robots=("a",), known_area=None):
    """Frontier data with the distances given (metres per robot row)."""
    D = np.array(rows, dtype=float).reshape(len(robots), len(goals))
    return FrontierSet(np.array(goals, dtype=float).reshape(-1, 2), np.full(len(goals), 10.0), D,
                       {r: i for i, r in enumerate(robots)}, known_area)


@pytest.mark.parametrize("cost, switches", [(0.0, True), (2.0, False)])
def test_switch_cost_keeps_a_robot_on_its_goal_unless_clearly_better(cost, switches):
    robots = {"a": (0.0, 0.0)}
    port = ScriptedPort(robots)
    p = planner(port, switch_cost=cost)
    goals = [(5.0, 0.0), (0.0, 4.0)]
    p.tick(["a"], scene(goals, [5.0, 6.0]), 0.0)
    assert port.last_goal("a")[2:4] == (5.0, 0.0)
    p.tick(["a"], scene(goals, [5.0, 4.0]), 2.0)        # B 1 m nearer: not clearly better
    assert (port.last_goal("a")[2:4] == (0.0, 4.0)) == switches
    p.tick(["a"], scene(goals, [5.0, 2.5]), 4.0)        # B 2.5 m nearer: worth the switch
    assert port.last_goal("a")[2:4] == (0.0, 4.0)


@pytest.mark.parametrize("rule, own, switches", [(0.0, None, True), (0.0, 2.0, False),
                                                 (2.0, None, False), (2.0, 0.0, True)])
def test_a_strategy_s_own_switch_cost_replaces_the_rule(rule, own, switches):
    """A spec's ``switch_cost`` (a tuned strategy's, issue 25) is the hysteresis for its team."""
    spec = {"name": "near", "base": "nearest"}
    if own is not None:
        spec["switch_cost"] = own
    port = ScriptedPort({"a": (0.0, 0.0)})
    p = planner(port, strategy=spec, switch_cost=rule)
    goals = [(5.0, 0.0), (0.0, 4.0)]
    p.tick(["a"], scene(goals, [5.0, 6.0]), 0.0)
    p.tick(["a"], scene(goals, [5.0, 4.0]), 2.0)        # B 1 m nearer
    assert (port.last_goal("a")[2:4] == (0.0, 4.0)) == switches


def test_switch_cost_applies_only_while_the_goal_is_pursued():
    robots = {"a": (0.0, 0.0)}
    port = ScriptedPort(robots)
    p = planner(port, switch_cost=2.0)
    goals = [(5.0, 0.0), (0.0, 4.0)]
    p.tick(["a"], scene(goals, [5.0, 6.0]), 0.0)
    port.finish("a", GoalOutcome.SUCCEEDED)             # reached: nothing to stick to
    p.tick(["a"], scene(goals, [5.0, 4.0]), 2.0)
    assert port.last_goal("a")[2:4] == (0.0, 4.0)


def tenfold_detour(p, port, ticks):
    """Two frontiers whose wavefront ("free-space") and drivable path distances differ tenfold:
    A is 3.6 m away through a crack the robot cannot pass, its path is 41 m. The robot heads
    for whichever goal it has along a path that leaves the crack behind, so the distance to its
    goal never shrinks for long; the planner flips it between A and B (nearest, no hysteresis).
    Returns the goals sent, in order."""
    A, B = (3.6, 0.0), (-6.0, 0.0)
    x = 0.0
    for k in range(ticks):
        t = 2.0 * k
        goal = p.goal_of("a")
        if goal is not None:   # drive 0.9 m per tick away from the crack, then back
            x += 0.9 if goal[0] < 0 else -0.9
        port.xy["a"] = np.array([x, 0.0])
        port.keep_fresh(t)
        d_a = abs(3.6 - x) + 0.0            # through the crack
        d_b = abs(-6.0 - x) + 3.0           # around a pillar
        p.tick(["a"], scene([A, B], [d_a, d_b]), t)
    return [s[2:4] for s in port.sent]


def test_tenfold_fixture_oscillates_for_ever_under_v1_rules():
    port = ScriptedPort({"a": (0.0, 0.0)})
    p = planner(port, **V1, progress_timeout=30.0)
    sent = tenfold_detour(p, port, 300)                  # 10 minutes
    switches = sum(1 for g, h in zip(sent, sent[1:]) if g != h)
    assert switches > 50 and p.blacklisted == 0          # every new goal reset the watch


def test_tenfold_fixture_no_progress_across_reassignments_is_caught():
    port = ScriptedPort({"a": (0.0, 0.0)})
    p = planner(port, switch_cost=0.0, progress_across_goals=True, progress_timeout=30.0)
    tenfold_detour(p, port, 40)                          # 80 s
    assert p.blacklisted >= 1
    assert any("made no progress towards its goals" in m for _, m in port.reports)


def test_tenfold_fixture_no_oscillation_with_the_default_rules():
    """Defaults (switch_cost 2 m, progress across goals, drop_after 3): a handful of switches
    instead of one per tick, then both frontiers are dropped for good and exploration ends."""
    port = ScriptedPort({"a": (0.0, 0.0)})
    p = planner(port, progress_timeout=30.0)
    sent = tenfold_detour(p, port, 300)
    switches = sum(1 for g, h in zip(sent, sent[1:]) if g != h)
    assert switches <= 20, sent                          # v1: 297 in the same 10 minutes
    assert p.done and p.outcome == "gave_up" and p.blacklist.dropped == 2, p.reason


def test_progress_idle_time_does_not_count_across_goals():
    """A robot that waited without a goal longer than progress_timeout is not blacklisted for
    taking a tick to get going on its next goal."""
    robots = {"a": (0.0, 0.0)}
    port = ScriptedPort(robots)
    p = planner(port, progress_timeout=5.0, blacklist_timeout=12.0)
    p.tick(["a"], scene([(4.0, 0.0)], [4.0]), 0.0)
    port.keep_fresh(2.0)
    p.tick(["a"], scene([(4.0, 0.0)], [4.0]), 2.0)       # watched: the streak starts at 2 s
    port.finish("a", GoalOutcome.FAILED, "ABORTED")
    for t in (4.0, 6.0, 8.0, 10.0, 12.0, 14.0):          # blacklisted: nothing to do
        port.keep_fresh(t)
        assert list(p.tick(["a"], scene([(4.0, 0.0)], [4.0]), t).frontier_indices) == [-1]
    x = 0.0
    for t in (16.0, 18.0, 20.0, 22.0, 24.0):            # the entry expired: the goal again
        port.keep_fresh(t)
        port.xy["a"] = np.array([x, 0.0])
        p.tick(["a"], scene([(4.0, 0.0)], [4.0 - x]), t)
        if t >= 18.0:
            x += 0.5                                     # under way after one tick
    assert p.blacklisted == 1 and len(port.sent) == 2


def always_aborting(drop_after, ticks=200, timeout=10.0):
    """One frontier whose every goal comes back ABORTED (a goal the navigation cannot reach)."""
    port = ScriptedPort({"a": (0.0, 0.0)})
    p = planner(port, drop_after=drop_after, blacklist_timeout=timeout)
    done_at = None
    for k in range(ticks):
        t = 2.0 * k
        port.keep_fresh(t)
        if p.pending_goal_id("a") is not None:
            port.finish("a", GoalOutcome.FAILED, "ABORTED")
        d = p.tick(["a"], scene([(3.0, 1.0)], [3.5]), t)
        if d.done:
            done_at = t
            break
    return p, port, d, done_at


def test_a_frontier_that_always_aborts_is_dropped_for_good_and_exploration_ends():
    p, port, d, done_at = always_aborting(drop_after=3)
    assert d.done and d.outcome == "gave_up" and "dropped for good" in d.reason
    assert p.blacklisted == 3 and p.blacklist.dropped == 1 and len(port.sent) == 3
    assert 20.0 <= done_at <= 30.0          # two waits of blacklist_timeout (10 s) for retries
    assert any("failed 3 times: dropped for good" in m for _, m in port.reports)


def test_v1_ends_at_the_first_blacklisting_of_the_last_frontier():
    p, port, d, done_at = always_aborting(drop_after=0)
    assert d.done and d.outcome == "gave_up" and "all blacklisted" in d.reason
    assert p.blacklisted == 1 and done_at == 2.0


def test_a_dropped_place_is_never_assigned_again():
    robots = {"a": (0.0, 0.0)}
    port = ScriptedPort(robots)
    p = planner(port, drop_after=2, blacklist_timeout=4.0, progress_timeout=0.0)
    bad, good = (3.0, 0.0), (0.0, 20.0)
    picks = []
    for k in range(60):
        t = 2.0 * k
        port.keep_fresh(t)
        if p.pending_goal_id("a") is not None and tuple(p.goal_of("a")) == bad:
            port.finish("a", GoalOutcome.FAILED, "ABORTED")
        d = p.tick(["a"], scene([bad, (3.1, 0.1), good], [3.0, 3.1, 20.0]), t)
        picks.append(int(d.frontier_indices[0]))
    assert p.blacklist.dropped == 1
    assert set(picks[-30:]) == {2}          # only the good frontier is left to it


def test_blacklist_drop_after_counts_per_place():
    from coexplore.allocation.blacklist import Blacklist
    b = Blacklist(radius=0.5, timeout=10.0, drop_after=2)
    assert not b.add((0.0, 0.0), 0.0)
    assert not b.add((5.0, 0.0), 0.0)       # another place
    assert b.add((0.3, 0.0), 1.0)           # the same place a second time: dropped
    assert b.contains((0.0, 0.1), 1e6) and not b.contains((5.0, 0.0), 1e6)
    assert b.dropped == 1
    with pytest.raises(ValueError, match="drop_after"):
        Blacklist(0.5, 1.0, drop_after=-1)


def test_no_coverage_gain_for_the_timeout_gives_up_and_a_gain_resumes():
    robots = {"a": (0.0, 0.0)}
    port = ScriptedPort(robots)
    p = planner(port, gain_timeout=20.0, progress_timeout=0.0)
    goals = [(5.0, 0.0)]
    d = None
    for k in range(12):                     # 0..22 s: the known area creeps by 0.5 m² a tick
        t = 2.0 * k
        port.keep_fresh(t)
        d = p.tick(["a"], scene(goals, [5.0], known_area=100.0 + 0.5 * (k % 2)), t)
    assert d.done and d.outcome == "gave_up" and d.reason == "no coverage gain for 20 s"
    assert "a" in port.cancelled
    port.keep_fresh(24.0)
    d = p.tick(["a"], scene(goals, [5.0], known_area=100.4), 24.0)
    assert d.done and not d.done_changed    # open frontiers alone do not resume it
    port.keep_fresh(26.0)
    d = p.tick(["a"], scene(goals, [5.0], known_area=102.0), 26.0)
    assert not d.done and d.done_changed and list(d.frontier_indices) == [0]


def test_gain_timeout_needs_the_known_area():
    robots = {"a": (0.0, 0.0)}
    port = ScriptedPort(robots)
    p = planner(port, gain_timeout=1.0, progress_timeout=0.0)
    for k in range(20):
        port.keep_fresh(2.0 * k)
        assert not p.tick(["a"], scene([(5.0, 0.0)], [5.0]), 2.0 * k).done


def test_a_run_without_frontiers_is_completed():
    robots = {"a": (0.0, 0.0)}
    p = planner(ScriptedPort(robots), require_frontiers_seen=False)
    d = p.tick(["a"], scene([], np.zeros((1, 0))), 0.0)
    assert d.done and d.outcome == "completed" and d.reason == "no frontier left"


# --- issue 16: viewpoint goals (arrival_tolerance, goal yaw facing the target) -----------------
def viewpoint(goals, robots_xy, targets):
    data = frontiers(goals, robots_xy)
    data.targets = np.array(targets, dtype=float).reshape(-1, 2)
    return data


def test_a_reached_goal_whose_frontier_stays_is_pushed_on_to_its_point():
    """The navigation stopped the robot 0.25 m short of a viewpoint (within its 0.3 m
    tolerance): the same frontier again sends it to a point 0.29 m beyond, along its line."""
    robots = {"a": (0.0, 0.0)}
    port = ScriptedPort(robots)
    p = planner(port, arrival_tolerance=0.3)
    p.tick(["a"], viewpoint([(1.0, 0.0)], robots, [(3.0, 0.0)]), 0.0)
    port.finish("a", GoalOutcome.SUCCEEDED)
    port.xy["a"] = np.array([0.75, 0.0])
    p.tick(["a"], viewpoint([(1.0, 0.0)], {"a": (0.75, 0.0)}, [(3.0, 0.0)]), 1.0)
    assert len(port.sent) == 2
    robot, goal_id, x, y, _ = port.sent[-1]
    assert goal_id == 2 and x == pytest.approx(1.0 + 0.3 - 0.01) and y == pytest.approx(0.0)
    # reached again, now at the point: nothing more to push
    port.finish("a", GoalOutcome.SUCCEEDED)
    port.xy["a"] = np.array([0.995, 0.0])
    p.tick(["a"], viewpoint([(1.0, 0.0)], {"a": (0.995, 0.0)}, [(3.0, 0.0)]), 2.0)
    assert len(port.sent) == 2


def test_no_push_without_arrival_tolerance_or_while_the_goal_is_pursued():
    robots = {"a": (0.0, 0.0)}
    for tolerance, reached in ((0.0, True), (0.3, False)):
        port = ScriptedPort(robots)
        p = planner(port, arrival_tolerance=tolerance)
        p.tick(["a"], viewpoint([(1.0, 0.0)], robots, [(3.0, 0.0)]), 0.0)
        if reached:
            port.finish("a", GoalOutcome.SUCCEEDED)
        port.xy["a"] = np.array([0.75, 0.0])
        p.tick(["a"], viewpoint([(1.0, 0.0)], {"a": (0.75, 0.0)}, [(3.0, 0.0)]), 1.0)
        assert len(port.sent) == 1


def test_a_goal_the_robot_already_stands_at_is_pushed_so_it_moves():
    robots = {"a": (0.8, 0.0)}
    port = ScriptedPort(robots)
    p = planner(port, arrival_tolerance=0.3)
    p.tick(["a"], viewpoint([(1.0, 0.0)], robots, [(3.0, 0.0)]), 0.0)
    assert port.sent[-1][2] == pytest.approx(1.29)
    # a goal that is its own frontier cell (no viewpoint): seen from where the robot stands
    port2 = ScriptedPort(robots)
    planner(port2, arrival_tolerance=0.3).tick(["a"], frontiers([(1.0, 0.0)], robots), 0.0)
    assert port2.sent[-1][2] == pytest.approx(1.0)


def test_a_viewpoint_goal_faces_its_target():
    robots = {"a": (0.0, 0.0)}
    port = ScriptedPort(robots)
    p = planner(port)
    data = frontiers([(2.0, 0.0)], robots)
    data.targets = np.array([[2.0, 1.0]])           # the frontier cell lies north of the goal
    p.tick(["a"], data, 0.0)
    assert port.sent[-1][4] == pytest.approx(math.pi / 2)
    port2 = ScriptedPort(robots)
    p2 = planner(port2)
    data.targets = np.array([[2.0, 0.0]])           # goal = target (v1): the bearing from the robot
    p2.tick(["a"], data, 0.0)
    assert port2.sent[-1][4] == pytest.approx(0.0)


# -- whose failure (failures_per_robot, issue 21) ------------------------------------------------

def stuck_robot_run(failures_per_robot, ticks=120):
    """Robot b is stuck in recovery: every goal it gets comes back ABORTED at the next tick.
    Robot a drives to its goal and reaches it at t = 100 s, after which only the frontier b
    kept failing is left. Returns the planner, the port and the last decision."""
    robots = {"a": (0.0, 0.0), "b": (10.0, 0.0)}
    port = ScriptedPort(robots)
    p = planner(port, drop_after=3, blacklist_timeout=20.0, progress_timeout=0.0,
                gain_timeout=0.0, switch_cost=0.0, failures_per_robot=failures_per_robot)
    near_a, near_b = (2.0, 0.0), (8.0, 0.0)
    d = None
    for k in range(ticks):
        t = 2.0 * k
        port.keep_fresh(t)
        if p.pending_goal_id("b") is not None:
            port.finish("b", GoalOutcome.FAILED, "ABORTED")
        if t == 100.0 and p.pending_goal_id("a") is not None:
            port.finish("a", GoalOutcome.SUCCEEDED)
        goals = [near_a, near_b] if t <= 100.0 else [near_b]
        d = p.tick(["a", "b"], frontiers(goals, robots), t)
        if d.done:
            break
    return p, port, d


def test_one_stuck_robot_does_not_end_the_run_for_the_others():
    p, port, d = stuck_robot_run(failures_per_robot=True)
    assert not d.done, d.reason
    assert p.blacklist.dropped == 0                 # nothing dropped for the team
    assert p.is_failing("b") and not p.is_failing("a")
    assert any("the problem is b" in m for _, m in port.reports)
    # a, free again, gets the frontier b failed over and over
    assert port.last_goal("a")[2:4] == (8.0, 0.0)
    assert list(d.frontier_indices) == [0, -1]      # b has it dropped for itself


def test_before_issue_21_one_stuck_robot_ended_the_run():
    p, port, d = stuck_robot_run(failures_per_robot=False)
    assert d.done and d.outcome == "gave_up" and "dropped for good" in d.reason
    assert p.blacklist.dropped >= 1
    assert not any(m.startswith("a's goal") for _, m in port.reports)   # only b ever failed


def test_a_place_is_the_teams_only_once_distinct_robots_failed_it():
    robots = {"a": (0.0, 0.0), "b": (0.0, 1.0)}
    port = ScriptedPort(robots)
    p = planner(port, drop_after=3, blacklist_timeout=100.0, progress_timeout=0.0,
                gain_timeout=0.0, switch_cost=0.0)
    bad, far = (3.0, 0.0), (30.0, 0.0)
    goals = [bad, far]
    p.tick(["a", "b"], frontiers(goals, robots), 0.0)
    assert p.goal_of("a").tolist() == list(bad)     # a nearer to bad, b takes far
    port.finish("a", GoalOutcome.FAILED, "ABORTED")
    port.keep_fresh(2.0)
    d = p.tick(["a", "b"], frontiers(goals, robots), 2.0)
    assert list(d.frontier_indices) == [1, 0]       # bad is a's only: b may take it
    assert p.blacklist.mask([bad], 2.0).tolist() == [False]
    assert p.blacklist.mask([bad], 2.0, for_robot="a").tolist() == [True]
    port.finish("b", GoalOutcome.FAILED, "ABORTED")  # b fails it too: now the team's
    port.keep_fresh(4.0)
    d = p.tick(["a", "b"], frontiers(goals, robots), 4.0)
    assert p.blacklist.mask([bad], 4.0).tolist() == [True]
    assert 0 not in list(d.frontier_indices)
    assert p.blacklist.dropped == 0                 # two failures: not dropped yet
    p.blacklist.add(bad, 5.0, "a", need=2)          # a third counting failure: dropped
    assert p.blacklist.dropped == 1


def test_a_failing_robot_counts_for_the_team_again_once_it_reaches_a_goal():
    robots = {"a": (0.0, 0.0), "b": (10.0, 0.0)}
    port = ScriptedPort(robots)
    p = planner(port, drop_after=2, blacklist_timeout=1.0, progress_timeout=0.0,
                gain_timeout=0.0, switch_cost=0.0)
    goals = [(2.0, 0.0), (8.0, 0.0), (12.0, 0.0)]
    p.tick(["a", "b"], frontiers(goals, robots), 0.0)
    for k in range(1, 3):
        port.finish("b", GoalOutcome.FAILED, "ABORTED")
        port.keep_fresh(2.0 * k)
        p.tick(["a", "b"], frontiers(goals, robots), 2.0 * k)
    assert p.is_failing("b")
    port.finish("b", GoalOutcome.SUCCEEDED)
    port.keep_fresh(6.0)
    p.tick(["a", "b"], frontiers(goals, robots), 6.0)
    assert not p.is_failing("b")
    assert any("b reached a goal again" in m for _, m in port.reports)


def test_alone_a_robot_s_failures_are_the_team_s_as_before():
    """One robot (or one live robot): nobody to compare with, so the rule changes nothing."""
    for per_robot in (True, False):
        robots = {"a": (0.0, 0.0)}
        port = ScriptedPort(robots)
        p = planner(port, drop_after=3, blacklist_timeout=10.0, failures_per_robot=per_robot)
        goal = [(3.0, 1.0)]
        outcomes = []
        for k in range(40):
            t = 2.0 * k
            port.keep_fresh(t)
            if p.pending_goal_id("a") is not None:
                port.finish("a", GoalOutcome.FAILED, "ABORTED")
            d = p.tick(["a"], frontiers(goal, robots), t)
            if d.done:
                outcomes.append((t, d.outcome, p.blacklist.dropped, len(port.sent)))
                break
        assert not p.is_failing("a")
        assert outcomes and outcomes[0][1:] == ("gave_up", 1, 3), outcomes


def test_blacklist_per_robot_entries():
    from coexplore.allocation.blacklist import Blacklist
    b = Blacklist(radius=0.5, timeout=10.0, drop_after=2)
    assert not b.add((0.0, 0.0), 0.0, "a", need=2)
    assert b.mask([(0.1, 0.0)], 1.0).tolist() == [False]            # not the team's
    assert b.mask([(0.1, 0.0)], 1.0, for_robot="a").tolist() == [True]
    assert b.mask([(0.1, 0.0)], 1.0, for_robot="b").tolist() == [False]
    assert not b.add((0.2, 0.0), 1.0, "a", need=2)                  # a's own drop only
    assert b.mask([(0.0, 0.0)], 1e6, for_robot="a").tolist() == [True]
    assert b.mask([(0.0, 0.0)], 1e6, permanent_only=True, for_robot="a").tolist() == [True]
    assert b.mask([(0.0, 0.0)], 1e6).tolist() == [False] and b.dropped == 0
    assert not b.add((0.0, 0.1), 2.0, "c", need=2, counts=False)   # does not count
    assert b.mask([(0.0, 0.0)], 3.0).tolist() == [False]
    assert b.add((0.0, 0.1), 3.0, "b", need=2)                      # distinct robots: dropped
    assert b.mask([(0.0, 0.0)], 1e6, permanent_only=True).tolist() == [True]
    assert b.mask([(0.0, 0.0)], 1e6, for_robot="c").tolist() == [True]
    assert b.dropped == 1


# -- issue 24: claims, forks and teammates meeting ----------------------------------------------------
class ClaimingPort(ScriptedPort):
    """A scripted port that also tells each robot's own last reported goal."""

    def __init__(self, robots):
        super().__init__(robots)
        self.goal: Dict[str, np.ndarray] = {}

    def observe(self, robot):
        obs = super().observe(robot)
        goal = self.goal.get(robot)
        return RobotObservation(obs.plan_xy, obs.live_xy, obs.stamp, obs.placed,
                                None if goal is None else np.asarray(goal, dtype=float))


def test_the_goal_of_a_robot_out_of_contact_is_claimed_until_it_is_too_old():
    robots = {"a": (0.0, 0.0), "b": (10.0, 0.0)}
    goals = [(3.0, 0.0), (9.0, 0.0)]   # b's goal is nearer to a than nothing, but claimed
    port = ClaimingPort(robots)
    port.placed["b"] = False           # out of contact, last heard at 0 s going to (9, 0)
    port.goal["b"] = (9.2, 0.0)
    p = planner(port, claim_timeout=30.0)
    port.stamp["a"] = 10.0
    d = p.tick(["a", "b"], frontiers(goals, robots), 10.0)
    assert list(d.frontier_indices) == [0, -1]
    port.finish("a", GoalOutcome.SUCCEEDED)
    f = frontiers([(9.0, 0.0)], robots)   # only b's frontier is left
    port.stamp["a"] = 20.0
    d = p.tick(["a", "b"], f, 20.0)
    assert list(d.frontier_indices) == [-1, -1] and not d.done   # claimed, and not done
    port.stamp["a"] = 40.0
    d = p.tick(["a", "b"], f, 40.0)   # b's last report is 40 s old: the claim lapsed
    assert list(d.frontier_indices) == [0, -1]
    assert port.last_goal("a")[2:4] == (9.0, 0.0)


def test_without_claims_a_robot_out_of_contact_keeps_nothing_for_itself():
    robots = {"a": (0.0, 0.0), "b": (10.0, 0.0)}
    port = ClaimingPort(robots)
    port.placed["b"] = False
    port.goal["b"] = (9.0, 0.0)
    p = planner(port)   # claim_timeout 0: before issue 24
    d = p.tick(["a", "b"], frontiers([(9.0, 0.0)], robots), 1.0)
    assert list(d.frontier_indices) == [0, -1]


def test_a_fork_is_independent_and_decides_as_the_original():
    port = ScriptedPort(TWO)
    p = planner(port, strategy="coexplore", seed=4)
    p.tick(["a", "b"], frontiers(GOALS + [(5.0, 5.0)], TWO), 0.0)
    port.finish("a", GoalOutcome.FAILED)
    other_port = ScriptedPort(TWO)
    q = p.fork(other_port)
    assert q.port is other_port and q.strategy is p.strategy
    f = frontiers(GOALS + [(5.0, 5.0), (1.0, 1.0)], TWO)
    port.keep_fresh(2.0)
    other_port.keep_fresh(2.0)
    other_port.events = list(port.events)
    dp, dq = p.tick(["a", "b"], f, 2.0), q.tick(["a", "b"], f, 2.0)
    assert list(dp.frontier_indices) == list(dq.frontier_indices)
    assert port.sent[-len(other_port.sent):] == other_port.sent
    q.blacklist.add((50.0, 50.0), 2.0)
    assert not p.blacklist.contains((50.0, 50.0), 2.0)   # independent state


def test_teammates_meeting_merge_blacklists_and_take_each_robots_own_record():
    port_a, port_b = ScriptedPort(TWO), ScriptedPort(TWO)
    pa, pb = planner(port_a), planner(port_b)
    pa.tick(["a", "b"], frontiers(GOALS, TWO), 0.0)
    pb.tick(["a", "b"], frontiers([(20.0, 0.0)], TWO), 0.0)   # b's own goal, in its planner
    pb.blacklist.add((30.0, 30.0), 0.0)
    pa.adopt(pb, ["b"])
    assert pa.blacklist.contains((30.0, 30.0), 1.0)
    assert list(pa.goal_of("b")) == [20.0, 0.0] and list(pa.goal_of("a")) == [2.0, 0.0]
    assert pa.pending_goal_id("b") == pb.pending_goal_id("b")


def test_merged_blacklists_blacklist_what_either_did():
    from coexplore.allocation.blacklist import Blacklist
    rng = np.random.default_rng(5)
    for _ in range(20):
        a, b = Blacklist(0.5, 60.0, 3), Blacklist(0.5, 60.0, 3)
        for bl in (a, b):
            for _ in range(int(rng.integers(0, 6))):
                bl.add(rng.integers(0, 8, size=2) * 2.0, float(rng.uniform(0, 10)),
                       str(rng.integers(0, 3)), need=1)
        points = rng.integers(0, 8, size=(30, 2)) * 2.0 + rng.uniform(-0.3, 0.3, size=(30, 2))
        expected = {r: a.mask(points, 20.0, for_robot=r) | b.mask(points, 20.0, for_robot=r)
                    for r in ("0", "1", "2")}
        a.merge(b)
        a.merge(b)   # idempotent
        for r, mask in expected.items():
            assert (a.mask(points, 20.0, for_robot=r) == mask).all()


def test_an_entry_kept_for_its_robot_expires_for_the_others():
    from coexplore.allocation.blacklist import Blacklist
    b = Blacklist(radius=0.5, timeout=10.0, drop_after=2)
    b.add((0.0, 0.0), 0.0, "a", need=2)
    b.add((0.0, 0.0), 1.0, "a", need=2)                   # dropped for a for good
    b.add((0.0, 0.0), 2.0, "b", need=2, counts=False)     # the place is not the team's yet
    b.add((0.0, 0.0), 3.0, "c", need=2)                   # now it is (a and c), dropped: 3 counting
    assert b.dropped == 1
    b2 = Blacklist(radius=0.5, timeout=10.0, drop_after=3)
    b2.add((0.0, 0.0), 0.0, "a", need=2)
    b2.add((0.0, 0.0), 1.0, "a", need=2)
    b2.add((0.0, 0.0), 2.0, "a", need=2)                  # dropped for a
    b2.add((0.0, 0.0), 3.0, "b", need=2, counts=False)    # b's failure does not count
    b2.add((0.0, 0.0), 4.0, "c", need=2)                  # a and c: the team's, 4 counting: dropped
    assert b2.dropped == 1
    b3 = Blacklist(radius=0.5, timeout=10.0, drop_after=3)
    b3.add((0.0, 0.0), 0.0, "a", need=2)
    b3.add((0.0, 0.0), 1.0, "a", need=2)
    b3.add((0.0, 0.0), 2.0, "a", need=2, counts=False)   # a's own third: permanent for a
    b3.add((0.0, 0.0), 3.0, "c", need=2)                  # the team's (a, c), 3 counting? no: 3
    assert b3.dropped == 1
    b4 = Blacklist(radius=0.5, timeout=10.0, drop_after=3)
    for t in range(3):
        b4.add((0.0, 0.0), float(t), "a", need=2, counts=False)   # a is the problem: its own
    b4.add((0.0, 0.0), 5.0, "c", need=2)
    b4.add((0.0, 0.0), 6.0, "d", need=2)                  # the team's (c, d), 2 of 3: not dropped
    assert b4.dropped == 0
    assert b4.mask([(0.0, 0.0)], 15.0).tolist() == [True]          # d's entry is live
    assert b4.mask([(0.0, 0.0)], 16.5).tolist() == [False]         # ... and expired: a's entries
    assert b4.mask([(0.0, 0.0)], 16.5, for_robot="a").tolist() == [True]   # stay a's only
    assert b4.mask([(0.0, 0.0)], 16.5, for_robot="c").tolist() == [False]
