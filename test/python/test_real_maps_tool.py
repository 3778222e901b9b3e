"""tools/real_maps.py: the real SLAM maps of docs/results/real_maps.md are fetched at a pinned
commit, checked by their images' sha256 and written as loadable map_server worlds; a wrong
digest or an unreadable source fails with exit code 2 and a message naming the map."""
import csv
import hashlib
import importlib.util
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from coexplore.sim.importers import load_world
from git_fixtures import bare_mirror

ROOT = Path(__file__).resolve().parents[2]
MIRRORS = Path("/work/.mirror")
REAL_FIXTURES = ROOT / "test" / "data" / "real"


def _load_tool():
    spec = importlib.util.spec_from_file_location("real_maps_tool", ROOT / "tools" / "real_maps.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module      # dataclasses look their module up
    spec.loader.exec_module(module)
    return module


rm = _load_tool()


def make_map_repo(tmp_path):
    """A bare repository someone+maps/repo with a 20 x 30 room map and its YAML."""
    work = tmp_path / "work"
    (work / "maps").mkdir(parents=True)
    img = np.zeros((20, 30), dtype=np.uint8)
    img[2:18, 2:28] = 254
    Image.fromarray(img).save(work / "maps" / "room.pgm")
    (work / "maps" / "room.yaml").write_text(
        "image: room.pgm\nresolution: 0.1\norigin: [-1.0, -1.0, 0.0]\nnegate: 0\n"
        "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
    mirror, commit = bare_mirror(work, tmp_path / "mirror", "someone+maps")
    digest = hashlib.sha256((work / "maps" / "room.pgm").read_bytes()).hexdigest()
    return mirror, commit, digest


def test_fetch_writes_worlds_sources_and_manifest(tmp_path, monkeypatch):
    mirror, commit, digest = make_map_repo(tmp_path)
    with_yaml = rm.RealMap("room", "someone/maps", commit, "maps/room.pgm", digest, "BSD",
                           yaml="maps/room.yaml", note="a room")
    without = rm.RealMap("room_stage", "someone/maps", commit, "maps/room.pgm", digest, "BSD",
                         resolution=0.05)
    monkeypatch.setattr(rm, "MAPS", (with_yaml, without))
    out = tmp_path / "out"
    assert rm.main(["--out", str(out), "--mirror-root", str(mirror)]) == 0
    text = (out / "room.yaml").read_text()
    assert "image: room.pgm" in text and "origin: [-1.0, -1.0, 0.0]" in text
    assert "image: room_stage.pgm" in (out / "room_stage.yaml").read_text()
    room, stage = load_world(out / "room.yaml"), load_world(out / "room_stage.yaml")
    assert room.resolution == 0.1 and stage.resolution == 0.05
    assert room.grid.shape == stage.grid.shape == (20, 30)
    assert int(room.free_mask.sum()) == 16 * 26
    with open(out / "manifest.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert [r["name"] for r in rows] == ["room", "room_stage"]
    assert rows[0]["commit"] == commit and rows[0]["sha256"] == digest and rows[0]["yaml"]
    assert "someone/maps" in (out / "SOURCES.md").read_text()


def test_wrong_digest_and_unknown_commit_fail(tmp_path, monkeypatch, capsys):
    mirror, commit, digest = make_map_repo(tmp_path)
    good = rm.RealMap("room", "someone/maps", commit, "maps/room.pgm", digest, "BSD",
                      yaml="maps/room.yaml")
    monkeypatch.setattr(rm, "MAPS", (replace(good, sha256="0" * 64),))
    assert rm.main(["--out", str(tmp_path / "o"), "--mirror-root", str(mirror)]) == 2
    err = capsys.readouterr().err
    assert "room:" in err and digest in err and "0" * 64 in err
    assert not (tmp_path / "o" / "room.pgm").exists()
    monkeypatch.setattr(rm, "MAPS", (replace(good, commit="1" * 40),))
    assert rm.main(["--out", str(tmp_path / "o"), "--mirror-root", str(mirror)]) == 2
    assert "commit 1111" in capsys.readouterr().err
    monkeypatch.setattr(rm, "MAPS", (replace(good, yaml="maps/nosuch.yaml"),))
    assert rm.main(["--out", str(tmp_path / "o"), "--mirror-root", str(mirror)]) == 2
    assert "nosuch.yaml" in capsys.readouterr().err


def test_source_yaml_without_image_line_is_refused():
    spec = rm.MAPS[0]
    with pytest.raises(rm.SourceError, match="no 'image:' line"):
        rm.map_yaml(spec, b"resolution: 0.05\norigin: [0, 0, 0]\n")


@pytest.mark.skipif(not all((MIRRORS / m.repo.replace("/", "+") / "repo").is_dir() for m in rm.MAPS),
                    reason="no mirrors of the maps' repositories on this machine")
def test_the_pinned_maps_and_the_committed_fixtures_agree(tmp_path):
    out = tmp_path / "maps"
    assert rm.main(["--out", str(out), "--mirror-root", str(MIRRORS)]) == 0
    for name in ("lse_arena", "tb3_world"):
        fixture = REAL_FIXTURES / f"{name}.pgm"
        assert (out / f"{name}.pgm").read_bytes() == fixture.read_bytes()
        assert load_world(out / f"{name}.yaml").grid.shape == load_world(
            REAL_FIXTURES / f"{name}.yaml").grid.shape
    willow = load_world(out / "willow05.yaml")
    assert willow.grid.shape == (945, 1165) and willow.resolution == 0.05
