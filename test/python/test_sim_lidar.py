"""Lidar ray casting through the Python bindings and the Simulator: analytic distances, walls
never crossed, LaserScan metadata, range noise keyed by seed."""
import math

import numpy as np
import pytest

from coexplore import _core
from coexplore.sim import SimParams, Simulator
from sim_fixtures import RES, analytic_room_ranges, make_world, random_boxes, room


def test_rectangular_room_matches_analytic_distances():
    grid = room(70, 90, wall=3)
    origin = (-2.0, 1.0, 0.0)
    caster = _core.RayCaster(grid, RES, origin[0], origin[1])
    x_min, x_max = origin[0] + 3 * RES, origin[0] + 87 * RES
    y_min, y_max = origin[1] + 3 * RES, origin[1] + 67 * RES
    for x, y, yaw in [(-1.1, 2.3, 0.4), (1.9, 3.9, -2.9), (0.0, 1.5, math.pi / 2)]:
        ranges = caster.scan(x, y, yaw)
        assert ranges.dtype == np.float64 and ranges.shape == (683,)
        angles = yaw + caster.angle_min + caster.angle_increment * np.arange(683)
        expected = analytic_room_ranges(x, y, angles, x_min, x_max, y_min, y_max, caster.range_max)
        np.testing.assert_allclose(ranges, expected, atol=1e-9)


def test_single_post_matches_analytic_distances():
    grid = np.zeros((200, 200), dtype=np.int8)     # no outer walls: misses are "no return"
    grid[60:70, 100:110] = 100                      # a 0.5 m post, x in [5, 5.5), y in [3, 3.5)
    caster = _core.RayCaster(grid, RES)
    x, y = 2.0, 2.2
    for angle in np.linspace(-0.3, 0.8, 200):
        d = caster.cast_beam(x, y, angle, 10.6)
        # slab intersection with the post
        dx, dy = math.cos(angle), math.sin(angle)
        t0x, t1x = sorted(((5.0 - x) / dx, (5.5 - x) / dx))
        t0y, t1y = sorted(((3.0 - y) / dy, (3.5 - y) / dy)) if abs(dy) > 1e-12 else (-np.inf, np.inf)
        lo, hi = max(t0x, t0y), min(t1x, t1y)
        expected = lo if lo <= hi and hi >= 0 else 10.6
        assert d == pytest.approx(min(expected, 10.6), abs=1e-9)


@pytest.mark.parametrize("seed", range(4))
def test_beams_never_pass_through_solid_cells(seed):
    rng = np.random.default_rng(seed)
    grid = random_boxes(rng, 160, 180, 25)
    solid = ~((grid >= 0) & (grid < 65))
    caster = _core.RayCaster(grid, RES)
    free = np.argwhere(~solid)
    for _ in range(10):
        r, c = free[rng.integers(len(free))]
        x, y = (c + rng.uniform()) * RES, (r + rng.uniform()) * RES
        yaw = rng.uniform(-math.pi, math.pi)
        ranges = caster.scan(x, y, yaw)
        angles = yaw + caster.angle_min + caster.angle_increment * np.arange(caster.beam_count)
        # Reference: dense samples along every beam up to its range stay in non-solid cells.
        t = np.arange(0.0, 1.0, 0.0005)[None, :] * (ranges[:, None] / RES - 1e-6)
        cols = np.floor(x / RES + t * np.cos(angles)[:, None]).astype(int)
        rows = np.floor(y / RES + t * np.sin(angles)[:, None]).astype(int)
        assert not solid[rows, cols].any()
        hit = ranges < caster.range_max
        tt = ranges[hit] / RES + 1e-6
        hr = np.floor(y / RES + tt * np.sin(angles[hit])).astype(int)
        hc = np.floor(x / RES + tt * np.cos(angles[hit])).astype(int)
        assert solid[hr, hc].all()


def test_scan_metadata_follows_laserscan_conventions():
    world = make_world(room(60, 60), starts=[(1.5, 1.5, 0.0)])
    sim = Simulator(world, world.starts)
    info = sim.lidar_info()
    assert info["angle_min"] == pytest.approx(-math.radians(120))
    assert info["angle_max"] == pytest.approx(math.radians(120))
    assert info["angle_increment"] == pytest.approx(math.radians(240) / 682)
    assert (info["range_min"], info["range_max"], info["scan_time"]) == (0.03, 10.6, 0.1)
    scan = sim.scan(0)
    assert scan.shape == (683,) and (scan > 0).all() and (scan <= 10.6).all()


def _noisy_scans(noise_seed, range_noise):
    world = make_world(room(80, 80), starts=[(2.0, 2.0, 0.3)])
    sim = Simulator(world, world.starts, SimParams(range_noise=range_noise), noise_seed=noise_seed,
                    always_scan=True)
    scans = [sim.scan(0).copy()]
    for _ in range(3):
        sim.step()
        scans.append(sim.scan(0).copy())
    return np.array(scans)


def test_range_noise_is_seeded_and_only_on_hits():
    clean = _noisy_scans(0, 0.0)
    a, b, c = _noisy_scans(1, 0.02), _noisy_scans(1, 0.02), _noisy_scans(2, 0.02)
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)
    assert not np.array_equal(a[0], a[1])            # each scan gets fresh noise
    error = a - clean
    assert 0.01 < error.std() < 0.03
    assert (a < 10.6).all() and (a >= 0.03).all()
