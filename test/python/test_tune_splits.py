"""Issue 25's splits (coexplore.evaluation.splits, coexplore split): train / validation / test by
building, fixed by a seed; the committed bench/splits.yaml is what its command writes; held-out
worlds (test split, shipped worlds, real SLAM maps, a renamed copy of one) are refused."""
import importlib.util
import shutil
import sys
from pathlib import Path

import pytest
import yaml

from coexplore.evaluation.splits import (FINAL_TEST, REAL_MAPS, SPLITS, SplitError, build_split,
                                         load_split, make_split, write_split)
from coexplore.evaluation.tune_cli import split_main

ROOT = Path(__file__).resolve().parents[2]
SUITE = ROOT / "docs" / "results" / "floorplans" / "manifest.csv"
SHIPPED_SPLIT = ROOT / "bench" / "splits.yaml"
FIXTURES = ROOT / "test" / "data" / "floorplans"


def _buildings(n_buildings, worlds_per_building=1):
    return {f"w{b}_{k}": f"building{b}" for b in range(n_buildings)
            for k in range(worlds_per_building)}


def test_same_seed_same_split_other_seed_other_split():
    worlds = _buildings(50)
    first = make_split(worlds, seed=3)
    assert make_split(dict(reversed(list(worlds.items()))), seed=3) == first   # order-free
    assert make_split(worlds, seed=4) != first


def test_splits_are_disjoint_cover_everything_and_have_the_asked_sizes():
    worlds = _buildings(100)
    split = make_split(worlds, seed=7, fractions={"train": 0.6, "validation": 0.2, "test": 0.2})
    assert set(split) == set(worlds)
    counts = {s: sum(v == s for v in split.values()) for s in SPLITS}
    assert counts == {"train": 60, "validation": 20, "test": 20}


def test_every_world_of_a_building_lands_in_the_same_split():
    worlds = _buildings(30, worlds_per_building=3)
    split = make_split(worlds, seed=11)
    for b in range(30):
        assert len({split[f"w{b}_{k}"] for k in range(3)}) == 1
    counts = {s: sum(v == s for v in split.values()) for s in SPLITS}
    assert counts == {"train": 54, "validation": 18, "test": 18}   # 18 / 6 / 6 buildings x 3


def test_too_few_buildings_or_bad_fractions_are_refused():
    with pytest.raises(SplitError, match="need more buildings"):
        make_split(_buildings(2), seed=0)
    with pytest.raises(SplitError, match="sum to 1"):
        make_split(_buildings(10), seed=0, fractions={"train": 0.5, "validation": 0.2,
                                                      "test": 0.2})


def test_shipped_manifest_is_what_its_command_writes(tmp_path):
    shipped = load_split(SHIPPED_SPLIT)
    out = tmp_path / "splits.yaml"
    assert split_main(["--suite", str(SUITE),
                       "--seed", str(shipped.seed), "--out", str(out)]) == 0
    again = load_split(out)
    assert again.worlds == shipped.worlds
    assert again.final_test == shipped.final_test
    assert [len(shipped.names(s)) for s in SPLITS] == [60, 20, 20]
    assert len(shipped.buildings("train")) == 60
    held = set(shipped.names(FINAL_TEST))
    assert {"maze", "office", "open"} <= held and set(REAL_MAPS) <= held
    assert not held & set(shipped.worlds)


def test_real_maps_list_is_that_of_the_tool():
    spec = importlib.util.spec_from_file_location("real_maps_tool", ROOT / "tools" / "real_maps.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    assert sorted(m.name for m in module.MAPS) == sorted(REAL_MAPS)


def test_held_out_worlds_and_renamed_copies_are_refused(tmp_path):
    split = load_split(SHIPPED_SPLIT)
    train = FIXTURES / "he_1dfb7bd5.yaml"
    split.check_world("he_1dfb7bd5", train, ("train",))          # a train world passes
    with pytest.raises(SplitError, match="'test' split"):
        split.check_world("he_e3fb5a6f", FIXTURES / "he_e3fb5a6f.yaml", ("train",))
    with pytest.raises(SplitError, match="'final_test' split"):
        split.check_world("maze", None, ("train", "validation"))
    with pytest.raises(SplitError, match="not in the split manifest"):
        split.check_world("my_house", None, ("train",))
    # A test building copied under a train world's name: its image gives it away.
    shutil.copy(FIXTURES / "he_e3fb5a6f.png", tmp_path / "he_1dfb7bd5.png")
    text = (FIXTURES / "he_e3fb5a6f.yaml").read_text().replace("he_e3fb5a6f.png",
                                                               "he_1dfb7bd5.png")
    (tmp_path / "he_1dfb7bd5.yaml").write_text(text)
    with pytest.raises(SplitError, match="image of 'he_e3fb5a6f' \\(test\\)"):
        split.check_world("he_1dfb7bd5", tmp_path / "he_1dfb7bd5.yaml", ("train",))


def test_a_manifest_with_a_building_in_two_splits_is_refused(tmp_path):
    data = yaml.safe_load(SHIPPED_SPLIT.read_text())
    worlds = list(data["worlds"])
    a, b = worlds[0], next(w for w in worlds if data["worlds"][w]["split"]
                           != data["worlds"][worlds[0]]["split"])
    data["worlds"][b]["building"] = data["worlds"][a]["building"]
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(SplitError, match=f"{path}: 'worlds.{b}': building .* is in both"):
        load_split(path)
    data = yaml.safe_load(SHIPPED_SPLIT.read_text())
    data["final_test"]["shipped"].append(worlds[0])
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(SplitError, match="also in 'worlds'"):
        load_split(path)


def test_write_then_load_round_trips(tmp_path):
    manifest = build_split(SUITE, seed=1, final_test={"shipped": ["maze"]})
    loaded = load_split(write_split(manifest, tmp_path / "s.yaml", command="test"))
    assert loaded.worlds == manifest.worlds and loaded.seed == 1
    assert loaded.final_test == {"shipped": ["maze"]}


def test_cli_errors_name_the_problem(tmp_path, capsys):
    assert split_main(["--suite", str(tmp_path / "none.csv"), "--seed", "1",
                       "--out", str(tmp_path / "s.yaml")]) == 2
    assert "none.csv: cannot read the floor-plan manifest" in capsys.readouterr().err
    assert split_main(["--suite", str(SUITE), "--seed", "1", "--fractions", "0.5,0.5",
                       "--out", str(tmp_path / "s.yaml")]) == 2
    assert "--fractions must be three numbers" in capsys.readouterr().err
    assert not (tmp_path / "s.yaml").exists()
