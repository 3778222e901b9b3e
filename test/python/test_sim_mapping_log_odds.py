"""Probabilistic mapping (fidelity ``stage``): TeamMap's log-odds robot maps, incremental team
map, clearable inflation layer and ever-known coverage against numpy references on random
injected scans; a teammate standing in view and then leaving is erased from the others' maps."""
import math

import numpy as np
import pytest

from coexplore import _core
from coexplore.sim import SimParams, Simulator
from coexplore.sim.mapping import TeamMap, classify
from sim_fixtures import RES, make_world, room

SHAPE = (40, 56)
BEAMS = 120


def _params(**more):
    return SimParams(fidelity="stage", lidar_beams=BEAMS, lidar_fov=2 * math.pi,
                     lidar_range_max=2.0, **more)


def _random_scan(rng, p):
    r = rng.uniform(p.lidar_range_min, p.lidar_range_max * 0.999, BEAMS)
    r[rng.uniform(size=BEAMS) < 0.25] = p.lidar_range_max      # no return
    r[rng.uniform(size=BEAMS) < 0.05] = np.nan                 # invalid
    return r


def _reference_update(log_odds, monotone, model, pose, ranges, radius):
    """The per-scan hit / miss sets from the monotone integrator on an all-unknown scratch grid
    (a hit wins over a miss), plain integer log-odds arithmetic, then the footprint."""
    scratch = np.full(SHAPE, -1, np.int8)
    monotone.integrate(scratch, *pose, ranges)
    delta = np.where(scratch == 100, model.hit, np.where(scratch == 0, model.miss, 0))
    out = np.clip(log_odds.astype(np.int32) + delta, model.min, model.max)
    disc = np.full(SHAPE, -1, np.int8)
    monotone.mark_disc_free(disc, pose[0], pose[1], radius)
    out[disc == 0] = model.min
    return out.astype(np.int16)


@pytest.mark.parametrize("map_mode", ["per_robot", "shared"])
def test_team_map_matches_the_references_on_random_scans(map_mode):
    rng = np.random.default_rng(5)
    p = _params(map_mode=map_mode, map_log_odds_max=1.2, map_log_odds_min=-0.9,
                map_free_threshold=-0.5, map_occupied_threshold=0.6, map_log_odds_hit=0.7,
                map_log_odds_miss=-0.3)
    n = 3
    tm = TeamMap(SHAPE, RES, n, p)
    monotone = _core.ScanIntegrator(RES, beam_count=BEAMS, fov=2 * math.pi, range_max=2.0)
    ref = [np.zeros(SHAPE, np.int16) for _ in range(n if map_mode == "per_robot" else 1)]
    ever = np.zeros(SHAPE, bool)
    mask = rng.uniform(size=SHAPE) < 0.7
    cleared = unknown_again = gap = 0
    for k in range(90):
        i = k % n
        pose = (rng.uniform(0, SHAPE[1] * RES), rng.uniform(0, SHAPE[0] * RES),
                rng.uniform(-math.pi, math.pi))
        ranges = _random_scan(rng, p)
        before = tm.merged.copy()
        tm.integrate(i, *pose, ranges)
        j = i if map_mode == "per_robot" else 0
        ref[j] = _reference_update(ref[j], monotone, tm.model, pose, ranges, p.robot_radius)
        np.testing.assert_array_equal(tm.log_odds_of(i), ref[j])
        if map_mode == "per_robot":
            maps = [classify(r, tm.model) for r in ref]
            for a in range(n):
                np.testing.assert_array_equal(tm.robot_map(a), maps[a])
            np.testing.assert_array_equal(tm.merged, np.maximum.reduce(maps))
        else:
            np.testing.assert_array_equal(tm.merged, classify(ref[0], tm.model))
        fresh = _core.InflationLayer(*SHAPE, p.robot_radius / RES, p.inflation_radius / RES)
        fresh.rebuild(tm.merged)
        np.testing.assert_array_equal(tm.inflation.levels, fresh.levels)
        ever |= tm.merged >= 0
        np.testing.assert_array_equal(tm.ever_known, ever)
        assert tm.known_count(mask) == int((ever & mask).sum())
        cleared += int(((before == 100) & (tm.merged < 100)).sum())
        unknown_again += int(((before >= 0) & (tm.merged < 0)).sum())
        # coverage counts cells known before that are unknown now
        gap = max(gap, tm.known_count(mask) - int(((tm.merged >= 0) & mask).sum()))
    assert cleared > 0 and unknown_again > 0 and gap > 0     # the sequence exercised clearing


def test_ideal_fidelity_keeps_monotone_maps_and_no_log_odds():
    tm = TeamMap(SHAPE, RES, 2, _params().replace(fidelity="ideal"))
    assert not tm.log_odds and tm.ever_known is None and not tm.inflation.clearable
    with pytest.raises(ValueError, match="monotone"):
        tm.log_odds_of(0)


def test_preload_sets_clamping_log_odds():
    p = _params()
    tm = TeamMap(SHAPE, RES, 2, p)
    grid = np.full(SHAPE, -1, np.int8)
    grid[5:10, 5:10] = 0
    grid[7, 7] = 100
    tm.preload(grid)
    np.testing.assert_array_equal(tm.merged, grid)
    assert tm.log_odds_of(1)[7, 7] == tm.model.max and tm.log_odds_of(0)[5, 5] == tm.model.min
    assert tm.known_count(np.ones(SHAPE, bool)) == 25
    fresh = _core.InflationLayer(*SHAPE, p.robot_radius / RES, p.inflation_radius / RES)
    fresh.rebuild(grid)
    np.testing.assert_array_equal(tm.inflation.levels, fresh.levels)


@pytest.mark.parametrize("bad", [dict(map_log_odds_hit=0.0), dict(map_log_odds_miss=0.1),
                                 dict(map_free_threshold=0.0), dict(map_occupied_threshold=-0.1),
                                 dict(map_log_odds_min=-0.05), dict(map_log_odds_max=0.05),
                                 dict(map_log_odds_max=40.0), dict(map_log_odds_hit=float("nan"))])
def test_bad_log_odds_parameters_are_rejected_by_name(bad):
    with pytest.raises(ValueError, match=next(iter(bad))):
        SimParams(**bad)


class _TeammatesInLidar:
    """Injected scans until robots appear in each other's lidar in the simulator: each scan is
    cast against the world with every *other* robot painted in as a disc of occupied cells."""

    def __init__(self, sim, grid):
        self.sim, self.grid, self.real = sim, grid, sim.caster
        self.extra = None     #: a synthetic obstacle (bool mask) the lidar sees while set

    def scan(self, x, y, yaw, *bodies):
        g = self.grid.copy()
        if self.extra is not None:
            g[self.extra] = 100
        rows, cols = np.mgrid[0:g.shape[0], 0:g.shape[1]]
        for r in self.sim.robots:
            if math.hypot(r.x - x, r.y - y) > 1e-9:
                g[np.hypot((cols + 0.5) * RES - r.x, (rows + 0.5) * RES - r.y) <= 0.18] = 100
        c = self.real
        return _core.RayCaster(g, RES, 0.0, 0.0, c.beam_count, c.fov, c.range_min,
                               c.range_max).scan(x, y, yaw)

    def __getattr__(self, name):
        return getattr(self.real, name)


def _disc_cells(x, y, radius, shape):
    rows, cols = np.mgrid[0:shape[0], 0:shape[1]]
    return np.hypot((cols + 0.5) * RES - x, (rows + 0.5) * RES - y) <= radius


@pytest.mark.parametrize("lidar", ["injected", "simulator"])
def test_a_teammate_that_stood_in_view_and_left_is_erased(lidar):
    grid = room(60, 100)                                   # 3 x 5 m
    world = make_world(grid, starts=[(0.5, 1.5, 0.0), (2.5, 1.5, 0.0)])
    # the log-odds clearing of a teammate that was mapped: without the robot filter, which
    # keeps live teammates out of the maps altogether (test_sim_bodies)
    sim = Simulator(world, world.starts, SimParams(fidelity="stage", filter_teammates=False,
                                                   scan_integration="every_scan"))
    if lidar == "injected":     # scans cast against a grid with the teammates painted in
        sim.caster = _TeammatesInLidar(sim, grid)
    else:                       # the simulator's own lidar, which intersects the robots' discs
        sim.robots_visible = True
        sim.step()              # (the first scans, in the constructor, were cast without them)
    spot = _disc_cells(2.5, 1.5, 0.25, grid.shape)
    for _ in range(20):                                    # robot 1 stands in robot 0's view
        sim.step()
    assert (sim.robot_map(0)[spot] == 100).sum() >= 4      # robot 0 mapped robot 1 as an obstacle
    assert not (sim.robot_map(1)[spot] == 100).any()       # (a robot does not map itself)
    assert (sim.merged_map[spot] == 100).sum() >= 4        # occupied over free in the merge
    assert (sim.team_map.inflation.levels[spot] == 2).any()
    sim.send_goal(1, 2.5, 2.6)                             # ... then leaves, still in view
    for _ in range(60):
        sim.step()
    assert math.hypot(sim.pose(1)[0] - 2.5, sim.pose(1)[1] - 2.6) < 0.3
    assert not (sim.robot_map(0)[spot] == 100).any()       # erased from the teammate's map
    assert not (sim.merged_map[spot] == 100).any()         # and from the team map
    assert (sim.merged_map[spot] == 0).all()
    assert not (sim.team_map.inflation.levels[spot] > 0).any()   # and from the inflation layer
    assert sim.team_map.ever_known[spot].all()             # still counts as explored
    new_spot = _disc_cells(2.5, 2.6, 0.17, grid.shape)
    assert (sim.robot_map(0)[new_spot] == 100).any()       # where it stands now it is seen


@pytest.mark.parametrize("map_mode", ["per_robot", "shared"])
def test_an_obstacle_that_went_away_is_cleared(map_mode):
    # A box in the lidar's world (not in the simulator's: nothing collides with it) for 2 s,
    # then gone: both mapping modes erase it.
    grid = room(60, 100)
    world = make_world(grid, starts=[(0.5, 1.5, 0.0), (4.5, 1.5, math.pi)])
    sim = Simulator(world, world.starts, SimParams(fidelity="stage", map_mode=map_mode,
                                                   filter_teammates=False,
                                                   scan_integration="every_scan"))
    sim.caster = _TeammatesInLidar(sim, grid)   # (the robot filter would ask the real caster)
    box = np.zeros(grid.shape, bool)
    box[25:35, 45:52] = True
    sim.caster.extra = box
    for _ in range(20):
        sim.step()
    assert (sim.merged_map[box] == 100).sum() >= 8
    sim.caster.extra = None
    for _ in range(30):
        sim.step()
    assert not (sim.merged_map[box] == 100).any()
    assert (sim.merged_map[box] == 0).all()                # both robots see through it now
    levels = _core.InflationLayer(*grid.shape, 0.18 / RES, sim.params.inflation_radius / RES)
    levels.rebuild(sim.merged_map)
    np.testing.assert_array_equal(sim.team_map.inflation.levels, levels.levels)


def test_in_shared_mode_a_robot_clears_its_own_footprint_from_the_team_map():
    # Documented consequence of one fused map: robot 1's footprint (set free whenever it
    # integrates) overrides robot 0's hits on it, so teammates do not persist where they stand.
    grid = room(60, 100)
    world = make_world(grid, starts=[(0.5, 1.5, 0.0), (2.5, 1.5, 0.0)])
    # (without the robot filter, which keeps teammates out of every map mode's maps)
    sim = Simulator(world, world.starts, SimParams(fidelity="stage", map_mode="shared",
                                                   filter_teammates=False,
                                                   scan_integration="every_scan"))
    sim.caster = _TeammatesInLidar(sim, grid)
    for _ in range(20):
        sim.step()
    assert not (sim.merged_map[_disc_cells(2.5, 1.5, 0.18, grid.shape)] == 100).any()


def test_under_ideal_fidelity_the_teammate_stays_a_ghost():
    grid = room(60, 100)
    world = make_world(grid, starts=[(0.5, 1.5, 0.0), (2.5, 1.5, 0.0)])
    sim = Simulator(world, world.starts, SimParams(fidelity="ideal",
                                                   scan_integration="every_scan"))
    sim.caster = _TeammatesInLidar(sim, grid)
    for _ in range(20):
        sim.step()
    sim.send_goal(1, 2.5, 2.6)
    for _ in range(60):
        sim.step()
    assert (sim.merged_map[_disc_cells(2.5, 1.5, 0.25, grid.shape)] == 100).sum() >= 4
