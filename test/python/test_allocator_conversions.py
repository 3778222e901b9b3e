"""allocator_node helpers without a ROS master: message conversions and parameter parsing.

Needs the built messages (source the workspace's devel/setup.bash); skipped otherwise.
"""
import math

import numpy as np
import pytest

pytest.importorskip("coexplore.msg")

from geometry_msgs.msg import Point, Pose  # noqa: E402
from std_msgs.msg import Header  # noqa: E402

from coexplore.msg import Frontier, FrontierArray  # noqa: E402
from coexplore.ros.allocator_node import robot_names_from_param, strategy_from_params  # noqa: E402
from coexplore.ros.conversions import (assignment_markers, assignment_message,  # noqa: E402
                                       frontier_array_to_data, move_base_goal)


def make_array(distances, n_robots=2, poses=True):
    msg = FrontierArray()
    msg.header.frame_id = "map"
    for k, size in enumerate((10, 20)):
        f = Frontier(size=size)
        f.goal = Point(x=float(k), y=1.0, z=0.0)
        f.centroid = Point(x=float(k), y=1.5, z=0.0)
        msg.frontiers.append(f)
    msg.robot_names = [f"robot_{i}" for i in range(n_robots)]
    if poses:
        msg.robot_poses = [Pose() for _ in range(n_robots)]
        for i, p in enumerate(msg.robot_poses):
            p.position.x = 10.0 * i
    msg.distances = distances
    return msg


def test_frontier_array_to_data_row_major():
    data = frontier_array_to_data(make_array([1.0, 2.0, math.inf, 4.0]))
    np.testing.assert_array_equal(data.distances, [[1.0, 2.0], [np.inf, 4.0]])
    np.testing.assert_array_equal(data.sizes, [10, 20])
    np.testing.assert_array_equal(data.goals, [[0.0, 1.0], [1.0, 1.0]])
    np.testing.assert_array_equal(data.centroids, [[0.0, 1.5], [1.0, 1.5]])
    np.testing.assert_array_equal(data.robot_xy, [[0.0, 0.0], [10.0, 0.0]])
    assert frontier_array_to_data(make_array([1.0] * 4, poses=False)).robot_xy is None
    unplaced = make_array([1.0, 2.0, math.inf, math.inf])
    unplaced.robot_poses[1].position.x = float("nan")  # frontier_node could not place robot_1
    xy = frontier_array_to_data(unplaced).robot_xy
    assert xy[0].tolist() == [0.0, 0.0] and np.isnan(xy[1]).all()


@pytest.mark.parametrize("distances,match", [
    ([1.0, 2.0, 3.0], "expected robots x frontiers = 2 x 2 = 4"),
    ([1.0, float("nan"), 3.0, 4.0], "NaN or negative"),
    ([1.0, -1.0, 3.0, 4.0], "NaN or negative"),
])
def test_malformed_frontier_arrays(distances, match):
    with pytest.raises(ValueError, match=match):
        frontier_array_to_data(make_array(distances))


def test_mismatched_poses_and_duplicate_names():
    msg = make_array([1.0] * 4)
    msg.robot_poses = msg.robot_poses[:1]
    with pytest.raises(ValueError, match="robot_poses"):
        frontier_array_to_data(msg)
    msg = make_array([1.0] * 4)
    msg.robot_names = ["a", "a"]
    with pytest.raises(ValueError, match="unique"):
        frontier_array_to_data(msg)


def test_assignment_message_and_markers():
    header = Header(frame_id="map")
    msg = assignment_message(header, "coexplore", ["r0", "r1"],
                             np.array([[1.0, 2.0], [np.nan, np.nan]]), [3, -1])
    assert msg.frontier_indices == [3, -1] and msg.strategy == "coexplore"
    assert (msg.goals[0].x, msg.goals[0].y) == (1.0, 2.0)
    assert math.isnan(msg.goals[1].x)
    markers = assignment_markers(header, [0, 1], np.array([[0, 0], [1, 1]]),
                                 np.array([[2, 2], [3, 3]]))
    line = markers.markers[0]
    assert line.type == line.LINE_LIST and len(line.points) == 4 and len(line.colors) == 4
    assert line.colors[0] != line.colors[2]
    assert len(assignment_markers(header, [], np.zeros((0, 2)), np.zeros((0, 2)))
               .markers[0].points) == 0


def test_move_base_goal_orientation():
    goal = move_base_goal("map", None, 1.0, 2.0, yaw=math.pi / 2)
    q = goal.target_pose.pose.orientation
    assert goal.target_pose.header.frame_id == "map"
    assert (q.z, q.w) == pytest.approx((math.sqrt(0.5), math.sqrt(0.5)))


def test_robot_names_param():
    assert robot_names_from_param([]) == ()
    assert robot_names_from_param(3) == ("robot_0", "robot_1", "robot_2")
    assert robot_names_from_param(["a", "b"]) == ("a", "b")
    assert robot_names_from_param("a, b") == ("a", "b")
    assert robot_names_from_param([""]) == ("",)   # one robot without namespace
    for bad in (True, -1, ["a", "a"], [1, 2], ["", "b"]):
        with pytest.raises(ValueError, match="robots"):
            robot_names_from_param(bad)


def test_robot_naming_rules():
    """Frames and actions per robot: <ns>/<name>, <name> without namespace, {robot} patterns,
    explicit frames (the same rules as frontier_node's)."""
    from coexplore.ros.naming import robot_frames, robot_scoped

    assert robot_scoped("tb3_0", "move_base") == "tb3_0/move_base"
    assert robot_scoped("", "move_base") == "move_base"
    assert robot_scoped("tb3_0", "/move_base") == "tb3_0/move_base"
    assert robot_scoped("tb3_0", "{robot}_move_base") == "tb3_0_move_base"
    assert robot_scoped("tb3_0", "/{robot}/nav/move_base") == "/tb3_0/nav/move_base"
    assert robot_frames(["a", "b"], "base_link") == ("a/base_link", "b/base_link")
    assert robot_frames([""], "base_link") == ("base_link",)
    assert robot_frames(["a", "b"], "{robot}_footprint") == ("a_footprint", "b_footprint")
    assert robot_frames(["a", "b"], "base_link", ["/a/base", "b_base"]) == ("a/base", "b_base")
    with pytest.raises(ValueError, match="one non-empty frame per robot"):
        robot_frames(["a", "b"], "base_link", ["a/base"])


def test_strategy_params(tmp_path):
    assert strategy_from_params("minpos", "").name == "minpos"
    assert strategy_from_params("minpos", {}).name == "minpos"
    mine = strategy_from_params("coexplore", {"name": "mine", "weights": {"dist": 1}})
    assert mine.name == "mine"
    inline = strategy_from_params("coexplore", "{name: mine2, weights: {rank: 1}}")
    assert inline.name == "mine2"
    path = tmp_path / "s.yaml"
    path.write_text("name: from_file\nweights: {size: 1}\n")
    assert strategy_from_params("coexplore", str(path)).name == "from_file"
    assert strategy_from_params(str(path), "").name == "from_file"
    with pytest.raises(ValueError, match="unknown strategy 'nope'.*coexplore"):
        strategy_from_params("nope", "")
    with pytest.raises(ValueError, match="strategy_spec"):
        strategy_from_params("coexplore", 5)


def test_team_reports_round_trip_and_malformed_ones_name_the_field():
    """coexplore/TeamReport (issue 24): what an allocator tells its teammates."""
    from coexplore.allocation.blacklist import Blacklist
    from coexplore.allocation.teammates import TeamReport
    from coexplore.ros.conversions import team_report_message, team_report_of
    blacklist = Blacklist(0.5, 60.0, 3)
    blacklist.add((1.0, 2.0), 4.0, "robot_1", need=2)
    report = TeamReport("robot_1", 12.5, (3.0, 4.0), (5.0, 6.0), "active",
                        blacklist.to_record(), done=False)
    msg = team_report_message(report, "map")
    assert msg.header.frame_id == "map" and msg.header.stamp.to_sec() == 12.5
    assert team_report_of(msg) == report
    none = team_report_message(TeamReport("robot_0", 1.0, None), "map")
    assert math.isnan(none.x) and math.isnan(none.goal_x) and none.blacklist == ""
    back = team_report_of(none)
    assert back.xy is None and back.goal is None and back.blacklist is None
    for field, value, problem in (("robot", "", "robot must name"),
                                  ("goal_x", math.inf, "goal_x, goal_y must be finite"),
                                  ("goal_state", "lost", "goal_state must be one of"),
                                  ("blacklist", "{not json", "blacklist is not JSON"),
                                  ("blacklist", "[1]", "blacklist must be a JSON object")):
        bad = team_report_message(report, "map")
        setattr(bad, field, value)
        with pytest.raises(ValueError, match=problem):
            team_report_of(bad)
