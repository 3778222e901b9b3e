"""coexplore._core's TrailSet and FrontierCycle's trail (frontier_node's ~trail_spacing), against
numpy references on random inputs: the cells of a trail, and the grid the cycle plans on."""
import math

import numpy as np
import pytest

from coexplore._core import FrontierCycle, TrailSet

OCCUPIED = 100


def reference_cells(points, resolution, origin, shape):
    """The distinct in-grid (row, col) cells of ``points``, in the order of their first point."""
    out, seen = [], set()
    for x, y in points:
        cell = (math.floor((y - origin[1]) / resolution), math.floor((x - origin[0]) / resolution))
        if 0 <= cell[0] < shape[0] and 0 <= cell[1] < shape[1] and cell not in seen:
            seen.add(cell)
            out.append(cell)
    return np.array(out, dtype=np.int64).reshape(-1, 2)


def naively_cleared(grid, centres, radius):
    """``grid`` with every occupied cell within ``radius`` cells of a centre set free."""
    out = grid.copy()
    rows, cols = np.indices(grid.shape)
    for r, c in centres:
        near = (rows - r) ** 2 + (cols - c) ** 2 <= radius * radius
        out[near & (grid >= 65)] = 0
    return out


@pytest.mark.parametrize("seed", range(8))
def test_trail_cells_are_the_distinct_cells_of_its_points(seed):
    rng = np.random.default_rng(seed)
    spacing = rng.uniform(0.02, 0.2)
    trails = TrailSet(spacing)
    assert trails.spacing == spacing
    points = rng.uniform(-1.0, 6.0, (3000, 2))
    kept = [bool(trails.add(float(x), float(y))) for x, y in points]
    assert len(trails) == sum(kept) == len(trails.points())
    squares = {(math.floor(x / spacing), math.floor(y / spacing)) for x, y in points}
    assert len(trails) == len(squares)
    resolution, origin = rng.uniform(0.03, 0.1), tuple(rng.uniform(-0.5, 0.5, 2))
    shape = (int(rng.integers(20, 120)), int(rng.integers(20, 120)))
    got = trails.cells(resolution, origin, shape)
    np.testing.assert_array_equal(got, reference_cells(trails.points(), resolution, origin, shape))
    # the marks of one call leave no trace in the next, of another shape
    np.testing.assert_array_equal(trails.cells(resolution, origin, (shape[0] // 2, shape[1] + 7)),
                                  reference_cells(trails.points(), resolution, origin,
                                                  (shape[0] // 2, shape[1] + 7)))


@pytest.mark.parametrize("seed", range(6))
def test_the_cycle_frees_the_occupied_cells_around_robots_and_trail(seed):
    rng = np.random.default_rng(100 + seed)
    h, w = int(rng.integers(30, 70)), int(rng.integers(30, 70))
    grid = np.where(rng.random((h, w)) < 0.3, OCCUPIED, 0).astype(np.int8)
    grid[rng.random((h, w)) < 0.1] = -1
    radius = float(rng.uniform(1.0, 4.5))
    cycle = FrontierCycle(min_size=3, footprint_radius=2.0, robot_clear_radius=radius)
    robots = np.column_stack([rng.integers(0, h, 2), rng.integers(0, w, 2)])
    trail = np.column_stack([rng.integers(0, h, 40), rng.integers(0, w, 40)])
    got = cycle.cleared(grid, robots, trail)
    np.testing.assert_array_equal(got, naively_cleared(grid, np.vstack([robots, trail]), radius))
    np.testing.assert_array_equal(cycle.cleared(grid, robots),
                                  naively_cleared(grid, robots, radius))
    cycle.run(grid, robots, trail=trail)   # runs on it


def test_a_trail_through_a_stale_body_opens_the_door_for_planning():
    # a wall with a door the robot went through, a ring of its mapped body left in the door
    grid = np.zeros((40, 60), dtype=np.int8)
    grid[:, 40:] = -1
    grid[0, :40] = grid[-1, :40] = grid[:, 0] = OCCUPIED
    grid[:, 20] = OCCUPIED
    grid[15:25, 20] = 0
    for a in np.linspace(0.0, 2 * math.pi, 48, endpoint=False):
        grid[int(round(20 + 3.6 * math.sin(a))), int(round(20 + 3.6 * math.cos(a)))] = OCCUPIED
    robot = np.array([[20, 8]])   # behind the door, away from its body's ring
    cycle = FrontierCycle(min_size=3, footprint_radius=3.6, robot_clear_radius=5.0)
    _, without = cycle.run(grid, robot)
    _, with_trail = cycle.run(grid, robot, trail=np.array([[20, 20]]))
    assert not np.isfinite(without).any()
    assert np.isfinite(with_trail).all() and with_trail.size > 0


def test_bad_input_is_named():
    with pytest.raises(ValueError, match="trail spacing"):
        TrailSet(0.0)
    with pytest.raises(ValueError, match="robot_clear_radius"):
        FrontierCycle(min_size=3, robot_clear_radius=-1.0)
    cycle = FrontierCycle(min_size=3, footprint_radius=2.0, robot_clear_radius=3.0)
    grid = np.zeros((10, 10), dtype=np.int8)
    with pytest.raises(ValueError, match=r"trail\[1\]"):
        cycle.run(grid, np.array([[5, 5]]), trail=np.array([[1, 1], [10, 2]]))
    trails = TrailSet(0.05)
    with pytest.raises(ValueError, match="resolution"):
        trails.cells(0.0, (0.0, 0.0), (10, 10))
    with pytest.raises(ValueError, match="origin"):
        trails.cells(0.05, (0.0,), (10, 10))
