"""``coexplore worlds import`` (issue 15 item 1): any source -> map_server YAML + PNG + starts that
load back to the same grid; one-line errors with exit code 2."""
import json
from pathlib import Path

import numpy as np
import pytest

from coexplore.cli import main
from coexplore.sim.importers.export import export_world
from coexplore.sim.importers import load_world

DATA = Path(__file__).resolve().parents[1] / "data"


def test_import_houseexpo_round_trips_with_starts(tmp_path, capsys):
    assert main(["worlds", "import", str(DATA / "houseexpo_comb.json"), "--out",
                 str(tmp_path), "--seed", "3", "--starts", "5"]) == 0
    line = json.loads(capsys.readouterr().out.strip())
    assert line["format"] == "houseexpo" and line["starts"] == 5
    source = load_world(DATA / "houseexpo_comb.json")
    imported = load_world(tmp_path / "houseexpo_comb.yaml")
    assert np.array_equal(imported.grid, source.grid)
    assert imported.origin == source.origin and imported.resolution == source.resolution
    assert imported.start_component == "largest"
    assert imported.meta["format"] == "houseexpo" and imported.meta["starts_seed"] == 3
    assert imported.starts == source.starts_for(5, 3, robot_radius=0.18)
    assert (tmp_path / "houseexpo_comb.png").is_file()
    # the same seed gives the same files, another seed other starts
    assert main(["worlds", "import", str(DATA / "houseexpo_comb.json"), "--out",
                 str(tmp_path / "again"), "--seed", "3", "--starts", "5"]) == 0
    assert ((tmp_path / "again" / "houseexpo_comb.yaml").read_text()
            == (tmp_path / "houseexpo_comb.yaml").read_text())
    assert main(["worlds", "import", str(DATA / "houseexpo_comb.json"), "--out",
                 str(tmp_path / "other"), "--seed", "4", "--starts", "5"]) == 0
    assert load_world(tmp_path / "other" / "houseexpo_comb.yaml").starts != imported.starts


def test_import_options_and_map_server_passthrough(tmp_path, capsys):
    assert main(["worlds", "import", str(DATA / "houseexpo_comb.json"), "--out", str(tmp_path),
                 "--resolution", "0.1", "--wall-thickness", "0.2", "--starts", "0",
                 "--name", "coarse"]) == 0
    world = load_world(tmp_path / "coarse.yaml")
    assert world.resolution == 0.1 and world.starts == [] and world.meta["wall_thickness"] == 0.2
    assert world.start_component == "largest"
    # a map_server world passes through unchanged (its starts kept)
    assert main(["worlds", "import", str(DATA / "tiny_world.yaml"), "--out", str(tmp_path)]) == 0
    a, b = load_world(DATA / "tiny_world.yaml"), load_world(tmp_path / "tiny_world.yaml")
    assert np.array_equal(a.grid, b.grid) and a.starts == b.starts and a.origin == b.origin
    assert (b.grid == -1).any()                  # unknown cells stay unknown (205 grey)


def test_import_slam_map_unknown_is_solid_and_starts_avoid_stray_pockets(tmp_path, capsys):
    """A SLAM-like map: grey unknown all round, a big room and a stray free pocket (as a lidar
    seeing through a window leaves): unknown stays unknown (solid), starts go to the room."""
    from PIL import Image
    img = np.full((80, 160), 205, dtype=np.uint8)       # unknown
    img[5:75, 5:85] = 0                                 # walls
    img[7:73, 7:83] = 254                               # the room
    img[15:65, 95:150] = 254                            # a stray pocket in the unknown
    Image.fromarray(img).save(tmp_path / "slam.pgm")
    (tmp_path / "slam.yaml").write_text("image: slam.pgm\nresolution: 0.05\n"
                                        "origin: [-1.0, -2.0, 0.0]\nnegate: 0\n"
                                        "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
    assert main(["worlds", "import", str(tmp_path / "slam.yaml"), "--out",
                 str(tmp_path / "out"), "--seed", "5"]) == 0
    imported = load_world(tmp_path / "out" / "slam.yaml")
    source = load_world(tmp_path / "slam.yaml")
    assert np.array_equal(imported.grid, source.grid) and (imported.grid == -1).sum() > 2000
    assert not imported.free_mask[imported.grid == -1].any()
    assert imported.start_component == "largest" and len(imported.starts) == 8
    assert all(imported.cell_of(x, y)[1] < 85 for x, y, _ in imported.starts)
    # the run-time generation agrees on every seed; without the rule, some seeds use the pocket
    in_pocket = {"largest": 0, "any": 0}
    for mode in in_pocket:
        world = imported.__class__(**{**imported.__dict__, "starts": [], "start_component": mode})
        for seed in range(30):
            for x, y, _ in world.starts_for(3, seed, robot_radius=0.18):
                in_pocket[mode] += world.cell_of(x, y)[1] >= 85
    assert in_pocket["largest"] == 0 and in_pocket["any"] > 0


def test_import_stage_keeps_the_robots_poses(tmp_path, capsys):
    assert main(["worlds", "import", str(DATA / "stage_rooms.world"), "--out", str(tmp_path),
                 "--resolution", "0.1"]) == 0
    line = json.loads(capsys.readouterr().out.strip())
    assert line["format"] == "stage" and line["starts"] == 2 and line["cells"] == [110, 60]
    source = load_world(DATA / "stage_rooms.world", resolution=0.1)
    imported = load_world(tmp_path / "stage_rooms.yaml")
    assert np.array_equal(imported.grid, source.grid) and imported.starts == source.starts
    assert imported.meta["format"] == "stage" and "starts_seed" not in imported.meta
    assert main(["worlds", "import", str(DATA / "stage_rooms.world"), "--out", str(tmp_path),
                 "--wall-thickness", "0.1"]) == 2
    assert "wall thickness applies to HouseExpo" in capsys.readouterr().err


@pytest.mark.parametrize("argv, text", [
    (["import"], "required"),
    (["import", "x.json"], "--out"),
    (["import", "missing.json", "--out", "OUT"], "unknown world"),
    (["import", str(DATA / "houseexpo_bad_vert.json"), "--out", "OUT"], "verts[5]"),
    (["import", str(DATA / "houseexpo_comb.json"), "--out", "OUT", "--resolution", "-1"],
     "--resolution"),
    (["import", str(DATA / "houseexpo_comb.json"), "--out", "OUT", "--wall-thickness", "nan"],
     "--wall-thickness"),
    (["import", str(DATA / "houseexpo_comb.json"), "--out", "OUT", "--starts", "-2"], "--starts"),
    (["import", str(DATA / "houseexpo_comb.json"), str(DATA / "houseexpo_comb.json"),
      "--out", "OUT"], "both be written"),
    (["frobnicate"], "unknown command"),
])
def test_errors_are_one_line_with_exit_code_2(tmp_path, capsys, argv, text):
    argv = [a.replace("OUT", str(tmp_path / "out")) for a in argv]
    assert main(["worlds"] + argv) == 2
    err = capsys.readouterr().err.strip()
    assert text in err and "\n" not in err


def test_out_is_a_file(tmp_path, capsys):
    (tmp_path / "f").write_text("")
    assert main(["worlds", "import", str(DATA / "houseexpo_comb.json"), "--out",
                 str(tmp_path / "f")]) == 2
    assert "not a directory" in capsys.readouterr().err


def test_export_world_writes_loadable_files(tmp_path):
    world = load_world(DATA / "houseexpo_comb.json", resolution=0.1)
    path = export_world(world, tmp_path, name="w", starts=[(1.0, 0.75, 0.5)])
    back = load_world(path)
    assert np.array_equal(back.grid, world.grid) and back.starts == [(1.0, 0.75, 0.5)]


@pytest.mark.parametrize("source", ["houseexpo_comb.json", "stage_rooms.world"])
def test_imported_worlds_are_explored_end_to_end(tmp_path, source):
    """Both the source and its imported YAML run in the engine, with the same result."""
    from coexplore.sim import Episode
    assert main(["worlds", "import", str(DATA / source), "--out", str(tmp_path), "--starts",
                 "2", "--seed", "1"]) == 0
    direct = Episode(str(DATA / source), "coexplore", 2, 1, max_time=120.0).run().summary()
    yaml_path = tmp_path / (Path(source).stem + ".yaml")
    via_yaml = Episode(str(yaml_path), "coexplore", 2, 1, max_time=120.0).run().summary()
    assert direct["outcome"] == "completed" and direct["final_coverage"] > 0.99
    if source.endswith(".world"):    # the robots' poses are in both
        assert via_yaml["sim_time"] == direct["sim_time"]
    assert via_yaml["outcome"] == "completed" and via_yaml["final_coverage"] > 0.99
