"""coexplore report: every promised file, tables checked against hand computations."""
import csv
import math

import numpy as np
import pytest
from PIL import Image
from scipy.stats import mannwhitneyu

from coexplore.evaluation.cli import report_main
from coexplore.evaluation.report import ReportError, write_report
from coexplore.evaluation.stats import describe, percent_better
from coexplore.evaluation.store import ResultStore
from coexplore.evaluation.sweep import RunSpec

# Exploration times (t_complete) by hand; None = not completed before max_time.
TIMES = {
    ("maze", "nextfrontier", 2): [100.0, 110.0],
    ("maze", "coexplore", 2): [90.0, 100.0],
    ("maze", "nextfrontier", 3): [80.0, 80.0, 90.0],
    ("maze", "coexplore", 3): [84.0, 86.0, None],
    ("open", "nextfrontier", 2): [50.0, 70.0],
    ("open", "coexplore", 2): [45.0, 45.0],
    ("open", "nearest", 2): [60.0, 66.0],
}
# % better than nextfrontier = 100 * (mean_nf - mean) / mean_nf
MAZE_2 = 100 * (105.0 - 95.0) / 105.0            # 9.5238
MAZE_3 = 100 * (250.0 / 3 - 85.0) / (250.0 / 3)  # -2.0
OPEN_2 = 100 * (60.0 - 45.0) / 60.0              # 25.0
NEAREST_OPEN_2 = 100 * (60.0 - 63.0) / 60.0      # -5.0


def make_db(path, times=TIMES, failed=1):
    with ResultStore(path) as store:
        for (world, strategy, n), values in times.items():
            for seed, t in enumerate(values):
                run = RunSpec(world, world, strategy, strategy, n, seed, {"max_time": 200}, "hand")
                end = t if t is not None else 200.0
                samples = [{"t": float(s), "coverage": min(1.0, s / end),
                            "distance_per_robot": [0.4 * s] * n, "n_frontiers": 1}
                           for s in np.arange(0.0, end + 1e-9, 5.0)]
                summary = {"t_complete": t, "t_90": 0.9 * end if t else None,
                           "t_95": 0.95 * end if t else None, "t_99": None,
                           "completed": t is not None, "final_coverage": 1.0 if t else 0.96,
                           "distance_total": 0.4 * end * n, "sim_time": end,
                           "distance_per_robot": [0.4 * end * (1 + 0.1 * i) for i in range(n)],
                           "wall_time": 0.1, "params": {"max_time": 200}}
                store.record(run, summary, samples)
        for seed in range(failed):
            store.record(RunSpec("maze", "maze", "coexplore", "coexplore", 2, 99 + seed,
                                 {"max_time": 200}, "hand"), error="RuntimeError: boom\ntb")


def read_csv(path):
    with open(path, newline="") as handle:
        return list(csv.DictReader(handle))


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    """One database and its full report, shared by the tests that only read them."""
    tmp = tmp_path_factory.mktemp("report")
    make_db(tmp / "results.sqlite")
    out = tmp / "report"
    return out, write_report(tmp / "results.sqlite", out)


def test_report_writes_every_promised_file(report):
    out, files = report
    names = {p.name for p in files}
    promised = {"README.md", "summary.md", "summary.csv", "comparison.md", "comparison.csv",
                "runs.csv", "time_vs_robots.png", "time_vs_robots_maze.png",
                "time_vs_robots_open.png", "coverage_maze.png", "coverage_open.png",
                "distance.png"}
    assert promised <= names
    assert files[0].name == "README.md"
    index = (out / "README.md").read_text()
    for name in promised - {"README.md"}:
        assert (out / name).stat().st_size > 0
        assert name in index, f"README.md does not link {name}"
        if name.endswith(".png"):
            with Image.open(out / name) as image:
                assert image.size[0] > 100 and image.size[1] > 100
    assert "1 failed" in index and "1 successful runs do not have it" in index


def test_summary_table_by_hand(report):
    out, _ = report
    rows = {(r["world"], r["strategy"], int(r["n_robots"])): r
            for r in read_csv(out / "summary.csv")}
    assert len(rows) == len(TIMES)
    nf = rows[("maze", "nextfrontier", 2)]
    assert float(nf["mean"]) == pytest.approx(105.0)
    assert float(nf["std"]) == pytest.approx(math.sqrt(50.0))      # sample std of 100, 110
    co = rows[("maze", "coexplore", 3)]
    assert (int(co["n"]), int(co["missing"])) == (2, 1)
    assert float(co["mean"]) == pytest.approx(85.0)
    md = (out / "summary.md").read_text()
    assert "105.0 ± 7.1 (2)" in md and "85.0 ± 1.4 (2 +1)" in md
    assert "**45.0 ± 0.0 (2)**" in md          # best in its column


def test_percent_table_agrees_with_hand_computation(report):
    out, _ = report
    rows = {(r["world"], r["strategy"], r["n_robots"]): r
            for r in read_csv(out / "comparison.csv")}
    pct = {k: float(r["percent_better"]) for k, r in rows.items() if r["percent_better"]}
    assert pct[("maze", "coexplore", "2")] == pytest.approx(MAZE_2)
    assert pct[("maze", "coexplore", "3")] == pytest.approx(MAZE_3)
    assert pct[("open", "coexplore", "2")] == pytest.approx(OPEN_2)
    assert pct[("maze", "coexplore", "all")] == pytest.approx((MAZE_2 + MAZE_3) / 2)
    assert pct[("open", "coexplore", "all")] == pytest.approx(OPEN_2)
    assert pct[("all", "coexplore", "all")] == pytest.approx((MAZE_2 + MAZE_3 + OPEN_2) / 3)
    assert pct[("open", "nearest", "2")] == pytest.approx(NEAREST_OPEN_2)
    assert pct[("all", "nearest", "all")] == pytest.approx(NEAREST_OPEN_2)
    assert not any(k[1] == "nextfrontier" for k in rows)
    # p-value of one configuration against scipy directly.
    expected_p = mannwhitneyu([84.0, 86.0], [80.0, 80.0, 90.0], alternative="two-sided").pvalue
    assert float(rows[("maze", "coexplore", "3")]["p_value"]) == pytest.approx(expected_p)
    md = (out / "comparison.md").read_text()
    assert f"{(MAZE_2 + MAZE_3 + OPEN_2) / 3:.1f} %" in md


def test_other_metric_and_baseline(tmp_path):
    db = tmp_path / "results.sqlite"
    make_db(db)
    files = write_report(db, tmp_path / "r", metric="T_90", baseline="coexplore", plots=False)
    assert not any(p.suffix == ".png" for p in files)
    rows = {(r["world"], r["strategy"], r["n_robots"]): r
            for r in read_csv(tmp_path / "r" / "comparison.csv")}
    # t_90 = 0.9 * t_complete, so the % differences are the same ratios, against coexplore.
    expected = percent_better(0.9 * 105.0, 0.9 * 95.0)
    assert float(rows[("maze", "nextfrontier", "2")]["percent_better"]) == \
        pytest.approx(expected)
    assert "time to 90 % coverage" in (tmp_path / "r" / "summary.md").read_text()


def test_coverage_band_holds_the_last_value():
    from coexplore.evaluation.report import coverage_band
    runs = [{"id": 1}, {"id": 2}]
    samples = {1: [{"t": 0.0, "coverage": 0.0}, {"t": 10.0, "coverage": 1.0}],
               2: [{"t": 0.0, "coverage": 0.0}, {"t": 20.0, "coverage": 1.0}]}
    mean, std = coverage_band(runs, samples, np.array([0.0, 10.0, 20.0]))
    np.testing.assert_allclose(mean, [0.0, 0.75, 1.0])
    np.testing.assert_allclose(std, [0.0, 0.25, 0.0])


def test_describe_and_percent_better_edge_cases():
    d = describe([3.0, None, 5.0])
    assert (d.n, d.missing, d.mean, d.std) == (2, 1, 4.0, pytest.approx(math.sqrt(2)))
    assert describe([7.0]).std == 0.0 and describe([None]).mean is None
    assert percent_better(None, 1.0) is None and percent_better(1.0, 0.0) is None
    assert percent_better(0.8, 1.0, lower_is_better=False) == pytest.approx(-20.0)


def test_report_errors(tmp_path, capsys):
    with pytest.raises(ReportError, match="no such results database"):
        write_report(tmp_path / "absent.sqlite", tmp_path / "r")
    db = tmp_path / "results.sqlite"
    make_db(db, times={}, failed=2)
    with pytest.raises(ReportError, match=r"no successful runs to report \(2 failed\)"):
        write_report(db, tmp_path / "r")
    make_db(tmp_path / "ok.sqlite")
    code = report_main(["--db", str(tmp_path / "ok.sqlite"), "--out", str(tmp_path / "r"),
                        "--metric", "T_50"])
    err = capsys.readouterr().err
    assert code == 2 and "unknown metric 'T_50'" in err and "Traceback" not in err


def test_plugin_metric_through_the_cli(tmp_path):
    plugin = tmp_path / "my_metrics.py"
    plugin.write_text(
        "from coexplore.evaluation.metrics import register_metric\n"
        "def time_to_half(run, samples):\n"
        "    hits = [s['t'] for s in samples\n"
        "            if s['coverage'] is not None and s['coverage'] >= 0.5]\n"
        "    return hits[0] if hits else None\n"
        "register_metric('t_50', time_to_half, label='time to 50 % coverage', unit='s',\n"
        "                replace=True)\n")
    db = tmp_path / "results.sqlite"
    make_db(db)
    out = tmp_path / "r"
    assert report_main(["--db", str(db), "--out", str(out), "--plugin", str(plugin),
                        "--metric", "t_50", "--no-plots"]) == 0
    rows = {(r["world"], r["strategy"], int(r["n_robots"])): r
            for r in read_csv(out / "summary.csv")}
    # Samples every 5 s with coverage t / end: first sample >= 0.5 is ceil(end/2 / 5) * 5.
    assert float(rows[("open", "coexplore", 2)]["mean"]) == pytest.approx(25.0)
    assert float(rows[("maze", "nextfrontier", 2)]["mean"]) == pytest.approx((50 + 55) / 2)
