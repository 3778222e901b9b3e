"""Issue 25's search (coexplore tune; coexplore.evaluation.tuning): on two small train worlds a
tiny search is deterministic for a seed, resumes from the results store (the trials of a longer
search are those of an uninterrupted one, the runs already made are not made again), prunes on
partial results, scores by the documented objective, and refuses held-out worlds."""
import csv
import shutil
from pathlib import Path

import pytest
import yaml

from coexplore.evaluation.families import FAMILIES, get_family
from coexplore.evaluation.splits import SplitManifest, image_sha256, write_split
from coexplore.evaluation.store import ResultStore
from coexplore.evaluation.tune_cli import tune_main
from coexplore.evaluation.tuning import RATIO_CLIP, Instances, _score, clipped_ratio, search

ROOT = Path(__file__).resolve().parents[2]
FIXTURES = ROOT / "test" / "data" / "floorplans"
TRAIN = ("he_1dfb7bd5", "he_9ce9ab50")
VALIDATION = "he_e3fb5a6f"
SYNTHETIC = "coexplore.evaluation.synthetic:synthetic_run"


@pytest.fixture()
def tiny_split(tmp_path):
    """A split manifest of the three fixture plans: two train, one validation."""
    worlds = {name: {"building": name, "split": split,
                     "png_sha256": image_sha256(FIXTURES / f"{name}.yaml")}
              for name, split in [(TRAIN[0], "train"), (TRAIN[1], "train"),
                                  (VALIDATION, "validation")]}
    manifest = SplitManifest(seed=0, fractions={"train": 0.6, "validation": 0.2, "test": 0.2},
                             suite="fixtures", suite_sha256="", worlds=worlds,
                             final_test={"shipped": ["maze", "office", "open"]})
    return write_split(manifest, tmp_path / "split.yaml")


def _tune(split, db, out, *extra):
    argv = ["--split", str(split), "--worlds-dir", str(FIXTURES), "--robots", "2",
            "--db", str(db), "--out", str(out), "--workers", "1", "--startup-trials", "2",
            "--rungs", "2", *extra]
    assert tune_main(argv) == 0
    with open(Path(out) / "trials.csv") as handle:
        rows = list(csv.DictReader(handle))
    return rows, yaml.safe_load((Path(out) / "search.yaml").read_text())


def _without_cost(rows):
    return [{k: v for k, v in r.items() if k not in ("wall_time_s", "new_runs")} for r in rows]


def test_tiny_search_is_deterministic_for_a_seed(tiny_split, tmp_path):
    a, record_a = _tune(tiny_split, tmp_path / "a.sqlite", tmp_path / "a", "--trials", "4")
    b, record_b = _tune(tiny_split, tmp_path / "b.sqlite", tmp_path / "b", "--trials", "4")
    assert a == [{**r, "wall_time_s": a[i]["wall_time_s"]} for i, r in enumerate(b)]
    assert record_a["best"] == record_b["best"]
    assert record_a["validation"] == record_b["validation"]
    c, _ = _tune(tiny_split, tmp_path / "c.sqlite", tmp_path / "c", "--trials", "4",
                 "--seed", "1")
    assert [r["size"] for r in c] != [r["size"] for r in a]
    # The record is what the trials say: best = lowest complete score, scored on validation.
    complete = [r for r in a if r["state"] == "complete"]
    best = min(complete, key=lambda r: (float(r["score"]), int(r["trial"])))
    assert record_a["best"]["trial"] == int(best["trial"])
    assert record_a["best"]["train_score"] == pytest.approx(float(best["score"]))
    assert record_a["validation"]["worlds"] == [VALIDATION]
    assert record_a["validation"]["interval_95"] is None      # one house: no interval
    low, high = record_a["best"]["train_interval_95"]         # over the two train houses
    assert low <= record_a["best"]["train_score"] <= high
    assert record_a["train"]["worlds"] == ["he_9ce9ab50", "he_1dfb7bd5"]   # cheapest first


def test_search_resumes_from_the_store(tiny_split, tmp_path):
    db = tmp_path / "resumed.sqlite"
    short, _ = _tune(tiny_split, db, tmp_path / "short", "--trials", "2")
    with ResultStore(db, readonly=True) as store:
        stored = store.count()
    assert stored == sum(int(r["new_runs"]) for r in short) + 2 + 2   # + baselines, validation
    longer, record = _tune(tiny_split, db, tmp_path / "longer", "--trials", "4")
    fresh, fresh_record = _tune(tiny_split, tmp_path / "fresh.sqlite", tmp_path / "fresh",
                                "--trials", "4")
    assert _without_cost(longer) == _without_cost(fresh)
    assert record["best"] == fresh_record["best"]
    assert [int(r["new_runs"]) for r in longer[:2]] == [0, 0]     # replayed from the store
    assert record["budget"]["this_invocation"]["new_runs"] \
        < fresh_record["budget"]["this_invocation"]["new_runs"]
    # The cost of the search is that of all its runs, however many invocations made them.
    assert {part: c["runs"] for part, c in record["budget"]["cost"].items()} \
        == {part: c["runs"] for part, c in fresh_record["budget"]["cost"].items()}
    with ResultStore(db, readonly=True) as store:
        sweeps = store.sweeps()
    assert "tune/weighted_seed0/baselines/train/nextfrontier" in sweeps
    assert "tune/weighted_seed0/score/validation/" + record["best"]["spec"]["name"] in sweeps
    assert "tune/weighted_seed0/0003/1" in sweeps                 # every trial is auditable


def test_hopeless_trials_are_pruned_on_the_cheap_worlds(tiny_split, tmp_path):
    rows, record = _tune(tiny_split, tmp_path / "p.sqlite", tmp_path / "p", "--trials", "10",
                         "--engine", SYNTHETIC, "--startup-trials", "2")
    pruned = [r for r in rows if r["state"] == "pruned"]
    assert pruned, rows
    assert all(r["worlds_done"] == "1" for r in pruned)
    assert record["budget"]["pruned"] == len(pruned)
    with ResultStore(tmp_path / "p.sqlite", readonly=True) as store:
        stored = {r["strategy"] for r in store.runs(status=None)}
    assert {r["strategy"] for r in rows} <= stored          # pruned trials' runs are kept too


def test_score_is_the_mean_over_worlds_of_the_mean_ratio():
    inst = Instances((("a", "A"), ("b", "B")), (2, 3), (0,), {})
    times = {("A", 2, 0): 90.0, ("A", 3, 0): 50.0, ("B", 2, 0): 30.0, ("B", 3, 0): 40.0}
    ref = {("A", 2, 0): 100.0, ("A", 3, 0): 50.0, ("B", 2, 0): 20.0, ("B", 3, 0): 40.0}
    score = _score(times, ref, inst)
    assert score.per_world == pytest.approx({"a": (0.9 + 1.0) / 2, "b": (1.5 + 1.0) / 2})
    assert score.score == pytest.approx((0.95 + 1.25) / 2)
    assert score.per_robots == pytest.approx({2: (0.9 + 1.5) / 2, 3: 1.0})


def test_one_bad_instance_is_clipped_not_allowed_to_decide():
    """he_34112309 seed 0 in the end-rule rerun: one false done counted at max_time (1200 s
    against a 45 s reference, 27x) outweighed every other difference between the trials."""
    inst = Instances((("a", "A"), ("b", "B")), (2, 3), (0,), {})
    ref = {k: 45.0 for k in (("A", 2, 0), ("A", 3, 0), ("B", 2, 0), ("B", 3, 0))}
    steady = {("A", 2, 0): 50.0, ("A", 3, 0): 50.0, ("B", 2, 0): 50.0, ("B", 3, 0): 50.0}
    lucky = {("A", 2, 0): 1200.0, ("A", 3, 0): 30.0, ("B", 2, 0): 30.0, ("B", 3, 0): 30.0}
    assert RATIO_CLIP == 4.0
    assert _score(lucky, ref, inst).per_world["a"] == pytest.approx((4.0 + 30 / 45) / 2)
    # Unclipped, the one bad instance (27x) would make "lucky" the worse of the two by far
    # (7.17 against 1.11); clipped, it still loses (1.50 vs 1.11), by a bounded amount.
    assert _score(lucky, ref, inst).score == pytest.approx((4.0 + 3 * 30 / 45) / 4)
    assert _score(steady, ref, inst).score == pytest.approx(50 / 45)
    # The clip is symmetric: a run far faster than the reference (its false done) gains at most 4x.
    assert clipped_ratio(1.0, 45.0) == pytest.approx(0.25)
    assert clipped_ratio(45.0, 0.0) == pytest.approx(4.0)
    assert clipped_ratio(60.0, 45.0) == pytest.approx(60 / 45)


def test_incomplete_runs_count_with_their_sim_time(tmp_path):
    worlds = tuple((n, str(FIXTURES / f"{n}.yaml")) for n in TRAIN)
    inst = Instances(worlds, (2,), (0,), {"max_time": 30})
    from coexplore.evaluation.synthetic import synthetic_run
    found = search(get_family("weighted"), inst, tmp_path / "s.sqlite", "cap", trials=1,
                   run_fn=synthetic_run, startup_trials=1)
    # The synthetic engine needs > 30 s on both worlds: every run is capped at max_time, so
    # strategy and reference tie at 30 s.
    assert found.best.score == pytest.approx(1.0)


def _stopping_early(strategy: str, robots: int):
    """The synthetic engine, but ``strategy``'s runs with ``robots`` robots end "completed" at
    4 s with 30 % of an achievable 100 % seen: false dones."""
    from coexplore.evaluation.synthetic import synthetic_run

    def run_fn(run):
        summary, series = synthetic_run(run)
        summary["achievable_coverage"] = 1.0
        if run.strategy == strategy and run.n_robots == robots:
            summary.update(t_complete=4.0, completed=True, final_coverage=0.3, sim_time=4.0)
        return summary, series
    return run_fn


def test_a_false_done_counts_as_a_run_that_ran_out_of_time(tmp_path):
    from coexplore.evaluation.tuning import reference_times, score_strategy
    worlds = tuple((n, str(FIXTURES / f"{n}.yaml")) for n in TRAIN)
    inst = Instances(worlds, (2, 3), (0,), {"max_time": 900})
    db = tmp_path / "f.sqlite"
    score = score_strategy("coexplore", inst, db, "fd", workers=1,
                           run_fn=_stopping_early("coexplore", 2))
    reference, new, baseline_false = reference_times(("nextfrontier",), inst, db, "fd",
                                                     workers=1, tag="validation",
                                                     run_fn=_stopping_early("coexplore", 2))
    assert (new, baseline_false) == (0, 0)                 # stored by score_strategy
    assert (score.false_dones, score.incomplete, score.failed) == (2, 2, 0)
    # Stopping at 4 s counts 900 s (max_time), not a 4 s "exploration": the worst, not the best.
    assert score.per_robots[2] == pytest.approx(
        sum(clipped_ratio(900.0, reference[(ref, 2, 0)]) for _, ref in worlds) / 2)
    assert score.per_robots[2] > 1.0 > 4.0 / min(reference.values())
    # The baseline's own false dones: its reference time is max_time in those instances.
    times, _, baseline_false = reference_times(("nextfrontier",), inst, tmp_path / "g.sqlite",
                                               "fd", workers=1,
                                               run_fn=_stopping_early("nextfrontier", 3))
    assert baseline_false == 2
    assert [times[(ref, 3, 0)] for _, ref in worlds] == [900.0, 900.0]
    assert all(times[(ref, 2, 0)] < 900.0 for _, ref in worlds)


def test_held_out_worlds_and_bad_arguments_are_refused(tiny_split, tmp_path, capsys):
    worlds = tmp_path / "worlds"
    worlds.mkdir()
    for name in TRAIN + (VALIDATION,):
        for ext in ("yaml", "png"):
            shutil.copy(FIXTURES / f"{name}.{ext}", worlds / f"{name}.{ext}")
    # The validation plan's image under a train world's name.
    shutil.copy(FIXTURES / f"{VALIDATION}.png", worlds / f"{TRAIN[0]}.png")
    argv = ["--split", str(tiny_split), "--worlds-dir", str(worlds), "--db",
            str(tmp_path / "x.sqlite"), "--trials", "1"]
    assert tune_main(argv) == 2
    assert f"image of '{VALIDATION}' (validation)" in capsys.readouterr().err
    assert not (tmp_path / "x.sqlite").exists()
    base = ["--split", str(tiny_split), "--worlds-dir", str(FIXTURES), "--db",
            str(tmp_path / "x.sqlite")]
    for extra, message in [(["--family", "magic"], "unknown strategy family 'magic'"),
                           (["--robots", "2,0"], "--robots must be distinct integers >= 1"),
                           (["--trials", "0"], "--trials must be >= 1"),
                           (["--param", "warp=9"], "warp"),
                           (["--score", "nextfrontier", "--on", "test"], "the 'test' split holds no world"),
                           (["--baseline", "nosuch"], "unknown strategy 'nosuch'")]:
        assert tune_main(base + extra) == 2
        assert message in capsys.readouterr().err
    assert not (tmp_path / "x.sqlite").exists()


def test_every_family_point_is_a_valid_strategy_with_a_stable_name():
    import optuna
    from coexplore.allocation import get_strategy
    for family in FAMILIES.values():
        study = optuna.create_study(sampler=optuna.samplers.RandomSampler(seed=3))
        for _ in range(5):
            values = family.suggest(study.ask())
            spec = family.spec(values)
            assert get_strategy(spec).to_spec()["name"] == spec["name"]
            assert family.spec(dict(values))["name"] == spec["name"]
        with pytest.raises(ValueError, match="values need exactly"):
            family.spec({})


def test_a_family_s_anchors_are_tried_first(tiny_split, tmp_path):
    rows, record = _tune(tiny_split, tmp_path / "an.sqlite", tmp_path / "an", "--trials", "3",
                         "--family", "combined", "--engine", SYNTHETIC)
    family = get_family("combined")
    assert [r["anchor"] for r in rows] == [name for name, _ in family.anchors] + [""]
    for row, (_, point) in zip(rows, family.anchors):
        assert row["strategy"] == family.spec(point)["name"]
        assert float(row["switch_cost"]) == point["switch_cost"]
    assert record["anchors"] == [name for name, _ in family.anchors]
    # The anchor coexplore is coExplore's cost: its spec builds the same cost as the built-in.
    coexplore = dict(get_family("combined").spec(family.anchors[0][1]))
    assert coexplore["weights"] == {"size": 1.0, "rank": 1.0, "dist": 1.0, "gain": 0.0,
                                    "spread": 0.0}


def test_the_weights_analysis_follows_the_trials():
    from coexplore.evaluation.tune_analysis import weights_analysis
    from coexplore.evaluation.tuning import TrialRecord
    family = get_family("weighted")
    # Score rises with 'size' and falls with 'rank'; greedy trials score worse; building 'b'
    # (the larger) is where 'rank' helps.
    trials = []
    for k in range(6):
        values = {"size": 0.5 * k, "rank": 3.0 - 0.5 * k,
                  "assignment": "greedy" if k % 2 else "hungarian"}
        per_world = {"a": 1.0 + 0.01 * k, "b": 1.0 + 0.03 * k}
        trials.append(TrialRecord(k, "complete", values, family.spec(values),
                                  sum(per_world.values()) / 2, 2, 0, 0.0, "", per_world))
    trials.append(TrialRecord(6, "pruned", {"size": 9.0, "rank": 0.0, "assignment": "greedy"},
                              {}, 0.1, 1, 0, 0.0, "", {"a": 0.1}))
    result = weights_analysis(family, trials, {"a": {"area_m2": 30.0, "rooms": 2,
                                                     "corridor_share": 0.1},
                                               "b": {"area_m2": 300.0, "rooms": 9,
                                                     "corridor_share": 0.3}})
    assert result["complete_trials"] == 6                  # pruned trials are left out
    assert result["overall"]["size"]["spearman_rho"] == pytest.approx(1.0)
    assert result["overall"]["rank"]["spearman_rho"] == pytest.approx(-1.0)
    assert result["overall"]["assignment"]["greedy"]["trials"] == 3
    assert result["overall"]["assignment"]["greedy"]["mean_score"] \
        > result["overall"]["assignment"]["hungarian"]["mean_score"]
    small, large = result["by_feature"]["area_m2"]
    assert (small["buildings"], large["buildings"]) == (1, 1)
    assert small["best_trial"] == large["best_trial"] == 0
    assert large["best_score"] == pytest.approx(1.0)
