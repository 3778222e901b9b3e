"""recorder_node's check of an exploration_done claim (issue 11) without ROS: it decides
reachability as frontier_node does (the robot's disc, issue 16) and waits, however long, for the
done tick's own robot maps."""
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
import yaml

from coexplore.evaluation.false_done import FALSE_DONE_SHARE

pytest.importorskip("rospy")
from coexplore.ros.map_merge_node import MapMerger  # noqa: E402
from coexplore.ros.recorder_node import History, RecorderNode  # noqa: E402
from sim_fixtures import door_room as _room  # noqa: E402

RES = 0.05
SEC = 1_000_000_000
STAMP = 100 * SEC


class _World:
    resolution = RES

    @staticmethod
    def cell_of(x, y):
        return int(y // RES), int(x // RES)


def _recorder(grids, stamps, footprint_radius=0.18) -> RecorderNode:
    """A RecorderNode with just the state the done check reads; robot i's maps are ``grids[i]``
    at ``stamps[i]`` (both lists); one robot in the room at (0.5 m, 1.0 m)."""
    node = RecorderNode.__new__(RecorderNode)
    node.world = _World()
    node.params = SimpleNamespace(min_frontier_size=0.3, distance_downsample=1)
    node.footprint_radius, node.view_distance = footprint_radius, 2.0
    node.tracks = [SimpleNamespace(pose=(0.5, 1.0, 0.0))]
    node.status, node.lockstep, node.failure = "completed: no reachable frontiers", True, None
    node.reachable_by_stamp = {STAMP: 0}    # the done tick's FrontierArray: nothing reachable
    node.assignments = [(STAMP, True, 0.0)]
    node.frontiers, node.coverage = History(0), History(0.0)
    node.done_wall = 0.0
    node.merger = MapMerger([f"robot_{i}" for i in range(len(grids))], 3.0, 1.0)
    node.last_grid = None
    for i, (robot_maps, robot_stamps) in enumerate(zip(grids, stamps)):
        for grid, stamp in zip(robot_maps, robot_stamps):
            _feed(node, i, grid, stamp, wall=0.0)
    return node


def _feed(node: RecorderNode, i: int, grid: np.ndarray, stamp: int, wall: float) -> None:
    """robot_i's map, as on_robot_map takes it (record_coverage: coverage stamp, last merge)."""
    _record(node, node.merger.feed(f"robot_{i}", grid, stamp, None, wall))


def _record(node: RecorderNode, merges) -> None:
    for s, merged in merges:
        node.coverage.add(s, 0.0)
        node.last_grid = merged


def test_a_frontier_behind_a_door_narrower_than_the_robot_does_not_refuse_a_done():
    node = _recorder([[_room(gap_cells=2)]], [[STAMP]])    # 0.1 m door, robot 0.36 m wide
    assert node.done_contradicted(STAMP) is None
    assert node.completion_stamp(wall=0.1) == STAMP and node.failure is None
    # the footprint-free wavefront (the check before) reaches it through the door: refused
    assert "1 frontier(s) reachable" in _recorder([[_room(2)]], [[STAMP]], 0.0).done_contradicted(STAMP)


def test_a_done_with_a_frontier_the_robot_reaches_is_refused():
    node = _recorder([[_room(gap_cells=12)]], [[STAMP]])   # 0.6 m door: the robot passes
    assert node.completion_stamp(wall=0.1) is None
    assert "not confirmed by the recorded data: 1 frontier(s) reachable" in node.failure
    assert node.done_wall is None


def test_the_check_waits_for_the_done_ticks_map_of_a_late_robot():
    closed = _room(gap_cells=12)
    closed[1:-1, 31:80] = 100      # robot_1's scans of the done tick closed the frontier
    open_ = _room(gap_cells=12)
    node = _recorder([[open_], [open_]], [[STAMP], [STAMP - 2 * SEC]])
    # robot_1's map of the tick is late: the merger merged without it after 1 wall s, and the
    # check waits past the old 10 s grace instead of refusing on robot_1's older map
    _record(node, node.merger.due(5.0))
    assert node.coverage.stamps[-1] == STAMP
    for wall in (0.5, 5.0, 30.0):
        assert node.completion_stamp(wall) is None and node.failure is None
        assert node.done_wall == 0.0
    _feed(node, 1, closed, STAMP, wall=31.0)
    assert node.completion_stamp(wall=31.0) == STAMP and node.failure is None


def test_a_gone_robot_is_not_waited_for():
    open_ = _room(gap_cells=12)
    # robot_1 sent nothing for 10 s of sim time before the tick (killed): not waited for, and
    # the tick's merge, with its last map, shows the frontier the allocator missed: refused
    node = _recorder([[open_], [open_]], [[STAMP], [STAMP - 10 * SEC]])
    assert node.completion_stamp(wall=1.5) is None
    assert "not confirmed" in node.failure


def test_the_summary_says_whether_the_declared_end_is_true_of_the_world():
    node = RecorderNode.__new__(RecorderNode)
    node.false_done_share = 0.9
    summary = {"outcome": "completed", "completed": True, "final_coverage": 0.734,
               "achievable_coverage": 1.0}         # slam_toolbox's office run, issue 21
    assert node.ground_truth_verdict(summary) == {"false_done": True, "false_done_share": 0.9}
    summary["final_coverage"] = 0.999
    assert node.ground_truth_verdict(summary)["false_done"] is False
    # of the achievable coverage: 0.85 where the sensor can see 0.88 of the cells is a true done
    assert node.ground_truth_verdict(dict(summary, final_coverage=0.85,
                                          achievable_coverage=0.88))["false_done"] is False
    node.false_done_share = 0.7         # the parameter decides
    assert node.ground_truth_verdict(dict(summary, final_coverage=0.734))["false_done"] is False
    # an end that declares no done is never a false done
    assert node.ground_truth_verdict({"outcome": "max_time", "completed": False,
                                      "final_coverage": 0.2, "achievable_coverage": 1.0}
                                     )["false_done"] is False


def test_the_recorders_default_share_is_the_evaluations():
    config = Path(__file__).resolve().parents[2] / "config" / "recorder.yaml"
    assert yaml.safe_load(config.read_text())["false_done_share"] == FALSE_DONE_SHARE
