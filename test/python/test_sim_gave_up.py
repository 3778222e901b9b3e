"""Regression (found by bench/soak.py): an episode whose last frontiers lie behind a gap the
robot's footprint cannot pass ends like allocator_node's exploration_done — every frontier left
blacklisted after its goals aborted — and its summary must say so (frontiers_left, goals_aborted)
rather than look like a complete exploration. That is v1's behaviour (``V1_BEHAVIOUR``); with the
footprint-aware reachability (issue 16) no goal lies where the robot cannot go."""
from pathlib import Path

import numpy as np

from coexplore.sim import Episode
from coexplore.sim.params import V1_BEHAVIOUR
from coexplore.sim.world import World


def two_rooms_with_a_slit(slit_cells: int) -> World:
    grid = np.full((80, 140), 100, dtype=np.int8)
    grid[2:78, 2:68] = 0          # left room, 3.3 x 3.8 m
    grid[2:78, 72:138] = 0        # right room behind a 4-cell wall
    top = 40 - slit_cells // 2
    grid[top:top + slit_cells, 68:72] = 0
    return World(name=f"slit{slit_cells}", path=Path("<two rooms>"), grid=grid, resolution=0.05,
                 starts=[(1.0, 1.0, 0.0)])


def test_v1_a_slit_too_narrow_for_the_robot_ends_with_frontiers_left():
    summary = Episode(two_rooms_with_a_slit(3), "coexplore", 1, 0, max_time=300,
                      **V1_BEHAVIOUR).run().summary()
    assert summary["completed"]           # as allocator_node: no assignable frontier left
    assert summary["frontiers_left"] > 0  # ... but they were blacklisted, not explored
    assert summary["goals_aborted"] > 0
    assert summary["final_coverage"] < 0.9


def test_a_door_wide_enough_is_explored_completely():
    summary = Episode(two_rooms_with_a_slit(18), "coexplore", 1, 0, max_time=600).run().summary()
    assert summary["completed"] and summary["frontiers_left"] == 0
    assert summary["final_coverage"] >= 0.99


def test_a_slit_too_narrow_for_the_robot_is_never_a_goal():
    summary = Episode(two_rooms_with_a_slit(3), "coexplore", 1, 0, max_time=300).run().summary()
    assert summary["completed"] and summary["t_complete"] < 300
    # The frontiers seen through the slit get viewpoints in the left room: no goal aborts for
    # want of a path (v1's failure); the right room is only partly visible from where the robot
    # stops (within goal_tolerance of a viewpoint), below what is achievable.
    assert summary["goals_aborted"] == 0
    assert summary["final_coverage"] < summary["achievable_coverage"] < 0.9
