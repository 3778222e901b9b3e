"""Sweep files: the product of runs and every validation error (before any run)."""
import copy

import pytest

from coexplore.evaluation.cli import bench_main
from coexplore.evaluation.runner import run_sweep
from coexplore.evaluation.sweep import SweepError, canonical_json, load_sweep, parse_sweep
from coexplore.evaluation.synthetic import synthetic_run
from evaluation_fixtures import TINY_SWEEP, write_sweep


def test_tiny_sweep_product_and_order(tmp_path):
    sweep = load_sweep(write_sweep(tmp_path, TINY_SWEEP))
    runs = sweep.runs()
    assert len(sweep) == len(runs) == 16
    assert {(r.world, r.strategy, r.n_robots, r.seed) for r in runs} == {
        (w, s, n, k) for w in ("maze", "open") for s in ("nextfrontier", "coexplore")
        for n in (2, 3) for k in (0, 1)}
    assert len({r.key() for r in runs}) == 16
    assert [r.seed for r in runs[:8]] == [0] * 8          # seeds outermost
    assert all(r.params == {"max_time": 240} and r.sweep == "tiny" for r in runs)
    assert runs[0].world_ref == "maze"


def test_variants_are_one_more_axis_over_params(tmp_path):
    data = dict(TINY_SWEEP, variants=[{}, {"comm_range": 5.0, "coordination": "decentralised"},
                                      {"max_time": 100}])
    sweep = load_sweep(write_sweep(tmp_path, data))
    runs = sweep.runs()
    assert len(sweep) == len(runs) == 48 and len({r.key() for r in runs}) == 48
    assert {canonical_json(r.params) for r in runs} == {
        canonical_json(p) for p in ({"max_time": 240},
                                    {"max_time": 240, "comm_range": 5.0,
                                     "coordination": "decentralised"},
                                    {"max_time": 100})}
    assert [r.seed for r in runs[:24]] == [0] * 24          # seeds still outermost


def test_unknown_parameter_in_a_variant(tmp_path):
    path = write_sweep(tmp_path, dict(TINY_SWEEP, variants=[{"comm_rnage": 5}]))
    with pytest.raises(SweepError, match=r"'variants\[0\]': unknown parameter\(s\) comm_rnage"):
        load_sweep(path, known_params=["max_time", "comm_range"])


def test_seed_list_single_robot_count_and_default_name(tmp_path):
    data = dict(TINY_SWEEP, seeds=[3, 7], robots=4)
    del data["name"]
    sweep = load_sweep(write_sweep(tmp_path, data, "mysweep.yaml"))
    assert sweep.seeds == [3, 7] and sweep.robots == [4] and sweep.name == "mysweep"


def test_inline_and_file_strategies_and_world_paths(tmp_path):
    (tmp_path / "mine.yaml").write_text(
        "name: mine\nweights: {size: 1, rank: 0.5, dist: 2}\nassignment: greedy\n")
    world_dir = tmp_path / "maps"
    world_dir.mkdir()
    from coexplore.sim.importers import worlds_dir
    (world_dir / "copy.yaml").write_text(
        (worlds_dir() / "open.yaml").read_text().replace("image: open.png",
                                                         f"image: {worlds_dir() / 'open.png'}"))
    data = dict(TINY_SWEEP, worlds=["maze", "maps/copy.yaml"],
                strategies=["CoExplore", "mine.yaml",
                            {"name": "heavy", "weights": {"size": 2, "rank": 1, "dist": 1}}])
    sweep = load_sweep(write_sweep(tmp_path, data))
    assert [label for label, _ in sweep.strategies] == ["coexplore", "mine", "heavy"]
    assert sweep.strategies[1][1] == {"name": "mine", "weights": {"size": 1, "rank": 0.5,
                                                                  "dist": 2},
                                      "assignment": "greedy"}
    assert sweep.worlds[1] == ("copy", str((world_dir / "copy.yaml").resolve()))
    assert len(sweep) == 2 * 3 * 2 * 2


def bad(data=None, text=None, **kwargs):
    def build(tmp_path):
        if text is not None:
            path = tmp_path / "sweep.yaml"
            path.write_text(text)
            return path
        return write_sweep(tmp_path, data)
    return build


def changed(**changes):
    data = copy.deepcopy(TINY_SWEEP)
    for key, value in changes.items():
        if value is None:
            del data[key]
        else:
            data[key] = value
    return data


BAD_SWEEPS = {
    "not a mapping": (bad(text="- maze\n- open\n"), "must be a mapping"),
    "invalid yaml": (bad(text="worlds: [maze\n"), "not valid YAML"),
    "unknown key": (bad(dict(TINY_SWEEP, robot=[2])), "unknown key(s) robot"),
    "missing key": (bad(changed(seeds=None)), "missing key(s) seeds"),
    "unknown world": (bad(changed(worlds=["maze", "atlantis"])),
                      "'worlds[1]': unknown world 'atlantis'"),
    "world not a list": (bad(changed(worlds="maze")), "'worlds' must be a list"),
    "world not a string": (bad(changed(worlds=[3])), "'worlds[0]' must be a world name"),
    "unknown strategy": (bad(changed(strategies=["coexplore", "bogus"])),
                         "'strategies[1]': unknown strategy 'bogus'"),
    "bad inline spec": (bad(changed(strategies=[{"name": "x", "weights": {"colour": 1}}])),
                        "'strategies[0]'"),
    "missing strategy file": (bad(changed(strategies=["nope.yaml"])), "nope.yaml' not found"),
    "duplicate strategy": (bad(changed(strategies=["coexplore", "coexplore"])),
                           "two entries labelled 'coexplore'"),
    "robots wrong type": (bad(changed(robots="two")), "'robots' must be a list"),
    "robots zero": (bad(changed(robots=[2, 0])), "'robots[1]' must be a positive integer"),
    "robots float": (bad(changed(robots=[2.5])), "'robots[0]' must be a positive integer"),
    "robots bool": (bad(changed(robots=[True])), "'robots[0]' must be a positive integer"),
    "robots duplicate": (bad(changed(robots=[2, 2])), "lists a count twice"),
    "too many robots": (bad(changed(robots=[2, 12])), "12 robots but world 'maze' has only 9"),
    "seeds zero": (bad(changed(seeds=0)), "'seeds' as a count must be >= 1"),
    "seeds negative": (bad(changed(seeds=[1, -2])), "'seeds[1]' must be a non-negative"),
    "seeds text": (bad(changed(seeds="many")), "'seeds' must be a list"),
    "seeds duplicate": (bad(changed(seeds=[1, 1])), "lists a seed twice"),
    "params not a mapping": (bad(changed(params=[1, 2])), "'params' must be a mapping"),
    "empty strategies": (bad(changed(strategies=[])), "'strategies' is empty, so the sweep has "
                                                      "no runs"),
    "empty worlds": (bad(changed(worlds=[])), "'worlds' is empty"),
    "empty robots": (bad(changed(robots=[])), "'robots' is empty"),
    "empty seeds": (bad(changed(seeds=[])), "'seeds' is empty"),
    "name wrong type": (bad(changed(name=5)), "'name' must be a non-empty string"),
    "variants not a list": (bad(changed(variants={"comm_range": 5})), "'variants' must be a list"),
    "variants empty": (bad(changed(variants=[])), "'variants' is empty"),
    "variant not a mapping": (bad(changed(variants=[{}, 5])), "'variants[1]' must be a mapping"),
    "variant repeated": (bad(changed(variants=[{"max_time": 240}, {}])),
                         "'variants[1]' repeats variants[0]"),
}


@pytest.mark.parametrize("case", sorted(BAD_SWEEPS))
def test_bad_sweep_files(tmp_path, case):
    build, fragment = BAD_SWEEPS[case]
    path = build(tmp_path)
    with pytest.raises(SweepError) as info:
        load_sweep(path)
    assert fragment in str(info.value)
    assert str(path) in str(info.value)


def test_broken_world_file_is_reported_with_its_field(tmp_path):
    (tmp_path / "broken.yaml").write_text("image: missing.png\nresolution: 0.05\n"
                                          "origin: [0, 0, 0]\n")
    path = write_sweep(tmp_path, changed(worlds=["broken.yaml"]))
    with pytest.raises(SweepError, match=r"'worlds\[0\]'.*broken.yaml.*'image'.*not found"):
        load_sweep(path)


def test_missing_sweep_file(tmp_path):
    with pytest.raises(SweepError, match="cannot read sweep file"):
        load_sweep(tmp_path / "absent.yaml")


def test_unknown_parameter_when_the_engine_lists_its_parameters(tmp_path):
    path = write_sweep(tmp_path, changed(params={"max_time": 10, "max_tiem": 5}))
    with pytest.raises(SweepError, match=r"unknown parameter\(s\) max_tiem; valid: max_time"):
        load_sweep(path, known_params=["max_time", "seed_jitter"])
    assert load_sweep(path, known_params=None).params == {"max_time": 10, "max_tiem": 5}


def test_bad_sweep_is_rejected_before_any_run(tmp_path, capsys):
    path = write_sweep(tmp_path, changed(strategies=["coexplore", "bogus"]))
    db = tmp_path / "results.sqlite"
    code = bench_main([str(path), "--db", str(db), "--no-progress",
                       "--engine", "coexplore.evaluation.synthetic:synthetic_run"])
    err = capsys.readouterr().err
    assert code == 2
    assert err.count("\n") == 1 and "coexplore bench: error:" in err and "bogus" in err
    assert "Traceback" not in err
    assert not db.exists()

    calls = []

    def counting_run(run):
        calls.append(run)
        return synthetic_run(run)

    with pytest.raises(SweepError):
        run_sweep(changed(robots=[0]), db, run_fn=counting_run, progress=False)
    assert calls == [] and not db.exists()


def test_parse_sweep_from_a_mapping_uses_labels():
    sweep = parse_sweep(changed(strategies=["nearest"], worlds=["office"]))
    assert [r.describe() for r in sweep.runs()][:1] == ["office/nearest/2 robots/seed 0"]


def test_paper_protocol_sweep_file():
    from coexplore.evaluation.runner import engine_param_names
    from coexplore.sim.importers import worlds_dir
    path = worlds_dir().parent / "bench" / "paper.yaml"
    sweep = load_sweep(path, known_params=engine_param_names())
    assert [w for w, _ in sweep.worlds] == ["maze", "office", "open"]
    assert {s for s, _ in sweep.strategies} == {"nearest", "minpos", "nextfrontier", "coexplore",
                                                "co122", "burgard", "greedy", "co122_repo"}
    assert sweep.robots == [2, 3, 4, 5] and sweep.seeds == list(range(15))
    assert len(sweep.runs()) == 3 * 8 * 4 * 15
    # Seeds must matter: start jitter and sensor noise are on.
    assert sweep.params["start_jitter"] > 0 and sweep.params["range_noise"] > 0
    assert sweep.params["fidelity"] == "stage"      # the profile is stated, not defaulted


def test_dry_run_prints_the_plan_and_creates_nothing(tmp_path, capsys):
    path = write_sweep(tmp_path, TINY_SWEEP)
    db = tmp_path / "results.sqlite"
    assert bench_main([str(path), "--db", str(db), "--dry-run",
                       "--engine", "coexplore.evaluation.synthetic:synthetic_run"]) == 0
    out = capsys.readouterr().out
    assert "= 16 runs; 16 not yet in" in out and not db.exists()
