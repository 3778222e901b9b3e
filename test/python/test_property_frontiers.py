"""Property tests (hypothesis) of the frontier and wavefront cores on random and edge-shaped grids,
against the simple references of test_frontiers.py."""
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from coexplore.frontiers import WAVEFRONT_RELATIVE_ERROR, find_frontiers, frontiers_with_distances, wavefront_distances
from test_frontiers import reference_dijkstra, reference_frontiers

CELL_VALUES = st.sampled_from([-1, -1, 0, 0, 0, 100, 100, 30, 64, 65, 99])


def grids(max_side=24):
    return st.tuples(st.integers(0, max_side), st.integers(0, max_side)).flatmap(
        lambda hw: arrays(np.int8, hw, elements=CELL_VALUES))


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(grid=grids(), min_size=st.integers(0, 5))
def test_frontiers_equal_reference(grid, min_size):
    got = find_frontiers(grid, min_size=min_size)
    expected = reference_frontiers(grid, min_size) if grid.size else []
    assert len(got) == len(expected)
    for f, cells in zip(got, expected):
        np.testing.assert_array_equal(f.cells, cells)
        # every frontier cell is free and touches unknown
        for r, c in f.cells:
            assert 0 <= grid[r, c] < 65


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(grid=grids(18).filter(lambda g: g.size > 0), data=st.data())
def test_wavefront_equals_dijkstra(grid, data):
    h, w = grid.shape
    cell = st.tuples(st.integers(0, h - 1), st.integers(0, w - 1))
    sources = data.draw(st.lists(cell, min_size=1, max_size=3))
    targets = data.draw(st.lists(cell, min_size=0, max_size=6))
    got = wavefront_distances(grid, np.array(sources).reshape(-1, 2), np.array(targets, dtype=int).reshape(-1, 2))
    assert got.shape == (len(sources), len(targets))
    for i, s in enumerate(sources):
        ref = reference_dijkstra(grid, s)
        for j, t in enumerate(targets):
            expected = 0.0 if s == t and grid[s] < 65 else ref[t]
            if math.isinf(expected):
                assert math.isinf(got[i, j])
            else:
                assert expected - 1e-9 <= got[i, j] <= expected * (1 + WAVEFRONT_RELATIVE_ERROR) + 1e-9


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(grid=grids(20), data=st.data())
def test_cycle_keeps_only_reachable_frontiers(grid, data):
    h, w = grid.shape
    robots = data.draw(st.lists(st.tuples(st.integers(-2, h + 1), st.integers(-2, w + 1)), max_size=4))
    fs, dist = frontiers_with_distances(grid, np.array(robots, dtype=int).reshape(-1, 2), min_size=1)
    assert dist.shape == (len(robots), len(fs))
    usable = [r for r in robots if 0 <= r[0] < h and 0 <= r[1] < w and grid[r] < 65]
    if usable:
        assert all(np.isfinite(dist[:, j]).any() for j in range(len(fs)))
    else:
        assert len(fs) == len(reference_frontiers(grid, 1) if grid.size else [])
    for i, r in enumerate(robots):
        if r not in usable:
            assert np.isinf(dist[i]).all()


@pytest.mark.parametrize("shape", [(0, 5), (5, 0), (0, 0), (1, 1), (1, 4000), (4000, 1)])
@pytest.mark.parametrize("value", [-1, 0, 100])
def test_uniform_and_degenerate_shapes(shape, value):
    grid = np.full(shape, value, dtype=np.int8)
    assert find_frontiers(grid, min_size=0) == []
    if grid.size:
        d = wavefront_distances(grid, [[0, 0]], [[shape[0] - 1, shape[1] - 1]])
        if value == 0:
            assert d[0, 0] == max(shape) - 1
        elif value == 100:
            assert math.isinf(d[0, 0])
        else:  # a robot on an unknown cell starts there but cannot enter unknown cells
            assert d[0, 0] == (0.0 if grid.size == 1 else math.inf)


def test_single_cell_corridor_with_unknown_end():
    grid = np.full((3, 1000), 100, dtype=np.int8)
    grid[1, :] = 0
    grid[1, -1] = -1
    fs = find_frontiers(grid, min_size=1)
    assert len(fs) == 1 and fs[0].size == 1 and tuple(fs[0].goal) == (1, 998)
    d = wavefront_distances(grid, [[1, 0]], [fs[0].goal])
    assert d[0, 0] == 998.0


def test_large_map_frontiers_equal_reference():
    rng = np.random.default_rng(4000)
    grid = np.full((4000, 4000), -1, dtype=np.int8)
    known = rng.uniform(size=(400, 400)) < 0.55
    grid[np.kron(known, np.ones((10, 10), dtype=bool))] = 0
    walls = rng.uniform(size=(4000, 4000)) < 0.02
    grid[walls & (grid == 0)] = 100
    got = find_frontiers(grid, min_size=3)
    expected = reference_frontiers(grid, 3)
    assert len(got) == len(expected) > 1000
    assert sum(f.size for f in got) == sum(len(c) for c in expected)
    for k in rng.choice(len(got), 50, replace=False):
        np.testing.assert_array_equal(got[k].cells, expected[k])
