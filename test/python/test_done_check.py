"""The done check (coexplore.evaluation.done_check) without ROS: whether a claimed end of
exploration holds, from the tick's frontier data, the robots' merged map, their poses and
frontier_node's rules (issue 22: the decision recorder_node made inside the node)."""
from __future__ import annotations

import numpy as np
import pytest

from coexplore.evaluation.done_check import DoneCheckRules, DoneVerdict, check_done
from coexplore.frontiers import frontiers_with_distances, min_size_cells
from sim_fixtures import door_room, make_world

ROBOT = [(0.5, 1.0, 0.0)]
RULES = DoneCheckRules(min_frontier_size=0.3, distance_downsample=1, footprint_radius=0.18,
                       view_distance=2.0)
WORLD = make_world(door_room(2))     # geometry and cell_of only (resolution 0.05, origin 0)


def verdict(grid, poses=ROBOT, rules=RULES, tick_reachable=0,
            status="completed: no reachable frontiers") -> DoneVerdict:
    return check_done(tick_reachable, status, grid, poses, WORLD, rules)


def test_a_frontier_behind_a_door_narrower_than_the_robot_confirms_the_done():
    v = verdict(door_room(gap_cells=2))          # a 0.1 m door, the robot is 0.36 m wide
    assert v.confirmed and v.checked
    # the footprint-free wavefront (v1's rule) reaches it through the door: refused
    v1 = verdict(door_room(gap_cells=2), rules=DoneCheckRules(0.3, 1, 0.0, 2.0))
    assert not v1.confirmed and v1.reason.startswith("1 frontier(s) reachable")


def test_a_frontier_the_robot_reaches_refuses_the_done_with_the_reason():
    v = verdict(door_room(gap_cells=12))         # a 0.6 m door: the robot passes
    assert not v.confirmed and v.checked
    assert v.reason == ("1 frontier(s) reachable in the robots' merged map, none in the "
                        "coexplore/frontiers the allocator decided on")


def test_a_closed_map_confirms_the_done():
    closed = door_room(gap_cells=12)
    closed[1:-1, 31:80] = 100                    # the scans of the done tick closed the frontier
    assert verdict(closed).confirmed


def test_what_the_allocator_may_stop_with_confirms_without_looking_at_the_map():
    grid = door_room(gap_cells=12)               # a reachable frontier in the map
    blacklisted = verdict(grid, tick_reachable=2)
    assert blacklisted.confirmed and "2 reachable frontier(s)" in blacklisted.reason
    gave_up = verdict(grid, status="gave_up: no coverage gain for 300 s")
    assert gave_up.confirmed and "gave up" in gave_up.reason
    nothing = verdict(None)
    assert nothing.confirmed and "no robot map" in nothing.reason


def test_a_map_the_frontier_core_refuses_cannot_be_checked_and_the_claim_stands():
    v = verdict(door_room(gap_cells=12).astype(np.int16))
    assert v.confirmed and not v.checked and "int8" in v.reason


def test_a_robot_off_the_map_reaches_nothing():
    # as frontier_node: a robot it cannot place gets an all-inf row
    assert verdict(door_room(gap_cells=12), poses=[(50.0, 1.0, 0.0)]).confirmed
    two = [(50.0, 1.0, 0.0)] + ROBOT
    assert not verdict(door_room(gap_cells=12), poses=two).confirmed


@pytest.mark.parametrize("downsample", [2, 4, 8])
def test_distance_downsample_keeps_the_verdict(downsample):
    """Reachability is exact at any k, so the verdict is k = 1's."""
    for gap in (2, 12):
        rules = DoneCheckRules(0.3, downsample, 0.18, 2.0)
        assert verdict(door_room(gap), rules=rules).confirmed == verdict(door_room(gap)).confirmed


def test_verdict_matches_frontier_node_reachability_on_random_maps():
    """On random maps and poses the check refuses exactly when frontier_node's computation (the
    reference, called directly) finds a frontier some robot reaches."""
    rng = np.random.default_rng(7)
    refused = 0
    for _ in range(40):
        grid = door_room(int(rng.integers(1, 14)))
        grid[rng.random(grid.shape) < 0.002] = 100
        grid[:, 30] = 100
        grid[20:20 + int(rng.integers(1, 14)), 30] = 0
        poses = [(0.5 + float(rng.uniform(0, 0.8)), 1.0 + float(rng.uniform(-0.3, 0.3)), 0.0)]
        cells = np.array([WORLD.cell_of(x, y) for x, y, _ in poses], dtype=np.int64).reshape(-1, 2)
        _, d = frontiers_with_distances(grid, cells, min_size=min_size_cells(0.3, 0.05),
                                        footprint_radius=0.18 / 0.05, view_distance=2.0 / 0.05)
        reachable = int(np.count_nonzero(np.isfinite(d).any(axis=0))) if d.size else 0
        v = verdict(grid, poses=poses)
        assert v.confirmed == (reachable == 0), (reachable, v)
        refused += not v.confirmed
    assert 0 < refused < 40      # both answers occur
