"""tools/floorplans.py: the conversion of floor-plan rasters and the fetch from a pinned git
commit (a local repository stands in for the mirror), its manifest and its errors."""
import csv
import hashlib
import importlib.util
import io
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from coexplore.sim.importers import load_world
from git_fixtures import bare_mirror

ROOT = Path(__file__).resolve().parents[2]
FIXTURES = ROOT / "test" / "data" / "floorplans"
HOUSEEXPO_MIRROR = Path("/work/.mirror/diesistdername+HouseExpo/repo")


def _load_tool():
    spec = importlib.util.spec_from_file_location("floorplans_tool", ROOT / "tools" /
                                                  "floorplans.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module      # dataclasses look their module up
    spec.loader.exec_module(module)
    return module


fp = _load_tool()


def plan_raster(px_per_m=100):
    """Two 3 x 2 m rooms at 1 cm/px, a 0.1 m wall with a 0.9 m door, a 0.25 m black border."""
    pad, wall = 25, 10
    w, h = 6 * px_per_m + wall, 2 * px_per_m
    img = np.zeros((h + 2 * pad, w + 2 * pad), dtype=np.uint8)
    img[pad:pad + h, pad:pad + w] = 255
    c = pad + 3 * px_per_m
    img[pad:pad + h, c:c + wall] = 0
    img[pad + 55:pad + 145, c:c + wall] = 255      # the door
    return img


def test_convert_plan_keeps_walls_closed_and_the_door_open():
    from scipy import ndimage
    free = fp.convert_plan(plan_raster(), 0.01, 0.05)
    # 6.1 x 2 m of free space at 0.05 m (the wall's cells are solid), 5 border cells each side
    assert free.shape == (40 + 10, 122 + 10)
    assert not free[:5].any() and not free[-5:].any() and not free[:, :5].any()
    assert ndimage.label(free)[1] == 1               # the 0.9 m door connects the rooms
    assert (~free[5:45, 5:-5]).sum() == 2 * (40 - 18)   # the wall: 2 cells x (2 m - door)
    for shift in range(5):                           # wherever the wall falls in the blocks
        closed = plan_raster()
        closed[25 + 55:25 + 145, 325:335] = 0        # no door
        closed = np.pad(closed, ((0, 0), (shift, 0)))
        kept = fp.convert_plan(closed, 0.01, 0.05)
        # the rooms are apart: only the largest is kept, about half of the free area
        assert ndimage.label(kept)[1] == 1
        assert kept.sum() == pytest.approx(free.sum() / 2, rel=0.1)


def test_convert_plan_errors():
    with pytest.raises(fp.PlanError, match="whole multiple"):
        fp.convert_plan(plan_raster(), 0.01, 0.055)
    with pytest.raises(fp.PlanError, match="2D"):
        fp.convert_plan(np.zeros((3, 3, 3), dtype=np.uint8), 0.01)
    with pytest.raises(fp.PlanError, match="no free cell"):
        fp.convert_plan(np.zeros((50, 50), dtype=np.uint8), 0.01)
    with pytest.raises(fp.PlanError, match="smaller than one cell"):
        fp.convert_plan(np.full((3, 3), 255, dtype=np.uint8), 0.01)


def make_source_repo(tmp_path):
    """A bare repository owner+name/repo under tmp_path with two plans, an empty image and the
    ids file (also naming a plan without an image)."""
    work = tmp_path / "work"
    (work / "png").mkdir(parents=True)
    for name, img in (("aaaa1111", plan_raster()), ("bbbb2222", plan_raster()[:, :400]),
                      ("cccc3333", np.zeros((60, 60), dtype=np.uint8))):
        Image.fromarray(img).save(work / "png" / f"{name}.png")
    (work / "ids.txt").write_text("aaaa1111\nbbbb2222\ncccc3333\ndddd4444\n")
    return bare_mirror(work, tmp_path / "mirror", "someone+plans")


def test_fetch_convert_and_manifest(tmp_path, monkeypatch):
    mirror, commit = make_source_repo(tmp_path)
    source = replace(fp.SOURCES[0], name="t", repo="someone/plans", commit=commit,
                     directory="png", ids_file="ids.txt")
    monkeypatch.setattr(fp, "SOURCES", (source,))
    monkeypatch.setattr(fp, "MIN_FREE_AREA_M2", 8.0)
    out = tmp_path / "out"
    code = fp.main(["--out", str(out), "--mirror-root", str(mirror),
                    "--cache", str(tmp_path / "cache")])
    assert code == 1                                # some plans excluded
    with open(out / "manifest.csv", newline="") as handle:
        rows = {r["name"]: r for r in csv.DictReader(handle)}
    assert list(rows) == ["t_aaaa1111", "t_bbbb2222", "t_cccc3333", "t_dddd4444"]
    ok = rows["t_aaaa1111"]
    assert ok["status"] == "ok" and ok["commit"] == commit and ok["repo"] == "someone/plans"
    assert ok["path"] == "png/aaaa1111.png" and len(ok["blob"]) == 40
    assert ok["png_sha256"] == hashlib.sha256((out / "t_aaaa1111.png").read_bytes()).hexdigest()
    world = load_world(out / "t_aaaa1111.yaml")
    assert world.free_mask.sum() * world.resolution ** 2 == pytest.approx(
        float(ok["free_area_m2"]), abs=0.01)
    assert len(world.starts_for(5, 0, robot_radius=0.18)) == 5
    assert rows["t_bbbb2222"]["status"] == "excluded"          # 3.75 m x 2 m: below 8 m^2
    assert "free area" in rows["t_bbbb2222"]["reason"]
    assert "no free cell" in rows["t_cccc3333"]["reason"]
    assert rows["t_dddd4444"]["status"] == "excluded"          # no image in the commit
    assert not (out / "t_dddd4444.yaml").exists()


def test_unknown_commit_and_unreachable_repo(tmp_path, monkeypatch, capsys):
    mirror, _ = make_source_repo(tmp_path)
    bad = replace(fp.SOURCES[0], repo="someone/plans", commit="0" * 40, ids_file="ids.txt")
    monkeypatch.setattr(fp, "SOURCES", (bad,))
    assert fp.main(["--out", str(tmp_path / "o"), "--mirror-root", str(mirror)]) == 2
    assert "commit 0000" in capsys.readouterr().err
    gone = replace(fp.SOURCES[0], repo="someone/missing")
    monkeypatch.setattr(fp, "SOURCES", (gone,))
    monkeypatch.setattr(fp.GitSource, "_locate", lambda self, m, c: (_ for _ in ()).throw(
        fp.SourceError("someone/missing: git clone failed")))
    assert fp.main(["--out", str(tmp_path / "o"), "--mirror-root", str(mirror)]) == 2
    assert "someone/missing" in capsys.readouterr().err


def test_fixtures_are_loadable_worlds_with_provenance():
    with open(FIXTURES / "manifest.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert len(rows) == 3
    for row in rows:
        path = FIXTURES / f"{row['name']}.yaml"
        assert row["commit"] in path.read_text() and row["blob"] in path.read_text()
        assert hashlib.sha256((FIXTURES / f"{row['name']}.png").read_bytes()).hexdigest() == \
            row["png_sha256"]
        world = load_world(path)
        area = world.free_mask.sum() * 0.05 ** 2
        assert area == pytest.approx(float(row["free_area_m2"]), abs=0.01)


@pytest.mark.skipif(not HOUSEEXPO_MIRROR.is_dir(), reason="no HouseExpo mirror on this machine")
def test_fixtures_are_reproduced_from_the_mirror(tmp_path):
    with open(FIXTURES / "manifest.csv", newline="") as handle:
        rows = {r["source_id"]: r for r in csv.DictReader(handle)}
    git = fp.GitSource(fp.SOURCES[0], HOUSEEXPO_MIRROR.parent.parent, tmp_path)
    for source_id, row in rows.items():
        with Image.open(io.BytesIO(git.read(row["path"]))) as image:
            free = fp.convert_plan(np.asarray(image.convert("L")), 0.01)
        assert hashlib.sha256(fp.png_bytes(free)).hexdigest() == row["png_sha256"]
        assert git.blob_id(row["path"]) == row["blob"]
