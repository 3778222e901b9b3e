"""coexplore.allocation.teammates: what an allocator knows of teammates it hears only through
their reports (issue 24, decentralised coordination over ROS), without ROS.

The decentralised rule: every robot runs the same TeamPlanner on the same shared inputs and acts
on its own row. Here three planners, each driving one robot through a port built as
allocator_node builds it (teammates' goals virtual, their outcomes and blacklists from their
reports), get identical frontier data: they must compute identical assignments, and after one
of them blacklists a failed goal they must agree again once its report reached the others."""
import math

import numpy as np
import pytest

from coexplore.allocation import (FrontierSet, GoalEvent, GoalOutcome, PlannerRules,
                                  RobotObservation, TeamPlanner, get_strategy)
from coexplore.allocation.teammates import (TeamReport, Teammates, own_report, team_done,
                                           tick_report)

ROBOTS = ("robot_0", "robot_1", "robot_2")


def seen(xy, stamp=10.0, placed=True):
    xy = None if xy is None else np.array(xy, dtype=float)
    return RobotObservation(plan_xy=xy, live_xy=xy, stamp=stamp, placed=placed)


def test_reports_are_kept_newest_first_and_the_own_robot_is_never_heard():
    mates = Teammates(ROBOTS, "robot_1", 0.5)
    assert mates.receive(TeamReport("robot_0", 4.0, (1.0, 2.0)))
    assert not mates.receive(TeamReport("robot_0", 3.0, (9.0, 9.0)))   # older
    assert not mates.receive(TeamReport("robot_0", 4.0, (9.0, 9.0)))   # same age
    assert mates.reports["robot_0"].xy == (1.0, 2.0)
    assert not mates.receive(TeamReport("robot_1", 9.0, (0.0, 0.0)))   # the own robot
    assert "robot_1" not in mates.reports
    with pytest.raises(ValueError, match="robot_7"):
        mates.receive(TeamReport("robot_7", 1.0, (0.0, 0.0)))
    with pytest.raises(ValueError, match="own robot"):
        Teammates(ROBOTS, "robot_9", 0.5)


@pytest.mark.parametrize("kwargs, problem", [
    (dict(stamp=math.nan), "stamp"),
    (dict(goal_state="driving"), "goal_state"),
    (dict(goal=(1.0, 1.0)), "goal_state 'none'"),
    (dict(goal_state="active"), "goal_state 'active'"),
])
def test_malformed_reports_name_the_problem(kwargs, problem):
    args = dict(robot="robot_0", stamp=1.0, xy=(0.0, 0.0))
    args.update(kwargs)
    with pytest.raises(ValueError, match=problem):
        TeamReport(**args)


def test_contact_and_observations_follow_the_reports_age():
    mates = Teammates(ROBOTS, "robot_0", 0.5)
    assert mates.in_contact("robot_0", 100.0, 6.0)          # the own robot always is
    assert not mates.in_contact("robot_1", 100.0, 6.0)      # never heard
    mates.receive(TeamReport("robot_1", 95.0, (3.0, 4.0), (5.0, 6.0), "active"))
    assert mates.in_contact("robot_1", 100.0, 6.0)
    assert not mates.in_contact("robot_1", 101.5, 6.0)
    assert mates.in_contact("robot_1", 1e9, 0.0)            # timeout <= 0: any report
    obs = mates.observe("robot_1", seen((3.5, 4.5), stamp=100.0))
    assert obs.placed and obs.stamp == 95.0                  # the report's age, not tf's
    np.testing.assert_allclose(obs.plan_xy, (3.5, 4.5))      # the frontier data's pose
    np.testing.assert_allclose(obs.goal_xy, (5.0, 6.0))      # driving to it: claimed if apart
    obs = mates.observe("robot_1", seen(None, stamp=None, placed=False))
    assert not obs.placed
    np.testing.assert_allclose(obs.plan_xy, (3.0, 4.0))      # its last heard pose
    mates.receive(TeamReport("robot_1", 97.0, (3.0, 4.0), (5.0, 6.0), "reached"))
    assert mates.observe("robot_1", seen((3.0, 4.0))).goal_xy is None   # there: no claim
    unheard = mates.observe("robot_2", seen((1.0, 1.0)))
    assert not unheard.placed and unheard.stamp is None


def test_team_done_waits_for_every_live_allocator_still_heard():
    reports = {"robot_0": TeamReport("robot_0", 100.0, (0, 0), done=True),
               "robot_1": TeamReport("robot_1", 99.0, (0, 0), done=False),
               "robot_2": TeamReport("robot_2", 80.0, (0, 0), done=False)}   # allocator gone
    live = list(ROBOTS)
    assert team_done(reports, live, 101.0, 6.0) is None                    # robot_1 explores
    assert team_done(reports, ["robot_0", "robot_2"], 101.0, 6.0).robot == "robot_0"
    reports["robot_1"] = TeamReport("robot_1", 102.0, (0, 0), done=True)
    assert team_done(reports, live, 103.0, 6.0).stamp == 102.0
    assert team_done(reports, live, 200.0, 6.0) is None                    # nobody heard
    assert team_done({}, live, 1.0, 6.0) is None


class ReportPort:
    """A planner's port as allocator_node is one with ``~own_robot``: the own robot's goals are
    sent (and their outcomes scripted), the teammates' are virtual and their outcomes come
    from their reports."""

    def __init__(self, own, synchronous=False):
        self.own = own
        self.teammates = Teammates(ROBOTS, own, 0.5, synchronous=synchronous)
        self.planner = None
        self.now = 0.0
        self.poses = {}
        self.sent = []          # the own robot's goals, as sent
        self.events = []        # the own robot's outcomes due at the next tick

    def observe(self, robot):
        obs = seen(self.poses[robot], stamp=self.now)
        return obs if robot == self.own else self.teammates.observe(robot, obs, self.now)

    def goal_events(self):
        events, self.events = self.events, []
        events += self.teammates.virtual_goal_events(self.planner)
        return sorted(events, key=lambda e: ROBOTS.index(e.robot))   # as allocator_node does

    def send_goal(self, robot, goal_id, x, y, yaw):
        if robot != self.own:
            self.teammates.sent_virtually(robot, goal_id, self.now)
        else:
            self.sent.append((self.now, goal_id, x, y))
        return True

    def cancel_goal(self, robot):
        pass

    def report(self, level, message):
        pass


def team_of_planners(seed=3, synchronous=False):
    rules = PlannerRules(claim_timeout=60.0, robot_timeout=6.0)
    ports = [ReportPort(r, synchronous) for r in ROBOTS]
    for port in ports:
        port.planner = TeamPlanner(get_strategy("coexplore"), port, rules, seed=seed)
    return ports


def random_frontiers(rng, poses, goals):
    m = goals.shape[0]
    distances = np.array([[math.hypot(*(g - poses[r])) * rng.uniform(1.0, 1.05) for g in goals]
                          for r in ROBOTS])
    distances[rng.random(distances.shape) < 0.1] = np.inf
    return FrontierSet(goals, rng.integers(5, 60, size=m), distances,
                       {r: k for k, r in enumerate(ROBOTS)}, None)


def exchange_tick_reports(ports, now, poses):
    """Lockstep (allocator_node's ``~tick_reports``): every planner's report of its own robot at
    the tick, before planning, with its robot's outcome due at this tick."""
    reports = []
    for port in ports:
        pending = port.planner.pending_goal_id(port.own)
        outcome = next((e.outcome for e in port.events if e.goal_id == pending), None)
        reports.append(tick_report(port.planner, port.own, now, port.poses[port.own], outcome))
    for port in ports:
        for report in reports:
            port.teammates.receive(report)


def run_ticks(ports, rng, ticks, fail_at=None, tick_reports=False, stuck=None):
    """Identical frontier data for every planner; reports exchanged after each tick (with
    ``tick_reports``: at each tick, before planning). Returns each tick's assignments (one per
    planner) and the ticks at which some planner blacklisted a goal of its own robot (a
    failure, a stall: its teammates learn it one exchange later, unless by tick reports).
    ``stuck``: a robot that never moves from its first pose (its goals stall)."""
    history, news = [], set()
    stuck_pose = None
    goals = rng.uniform(0.0, 20.0, size=(int(rng.integers(4, 9)), 2))
    for k in range(ticks):
        now = 2.0 * (k + 1)
        poses = {r: rng.uniform(0.0, 20.0, size=2) for r in ROBOTS}
        if stuck is not None:
            stuck_pose = poses[stuck] if stuck_pose is None else stuck_pose
            poses[stuck] = stuck_pose
        if k % 7 == 6:   # frontiers come and go
            goals = np.vstack([goals[1:], rng.uniform(0.0, 20.0, size=(1, 2))])
        frontiers = random_frontiers(rng, poses, goals)
        if fail_at is not None and k == fail_at:   # robot_1's goal failed (its move_base said)
            port = ports[1]
            goal_id = port.planner.pending_goal_id("robot_1")
            assert goal_id is not None
            port.events.append(GoalEvent("robot_1", goal_id, GoalOutcome.FAILED, "ABORTED"))
        decisions = []
        for port in ports:
            port.now, port.poses = now, poses
        if tick_reports:
            exchange_tick_reports(ports, now, poses)
        for port in ports:
            port.teammates.merge_blacklists(port.planner)
            before = port.planner.blacklisted
            decisions.append(port.planner.tick(ROBOTS, frontiers, now).frontier_indices.copy())
            if port.planner.blacklisted > before:
                news.add(k)
        if not tick_reports:
            reports = [own_report(p.planner, p.own, now, poses[p.own]) for p in ports]
            for port in ports:
                for report in reports:
                    port.teammates.receive(report)
        history.append(decisions)
    return history, news


def disagreements(history):
    return {k for k, d in enumerate(history) if any(not np.array_equal(o, d[0]) for o in d[1:])}


def test_a_group_computes_one_assignment_and_each_robot_sends_only_its_own_row():
    rng = np.random.default_rng(11)
    ports = team_of_planners()
    history, news = run_ticks(ports, rng, 60)
    # tick 0: nobody heard anybody yet; a tick with news: one planner knew it first
    assert disagreements(history) <= {0} | news, (disagreements(history), news)
    assert len(news) < 10
    for port in ports:
        assert port.sent, f"{port.own} never sent a goal"
        assert port.planner.goals_sent >= len(port.sent)   # the rest were its teammates'


def test_a_teammates_failure_reaches_the_others_and_they_agree_again():
    rng = np.random.default_rng(5)
    ports = team_of_planners()
    history, news = run_ticks(ports, rng, 40, fail_at=10)
    assert 10 in news
    failed = ports[1].planner.blacklist.entries(30.0, for_robot="robot_1")
    assert len(failed) >= 1
    for port in ports:   # merged from robot_1's report: the same blacklist everywhere
        np.testing.assert_array_equal(port.planner.blacklist.entries(30.0, for_robot="robot_1"),
                                      ports[1].planner.blacklist.entries(30.0,
                                                                         for_robot="robot_1"))
    assert disagreements(history) <= {0} | news, (disagreements(history), news)


def test_without_the_blacklist_merge_the_planners_would_not_agree_again():
    """The check above can fail: with the merge switched off the group disagrees for good."""
    rng = np.random.default_rng(5)
    ports = team_of_planners()
    for port in ports:
        port.teammates.merge_blacklists = lambda planner: 0
    history, news = run_ticks(ports, rng, 40, fail_at=10)
    assert disagreements(history) - ({0} | news), \
        "the blacklist did not matter: the test above proves nothing"


def test_with_tick_reports_the_planners_agree_at_every_tick_failures_and_stalls_included():
    """Lockstep: the reports made at the tick before planning carry the own robot's outcome of
    that tick (a failure as ``failed``) and teammates heard at the tick are watched for progress
    as the own robot is, so the planners never disagree, not even at the tick of a failure or a
    stall (above: one tick later)."""
    rng = np.random.default_rng(5)
    ports = team_of_planners(synchronous=True)
    history, news = run_ticks(ports, rng, 60, fail_at=10, tick_reports=True, stuck="robot_2")
    assert 10 in news and len(news) >= 2, news   # the failure and a stall at least
    assert disagreements(history) == set()
    failed = ports[1].planner.blacklist.entries(30.0, for_robot="robot_1")
    for port in ports:
        np.testing.assert_array_equal(port.planner.blacklist.entries(30.0, for_robot="robot_1"),
                                      failed)


def test_tick_reports_without_the_synchronous_watch_would_disagree_at_stalls():
    """The check above can fail: with the teammates' progress left to their own planners (the
    free-running rule) the group disagrees at the ticks of a stall."""
    rng = np.random.default_rng(5)
    ports = team_of_planners(synchronous=False)
    history, _ = run_ticks(ports, rng, 60, fail_at=10, tick_reports=True, stuck="robot_2")
    assert disagreements(history), "the synchronous watch did not matter"


def test_a_tick_report_tells_the_outcome_step_1_will_apply():
    port = ReportPort("robot_0")
    planner = port.planner = TeamPlanner(get_strategy("nearest"), port, PlannerRules(), seed=0)
    assert tick_report(planner, "robot_0", 1.0, (0, 0), None).goal_state == "none"
    goal_id = planner.assume_goal("robot_0", (3.0, 4.0), True)
    assert goal_id == planner.pending_goal_id("robot_0")
    states = {outcome: tick_report(planner, "robot_0", 2.0, (0, 0), outcome)
              for outcome in (None, GoalOutcome.SUCCEEDED, GoalOutcome.FAILED,
                              GoalOutcome.CANCELLED)}
    assert {k: (r.goal_state, r.goal) for k, r in states.items()} == {
        None: ("active", (3.0, 4.0)), GoalOutcome.SUCCEEDED: ("reached", (3.0, 4.0)),
        GoalOutcome.FAILED: ("failed", (3.0, 4.0)), GoalOutcome.CANCELLED: ("none", None)}
    # a teammate's planner turns "failed" into the FAILED event of its own record of the goal
    other = ReportPort("robot_1")
    theirs = other.planner = TeamPlanner(get_strategy("nearest"), other, PlannerRules(), seed=0)
    record = theirs.assume_goal("robot_0", (3.0, 4.0), True)
    other.teammates.receive(states[GoalOutcome.FAILED])
    assert [(e.robot, e.goal_id, e.outcome) for e in
            other.teammates.virtual_goal_events(theirs)] == [("robot_0", record,
                                                              GoalOutcome.FAILED)]


def test_virtual_goals_end_by_the_teammates_reports():
    planner_port = ReportPort("robot_0")
    planner = TeamPlanner(get_strategy("nearest"), planner_port, PlannerRules(), seed=0)
    planner_port.planner = planner
    planner_port.poses = {r: np.array([float(i), 0.0]) for i, r in enumerate(ROBOTS)}
    frontiers = FrontierSet(np.array([[0.0, 5.0], [1.0, 5.0], [2.0, 5.0]]), np.array([9, 9, 9]),
                            np.array([[5.0, 6.0, 7.0], [6.0, 5.0, 6.0], [7.0, 6.0, 5.0]]),
                            {r: k for k, r in enumerate(ROBOTS)}, None)
    for r in ROBOTS[1:]:
        planner_port.teammates.receive(TeamReport(r, 1.0, (0.0, 0.0)))
    planner_port.now = 2.0
    planner.tick(ROBOTS, frontiers, 2.0)
    assert planner.pending_goal_id("robot_1") is not None   # virtual
    assert [s[2:] for s in planner_port.sent] == [(0.0, 5.0)]   # only its own was sent
    mates = planner_port.teammates
    mates.receive(TeamReport("robot_1", 1.5, (1.0, 0.0)))    # made before the goal: no news
    assert mates.virtual_goal_events(planner) == []
    mates.receive(TeamReport("robot_1", 3.0, (1.0, 0.2), (1.2, 5.0), "active"))
    assert mates.virtual_goal_events(planner) == []          # driving to it
    mates.receive(TeamReport("robot_1", 4.0, (1.0, 5.0), (1.2, 5.0), "reached"))
    mates.receive(TeamReport("robot_2", 4.0, (2.0, 1.0), (9.0, 9.0), "active"))
    events = {e.robot: e.outcome for e in mates.virtual_goal_events(planner)}
    assert events == {"robot_1": GoalOutcome.SUCCEEDED}
    # robot_2's own allocator gave it another goal: that is the record now
    np.testing.assert_allclose(planner.goal_of("robot_2"), (9.0, 9.0))
    assert planner.pending_goal_id("robot_2") is not None
    assert mates.virtual_goal_events(planner) == []          # each report applied once
    mates.receive(TeamReport("robot_2", 6.0, (2.0, 1.0)))    # its allocator dropped it
    events = mates.virtual_goal_events(planner)
    assert [(e.robot, e.outcome) for e in events] == [("robot_2", GoalOutcome.CANCELLED)]


def test_malformed_blacklists_in_reports_name_the_robot():
    port = ReportPort("robot_0")
    port.planner = TeamPlanner(get_strategy("nearest"), port, PlannerRules(), seed=0)
    port.teammates.receive(TeamReport("robot_2", 1.0, (0, 0), blacklist={"places": 3}))
    with pytest.raises(ValueError, match="robot_2"):
        port.teammates.merge_blacklists(port.planner)
