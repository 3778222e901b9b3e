"""Robot-robot interaction in the results store and the report (issue 10, item 8): the summary
keys proximity_fraction and robot_blocks get columns (added to databases written before them),
coexplore report tabulates them per strategy, and every report says which simulator fidelity
its runs used (runs recorded before the parameter existed are v1's, ideal)."""
import csv
import sqlite3

import pytest

from coexplore.evaluation import store as store_module
from coexplore.evaluation.report import write_report
from coexplore.evaluation.store import ResultStore
from coexplore.evaluation.sweep import RunSpec

#: (strategy, seed) -> (proximity_fraction, robot_blocks)
VALUES = {("nearest", 0): (0.6, 10), ("nearest", 1): (0.8, 14),
          ("nextfrontier", 0): (0.1, 1), ("nextfrontier", 1): (0.3, 3)}


def _summary(t, params, **extra):
    return {"t_complete": t, "t_90": t, "t_95": t, "t_99": t, "completed": True,
            "final_coverage": 1.0, "distance_total": 10.0, "distance_per_robot": [5.0, 5.0],
            "sim_time": t, "wall_time": 0.1, "params": params, **extra}


def _old_database(path):
    """A database as v1 wrote it: no interaction columns, summaries without the keys or fidelity."""
    schema = store_module._SCHEMA.replace(", proximity_fraction REAL, robot_blocks INTEGER", "")
    assert "proximity_fraction" not in schema
    conn = sqlite3.connect(str(path))
    conn.executescript(schema)
    conn.execute("INSERT INTO meta (key, value) VALUES ('schema_version', '1')")
    conn.execute(
        "INSERT INTO runs (world, world_ref, strategy, strategy_spec, n_robots, seed, overrides, "
        "sweep, status, t_complete, completed, params, summary) VALUES "
        "('maze', 'maze', 'nearest', '\"nearest\"', 2, 7, '{}', 'v1', 'ok', 100.0, 1, ?, ?)",
        ('{"max_time": 200}', '{"t_complete": 100.0, "params": {"max_time": 200}}'))
    conn.commit()
    conn.close()


def test_an_old_database_gains_the_columns_and_stays_readable_and_writable(tmp_path):
    db = tmp_path / "old.sqlite"
    _old_database(db)
    with ResultStore(db) as store:
        (old,) = store.runs()
        assert old["proximity_fraction"] is None and old["robot_blocks"] is None
        run = RunSpec("maze", "maze", "nearest", "nearest", 2, 8, {}, "stage")
        store.record(run, _summary(90.0, {"fidelity": "stage"}, proximity_fraction=0.25,
                                   robot_blocks=3))
        new = store.runs()[1]
        assert (new["proximity_fraction"], new["robot_blocks"]) == (0.25, 3)
    with ResultStore(db) as store:   # reopening changes nothing
        assert store.count() == 2


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("interaction")
    db = tmp / "r.sqlite"
    _old_database(db)                                   # one v1 run (ideal, no keys)
    with ResultStore(db) as store:
        for (strategy, seed), (near, blocks) in VALUES.items():
            run = RunSpec("maze", "maze", strategy, strategy, 2, seed, {}, "v1")
            store.record(run, _summary(100.0 + seed, {"fidelity": "stage"},
                                       proximity_fraction=near, robot_blocks=blocks))
    write_report(db, tmp / "out", plots=False)
    return tmp / "out"


def test_interaction_is_reported_per_strategy(report):
    with open(report / "interaction.csv", newline="") as handle:
        rows = {(r["world"], r["strategy"]): r for r in csv.DictReader(handle)}
    nearest = rows[("all worlds", "nearest")]
    assert int(nearest["runs"]) == 3 and nearest["fidelity"] == "ideal/stage"
    assert float(nearest["proximity_fraction_mean"]) == pytest.approx(0.7)
    assert int(nearest["proximity_fraction_n"]) == 2            # the v1 run has no value
    assert float(nearest["robot_blocks_mean"]) == pytest.approx(12.0)
    assert float(nearest["robot_blocks_std"]) == pytest.approx(2 ** 0.5 * 2)
    nf = rows[("maze", "nextfrontier")]
    assert float(nf["proximity_fraction_mean"]) == pytest.approx(0.2)
    assert nf["fidelity"] == "stage"
    md = (report / "interaction.md").read_text()
    assert "| nearest | 3 | ideal/stage | 70.0 ± 14.1 % | 12.0 ± 2.8 |" in md


def test_the_report_says_which_fidelity_its_runs_used(report):
    index = (report / "README.md").read_text()
    assert "Simulator fidelity: `ideal` (1 runs), `stage` (4 runs)" in index
    assert "## Robot-robot interaction (all worlds)" in index
    with open(report / "runs.csv", newline="") as handle:
        runs = list(csv.DictReader(handle))
    assert [r["fidelity"] for r in runs] == ["ideal", "stage", "stage", "stage", "stage"]
    assert runs[0]["proximity_fraction"] == "" and runs[1]["robot_blocks"] == "10"
