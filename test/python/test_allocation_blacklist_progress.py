"""Blacklist (radius, timeout) and ProgressMonitor (progress_timeout) used by the allocator."""
import numpy as np
import pytest

from coexplore.allocation.blacklist import Blacklist
from coexplore.allocation.progress import ProgressMonitor


def test_blacklist_radius_and_timeout():
    blacklist = Blacklist(radius=0.5, timeout=10.0)
    blacklist.add((1.0, 1.0), now=0.0)
    points = [(1.0, 1.0), (1.4, 1.0), (1.6, 1.0), (5.0, 5.0)]
    np.testing.assert_array_equal(blacklist.mask(points, now=5.0), [True, True, False, False])
    assert blacklist.contains((1.0, 1.3), now=9.9)
    assert not blacklist.contains((1.0, 1.0), now=10.0)  # expired
    assert len(blacklist) == 0


def test_blacklist_never_expires_with_zero_timeout():
    blacklist = Blacklist(radius=0.1, timeout=0)
    blacklist.add((0.0, 0.0), now=0.0)
    assert blacklist.contains((0.05, 0.0), now=1e9)


def test_blacklist_empty_inputs_and_errors():
    blacklist = Blacklist(radius=0.5, timeout=1.0)
    assert blacklist.mask(np.zeros((0, 2)), 0.0).shape == (0,)
    assert blacklist.mask([(0.0, 0.0)], 0.0).tolist() == [False]
    with pytest.raises(ValueError, match="blacklist_radius"):
        Blacklist(radius=-1, timeout=1)
    with pytest.raises(ValueError, match="finite"):
        blacklist.add((np.nan, 0.0), 0.0)


def test_progress_monitor_reports_stall_after_timeout_without_getting_closer():
    monitor = ProgressMonitor(timeout=30.0)
    monitor.start("r0", distance=10.0, now=0.0)
    assert not monitor.update("r0", 9.0, now=10.0)    # closer: timer restarts at 10
    assert not monitor.update("r0", 9.0, now=39.0)
    assert not monitor.update("r0", 8.98, now=39.5)   # less than min_improvement: no restart
    assert monitor.update("r0", 9.5, now=40.5)        # 30.5 s since the last real progress
    monitor.clear("r0")
    assert not monitor.tracking("r0")
    assert not monitor.update("r0", 9.5, now=100.0)   # untracked robot starts being tracked


def test_progress_monitor_disabled():
    monitor = ProgressMonitor(timeout=0)
    monitor.start("r0", 1.0, 0.0)
    assert not monitor.update("r0", 1.0, 1e6)


def test_progress_distance_follows_the_path_of_the_goals_frontier():
    from coexplore.allocation.progress import ProgressMonitor, progress_distance
    goal = np.array([5.0, 0.0])
    frontiers = np.array([[0.0, 9.0], [5.1, 0.1]])
    # A robot on a detour around a wall: the straight line to the goal grows from 5 m to 7 m
    # while the wavefront path to the goal's frontier shrinks from 20 m to 12 m.
    route = [((0.0, 0.0), 20.0), ((-1.0, 3.0), 17.0), ((-1.5, 5.0), 14.5), ((-2.0, 0.5), 12.0)]
    monitor = ProgressMonitor(timeout=10.0)
    stalled_by_line, stalled_by_path = False, False
    line = ProgressMonitor(timeout=10.0)
    for k, (xy, path) in enumerate(route):
        now = 8.0 * k
        d = progress_distance(np.array(xy), goal, frontiers, np.array([3.0, path]), 0.5)
        assert d == path
        stalled_by_path |= monitor.update("r", d, now)
        stalled_by_line |= line.update("r", float(np.hypot(*(np.array(xy) - goal))), now)
    assert not stalled_by_path
    assert stalled_by_line  # what the straight line alone would have concluded
    # No frontier near the goal, or an unreachable one: the straight line.
    assert progress_distance(np.array([0.0, 0.0]), goal, frontiers[:1], np.array([3.0]), 0.5) == 5.0
    assert progress_distance(np.array([0.0, 0.0]), goal, frontiers, np.array([3.0, np.inf]), 0.5) == 5.0
    assert progress_distance(np.array([0.0, 0.0]), goal, np.zeros((0, 2)), np.zeros(0), 0.5) == 5.0


def _random_blacklist(rng, drop_after=3):
    blacklist = Blacklist(radius=0.5, timeout=20.0, drop_after=drop_after)
    robots = ["robot_0", "robot_1", "robot_2", None]
    for _ in range(int(rng.integers(0, 25))):
        xy = rng.uniform(0.0, 4.0, size=2)
        blacklist.add(xy, float(rng.uniform(0.0, 50.0)), robots[int(rng.integers(0, 4))],
                      need=int(rng.integers(1, 3)), counts=bool(rng.random() < 0.8))
    return blacklist


def test_blacklist_record_round_trip_through_json_decides_alike_on_random_blacklists():
    import json
    rng = np.random.default_rng(7)
    for _ in range(40):
        original = _random_blacklist(rng)
        record = json.loads(json.dumps(original.to_record()))
        copy = Blacklist.from_record(record, 0.5, 20.0, 3)
        assert copy.to_record() == record
        assert copy.dropped == original.dropped and len(copy) == len(original)
        points = rng.uniform(-0.5, 4.5, size=(60, 2))
        for now in (10.0, 30.0, 80.0):
            for who in ("robot_0", "robot_2", None):
                for permanent in (False, True):
                    np.testing.assert_array_equal(
                        copy.mask(points, now, permanent, for_robot=who),
                        original.mask(points, now, permanent, for_robot=who))
        # merging the copy of a teammate's blacklist is merging the blacklist itself
        mine_a, mine_b = _random_blacklist(rng), None
        mine_b = Blacklist.from_record(mine_a.to_record(), 0.5, 20.0, 3)
        mine_a.merge(original)
        mine_b.merge(copy)
        assert mine_a.to_record() == mine_b.to_record()


@pytest.mark.parametrize("record, field", [
    ({}, "not a blacklist record"),
    ({"places": [[0, 0, 1, [], [], True, False]], "entries": [[0, 0, 1.0, None, 3, 0, 0]]},
     "place index"),
    ({"places": [[float("nan"), 0, 1, [], [], True, False]], "entries": []}, "places.x"),
    ({"places": [], "entries": [[0, 0, 1.0, None]]}, "not a blacklist record"),
])
def test_bad_blacklist_records_name_the_problem(record, field):
    with pytest.raises(ValueError, match=field):
        Blacklist.from_record(record, 0.5, 20.0, 3)
