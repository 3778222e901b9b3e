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
    m = MapMerger(NAMES[:2], robot_timeout=3.0, wait_timeout=1.0)
    m.feed("robot_0", grid(0), 0, GEOMETRY, 0.0)
    m.feed("robot_1", grid(100, (1, 1)), 0, GEOMETRY, 0.0)
    # robot_1 died after t=0; robot_0's maps of t = 1..3 come at wall 1.5 s (the sim ran ahead):
    # within robot_timeout robot_1 is still awaited
    for t in range(1, 4):
        assert m.feed("robot_0", grid(0), t * S, GEOMETRY, 1.5) == []
    # now robot_1 is 4 s (sim) behind and has sent nothing for 1.5 s (wall): gone
    due = m.feed("robot_0", grid(0), 4 * S, GEOMETRY, 1.5)
    assert stamps(due) == [1, 2, 3, 4]
    assert due[-1][1][1, 1] == 100
    assert m.awaited() == ["robot_0"]


def test_a_robot_behind_in_sim_time_but_still_sending_is_awaited():
    """The loss under load: a headless run at 20x real time; robot_1's maps come 0.3 s (wall)
    after robot_0's of the same stamp, that is 6 s of sim time behind the team's newest map,
    beyond robot_timeout. robot_1 is alive, so every merge of stamp t must hold robot_1's map of
    stamp t (it marks cell t). Judged by sim time alone, robot_1 was left out of the merges of
    its own stamps (they went out with its map of 6 s before)."""
    names = NAMES[:2]
    m = MapMerger(names, robot_timeout=3.0, wait_timeout=1.0)
    shape = (4, 8)
    geometry = GridGeometry(8, 4, 0.05, (0.0, 0.0, 0.0))
    rate, lag = 20.0, 0.3            # sim s per wall s; robot_1's delay (wall s)
    events = []
    for t in range(1, 31):
        events.append((t / rate, "robot_0", t))
        events.append((t / rate + lag, "robot_1", t))
    events.sort()
    robot_1_map = {}
    published = []
    for wall, name, t in events:
        g = np.full(shape, -1, np.int8)
        if name == "robot_1":
            g.reshape(-1)[:t] = 0     # robot_1's map of stamp t knows cells 0..t-1
        else:
            g[0, 0] = 0
        robot_1_map[t] = g if name == "robot_1" else robot_1_map.get(t)
        published += m.feed(name, g, t * S, geometry, wall)
        published += m.due(wall)
    published += m.due(100.0)
    assert [s // S for s, _ in published] == list(range(1, 31))
    for stamp, merged in published:
        known = int(np.count_nonzero(merged.reshape(-1) >= 0))
        assert known == stamp // S, (stamp // S, known)   # robot_1's map of that very stamp
    assert m.newly_silent == []


def test_a_robot_that_stops_sending_is_gone_after_the_wall_timeout_at_any_sim_rate():
    """The other side: robot_1 dies at t = 5 while the sim runs at 20x; the merges wait for it
    at most wait_timeout (wall) once, then go on without waiting (its last map kept)."""
    m = MapMerger(NAMES[:2], robot_timeout=3.0, wait_timeout=1.0)
    published = []
    for t in range(0, 6):
        published += m.feed("robot_0", grid(0), t * S, GEOMETRY, t / 20)
        published += m.feed("robot_1", grid(100, (1, 1)), t * S, GEOMETRY, t / 20)
    assert stamps(published) == list(range(6))
    when = {}                                   # stamp -> wall time it went out
    for t in range(6, 60):                      # robot_1 silent from here
        for s, g in m.feed("robot_0", grid(0), t * S, GEOMETRY, t / 20):
            when[s // S] = t / 20
            assert g[1, 1] == 100               # its last map stays in the merge
    assert sorted(when) == list(range(6, 60))
    assert when[6] - 0.3 <= 1.0 + 0.05        # the merge of t=6 waited <= wait_timeout
    assert all(when[t] == t / 20 for t in range(27, 60))   # then no more waiting
    assert "robot_1" not in m.awaited()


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


def test_republish_period_sends_the_current_merge_again_after_silence():
    """SLAM publishes robot maps only after motion: without ~republish_period a team standing
    still had one /map for good (issue 21's deadlock). The period counts from the sending (ROS
    time), whatever the maps' stamps."""
    m = MapMerger(NAMES[:2], robot_timeout=3.0, wait_timeout=1.0, republish_period=5.0)
    assert m.republish(10 * S) is None                 # nothing merged yet: nothing to resend
    m.feed("robot_0", grid(0, (0, 0)), 1 * S, GEOMETRY, 0.0)
    due = m.feed("robot_1", grid(100, (1, 1)), 1 * S, GEOMETRY, 0.0)
    assert stamps(due) == [1]
    m.sent(100 * S)                                    # sent at ROS time 100
    assert m.republish(104 * S) is None
    again = m.republish(105 * S)
    assert again is not None and again[0] == 105 * S
    np.testing.assert_array_equal(again[1], due[0][1])
    m.sent(105 * S)
    assert m.republish(109 * S) is None                # 4 s since the republication
    assert m.republish(110 * S)[0] == 110 * S
    m.sent(110 * S)
    # a new merge goes out with its own stamp; the republication is a copy of the current merge
    m.feed("robot_0", grid(0, (0, 2)), 12 * S, GEOMETRY, 0.0)
    due = m.feed("robot_1", grid(100, (1, 1)), 12 * S, GEOMETRY, 0.0)
    assert stamps(due) == [12]
    m.sent(111 * S)
    assert m.republish(115 * S) is None
    again = m.republish(116 * S)
    np.testing.assert_array_equal(again[1], m.merged())
    assert again[1][0, 2] == 0
    again[1][:] = 5
    np.testing.assert_array_equal(m.republish(116 * S)[1], m.merged())


def test_republish_is_off_by_default_and_restarts_when_time_goes_back():
    m = MapMerger(NAMES[:1], robot_timeout=3.0, wait_timeout=1.0)
    m.feed("robot_0", grid(0), 100 * S, GEOMETRY, 0.0)
    m.sent(100 * S)
    assert m.republish(1000 * S) is None               # republish_period 0: off
    m = MapMerger(NAMES[:1], robot_timeout=3.0, wait_timeout=1.0, republish_period=5.0)
    m.feed("robot_0", grid(0), 100 * S, GEOMETRY, 0.0)
    m.sent(100 * S)
    assert m.republish(2 * S) is None                  # the clock restarted: period restarts
    assert m.republish(6 * S) is None
    assert m.republish(7 * S)[0] == 7 * S


def test_a_knowledge_merge_waits_for_its_own_robot_only():
    """``wait_for`` (a robot's knowledge merge, issue 24): merges wait for the own map only;
    a teammate's map, relayed late with the stamp it was made at, joins the next merge."""
    m = MapMerger(NAMES[:2], robot_timeout=3.0, wait_timeout=1.0, wait_for=["robot_0"])
    due = m.feed("robot_0", grid(0, (0, 0)), 1 * S, GEOMETRY, 0.0)
    assert stamps(due) == [1]                                     # not waiting for robot_1
    assert m.feed("robot_1", grid(100, (1, 1)), 1 * S, GEOMETRY, 0.1) == []   # already merged
    due = m.feed("robot_0", grid(0, (0, 0)), 2 * S, GEOMETRY, 0.2)
    assert stamps(due) == [2] and due[0][1][1, 1] == 100 and due[0][1][0, 0] == 0
    # without wait_for the same sequence holds the merge for robot_1
    m = MapMerger(NAMES[:2], robot_timeout=3.0, wait_timeout=1.0)
    m.feed("robot_1", grid(0), 0, GEOMETRY, 0.0)
    assert stamps(m.feed("robot_0", grid(0, (0, 0)), 1 * S, GEOMETRY, 0.0)) == [0]   # 1 waits
