"""Issue 14: the lower bound t_lb and the full-knowledge reference t_ref (coexplore bound).

Hand-solvable worlds with their expected values, the C++ path-length and line-of-sight bounds
against simple references (a feasible grid path, the simulator's own lidar), and the property
t_lb <= t_ref and t_lb <= every run's time over a small sweep of engine runs.
"""
from __future__ import annotations

import heapq
import json
import math

import numpy as np
import pytest

from coexplore import _core
from coexplore.evaluation.bounds import (bound_at, lower_bound, lower_bound_params, robot_region,
                                         segment_clearance)
from coexplore.evaluation.bracket import cache_key, configuration_bounds, lower_bound_key
from coexplore.evaluation.reference import greedy_cover, plan_routes, route_costs
from coexplore.sim.engine import Episode
from coexplore.sim.params import V1_BEHAVIOUR, SimParams

from sim_fixtures import make_world, room

RES = 0.05


# -- references ---------------------------------------------------------------------------------

def grid_path_lengths(mask: np.ndarray, source_xy) -> np.ndarray:
    """An upper bound on the shortest curve from the source point to each cell (centre): Dijkstra
    over cell centres, 8-connected (a diagonal step's segment lies in the two squares' closure)."""
    h, w = mask.shape
    x, y = source_xy
    r0, c0 = int(math.floor(y)), int(math.floor(x))
    dist = np.full(mask.shape, np.inf)
    dist[r0, c0] = math.hypot(x - (c0 + 0.5), y - (r0 + 0.5))
    heap = [(dist[r0, c0], r0, c0)]
    while heap:
        d, r, c = heapq.heappop(heap)
        if d > dist[r, c]:
            continue
        for dr in (-1, 0, 1):
            for dc in (-1, 0, 1):
                rr, cc = r + dr, c + dc
                if (dr or dc) and 0 <= rr < h and 0 <= cc < w and mask[rr, cc]:
                    nd = d + math.hypot(dr, dc)
                    if nd < dist[rr, cc]:
                        dist[rr, cc] = nd
                        heapq.heappush(heap, (nd, rr, cc))
    return dist


def square_distance(h, w, x, y) -> np.ndarray:
    """Euclidean distance from a point to every cell's square (cell units)."""
    rows, cols = np.mgrid[0:h, 0:w]
    gx = np.maximum(0.0, np.maximum(cols - x, x - (cols + 1)))
    gy = np.maximum(0.0, np.maximum(rows - y, y - (rows + 1)))
    return np.hypot(gx, gy)


# -- the C++ path-length bound -------------------------------------------------------------------

def test_path_length_bound_is_exact_along_the_axes_and_close_elsewhere_in_free_space():
    h, w = 70, 150
    free = np.ones((h, w), dtype=bool)
    solver = _core.PathLengthBound(16)
    drive, _ = solver.compute(free, free, np.array([[0.5, 35.5]]))
    euclid = square_distance(h, w, 0.5, 35.5)
    assert np.all(drive <= euclid + 1e-9)                     # a bound
    assert drive[35, w - 1] == pytest.approx(euclid[35, w - 1])  # exact along an axis
    far = euclid > 20
    assert np.min(drive[far] / euclid[far]) > 0.9             # and tight (one cell per block)


@pytest.mark.parametrize("seed", range(4))
def test_path_length_bound_never_exceeds_a_feasible_path_on_random_grids(seed):
    rng = np.random.default_rng(seed)
    h, w = 60, 80
    robot = rng.uniform(size=(h, w)) > 0.25
    robot = np.asarray(robot)
    sight = robot | (rng.uniform(size=(h, w)) > 0.5)
    cells = np.argwhere(robot)
    r, c = cells[rng.integers(len(cells))]
    src = (c + rng.uniform(), r + rng.uniform())
    drive, seen = _core.PathLengthBound(int(rng.integers(3, 20))).compute(robot, sight,
                                                                          np.array([src]))
    upper = grid_path_lengths(robot, src)
    assert np.all(drive <= upper + 1e-9)
    assert np.array_equal(np.isfinite(drive), np.isfinite(upper))   # same reachable cells
    assert np.all(seen <= drive + 1e-9)
    assert np.all(seen <= grid_path_lengths(sight | robot, src) + 1e-9)


def test_path_length_bound_rejects_bad_sources():
    free = np.ones((10, 10), dtype=bool)
    solver = _core.PathLengthBound(4)
    with pytest.raises(ValueError, match="outside the grid"):
        solver.compute(free, free, np.array([[10.5, 2.0]]))
    blocked = free.copy()
    blocked[2, 2] = False
    with pytest.raises(ValueError, match="robot region"):
        solver.compute(blocked, free, np.array([[2.5, 2.5]]))
    with pytest.raises(ValueError, match="block_size"):
        _core.PathLengthBound(0)


# -- the C++ line-of-sight bound ----------------------------------------------------------------

@pytest.mark.parametrize("seed", range(3))
def test_minimum_in_sight_covers_everything_the_lidar_sees(seed):
    """Every cell a (360-degree) scan from p maps must count p's cell as possibly in its sight."""
    rng = np.random.default_rng(seed)
    g = room(80, 100, wall=3)
    for _ in range(12):
        hh, ww = rng.integers(3, 10, size=2)
        r, c = rng.integers(3, 80 - hh - 3), rng.integers(3, 100 - ww - 3)
        g[r:r + hh, c:c + ww] = 100
    free = g == 0
    cells = np.argwhere(free)
    range_m = 2.5
    caster = _core.RayCaster(g, RES, 0.0, 0.0, 2880, 2 * math.pi, 0.0, range_m)
    integrator = _core.ScanIntegrator(RES, 0.0, 0.0, 2880, 2 * math.pi, 0.0, range_m)
    for _ in range(3):
        r, c = cells[rng.integers(len(cells))]
        x, y = (c + rng.uniform()) * RES, (r + rng.uniform()) * RES
        seen = np.full(g.shape, -1, dtype=np.int8)
        integrator.integrate(seen, x, y, 0.0, caster.scan(x, y, 0.0))
        targets = np.flatnonzero((seen.reshape(-1) >= 0) & free.reshape(-1))
        value = np.full(g.shape, np.inf)
        value[r, c] = 0.0
        got = _core.minimum_in_sight(~free, value, targets, range_m / RES, 0.0)
        assert np.all(got == 0.0), f"{np.count_nonzero(got)} seen cells not in sight"


def test_minimum_in_sight_is_blocked_by_thick_walls():
    g = room(40, 120, wall=3)
    g[:, 58:63] = 100                                        # a 5-cell wall splits the room
    free = g == 0
    value = np.full(g.shape, np.inf)
    value[20, 20] = 1.0
    left, right = np.ravel_multi_index(([20, 20], [40, 100]), g.shape)
    got = _core.minimum_in_sight(~free, value, np.array([left, right]), 200.0)
    assert got[0] == 1.0 and np.isinf(got[1])
    # and by the range: 20 cells away on the same side, seen with range 30, not with range 5
    near = np.ravel_multi_index(([20], [40]), g.shape)
    assert _core.minimum_in_sight(~free, value, near, 30.0)[0] == 1.0
    assert np.isinf(_core.minimum_in_sight(~free, value, near, 5.0)[0])


# -- hand-solvable worlds ------------------------------------------------------------------------

def corridor(length_cells: int, width_cells: int, wall: int = 3) -> np.ndarray:
    return room(width_cells + 2 * wall, length_cells + 2 * wall, wall=wall)


def test_straight_corridor_bound_is_length_minus_range_over_speed():
    p = SimParams.from_overrides({"lidar_range_max": 4.0})
    g = corridor(400, 12)                                   # 20 m x 0.6 m of free space
    world = make_world(g)
    start = (0.3 + 3 * RES, 0.3 + 3 * RES, 0.0)             # the centre line, 0.3 m from the end
    lb = lower_bound(world, [start], p)
    # farthest cells: the far end's corners; their square starts at x = 3 + 400 cells
    dx = (3 + 400 - 1) * RES - start[0]
    dy = 6 * RES - 1 * RES                                  # to the corner cell's near edge
    expected = (math.hypot(dx, dy) - 4.0) / 0.45
    assert lb.t_lb <= expected + 1e-9
    assert lb.t_lb == pytest.approx(expected, abs=2 * RES / 0.45)   # exact to a cell
    assert (math.hypot(dx, dy) - 4.0) / 0.45 == pytest.approx((20.0 - 0.3 - 4.0) / 0.45, abs=0.2)


def test_empty_room_seen_from_the_start_has_a_zero_bound_and_a_big_one_does_not():
    small = make_world(room(66, 66, wall=3))                # 3 m room, 10.6 m lidar
    assert lower_bound(small, [(1.65, 1.65, 0.0)]).t_lb == 0.0
    p = SimParams.from_overrides({"lidar_range_max": 2.0})
    big = make_world(room(106, 206, wall=3))                # 10 m x 5 m room, start mid-left
    start = (0.5, 2.65, 0.0)
    lb = lower_bound(big, [start], p)
    # farthest: the right corners; nearest point of their square
    dx = (3 + 200 - 1) * RES - start[0]
    dy = start[1] - 4 * RES
    expected = (math.hypot(dx, dy) - 2.0) / 0.45
    assert lb.t_lb <= expected + 1e-9
    assert lb.t_lb == pytest.approx(expected, rel=0.03)


def two_rooms() -> np.ndarray:
    """Two 3 m x 3 m rooms joined by a 6 m corridor 0.6 m wide, at mid-height."""
    g = np.full((66, 260), 100, dtype=np.int8)
    g[3:63, 3:63] = 0                                       # room A
    g[27:39, 63:197] = 0                                    # corridor
    g[3:63, 197:257] = 0                                    # room B
    return g


def test_two_rooms_bound_needs_the_corridor_and_sight_into_room_b():
    p = SimParams.from_overrides({"lidar_range_max": 3.0})
    world = make_world(two_rooms())
    start = (1.65, 1.65, 0.0)
    lb = lower_bound(world, [start], p)
    # By hand: room B's far corners (x = 12.8 m, y = 0.15 or 3.15 m) must be seen by a robot
    # inside the corridor or room B. From the corridor (|y - 1.65| <= 0.12 for the disc), a corner
    # is in sight only past the corridor's mouth's edge: the line from the robot to the corner
    # must clear the mouth's corner (x = 9.85, y = 1.35 / 1.95). The robot first needs to reach
    # the corridor entrance x = 3.15 from the start (1.5 m in y, so >= 1.5 m) ...
    to_corridor = math.hypot(3.15 - 1.65 - 0.18, 1.65 - 1.35 - 0.0)   # a loose lower bound
    corner = (257 * RES - RES, 3 * RES + RES)               # far corner cell's near point
    # ... then within 3 m of that corner: x >= corner_x - 3
    expected_lower = (to_corridor + (corner[0] - 3.0 - 3.15)) / 0.45
    assert lb.t_lb >= expected_lower - 0.5
    # and no more than the time of an actual feasible look: drive to (corner_x - 2.9, 1.65)
    # then along room B's wall... a feasible viewpoint: inside room B at (12.1, 0.6)
    feasible = (math.hypot(3.15 - 1.65, 0.0) + 1.5 + (9.85 - 3.15) + math.hypot(12.1 - 9.85, 1.05)) / 0.45
    assert lb.t_lb <= feasible


# -- the reference ------------------------------------------------------------------------------

def test_greedy_cover_and_min_max_routes():
    wanted = np.zeros(10, dtype=bool)
    wanted[:8] = True
    sets = [np.array([0, 1, 2, 3]), np.array([3, 4]), np.array([4, 5, 6, 7]), np.array([9])]
    assert sorted(greedy_cover(sets, wanted)) == [0, 2]
    # 2 robots at 0 and 10 on a line, viewpoints at 1, 2, 8, 9: each takes its side
    pos = np.array([1.0, 2.0, 8.0, 9.0])
    start = np.abs(np.array([[0.0], [10.0]]) - pos[None, :])
    cost = np.abs(pos[:, None] - pos[None, :])
    routes = plan_routes(start, cost)
    assert sorted(map(sorted, routes)) == [[0, 1], [2, 3]]
    assert max(route_costs(routes, start, cost)) == pytest.approx(2.0)


# -- properties over a small sweep ---------------------------------------------------------------

@pytest.fixture(scope="module")
def two_rooms_world():
    return make_world(two_rooms(), name="two_rooms")


@pytest.mark.parametrize("n_robots,fidelity", [(1, "ideal"), (2, "ideal"), (2, "stage")])
def test_lower_bound_below_reference_and_every_run(two_rooms_world, n_robots, fidelity, tmp_path,
                                                   monkeypatch):
    monkeypatch.setenv("COEXPLORE_CACHE_DIR", str(tmp_path))
    params = {"lidar_range_max": 3.0, "max_time": 300.0, "fidelity": fidelity}
    starts = [(1.0, 1.0, 0.0), (1.0, 2.0, 0.0)][:n_robots]
    p = SimParams.from_overrides(params)
    from coexplore.evaluation.reference import reference
    lb = lower_bound(two_rooms_world, starts, p)
    ref = reference(two_rooms_world, starts, p, seed=0)
    assert ref["t_ref"] is not None and ref["ref_coverage"] > 0.99
    assert bound_at(lb.summary()["lb_curve"], ref["ref_coverage"]) <= ref["t_ref"]
    for level, key in ((0.9, "t_ref_90"), (0.99, "t_ref_99")):
        assert lb.levels[level] <= ref[key]
    for strategy in ("nearest", "coexplore"):
        for seed in (0, 1):
            s = Episode(two_rooms_world, strategy, n_robots, seed, starts=starts, **params).run() \
                .summary()
            assert s["completed"]
            for level, key in ((0.9, "t_90"), (0.95, "t_95"), (0.99, "t_99")):
                assert s[key] is None or lb.levels[level] <= s[key]
            assert bound_at(lb.summary()["lb_curve"], s["final_coverage"]) <= s["t_complete"]


def test_configuration_bounds_are_cached(tmp_path, monkeypatch, two_rooms_world):
    monkeypatch.setenv("COEXPLORE_CACHE_DIR", str(tmp_path))
    params = {"lidar_range_max": 3.0, "max_time": 200.0}
    first = configuration_bounds(two_rooms_world, 1, 0, params, with_reference=False)
    assert list(tmp_path.glob("bounds/*.json"))
    second = configuration_bounds(two_rooms_world, 1, 0, params, with_reference=False)
    assert second == json.loads(json.dumps(first))
    assert configuration_bounds(two_rooms_world, 1, 0, {**params, "max_speed": 0.9},
                                with_reference=False)["t_lb"] < first["t_lb"]


def test_lower_bound_depends_only_on_its_parameters(two_rooms_world):
    """Fidelity and the planner switches cannot change t_lb (LOWER_BOUND_PARAMS), so both
    profiles share one lower bound; a motion or lidar parameter does change it."""
    starts = [(1.0, 1.0, 0.0), (1.0, 2.0, 0.0)]
    base = {"lidar_range_max": 3.0, "range_noise": 0.01}
    ideal = SimParams.from_overrides({**base, **V1_BEHAVIOUR})
    stage = SimParams.from_overrides({**base, "fidelity": "stage", "max_time": 50.0})
    assert lower_bound_params(ideal) == lower_bound_params(stage)
    a, b = lower_bound(two_rooms_world, starts, ideal), lower_bound(two_rooms_world, starts, stage)
    assert a.summary()["lb_curve"] == b.summary()["lb_curve"] and a.t_lb == b.t_lb
    assert lower_bound_key(two_rooms_world, starts, ideal) == lower_bound_key(two_rooms_world, starts, stage)
    assert cache_key(two_rooms_world, starts, ideal, 0, True) != cache_key(two_rooms_world, starts, stage, 0, True)
    faster = ideal.replace(max_speed=0.9)
    assert lower_bound_key(two_rooms_world, starts, faster) != lower_bound_key(two_rooms_world, starts, ideal)
    assert lower_bound(two_rooms_world, starts, faster).t_lb < a.t_lb


def test_fresh_reference_reuses_the_cached_lower_bound(tmp_path, monkeypatch, two_rooms_world):
    import coexplore.evaluation.bracket as bracket
    monkeypatch.setenv("COEXPLORE_CACHE_DIR", str(tmp_path))
    calls = {"lb": 0, "ref": 0}
    real_lb, real_ref = bracket.lower_bound, bracket.reference

    def counting_lb(*args, **kwargs):
        calls["lb"] += 1
        return real_lb(*args, **kwargs)

    def counting_ref(*args, **kwargs):
        calls["ref"] += 1
        return real_ref(*args, **kwargs)

    monkeypatch.setattr(bracket, "lower_bound", counting_lb)
    monkeypatch.setattr(bracket, "reference", counting_ref)
    params = {"lidar_range_max": 3.0, "max_time": 200.0, "fidelity": "stage"}
    first = configuration_bounds(two_rooms_world, 1, 0, params)
    assert calls == {"lb": 1, "ref": 1}
    assert configuration_bounds(two_rooms_world, 1, 0, params) == json.loads(json.dumps(first))
    assert calls == {"lb": 1, "ref": 1}                      # all from the cache
    again = configuration_bounds(two_rooms_world, 1, 0, params, cached_reference=False)
    assert calls == {"lb": 1, "ref": 2}                      # reference driven again
    assert again["t_ref"] == first["t_ref"]                  # and deterministic
    configuration_bounds(two_rooms_world, 1, 0, {**params, "fidelity": "ideal"})
    assert calls == {"lb": 1, "ref": 3}                      # the other profile: same t_lb


def test_route_improvement_is_deterministic_and_never_worse():
    rng = np.random.default_rng(5)
    pts = rng.uniform(0, 20, size=(14, 2))
    starts = rng.uniform(0, 2, size=(3, 2))
    cost = np.hypot(*(pts[:, None, :] - pts[None, :, :]).transpose(2, 0, 1))
    start = np.hypot(*(starts[:, None, :] - pts[None, :, :]).transpose(2, 0, 1))
    inserted = plan_routes(start, cost, max_passes=0)
    improved = plan_routes(start, cost)
    assert plan_routes(start, cost) == improved
    assert sorted(v for r in improved for v in r) == list(range(14))
    assert max(route_costs(improved, start, cost)) <= max(route_costs(inserted, start, cost)) + 1e-12


def test_robot_region_keeps_every_collision_free_centre():
    g = room(40, 40, wall=3)
    g[15:25, 15:18] = 100
    world = make_world(g)
    region = robot_region(world, 0.18)
    checker = _core.FootprintChecker(g, RES)
    rng = np.random.default_rng(3)
    for x, y in rng.uniform(0, 40 * RES, size=(400, 2)):
        if not checker.collides(x, y, 0.18):
            assert region[int(y / RES), int(x / RES)]


def test_segment_clearance_is_the_exact_distance_to_solid_squares():
    rng = np.random.default_rng(11)
    g = room(40, 50, wall=2)
    g[rng.uniform(size=g.shape) > 0.93] = 100
    world = make_world(g)
    solid = np.argwhere(~world.free_mask)
    for _ in range(40):
        a, b = rng.uniform((0.1, 0.1), (2.4, 1.9)), rng.uniform((0.1, 0.1), (2.4, 1.9))
        b = a + (b - a) * rng.uniform(0, 0.4)
        exact = segment_clearance(world, a, b)
        ts = np.linspace(0.0, 1.0, 400)
        pts = a[None, :] + ts[:, None] * (b - a)[None, :]
        gx = np.maximum(np.maximum(solid[None, :, 1] * RES - pts[:, None, 0],
                                   pts[:, None, 0] - (solid[None, :, 1] + 1) * RES), 0.0)
        gy = np.maximum(np.maximum(solid[None, :, 0] * RES - pts[:, None, 1],
                                   pts[:, None, 1] - (solid[None, :, 0] + 1) * RES), 0.0)
        sampled = np.hypot(gx, gy).min()
        step = np.hypot(*(b - a)) / 399
        assert sampled - step / 2 - 1e-9 <= exact <= sampled + 1e-9


def test_nominal_start_bound_holds_for_every_jittered_seed(tmp_path, monkeypatch):
    """With start jitter, t_lb comes from the unjittered starts lowered by the move: below the
    runs of every seed, and within the move (plus a cell) of the bound of the jittered starts."""
    monkeypatch.setenv("COEXPLORE_CACHE_DIR", str(tmp_path))
    world = make_world(two_rooms(), starts=[(1.65, 1.65, 0.0), (1.65, 2.25, 0.0)], name="two_rooms")
    params = {"lidar_range_max": 3.0, "max_time": 300.0, "fidelity": "ideal", "start_jitter": 0.3}
    p = SimParams.from_overrides(params)
    for seed in range(3):
        bounds = configuration_bounds(world, 2, seed, params, with_reference=False)
        assert bounds["lb_starts"] == [[1.65, 1.65, 0.0], [1.65, 2.25, 0.0]]
        move = max(math.hypot(a[0] - b[0], a[1] - b[1])
                   for a, b in zip(bounds["lb_starts"], bounds["starts"]))
        assert 0 < move <= 0.3 and bounds["lb_start_shift_s"] == pytest.approx(move / 0.45)
        direct = lower_bound(world, bounds["starts"], p)
        assert bounds["t_lb"] <= direct.t_lb + move / 0.45 + 1e-9
        assert bounds["t_lb"] >= direct.t_lb - move / 0.45 - 2 * RES / 0.45
        s = Episode(world, "nearest", 2, seed, **params).run().summary()
        assert bound_at(bounds["lb_curve"], s["final_coverage"]) <= s["t_complete"]
        for level in ("90", "99"):
            assert s[f"t_{level}"] is None or bounds[f"t_lb_{level}"] <= s[f"t_{level}"]
