"""MapMerger (map_merge_node's merge rule) without ROS: stamp order, cell-wise max of each robot's
newest map at or before the stamp, late and silent robots, wall-clock fallback, throttling."""
import numpy as np
import pytest

pytest.importorskip("rospy")
from coexplore.ros.conversions import GridGeometry  # noqa: E402
from coexplore.ros.map_merge_node import MapMerger, robot_names_param  # noqa: E402

S = 1_000_000_000          # one second in nanoseconds
GEOMETRY = GridGeometry(3, 2, 0.05, (0.0, 0.0, 0.0))
NAMES = ["robot_0", "robot_1", "robot_2"]


def grid(value, cell=None):
    g = np.full((2, 3), -1, np.int8)
    if cell is None:
        g[:] = value
    else:
        g[cell] = value
    return g


def stamps(due):
    return [s // S for s, _ in due]


def test_publishes_once_all_robots_sent_the_stamp_with_the_cellwise_max():
    m = MapMerger(NAMES, robot_timeout=3.0, wait_timeout=1.0)
    assert m.feed("robot_0", grid(0, (0, 0)), 0, GEOMETRY, 0.0) == []
    assert m.feed("robot_1", grid(100, (0, 0)), 0, GEOMETRY, 0.0) == []
    due = m.feed("robot_2", grid(0, (1, 2)), 0, GEOMETRY, 0.0)
    assert stamps(due) == [0]
    merged = due[0][1]
    expected = grid(-1)
    expected[0, 0] = 100          # occupied > free
    expected[1, 2] = 0            # free > unknown
    np.testing.assert_array_equal(merged, expected)


def test_interleaved_stamps_merge_each_robots_map_of_that_stamp():
    m = MapMerger(NAMES[:2], robot_timeout=3.0, wait_timeout=1.0)
    m.feed("robot_0", grid(0, (0, 0)), 1 * S, GEOMETRY, 0.0)
    m.feed("robot_0", grid(100, (0, 1)), 2 * S, GEOMETRY, 0.0)   # robot_0's t=2 comes first
    due = m.feed("robot_1", grid(-1), 1 * S, GEOMETRY, 0.0)
    assert stamps(due) == [1]
    assert due[0][1][0, 1] == -1                                  # not robot_0's map of t=2
    due = m.feed("robot_1", grid(-1), 2 * S, GEOMETRY, 0.0)
    assert stamps(due) == [2] and due[0][1][0, 1] == 100


def test_a_robot_that_never_sends_is_given_up_after_the_wall_timeout():
    m = MapMerger(NAMES, robot_timeout=3.0, wait_timeout=1.0)
    m.feed("robot_0", grid(0), 0, GEOMETRY, 10.0)
    assert m.feed("robot_1", grid(0), 0, GEOMETRY, 10.0) == []
    assert m.due(10.5) == []
    assert stamps(m.due(11.1)) == [0]
    assert m.newly_silent == ["robot_2"]
    # no more waiting for it ...
    m.feed("robot_0", grid(0), S, GEOMETRY, 12.0)
    assert stamps(m.feed("robot_1", grid(0), S, GEOMETRY, 12.0)) == [1]
    # ... until it appears (late, after stamp 2 went out): then it is awaited and merged again
    m.feed("robot_0", grid(0), 2 * S, GEOMETRY, 13.0)
    assert stamps(m.feed("robot_1", grid(0), 2 * S, GEOMETRY, 13.0)) == [2]
    assert m.feed("robot_2", grid(100), 2 * S, GEOMETRY, 13.0) == []
    assert "robot_2" in m.awaited()
    m.feed("robot_0", grid(0), 3 * S, GEOMETRY, 14.0)
    assert m.feed("robot_1", grid(0), 3 * S, GEOMETRY, 14.0) == []   # waits for robot_2 now
    due = m.feed("robot_2", grid(100), 3 * S, GEOMETRY, 14.0)
    assert stamps(due) == [3] and (due[0][1] == 100).all()


def test_a_silent_robot_keeps_its_last_map_in_the_merge_and_is_not_awaited():
    m = MapMerger(NAMES[:2], robot_timeout=3.0, wait_timeout=100.0)
    m.feed("robot_0", grid(0), 0, GEOMETRY, 0.0)
    m.feed("robot_1", grid(100, (1, 1)), 0, GEOMETRY, 0.0)
    for t in range(1, 4):   # robot_1 died after t=0; within robot_timeout it is still awaited
        assert m.feed("robot_0", grid(0), t * S, GEOMETRY, 0.0) == []
    due = m.feed("robot_0", grid(0), 4 * S, GEOMETRY, 0.0)   # now robot_1 is 4 s behind
    assert stamps(due) == [1, 2, 3, 4]
    assert due[-1][1][1, 1] == 100
    assert m.awaited() == ["robot_0"]


def test_publish_period_skips_merges_between_ticks():
    m = MapMerger(NAMES[:1], robot_timeout=3.0, wait_timeout=1.0, publish_period=2.0)
    published = []
    for t in range(0, 7):
        published += stamps(m.feed("robot_0", grid(0), t * S, GEOMETRY, 0.0))
    assert published == [0, 2, 4, 6]


def test_rejected_robot_is_not_awaited():
    m = MapMerger(NAMES[:2], robot_timeout=3.0, wait_timeout=100.0)
    m.feed("robot_0", grid(0), 0, GEOMETRY, 0.0)
    other = GridGeometry(4, 2, 0.05, (0.0, 0.0, 0.0))
    assert m.check_geometry(other) == ["size 4x2 != 3x2"]
    assert m.check_geometry(GridGeometry(3, 2, 0.1, (0.0, 0.0, 0.0)))[0].startswith("resolution")
    assert m.check_geometry(GridGeometry(3, 2, 0.05, (1.0, 0.0, 0.0)))[0].startswith("origin")
    assert stamps(m.reject("robot_1", 0.0)) == [0]


def test_robot_names_param():
    assert robot_names_param(2) == ["robot_0", "robot_1"]
    assert robot_names_param("a, b") == ["a", "b"]
    assert robot_names_param(["tb3_0"]) == ["tb3_0"]
    for bad in (0, True, ["a", "a"], [], 1.5):
        with pytest.raises(ValueError, match="robots"):
            robot_names_param(bad)


def test_maps_that_clear_merge_to_the_cellwise_max_of_the_current_maps():
    # Robot maps that go back from occupied to free and from known to unknown (log-odds SLAM):
    # the incremental merge equals the from-scratch cell-wise max of each robot's newest map at
    # or before every published stamp, over random sequences with robots reporting out of order.
    rng = np.random.default_rng(11)
    geometry = GridGeometry(9, 7, 0.05, (0.0, 0.0, 0.0))
    for trial in range(5):
        m = MapMerger(NAMES, robot_timeout=100.0, wait_timeout=100.0)
        history = {n: {} for n in NAMES}
        state = {n: np.full((7, 9), -1, np.int8) for n in NAMES}
        cleared, previous = 0, None
        for t in range(25):
            for n in rng.permutation(NAMES):
                g = state[n].copy()
                cells = rng.integers(0, g.size, size=6)
                g.reshape(-1)[cells] = rng.choice(np.array([-1, 0, 100], np.int8), size=6)
                state[n] = g
                history[n][t * S] = g
                for stamp, merged in m.feed(n, g, t * S, geometry, 0.0):
                    newest = [h[max(s for s in h if s <= stamp)] for h in history.values()
                              if any(s <= stamp for s in h)]
                    expected = np.maximum.reduce(newest)
                    np.testing.assert_array_equal(merged, expected)
                    if previous is not None:
                        cleared += int((expected < previous).sum())
                    previous = expected
        assert cleared > 0


def test_incremental_merge_equals_the_reference_merge():
    m = MapMerger(NAMES[:2], robot_timeout=3.0, wait_timeout=1.0)
    m.feed("robot_0", grid(100, (0, 0)), 0, GEOMETRY, 0.0)
    m.feed("robot_1", grid(0, (0, 0)), 0, GEOMETRY, 0.0)
    m.feed("robot_0", grid(0, (0, 0)), S, GEOMETRY, 0.0)    # robot_0 cleared (0, 0)
    due = m.feed("robot_1", grid(-1), S, GEOMETRY, 0.0)      # robot_1 forgot it
    np.testing.assert_array_equal(due[0][1], m.merged(S))
    assert due[0][1][0, 0] == 0
