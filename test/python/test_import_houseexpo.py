"""HouseExpo JSON importer (issue 15 item 1): geometry against a brute-force reference, walls that
never vanish, doors as in the source, the wall-thickness pen, and malformed files."""
import importlib.util
import json
import math
from pathlib import Path

import numpy as np
import pytest
from matplotlib.path import Path as MplPath
from scipy import ndimage

from coexplore.sim.importers import detect_format
from coexplore.sim.importers.raster import fill_polygons, polygon_edges, stroke_outline
from coexplore.sim.world import WorldError
from coexplore.sim.importers import load_world

DATA = Path(__file__).resolve().parents[1] / "data"
_spec = importlib.util.spec_from_file_location("make_houseexpo_fixtures",
                                               DATA / "make_houseexpo_fixtures.py")
fixtures = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(fixtures)


def write_plan(tmp_path, plan, name="plan.json"):
    path = tmp_path / name
    path.write_text(json.dumps(plan))
    return path


def reference_free(verts, shape, origin, res, radius):
    """Cell centres inside the polygon (matplotlib) and farther than radius from every edge."""
    h, w = shape
    xs = origin[0] + (np.arange(w) + 0.5) * res
    ys = origin[1] + (np.arange(h) + 0.5) * res
    px, py = np.meshgrid(xs, ys)
    pts = np.column_stack([px.ravel(), py.ravel()])
    inside = MplPath(np.asarray(verts)).contains_points(pts).reshape(h, w)
    dist = np.full(h * w, np.inf)
    v = np.asarray(verts, dtype=float)
    for a, b in zip(v, np.roll(v, -1, axis=0)):
        d = b - a
        t = np.clip(((pts - a) @ d) / (d @ d), 0, 1)
        dist = np.minimum(dist, np.hypot(*(pts - a - t[:, None] * d).T))
    return inside & (dist.reshape(h, w) > radius)


@pytest.mark.parametrize("seed", range(12))
def test_raster_matches_brute_force_reference_on_random_polygons(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(3, 30))
    angles = np.sort(rng.uniform(0, 2 * math.pi, n))
    radii = rng.uniform(0.5, 4.0, n)
    verts = np.column_stack([radii * np.cos(angles), radii * np.sin(angles)])
    verts += rng.uniform(-3, 3, 2)
    res = float(rng.choice([0.05, 0.1, 0.137]))
    radius = float(rng.uniform(0.0, 0.3))
    origin = (-8.0 + rng.uniform(0, res), -8.0 + rng.uniform(0, res))
    shape = (int(16 / res), int(16 / res))
    edges = polygon_edges([verts])
    got = (fill_polygons(edges, shape, origin, res)
           & ~stroke_outline(edges, shape, origin, res, radius))
    want = reference_free(verts, shape, origin, res, radius)
    # random coordinates: no ties, the two must agree cell for cell
    assert np.array_equal(got, want), int((got != want).sum())


def test_comb_fixture_rooms_doors_and_frame():
    world = load_world(DATA / "houseexpo_comb.json")
    assert world.resolution == 0.05 and world.origin == (-0.05, -0.05, 0.0)
    assert world.meta["format"] == "houseexpo" and world.meta["room_num"] == 4
    assert world.meta["rooms"] == {"hallway": 1, "bedroom": 3}
    free = world.free_mask
    labels, count = ndimage.label(free)
    assert count == 1                                    # every room reached through its door
    # the corridor wall (y 1.5..1.6) with the 0.8 m doors: each door 0.8 - W (0.05 m) wide,
    # within a cell (door faces on grid lines keep the source's width: 16 cells)
    row, _ = world.cell_of(0.0, 1.55)
    runs = np.diff(np.flatnonzero(np.diff(np.r_[0, free[row].astype(int), 0])))[::2]
    assert len(runs) == 3 and all(abs(r * 0.05 - 0.75) <= 0.05 + 1e-9 for r in runs)
    # closing the doors cuts the house into the corridor and the 3 rooms
    closed = free.copy()
    closed[row] = False
    assert ndimage.label(closed)[1] == 4
    # the 0.1 m inner walls have their faces on grid lines: 2 cells, as the source (the pen's
    # ties fall outside the outline); the outside is solid
    r3, _ = world.cell_of(0.0, 3.0)
    solid_cols = np.flatnonzero(~free[r3])
    inner = solid_cols[(solid_cols > 2) & (solid_cols < world.width - 3)]
    xs = [world.point_of(r3, c)[0] for c in inner]
    assert xs == pytest.approx([2.975, 3.025, 5.975, 6.025])
    assert not (free[0].any() or free[-1].any() or free[:, 0].any() or free[:, -1].any())
    assert world.is_free_point(4.5, 0.75) and not world.is_free_point(4.5, -0.2)


@pytest.mark.parametrize("wall", [0.0, 0.05, 0.1, 0.2, 0.3])
def test_wall_thickness_is_a_pen_along_the_outline(tmp_path, wall):
    path = write_plan(tmp_path, fixtures.comb_house(2, wall=0.1, doors=[1.0, 1.0]))
    world = load_world(path, resolution=0.05, wall_thickness=wall)
    pen = max(wall, 0.05)
    assert world.meta["wall_thickness"] == pen
    row, _ = world.cell_of(0.0, 3.0)
    solid = ~world.free_mask[row]
    _, c0 = world.cell_of(2.0, 0.0)
    _, c1 = world.cell_of(4.0, 0.0)
    width = int(solid[c0:c1].sum()) * 0.05                # the inner wall between the two rooms
    assert abs(width - (0.1 + pen)) <= 0.05 + 1e-9
    # doors narrow by the pen
    drow, _ = world.cell_of(0.0, 1.55)
    free = world.free_mask[drow]
    assert abs(free.sum() * 0.05 - 2 * (0.8 - pen)) <= 2 * 0.05 + 1e-9


@pytest.mark.parametrize("res", [0.05, 0.1, 0.2, 0.25, 0.4])
@pytest.mark.parametrize("shift", [0.0, 0.013, 0.05, 0.1])
def test_zero_width_walls_never_vanish(tmp_path, res, shift):
    """A 4 x 2 m room cut by a zero-width slit from the bottom up to 0.5 m below the top: the
    two halves meet only through the 0.5 m gap at the top, at any resolution and offset."""
    x = 2.0 + shift
    verts = [[0, 0], [x, 0], [x, 1.5], [x, 0.0], [4, 0], [4, 2], [0, 2]]
    path = write_plan(tmp_path, {"verts": verts})
    world = load_world(path, resolution=res)
    free = world.free_mask.copy()
    gap_row, _ = world.cell_of(0.0, 1.5)
    free[gap_row:] = False                                   # close the gap: two halves
    labels, count = ndimage.label(free)
    left = labels[world.cell_of(0.5, 0.75)]
    right = labels[world.cell_of(3.5, 0.75)]
    assert left and right and left != right


def test_plan_frame_is_the_source_frame(tmp_path):
    plan = fixtures.comb_house(2)
    a = load_world(write_plan(tmp_path, plan, "a.json"))
    moved = dict(plan, verts=[[x + 10.0, y - 5.0] for x, y in plan["verts"]], bbox=None)
    b = load_world(write_plan(tmp_path, moved, "b.json"))
    assert np.array_equal(a.grid, b.grid)
    assert b.origin[0] == pytest.approx(a.origin[0] + 10.0)
    assert b.origin[1] == pytest.approx(a.origin[1] - 5.0)
    # clockwise outline: same grid
    cw = dict(plan, verts=plan["verts"][::-1])
    assert np.array_equal(load_world(write_plan(tmp_path, cw, "cw.json")).grid, a.grid)


@pytest.mark.parametrize("name, field", [
    ("houseexpo_bad_vert.json", "verts[5]"),
    ("houseexpo_no_verts.json", "verts"),
    ("houseexpo_bad_bbox.json", "bbox"),
    ("houseexpo_bad_rooms.json", "room_category.kitchen[0]"),
    ("houseexpo_truncated.json", "not valid JSON"),
    ("houseexpo_flat.json", "encloses no area"),
])
def test_malformed_fixtures_give_one_line_errors_naming_file_and_field(name, field):
    with pytest.raises(WorldError) as info:
        load_world(DATA / name)
    message = str(info.value)
    assert name in message and field in message and "\n" not in message


@pytest.mark.parametrize("doc, field", [
    ([1, 2, 3], "expected a HouseExpo JSON object"),
    ({"verts": [[0, 0], [1, 0]]}, "at least 3"),
    ({"verts": [[0, 0], [1, 0], [1, float("nan")]]}, "verts[2]"),
    ({"verts": [[0, 0], [1, 0], [1, 1e12]]}, "verts[2]"),
    ({"verts": [[0, 0], [1, 0], [True, 1]]}, "verts[2]"),
    ({"verts": [[0, 0], [1, 0], [1, 1]], "room_num": -1}, "room_num"),
    ({"verts": [[0, 0], [1, 0], [1, 1]], "id": {"a": 1}}, "'id'"),
    ({"verts": [[0, 0], [1, 0], [1, 1]], "room_category": [1]}, "room_category"),
    ({"verts": [[0, 0], [0.04, 0], [0.04, 0.04]]}, "no free cell"),
    ({"verts": [[0, 0], [5000, 0], [5000, 5000]]}, "limit"),
])
def test_bad_content(tmp_path, doc, field):
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(doc))
    with pytest.raises(WorldError, match=None) as info:
        load_world(path)
    assert field in str(info.value) and "bad.json" in str(info.value)


def test_bad_options_and_unreadable_bytes(tmp_path):
    path = write_plan(tmp_path, fixtures.comb_house(1))
    for kwargs, text in (({"resolution": 0}, "resolution"),
                         ({"resolution": float("inf")}, "resolution"),
                         ({"wall_thickness": -0.1}, "wall thickness")):
        with pytest.raises(WorldError, match=text):
            load_world(path, **kwargs)
    binary = tmp_path / "binary.json"
    binary.write_bytes(b"\xff\xfe{")
    with pytest.raises(WorldError, match="UTF-8"):
        load_world(binary)
    with pytest.raises(WorldError, match="map_server map keeps its own resolution"):
        load_world(DATA / "tiny_world.yaml", resolution=0.1)


def test_format_is_told_by_extension_else_content(tmp_path):
    plan = json.dumps(fixtures.comb_house(1))
    (tmp_path / "plan.txt").write_text(plan)
    assert detect_format(tmp_path / "plan.txt") == "houseexpo"
    assert load_world(tmp_path / "plan.txt").meta["format"] == "houseexpo"
    (tmp_path / "map.txt").write_text((DATA / "tiny_world.yaml").read_text())
    assert detect_format(tmp_path / "map.txt") == "map_server"
    (tmp_path / "what.txt").write_text("hello\n")
    with pytest.raises(WorldError, match="unknown world format"):
        load_world(tmp_path / "what.txt")


def test_random_corruptions_give_a_world_or_a_world_error(tmp_path):
    """Fuzz: any value of the plan replaced by a random JSON value, or the text cut or spliced,
    gives either a World or a WorldError naming the file (never another exception)."""
    rng = np.random.default_rng(5)
    junk = [None, True, -1, 0, 1e308, float("nan"), "x", [], [1], [[1, 2, 3]], {}, {"a": 1},
            [[0, 0]] * 2, [["a", "b"]] * 3]
    base = fixtures.comb_house(2)
    for trial in range(60):
        doc = json.loads(json.dumps(base))
        key = list(doc)[int(rng.integers(len(doc)))]
        if key == "verts" and rng.random() < 0.5:
            doc["verts"][int(rng.integers(len(doc["verts"])))] = junk[int(rng.integers(len(junk)))]
        else:
            doc[key] = junk[int(rng.integers(len(junk)))]
        text = json.dumps(doc, allow_nan=True)
        if trial % 3 == 0:
            cut = int(rng.integers(len(text)))
            text = text[:cut] + text[cut + int(rng.integers(1, 20)):]
        path = tmp_path / f"fuzz{trial}.json"
        path.write_text(text)
        try:
            load_world(path)
        except WorldError as exc:
            assert f"fuzz{trial}.json" in str(exc) and "\n" not in str(exc)
