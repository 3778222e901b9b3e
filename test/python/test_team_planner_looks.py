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


def viewpoints(goals, robots_xy, targets):
    data = frontiers(goals, robots_xy)
    data.targets = np.array(targets, dtype=float).reshape(-1, 2)
    return data


def reach_and_tick(port, p, now, goals=(GOAL,), targets=(TARGET,)):
    """Robot a reaches its goal; the planner ticks at ``now`` on ``goals``/``targets``."""
    port.finish("a", GoalOutcome.SUCCEEDED)
    port.keep_fresh(now)
    return p.tick(["a"], viewpoints(list(goals), ROBOT, list(targets)), now)


def test_a_frontier_that_stays_after_two_looks_is_seen_and_completes_the_run():
    port = ScriptedPort(ROBOT)
    p = planner(port, look_limit=2, arrival_tolerance=0.3)
    p.tick(["a"], viewpoints([GOAL], ROBOT, [TARGET]), 0.0)
    d = reach_and_tick(port, p, 2.0)                   # first failed look: pushed on, not seen
    assert not d.done and list(d.frontier_indices) == [0] and len(port.sent) == 2
    d = reach_and_tick(port, p, 4.0)                   # second: seen, nothing else: done
    assert d.done and d.done_changed and d.outcome == "completed"
    assert "stayed after 2 look(s)" in d.reason and p.looks.seen_places == 1
    assert any("nothing more to see from there" in m for _, m in port.reports)
    # a new frontier elsewhere resumes it; the seen one is still nobody's
    port.keep_fresh(6.0)
    d = p.tick(["a"], viewpoints([GOAL, (5.0, 5.0)], ROBOT, [TARGET, (6.0, 6.0)]), 6.0)
    assert not d.done and list(d.frontier_indices) == [1]


def test_without_looks_the_team_is_sent_back_for_ever():
    port = ScriptedPort(ROBOT)
    p = planner(port, look_limit=0, arrival_tolerance=0.3)
    p.tick(["a"], viewpoints([GOAL], ROBOT, [TARGET]), 0.0)
    for k in range(1, 6):
        d = reach_and_tick(port, p, 2.0 * k)
        assert not d.done and list(d.frontier_indices) == [0]
    assert p.looks.seen_places == 0


def test_a_look_that_took_the_frontier_away_does_not_count():
    """The frontier went after the first look (the scans saw it), a new one came at the same
    place later: one failed look is not two."""
    port = ScriptedPort(ROBOT)
    p = planner(port, look_limit=2, arrival_tolerance=0.3)
    p.tick(["a"], viewpoints([GOAL], ROBOT, [TARGET]), 0.0)
    d = reach_and_tick(port, p, 2.0, goals=[(8.0, 0.0)], targets=[(9.0, 0.0)])
    assert list(d.frontier_indices) == [0]             # elsewhere: sent there
    port.keep_fresh(4.0)
    p.tick(["a"], viewpoints([GOAL], ROBOT, [TARGET]), 4.0)
    d = reach_and_tick(port, p, 6.0)                   # one failed look at GOAL so far
    assert not d.done and list(d.frontier_indices) == [0]
    assert p.looks.seen_places == 0


def test_a_look_is_judged_only_after_look_settle():
    """On ROS the map lags the scans: a frontier still there 1 s after the reach is no failed
    look yet; at look_settle it is judged on that tick's frontiers."""
    port = ScriptedPort(ROBOT)
    p = planner(port, look_limit=1, look_settle=5.0, arrival_tolerance=0.3)
    p.tick(["a"], viewpoints([GOAL], ROBOT, [TARGET]), 0.0)
    d = reach_and_tick(port, p, 2.0)
    assert not d.done and p.looks.seen_places == 0
    port.keep_fresh(6.0)
    d = p.tick(["a"], viewpoints([GOAL], ROBOT, [TARGET]), 6.0)   # 4 s after: not yet
    assert not d.done
    port.keep_fresh(7.0)
    d = p.tick(["a"], viewpoints([GOAL], ROBOT, [TARGET]), 7.0)   # 5 s after: judged
    assert d.done and d.outcome == "completed"


def test_a_frontier_looked_at_from_the_same_place_in_another_direction_stays_open():
    """A robot with a 240° lidar facing east saw little of a target west of the goal: looks
    match on the goal and on the point it faced."""
    port = ScriptedPort(ROBOT)
    p = planner(port, look_limit=1, arrival_tolerance=0.3)
    p.tick(["a"], viewpoints([GOAL], ROBOT, [TARGET]), 0.0)
    d = reach_and_tick(port, p, 2.0, goals=[GOAL, GOAL], targets=[TARGET, (-1.0, 0.0)])
    assert not d.done and list(d.frontier_indices) == [1]


def test_seen_frontiers_beside_dropped_ones_give_up_as_the_dropped_do():
    port = ScriptedPort(ROBOT)
    p = planner(port, look_limit=1, drop_after=1, failures_per_robot=False)
    far, far_target = (6.0, 0.0), (8.0, 0.0)
    p.tick(["a"], viewpoints([GOAL], ROBOT, [TARGET]), 0.0)
    d = reach_and_tick(port, p, 2.0, goals=[GOAL, far], targets=[TARGET, far_target])
    assert list(d.frontier_indices) == [1] and not d.done
    port.finish("a", GoalOutcome.FAILED, "ABORTED")
    port.keep_fresh(4.0)
    d = p.tick(["a"], viewpoints([GOAL, far], ROBOT, [TARGET, far_target]), 4.0)
    assert d.done and d.outcome == "gave_up" and "dropped for good" in d.reason


def test_teammates_meeting_share_their_looks():
    port_a, port_b = ScriptedPort(ROBOT), ScriptedPort(ROBOT)
    a, b = (planner(port, look_limit=2, arrival_tolerance=0.3) for port in (port_a, port_b))
    for p, port in ((a, port_a), (b, port_b)):
        p.tick(["a"], viewpoints([GOAL], ROBOT, [TARGET]), 0.0)
        reach_and_tick(port, p, 2.0)
    assert a.looks.seen_places == 0                    # one failed look each
    b.adopt(a, [])
    assert b.looks.seen_places == 0                    # the same place: the larger count, 1
    fork = b.fork(ScriptedPort(ROBOT))
    reach_and_tick(port_b, b, 4.0)
    assert b.looks.seen_places == 1 and fork.looks.seen_places == 0


# --- LookMemory against a reference ----------------------------------------------------------------
def reference_seen(looks, frontier_ticks, limit, settle, radius):
    """Brute force: every look judged at the first tick at least ``settle`` after it; places in
    order of their first failed look."""
    places = []   # [x, y, tx, ty, failed]
    pending = list(looks)
    for now, goals, targets in frontier_ticks:
        due = [lk for lk in pending if now - lk[4] >= settle]
        pending = [lk for lk in pending if now - lk[4] < settle]
        for x, y, tx, ty, _ in due:
            if not any(math.hypot(g[0] - x, g[1] - y) <= radius and
                       math.hypot(t[0] - tx, t[1] - ty) <= radius for g, t in zip(goals, targets)):
                continue
            for place in places:
                if math.hypot(place[0] - x, place[1] - y) <= radius and \
                        math.hypot(place[2] - tx, place[3] - ty) <= radius:
                    place[4] += 1
                    break
            else:
                places.append([x, y, tx, ty, 1])
    goals, targets = frontier_ticks[-1][1], frontier_ticks[-1][2]
    return np.array([any(p[4] >= limit and math.hypot(p[0] - g[0], p[1] - g[1]) <= radius and
                         math.hypot(p[2] - t[0], p[3] - t[1]) <= radius for p in places)
                     for g, t in zip(goals, targets)], dtype=bool)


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
        memory.judge(goals, targets, now)
        ticks.append((now, goals, targets))
    expected = reference_seen(looks, ticks, limit, settle, radius)
    assert np.array_equal(memory.seen_mask(ticks[-1][1], ticks[-1][2]), expected)


def test_look_memory_rejects_bad_parameters_by_name():
    with pytest.raises(ValueError, match="look_limit must be an integer >= 0"):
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
