"""Tests of coexplore.frontiers (the pybind11 bindings of the C++ core) against simple references."""
import heapq
import math

import numpy as np
import pytest
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import connected_components

from coexplore import _core
from coexplore.frontiers import (WAVEFRONT_RELATIVE_ERROR, Frontier, distance_field, find_frontiers,
                                 frontiers_with_distances, min_size_cells, wavefront_distances)


def random_grid(rng, h, w):
    p_unknown, p_occ = rng.uniform(0, 0.5), rng.uniform(0, 0.35)
    x = rng.uniform(size=(h, w))
    g = np.zeros((h, w), dtype=np.int8)
    g[x < p_unknown] = -1
    g[(x >= p_unknown) & (x < p_unknown + p_occ)] = 100
    return g


def reference_frontiers(grid, min_size):
    """Frontier groups: free cells with an unknown 4-neighbour, joined by 4-neighbours and by
    diagonal neighbours that do not touch across an occupied corner (connected components of
    that graph, scipy.sparse.csgraph). Cells in row-major order, groups by their first cell."""
    free = (grid >= 0) & (grid < 65)
    occ = grid >= 65
    pad = np.pad(grid < 0, 1, constant_values=False)
    cells = free & (pad[:-2, 1:-1] | pad[2:, 1:-1] | pad[1:-1, :-2] | pad[1:-1, 2:])
    h, w = grid.shape
    index = np.full((h, w), -1, dtype=np.int64)
    where = np.argwhere(cells)  # row-major
    index[cells] = np.arange(len(where))
    if len(where) == 0:
        return []
    rows, cols = [], []
    for dr, dc in ((0, 1), (1, 0), (1, 1), (1, -1)):
        r0, r1 = max(0, -dr), h - max(0, dr)
        c0, c1 = max(0, -dc), w - max(0, dc)
        a = index[r0:r1, c0:c1]
        b = index[r0 + dr:r1 + dr, c0 + dc:c1 + dc]
        ok = (a >= 0) & (b >= 0)
        if dr and dc:
            ok &= ~occ[r0 + dr:r1 + dr, c0:c1] & ~occ[r0:r1, c0 + dc:c1 + dc]
        rows.append(a[ok])
        cols.append(b[ok])
    rows, cols = np.concatenate(rows), np.concatenate(cols)
    graph = csr_matrix((np.ones(len(rows)), (rows, cols)), shape=(len(where), len(where)))
    _, labels = connected_components(graph, directed=False)
    order = np.argsort(labels, kind="stable")  # stable: row-major within each component
    bounds = np.flatnonzero(np.diff(labels[order])) + 1
    groups = [where[g] for g in np.split(order, bounds)]
    groups = [g for g in groups if len(g) >= min_size]
    groups.sort(key=lambda g: (g[0][0], g[0][1]))
    return groups


def reference_dijkstra(grid, source):
    h, w = grid.shape
    free = (grid >= 0) & (grid < 65)
    dist = np.full((h, w), np.inf)
    if grid[source] >= 65:
        return dist
    dist[source] = 0.0
    heap = [(0.0, source)]
    while heap:
        d, (r, c) = heapq.heappop(heap)
        if d > dist[r, c]:
            continue
        for dr in (-1, 0, 1):
            for dc in (-1, 0, 1):
                rr, cc = r + dr, c + dc
                if (dr or dc) and 0 <= rr < h and 0 <= cc < w and free[rr, cc]:
                    if dr and dc and (grid[r + dr, c] >= 65 or grid[r, c + dc] >= 65):
                        continue  # no cutting of occupied corners
                    nd = d + (math.sqrt(2) if dr and dc else 1.0)
                    if nd < dist[rr, cc]:
                        dist[rr, cc] = nd
                        heapq.heappush(heap, (nd, (rr, cc)))
    return dist


@pytest.mark.parametrize("seed", range(40))
def test_find_frontiers_matches_reference(seed):
    rng = np.random.default_rng(seed)
    grid = random_grid(rng, int(rng.integers(1, 30)), int(rng.integers(1, 30)))
    min_size = int(rng.integers(0, 4))
    got = find_frontiers(grid, min_size=min_size)
    expected = reference_frontiers(grid, min_size)
    assert len(got) == len(expected)
    for f, cells in zip(got, expected):
        assert isinstance(f, Frontier)
        assert f.cells.dtype == np.int32 and f.cells.shape == (len(cells), 2)
        np.testing.assert_array_equal(f.cells, cells)
        assert f.size == len(cells)
        np.testing.assert_allclose(f.centroid, cells.mean(axis=0))
        d2 = ((cells - cells.mean(axis=0)) ** 2).sum(axis=1)
        assert d2[np.where((f.cells == f.goal).all(axis=1))[0][0]] <= d2.min() + 1e-9
        assert f.goal.shape == (2,)


@pytest.mark.parametrize("seed", range(25))
def test_wavefront_matches_dijkstra(seed):
    rng = np.random.default_rng(100 + seed)
    h, w = int(rng.integers(1, 25)), int(rng.integers(1, 25))
    grid = random_grid(rng, h, w)
    sources = np.column_stack([rng.integers(0, h, 3), rng.integers(0, w, 3)])
    targets = np.column_stack([rng.integers(0, h, 7), rng.integers(0, w, 7)])
    got = wavefront_distances(grid, sources, targets)
    assert got.shape == (3, 7) and got.dtype == np.float64
    for i, s in enumerate(sources):
        ref = reference_dijkstra(grid, tuple(s))
        for j, t in enumerate(targets):
            expected = 0.0 if tuple(s) == tuple(t) and grid[tuple(s)] < 65 else ref[tuple(t)]
            if math.isinf(expected):
                assert math.isinf(got[i, j])
            else:
                assert expected - 1e-9 <= got[i, j] <= expected * (1 + WAVEFRONT_RELATIVE_ERROR) + 1e-9


def test_distance_field_is_min_over_sources():
    rng = np.random.default_rng(5)
    grid = random_grid(rng, 20, 20)
    grid[[3, 15], [3, 15]] = 0
    field = distance_field(grid, [[3, 3], [15, 15]])
    assert field.shape == (20, 20) and field.dtype == np.float32
    ref = np.minimum(reference_dijkstra(grid, (3, 3)), reference_dijkstra(grid, (15, 15)))
    finite = np.isfinite(ref)
    np.testing.assert_array_equal(np.isfinite(field), finite)
    np.testing.assert_allclose(field[finite], ref[finite], rtol=WAVEFRONT_RELATIVE_ERROR + 1e-6, atol=1e-4)


def test_unknown_traversable_option():
    grid = np.array([[0, -1, 0]], dtype=np.int8)
    assert math.isinf(wavefront_distances(grid, [[0, 0]], [[0, 2]])[0, 0])
    assert wavefront_distances(grid, [[0, 0]], [[0, 2]], unknown_is_traversable=True)[0, 0] == 2.0


def test_default_min_size_is_half_a_metre():
    assert min_size_cells(0.5, 0.05) == 10
    assert min_size_cells(0.5, 0.1) == 5
    grid = np.full((3, 12), -1, dtype=np.int8)
    grid[1, :9] = 0  # 9-cell frontier: below 10 cells at 0.05 m, kept at 0.1 m
    assert find_frontiers(grid) == []
    assert len(find_frontiers(grid, resolution=0.1)) == 1


def test_frontiers_with_distances_drops_unreachable_and_handles_bad_robots():
    grid = np.zeros((5, 10), dtype=np.int8)
    grid[0, :] = -1
    grid[:, 5] = 100
    fs, d = frontiers_with_distances(grid, [[3, 1], [-4, 2], [2, 5]], min_size=1)
    assert len(fs) == 1 and fs[0].cells[0, 1] == 0
    assert d.shape == (3, 1)
    assert math.isfinite(d[0, 0]) and math.isinf(d[1, 0]) and math.isinf(d[2, 0])
    fs, d = frontiers_with_distances(grid, np.zeros((0, 2), dtype=int), min_size=1)
    assert len(fs) == 2 and d.shape == (0, 2)


def test_downsampled_distances_are_close_on_rooms():
    grid = np.zeros((80, 80), dtype=np.int8)
    grid[[0, -1], :] = 100
    grid[:, [0, -1]] = 100
    grid[:, 40:42] = 100
    grid[30:40, 40:42] = 0  # a door
    src, dst = [[10, 10]], [[70, 70]]
    fine = wavefront_distances(grid, src, dst)[0, 0]
    coarse = wavefront_distances(grid, src, dst, downsample=2)[0, 0]
    assert abs(coarse - fine) / fine < 0.05


@pytest.mark.parametrize("bad, match", [
    (np.zeros((3, 3), dtype=np.float64), "dtype int8"),
    (np.zeros((3, 3), dtype=np.int16), "dtype int8"),
    (np.zeros(9, dtype=np.int8), "2-D int8 array"),
    (np.zeros((3, 3, 1), dtype=np.int8), "2-D int8 array"),
    (np.zeros((4, 4), dtype=np.int8)[:, ::2], "C-contiguous"),
    ([[0, 0], [0, 0]], "numpy int8 array"),
])
def test_bad_grids_raise_value_error(bad, match):
    with pytest.raises(ValueError, match=match):
        find_frontiers(bad, min_size=1)
    with pytest.raises(ValueError, match=match):
        wavefront_distances(bad, [[0, 0]], [[0, 0]])


def test_bad_cells_raise_value_error():
    grid = np.zeros((4, 5), dtype=np.int8)
    with pytest.raises(ValueError, match=r"sources\[1\] = \(4, 0\) lies outside the grid of shape \(4, 5\)"):
        wavefront_distances(grid, [[0, 0], [4, 0]], [[1, 1]])
    with pytest.raises(ValueError, match=r"targets\[0\] = \(0, -1\)"):
        wavefront_distances(grid, [[0, 0]], [[0, -1]])
    with pytest.raises(ValueError, match=r"shape \(N, 2\)"):
        wavefront_distances(grid, [[0, 0, 0]], [[1, 1]])
    with pytest.raises(ValueError, match="wrap a single cell"):
        wavefront_distances(grid, [0, 0], [[1, 1]])
    with pytest.raises(ValueError, match="integers"):
        wavefront_distances(grid, [[0.5, 0]], [[1, 1]])
    with pytest.raises(ValueError, match="downsample"):
        wavefront_distances(grid, [[0, 0]], [[1, 1]], downsample=0)
    with pytest.raises(ValueError, match="occupied_threshold"):
        find_frontiers(grid, min_size=1, occupied_threshold=0)
    with pytest.raises(ValueError, match="min_size"):
        find_frontiers(grid, min_size=-1)
    with pytest.raises(ValueError, match="resolution"):
        find_frontiers(grid, resolution=0.0)
    with pytest.raises(ValueError, match="robot_cells"):
        _core.frontiers_with_distances(grid, np.zeros((2, 3), dtype=int), 1)


def test_empty_inputs():
    grid = np.zeros((0, 5), dtype=np.int8)
    assert find_frontiers(grid, min_size=0) == []
    g = np.zeros((3, 3), dtype=np.int8)
    assert wavefront_distances(g, [], [[0, 0]]).shape == (0, 1)
    assert wavefront_distances(g, [[0, 0]], []).shape == (1, 0)


def test_downsampled_distances_on_the_big_building():
    """distance_downsample k > 1 (include/coexplore/block_graph.h) on bench/sim_bench.py's
    90 x 70 m building at 0.05 m, explored around its centre: the frontiers and goals of full
    resolution (exact reachability), every distance at least the fine one and within the
    header's measured bound (k = 4: mean 0.2 %, worst 2.3 % / 5.1 cells on this map)."""
    from scipy import ndimage
    from coexplore.sim.procedural import office_grid
    truth = office_grid(1400, 1800, 0)
    free = np.argwhere(truth == 0)
    centre = free[np.argmin(((free - [700, 900]) ** 2).sum(axis=1))]
    field = distance_field(truth, [centre])
    known = ndimage.binary_dilation(field < 700, structure=np.ones((3, 3)))
    grid = np.where(known, truth, np.int8(-1)).astype(np.int8)
    inside = np.argwhere(field < 700)
    rng = np.random.default_rng(0)
    robots = inside[rng.integers(len(inside), size=3)]
    kwargs = dict(min_size=10, footprint_radius=3.6, view_distance=40.0)
    fine_fs, fine = frontiers_with_distances(grid, robots, **kwargs)
    assert len(fine_fs) > 50 and np.isfinite(fine).sum() > 100
    for k, mean_bound in ((4, 0.005), (8, 0.01)):
        fs, coarse = frontiers_with_distances(grid, robots, downsample=k, **kwargs)
        assert [tuple(f.goal) for f in fs] == [tuple(f.goal) for f in fine_fs]
        assert (np.isfinite(coarse) == np.isfinite(fine)).all()
        m = np.isfinite(fine)
        excess = coarse[m] - fine[m]
        assert excess.min() >= -1e-9
        relative = excess / np.maximum(fine[m], 1.0)
        print(f"k = {k}: mean excess {relative.mean():.4f}, worst {relative.max():.4f} / "
              f"{excess.max():.1f} cells over {m.sum()} pairs")
        assert relative.mean() <= mean_bound
        assert (excess <= 0.025 * fine[m] + 1.5 * k).all()
