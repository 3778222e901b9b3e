"""The communication sweep's report (coexplore.evaluation.comm_report): censoring, pairing of
instances across settings, the bootstrap against a direct computation."""
import math

import numpy as np

from coexplore.evaluation import comm_report
from coexplore.evaluation.comm_report import CommRun, bootstrap_mean, paired_percent


def _run(world, strategy, t_99, t_base_99, **overrides):
    return CommRun({"world": world, "strategy": strategy, "n_robots": 3, "seed": 0,
                    "params": {"max_time": 1200.0}, "overrides": overrides, "t_99": t_99,
                    "t_base_90": t_base_99, "t_base_99": t_base_99, "sim_time": 500.0,
                    "summary": {"outcome": "completed",
                                "base_coverage_series": [[0.0, 0.1], [10.0, 0.5]]}})


def test_bootstrap_mean_matches_a_direct_resampling():
    values = [3.0, 1.0, 4.0, 1.0, 5.0, 9.0]
    mean, low, high = bootstrap_mean(values, n_boot=500, seed=3)
    rng = np.random.default_rng(3)
    x = np.array(values)
    direct = [x[rng.integers(0, len(x), len(x))].mean() for _ in range(500)]
    assert mean == np.mean(values)
    assert low <= mean <= high
    assert math.isclose(low, np.quantile(direct, 0.025)) and \
        math.isclose(high, np.quantile(direct, 0.975))


def test_paired_percent_is_positive_when_the_option_is_faster():
    mean, low, high = paired_percent([200.0, 100.0], [100.0, 100.0], n_boot=200)
    assert mean == 25.0 and 0.0 <= low <= high <= 50.0


def test_never_reached_counts_as_max_time_and_instances_pair_across_settings():
    runs = [_run("maze", "nearest", 100.0, 110.0),                       # inf: every setting's
            _run("maze", "nearest", 150.0, None, comm_range=5.0, coordination="centralised"),
            _run("maze", "nearest", 150.0, 300.0, comm_range=5.0, coordination="centralised",
                 comm_return=True),
            _run("open", "nearest", 80.0, 80.0),
            _run("open", "nearest", 90.0, 120.0, comm_range=5.0, coordination="centralised"),
            _run("open", "nearest", 90.0, 120.0, comm_range=5.0, coordination="centralised",
                 comm_return=True)]
    assert runs[1].censored("t_base_99") == 1200.0
    rows = comm_report.return_table(runs, n_boot=100)
    assert len(rows) == 1 and rows[0][:4] == ["5 m", "disc", "centralised", "2"]
    assert rows[0][4] == "1 / 2"                       # t_base_99 reached plain / return
    assert rows[0][7].startswith("37.5 ")              # (1200-300)/1200 = 75 %, 0 %: mean 37.5
    table, plotted = comm_report.time_vs_range(runs, n_boot=100)
    five = [r for r in table if r[:4] == ["disc", "centralised", "5 m", "no"]][0]
    assert five[5] == "2/2" and five[8] == "1/2"
    # ratios to the same instance at inf: t_99 150/100 and 90/80
    assert five[7].startswith(f"{(1.5 + 90 / 80) / 2:.2f} ")
    assert plotted[("disc", "centralised", False, "t_base_99", 5.0)][0] == (1200.0 + 120.0) / 2


def test_the_report_writes_its_tables_and_plots(tmp_path, monkeypatch):
    runs = [_run("maze", "nearest", 100.0, 110.0),
            _run("maze", "nearest", 150.0, None, comm_range=5.0, coordination="decentralised")]
    monkeypatch.setattr(comm_report, "load_runs", lambda db, sweep=None: runs)
    assert comm_report.main(["--db", "x.sqlite", "--out", str(tmp_path), "--bootstrap", "50"]) == 0
    for name in ("time_vs_range.md", "return.md", "runs.csv", "time_vs_range.png",
                 "base_coverage.png"):
        assert (tmp_path / name).stat().st_size > 0, name


def test_only_instances_with_every_setting_count():
    runs = [_run("maze", "nearest", 100.0, 110.0),
            _run("maze", "nearest", 150.0, None, comm_range=5.0),
            _run("open", "nearest", 80.0, 80.0)]              # open has no 5 m run
    kept, left_out = comm_report.balanced(runs)
    assert kept == runs[:2] and left_out == [("open", "nearest", 3, 0)]
