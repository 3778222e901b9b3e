"""The robot filter (fidelity=stage, ``filter_teammates``): a beam returned by a live teammate's
disc is mapped free up to the teammate and leaves no hit, so a teammate seen in a junction nobody
looks at again cannot shut it for good (docs/mapping.md: The robot filter)."""
import math

import numpy as np
import pytest

from coexplore.sim import SimParams
from coexplore.sim.navigation import GoalStatus
from coexplore.sim.simulator import Simulator

from sim_fixtures import make_world

#: Corridors 0.7 m wide: one robot's disc (0.36 m) mapped at the junction's centre shuts it.
HALF = 0.35


def _plus_junction():
    """An 8 x 8 m block of rock with a plus of 0.7 m corridors crossing at (4, 4), arms 3.5 m."""
    g = np.full((160, 160), 100, dtype=np.int8)
    lo, hi = int(round((4.0 - HALF) / 0.05)), int(round((4.0 + HALF) / 0.05))
    g[lo:hi, 10:150] = 0          # west-east, x 0.5 .. 7.5
    g[10:150, lo:hi] = 0          # south-north
    return make_world(g)


def _junction_run(filter_teammates: bool):
    """Robot 1 stands in the junction while robot 0 (west arm) and robot 2 (east arm, facing it)
    map it; robot 2 dies there, so nobody looks at the junction from the east again; robot 1
    drives off north; then robot 0 is sent past the junction. Returns the simulator after at
    most 40 s of that goal."""
    world = _plus_junction()
    starts = [(1.0, 4.0, 0.0), (4.0, 4.0, math.pi / 2), (6.8, 4.0, math.pi)]
    sim = Simulator(world, starts, SimParams(fidelity="stage", filter_teammates=filter_teammates))
    sim.kill(2)                                   # its map (its first scan) stays in the team map
    sim.set_cmd_vel(1, (0.45, 0.0, 0.0))          # north, out of the junction
    sim.step(5.0)
    sim.set_cmd_vel(1, None)
    assert sim.pose(1)[1] > 6.0
    sim.send_goal(0, 5.5, 4.0)
    for _ in range(400):
        sim.step()
        if sim.goal_status(0) != GoalStatus.ACTIVE:
            break
    return sim


def _junction_cells(sim):
    """The team map's cells within robot 1's start disc (plus a cell)."""
    rows, cols = np.mgrid[0:160, 0:160]
    return np.hypot((cols + 0.5) * 0.05 - 4.0, (rows + 0.5) * 0.05 - 4.0) <= 0.18 + 0.05


def test_a_teammate_mapped_in_a_junction_nobody_sees_again_shuts_it_without_the_filter():
    sim = _junction_run(filter_teammates=False)
    # robot 2's map holds robot 1's disc where it stood, and occupied wins in the merge
    assert (sim.robot_map(2)[_junction_cells(sim)] == 100).sum() >= 4
    assert (sim.merged_map[_junction_cells(sim)] == 100).any()
    assert sim.goal_status(0) == GoalStatus.ABORTED
    assert "no path" in sim.robots[0].navigator.abort_reason
    assert sim.pose(0)[0] < 3.7                   # it never got through


def test_with_the_robot_filter_the_junction_stays_open():
    sim = _junction_run(filter_teammates=True)
    assert not (sim.merged_map[_junction_cells(sim)] == 100).any()
    for i in range(3):                            # robot 1 is in no robot's map
        assert not (sim.robot_map(i)[_junction_cells(sim)] == 100).any()
    assert sim.goal_status(0) == GoalStatus.SUCCEEDED
    assert math.hypot(sim.pose(0)[0] - 5.5, sim.pose(0)[1] - 4.0) <= sim.params.goal_tolerance


def test_under_ideal_the_filter_has_nothing_to_filter():
    # ideal robots are invisible to each other's lidar: filter_teammates changes nothing
    world = _plus_junction()
    starts = [(1.0, 4.0, 0.0), (4.0, 4.0, math.pi / 2), (6.8, 4.0, math.pi)]
    maps = []
    for flag in (False, True):
        sim = Simulator(world, starts, SimParams(fidelity="ideal", filter_teammates=flag))
        sim.send_goal(0, 5.5, 4.0)
        sim.step(10.0)
        assert sim.robots[0].last_unmapped is None
        maps.append(sim.merged_map.copy())
    np.testing.assert_array_equal(maps[0], maps[1])


@pytest.mark.parametrize("map_mode", ["per_robot", "shared"])
def test_teammates_never_enter_any_map_in_random_meetings(map_mode):
    # Four robots criss-crossing the junction: no live robot's disc is ever mapped, so every
    # occupied team-map cell is a wall of the world (or lies under a dead robot: none here).
    world = _plus_junction()
    starts = [(1.0, 4.0, 0.0), (7.0, 4.0, math.pi), (4.0, 1.0, math.pi / 2),
              (4.0, 7.0, -math.pi / 2)]
    # (no range noise: every mapped hit then lies in a wall cell)
    sim = Simulator(world, starts, SimParams(fidelity="stage", map_mode=map_mode))
    goals = [(7.0, 4.0), (1.0, 4.0), (4.0, 7.0), (4.0, 1.0)]
    for i, (x, y) in enumerate(goals):
        sim.send_goal(i, x, y)
    walls = world.grid >= 65
    filtered = 0
    for _ in range(300):
        sim.step()
        assert not (sim.merged_map == 100)[~walls].any()
        filtered += sum(int(np.count_nonzero(r.last_unmapped)) for r in sim.robots
                        if r.last_unmapped is not None)
    assert filtered > 100          # they did see each other


#: The stage paper sweep's parameters (bench/paper.yaml).
PAPER = dict(fidelity="stage", max_time=1200.0, range_noise=0.01, start_jitter=0.3,
             start_yaw_jitter=0.5)


@pytest.mark.parametrize("filter_teammates", [False, True])
def test_paper_runs_that_stale_marks_spoiled(filter_teammates):
    """Two runs of the stage paper sweep (engine 6174ab7, without the filter): open with 5 robots,
    where a robot boxed in at the start by its neighbours' marks never moved, and the office run
    that ended "completed" at 90.7 % with two rooms behind a doorway shut by a teammate's mark."""
    from coexplore.sim.engine import Episode
    open_run = Episode("open", "coexplore", 5, 3, filter_teammates=filter_teammates,
                       **PAPER).run().summary()
    office = Episode("office", "co122_repo", 5, 13, filter_teammates=filter_teammates,
                     **PAPER).run().summary()
    if filter_teammates:
        assert min(open_run["distance_per_robot"]) > 5.0, open_run["distance_per_robot"]
        assert office["outcome"] == "completed" and office["final_coverage"] > 0.999, office
    else:   # what the sweep recorded
        assert min(open_run["distance_per_robot"]) < 1.0, open_run["distance_per_robot"]
        assert office["outcome"] == "completed" and office["final_coverage"] < 0.91, office
