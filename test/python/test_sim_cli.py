"""The coexplore command line (run through scripts/coexplore, as rosrun would)."""
import csv
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
SCRIPT = REPO / "scripts" / "coexplore"


def coexplore(*args, timeout=120):
    return subprocess.run([sys.executable, str(SCRIPT), *args], capture_output=True, text=True,
                          timeout=timeout, env=dict(os.environ))


def test_run_prints_the_summary_and_writes_series_and_picture(tmp_path):
    out = tmp_path / "run"
    proc = coexplore("run", "--world", "open", "--strategy", "nearest", "--robots", "2",
                     "--seed", "3", "--max-time", "30", "--out", str(out),
                     "--param", "range_noise=0.01", "--param", "scan_integration=every_scan")
    assert proc.returncode == 0, proc.stderr
    summary = json.loads(proc.stdout)             # stdout is exactly one JSON object
    assert (summary["world"], summary["strategy"], summary["n_robots"], summary["seed"]) == \
        ("open", "nearest", 2, 3)
    assert summary["params"]["max_time"] == 30.0
    assert summary["params"]["range_noise"] == 0.01
    assert summary["params"]["scan_integration"] == "every_scan"
    assert summary["params"]["fidelity"] == "stage"          # the default profile
    assert 0.0 <= summary["proximity_fraction"] <= 1.0 and summary["robot_blocks"] >= 0
    assert "coexplore:" in proc.stderr            # logs go to stderr
    rows = list(csv.DictReader((out / "series.csv").open()))
    assert float(rows[-1]["t"]) == summary["sim_time"]
    assert {"t", "coverage", "n_frontiers", "distance_0", "distance_1"} <= set(rows[0])
    assert (out / "map.png").read_bytes()[:4] == b"\x89PNG"
    assert json.loads((out / "summary.json").read_text())["seed"] == 3


def test_inline_strategy_spec():
    proc = coexplore("run", "--world", "open", "--robots", "2", "--max-time", "10", "--quiet",
                     "--strategy", "{name: mine, weights: {size: 1, rank: 1, dist: 2}}")
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["strategy"] == "mine"
    assert proc.stderr == ""


def test_fidelity_is_settable_in_run_and_in_sweeps(tmp_path):
    proc = coexplore("run", "--world", "open", "--robots", "2", "--max-time", "10", "--quiet",
                     "--fidelity", "ideal")
    assert proc.returncode == 0, proc.stderr
    summary = json.loads(proc.stdout)
    assert summary["params"]["fidelity"] == "ideal" and summary["robot_blocks"] == 0
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text("name: f\nworlds: [open]\nstrategies: [nearest]\nrobots: [2]\nseeds: 1\n"
                     "params: {max_time: 10, fidelity: ideal}\n")
    db = tmp_path / "r.sqlite"
    proc = coexplore("bench", str(sweep), "--db", str(db), "--no-progress", "--workers", "1")
    assert proc.returncode == 0, proc.stderr
    from coexplore.evaluation.store import ResultStore
    with ResultStore(db) as store:
        (run,) = store.runs()
    assert run["params"]["fidelity"] == "ideal" and run["overrides"]["fidelity"] == "ideal"
    assert run["robot_blocks"] == 0 and run["proximity_fraction"] is not None


def test_strategies_lists_the_registry():
    proc = coexplore("strategies")
    assert proc.returncode == 0
    names = [line.split()[0] for line in proc.stdout.splitlines()]
    for name in ("coexplore", "co122", "co122_repo", "nearest", "minpos", "nextfrontier",
                 "burgard", "greedy"):
        assert name in names


@pytest.mark.parametrize("args, message", [
    (["run", "--world", "atlantis"], "unknown world"),
    (["run", "--world", "office", "--strategy", "bogus"], "unknown strategy"),
    (["run", "--world", "office", "--robots", "0"], "--robots"),
    (["run", "--world", "office", "--robots", "many"], "invalid int"),
    (["run", "--world", "office", "--robots", "40"], "starts"),
    (["run", "--world", "office", "--param", "warp=9"], "unknown parameter"),
    (["run", "--world", "office", "--param", "noequals"], "key=value"),
    (["run", "--world", "office", "--param", "max_speed=fast"], "max_speed"),
    (["run", "--world", "office", "--max-time", "-5"], "--max-time"),
    (["run", "--world", "office", "--fidelity", "ghost"], "--fidelity"),
    (["run"], "--world"),
    (["frobnicate"], "unknown command"),
])
def test_bad_arguments_give_one_line_and_exit_code_2(args, message):
    proc = coexplore(*args)
    assert proc.returncode == 2, (proc.stdout, proc.stderr)
    assert "Traceback" not in proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], proc.stderr
    assert proc.stdout == ""


def test_bad_world_file_gives_one_line(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("image: missing.png\nresolution: 0.05\norigin: [0, 0, 0]\n")
    proc = coexplore("run", "--world", str(bad))
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert "missing.png" in proc.stderr and len(proc.stderr.strip().splitlines()) == 1


def test_help_and_evaluation_subcommands_dispatch():
    assert coexplore("--help").returncode == 0
    assert coexplore("run", "--help").returncode == 0
    bench = coexplore("bench", "--help")
    assert bench.returncode == 0 and "bench" in bench.stdout
    assert coexplore("report", "--help").returncode == 0
