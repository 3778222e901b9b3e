"""Start poses of imported worlds (issue 15 item 2): seeded, in the largest free component, each
robot's disc clear of walls. Property test over many seeds and imported plans."""
import importlib.util
import json
from pathlib import Path

import numpy as np
import pytest
from scipy import ndimage

from coexplore.sim.world import World, WorldError
from coexplore.sim.importers import load_world

DATA = Path(__file__).resolve().parents[1] / "data"
_spec = importlib.util.spec_from_file_location("make_houseexpo_fixtures",
                                               DATA / "make_houseexpo_fixtures.py")
fixtures = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(fixtures)




def imported_worlds(tmp_path, count=6):
    rng = np.random.default_rng(11)
    for k in range(count):
        n = int(rng.integers(1, 5))
        width = float(rng.uniform(2.0, 4.0))
        door = float(rng.uniform(0.7, 1.0))
        doors = [float(rng.uniform(0.1, width - door - 0.2)) for _ in range(n)]
        plan = fixtures.comb_house(n, room_width=width, corridor=float(rng.uniform(1.0, 2.0)),
                                   room_depth=float(rng.uniform(2.0, 4.0)), door_width=door,
                                   doors=doors, wall=float(rng.uniform(0.05, 0.2)))
        path = tmp_path / f"plan{k}.json"
        path.write_text(json.dumps(plan))
        yield load_world(path, resolution=float(rng.choice([0.05, 0.1])))


def check_starts(world, starts, radius):
    free = world.free_mask
    labels, count = ndimage.label(free)
    sizes = np.bincount(labels.ravel())
    sizes[0] = 0
    largest = int(np.argmax(sizes))
    clearance = ndimage.distance_transform_edt(np.pad(free, 1))[1:-1, 1:-1] * world.resolution
    for x, y, yaw in starts:
        row, col = world.cell_of(x, y)
        assert labels[row, col] == largest
        # the disc keeps off every solid cell's square (centre distance minus a cell diagonal)
        assert clearance[row, col] - world.resolution * 2 ** 0.5 >= radius - 1e-9
        assert -np.pi <= yaw <= np.pi
    for i in range(len(starts)):
        for j in range(i):
            assert np.hypot(starts[i][0] - starts[j][0], starts[i][1] - starts[j][1]) >= 2 * radius


def test_starts_property_over_seeds_and_imported_plans(tmp_path):
    checked = 0
    for world in imported_worlds(tmp_path):
        assert world.start_component == "largest"
        for seed in range(25):
            for n, radius in ((1, 0.18), (3, 0.18), (5, 0.25)):
                try:
                    starts = world.starts_for(n, seed, robot_radius=radius)
                except WorldError as exc:
                    assert "could not find room" in str(exc)
                    continue
                assert starts == world.starts_for(n, seed, robot_radius=radius)
                check_starts(world, starts, radius)
                checked += 1
    assert checked > 300


def test_largest_component_is_enforced_and_the_test_can_fail():
    """Two free rooms, a large and a small one: 'largest' never starts in the small one, while
    'any' does for some seed (so the property above is not vacuous)."""
    grid = np.full((60, 100), 100, dtype=np.int8)
    grid[2:58, 2:70] = 0           # large room
    grid[2:40, 75:98] = 0          # small room, closed off
    small_hits = {"any": 0, "largest": 0}
    for mode in small_hits:
        world = World(name="two", path=Path("two.yaml"), grid=grid.copy(), resolution=0.1,
                      start_component=mode)
        for seed in range(40):
            for x, y, _ in world.starts_for(2, seed, robot_radius=0.18):
                small_hits[mode] += world.cell_of(x, y)[1] >= 75
    assert small_hits["largest"] == 0 and small_hits["any"] > 0


def test_no_room_in_the_largest_component_is_a_clear_error():
    grid = np.full((40, 40), 100, dtype=np.int8)
    grid[1:39, 1:4] = 0             # largest: a long 0.3 m corridor (114 cells)
    grid[10:20, 20:30] = 0          # smaller, but roomy (100 cells)
    world = World(name="narrow", path=Path("narrow.yaml"), grid=grid, resolution=0.1,
                  start_component="largest")
    with pytest.raises(WorldError, match="largest free component"):
        world.starts_for(1, 0, robot_radius=0.18)


def test_yaml_start_component_field(tmp_path):
    text = (DATA / "tiny_world.yaml").read_text()
    image = (DATA / "tiny_world.yaml").parent / "tiny_world.pgm"
    (tmp_path / "w.yaml").write_text(text.replace("tiny_world.pgm", str(image))
                                     + "\nstart_component: largest\n")
    assert load_world(tmp_path / "w.yaml").start_component == "largest"
    (tmp_path / "bad.yaml").write_text(text.replace("tiny_world.pgm", str(image))
                                       + "\nstart_component: biggest\n")
    with pytest.raises(WorldError, match="start_component"):
        load_world(tmp_path / "bad.yaml")
