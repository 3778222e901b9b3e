"""Running sweeps: exact rows, resume, failures, SIGKILL + resume, dask, the real engine."""
import json
import logging
import os
import signal
import sqlite3
import subprocess
import sys
import time
from contextlib import closing
from pathlib import Path

import pytest

import coexplore
from coexplore.evaluation.runner import run_sweep
from coexplore.evaluation.store import ResultStore
from coexplore.evaluation.sweep import load_sweep, parse_sweep
from coexplore.evaluation.synthetic import synthetic_run
from evaluation_fixtures import TINY_SWEEP, expected_runs, write_sweep

WALL_CLOCK_KEYS = ("wall_time", "cycle_ms_p50", "cycle_ms_p95")


def stored(db):
    """Run key -> (row, samples) of every run in the database."""
    with ResultStore(db) as store:
        rows = store.runs(status=None)
        samples = store.samples()
    from coexplore.evaluation.store import key_of_row
    keys = [key_of_row(r) for r in rows]
    assert len(keys) == len(set(keys)), "duplicate runs"
    return {key_of_row(r): (r, samples.get(r["id"], [])) for r in rows}


def check_rows_match_reference(db, sweep, complete=True):
    """Every stored run equals the synthetic engine's own output, samples included."""
    reference = expected_runs(sweep)
    rows = stored(db)
    if complete:
        assert set(rows) == set(reference)
    else:
        assert set(rows) <= set(reference)
    for key, (row, samples) in rows.items():
        summary, series = reference[key]
        assert row["status"] == "ok", row["error"]
        assert row["summary"] == json.loads(json.dumps(summary))
        assert row["t_complete"] == summary["t_complete"]
        assert row["final_coverage"] == pytest.approx(summary["final_coverage"])
        assert len(samples) == len(series) > 0
        assert [s["t"] for s in samples] == [s["t"] for s in series]
        assert samples[-1]["distance_per_robot"] == series[-1]["distance_per_robot"]
    return rows


@pytest.mark.parametrize("workers", [1, 2])
def test_tiny_sweep_gives_exactly_the_expected_rows_and_rerun_adds_none(tmp_path, workers):
    sweep = load_sweep(write_sweep(tmp_path, TINY_SWEEP))
    db = tmp_path / "results.sqlite"
    outcome = run_sweep(sweep, db, workers=workers, run_fn=synthetic_run, progress=False)
    assert (outcome.total, outcome.done, outcome.failed, outcome.skipped) == (16, 16, 0, 0)
    rows = check_rows_match_reference(db, sweep)
    assert len(rows) == 16
    with ResultStore(db) as store:
        n_samples = store.conn.execute("SELECT COUNT(*) FROM samples").fetchone()[0]
    again = run_sweep(sweep, db, workers=workers, run_fn=synthetic_run, progress=False)
    assert (again.done, again.failed, again.skipped) == (0, 0, 16)
    with ResultStore(db) as store:
        assert store.count() == 16
        assert store.conn.execute("SELECT COUNT(*) FROM samples").fetchone()[0] == n_samples


def test_extending_a_sweep_runs_only_the_new_runs(tmp_path):
    db = tmp_path / "results.sqlite"
    run_sweep(dict(TINY_SWEEP, seeds=1), db, workers=1, run_fn=synthetic_run, progress=False)
    outcome = run_sweep(dict(TINY_SWEEP, seeds=2), db, workers=1, run_fn=synthetic_run,
                        progress=False)
    assert (outcome.done, outcome.skipped) == (8, 8)
    check_rows_match_reference(db, parse_sweep(TINY_SWEEP))


def test_failing_runs_are_recorded_and_do_not_stop_the_sweep(tmp_path):
    data = dict(TINY_SWEEP, params={"max_time": 240, "fail_seeds": [1]})
    db = tmp_path / "results.sqlite"
    outcome = run_sweep(data, db, workers=2, run_fn=synthetic_run, progress=False)
    assert (outcome.done, outcome.failed) == (8, 8)
    with ResultStore(db) as store:
        failed = store.runs(status="failed")
        assert len(failed) == 8 and {r["seed"] for r in failed} == {1}
        assert all("RuntimeError: synthetic failure for seed 1" in r["error"] for r in failed)
        assert store.conn.execute(
            "SELECT COUNT(*) FROM samples JOIN runs ON runs.id = samples.run_id "
            "WHERE runs.status = 'failed'").fetchone()[0] == 0
    # Failures count as finished; --retry-failed reruns them (here they fail again, replaced).
    assert run_sweep(data, db, workers=1, run_fn=synthetic_run, progress=False).skipped == 16
    retry = run_sweep(data, db, workers=1, run_fn=synthetic_run, progress=False,
                      retry_failed=True)
    assert (retry.done, retry.failed, retry.skipped) == (0, 8, 8)
    with ResultStore(db) as store:
        assert store.count() == 16


def test_a_run_that_kills_its_worker_is_isolated_and_recorded(tmp_path):
    data = dict(TINY_SWEEP, worlds=["open"], params={"max_time": 240, "crash_seeds": [1]})
    db = tmp_path / "results.sqlite"
    outcome = run_sweep(data, db, workers=2, run_fn=synthetic_run, progress=False)
    assert (outcome.done, outcome.failed) == (4, 4)
    with ResultStore(db) as store:
        failed = store.runs(status="failed")
        assert {r["seed"] for r in failed} == {1}
        assert all("worker process died" in r["error"] for r in failed)
        assert store.count() == 8


def _env_with_package():
    env = dict(os.environ)
    package_parent = str(Path(coexplore.__path__[0]).parent)
    env["PYTHONPATH"] = os.pathsep.join([package_parent] + [p for p in
                                         env.get("PYTHONPATH", "").split(os.pathsep) if p])
    return env


def test_sigkill_mid_sweep_then_resume_gives_exactly_the_expected_rows(tmp_path):
    data = dict(TINY_SWEEP, params={"max_time": 240, "sleep": 0.4})
    path = write_sweep(tmp_path, data)
    sweep = load_sweep(path)
    db = tmp_path / "results.sqlite"
    process = subprocess.Popen(
        [sys.executable, "-m", "coexplore.evaluation.cli", "bench", str(path), "--db", str(db),
         "--workers", "2", "--no-progress",
         "--engine", "coexplore.evaluation.synthetic:synthetic_run"],
        env=_env_with_package(), start_new_session=True, stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE)
    deadline = time.monotonic() + 60
    count = 0
    try:
        while time.monotonic() < deadline and process.poll() is None:
            if db.exists():
                try:
                    with closing(sqlite3.connect(str(db), timeout=5)) as conn:
                        count = conn.execute("SELECT COUNT(*) FROM runs").fetchall()[0][0]
                except sqlite3.OperationalError:
                    count = 0     # schema not created yet
                if count >= 5:
                    break
            time.sleep(0.05)
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)   # the sweep and its pool workers
        process.wait(timeout=30)
    assert process.returncode == -signal.SIGKILL, process.stderr.read().decode()
    partial = check_rows_match_reference(db, sweep, complete=False)
    assert 5 <= len(partial) < 16
    outcome = run_sweep(sweep, db, workers=2, run_fn=synthetic_run, progress=False)
    assert outcome.skipped == len(partial) and outcome.done == 16 - len(partial)
    check_rows_match_reference(db, sweep)


def test_dask_local_cluster_gives_the_same_summaries(tmp_path):
    distributed = pytest.importorskip("distributed")
    sweep = load_sweep(write_sweep(tmp_path, TINY_SWEEP))
    local_db, dask_db = tmp_path / "local.sqlite", tmp_path / "dask.sqlite"
    run_sweep(sweep, local_db, workers=2, run_fn=synthetic_run, progress=False)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None, silence_logs=logging.ERROR) as cluster:
        outcome = run_sweep(sweep, dask_db, scheduler=cluster.scheduler_address,
                            run_fn=synthetic_run, progress=False)
    assert (outcome.done, outcome.failed) == (16, 0)

    def summaries(db):
        return {key: ({k: v for k, v in row["summary"].items() if k not in WALL_CLOCK_KEYS},
                      [(s["t"], s["coverage"]) for s in samples])
                for key, (row, samples) in stored(db).items()}

    assert summaries(dask_db) == summaries(local_db)
    assert len(summaries(dask_db)) == 16
    with ResultStore(dask_db) as store:
        assert {r["host"] for r in store.runs()} != {None}


def test_real_engine_tiny_sweep(tmp_path):
    try:
        from coexplore.sim import Episode  # noqa: F401
    except ImportError:
        pytest.skip("coexplore.sim.Episode (the in-process engine) is not available yet")
    sweep = parse_sweep({"worlds": ["open"], "strategies": ["coexplore", "nearest"],
                         "robots": [2], "seeds": 1, "params": {"max_time": 20}})
    db = tmp_path / "results.sqlite"
    outcome = run_sweep(sweep, db, workers=1, progress=False)
    with ResultStore(db) as store:
        failed = store.runs(status="failed")
        assert not failed, failed[0]["error"]
        rows = store.runs()
        samples = store.samples()
    assert outcome.done == 2 and len(rows) == 2
    for row in rows:
        assert row["sim_time"] is not None and 0 < row["sim_time"] <= 20 + 1e-6
        assert 0.0 <= row["final_coverage"] <= 1.0
        assert row["params"], "the engine records every parameter"
        assert len(samples[row["id"]]) >= 1


def _office_run(**params):
    from coexplore.evaluation.sweep import RunSpec
    return RunSpec(world="office", world_ref="office", strategy="coexplore",
                   strategy_spec="coexplore", n_robots=3, seed=1, params=params)


def test_digest_neutral_parameters_at_their_defaults_leave_the_digest_as_without_them():
    """Issue 24's parameters (and issue 21's looks) at their defaults are not in the digest, so a store made before
    they existed stays current; given any other value, each one changes the digest."""
    import dataclasses
    from coexplore.evaluation.runner import inputs_digest
    from coexplore.sim.params import DIGEST_NEUTRAL_DEFAULTS, SimParams
    fields = {f.name for f in dataclasses.fields(SimParams)}
    assert set(DIGEST_NEUTRAL_DEFAULTS) <= fields
    held = SimParams().digest_dict()
    assert not set(held) & set(DIGEST_NEUTRAL_DEFAULTS)
    assert set(held) == fields - set(DIGEST_NEUTRAL_DEFAULTS)
    defaults = SimParams.defaults()
    base = inputs_digest(_office_run())
    assert inputs_digest(_office_run(**{name: defaults[name] for name in
                                        DIGEST_NEUTRAL_DEFAULTS})) == base
    other_values = {"comm_range": 10.0, "comm_model": "line_of_sight", "comm_relay": False,
                    "coordination": "decentralised", "claim_timeout": 5.0, "comm_base": "1,2",
                    "robot_failures": "1@30", "comm_base_failure": 60.0, "comm_return": True,
                    "look_limit": 2, "look_settle": 5.0}
    assert set(other_values) == set(DIGEST_NEUTRAL_DEFAULTS)
    digests = {base}
    for name, value in other_values.items():
        extra = {"comm_range": 10.0} if name == "coordination" else {}
        if name == "coordination":   # decentralised needs the relay it has by default
            digests.add(inputs_digest(_office_run(coordination=value, **extra)))
        else:
            digests.add(inputs_digest(_office_run(**{name: value})))
    assert len(digests) == 1 + len(other_values)


def test_a_parameter_outside_the_neutral_list_is_in_the_digest_at_its_default():
    """Only the listed parameters are dropped: a run's every other parameter, default or not,
    is held (a changed default must rerun the stored runs)."""
    from coexplore.sim.params import SimParams
    held = SimParams().digest_dict()
    assert held["fidelity"] == SimParams().fidelity
    assert held["failures_per_robot"] is True
    assert SimParams.from_overrides({"comm_relay": False}).digest_dict()["comm_relay"] is False


#: inputs_digest of _office_run() since issue 25's end-pass viewpoints (end_view_distance,
#: default 5.3 m), which change runs at their default and so made every stored run stale on
#: purpose (before it, since the end rule end_unknown_area: 2b8376bc35eb0ab92dc1034614e40367e4cf4f
#: 17ebbdb63c9ae94d0985c60968; before that, main 8f578bb, the last commit before issue 24's
#: parameters, to f2fd1c5: 85d06d70083ccbefe0489d4f76bb1b0ed2907a0272fbff1d837c6bd87838837c).
DIGEST_BEFORE_ISSUE_24 = "dbe1d15128bf7fc8afc536f030a7a3c4496cec65c919b9c54d376d7109528d94"


def test_stores_made_before_issue_24_stay_current():
    """The digest of a default office run is still the one pinned above (issue 24's parameters
    did not change it; issue 25's end rule and end-pass viewpoints did, on purpose). When this
    fails, a change made every stored run stale (a default, the office world, the coexplore
    spec or ENGINE_VERSION changed): if that is meant, say so in the commit and update the pin
    and its commit; if not, put the new parameter in SimParams' DIGEST_NEUTRAL_DEFAULTS."""
    from coexplore.evaluation.runner import inputs_digest
    assert inputs_digest(_office_run()) == DIGEST_BEFORE_ISSUE_24
