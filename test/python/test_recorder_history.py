"""recorder_node's building blocks without ROS: time-stamped histories and atomic writes."""
import pytest

pytest.importorskip("rospy")
from coexplore.ros.recorder_node import History, RobotTrack, write_atomically  # noqa: E402


def test_history_gives_the_latest_value_at_or_before_a_stamp():
    h = History(default=0.0)
    for stamp, value in ((0, 0.1), (10, 0.2), (20, 0.3)):
        h.add(stamp, value)
    assert [h.at(t) for t in (-1, 0, 9, 10, 19, 20, 99)] == [0.0, 0.1, 0.1, 0.2, 0.2, 0.3, 0.3]
    h.add(20, 0.35)         # same stamp: replaced
    h.add(15, 9.0)          # out of order: ignored
    assert h.at(20) == 0.35 and h.at(15) == 0.2 and h.last() == 0.35


def test_robot_track_sums_the_steps_from_the_start():
    track = RobotTrack((1.0, 1.0, 0.0))
    track.on_pose(0, 1.0, 1.0, 0.0)
    track.on_pose(1, 4.0, 5.0, 0.0)       # 5 m
    track.on_pose(2, 4.0, 5.0, 1.0)       # turning only
    track.on_pose(3, 4.0, 6.0, 1.0)       # 1 m
    assert track.distance.at(1) == 5.0 and track.distance.at(3) == 6.0
    assert track.points == [(1.0, 1.0), (4.0, 5.0), (4.0, 6.0)]
    assert track.caught_up(3, wall=0.0) and not track.caught_up(4, wall=track.last_wall)


def test_write_atomically_leaves_only_the_final_file(tmp_path):
    target = tmp_path / "summary.json"
    write_atomically(target, lambda p: p.write_text("{}"))
    assert target.read_text() == "{}"
    with pytest.raises(RuntimeError):
        write_atomically(target, lambda p: (p.write_text("partial"), _fail()))
    assert target.read_text() == "{}"          # the old file survives a failed write
    assert [p.name for p in tmp_path.iterdir()] == ["summary.json"]


def _fail():
    raise RuntimeError("disk full")


def test_results_dir_is_created_and_checked_up_front(tmp_path):
    from coexplore.ros.recorder_node import prepare_results_dir
    target = tmp_path / "a" / "b"
    assert prepare_results_dir(target) == target and target.is_dir()
    assert list(target.iterdir()) == []  # the write probe leaves nothing behind
    blocker = tmp_path / "file"
    blocker.write_text("x")
    with pytest.raises(ValueError, match=r"~results_dir .*file/sub.* cannot hold the results"):
        prepare_results_dir(blocker / "sub")


def test_first_known_is_the_ever_known_coverage_of_the_merges_in_any_arrival_order():
    """FirstKnown vs a reference: merge every stamp's robot maps in stamp order (cell-wise max),
    OR the known cells into an ever-known mask, count; maps that clear (stage) and maps fed in
    a shuffled order (a robot's map arriving after its teammates' later ones)."""
    import numpy as np
    from coexplore.ros.recorder_node import FirstKnown
    rng = np.random.default_rng(7)
    shape, robots, stamps = (12, 15), 3, [k * 10**9 for k in range(8)]
    explorable = rng.random(shape) < 0.7
    n = int(explorable.sum())
    maps = {(s, r): rng.choice(np.array([-1, 0, 100], np.int8), size=shape, p=[0.6, 0.3, 0.1])
            for s in stamps for r in range(robots)}
    ever = np.zeros(shape, bool)
    expected = {}
    for s in stamps:
        ever |= np.maximum.reduce([maps[s, r] for r in range(robots)]) >= 0
        expected[s] = int(np.count_nonzero(ever & explorable)) / n
    order = list(maps)
    rng.shuffle(order)
    first = FirstKnown(explorable)
    for s, r in order:
        first.add(s, maps[s, r])
    for s in stamps:
        assert first.coverage_at(s) == expected[s]
        assert first.coverage_at(s + 5 * 10**8) == expected[s]
    assert first.coverage_at(-1) == 0.0
    for level in (0.3, 0.5, expected[stamps[3]], 0.99, 1.0):
        reached = [s for s in stamps if expected[s] >= level - 1e-12]
        assert first.reached(level) == (reached[0] if reached else None)
