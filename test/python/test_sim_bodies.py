"""Robots are solid discs under fidelity=stage (issue 10, item 2): no two discs ever overlap and no
disc overlaps a wall, in random episodes with many robots in narrow worlds; a killed robot stays
as an obstacle; the proximity statistics. Under fidelity=ideal robots pass through each other."""
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from coexplore import _core
from coexplore.sim import SimParams
from coexplore.sim.simulator import PROXIMITY_DISTANCE, Simulator

from sim_fixtures import RES, disc_clear, make_world, room

RADIUS = SimParams().robot_radius
#: Few beams: these tests are about bodies, not the lidar, and must stay fast.
FAST = dict(lidar_beams=31, scan_integration="travel")


def _params(fidelity="stage", **more):
    return SimParams.from_overrides({**FAST, "fidelity": fidelity, **more})


def _narrow_world(rng: np.random.Generator):
    """A 4 x 3 m room cut by walls into 0.6-1 m corridors with random gaps (narrow: robots meet)."""
    g = room(60, 80, wall=2)
    for col in (20, 40, 60):
        g[:, col:col + 2] = 100
        for _ in range(2):
            r = int(rng.integers(4, 50))
            g[r:r + int(rng.integers(10, 18)), col:col + 2] = 0
    for _ in range(int(rng.integers(0, 6))):
        r, c = int(rng.integers(4, 54)), int(rng.integers(4, 74))
        g[r:r + 3, c:c + 3] = 100
    return make_world(g)


def _random_starts(world, rng, n):
    """n map-frame poses whose discs are clear of walls and of each other (rejection sampling)."""
    checker = _core.FootprintChecker(world.grid, RES)
    starts = []
    h, w = world.grid.shape
    for _ in range(5000):
        x, y = rng.uniform(0, w * RES), rng.uniform(0, h * RES)
        if checker.collides(x, y, RADIUS + 0.01):
            continue
        if all(math.hypot(x - sx, y - sy) >= 2 * RADIUS + 0.01 for sx, sy, _ in starts):
            starts.append((x, y, rng.uniform(-math.pi, math.pi)))
            if len(starts) == n:
                return starts
    pytest.skip("no room for the robots")


def _assert_bodies_clear(sim: Simulator, grid: np.ndarray) -> None:
    pts = [(r.x, r.y) for r in sim.robots]
    for i, (x, y) in enumerate(pts):
        assert disc_clear(grid, x, y, RADIUS), f"robot {i} overlaps a wall at ({x}, {y})"
        for j in range(i):
            d = math.hypot(x - pts[j][0], y - pts[j][1])
            assert d >= 2 * RADIUS - 1e-9, f"robots {j} and {i} overlap: centres {d} m apart"


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 2**31 - 1), n=st.integers(6, 14))
def test_discs_never_overlap_each_other_or_walls(seed, n):
    rng = np.random.default_rng(seed)
    world = _narrow_world(rng)
    starts = _random_starts(world, rng, n)
    sim = Simulator(world, starts, _params(), noise_seed=seed)
    h, w = world.grid.shape
    centre = (w * RES / 2, h * RES / 2)
    victim, kill_at = int(rng.integers(0, n)), int(rng.integers(5, 60))
    for k in range(120):
        if k % 10 == 0:   # new commands: most robots rush the centre, some wander, some navigate
            for i in range(n):
                mode = rng.uniform()
                if mode < 0.5:
                    sim.set_cmd_vel(i, None)
                    r = sim.robots[i]
                    dx, dy = centre[0] - r.x, centre[1] - r.y
                    c, s = math.cos(r.yaw), math.sin(r.yaw)
                    sim.set_cmd_vel(i, (c * dx + s * dy, -s * dx + c * dy, 0.0))
                elif mode < 0.8:
                    sim.set_cmd_vel(i, tuple(rng.uniform(-0.5, 0.5, size=3)))
                else:
                    sim.set_cmd_vel(i, None)
                    sim.send_goal(i, *rng.uniform((0.2, 0.2), (w * RES - 0.2, h * RES - 0.2)))
        if k == kill_at:
            sim.kill(victim)
            dead_at = (sim.robots[victim].x, sim.robots[victim].y)
        sim.step()
        _assert_bodies_clear(sim, world.grid)
        if k >= kill_at:
            assert (sim.robots[victim].x, sim.robots[victim].y) == dead_at
    stats = sim.stats
    assert 0.0 <= stats["proximity_fraction"] <= 1.0
    assert stats["robot_steps"] == n * kill_at + (n - 1) * (120 - kill_at)


def _two_robots(fidelity, gap, offset=0.0, **params):
    """Robot 0 at (1, 1.5) facing +x, robot 1 ``gap`` m further along x and ``offset`` m along y,
    in a 4 x 3 m room."""
    world = make_world(room(60, 80))
    starts = [(1.0, 1.5, 0.0), (1.0 + gap, 1.5 + offset, 0.0)]
    return Simulator(world, starts, _params(fidelity, **params)), world


def _drive(sim, world, steps):
    """Steps ``sim``, checking the invariant; returns the least distance between robots 0 and 1."""
    least = math.inf
    for _ in range(steps):
        sim.step()
        _assert_bodies_clear(sim, world.grid)
        least = min(least, math.hypot(sim.robots[0].x - sim.robots[1].x,
                                      sim.robots[0].y - sim.robots[1].y))
    return least


def test_a_robot_driving_off_centre_into_another_slides_round_it():
    sim, world = _two_robots("stage", 1.0, offset=0.15)
    sim.set_cmd_vel(0, (0.4, 0.0, 0.0))        # at robot 1 (it stands still), 0.15 m off centre
    assert _drive(sim, world, 150) < 2 * RADIUS + 0.05     # it did touch robot 1 ...
    assert (sim.robots[1].x, sim.robots[1].y) == pytest.approx((2.0, 1.65))
    assert sim.robots[0].x > 2.0               # ... and slid round it as round a wall
    assert sim.stats["robot_blocks"] == 1      # one block event (a run of blocked steps)


def test_a_robot_driving_dead_centre_into_another_stops_at_contact():
    sim, world = _two_robots("stage", 1.0)
    sim.set_cmd_vel(0, (0.4, 0.0, 0.0))
    assert _drive(sim, world, 100) == pytest.approx(2 * RADIUS, abs=0.02)
    assert sim.robots[0].x < 2.0 - 2 * RADIUS + 0.02
    assert sim.robots[0].blocked and sim.robots[0].robot_blocked
    assert sim.stats["robot_blocks"] == 1


def test_head_on_robots_block_each_other_and_count_blocks():
    sim, world = _two_robots("stage", 1.0)
    sim.set_cmd_vel(0, (0.4, 0.0, 0.0))
    sim.set_cmd_vel(1, (-0.4, 0.0, 0.0))       # robot 1 drives -x
    _drive(sim, world, 30)
    assert sim.stats["robot_blocks"] >= 1
    assert sim.robots[0].x < sim.robots[1].x   # they never passed through each other


def test_ideal_robots_are_ghosts():
    sim, _ = _two_robots("ideal", 1.0)
    sim.set_cmd_vel(0, (0.4, 0.0, 0.0))
    for _ in range(60):
        sim.step()
    assert sim.robots[0].x == pytest.approx(1.0 + 0.4 * 6.0)   # straight through robot 1
    assert sim.robots[0].y == pytest.approx(1.5)
    assert sim.stats["robot_blocks"] == 0


def test_a_killed_robot_stays_an_obstacle():
    sim, world = _two_robots("stage", 1.0)
    sim.kill(1)
    sim.set_cmd_vel(0, (0.4, 0.0, 0.0))
    _drive(sim, world, 40)
    assert (sim.robots[1].x, sim.robots[1].y) == pytest.approx((2.0, 1.5))
    assert sim.stats["robot_blocks"] >= 1


def test_overlapping_starts_are_rejected_in_stage_only():
    with pytest.raises(ValueError, match=r"starts\[1\].*overlaps robot 0"):
        _two_robots("stage", 0.3)
    _two_robots("ideal", 0.3)                   # ghosts may start on top of each other


@pytest.mark.parametrize("fidelity", ["stage", "ideal"])
def test_proximity_fraction_counts_live_robot_steps_near_a_teammate(fidelity):
    world = make_world(room(60, 120))
    near = PROXIMITY_DISTANCE - 0.1
    starts = [(1.0, 1.5, 0.0), (1.0 + near, 1.5, 0.0), (5.0, 1.5, 0.0)]
    sim = Simulator(world, starts, _params(fidelity))
    sim.step(1.0)                                # 10 steps, nobody moves
    assert sim.stats["robot_steps"] == 30 and sim.stats["near_steps"] == 20
    assert sim.stats["proximity_fraction"] == pytest.approx(2 / 3)
    sim.kill(1)                                  # a dead robot is no teammate to be near
    sim.step(1.0)
    assert sim.stats["robot_steps"] == 50 and sim.stats["near_steps"] == 20


def test_start_jitter_keeps_solid_robots_apart():
    from coexplore.sim.preparation import start_poses
    world = make_world(room(60, 120))
    base = [(1.0 + 0.4 * i, 1.5, 0.0) for i in range(6)]   # 0.04 m gaps between the discs
    params = _params(start_jitter=0.3)
    for seed in range(10):
        poses = start_poses(world, 6, seed, params, base)
        Simulator(world, poses, params)                      # raises if two discs overlap
        assert poses != base


@pytest.mark.parametrize("fidelity", ["stage", "ideal"])
def test_teammates_appear_in_each_others_lidar_in_stage_only(fidelity):
    sim, _ = _two_robots(fidelity, 1.0)
    centre = FAST["lidar_beams"] // 2                   # the beam straight ahead
    ahead = sim.scan(0)[centre]
    behind = sim.scan(1)[0], sim.scan(1)[-1]            # robot 1 faces away from robot 0
    if fidelity == "stage":
        assert ahead == pytest.approx(1.0 - RADIUS, abs=1e-9)   # robot 1's disc, exactly
    else:
        assert ahead == pytest.approx(3.9 - 1.0, abs=1e-9)      # the room's wall at x = 3.9 m
    assert min(behind) > 0.5                            # its own lidar does not see robot 0 there
    sim.kill(1)                                         # a dead robot is still seen
    sim.step()
    assert (sim.scan(0)[centre] == pytest.approx(1.0 - RADIUS, abs=1e-9)) == (fidelity == "stage")


def test_a_teammate_seen_is_mapped_then_cleared_once_it_has_gone():
    # without the robot filter (filter_teammates false) a teammate is mapped like any obstacle
    sim, _ = _two_robots("stage", 1.0, scan_integration="every_scan", filter_teammates=False)
    cell = sim.frame.cell(2.0 - RADIUS + 0.01, 1.5)    # where robot 0's beam hits robot 1
    sim.step(0.5)
    assert sim.robot_map(0)[cell] == 100
    sim.set_cmd_vel(1, (0.0, 0.4, 0.0))                 # robot 1 drives out of the beam
    sim.step(3.0)
    assert sim.robot_map(0)[cell] == 0                  # the log-odds map cleared it


def test_the_robot_filter_keeps_live_teammates_out_of_the_maps_but_not_the_dead():
    sim, _ = _two_robots("stage", 1.0, scan_integration="every_scan")
    hit = sim.frame.cell(2.0 - RADIUS + 0.01, 1.5)     # where robot 0's beam hits robot 1
    before = sim.frame.cell(2.0 - RADIUS - 0.04, 1.5)  # on that beam, just before the disc
    behind = sim.frame.cell(2.5, 1.5)                   # in robot 1's shadow
    centre = FAST["lidar_beams"] // 2
    sim.step(0.5)
    assert sim.scan(0)[centre] == pytest.approx(1.0 - RADIUS, abs=1e-9)   # the lidar sees it
    assert sim.robots[0].last_unmapped[centre]
    own = sim.robot_map(0)
    assert own[hit] == -1 and own[before] == 0 and own[behind] == -1  # free up to it, no hit
    assert not (sim.merged_map == 100)[25:35, 34:44].any()          # nowhere near robot 1
    sim.kill(1)                                 # a dead robot is mapped, as a wall would be
    sim.step(0.5)
    assert sim.robot_map(0)[hit] == 100
    assert not sim.robots[0].last_unmapped[centre]
