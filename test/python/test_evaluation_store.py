"""The SQLite store and the normalisation of engine results."""

import numpy as np
import pytest

from coexplore.evaluation.records import normalise_series, normalise_summary, split_result
from coexplore.evaluation.store import ResultStore
from coexplore.evaluation.sweep import RunSpec

RUN = RunSpec(world="maze", world_ref="maze", strategy="coexplore", strategy_spec="coexplore",
              n_robots=2, seed=3, params={"max_time": 100}, sweep="s")
SUMMARY = {"world": "maze", "strategy": "coexplore", "n_robots": 2, "seed": 3,
           "t_90": 50.0, "t_95": 60.0, "t_99": None, "t_complete": None, "completed": False,
           "final_coverage": 0.97, "distance_total": 80.5, "distance_per_robot": [40.0, 40.5],
           "sim_time": 100.0, "wall_time": 0.4, "cycle_ms_p50": 3.0, "cycle_ms_p95": 7.5,
           "params": {"max_time": 100, "speed": 0.45}, "extra_key": "kept"}
SAMPLES = [{"t": 0.0, "coverage": 0.1, "n_frontiers": 3, "distance_total": 0.0,
            "distance_per_robot": [0.0, 0.0], "extra": {}},
           {"t": 5.0, "coverage": 0.3, "n_frontiers": 4, "distance_total": 4.0,
            "distance_per_robot": [2.0, 2.0], "extra": {"note": 1}}]


def test_record_and_read_back(tmp_path):
    with ResultStore(tmp_path / "r.sqlite") as store:
        run_id = store.record(RUN, SUMMARY, SAMPLES, run_wall_time=0.5, host="h")
        (row,) = store.runs()
        assert row["id"] == run_id and row["status"] == "ok" and row["error"] is None
        assert (row["world"], row["strategy"], row["n_robots"], row["seed"]) == \
            ("maze", "coexplore", 2, 3)
        assert row["t_90"] == 50.0 and row["t_99"] is None and row["completed"] == 0
        assert row["distance_per_robot"] == [40.0, 40.5]
        assert row["params"] == {"max_time": 100, "speed": 0.45}
        assert row["summary"]["extra_key"] == "kept"
        assert row["overrides"] == {"max_time": 100} and row["strategy_spec"] == "coexplore"
        samples = store.samples()[run_id]
        assert [s["t"] for s in samples] == [0.0, 5.0]
        assert samples[1]["distance_per_robot"] == [2.0, 2.0] and samples[1]["extra"] == \
            {"note": 1}
        assert store.existing() == {RUN.key(): "ok"}


def test_unique_key_and_atomic_transaction(tmp_path):
    with ResultStore(tmp_path / "r.sqlite") as store:
        first = store.record(RUN, SUMMARY, SAMPLES)
        # The same run stored again (another process finished it too) keeps the first row.
        assert store.record(RUN, SUMMARY, SAMPLES) == first
        assert store.count() == 1
        # A sample that cannot be written (no time) rolls back its run row too.
        other = RunSpec(**{**RUN.__dict__, "seed": 4})
        with pytest.raises(Exception):
            store.record(other, SUMMARY, [{"t": None}])
        assert store.count() == 1
        assert sum(len(v) for v in store.samples().values()) == 2
        # Same world/strategy/robots/seed with other overrides is another run.
        variant = RunSpec(**{**RUN.__dict__, "params": {"max_time": 200}})
        store.record(variant, SUMMARY, SAMPLES)
        assert store.count() == 2


def test_failed_run_and_replace(tmp_path):
    with ResultStore(tmp_path / "r.sqlite") as store:
        store.record(RUN, error="RuntimeError: boom")
        (row,) = store.runs(status="failed")
        assert row["error"] == "RuntimeError: boom" and row["t_90"] is None
        assert store.runs() == []
        store.record(RUN, SUMMARY, SAMPLES, replace=True)
        assert store.count() == 1 and store.count("ok") == 1
        assert store.conn.execute("SELECT COUNT(*) FROM samples").fetchone()[0] == 2


def test_normalise_series_layouts():
    as_list = [{"t": 0, "coverage": 0.0, "distance_per_robot": [0, 0], "n_frontiers": 2},
               {"t": 5, "coverage": 0.5, "distance_per_robot": [1.0, 2.0], "n_frontiers": 1}]
    columns = {"time": np.array([0.0, 5.0]), "coverage": [0.0, 0.5],
               "distance_0": [0, 1.0], "distance_1": [0, 2.0], "frontiers": [2, 1]}
    structured = np.array([(0.0, 0.0, 0.0, 0.0, 2), (5.0, 0.5, 1.0, 2.0, 1)],
                          dtype=[("t", "f8"), ("coverage", "f8"), ("d_0", "f8"),
                                 ("d_1", "f8"), ("n_frontiers", "i4")])
    for series in (as_list, columns, structured):
        samples = normalise_series(series)
        assert [s["t"] for s in samples] == [0.0, 5.0]
        assert samples[1]["distance_per_robot"] == [1.0, 2.0]
        assert samples[1]["distance_total"] == 3.0
        assert samples[1]["n_frontiers"] == 1 and samples[1]["coverage"] == 0.5
    with pytest.raises(ValueError, match="no time column"):
        normalise_series([{"coverage": 0.1}])


def test_normalise_summary_and_split_result():
    summary = normalise_summary({"t_90": np.float64(3.0), "completed": np.bool_(True),
                                 "distance_per_robot": np.array([1.0, 2.0]),
                                 "t_99": float("nan")})
    assert summary == {"t_90": 3.0, "completed": True, "distance_per_robot": [1.0, 2.0],
                       "t_99": None}

    class Result:
        series = [{"t": 0.0, "coverage": 0.2}]

        def summary(self):
            return {"t_90": 1.0}

    assert split_result(Result()) == ({"t_90": 1.0}, normalise_series(Result.series))
    assert split_result(({"a": 1}, []))[0] == {"a": 1}
    with pytest.raises(TypeError):
        split_result(42)
