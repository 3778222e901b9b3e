"""Explorable area and the map edge (issue 10, item 6; docs/evaluation.md) on test/data/outline_boxes: a
room whose furniture is drawn as 1-pixel outlines, as in Stage's bitmaps and many SLAM maps."""
import math
from pathlib import Path

import numpy as np
import pytest
from scipy import ndimage

from coexplore.sim import Episode, SimParams, load_world
from coexplore.sim.simulator import Simulator

FIXTURE = Path(__file__).resolve().parents[1] / "data" / "outline_boxes.yaml"


@pytest.fixture(scope="module")
def world():
    return load_world(FIXTURE)


def _inside_diamonds(world):
    """Free cells strictly inside the fixture's two hollow diamonds (make_outline_boxes.py)."""
    h = world.grid.shape[0]
    rows, cols = np.mgrid[0:h, 0:world.grid.shape[1]]
    image_rows = h - 1 - rows                       # map_server flips the image vertically
    inside = np.zeros(world.grid.shape, dtype=bool)
    for r, c, k in ((50, 75, 15), (25, 115, 9)):
        inside |= np.abs(image_rows - r) + np.abs(cols - c) < k
    return inside & world.free_mask


def test_explorable_is_what_rays_can_reach_not_the_insides_of_outlines(world):
    starts = [world.cell_of(x, y) for x, y, _ in world.starts]
    explorable = world.explorable_mask(starts)
    inside = _inside_diamonds(world)
    assert inside.sum() > 400
    assert not (explorable & inside).any()
    # 8-connectivity leaks into them through the diagonal gaps between the outline's pixels
    # (the bug this fixes); the hollow axis-aligned box is closed under either.
    labels, _ = ndimage.label(world.free_mask, structure=np.ones((3, 3), dtype=bool))
    leaky = np.isin(labels, [labels[r, c] for r, c in starts])
    np.testing.assert_array_equal(leaky, explorable | inside)
    h = world.grid.shape[0]
    box = world.free_mask[h - 35:h - 16, 16:35]
    assert box.all() and not leaky[h - 35:h - 16, 16:35].any()
    # Rays never enter the insides: no beam from any explorable cell reaches one.
    sim = Simulator(world, world.starts[:1], SimParams(fidelity="ideal"))
    for _ in range(3):
        sim.step(1.0)
    assert not ((sim.team_map.merged >= 0) & inside).any()


@pytest.mark.parametrize("fidelity", ["stage", "ideal"])
def test_a_complete_exploration_covers_every_explorable_cell(world, fidelity):
    s = Episode(world, "nearest", 2, 0, fidelity=fidelity).run().summary()
    assert s["completed"]
    assert s["final_coverage"] >= 0.995
    assert s["explorable_cells"] == int(world.explorable_mask().sum())


def test_the_map_edge_is_a_wall_for_rays(world):
    # The top edge is free from x = 3 to 5 m: a beam up from (4, 4.5) hits it 0.5 m away (before,
    # it had no return); one along the map's top row stops at the outline wall at x = 5 m.
    for fidelity in ("stage", "ideal"):
        sim = Simulator(world, world.starts[:1], SimParams(fidelity=fidelity))
        gx, gy = sim.frame.to_grid(4.0, 4.5)
        assert sim.caster.cast_beam(gx, gy, math.pi / 2, 10.0) == pytest.approx(0.5)
        gx, gy = sim.frame.to_grid(4.0, 4.975)
        assert sim.caster.cast_beam(gx, gy, 0.0, 10.0) == pytest.approx(1.0)
