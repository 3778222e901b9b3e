"""Issue 14: bounds stored with the runs (results store) and the report's T/T_LB, T/T_ref columns."""
import csv
import json

import pytest

from coexplore.evaluation.bound_cli import bound_main
from coexplore.evaluation.bounds import bound_at
from coexplore.evaluation.report import write_report
from coexplore.evaluation.store import ResultStore
from coexplore.evaluation.sweep import RunSpec

CURVE = [[0.5, 10.0], [0.99, 40.0], [0.999, 45.0], [1.0, 50.0]]


def make_db(path):
    with ResultStore(path) as store:
        for strategy, times in (("nextfrontier", [100.0, 120.0]), ("coexplore", [150.0, 90.0])):
            for seed, t in enumerate(times):
                run = RunSpec("maze", "maze", strategy, strategy, 2, seed, {"max_time": 200}, "hand")
                store.record(run, {"t_complete": t, "t_99": t - 10, "completed": True,
                                   "final_coverage": 1.0 if seed == 0 else 0.9995,
                                   "distance_total": 1.0, "sim_time": t})
        for seed, (lb, ref) in enumerate(((50.0, 100.0), (40.0, 80.0))):
            store.record_bounds("maze", 2, seed, {"max_time": 200},
                                {"t_lb": lb, "t_lb_99": 40.0, "t_ref": ref,
                                 "lb_curve": [[c[0], c[1] * lb / 50.0] for c in CURVE]})


def test_bounds_are_stored_per_configuration_and_replaced(tmp_path):
    db = tmp_path / "r.sqlite"
    make_db(db)
    with ResultStore(db) as store:
        bounds = store.bounds()
        assert set(bounds) == {("maze", 2, s, '{"max_time":200}') for s in (0, 1)}
        store.record_bounds("maze", 2, 0, {"max_time": 200}, {"t_lb": 1.0})
        assert store.bounds()[("maze", 2, 0, '{"max_time":200}')]["t_lb"] == 1.0
        row = store.conn.execute("SELECT t_lb, t_ref FROM bounds WHERE seed = 1").fetchone()
        assert tuple(row) == (40.0, 80.0)


def test_bound_at_takes_the_largest_tabulated_level_not_above():
    assert bound_at(CURVE, 1.0) == 50.0
    assert bound_at(CURVE, 0.9995) == 45.0
    assert bound_at(CURVE, 0.995) == 40.0
    assert bound_at(CURVE, 0.4) is None


def test_report_writes_ratios_against_the_bracket(tmp_path):
    db = tmp_path / "r.sqlite"
    make_db(db)
    files = write_report(db, tmp_path / "out", plots=True)
    names = {f.name for f in files}
    assert {"bounds.md", "bounds.csv", "bounds_ratio.png"} <= names
    rows = {r["strategy"]: r for r in csv.DictReader(open(tmp_path / "out" / "bounds.csv"))}
    # coexplore: seed 0: 150 / 50 (full coverage), 150 / 100; seed 1: 90 / 36 (bound at
    # coverage 0.9995 = 45 * 40 / 50), 90 / 80
    nf = rows["nextfrontier"]
    assert float(nf["t_over_ref_mean"]) == pytest.approx((100 / 100 + 120 / 80) / 2)
    assert float(rows["coexplore"]["t_over_lb_mean"]) == pytest.approx((150 / 50 + 90 / 36) / 2)
    assert float(rows["coexplore"]["t99_over_lb99_mean"]) == pytest.approx((140 / 40 + 80 / 40) / 2)
    text = (tmp_path / "out" / "bounds.md").read_text()
    assert "| coexplore |" in text and "T_LB / T_ref" in text
    assert "bounds.md" in (tmp_path / "out" / "README.md").read_text()


def test_report_without_bounds_writes_no_bounds_files(tmp_path):
    db = tmp_path / "r.sqlite"
    with ResultStore(db) as store:
        store.record(RunSpec("maze", "maze", "coexplore", "coexplore", 2, 0, {}, "hand"),
                     {"t_complete": 10.0, "completed": True, "final_coverage": 1.0})
    names = {f.name for f in write_report(db, tmp_path / "out", plots=False)}
    assert "bounds.md" not in names


def test_bound_cli_usage_errors(capsys):
    assert bound_main(["--world", "maze"]) == 2
    assert "--robots" in capsys.readouterr().err
    assert bound_main(["--world", "maze", "--robots", "2", "--param", "max_speed=-1"]) == 2
    assert "max_speed" in capsys.readouterr().err
    assert bound_main(["--world", "nowhere", "--robots", "2"]) == 2
    assert "nowhere" in capsys.readouterr().err


def test_bound_cli_prints_one_json_line_and_stores_it(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("COEXPLORE_CACHE_DIR", str(tmp_path / "cache"))
    db = tmp_path / "b.sqlite"
    assert bound_main(["--world", "maze", "--robots", "2", "--seed", "1", "--no-reference",
                       "--param", "max_time=100", "--db", str(db)]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert len(lines) == 1
    out = json.loads(lines[0])
    assert out["world"] == "maze" and out["n_robots"] == 2 and out["seed"] == 1
    assert 0 < out["t_lb_90"] <= out["t_lb_99"] <= out["t_lb"]
    with ResultStore(db) as store:
        assert store.bounds()[("maze", 2, 1, '{"max_time":100}')]["t_lb"] == out["t_lb"]
