"""Issue 25's false done, diagnosed cell by cell and fixed: ``end_unknown_area``.

The fixture ``grazing_doorway`` (test/data/make_footprint_fixtures.py) is the reproducer's start
room (HouseExpo he_c4513f5d, coexplore_tuned, 4 robots, seed 0) drawn as rectangles: its only
exit, a 0.45 m doorway at the left end of the bottom wall, is seen from the starts only at a
grazing angle. The beams that pass the doorway leave a wedge of known free cells behind it whose
edge against the unknown is a *diagonal* run of 9 frontier cells (0.64 m long, but 9 cells) and
``min_frontier_size`` 0.5 m is 10 cells: the only frontier of the map is dropped and the team
declares "no frontier left" at 6 s. Yet the fragment has a reachable viewpoint, and the whole
unseen room lies behind it. Every finished map has such small fragments too (a wall cell no beam
hit, a speckle between beams), so their size cannot tell them apart; what lies behind can. With
``end_unknown_area`` (default 1 m²) the frontier cycle, finding no frontier of
``min_frontier_size``, keeps the smaller ones a robot reaches and sees past that have at least
that much *open unknown* behind them (unknown cells more than 2 cells from every occupied cell,
4-connected to the frontier's unknown side), and the team goes through the doorway. ``inf``
(V1_BEHAVIOUR) is the old rule.
"""
from pathlib import Path

import numpy as np
import pytest
from scipy import ndimage

from coexplore.evaluation.false_done import is_false_done
from coexplore.frontiers import FrontierCycle, find_frontiers, frontiers_with_distances
from coexplore.sim import Episode, load_world
from coexplore.sim.params import V1_BEHAVIOUR, SimParams

DATA = Path(__file__).resolve().parents[1] / "data"
RES = 0.05
RADIUS = SimParams().robot_radius / RES
VIEW = SimParams().view_distance / RES


def _episode(**params) -> Episode:
    return Episode(load_world(str(DATA / "grazing_doorway.yaml")), "coexplore_tuned", 4, 0,
                   fidelity="stage", max_time=600, **params)


@pytest.fixture(scope="module")
def old_rule():
    episode = _episode(end_unknown_area=float("inf"))
    return episode, episode.run()


def _cells(episode, result) -> np.ndarray:
    return np.array([episode.world.cell_of(x, y) for x, y, *_ in result.final_poses],
                    dtype=np.int64)


def test_the_old_rule_ends_in_the_start_room(old_rule):
    _, result = old_rule
    s = result.summary()
    assert s["completed"] and s["outcome"] == "completed" and s["end_reason"] == "no frontier left"
    assert s["t_complete"] <= 8.0
    assert s["achievable_coverage"] == pytest.approx(1.0)
    assert s["final_coverage"] < 0.8
    assert is_false_done(s)


def test_at_the_done_tick_the_only_frontier_is_a_diagonal_nine_cells_with_a_viewpoint(old_rule):
    episode, result = old_rule
    grid = result.merged_map                # the map of the tick that declared done
    robots = _cells(episode, result)
    fragments = find_frontiers(grid, min_size=1)
    assert [f.size for f in fragments] == [9]
    cells = fragments[0].cells
    # a diagonal run: every step one row and one column, so 9 cells span 8 * sqrt(2) + 1 cells
    assert np.all(np.abs(np.diff(cells, axis=0)) == 1)
    assert fragments[0].size < episode.params.min_frontier_size / RES
    # from the doorway (rows 67..69, cols 59..67) into the room behind it (rows below 67)
    assert cells[:, 0].max() <= 69 and cells[:, 0].min() < 67 and cells[:, 1].min() >= 59
    # min_frontier_size drops it: the frontier data of the done tick hold nothing
    kept, _ = frontiers_with_distances(grid, robots, min_size=10, footprint_radius=RADIUS,
                                       view_distance=VIEW)
    assert kept == []
    # at any size it has a viewpoint that every robot reaches
    small, d = frontiers_with_distances(grid, robots, min_size=1, footprint_radius=RADIUS,
                                        view_distance=VIEW)
    assert [f.size for f in small] == [9] and np.isfinite(d).all()
    # the unseen room behind it: open unknown far beyond 1 m² (400 cells)
    assert _open_unknown_behind(grid, small[0]) > 20 * 400
    # ... so the end rule keeps it (the same frontier, goal and distances)
    end, d_end = frontiers_with_distances(grid, robots, min_size=10, footprint_radius=RADIUS,
                                          view_distance=VIEW, end_open_unknown=400)
    assert [tuple(f.goal) for f in end] == [tuple(f.goal) for f in small]
    np.testing.assert_array_equal(d_end, d)


def _open_unknown_behind(grid: np.ndarray, frontier, clearance: int = 2) -> int:
    """Reference: the open unknown cells (unknown, no occupied cell within ``clearance``,
    Chebyshev) of the 4-connected components that touch an unknown 4-neighbour of ``frontier``."""
    near = ndimage.binary_dilation(grid >= 65, structure=np.ones((2 * clearance + 1,) * 2, bool))
    labels, _ = ndimage.label((grid < 0) & ~near, structure=ndimage.generate_binary_structure(2, 1))
    sizes = np.bincount(labels.ravel())
    touched = set()
    h, w = grid.shape
    for r, c in frontier.cells:
        for a, b in ((r + 1, c), (r - 1, c), (r, c + 1), (r, c - 1)):
            if 0 <= a < h and 0 <= b < w and labels[a, b]:
                touched.add(int(labels[a, b]))
    return int(sum(sizes[k] for k in touched))


def test_the_new_rule_goes_through_the_doorway(old_rule):
    _, old = old_rule
    s = _episode().run().summary()          # the default: end_unknown_area 1 m²
    assert s["params"]["end_unknown_area"] == 1.0
    assert s["completed"] and s["outcome"] == "completed"
    assert s["final_coverage"] >= 0.99 * s["achievable_coverage"]
    assert not is_false_done(s)
    assert s["t_complete"] > old.summary()["t_complete"]


def _random_grid(rng: np.random.Generator) -> np.ndarray:
    """A walled room with random boxes, unknown speckle (small frontiers, little behind them)
    and, in most of them, an unknown region (large frontiers, or a small one where a box hides
    most of its edge)."""
    h, w = int(rng.integers(30, 60)), int(rng.integers(30, 60))
    g = np.zeros((h, w), dtype=np.int8)
    g[0, :] = g[-1, :] = g[:, 0] = g[:, -1] = 100
    for _ in range(int(rng.integers(0, 6))):
        r, c = int(rng.integers(1, h - 4)), int(rng.integers(1, w - 4))
        g[r:r + int(rng.integers(1, 4)), c:c + int(rng.integers(1, 4))] = 100
    unknown = rng.random((h, w)) < rng.uniform(0.0, 0.08)
    if rng.random() < 0.7:
        r0, c0 = int(rng.integers(h // 3, h // 2)), int(rng.integers(2, w // 2))
        unknown[r0:, c0:] = True
        if rng.random() < 0.6:           # known walls around the region, a doorway in one
            g[r0 - 1, max(c0 - 1, 0):] = 100
            g[r0 - 1:, max(c0 - 1, 0)] = 100
            gap = int(rng.integers(c0, w - 2))
            g[r0 - 1, gap:min(gap + int(rng.integers(3, 12)), w - 1)] = 0
    g[unknown & (g == 0)] = -1
    return g


@pytest.mark.parametrize("footprint", [0.0, 2.5])
def test_the_end_rule_equals_its_reference_on_random_maps(footprint):
    # Reference: the frontiers of min_size; if there are none, the frontiers of any size with
    # at least `need` open unknown cells behind them (scipy's labels), distances as computed for
    # those frontiers alone.
    rng = np.random.default_rng(25)
    need = 8
    counts = {"big": 0, "kept": 0, "dropped": 0}
    cycle = FrontierCycle(min_size=12, footprint_radius=footprint, view_distance=40,
                          end_open_unknown=need)
    for _ in range(80):
        grid = _random_grid(rng)
        robots = np.array([[2, 2], [3, 5]], dtype=np.int64)
        options = dict(footprint_radius=footprint, view_distance=40)
        big, d_big = frontiers_with_distances(grid, robots, min_size=12, **options)
        small, d_small = frontiers_with_distances(grid, robots, min_size=1, **options)
        if big:
            expected, d_expected = big, d_big
            counts["big"] += 1
        else:
            keep = [j for j, f in enumerate(small) if _open_unknown_behind(grid, f) >= need]
            expected, d_expected = [small[j] for j in keep], d_small[:, keep]
            counts["kept"] += len(keep)
            counts["dropped"] += len(small) - len(keep)
        got, d_got = cycle.run(grid, robots)
        assert [(tuple(f.goal), f.size) for f in got] == \
            [(tuple(f.goal), f.size) for f in expected]
        np.testing.assert_array_equal(d_got, d_expected.reshape(d_got.shape))
    assert min(counts.values()) >= 3, counts     # every branch was exercised


def test_a_speckle_has_one_open_unknown_cell_behind_it():
    grid = np.zeros((20, 20), dtype=np.int8)
    grid[0, :] = grid[-1, :] = grid[:, 0] = grid[:, -1] = 100
    grid[10, 10] = -1                        # one unknown cell: a 4-cell frontier around it
    robots = [[2, 2]]
    for end, sizes in ((0, [4]), (1, [4]), (2, []), (None, [])):
        assert [f.size for f in frontiers_with_distances(grid, robots, min_size=10,
                                                         end_open_unknown=end)[0]] == sizes
    grid[10, 12] = 100                       # a wall cell 2 cells away: the speckle is not open
    assert frontiers_with_distances(grid, robots, min_size=10, end_open_unknown=1)[0] == []
    with pytest.raises(ValueError, match="end_open_unknown must be a non-negative number"):
        frontiers_with_distances(grid, robots, min_size=10, end_open_unknown=-1)


def test_the_parameter_is_recorded_and_v1_keeps_the_old_rule():
    assert SimParams().end_unknown_area == 1.0
    assert V1_BEHAVIOUR["end_unknown_area"] == float("inf")
    p = SimParams.from_overrides(V1_BEHAVIOUR)
    assert p.end_unknown_cells(RES) is None
    assert SimParams().end_unknown_cells(RES) == 400
    assert SimParams(end_unknown_area=0.0).end_unknown_cells(RES) == 0
    assert SimParams(end_unknown_area=0.01).end_unknown_cells(0.1) == 1
    # a stored inf is JSON null; read back it is inf again (as comm_range)
    assert SimParams.from_overrides({"end_unknown_area": None}).end_unknown_area == float("inf")
    assert SimParams.from_overrides({"end_unknown_area": "2"}).end_unknown_area == 2.0
    from coexplore.sim.params import DIGEST_NEUTRAL_DEFAULTS
    assert "end_unknown_area" not in DIGEST_NEUTRAL_DEFAULTS   # it changes runs


@pytest.mark.parametrize("value", [-0.1, float("nan"), True, "wide", 1e9, [0.1]])
def test_bad_values_get_the_one_line_error(value):
    with pytest.raises(ValueError) as info:
        SimParams.from_overrides({"end_unknown_area": value})
    message = str(info.value)
    assert "\n" not in message
    assert message.startswith("parameter end_unknown_area must be an area in m² in "
                              "0..1e+08, or inf (off), got ")


# -- the second kind of false done: a frontier without a viewpoint at its sampled cells ---------
#
# HouseExpo he_f65c82a9 (burgard, 3 robots, seed 0) and he_4e7034e3 (nextfrontier, 4 robots,
# seed 1), a validation and a train house of bench/splits.yaml (test/data/floorplans_false_done).
# At the done tick the map's only frontier is a strip of free cells the beams left through a
# doorway, hundreds of cells long, whose viewpoints within view_distance lie at a few cells by
# the doorway (he_f65c82a9: 26 of its 281 cells; he_4e7034e3: 4 of 665): none of the 17 sampled
# cells has one, the frontier is dropped and the team stops with most of the house unseen. end_view_distance
# retries every cell of such a frontier, within view_distance and then within end_view_distance;
# he_4e7034e3's doorway is narrower than the robot, and the strips it leaves after that first
# look have viewpoints only farther than 2 m, in front of the doorway.

FALSE_DONE_PLANS = DATA / "floorplans_false_done"
END_VIEW = SimParams().end_view_distance / RES


def _plan_episode(plan: str, strategy: str, robots: int, seed: int, **params) -> Episode:
    return Episode(load_world(str(FALSE_DONE_PLANS / f"{plan}.yaml")), strategy, robots, seed,
                   fidelity="stage", max_time=1200, **params)


@pytest.fixture(scope="module")
def strip_done_ticks():
    """The old rule's (end_view_distance 0) false dones and their done-tick maps."""
    out = {}
    for case in (("he_f65c82a9", "burgard", 3, 0), ("he_4e7034e3", "nextfrontier", 4, 1)):
        episode = _plan_episode(*case, end_view_distance=0.0)
        out[case[0]] = (episode, episode.run(), case)
    return out


def test_without_the_retry_the_team_stops_before_the_strip(strip_done_ticks):
    for plan, (_, result, _) in strip_done_ticks.items():
        s = result.summary()
        assert s["outcome"] == "completed" and s["end_reason"] == "no frontier left", plan
        assert is_false_done(s), (plan, s["final_coverage"], s["achievable_coverage"])
        assert s["t_complete"] <= 10.0


def test_at_the_done_tick_the_strip_has_viewpoints_only_at_unsampled_or_far_cells(strip_done_ticks):
    from coexplore import _core
    expected = {"he_f65c82a9": (281, 26), "he_4e7034e3": (665, 4)}
    for plan, (episode, result, _) in strip_done_ticks.items():
        grid = np.ascontiguousarray(result.merged_map, dtype=np.int8)
        robots = _cells(episode, result)
        size, near = expected[plan]       # the strip's cells, those with a viewpoint within 2 m
        options = dict(min_size=10, footprint_radius=RADIUS, view_distance=VIEW,
                       end_open_unknown=400)
        assert frontiers_with_distances(grid, robots, **options)[0] == []      # the false done
        strips = [f for f in find_frontiers(grid, min_size=10)]
        assert [f.size for f in strips] == [size], plan
        strip = strips[0]
        assert _open_unknown_behind(grid, strip) >= 400                        # the end rule's
        cells = np.asarray(strip.cells, dtype=np.int64)
        at_view = _core.viewpoints(grid, RADIUS, robots, cells, VIEW)
        at_end = _core.viewpoints(grid, RADIUS, robots, cells, END_VIEW)
        with_view = np.flatnonzero(at_view[:, 0] >= 0)
        # within 2 m at a few cells (by the doorway), none of them sampled ...
        assert len(with_view) == near, plan
        # ... and within end_view_distance at more of them
        assert np.count_nonzero(at_end[:, 0] >= 0) > len(with_view)
        # the retry keeps the strip: its goal the viewpoint of its first cell that has one
        kept, d = frontiers_with_distances(grid, robots, end_view_distance=END_VIEW, **options)
        assert kept and np.isfinite(d).any(axis=0).all()
        assert [f.size for f in kept].count(size) == 1      # (he_4e7034e3: and an 8-cell fragment)
        kept_strip = next(f for f in kept if f.size == size)
        assert tuple(kept_strip.target) == tuple(cells[with_view[0]])
        assert tuple(kept_strip.goal) == tuple(at_view[with_view[0]])


def test_with_the_retry_the_team_sees_the_house():
    for case in (("he_f65c82a9", "burgard", 3, 0), ("he_4e7034e3", "nextfrontier", 4, 1)):
        s = _plan_episode(*case).run().summary()              # the default: 5.3 m
        assert s["params"]["end_view_distance"] == pytest.approx(5.3)
        assert not is_false_done(s), (case, s["final_coverage"], s["achievable_coverage"])
        assert s["final_coverage"] >= 0.95 * s["achievable_coverage"]
    # he_4e7034e3's doorway is narrower than the robot: every cell retried within 2 m is not
    # enough, the far viewpoints in front of the doorway are needed
    s = _plan_episode("he_4e7034e3", "nextfrontier", 4, 1, end_view_distance=2.0).run().summary()
    assert is_false_done(s)


def _reference_end_pass(grid, robots, min_size, need, view, end_view, footprint):
    """The end pass composed from simpler pieces: the frontiers of min_size if any; else those of
    any size with ``need`` open unknown cells behind (scipy), each with its sampled viewpoint
    (the cycle without the retry) or else the viewpoint of its first cell that has one within
    ``view``, else within ``end_view`` (``_core.viewpoints``), dropped without one."""
    from coexplore import _core
    options = dict(footprint_radius=footprint, view_distance=view)
    big, _ = frontiers_with_distances(grid, robots, min_size=min_size, **options)
    if big:
        return [(tuple(f.goal), tuple(f.target)) for f in big], "big"
    sampled = {tuple(map(tuple, f.cells)): f
               for f in frontiers_with_distances(grid, robots, min_size=1, **options)[0]}
    out, how = [], []
    for f in find_frontiers(grid, min_size=1):
        if _open_unknown_behind(grid, f) < need:
            continue
        key = tuple(map(tuple, f.cells))
        if key in sampled:
            out.append((tuple(sampled[key].goal), tuple(sampled[key].target)))
            how.append("sampled")
            continue
        cells = np.asarray(f.cells, dtype=np.int64)
        for label, distance in (("view", view), ("end_view", end_view)):
            found = np.flatnonzero(_core.viewpoints(grid, footprint, robots, cells, distance)[:, 0] >= 0)
            if len(found):
                k = found[0]
                goal = _core.viewpoints(grid, footprint, robots, cells[k:k + 1], distance)[0]
                out.append((tuple(goal), tuple(cells[k])))
                how.append(label)
                break
        else:
            how.append("dropped")
    return out, how


def _strip_grid(rng: np.random.Generator) -> np.ndarray:
    """A known room (robots at its top left) and an unknown one below a wall with a doorway of
    2-7 cells (mostly narrower than the disc) at the head of a known corridor 0-14 cells deep,
    then a strip of known free cells running into the unknown at an angle (what beams through a
    doorway leave), unknown speckle."""
    h, w = int(rng.integers(48, 72)), int(rng.integers(40, 64))
    g = np.zeros((h, w), dtype=np.int8)
    g[0, :] = g[-1, :] = g[:, 0] = g[:, -1] = 100
    wall = int(rng.integers(h // 4, h // 3))
    gap, width, deep = int(rng.integers(4, w - 10)), int(rng.integers(2, 8)), int(rng.integers(0, 15))
    g[wall:wall + deep + 1, :] = 100
    g[wall:wall + deep + 1, gap:gap + width] = 0
    wall += deep
    g[wall + 1:-1, 1:-1] = -1
    slope, thick = rng.uniform(-1.5, 1.5), int(rng.integers(1, 4))
    for r in range(wall + 1, h - 1):
        c = int(round(gap + width / 2 + slope * (r - wall)))
        g[r, max(1, c - thick // 2):min(w - 1, c + thick - thick // 2)] = 0
    speckle = (rng.random((h, w)) < 0.01) & (g == 0)
    speckle[:wall // 2, :] = False
    g[speckle] = -1
    return g


@pytest.mark.parametrize("footprint", [2.5, 3.6])
def test_the_retry_equals_its_reference_on_random_maps(footprint):
    rng = np.random.default_rng(2525)
    min_size, need, view, end_view = 12, 8, 6.0, 30.0
    cycle = FrontierCycle(min_size=min_size, footprint_radius=footprint, view_distance=view,
                          end_open_unknown=need, end_view_distance=end_view)
    counts = {"big": 0, "sampled": 0, "view": 0, "end_view": 0, "dropped": 0}
    for _ in range(100):
        grid = _strip_grid(rng)
        robots = np.array([[2, 2], [3, 6]], dtype=np.int64)
        expected, how = _reference_end_pass(grid, robots, min_size, need, view, end_view, footprint)
        for label in ([how] if isinstance(how, str) else how):
            counts[label] += 1
        got, d = cycle.run(grid, robots)
        assert [(tuple(f.goal), tuple(f.target)) for f in got] == expected
        assert d.shape == (2, len(got)) and (np.isfinite(d).any(axis=0) | (d.size == 0)).all()
        # never fewer frontiers than without the retry, the same goals for those it had
        before, _ = frontiers_with_distances(grid, robots, min_size=min_size, footprint_radius=footprint,
                                             view_distance=view, end_open_unknown=need)
        assert {(tuple(f.goal), tuple(f.target)) for f in before} <= set(expected)
    assert min(counts.values()) >= 3, counts     # every branch was exercised


def test_end_view_distance_is_recorded_checked_and_off_in_v1():
    assert SimParams().end_view_distance == pytest.approx(SimParams().lidar_range_max / 2)
    assert V1_BEHAVIOUR["end_view_distance"] == 0.0
    from coexplore.sim.params import DIGEST_NEUTRAL_DEFAULTS
    assert "end_view_distance" not in DIGEST_NEUTRAL_DEFAULTS   # it changes runs
    for bad in (-1.0, float("nan"), float("inf")):
        with pytest.raises(ValueError, match="parameter end_view_distance must be a number >= 0"):
            SimParams.from_overrides({"end_view_distance": bad})
    with pytest.raises(ValueError, match="parameter end_view_distance .* spans"):
        SimParams(end_view_distance=200.0).check_resolution(0.05)
    with pytest.raises(ValueError, match="end_view_distance must be a finite number of cells"):
        FrontierCycle(min_size=1, footprint_radius=2.0, end_view_distance=-1.0)
