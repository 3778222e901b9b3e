"""Step 4's looks (issue 21, the maze on SLAM maps): a frontier that stays after robots reached
its viewpoint ``look_limit`` times is seen, so a team is not sent back to a gap in a mapped wall
until max_time; one the look took away, or one looked at from elsewhere, is not.

LookMemory is checked against a brute-force reference on random scripts, the TeamPlanner's use
of it on scripted ports (ScriptedPort of test_team_planner), and the engine's parameters.
"""
import math

import numpy as np
import pytest

from coexplore.allocation import GoalOutcome, PlannerRules
from coexplore.allocation.looks import LookMemory
from coexplore.sim.params import DIGEST_NEUTRAL_DEFAULTS, SimParams
from test_team_planner import ScriptedPort, frontiers, planner

ROBOT = {"a": (0.0, 0.0)}
GOAL, TARGET = (1.0, 0.0), (3.0, 0.0)
ELSEWHERE, ELSEWHERE_TARGET = (8.0, 0.0), (9.0, 0.0)


def data(items, robots_xy=None, stamp=None):
    """Frontier data of (goal, target, size) items, distances from ``robots_xy``."""
    robots_xy = dict(ROBOT) if robots_xy is None else robots_xy
    out = frontiers([g for g, _, _ in items], robots_xy, sizes=[n for _, _, n in items])
    out.targets = np.array([t for _, t, _ in items], dtype=float).reshape(-1, 2)
    out.stamp = stamp
    return out


AT_GOAL = [(GOAL, TARGET, 10)]
AT_ELSEWHERE = [(ELSEWHERE, ELSEWHERE_TARGET, 10)]


def tick(port, p, now, items, robots_xy=None, stamp=None, reached=False):
    """Robot a (reached its goal first, if ``reached``) and the planner ticks at ``now``."""
    if reached:
        port.finish("a", GoalOutcome.SUCCEEDED)
    for robot, xy in (robots_xy or {}).items():
        port.xy[robot] = np.array(xy, dtype=float)
    port.keep_fresh(now)
    return p.tick(["a"], data(items, robots_xy, stamp), now)


def visit(port, p, now, items=AT_GOAL, stamp=None):
    """Robot a is sent from ELSEWHERE to GOAL's frontier and reaches it one tick later."""
    tick(port, p, now, items, {"a": ELSEWHERE}, stamp)
    assert port.last_goal("a")[2:4] == GOAL
    return tick(port, p, now + 2.0, items, {"a": GOAL}, stamp, reached=True)


def away(port, p, now):
    """Robot a is sent from GOAL to ELSEWHERE, where GOAL's frontier is not in the data."""
    tick(port, p, now, AT_ELSEWHERE, {"a": GOAL})
    assert port.last_goal("a")[2:4] == ELSEWHERE


def test_a_frontier_that_stays_after_two_visits_is_seen_and_completes_the_run():
    port = ScriptedPort(ROBOT)
    p = planner(port, look_limit=2, arrival_tolerance=0.3)
    d = visit(port, p, 0.0)                            # a failed look: one visit
    assert not d.done and p.looks.places[0].failed == 1
    away(port, p, 4.0)
    d = visit(port, p, 6.0)                            # the second visit: seen, and done
    assert d.done and d.done_changed and d.outcome == "completed"
    assert d.reason == "the 1 frontier(s) left stayed after 2 look(s) from their viewpoints: seen"
    assert p.looks.seen_places == 1
    assert any("nothing more to see from there" in m for _, m in port.reports)
    # a new frontier elsewhere resumes the run; the seen one is still nobody's
    d = tick(port, p, 10.0, AT_GOAL + AT_ELSEWHERE)
    assert not d.done and list(d.frontier_indices) == [1]


def test_the_push_of_a_reached_viewpoint_is_the_same_visit():
    """The navigation stopped the robot short; the push on to the point is no second look: its
    arrival renews the visit's look (judged later, from the point)."""
    port = ScriptedPort(ROBOT)
    p = planner(port, look_limit=2, look_settle=3.0, arrival_tolerance=0.3)
    tick(port, p, 0.0, AT_GOAL)
    stop = (0.75, 0.0)
    d = tick(port, p, 2.0, AT_GOAL, {"a": stop}, reached=True)
    assert port.last_goal("a")[2] == pytest.approx(1.29)          # pushed
    for now in (4.0, 6.0):                                         # pushed goal reached at 4 s
        tick(port, p, now, AT_GOAL, {"a": (1.29, 0.0)}, reached=(now == 4.0))
    assert p.looks.places == []            # judged from 4 s on (renewed), not at 5 s
    tick(port, p, 7.0, AT_GOAL, {"a": (1.29, 0.0)})
    assert [pl.failed for pl in p.looks.places] == [1] and not p.looks.seen_places
    # without looks every visit and push goes on for ever
    port2 = ScriptedPort(ROBOT)
    p2 = planner(port2, look_limit=0, arrival_tolerance=0.3)
    for k in range(4):
        away(port2, p2, 4.0 * k)
        assert not visit(port2, p2, 4.0 * k + 1.0).done
    assert p2.looks.places == []


def test_a_look_that_took_the_frontier_away_does_not_count():
    port = ScriptedPort(ROBOT)
    p = planner(port, look_limit=1, arrival_tolerance=0.3)
    tick(port, p, 0.0, AT_GOAL)
    d = tick(port, p, 2.0, AT_ELSEWHERE, {"a": GOAL}, reached=True)   # its frontier went
    assert not d.done and p.looks.places == []
    d = tick(port, p, 4.0, AT_GOAL)                    # a frontier there again: open
    assert not d.done and list(d.frontier_indices) == [0]


def test_a_look_is_judged_on_data_look_settle_younger_than_the_arrival():
    """On ROS the map lags the scans and the allocator plans on the last data: a frontier in
    data stamped before arrival + look_settle judges nothing, however late the tick."""
    port = ScriptedPort(ROBOT)
    p = planner(port, look_limit=1, look_settle=5.0, arrival_tolerance=0.3)
    tick(port, p, 0.0, AT_GOAL)
    d = tick(port, p, 2.0, AT_GOAL, {"a": GOAL}, stamp=1.0, reached=True)
    for now, stamp in ((4.0, 3.0), (20.0, 6.9)):
        d = tick(port, p, now, AT_GOAL, {"a": GOAL}, stamp=stamp)
        assert not d.done and p.looks.places == []
    d = tick(port, p, 21.0, AT_GOAL, {"a": GOAL}, stamp=7.0)      # stamp >= 2 + 5: judged
    assert d.done and d.outcome == "completed"


def test_a_frontier_looked_at_from_the_same_place_in_another_direction_stays_open():
    """A robot with a 240° lidar facing east saw little of a target west of the goal: looks
    match on the goal and on the point it faced."""
    port = ScriptedPort(ROBOT)
    p = planner(port, look_limit=1, arrival_tolerance=0.3)
    tick(port, p, 0.0, AT_GOAL)
    d = tick(port, p, 2.0, AT_GOAL + [(GOAL, (-1.0, 0.0), 10)], {"a": GOAL}, reached=True)
    assert not d.done and list(d.frontier_indices) == [1]


def test_a_seen_frontier_that_grew_is_open_again():
    port = ScriptedPort(ROBOT)
    p = planner(port, look_limit=1, arrival_tolerance=0.3)
    tick(port, p, 0.0, AT_GOAL)
    assert tick(port, p, 2.0, AT_GOAL, {"a": GOAL}, reached=True).done
    assert tick(port, p, 4.0, [(GOAL, TARGET, 15)]).done           # 1.5 times: still seen
    d = tick(port, p, 6.0, [(GOAL, TARGET, 16)])                   # a door opened
    assert not d.done and list(d.frontier_indices) == [0]


def test_seen_frontiers_beside_blacklisted_ones_end_as_those_do_and_are_counted_apart():
    for drop_after, reason in ((0, "the 1 frontier(s) left are all blacklisted (1 more seen)"),
                               (1, "the 1 frontier(s) left failed 1 times and were dropped for "
                                   "good (1 more seen)")):
        port = ScriptedPort(ROBOT)
        p = planner(port, look_limit=1, drop_after=drop_after, failures_per_robot=False,
                    arrival_tolerance=0.3)
        tick(port, p, 0.0, AT_GOAL)
        d = tick(port, p, 2.0, AT_GOAL + AT_ELSEWHERE, {"a": GOAL}, reached=True)
        assert list(d.frontier_indices) == [1] and not d.done
        port.finish("a", GoalOutcome.FAILED, "ABORTED")
        d = tick(port, p, 4.0, AT_GOAL + AT_ELSEWHERE)
        assert d.done and d.outcome == "gave_up" and d.reason == reason


def test_teammates_meeting_share_their_looks_and_count_none_twice():
    port_a, port_b = ScriptedPort(ROBOT), ScriptedPort(ROBOT)
    a, b = (planner(port, look_limit=2, arrival_tolerance=0.3) for port in (port_a, port_b))
    visit(port_a, a, 0.0)
    assert [pl.failed for pl in a.looks.places] == [1] and b.looks.places == []
    b.adopt(a, [])                                     # b had no look of its own
    assert [pl.failed for pl in b.looks.places] == [1] and not b.looks.seen_places
    fork = b.fork(ScriptedPort(ROBOT))
    visit(port_b, b, 4.0)                              # b's own visit: the second
    assert b.looks.seen_places == 1 and fork.looks.seen_places == 0
    # a look judged here and still pending in a teammate's copy is judged once
    memory = LookMemory(2, 5.0, 0.5)
    memory.reached(GOAL, TARGET, 0.0)
    copy = LookMemory(2, 5.0, 0.5)
    copy.merge(memory)                                 # the teammate holds it, unjudged
    memory.judge([GOAL], [TARGET], [10], 5.0)
    memory.merge(copy)
    memory.judge([GOAL], [TARGET], [10], 50.0)
    assert [pl.failed for pl in memory.places] == [1]
    copy.judge([GOAL], [TARGET], [10], 5.0)
    memory.merge(copy)                                 # the same look, judged by both: once
    assert [pl.failed for pl in memory.places] == [1]


# --- LookMemory against a reference ----------------------------------------------------------------
def reference_seen(looks, frontier_ticks, limit, settle, radius):
    """From the rule as docs/ros_api.md states it: each look is judged on the first tick whose
    data are ``settle`` younger than its arrival, and failed when a frontier there matches it
    (goal and target within ``radius``); the failed looks of a place (the first failed look
    within ``radius`` of it, goal and target) add up, with the largest matching frontier; at
    the last tick a frontier is seen when it matches a place of ``limit`` failed looks and has at
    most 1.5 times that place's largest frontier."""
    def near(a, b):
        return math.hypot(a[0] - b[0], a[1] - b[1]) <= radius

    failed = []   # (goal, target, size) of each failed look, in the order they were judged
    for look in looks:
        goal, target, at = look[:2], look[2:4], look[4]
        tick = next((t for t in frontier_ticks if t[0] - at >= settle), None)
        if tick is None:
            continue
        sizes = [n for g, tg, n in zip(*tick[1:]) if near(g, goal) and near(tg, target)]
        if sizes:
            failed.append((tick[0], goal, target, max(sizes)))
    failed.sort(key=lambda f: f[0])                    # judged tick by tick, looks in order
    places = []   # [goal, target, count, size]
    for _, goal, target, size in failed:
        place = next((pl for pl in places if near(pl[0], goal) and near(pl[1], target)), None)
        if place is None:
            places.append([goal, target, 1, size])
        else:
            place[2] += 1
            place[3] = max(place[3], size)
    _, goals, targets, sizes = frontier_ticks[-1]
    return np.array([any(pl[2] >= limit and near(pl[0], g) and near(pl[1], t) and
                         n <= 1.5 * pl[3] for pl in places)
                     for g, t, n in zip(goals, targets, sizes)], dtype=bool)


@pytest.mark.parametrize("seed", range(40))
def test_look_memory_matches_the_reference(seed):
    rng = np.random.default_rng(seed)
    limit, settle, radius = int(rng.integers(1, 4)), float(rng.choice([0.0, 3.0])), 0.5
    memory = LookMemory(limit, settle, radius)
    spots = rng.uniform(0, 3, size=(4, 4))             # few places, so looks repeat
    looks, ticks = [], []
    for k in range(12):
        now = 2.0 * k
        for _ in range(int(rng.integers(0, 3))):
            g = spots[rng.integers(len(spots))] + rng.normal(0, 0.15, 4)
            memory.reached(g[:2], g[2:], now)
            looks.append((g[0], g[1], g[2], g[3], now))
        chosen = spots[rng.random(len(spots)) < 0.7] + rng.normal(0, 0.15, (1, 4))
        goals, targets = chosen[:, :2], chosen[:, 2:]
        sizes = rng.integers(5, 40, size=len(chosen)).astype(float)
        memory.judge(goals, targets, sizes, now)
        ticks.append((now, goals, targets, sizes))
    expected = reference_seen(looks, ticks, limit, settle, radius)
    assert np.array_equal(memory.seen_mask(*ticks[-1][1:]), expected)


def test_look_memory_rejects_bad_parameters_by_name():
    with pytest.raises(ValueError, match="parameter 'look_limit' must be an integer >= 0"):
        LookMemory(-1, 0.0, 0.5)
    with pytest.raises(ValueError, match="look_settle"):
        LookMemory(1, -2.0, 0.5)
    with pytest.raises(ValueError, match="a reached goal must be finite"):
        LookMemory(1, 0.0, 0.5).reached((math.nan, 0.0), None, 0.0)


# --- the engine's parameters -----------------------------------------------------------------------
def test_the_engine_keeps_looks_off_and_its_stores_current():
    assert SimParams().look_limit == 0 and SimParams().look_settle == 0.0
    assert {"look_limit", "look_settle"} <= set(DIGEST_NEUTRAL_DEFAULTS)
    rules = PlannerRules.from_mapping(SimParams(look_limit=2, look_settle=1.0).as_dict())
    assert (rules.look_limit, rules.look_settle) == (2, 1.0)
    with pytest.raises(ValueError, match="parameter look_limit must be an integer"):
        SimParams(look_limit=-1)
    with pytest.raises(ValueError, match="look_settle"):
        SimParams(look_settle=-1.0)
