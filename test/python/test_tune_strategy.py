"""Issue 25's result as a strategy: config/strategies/coexplore_tuned.yaml is the best point of
the search recorded in docs/results/tuned/<family>/search.yaml (the --out of the command in its
header), `coexplore strategies` lists it, its spec round-trips, and it reproduces its recorded validation score on the record's cheap check subset
(two validation plans from the median area up, the first seed, every robot count:
test/data/floorplans_validation/ holds them; the full validation score needs the 20 validation
plans of tools/floorplans.py, see docs/tuning.md)."""
import shlex
from pathlib import Path

import pytest
import yaml

from coexplore.allocation import get_strategy, strategy_names
from coexplore.allocation.shipped import strategy_file
from coexplore.cli import strategies_main
from coexplore.evaluation.families import get_family
from coexplore.evaluation.splits import load_split
from coexplore.evaluation.tuning import Instances, score_strategy

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = ROOT / "config" / "strategies" / "coexplore_tuned.yaml"
COMMAND = next(line[len("# Reproduce: "):] for line in SHIPPED.read_text().splitlines()
               if line.startswith("# Reproduce: "))
#: The search's record: search.yaml in the command's --out (docs/results/tuned/<family>/).
RECORD_PATH = ROOT / shlex.split(COMMAND)[shlex.split(COMMAND).index("--out") + 1] / "search.yaml"
RECORD = yaml.safe_load(RECORD_PATH.read_text())
FIXTURES = ROOT / "test" / "data" / "floorplans_validation"


def _settings(spec):
    return {k: v for k, v in spec.items() if k not in ("name", "description")}


def test_coexplore_strategies_lists_it(capsys):
    assert "coexplore_tuned" in strategy_names()
    assert strategies_main([]) == 0
    line = next(l for l in capsys.readouterr().out.splitlines() if l.startswith("coexplore_tuned"))
    assert "validation score" in line
    assert strategy_file("coexplore_tuned") == SHIPPED


def test_the_file_is_the_recorded_best_point_with_its_command():
    family = get_family(RECORD["family"])
    recorded = family.spec(RECORD["best"]["values"], name="coexplore_tuned")
    assert _settings(RECORD["best"]["spec"]) == _settings(recorded)
    recorded = get_strategy(dict(recorded, name="recorded")).to_spec()   # defaults filled in
    assert _settings(get_strategy("coexplore_tuned").to_spec()) == _settings(recorded)
    header = [l for l in SHIPPED.read_text().splitlines() if l.startswith("# Reproduce: ")]
    assert header == [f"# Reproduce: {RECORD['command']}"]
    assert RECORD["command"].startswith("coexplore tune ") and "--write-strategy" in RECORD["command"]


def test_its_spec_round_trips_and_the_name_cannot_be_reused(tmp_path):
    spec = get_strategy("coexplore_tuned").to_spec()
    assert get_strategy(spec).to_spec() == spec
    other = dict(spec)
    if "weights" in other:
        other["weights"] = {**other["weights"], "dist": other["weights"]["dist"] + 1.0}
    else:
        other["params"] = {k: v + 1.0 for k, v in other["params"].items()}
    with pytest.raises(ValueError, match="'coexplore_tuned' is a built-in strategy with other"):
        get_strategy(other)


def test_a_broken_shipped_file_is_named(tmp_path, monkeypatch):
    monkeypatch.setenv("COEXPLORE_STRATEGIES_DIR", str(tmp_path))
    (tmp_path / "coexplore_tuned.yaml").write_text("name: something_else\nweights: {dist: 1}\n")
    with pytest.raises(ValueError, match="coexplore_tuned.yaml' must hold a strategy spec named"):
        get_strategy("coexplore_tuned")
    (tmp_path / "coexplore_tuned.yaml").unlink()
    with pytest.raises(ValueError, match="cannot be read"):
        get_strategy("coexplore_tuned")


def test_it_reproduces_its_recorded_validation_score_on_the_check_subset(tmp_path):
    check = RECORD["check"]
    split = load_split(ROOT / "bench" / "splits.yaml")
    worlds = []
    for name in check["worlds"]:
        path = FIXTURES / f"{name}.yaml"
        split.check_world(name, path, ("validation",))    # the validation plan, byte for byte
        worlds.append((name, str(path)))
    instances = Instances(tuple(worlds), tuple(check["robots"]), tuple(check["seeds"]),
                          RECORD["engine_params"])
    score = score_strategy("coexplore_tuned", instances, tmp_path / "check.sqlite", "check",
                           baselines=RECORD["baselines"], workers=1)
    assert score.instances == check["instances"]
    assert score.score == pytest.approx(check["score"], abs=1e-6)
    assert {n: pytest.approx(v, abs=1e-6) for n, v in check["per_robots"].items()} \
        == score.per_robots
