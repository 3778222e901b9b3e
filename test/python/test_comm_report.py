"""The communication sweep's report (coexplore.evaluation.comm_report): censoring, pairing of
instances across settings, the bootstrap against a direct computation."""
import math

import numpy as np

from coexplore.evaluation import comm_report
from coexplore.evaluation.comm_report import CommRun, bootstrap_mean, paired_percent


def _run(world, strategy, t_99, t_base_99, n_robots=3, seed=0, **overrides):
    return CommRun({"world": world, "strategy": strategy, "n_robots": n_robots, "seed": seed,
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
    assert rows[0][7] == "37.5"                 # (1200-300)/1200 = 75 %, 0 %: mean 37.5; 2 pairs:
    #                                             no interval
    table, plotted = comm_report.time_vs_range(runs, n_boot=100)
    five = [r for r in table if r[:4] == ["disc", "centralised", "5 m", "no"]][0]
    assert five[5] == "2/2" and five[8] == "1/2"
    # ratios to the same instance at inf: t_99 150/100 and 90/80
    assert five[7] == f"{(1.5 + 90 / 80) / 2:.2f}"
    assert plotted[("disc", "centralised", False, "t_base_99", 5.0)][0] == (1200.0 + 120.0) / 2


def test_the_report_writes_its_tables_and_plots(tmp_path, monkeypatch):
    runs = [_run("maze", "nearest", 100.0, 110.0),
            _run("maze", "nearest", 150.0, None, comm_range=5.0, coordination="decentralised")]
    monkeypatch.setattr(comm_report, "load_runs", lambda db, sweep=None: runs)
    assert comm_report.main(["--db", "x.sqlite", "--out", str(tmp_path), "--bootstrap", "50"]) == 0
    for name in ("time_vs_range.md", "return.md", "runs.csv", "time_vs_range.png",
                 "base_coverage.png", "team_size.md", "team_size.png"):
        assert (tmp_path / name).stat().st_size > 0, name


def test_only_instances_with_every_setting_count():
    runs = [_run("maze", "nearest", 100.0, 110.0),
            _run("maze", "nearest", 150.0, None, comm_range=5.0),
            _run("open", "nearest", 80.0, 80.0)]              # open has no 5 m run
    kept, left_out = comm_report.balanced(runs)
    assert kept == runs[:2] and left_out == [("open", "nearest", 3, 0)]


def _team(n_robots, worlds, t_inf, t_plain, t_base_plain, t_base_return, t_return=None):
    """One instance per world: inf, 5 m decentralised plain and with comm_return."""
    runs = []
    for k, world in enumerate(worlds):
        runs += [_run(world, "nearest", t_inf, t_inf, n_robots=n_robots, seed=k),
                 _run(world, "nearest", t_plain, t_base_plain, n_robots=n_robots, seed=k,
                      comm_range=5.0, coordination="decentralised"),
                 _run(world, "nearest", t_plain if t_return is None else t_return,
                      t_base_return, n_robots=n_robots, seed=k, comm_range=5.0,
                      coordination="decentralised", comm_return=True)]
    return runs


def test_the_team_size_table_splits_by_robots_and_gives_intervals_from_six_instances():
    six = [f"w{k}" for k in range(6)]
    runs = _team(2, six, 100.0, 150.0, None, 300.0) + _team(5, six[:3], 50.0, 50.0, 60.0, 60.0)
    rows, plotted = comm_report.team_size_table(runs, n_boot=100)
    by = {(r[0], r[1]): r for r in rows}
    assert [r[:2] for r in rows] == [
        ["2", "inf"], ["2", "5 m disc decentralised"], ["2", "5 m disc decentralised + return"],
        ["5", "inf"], ["5", "5 m disc decentralised"], ["5", "5 m disc decentralised + return"]]
    two = by[("2", "5 m disc decentralised")]
    assert two[2] == "6" and two[3] == "6/6" and two[6] == "0/6"
    assert two[5] == "1.50 [1.50, 1.50]"              # 150 / 100 in every instance: 6 of them
    assert two[8].startswith("12.00 [")                # never: 1200 / 100
    assert plotted[(2, (5.0, "disc", "decentralised", False), "t_99")][0] == 1.5
    five = by[("5", "5 m disc decentralised")]
    assert five[2] == "3" and five[5] == "1.00" and five[8] == "1.20"   # 3 instances: no interval
    # the ratio is to the same team size's inf runs, not to the 2-robot ones
    assert by[("5", "inf")][4] == "50"


def test_the_team_size_return_table_counts_sooner_equal_later_per_team():
    runs = (_team(3, ["a", "b"], 100.0, 150.0, None, 300.0)
            + _team(3, ["c"], 100.0, 150.0, 200.0, 200.0, t_return=140.0)
            + _team(4, ["a"], 80.0, 90.0, 100.0, 120.0))
    rows = comm_report.team_size_return_table(runs, n_boot=100)
    assert [r[:5] for r in rows] == [["3", "5 m", "disc", "decentralised", "3"],
                                     ["4", "5 m", "disc", "decentralised", "1"]]
    three, four = rows
    assert three[5] == "1 / 3"                          # t_base_99 reached plain / return
    assert three[9] == "2 / 1 / 0" and three[10] == "1 / 2 / 0"
    # % sooner: (1200-300)/1200 twice and 0: mean 50 %
    assert three[8] == "50.0"
    assert four[9] == "0 / 0 / 1" and four[8] == "-20.0"
