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
