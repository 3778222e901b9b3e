"""The in-process engine: summary and series contract, determinism, seeds, exploration of the
shipped worlds (a light version; the full set is bench/sim_full_check.py / make test-slow)."""
import json
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from coexplore.sim import DEFAULT_PARAMS, Episode, SimParams, load_world

SUMMARY_KEYS = {"world", "strategy", "n_robots", "seed", "t_90", "t_95", "t_99", "t_complete",
                "completed", "final_coverage", "distance_total", "distance_per_robot", "sim_time",
                "wall_time", "cycle_ms_p50", "cycle_ms_p95", "params"}
TIMING_KEYS = {"wall_time", "cycle_ms_p50", "cycle_ms_p95"}
REPO = Path(__file__).resolve().parents[2]


def _without_timing(summary):
    return {k: v for k, v in summary.items() if k not in TIMING_KEYS}


@pytest.fixture(scope="module")
def office_run():
    return Episode("office", "coexplore", 3, 0).run()


@pytest.mark.parametrize("world", ["maze", "office", "open"])
@pytest.mark.parametrize("strategy", ["coexplore", "nearest"])
def test_shipped_worlds_are_explored_by_three_robots(world, strategy, office_run):
    result = office_run if (world, strategy) == ("office", "coexplore") else \
        Episode(world, strategy, 3, 0).run()
    s = result.summary()
    assert s["completed"], s
    assert s["final_coverage"] >= 0.99
    assert s["t_99"] is not None and s["t_99"] <= s["t_complete"] < s["params"]["max_time"]


def test_summary_has_every_design_key_and_every_parameter(office_run):
    s = office_run.summary()
    assert SUMMARY_KEYS <= set(s)
    assert set(s["params"]) == set(SimParams.names()) == set(DEFAULT_PARAMS)
    assert s["params"] == SimParams().as_dict()
    assert (s["world"], s["strategy"], s["n_robots"], s["seed"]) == ("office", "coexplore", 3, 0)
    assert s["t_90"] <= s["t_95"] <= s["t_99"] <= s["t_complete"] == s["sim_time"]
    assert s["distance_total"] == pytest.approx(sum(s["distance_per_robot"]))
    assert len(s["distance_per_robot"]) == 3 and min(s["distance_per_robot"]) > 5
    assert s["cycle_ms_p50"] <= s["cycle_ms_p95"]
    assert s["t_complete"] % 2.0 == 0              # ends on a planning tick
    json.dumps(s)                                   # JSON-serialisable
    assert s["strategy_spec"]["name"] == "coexplore"
    assert s["starts"] == [list(p) for p in load_world("office").starts[:3]]


def test_series_samples_every_five_seconds(office_run):
    series = office_run.series
    times = [row["t"] for row in series]
    assert times[:-1] == [5.0 * k for k in range(len(times) - 1)]
    assert times[-1] == office_run.summary()["sim_time"]
    coverage = [row["coverage"] for row in series]
    assert coverage == sorted(coverage) and coverage[-1] == office_run.summary()["final_coverage"]
    for row in series:
        assert len(row["distance_per_robot"]) == 3
        assert row["distance_total"] == pytest.approx(sum(row["distance_per_robot"]))
        assert row["n_frontiers"] >= 0
    assert series[0]["distance_total"] == 0 and series[0]["n_frontiers"] > 0
    assert series[-1]["n_frontiers"] == 0


def test_same_inputs_give_identical_results():
    a = Episode("maze", "coexplore", 2, 5, max_time=60.0, range_noise=0.01, start_jitter=0.2).run()
    b = Episode("maze", "coexplore", 2, 5, max_time=60.0, range_noise=0.01, start_jitter=0.2).run()
    assert _without_timing(a.summary()) == _without_timing(b.summary())
    assert a.series == b.series
    np.testing.assert_array_equal(a.merged_map, b.merged_map)


@pytest.mark.parametrize("params", [{"start_jitter": 0.3, "start_yaw_jitter": 0.5},
                                    {"range_noise": 0.02}, {"actuation_noise": 0.1}])
def test_another_seed_changes_the_run_when_randomness_is_on(params):
    a = Episode("office", "coexplore", 2, 1, max_time=30.0, **params).run()
    b = Episode("office", "coexplore", 2, 2, max_time=30.0, **params).run()
    assert _without_timing(a.summary()) != _without_timing(b.summary())
    if "start_jitter" in params:
        assert a.starts != b.starts
        for (x, y, _), (x0, y0, _) in zip(a.starts, load_world("office").starts):
            assert math.hypot(x - x0, y - y0) <= 0.3


def test_seed_without_randomness_changes_nothing_but_the_recorded_seed():
    a = Episode("office", "coexplore", 2, 1, max_time=30.0).run().summary()
    b = Episode("office", "coexplore", 2, 7, max_time=30.0).run().summary()
    a.pop("seed"), b.pop("seed")
    assert _without_timing(a) == _without_timing(b)


def test_max_time_stops_an_incomplete_run():
    s = Episode("maze", "nearest", 1, 0, max_time=20.0).run().summary()
    assert not s["completed"] and s["t_complete"] is None
    assert s["sim_time"] == 20.0 and s["final_coverage"] < 0.99 and s["t_99"] is None


def test_more_robots_than_frontiers_use_the_random_fallback():
    # 9 robots start in the maze's hall: early ticks have fewer frontiers than robots.
    s = Episode("maze", "coexplore", 9, 3, max_time=20.0).run().summary()
    assert s["goals_sent"] >= 9


def test_parameters_are_validated():
    with pytest.raises(ValueError, match="unknown parameter 'nope'"):
        Episode("office", "coexplore", 2, 0, nope=1)
    with pytest.raises(ValueError, match="max_speed"):
        Episode("office", "coexplore", 2, 0, max_speed=-1)
    with pytest.raises(ValueError, match="scan_integration"):
        Episode("office", "coexplore", 2, 0, scan_integration="sometimes")
    with pytest.raises(ValueError, match="multiple of time_step"):
        Episode("office", "coexplore", 2, 0, planning_period=0.25)
    with pytest.raises(ValueError, match="n_robots"):
        Episode("office", "coexplore", 0, 0)
    with pytest.raises(ValueError, match="seed"):
        Episode("office", "coexplore", 1, -1)
    with pytest.raises(ValueError, match="unknown strategy"):
        Episode("office", "bogus", 2, 0)
    with pytest.raises(ValueError, match="starts"):
        Episode("office", "coexplore", 11, 0)


def test_param_names_for_the_evaluation_tool():
    assert Episode.param_names() == list(SimParams.names())
    assert Episode.DEFAULT_PARAMS["planning_period"] == 2.0
    assert Episode.DEFAULT_PARAMS["time_step"] == 0.1


def test_allocator_rules_match_allocator_node_defaults():
    config = yaml.safe_load((REPO / "config" / "allocator.yaml").read_text())
    from coexplore.allocation import SHARED_RULES, PlannerRules
    for key in SHARED_RULES:
        assert DEFAULT_PARAMS[key] == config[key] == getattr(PlannerRules(), key), key
    assert 1.0 / config["rate"] == DEFAULT_PARAMS["planning_period"]


def test_dict_spec_strategy_and_explicit_starts():
    spec = {"name": "mine", "weights": {"size": 1, "rank": 0.5, "dist": 2},
            "assignment": "greedy", "distance": "wavefront"}
    s = Episode("open", spec, 2, 0, starts=[(1.5, 1.5, 0.0), (3.5, 2.5, 1.0)],
                max_time=20.0).run().summary()
    assert s["strategy"] == "mine" and s["strategy_spec"]["assignment"] == "greedy"
    assert s["starts"] == [[1.5, 1.5, 0.0], [3.5, 2.5, 1.0]]


def test_world_without_starts_gets_seeded_starts(tmp_path):
    world = load_world("open")
    world.starts = []
    a = Episode(world, "nearest", 3, 1, max_time=10.0)
    b = Episode(world, "nearest", 3, 1, max_time=10.0)
    c = Episode(world, "nearest", 3, 2, max_time=10.0)
    assert a.starts == b.starts != c.starts
    assert a.run().summary()["explorable_cells"] > 100000


def test_result_files(tmp_path, office_run):
    csv = office_run.write_series_csv(tmp_path / "series.csv").read_text().splitlines()
    assert csv[0] == "t,coverage,n_frontiers,distance_total,distance_0,distance_1,distance_2"
    assert len(csv) == len(office_run.series) + 1
    png = office_run.plot(tmp_path / "map.png")
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
