"""place_grid: a SLAM map with its own size, origin (rotated too) and resolution read on another
grid, checked against a per-cell reference that maps each target cell centre into the source."""
import math

import numpy as np
import pytest

from coexplore.ros.conversions import GridGeometry, place_grid


def reference(grid, src, dst):
    out = np.full((dst.height, dst.width), -1, np.int8)
    for r in range(dst.height):
        for c in range(dst.width):
            u, v = (c + 0.5) * dst.resolution, (r + 0.5) * dst.resolution
            t = dst.origin[2]
            x = dst.origin[0] + math.cos(t) * u - math.sin(t) * v
            y = dst.origin[1] + math.sin(t) * u + math.cos(t) * v
            s = src.origin[2]
            dx, dy = x - src.origin[0], y - src.origin[1]
            sc = math.floor((math.cos(s) * dx + math.sin(s) * dy) / src.resolution)
            sr = math.floor((-math.sin(s) * dx + math.cos(s) * dy) / src.resolution)
            if 0 <= sc < src.width and 0 <= sr < src.height:
                out[r, c] = grid[sr, sc]
    return out


@pytest.mark.parametrize("seed", range(6))
def test_place_grid_matches_the_reference(seed):
    rng = np.random.default_rng(seed)
    src = GridGeometry(int(rng.integers(5, 30)), int(rng.integers(5, 30)),
                       float(rng.choice([0.05, 0.1])),
                       (float(rng.uniform(-2, 2)), float(rng.uniform(-2, 2)),
                        float(rng.choice([0.0, rng.uniform(-3, 3)]))))
    dst = GridGeometry(int(rng.integers(5, 30)), int(rng.integers(5, 30)), 0.05,
                       (float(rng.uniform(-1, 1)), float(rng.uniform(-1, 1)), 0.0))
    grid = rng.choice(np.array([-1, 0, 100], np.int8), size=(src.height, src.width))
    assert np.array_equal(place_grid(grid, src, dst), reference(grid, src, dst))


def test_a_shifted_slam_map_lands_on_the_world_cells():
    # slam_toolbox's map: origin (1.0, 2.0), 4 x 3 cells at 0.5 m; the world: origin 0, 0.5 m
    src = GridGeometry(4, 3, 0.5, (1.0, 2.0, 0.0))
    world = GridGeometry(8, 8, 0.5, (0.0, 0.0, 0.0))
    grid = np.arange(12, dtype=np.int8).reshape(3, 4)
    placed = place_grid(grid, src, world)
    assert np.array_equal(placed[4:7, 2:6], grid)
    placed[4:7, 2:6] = -1
    assert (placed == -1).all()


def test_the_same_geometry_is_returned_unchanged():
    g = GridGeometry(3, 2, 0.05, (0.0, 0.0, 0.0))
    grid = np.zeros((2, 3), np.int8)
    assert place_grid(grid, g, g) is grid


def test_a_robot_map_in_its_own_frame_lands_where_its_frame_sits():
    """map_merge_node's placement: a robot map in <robot>/map, which sits at the robot's initial
    pose in `world` (world_frames' static tf): a cell at robot-frame point p lands on the world
    cell of pose * p."""
    from coexplore.ros.map_merge_node import in_frame
    src = GridGeometry(40, 30, 0.1, (-1.0, -0.5, 0.0))
    pose = (3.0, 2.0, math.pi / 2)
    grid = np.full((30, 40), 0, np.int8)
    grid[10, 25] = 100                      # robot-frame centre (1.55, 0.55)
    world = GridGeometry(120, 120, 0.05, (0.0, 0.0, 0.0))
    placed = place_grid(grid, in_frame(src, pose), world)
    px, py = 1.55, 0.55                     # rotated by 90 degrees and shifted by (3, 2)
    wx, wy = 3.0 - py, 2.0 + px
    assert placed[int(wy / 0.05), int(wx / 0.05)] == 100
    hits = np.argwhere(placed == 100)
    assert len(hits) == 4                   # one 0.1 m cell = 2 x 2 world cells
    assert np.allclose(hits.mean(axis=0) * 0.05 + 0.025, (wy, wx), atol=0.05)
