"""Mapping with known poses and the merged team map."""
import math

import numpy as np
import pytest

from coexplore import _core
from coexplore.sim import Episode, SimParams, Simulator
from coexplore.sim.mapping import TeamMap
from sim_fixtures import RES, make_world, room


def test_one_beam_marks_exactly_the_crossed_cells():
    # 8 x 8 cells, a wall in column 6. A beam from (x, y) = (1.5, 1.2) cells with slope 0.5,
    # y = 1.2 + 0.5 (x - 1.5), crosses, as (row, col): (1,1) to x=2, (1,2) to x=3, (1,3) to
    # x=3.1 (y=2), (2,3) to x=4, (2,4) to x=5, (2,5) to x=5.1 (y=3), (3,5) to x=6, where it
    # hits the wall cell (3,6).
    world = np.zeros((8, 8), dtype=np.int8)
    world[:, 6] = 100
    angle = math.atan2(0.5, 1.0)
    caster = _core.RayCaster(world, RES, beam_count=1, fov=0.0)
    x, y = 1.5 * RES, 1.2 * RES
    ranges = caster.scan(x, y, angle)
    assert ranges[0] == pytest.approx(math.hypot(4.5, 2.25) * RES, abs=1e-12)
    grid = np.full((8, 8), -1, dtype=np.int8)
    integrator = _core.ScanIntegrator(RES, beam_count=1, fov=0.0)
    changed = integrator.integrate(grid, x, y, angle, ranges)
    expected = np.full((8, 8), -1, dtype=np.int8)
    for cell in [(1, 1), (1, 2), (1, 3), (2, 3), (2, 4), (2, 5), (3, 5)]:
        expected[cell] = 0
    expected[3, 6] = 100
    np.testing.assert_array_equal(grid, expected)
    assert changed == 8


def test_max_range_beam_marks_free_only():
    integrator = _core.ScanIntegrator(RES, beam_count=1, fov=0.0, range_max=0.5)
    grid = np.full((3, 30), -1, dtype=np.int8)
    integrator.integrate(grid, 0.5 * RES, 1.5 * RES, 0.0, np.array([0.5]))
    assert (grid[1, :11] == 0).all() and (grid[1, 11:] == -1).all()   # entered before 0.5 m
    assert (grid == 100).sum() == 0


def _run(map_mode, **params):
    world = make_world(room(120, 160), starts=[(1.0, 1.0, 0.0), (6.5, 4.5, 3.0)])
    sim = Simulator(world, world.starts, SimParams(map_mode=map_mode, **params))
    sim.send_goal(0, 7.0, 5.0)
    sim.send_goal(1, 1.0, 1.0)
    for _ in range(150):
        sim.step()
    return world, sim


@pytest.mark.parametrize("fidelity", ["ideal", "stage"])
def test_team_map_is_the_cellwise_max_of_robot_maps(fidelity):
    world, per_robot = _run("per_robot", fidelity=fidelity)
    maps = [per_robot.robot_map(i) for i in range(2)]
    np.testing.assert_array_equal(per_robot.merged_map, np.maximum(maps[0], maps[1]))
    assert not np.array_equal(maps[0], maps[1])


def test_monotone_team_map_matches_shared_mode():
    # Under ideal fidelity only: with log-odds maps shared mode fuses the evidence instead
    # (test_sim_mapping_log_odds.py)
    world, per_robot = _run("per_robot", fidelity="ideal")
    _, shared = _run("shared", fidelity="ideal")
    np.testing.assert_array_equal(shared.merged_map, per_robot.merged_map)
    with pytest.raises(ValueError, match="per-robot"):
        shared.robot_map(0)


def test_maps_never_contradict_the_ground_truth_without_noise():
    world, sim = _run("per_robot", scan_integration="every_scan")
    free = (world.grid >= 0) & (world.grid < 65)
    merged = sim.merged_map
    assert (merged >= 0).sum() > 0.3 * merged.size
    assert not ((merged == 0) & ~free).any()
    assert not ((merged == 100) & free).any()


def test_robot_footprint_is_free_in_its_map():
    world = make_world(room(60, 60), starts=[(1.5, 1.5, 0.0)])
    sim = Simulator(world, world.starts, SimParams(lidar_fov=math.radians(90)))
    grid = sim.robot_map(0)
    rows, cols = np.mgrid[0:60, 0:60]
    inside = np.hypot((cols + 0.5) * RES - 1.5, (rows + 0.5) * RES - 1.5) <= 0.18
    assert (grid[inside] == 0).all()   # also behind the robot, which the 90 degree lidar misses


def test_travel_policy_integrates_less_than_every_scan():
    _, travel = _run("per_robot")
    _, every = _run("per_robot", scan_integration="every_scan")
    n_travel = sum(r.scans_integrated for r in travel.robots)
    n_every = sum(r.scans_integrated for r in every.robots)
    assert n_every == 2 * 151
    assert n_travel < n_every / 4


def test_inflation_layer_follows_the_team_map():
    world, sim = _run("per_robot")
    layer = _core.InflationLayer(*world.grid.shape, 0.18 / RES, sim.params.inflation_radius / RES)
    layer.rebuild(sim.merged_map)
    np.testing.assert_array_equal(layer.levels, sim.team_map.inflation.levels)


def test_episode_per_robot_and_shared_map_modes_agree_with_monotone_maps():
    a = Episode("office", "coexplore", 2, 0, max_time=40.0, fidelity="ideal").run().summary()
    b = Episode("office", "coexplore", 2, 0, max_time=40.0, map_mode="shared",
                fidelity="ideal").run().summary()
    for key in ("t_90", "final_coverage", "distance_per_robot", "sim_time", "goals_sent"):
        assert a[key] == b[key], key


def test_team_map_shape_and_versions():
    tm = TeamMap((10, 12), RES, 2, SimParams())
    assert tm.merged.shape == (10, 12) and tm.version == 0
    ranges = np.full(683, 10.6)
    tm.integrate(1, 0.3, 0.25, 0.0, ranges)
    assert tm.version == 1 and tm.robot_versions == [0, 1]


@pytest.mark.parametrize("origin", [(-3.0, 2.0, 0.0), (1.0, -4.0, math.pi / 2), (0.5, 0.5, -0.7)])
def test_map_origin_offset_and_rotation(origin):
    # The same room placed with another map_server origin: scans from the same pose relative to
    # the grid are identical, and goals given in the map frame are reached.
    grid = room(60, 80)
    grid[20:40, 30:34] = 100
    local = (1.0, 1.2, 0.3)            # pose in the grid's own frame

    def to_map(x, y, yaw=0.0):
        c, s = math.cos(origin[2]), math.sin(origin[2])
        return origin[0] + c * x - s * y, origin[1] + s * x + c * y, yaw + origin[2]

    plain = Simulator(make_world(grid, starts=[local]), [local])
    placed_world = make_world(grid, origin=origin)
    start = to_map(*local[:2], local[2])
    placed = Simulator(placed_world, [start])
    np.testing.assert_allclose(plain.scan(0), placed.scan(0), atol=1e-9)   # frame round-off only
    assert np.count_nonzero(plain.merged_map != placed.merged_map) <= 3
    x, y, yaw = placed.pose(0)
    assert (x, y) == pytest.approx(start[:2]) and math.cos(yaw - start[2]) == pytest.approx(1.0)
    gx, gy, _ = to_map(3.0, 2.2)
    placed.send_goal(0, gx, gy)
    for _ in range(400):
        placed.step()
    assert placed.goal_status(0).value == "SUCCEEDED"
    px, py, _ = placed.pose(0)
    assert math.hypot(px - gx, py - gy) <= 0.3 + 1e-9
    row, col = placed_world.cell_of(px, py)
    assert placed.robot_cell(0) == (row, col)


def test_count_known_matches_numpy_on_random_grids():
    """``_core.count_known`` (coverage counting without temporaries) against numpy, and
    ``known_count`` / ``TeamMap.known_count`` taking the same numbers on every input kind."""
    from coexplore import _core
    from coexplore.sim.mapping import known_count
    rng = np.random.default_rng(3)
    for trial in range(40):
        h, w = int(rng.integers(1, 70)), int(rng.integers(1, 70))
        grid = rng.choice(np.array([-1, 0, 37, 100, -128, 127], dtype=np.int8), size=(h, w))
        mask = rng.random((h, w)) < rng.random()
        assert _core.count_known(grid) == int(np.count_nonzero(grid >= 0))
        assert _core.count_known(grid, mask) == int(np.count_nonzero((grid >= 0) & mask))
        assert _core.count_known(mask) == int(np.count_nonzero(mask))
        assert _core.count_known(mask, ~mask) == 0
        expected = int(np.count_nonzero((grid >= 0) & mask))
        assert known_count(grid, mask) == expected
        assert known_count(grid[:, ::-1], mask[:, ::-1]) == expected      # numpy fallback
    # grids beyond one 65535-cell summing block, all known / all masked in (the partial sums'
    # largest values) and random
    for h, w in ((256, 256), (255, 257), (700, 301)):
        full = np.zeros((h, w), np.int8)
        ones = np.ones((h, w), bool)
        assert _core.count_known(full) == _core.count_known(full, ones) == _core.count_known(ones) == h * w
        grid = rng.choice(np.array([-1, 0, 100], dtype=np.int8), size=(h, w))
        mask = rng.random((h, w)) < 0.6
        assert _core.count_known(grid, mask) == int(np.count_nonzero((grid >= 0) & mask))
        assert _core.count_known(mask) == int(np.count_nonzero(mask))
    with pytest.raises(ValueError, match="mask"):
        _core.count_known(np.zeros((3, 3), np.int8), np.zeros((3, 4), bool))
    with pytest.raises(ValueError, match="values"):
        _core.count_known(np.zeros((3, 3), np.int16))
