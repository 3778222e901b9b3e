"""Registry, dict specs, YAML files and seeds."""
import numpy as np
import pytest
import yaml

from coexplore.allocation import (Strategy, WeightedCostStrategy, get_strategy, register_strategy,
                                  strategy_names)

BUILTINS = ["coexplore", "co122", "co122_repo", "nearest", "minpos", "nextfrontier", "burgard",
            "greedy", "coexplore_tuned"]


def problems(count, seed=0, max_robots=6, max_frontiers=6):
    rng = np.random.default_rng(seed)
    for _ in range(count):
        n, m = int(rng.integers(1, max_robots + 1)), int(rng.integers(1, max_frontiers + 1))
        D = rng.uniform(0.5, 30.0, (n, m))
        D[rng.random((n, m)) < 0.15] = np.inf
        yield (D, rng.integers(1, 200, m), rng.uniform(-10, 10, (n, 2)),
               rng.uniform(-10, 10, (m, 2)))


def test_strategy_names_lists_every_builtin_in_order():
    assert strategy_names() == BUILTINS


@pytest.mark.parametrize("name", BUILTINS)
def test_same_seed_same_goals(name):
    strategy = get_strategy(name)
    for D, S, rxy, fxy in problems(30, seed=1, max_robots=8, max_frontiers=3):
        a = strategy.assign(D, S, np.random.default_rng(42), robot_xy=rxy, frontier_xy=fxy)
        b = strategy.assign(D, S, np.random.default_rng(42), robot_xy=rxy, frontier_xy=fxy)
        c = strategy.assign(D, S, 42, robot_xy=rxy, frontier_xy=fxy)
        np.testing.assert_array_equal(a, b)
        np.testing.assert_array_equal(a, c)


def test_seed_changes_the_random_fallback():
    # 6 robots, 2 frontiers: four robots get random frontiers; over seeds they must vary.
    D = np.arange(1.0, 13.0).reshape(6, 2)
    results = {tuple(get_strategy("coexplore").assign(D, [3, 7], rng=seed)) for seed in range(20)}
    assert len(results) > 1


def test_rng_none_is_reproducible():
    D = np.arange(1.0, 13.0).reshape(6, 2)
    np.testing.assert_array_equal(get_strategy("coexplore").assign(D, [3, 7]),
                                  get_strategy("coexplore").assign(D, [3, 7], rng=None))


@pytest.mark.parametrize("builtin,weights,assignment", [
    ("coexplore", {"size": 1, "rank": 1, "dist": 1}, "hungarian"),
    ("co122", {"size": 2, "rank": 1, "dist": 2}, "hungarian"),
    ("co122_repo", {"size": 1, "rank": 2, "dist": 2}, "hungarian"),
    ("greedy", {"size": 1, "rank": 1, "dist": 1}, "greedy"),
])
def test_yaml_strategy_equals_builtin(tmp_path, builtin, weights, assignment):
    path = tmp_path / "mine.yaml"
    path.write_text(yaml.safe_dump({"name": "mine", "weights": weights,
                                    "assignment": assignment, "distance": "wavefront"}))
    mine, reference = get_strategy(str(path)), get_strategy(builtin)
    assert mine.name == "mine"
    for D, S, _, _ in problems(60, seed=2):
        np.testing.assert_array_equal(mine.assign(D, S, rng=5), reference.assign(D, S, rng=5))


def test_yaml_base_spec_equals_builtin_with_those_params(tmp_path):
    path = tmp_path / "burgard_b3.yml"
    path.write_text("name: burgard_b3\nbase: burgard\nparams: {beta: 3.0, sensor_range: 4}\n")
    mine = get_strategy(path)
    reference = get_strategy("burgard", beta=3.0, sensor_range=4)
    assert mine.name == "burgard_b3"
    for D, S, rxy, fxy in problems(40, seed=3):
        np.testing.assert_array_equal(mine.assign(D, S, frontier_xy=fxy),
                                      reference.assign(D, S, frontier_xy=fxy))


def test_nearest_as_a_weighted_independent_spec():
    mine = get_strategy({"name": "my_nearest", "weights": {"dist": 1},
                         "assignment": "independent"})
    for D, S, _, _ in problems(60, seed=4):
        np.testing.assert_array_equal(mine.assign(D, S), get_strategy("nearest").assign(D, S))


def test_euclidean_distance_spec_uses_positions_but_keeps_reachability():
    # Wavefront says f1 is near (a corridor) but it is far in a straight line; f2 unreachable.
    D = np.array([[10.0, 2.0, np.inf]])
    robot_xy = np.array([[0.0, 0.0]])
    frontier_xy = np.array([[1.0, 0.0], [9.0, 0.0], [0.1, 0.0]])
    spec = {"name": "straight", "weights": {"dist": 1}, "assignment": "independent",
            "distance": "euclidean"}
    strategy = get_strategy(spec)
    assert strategy.assign(D, [1, 1, 1], robot_xy=robot_xy, frontier_xy=frontier_xy)[0] == 0
    with pytest.raises(ValueError, match="robot_xy"):
        strategy.assign(D, [1, 1, 1])


@pytest.mark.parametrize("name", BUILTINS)
def test_to_spec_round_trips(name):
    strategy = get_strategy(name)
    again = get_strategy(strategy.to_spec())
    assert again == strategy and again.name == strategy.name
    assert yaml.safe_load(yaml.safe_dump(strategy.to_spec())) == strategy.to_spec()


def test_names_are_case_insensitive():
    assert get_strategy("MinPos") == get_strategy("minpos")
    assert get_strategy("nextFrontier").name == "nextfrontier"


def test_spec_with_only_a_builtin_name_is_that_builtin():
    assert get_strategy({"name": "co122"}) == get_strategy("co122")


def test_register_custom_strategy():
    class Everyone0(Strategy):
        name = "everyone0_test"

        def _assign(self, D, S, rng, robot_xy, frontier_xy):
            return np.where(np.isfinite(D[:, 0]), 0, -1)

        def to_spec(self):
            return {"name": self.name, "base": self.name, "params": {}}

    register_strategy("everyone0_test", Everyone0)
    try:
        assert get_strategy("everyone0_test").assign([[1.0, 2.0], [np.inf, 1.0]],
                                                     [1, 1]).tolist() == [0, -1]
        with pytest.raises(ValueError, match="already registered"):
            register_strategy("everyone0_test", Everyone0)
    finally:
        from coexplore.allocation import registry
        registry._FACTORIES.pop("everyone0_test")


# ---- errors -------------------------------------------------------------------------------

def test_unknown_name_lists_valid_ones():
    with pytest.raises(ValueError) as info:
        get_strategy("coexplorer")
    message = str(info.value)
    assert "coexplorer" in message
    for name in BUILTINS:
        assert name in message


@pytest.mark.parametrize("spec,match", [
    ({"name": "x", "weights": {"size": -1, "rank": 1, "dist": 1}}, "size"),
    ({"name": "x", "weights": {"size": float("nan")}}, "size"),
    ({"name": "x", "weights": {"size": "big"}}, "size"),
    ({"name": "x", "weights": {"size": True}}, "size"),
    ({"name": "x", "weights": {"size": 0, "rank": 0, "dist": 0}}, "at least one"),
    ({"name": "x", "weights": {"utility": 1}}, "unknown weight.*utility.*size, rank, dist, gain, spread"),
    ({"name": "x", "weights": [1, 2, 3]}, "weights"),
    ({"name": "x", "weights": {"dist": 1}, "assignment": "auction"},
     "auction.*hungarian, greedy, independent"),
    ({"name": "x", "weights": {"dist": 1}, "distance": "manhattan"},
     "manhattan.*wavefront, euclidean"),
    ({"name": "x", "weights": {"dist": 1}, "colour": "red"}, "unknown key.*colour"),
    ({"weights": {"dist": 1}}, "needs a 'name'"),
    ({"name": "", "weights": {"dist": 1}}, "name"),
    ({"name": "coexplore", "weights": {"dist": 1}}, "built-in"),
    ({"name": "x"}, "weights.*base"),
    ({"name": "x", "base": "burgard", "params": {"gamma": 1}}, "gamma.*beta, sensor_range"),
    ({"name": "x", "base": "burgard", "params": {"beta": -1}}, "beta"),
    ({"name": "x", "base": "nosuch"}, "unknown strategy 'nosuch'"),
    ({"name": "x", "base": "burgard", "weights": {"dist": 1}}, "either"),
    ({"name": "x", "base": "burgard", "params": [1]}, "params"),
])
def test_bad_specs_raise_value_errors_naming_the_problem(spec, match):
    with pytest.raises(ValueError, match=match):
        get_strategy(spec)


def test_bad_yaml_files(tmp_path):
    with pytest.raises(ValueError, match="does not exist"):
        get_strategy(str(tmp_path / "missing.yaml"))
    broken = tmp_path / "broken.yaml"
    broken.write_text("name: [unclosed\n")
    with pytest.raises(ValueError, match="not valid YAML"):
        get_strategy(str(broken))
    listing = tmp_path / "list.yaml"
    listing.write_text("- coexplore\n")
    with pytest.raises(ValueError, match="list.yaml.*mapping"):
        get_strategy(str(listing))
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\nweights: {size: -2}\n")
    with pytest.raises(ValueError, match="bad.yaml.*size"):
        get_strategy(str(bad))


def test_bad_builtin_params_and_types():
    with pytest.raises(ValueError, match="unknown parameter.*beta.*valid: none"):
        get_strategy("coexplore", beta=1)
    with pytest.raises(ValueError, match="w_gain"):
        get_strategy("nextfrontier", w_gain=-1)
    with pytest.raises(ValueError):
        get_strategy(3)
    with pytest.raises(ValueError, match="name"):
        WeightedCostStrategy("")
