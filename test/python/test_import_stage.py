"""Stage worldfile importer (issue 15 item 1): the syntax (include, define, entities, tuples),
Stage's geometry rules (bitmap cropped and stretched to the model's size, blocks, default blocks,
boundary, zones), robots' poses as starts, and malformed files."""
import math
import shutil
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from coexplore.sim.importers.stage_worldfile import parse_worldfile
from coexplore.sim.world import WorldError
from coexplore.sim.importers import load_world

DATA = Path(__file__).resolve().parents[1] / "data"


def test_rooms_fixture_geometry_and_starts():
    world = load_world(DATA / "stage_rooms.world")
    assert world.resolution == 0.05 and world.origin == pytest.approx((-4.0, -5.0, 0.0))
    assert world.size_m == pytest.approx((11.0, 6.0))          # the occupied pixels, stretched
    assert world.starts == [pytest.approx((-2.0, -2.5, math.pi / 2)),
                            pytest.approx((4.0, -3.0, -math.pi / 2))]
    assert world.meta["format"] == "stage" and world.meta["bitmaps"] == ["stage_rooms.png"]
    assert [p.name for p in world.inputs] == ["stage_rooms.world", "stage_defs.inc",
                                              "stage_rooms.png"]
    solid = lambda x, y: not world.is_free_point(x, y)           # noqa: E731
    # outer wall: 2 px = 0.22 m in x, 0.2 m in y
    assert solid(-3.9, -2.0) and not solid(-3.7, -2.0)
    assert solid(0.0, 0.9) and not solid(0.0, 0.7)
    # inner wall at x 1.5..1.72 with its door at y -3.5..-2.5
    assert solid(1.6, -1.0) and solid(1.6, -4.0) and not solid(1.6, -3.0)
    # the block is in the top-left room (the bitmap's top row is the world's largest y)
    assert solid(-2.3, 0.0) and not solid(-2.3, -4.0)
    # furniture: the crate's default block (0.5 m square), the rotated table block; no zone
    assert solid(3.0, -1.0) and solid(3.2, -0.8) and not solid(3.3, -0.7)
    assert solid(5.0, -1.0) and solid(5.25, -0.75) and not solid(5.4, -1.4)
    assert not solid(-1.0, -3.0)
    # both robots are in the one free component, which the door connects
    from scipy import ndimage
    labels, count = ndimage.label(world.free_mask)
    cells = [world.cell_of(x, y) for x, y, _ in world.starts]
    assert labels[cells[0]] == labels[cells[1]] != 0


def test_resolution_option_and_bitmap_orientation(tmp_path):
    coarse = load_world(DATA / "stage_rooms.world", resolution=0.1)
    assert coarse.grid.shape == (60, 110)
    with pytest.raises(WorldError, match="wall thickness applies to HouseExpo"):
        load_world(DATA / "stage_rooms.world", wall_thickness=0.1)
    with pytest.raises(WorldError, match="resolution"):
        load_world(DATA / "stage_rooms.world", resolution=-1)


def write(tmp_path, text, name="w.world", bitmap=True):
    if bitmap:
        shutil.copy(DATA / "stage_rooms.png", tmp_path / "stage_rooms.png")
    path = tmp_path / name
    path.write_text(text)
    return path


def test_syntax_macros_override_and_chain(tmp_path):
    path = write(tmp_path, """
# a comment with ( brackets ) and "quotes"
define base model ( size [ 1 1 1 ] color "red" )
define mid base ( size [ 2 2 ] )
define bot position ( size [0.3 0.3] )
define fancybot bot ( name "fancy" )
mid( name "m" pose [ 1 2 0 30 ] )
mid( size [ 3 3 3 ] )
fancybot( pose [ -2 -2 0 0 ] )
model( bitmap "stage_rooms.png" size [ 10 10 1 ] )
""")
    props, entities, files = parse_worldfile(path)
    m, m2, robot, plan = entities
    assert (m.type, m.base, m.macros) == ("mid", "model", ["mid", "base"])
    assert m.get("size") == [2.0, 2.0] and m.get("color") == "red" and m.get("name") == "m"
    assert m2.get("size") == [3.0, 3.0, 3.0]
    assert robot.base == "position" and robot.get("name") == "fancy"
    assert plan.get("bitmap") == "stage_rooms.png"
    world = load_world(path)
    assert len(world.starts) == 1
    # the rotated 2 x 2 m model at (1, 2): its centre and a point 1.2 m along its 30 degree axis
    assert not world.is_free_point(1.0, 2.0)
    assert not world.is_free_point(1.0 + 0.95 * math.cos(math.radians(30)),
                                   2.0 + 0.95 * math.sin(math.radians(30)))


def test_stage3_poses_units_and_nested_models(tmp_path):
    path = write(tmp_path, """
unit_length "cm"
unit_angle "radians"
model( bitmap "stage_rooms.png" size [ 1100 600 ] pose [ 150 -200 0 ] )
model( pose [ 300 -100 0 ] size [ 50 50 ] model( pose [ 100 0 0 ] size [ 20 20 ] ) )
position( pose [ -200 -250 1.0 ] )
""")
    world = load_world(path)
    assert world.size_m == pytest.approx((11.0, 6.0))
    assert world.starts == [pytest.approx((-2.0, -2.5, 1.0))]      # Stage 3 [x y a], radians
    assert not world.is_free_point(3.0, -1.0)                     # parent 0.5 m box
    assert not world.is_free_point(4.0, -1.0)                     # child 1 m to its right
    assert world.is_free_point(3.6, -1.0)


def test_includes_resolve_against_the_main_world_file(tmp_path):
    (tmp_path / "incs").mkdir()
    (tmp_path / "incs" / "a.inc").write_text('include "incs/b.inc"\n')
    (tmp_path / "incs" / "b.inc").write_text("define plan model ( boundary 1 )\n")
    path = write(tmp_path, 'include "incs/a.inc"\nplan( bitmap "stage_rooms.png" size [11 6] )\n')
    world = load_world(path)
    assert [p.name for p in world.inputs] == ["w.world", "a.inc", "b.inc", "stage_rooms.png"]
    (tmp_path / "incs" / "b.inc").write_text('include "incs/a.inc"\n')
    with pytest.raises(WorldError, match="nested more than"):
        load_world(path)


def test_boundary_closes_a_bitmap_without_a_frame(tmp_path):
    img = np.full((20, 20), 255, dtype=np.uint8)
    img[0, 0] = img[-1, -1] = 0                 # two corner pixels span the bbox
    Image.fromarray(img).save(tmp_path / "open.png")
    open_world = write(tmp_path, 'model( bitmap "open.png" size [4 4] )\n', "a.world", False)
    closed = write(tmp_path, 'model( bitmap "open.png" size [4 4] boundary 1 )\n', "b.world",
                   False)
    a, b = load_world(open_world), load_world(closed)
    assert a.free_mask[:, 0].sum() > 30             # no frame: the left column is free
    assert not b.free_mask[:, 0].any() and not b.free_mask[0, :].any()
    assert not b.free_mask[:, -1].any() and not b.free_mask[-1, :].any()
    assert b.free_mask[1:-1, 1:-1].sum() > 0.9 * 78 * 78


def test_first_channel_threshold_like_stage(tmp_path):
    img = np.zeros((10, 10, 3), dtype=np.uint8)
    img[:, :, 0] = 200                              # red > 127: blank for Stage, whatever G, B
    img[0, 0] = img[-1, -1] = (0, 255, 255)         # red 0: occupied
    img[4:6, 4:6] = (127, 0, 0)                     # exactly the threshold: occupied
    Image.fromarray(img).save(tmp_path / "rgb.png")
    world = load_world(write(tmp_path, 'model( bitmap "rgb.png" size [1 1] )\n', "c.world",
                             False), resolution=0.1)
    assert world.grid.shape == (10, 10)
    assert (~world.free_mask).sum() == 6


@pytest.mark.parametrize("name, text", [
    ("stage_missing_bitmap.world", "field 'bitmap' of floorplan 'rooms': file"),
    ("stage_bad_pose.world", "stage_bad_pose.world:18: field 'pose' of bot 'r1'"),
    ("stage_unclosed.world", "missing ')'"),
    ("stage_bad_include.world", "stage_bad_include.world:2: cannot read"),
    ("stage_robot_in_wall.world", "field 'pose' of bot 'r0': (-4, -2.5) is inside a wall"),
    ("stage_no_floorplan.world", "no floorplan"),
])
def test_malformed_fixtures(name, text):
    with pytest.raises(WorldError) as info:
        load_world(DATA / name)
    message = str(info.value)
    assert text in message and name in message and "\n" not in message


@pytest.mark.parametrize("text, error", [
    ('model( size [ 1 "a" ] )', "field 'size' of model"),
    ('model( size [ 0 1 ] )', "must be positive"),
    ('model( pose [ 1 2 3 4 5 ] )', "field 'pose' of model"),
    ('model( size [ 1 1 ]', "missing ')'"),
    ('model( size [ 1 1 )', "missing ']' in property 'size'"),
    ('model( size [ 1 name ] )', "expected numbers or strings"),
    ('model( size )', "property 'size' has no value"),
    ('model( size name )', "expected a number, a quoted string"),
    ('model( bitmap 3 )', "expected an image file name"),
    ('include', "incomplete include"),
    ('include foo', "expected a quoted file name"),
    ('define a ( )', "macro definition"),
    ('define a b ( )\ndefine b a ( )\na( )', "macros nested more than"),
    ('unit_length "furlong"', "unit_length"),
    ('model( obstacle_return "yes" )', "obstacle_return"),
    ('model( block( points 2 ) )', "field 'points'"),
    ('model( block( points 3 point[0] [0 0] point[1] [1 0] ) )', "point[2]"),
    ('model( size [1 1] ) %', "unexpected character"),
    ('model( size [ 1e400 1 ] )', "field 'size'"),
])
def test_bad_syntax_and_values(tmp_path, text, error):
    path = write(tmp_path, text + "\n", bitmap=False)
    with pytest.raises(WorldError) as info:
        load_world(path)
    assert error in str(info.value) and "w.world" in str(info.value)


def test_bad_bitmap_file(tmp_path):
    (tmp_path / "junk.png").write_bytes(b"not a png")
    path = write(tmp_path, 'model( bitmap "junk.png" size [1 1] )\n', bitmap=False)
    with pytest.raises(WorldError, match="cannot read"):
        load_world(path)


def test_real_stage_worlds_if_present():
    """rtv/Stage's own worlds, when a checkout is at $STAGE_WORLDS (not shipped: not our files)."""
    import os
    root = os.environ.get("STAGE_WORLDS")
    if not root:
        pytest.skip("set STAGE_WORLDS to a checkout of rtv/Stage's worlds/ to run")
    world = load_world(Path(root) / "simple.world", resolution=0.1)
    assert len(world.starts) == 2 and world.free_mask.mean() > 0.5


def test_sweep_inputs_digest_follows_includes_and_bitmaps(tmp_path):
    """A sweep reruns a Stage world whose include or bitmap changed (runner._world_digest)."""
    from coexplore.evaluation.runner import _world_digest
    (tmp_path / "defs.inc").write_text("define plan model ( boundary 1 )\n")
    path = write(tmp_path, 'include "defs.inc"\nplan( bitmap "stage_rooms.png" size [11 6] )\n')
    first = _world_digest(str(path))
    (tmp_path / "defs.inc").write_text("define plan model ( boundary 1 )  # edited\n")
    second = _world_digest(str(path))
    img = np.asarray(Image.open(tmp_path / "stage_rooms.png")).copy()
    img[40, 40] = 0
    Image.fromarray(img).save(tmp_path / "stage_rooms.png")
    assert len({first, second, _world_digest(str(path))}) == 3


def test_random_corruptions_give_a_world_or_a_world_error(tmp_path):
    """Fuzz: the fixture world with tokens deleted, duplicated or swapped for junk gives either a
    World or a WorldError naming a file (never another exception)."""
    import re
    rng = np.random.default_rng(3)
    shutil.copy(DATA / "stage_rooms.png", tmp_path / "stage_rooms.png")
    shutil.copy(DATA / "stage_defs.inc", tmp_path / "stage_defs.inc")
    tokens = re.findall(r'"[^"]*"|[^\s]+|\s+', (DATA / "stage_rooms.world").read_text())
    junk = ["(", ")", "[", "]", '"x"', "-1e999", "0", "define", "include", "model", "bitmap",
            "pose", "point[9]", "nan", "#"]
    for trial in range(60):
        mutated = list(tokens)
        for _ in range(int(rng.integers(1, 4))):
            i = int(rng.integers(len(mutated)))
            choice = rng.random()
            if choice < 0.4:
                mutated[i] = ""
            elif choice < 0.7:
                mutated[i] = " " + junk[int(rng.integers(len(junk)))] + " "
            else:
                mutated.insert(i, mutated[i])
        path = tmp_path / f"fuzz{trial}.world"
        path.write_text("".join(mutated))
        try:
            load_world(path)
        except WorldError as exc:
            assert ".world" in str(exc) or ".inc" in str(exc) or ".png" in str(exc)
            assert "\n" not in str(exc)


def test_rotated_bitmap(tmp_path):
    """A floorplan turned by 90 degrees about its pose: the 11 x 6 m plan becomes 6 x 11 m and
    the block of the top-left room (local (-3.85, 1.95)) lands at (-1.95, -3.85)."""
    path = write(tmp_path, 'model( bitmap "stage_rooms.png" size [11 6] pose [0 0 0 90] )\n')
    world = load_world(path)
    assert world.size_m == pytest.approx((6.0, 11.0))
    assert not world.is_free_point(-1.95, -3.85) and world.is_free_point(1.95, 3.85)
    assert world.is_free_point(1.95, -3.85) and world.is_free_point(-1.95, 3.85)
    # and the unrotated one has it at (-3.85, 1.95)
    flat = load_world(write(tmp_path, 'model( bitmap "stage_rooms.png" size [11 6] )\n', "f.world"))
    assert not flat.is_free_point(-3.85, 1.95) and flat.is_free_point(3.85, -1.95)
    assert flat.is_free_point(3.85, 1.95) and flat.is_free_point(-3.85, -1.95)
