"""Tests for coexplore.sim.world: map_server semantics, conversions, masks, starts, bad worlds."""
import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from scipy import ndimage

from coexplore.sim.world import World, WorldError
from coexplore.sim.importers import load_world, shipped_worlds, worlds_dir

DATA = Path(__file__).resolve().parents[1] / "data"
REPO = Path(__file__).resolve().parents[2]
TINY = DATA / "tiny_world.yaml"

# The fixture's image rows (top first) classified by hand: 0 -> 100, 254 -> 0, 205 -> -1.
TINY_IMAGE_ROWS = [
    [100, 100, 100, 100, 100, 100, 100, 100],
    [100, 0, 0, 0, 100, 0, -1, 100],
    [100, 0, 0, 0, 100, 0, 0, 100],
    [100, 0, 0, 0, 100, 100, 0, 100],
    [100, 0, 0, 0, 0, 100, 0, 100],
    [100, 100, 100, 100, 100, 100, 100, 100],
]


def write_world(tmp_path: Path, pixels, text: str = None, name: str = "w", fmt: str = "PNG",
                pil_mode: str = "L", **fields) -> Path:
    """Write an image and a YAML referring to it; ``fields`` override the YAML keys."""
    image_name = f"{name}.{'png' if fmt == 'PNG' else 'pgm'}"
    Image.fromarray(np.asarray(pixels, dtype=np.uint8), mode=pil_mode).save(
        tmp_path / image_name, format=fmt)
    meta = {"image": image_name, "resolution": 0.1, "origin": "[0.0, 0.0, 0.0]",
            "negate": 0, "occupied_thresh": 0.65, "free_thresh": 0.196}
    meta.update(fields)
    path = tmp_path / f"{name}.yaml"
    if text is None:
        text = "\n".join(f"{k}: {v}" for k, v in meta.items() if v is not None) + "\n"
    path.write_text(text)
    return path


def room(h: int = 10, w: int = 12) -> np.ndarray:
    """Image of a closed room: 0 (black, occupied) border, 254 (white, free) inside."""
    img = np.full((h, w), 254, dtype=np.uint8)
    img[0, :] = img[-1, :] = img[:, 0] = img[:, -1] = 0
    return img


# -- map_server semantics -------------------------------------------------------------------------

def test_tiny_pgm_fixture_is_flipped_like_map_server():
    world = load_world(TINY)
    assert world.grid.dtype == np.int8 and world.grid.shape == (6, 8)
    # Grid row 0 is the image's bottom row (origin's y), exactly like map_server.
    np.testing.assert_array_equal(world.grid, np.flipud(np.array(TINY_IMAGE_ROWS)))
    assert world.resolution == 0.5
    assert world.origin == (-1.0, 2.0, 0.0)
    assert world.starts == [(-0.25, 2.75, 0.0), (0.25, 3.25, 1.57)]
    assert world.name == "tiny_world" and world.image_path.name == "tiny_world.pgm"
    assert world.size_m == (4.0, 3.0)


def test_unknown_pixels_are_solid_not_free():
    world = load_world(TINY)
    row, col = 6 - 1 - 1, 6           # image row 1, col 6 holds 205
    assert world.grid[row, col] == -1
    assert world.solid_mask[row, col] and not world.free_mask[row, col]


def test_negate_swaps_free_and_occupied(tmp_path):
    img = room()
    plain = load_world(write_world(tmp_path, img, name="plain"))
    negated = load_world(write_world(tmp_path, img, name="neg", negate=1,
                                     starts=None))
    assert (plain.grid[0, :] == 100).all() and plain.grid[5, 5] == 0
    assert (negated.grid[0, :] == 0).all() and negated.grid[5, 5] == 100


def test_thresholds_and_trinary_classification(tmp_path):
    img = room()
    # occupancy p = (255 - v) / 255: 128 -> 0.498, 100 -> 0.608, 60 -> 0.765, 220 -> 0.137
    img[2, 2], img[2, 3], img[2, 4], img[2, 5] = 128, 100, 60, 220
    world = load_world(write_world(tmp_path, img))
    r = world.height - 1 - 2
    assert list(world.grid[r, 2:6]) == [-1, -1, 100, 0]
    # Lower occupied threshold: 128 and 100 become occupied; higher free threshold: 220 stays.
    strict = load_world(write_world(tmp_path, img, name="strict", occupied_thresh=0.45,
                                    free_thresh=0.3))
    assert list(strict.grid[r, 2:6]) == [100, 100, 100, 0]


def test_scale_mode_maps_to_ground_truth_classes(tmp_path):
    img = room()
    img[2, 2], img[2, 3] = 100, 200   # p = 0.608 -> scale ~ 91 (occupied); p = 0.216 -> ~4 (free)
    world = load_world(write_world(tmp_path, img, mode="scale"))
    r = world.height - 1 - 2
    assert list(world.grid[r, 2:4]) == [100, 0]
    assert set(np.unique(world.grid)) <= {-1, 0, 100}


def test_rgba_png_with_transparent_pixels(tmp_path):
    img = np.zeros((10, 12, 4), dtype=np.uint8)
    img[..., :3] = room()[..., None]
    img[..., 3] = 255
    img[3, 3] = (150, 150, 150, 0)   # grey and transparent -> unknown in both modes
    img[4, 4] = (255, 255, 255, 0)   # white stays free even when transparent (map_server)
    world = load_world(write_world(tmp_path, img, pil_mode="RGBA"))
    assert world.grid[world.height - 1 - 3, 3] == -1
    assert world.grid[world.height - 1 - 4, 4] == 0
    assert world.grid[0, 0] == 100


def test_binary_pgm_and_relative_image_path(tmp_path):
    (tmp_path / "maps").mkdir()
    path = write_world(tmp_path / "maps", room(), name="bin", fmt="PPM")
    world = load_world(str(path))
    assert world.grid[0, 0] == 100 and world.grid[5, 5] == 0
    assert world.image_path == tmp_path / "maps" / "bin.pgm"


# -- coordinates ----------------------------------------------------------------------------------

def hand_world(grid, resolution=0.25, origin=(0.0, 0.0, 0.0), starts=()) -> World:
    return World(name="hand", path=Path("hand.yaml"), grid=np.asarray(grid, dtype=np.int8),
                 resolution=resolution, origin=origin, starts=list(starts))


@pytest.mark.parametrize("origin", [(0.0, 0.0, 0.0), (-3.2, 1.7, 0.0), (2.0, -1.0, 0.6)])
def test_cell_point_round_trip(origin):
    world = hand_world(np.zeros((7, 9)), resolution=0.05, origin=origin)
    rows, cols = np.indices(world.grid.shape)
    xs, ys = world.point_of(rows, cols)
    back_r, back_c = world.cell_of(xs, ys)
    np.testing.assert_array_equal(back_r, rows)
    np.testing.assert_array_equal(back_c, cols)
    for r, c in [(0, 0), (6, 8), (3, 4)]:
        x, y = world.point_of(r, c)
        assert isinstance(x, float)
        assert world.cell_of(x, y) == (r, c)


def test_cell_of_uses_origin_and_row_is_y():
    world = hand_world(np.zeros((4, 6)), resolution=0.5, origin=(-1.0, 2.0, 0.0))
    assert world.cell_of(-0.99, 2.01) == (0, 0)
    assert world.cell_of(-1.0 + 0.5 * 5 + 0.25, 2.0 + 0.5 * 3 + 0.1) == (3, 5)
    assert world.cell_of(-1.01, 2.0) == (0, -1)            # left of the map: out of bounds
    assert not world.in_bounds(*world.cell_of(-1.01, 2.0))
    assert world.point_of(0, 0) == (-0.75, 2.25)
    # y grows with the row index: the point one cell above is one row up.
    assert world.cell_of(-0.75, 2.75) == (1, 0)


def test_rotated_origin_point_of():
    world = hand_world(np.zeros((4, 4)), resolution=1.0, origin=(1.0, 1.0, math.pi / 2))
    x, y = world.point_of(0, 0)       # cell centre (0.5, 0.5) rotated by 90 degrees
    assert x == pytest.approx(0.5) and y == pytest.approx(1.5)


# -- explorable mask ------------------------------------------------------------------------------

def test_explorable_mask_on_hand_made_map():
    o, f, u = 100, 0, -1
    grid = [
        [o, o, o, o, o, o, o],
        [o, f, f, o, f, f, o],
        [o, f, f, o, f, u, o],
        [o, o, o, f, o, o, o],   # (3, 3) touches (2, 2) and (2, 4) only diagonally
        [o, f, o, o, o, f, o],
        [o, o, o, o, o, o, o],
    ]
    world = hand_world(grid)
    mask = world.explorable_mask([(1, 1)])
    expected = np.zeros((6, 7), dtype=bool)
    # 4-connected, as a ray: the diagonal-only cell (3, 3) and the room beyond it are not reached.
    for cell in [(1, 1), (1, 2), (2, 1), (2, 2)]:
        expected[cell] = True
    np.testing.assert_array_equal(mask, expected)
    # A second, isolated start adds its own component; unknown cells never count.
    both = world.explorable_mask([(1, 1), (4, 5)])
    assert both[4, 5] and not both[4, 1] and not both[2, 5] and not both[3, 3]
    right = world.explorable_mask([(1, 4)])
    assert right[1, 4] and right[1, 5] and right[2, 4] and not right[3, 3]
    with pytest.raises(WorldError, match="not free"):
        world.explorable_mask([(0, 0)])
    with pytest.raises(WorldError, match="outside"):
        world.explorable_mask([(9, 9)])


def test_explorable_mask_defaults_to_file_starts():
    world = load_world(TINY)
    mask = world.explorable_mask()
    assert mask.sum() == 13               # the 4 x 3 room plus the cell at (1, 4)
    assert not mask[:, 5:].any()          # the right-hand pocket is not connected


# -- starts ---------------------------------------------------------------------------------------

def test_starts_for_given_starts():
    world = load_world(TINY)
    assert world.starts_for(1) == [(-0.25, 2.75, 0.0)]
    assert world.starts_for(2) == world.starts
    with pytest.raises(WorldError, match=r"tiny_world.yaml.*'starts'.*3 robots.*only 2"):
        world.starts_for(3)
    with pytest.raises(WorldError, match="positive integer"):
        world.starts_for(0)


def test_generated_starts_are_seeded_spaced_and_clear():
    grid = np.zeros((120, 140), dtype=np.int8)       # 6 x 7 m at 0.05 m
    grid[[0, -1], :] = 100
    grid[:, [0, -1]] = 100
    grid[40:80, 60:64] = 100                         # a wall segment in the middle
    world = hand_world(grid, resolution=0.05)
    a = world.starts_for(5, np.random.default_rng(3))
    b = world.starts_for(5, 3)
    assert a == b                                     # same seed, same poses
    assert a != world.starts_for(5, 4)                # another seed moves the group
    assert len({yaw for _, _, yaw in a}) == 1
    clearance = ndimage.distance_transform_edt(world.free_mask) * world.resolution
    for i, (x, y, _) in enumerate(a):
        r, c = world.cell_of(x, y)
        assert world.free_mask[r, c] and clearance[r, c] >= 0.3
        for x2, y2, _ in a[i + 1:]:
            assert math.hypot(x - x2, y - y2) >= 1.0 - 1e-9
    # Nearest lattice points first: the group is compact (all within 1.5 spacings of robot 0).
    assert max(math.hypot(x - a[0][0], y - a[0][1]) for x, y, _ in a) <= 1.5 + 1e-9
    assert world.explorable_mask([world.cell_of(x, y) for x, y, _ in a]).sum() \
        == world.free_mask.sum()


def test_generated_starts_fail_when_there_is_no_room():
    grid = np.full((30, 30), 100, dtype=np.int8)
    grid[5:25, 5:25] = 0                              # 1 x 1 m room at 0.05 m
    world = hand_world(grid, resolution=0.05)
    assert len(world.starts_for(1, 0)) == 1
    with pytest.raises(WorldError, match="room for 4 robots"):
        world.starts_for(4, 0)


# -- bad worlds -----------------------------------------------------------------------------------

def expect_error(path, *fragments):
    with pytest.raises(WorldError) as info:
        load_world(path)
    message = str(info.value)
    for fragment in (str(path),) + fragments:
        assert fragment in message, message
    assert isinstance(info.value, ValueError)


def test_missing_image_field(tmp_path):
    expect_error(write_world(tmp_path, room(), image=None), "'image'", "missing")


def test_missing_image_file(tmp_path):
    path = write_world(tmp_path, room(), image="nowhere.png")
    expect_error(path, "'image'", "nowhere.png", "not found")


def test_unreadable_image(tmp_path):
    (tmp_path / "garbage.png").write_bytes(b"this is not an image at all")
    expect_error(write_world(tmp_path, room(), image="garbage.png"), "'image'", "cannot read")


def test_missing_resolution(tmp_path):
    expect_error(write_world(tmp_path, room(), resolution=None), "'resolution'", "missing")


@pytest.mark.parametrize("value", ["0", "-0.05", "abc", "[0.05]"])
def test_bad_resolution(tmp_path, value):
    expect_error(write_world(tmp_path, room(), resolution=value), "'resolution'")


def test_missing_or_bad_origin(tmp_path):
    expect_error(write_world(tmp_path, room(), name="a", origin=None), "'origin'", "missing")
    expect_error(write_world(tmp_path, room(), name="b", origin="[1, x, 0]"), "'origin'")


def test_bad_thresholds_and_mode(tmp_path):
    expect_error(write_world(tmp_path, room(), name="a", free_thresh=0.9), "free_thresh")
    expect_error(write_world(tmp_path, room(), name="b", mode="fancy"), "'mode'", "fancy")
    expect_error(write_world(tmp_path, room(), name="c", negate=2), "'negate'")


def test_start_inside_obstacle(tmp_path):
    path = write_world(tmp_path, room(), starts="[[0.55, 0.55, 0], [0.05, 0.55, 0]]")
    expect_error(path, "'starts[1]'", "inside an obstacle")


def test_start_in_unknown_space(tmp_path):
    img = room()
    img[-2, 1] = 205                                   # image bottom-left inner pixel
    path = write_world(tmp_path, img, starts="[[0.15, 0.15, 0]]")
    expect_error(path, "'starts[0]'", "unknown space")


def test_start_outside_map(tmp_path):
    path = write_world(tmp_path, room(), starts="[[0.55, 0.55, 0], [5.0, 0.5, 0]]")
    expect_error(path, "'starts[1]'", "outside the map")
    path = write_world(tmp_path, room(), name="neg", starts="[[-0.01, 0.5, 0]]")
    expect_error(path, "'starts[0]'", "outside the map")


def test_malformed_starts(tmp_path):
    expect_error(write_world(tmp_path, room(), name="a", starts="[[1.0]]"), "'starts[0]'")
    expect_error(write_world(tmp_path, room(), name="b", starts="3"), "'starts'")


def test_more_robots_than_starts(tmp_path):
    world = load_world(write_world(tmp_path, room(), starts="[[0.55, 0.55, 0]]"))
    with pytest.raises(WorldError, match=r"w\.yaml.*'starts'.*2 robots"):
        world.starts_for(2)


def test_no_free_space(tmp_path):
    expect_error(write_world(tmp_path, np.zeros((8, 8))), "no free space")
    expect_error(write_world(tmp_path, np.full((8, 8), 205), name="grey"), "no free space")


def test_not_a_mapping_and_invalid_yaml(tmp_path):
    expect_error(write_world(tmp_path, room(), name="a", text="- just\n- a list\n"), "mapping")
    expect_error(write_world(tmp_path, room(), name="b", text="image: [unclosed\n"), "YAML")


def test_unknown_world_name():
    with pytest.raises(WorldError, match=r"unknown world 'atlantis'.*maze"):
        load_world("atlantis")


# -- shipped worlds -------------------------------------------------------------------------------

SIZES = {"maze": ((22.0, 24.0), (18.0, 20.0)), "office": ((19.0, 21.0), (19.0, 21.0)),
         "open": ((19.0, 21.0), (19.0, 21.0))}


def test_shipped_world_names():
    assert set(SIZES) <= set(shipped_worlds())
    assert worlds_dir() == REPO / "worlds"


@pytest.mark.parametrize("name", sorted(SIZES))
def test_shipped_world_loads_with_expected_shape(name):
    world = load_world(name)
    assert world.path == REPO / "worlds" / f"{name}.yaml"
    assert load_world(REPO / "worlds" / f"{name}.yaml").grid.tobytes() == world.grid.tobytes()
    assert world.resolution == 0.05 and world.origin == (0.0, 0.0, 0.0)
    (w_lo, w_hi), (h_lo, h_hi) = SIZES[name]
    width, height = world.size_m
    assert w_lo <= width <= w_hi and h_lo <= height <= h_hi
    assert set(np.unique(world.grid)) == {0, 100}
    # Outer walls closed: the border is solid, and every free cell is explorable from the starts.
    solid = world.solid_mask
    assert solid[[0, -1], :].all() and solid[:, [0, -1]].all()
    starts = world.starts_for(8)
    assert len(world.starts) >= 8
    explorable = world.explorable_mask([world.cell_of(x, y) for x, y, _ in starts])
    np.testing.assert_array_equal(explorable, world.free_mask)
    # Starts are 1 m apart-ish and well clear of walls.
    clearance = ndimage.distance_transform_edt(world.free_mask) * world.resolution
    for i, (x, y, _) in enumerate(world.starts):
        assert clearance[world.cell_of(x, y)] >= 0.3
        for x2, y2, _ in world.starts[i + 1:]:
            assert math.hypot(x - x2, y - y2) >= 0.9
    # No diagonal leaks: no 2x2 window holds exactly two free cells on a diagonal.
    f = world.free_mask
    a, b, c, d = f[:-1, :-1], f[:-1, 1:], f[1:, :-1], f[1:, 1:]
    assert not ((a & d & ~b & ~c) | (b & c & ~a & ~d)).any()


@pytest.mark.parametrize("name", ["maze", "office"])
def test_walls_are_at_least_two_cells_thick_and_loops_exist(name):
    world = load_world(name)
    solid = world.solid_mask
    # Every solid cell belongs to some fully solid 2x2 block.
    block = solid[:-1, :-1] & solid[:-1, 1:] & solid[1:, :-1] & solid[1:, 1:]
    covered = np.zeros_like(solid)
    covered[:-1, :-1] |= block
    covered[:-1, 1:] |= block
    covered[1:, :-1] |= block
    covered[1:, 1:] |= block
    assert (covered == solid).all()
    # Several paths: some walls are islands (not attached to the outer wall), i.e. loops exist.
    _, n_wall_pieces = ndimage.label(solid, structure=np.ones((3, 3)))
    assert n_wall_pieces >= 2


def test_office_has_many_rooms_with_wide_doors():
    world = load_world("office")
    free = world.free_mask
    # Doors are >= 0.8 m: eroding free space by a 0.7 m square keeps every room connected.
    k = int(round(0.7 / world.resolution))
    wide = ndimage.binary_erosion(free, structure=np.ones((k, k)))
    _, n_wide = ndimage.label(wide, structure=np.ones((3, 3)))
    assert n_wide == 1
    # Closing 1 m gaps separates the rooms: many small regions appear.
    closed = ndimage.binary_erosion(free, structure=np.ones((21, 21)))
    _, n_rooms = ndimage.label(closed, structure=np.ones((3, 3)))
    assert n_rooms >= 20


def test_open_world_has_scattered_small_obstacles():
    world = load_world("open")
    inner = world.solid_mask[10:-10, 10:-10]
    labels, n = ndimage.label(inner, structure=np.ones((3, 3)))
    assert n >= 20
    sizes = ndimage.sum(inner, labels, range(1, n + 1)) * world.resolution ** 2
    assert sizes.max() <= 1.0                          # every obstacle under 1 m^2
    assert world.free_mask.mean() > 0.9


def test_generator_reproduces_the_shipped_files(tmp_path):
    spec = importlib.util.spec_from_file_location("generate_worlds",
                                                  REPO / "worlds" / "generate_worlds.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    assert module.main(["--out", str(tmp_path)]) == 0
    for name in SIZES:
        for suffix in (".png", ".yaml"):
            assert (tmp_path / f"{name}{suffix}").read_bytes() == \
                (REPO / "worlds" / f"{name}{suffix}").read_bytes(), f"{name}{suffix} is stale"
