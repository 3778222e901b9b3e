"""``coexplore rank`` (coexplore.evaluation.rank_report): a database of known times over the
floor-plan fixtures gives the expected ranking, win rates and feature tables; bad input fails
with one line."""
import csv
import shutil
from pathlib import Path

import pytest

from coexplore.evaluation.cli import rank_main
from coexplore.evaluation.rank_report import RankReportError, write_rank_report
from coexplore.evaluation.store import ResultStore
from coexplore.evaluation.sweep import RunSpec

FIXTURES = Path(__file__).resolve().parents[2] / "test" / "data" / "floorplans"
WORLDS = sorted(p.stem for p in FIXTURES.glob("he_*.yaml"))
#: Exploration time factor per strategy: fast < mid < slow; "flaky" never completes in the
#: second fixture world.
FACTOR = {"fast": 1.0, "mid": 1.2, "slow": 1.5, "flaky": 1.1}


def build_db(path: Path, strategies=("fast", "mid", "slow", "flaky"), seeds=(0, 1),
             robots=(2, 3), skip=None, fail=None, false_done=None) -> Path:
    """``false_done(run)``: that run ends "completed" at 2 s with 20 % of an achievable 95 %
    seen (the team stopped in its start room)."""
    with ResultStore(path) as store:
        for w, world in enumerate(WORLDS):
            for seed in seeds:
                for n in robots:
                    for s in strategies:
                        run = RunSpec(world=world, world_ref=str(FIXTURES / f"{world}.yaml"),
                                      strategy=s, strategy_spec=s, n_robots=n, seed=seed,
                                      params={"max_time": 600}, sweep="t")
                        if skip and skip(run):
                            continue
                        t = 100.0 * (1 + w) * FACTOR[s] / n + seed
                        done = not (s == "flaky" and w == 1)
                        summary = {"t_complete": t if done else None, "completed": done,
                                   "final_coverage": 1.0 if done else 0.8,
                                   "sim_time": t if done else 600.0,
                                   "params": {"fidelity": "stage"}}
                        if false_done and false_done(run):
                            summary = dict(summary, t_complete=2.0, completed=True,
                                           final_coverage=0.2, achievable_coverage=0.95,
                                           sim_time=2.0)
                        error = "boom" if fail and fail(run) else None
                        store.record(run, None if error else summary, error=error,
                                     run_wall_time=0.5)
    return path


def read_csv(path: Path):
    with open(path, newline="") as handle:
        return list(csv.DictReader(handle))


def test_report_ranks_and_tables(tmp_path):
    db = build_db(tmp_path / "r.sqlite")
    notes = tmp_path / "notes.md"
    notes.write_text("Suite wall time: 1 s.")
    files = write_rank_report(db, tmp_path / "out", baseline="mid", n_boot=200,
                              manifest=FIXTURES / "manifest.csv", notes=notes)
    names = {p.name for p in files}
    assert files[0].name == "README.md"
    assert {"ranking.md", "ranking.csv", "win_rates.md", "win_rates.csv", "win_rates.png",
            "features.csv", "by_feature.md", "by_feature.csv", "ranking_by_feature.png",
            "best_by_world.png"} <= names
    ranking = [r for r in read_csv(tmp_path / "out" / "ranking.csv") if r["group"] == "all"]
    # flaky is 2nd fastest where it completes (2 of 3 worlds), last in the third
    assert [r["strategy"] for r in ranking] == ["fast", "flaky", "mid", "slow"]
    fast = ranking[0]
    assert float(fast["mean_rank"]) == 1.0 and float(fast["p_best"]) == 1.0
    assert float(fast["pct_vs_baseline"]) == pytest.approx(100 * (1.2 - 1.0) / 1.2, abs=1.0)
    flaky = ranking[1]
    assert float(flaky["mean_rank"]) == pytest.approx((2 + 2 + 4) / 3)
    assert float(flaky["completed_share"]) == pytest.approx(2 / 3)
    groups = {r["group"] for r in read_csv(tmp_path / "out" / "ranking.csv")}
    assert groups == {"all", "robots=2", "robots=3"}
    wins = {(r["strategy"], r["versus"]): float(r["win_rate"])
            for r in read_csv(tmp_path / "out" / "win_rates.csv")}
    assert wins[("fast", "slow")] == 1.0 and wins[("slow", "fast")] == 0.0
    assert wins[("flaky", "mid")] == pytest.approx(2 / 3)
    features = {r["world"]: r for r in read_csv(tmp_path / "out" / "features.csv")}
    assert set(features) == set(WORLDS)
    assert all(r["best"] == "fast" for r in features.values())
    assert all(float(r["area_m2"]) > 20 and int(r["rooms"]) >= 3 for r in features.values())
    readme = (tmp_path / "out" / "README.md").read_text()
    assert "Suite wall time: 1 s." in readme
    assert "diesistdername/HouseExpo" in readme and "MIT" in readme
    assert "| 1 | fast | 1.00 [1.00, 1.00] | 1.00 |" in readme
    assert "loops (cycle rank) = 0" in readme       # HouseExpo plans have no loops
    for figure in ("ranking_by_feature.png", "best_by_world.png", "win_rates.png"):
        assert f"({figure})" in readme
    by_feature = read_csv(tmp_path / "out" / "by_feature.csv")
    assert {r["feature"] for r in by_feature} == {"area_m2", "rooms", "corridor_share"}


def test_a_tied_building_has_no_best(tmp_path):
    # "twin" takes exactly fast's times: both share rank 1.5 in every instance, so no
    # building has a single best strategy (the first of the tied ones used to be credited)
    FACTOR["twin"] = FACTOR["fast"]
    try:
        db = build_db(tmp_path / "r.sqlite", strategies=("twin", "fast", "slow"))
    finally:
        del FACTOR["twin"]
    write_rank_report(db, tmp_path / "out", baseline="slow", n_boot=100)
    features = read_csv(tmp_path / "out" / "features.csv")
    assert {r["best"] for r in features} == {"tie"}
    assert all(float(r["rank_twin"]) == float(r["rank_fast"]) == 1.5 for r in features)


def test_incomplete_instances_and_failures(tmp_path):
    # the last strategy of one instance missing (an interrupted sweep): that instance is left
    # out; a failed run ranks last
    db = build_db(tmp_path / "r.sqlite", strategies=("fast", "mid", "slow"),
                  skip=lambda r: r.world == WORLDS[0] and r.seed == 1 and r.n_robots == 3
                  and r.strategy == "slow",
                  fail=lambda r: r.strategy == "fast" and r.world == WORLDS[2])
    files = write_rank_report(db, tmp_path / "out", baseline="mid", n_boot=200, plots=False)
    assert not any(p.suffix == ".png" for p in files)
    readme = (tmp_path / "out" / "README.md").read_text()
    assert "1 incomplete ones left out" in readme and "(4 failed)" in readme
    # (3 robots, seed 1) is now incomplete in one world: left out in the others too
    assert "2 left out because their (robots, seed) is not complete" in readme
    assert "(robots, seed) used: (2, 0), (2, 1), (3, 0)" in readme
    assert ".png" not in readme                     # no plots, no links to them
    ranking = {r["strategy"]: r for r in read_csv(tmp_path / "out" / "ranking.csv")
               if r["group"] == "all"}
    assert float(ranking["fast"]["mean_rank"]) == pytest.approx((1 + 1 + 3) / 3)
    assert int(ranking["fast"]["instances"]) == 3 * 3


def test_a_false_done_counts_as_not_completed(tmp_path):
    # "cheat" would be the fastest everywhere it stops at 2 s with the house unseen (world 0,
    # every instance); counted as not completed there it ranks last in world 0 and between
    # fast and mid (factor 1.1) elsewhere, and it gets no % vs the baseline in world 0.
    FACTOR["cheat"] = 1.1
    try:
        db = build_db(tmp_path / "r.sqlite", strategies=("fast", "mid", "cheat"),
                      false_done=lambda r: r.strategy == "cheat" and r.world == WORLDS[0])
    finally:
        del FACTOR["cheat"]
    write_rank_report(db, tmp_path / "out", baseline="mid", n_boot=200, plots=False)
    ranking = {r["strategy"]: r for r in read_csv(tmp_path / "out" / "ranking.csv")
               if r["group"] == "all"}
    assert float(ranking["cheat"]["mean_rank"]) == pytest.approx((3 + 2 + 2) / 3)
    assert float(ranking["fast"]["mean_rank"]) == 1.0
    assert float(ranking["cheat"]["completed_share"]) == pytest.approx(2 / 3)
    # % vs mid over the two worlds where it completed: (1.2 - 1.1) / 1.2 (+ the seed's second)
    assert float(ranking["cheat"]["pct_vs_baseline"]) == pytest.approx(100 * 0.1 / 1.2, abs=0.5)
    readme = (tmp_path / "out" / "README.md").read_text()
    assert "False dones (runs that ended completed below 0.9 of their achievable coverage; " \
        "counted as not completed): cheat 4." in readme
    clean = build_db(tmp_path / "clean.sqlite", strategies=("fast", "mid"))
    write_rank_report(clean, tmp_path / "clean", baseline="mid", n_boot=200, plots=False)
    assert "achievable coverage; counted as not completed): none." in \
        (tmp_path / "clean" / "README.md").read_text()


def test_nothing_balanced(tmp_path):
    # every world misses a different (robots, seed): no pair is complete everywhere
    missing = [{(2, 0), (2, 1)}, {(3, 0)}, {(3, 1)}]
    db = build_db(tmp_path / "r.sqlite", strategies=("fast", "slow"),
                  skip=lambda r: (r.n_robots, r.seed) in missing[WORLDS.index(r.world)]
                  and r.strategy == "slow")
    assert len(missing) == len(WORLDS)
    with pytest.raises(RankReportError, match="in every one of the 3 worlds"):
        write_rank_report(db, tmp_path / "out", n_boot=200, plots=False)


def test_worlds_dir_when_the_world_files_moved(tmp_path):
    moved = tmp_path / "moved"
    shutil.copytree(FIXTURES, moved)
    db = build_db(tmp_path / "r.sqlite", strategies=("fast", "slow"))
    with ResultStore(db) as store:
        store.conn.execute("UPDATE runs SET world_ref = '/nowhere/' || world || '.yaml'")
        store.conn.commit()
    write_rank_report(db, tmp_path / "a", baseline="fast", n_boot=200, plots=False)
    assert "No world file is readable here" in (tmp_path / "a" / "README.md").read_text()
    write_rank_report(db, tmp_path / "b", baseline="fast", n_boot=200, plots=False,
                      worlds_dir=moved)
    assert len(read_csv(tmp_path / "b" / "by_feature.csv")) > 0


def test_errors(tmp_path, capsys):
    with pytest.raises(RankReportError, match="no such results database"):
        write_rank_report(tmp_path / "none.sqlite", tmp_path / "o")
    one = build_db(tmp_path / "one.sqlite", strategies=("fast",))
    with pytest.raises(RankReportError, match="only one strategy"):
        write_rank_report(one, tmp_path / "o")
    db = build_db(tmp_path / "r.sqlite", strategies=("fast", "slow"))
    with pytest.raises(RankReportError, match="unknown metric|metric"):
        write_rank_report(db, tmp_path / "o", metric="no_such_metric")
    bad_manifest = tmp_path / "m.csv"
    bad_manifest.write_text("a,b\n1,2\n")
    with pytest.raises(RankReportError, match="a floor-plan manifest needs the columns repo, commit, licence, status"):
        write_rank_report(db, tmp_path / "o", manifest=bad_manifest, n_boot=200, plots=False)
    assert rank_main(["--db", str(db), "--out", str(tmp_path / "o"), "--bootstrap", "5"]) == 2
    assert "--bootstrap must be at least 100" in capsys.readouterr().err
    assert rank_main(["--db", str(tmp_path / "none.sqlite"), "--out", str(tmp_path / "o")]) == 2
    assert "no such results database" in capsys.readouterr().err
    assert rank_main(["--db", str(db), "--out", str(tmp_path / "ok"), "--no-plots",
                      "--bootstrap", "100", "--baseline", "slow"]) == 0
    assert "Written by `coexplore rank --db" in (tmp_path / "ok" / "README.md").read_text()
