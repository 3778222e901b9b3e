"""The assign() contract for every strategy: input validation, empty cases, reachability."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.stats import rankdata

from coexplore.allocation import get_strategy, robot_ranks, size_ranks, strategy_names

STRATEGIES = strategy_names()


def call(name, D, S, rng=0, **kw):
    D = np.asarray(D, dtype=float)
    n, m = D.shape if D.ndim == 2 else (0, 0)
    kw.setdefault("robot_xy", np.zeros((n, 2)))
    kw.setdefault("frontier_xy", np.arange(2 * m, dtype=float).reshape(m, 2))
    return get_strategy(name).assign(D, S, rng, **kw)


@pytest.mark.parametrize("name", STRATEGIES)
def test_no_frontiers_gives_all_minus_one(name):
    goals = call(name, np.zeros((3, 0)), [])
    assert goals.dtype == np.int64 and goals.tolist() == [-1, -1, -1]


@pytest.mark.parametrize("name", STRATEGIES)
def test_no_robots_gives_empty(name):
    assert call(name, np.zeros((0, 4)), [1, 2, 3, 4]).shape == (0,)


@pytest.mark.parametrize("name", STRATEGIES)
def test_robot_that_reaches_nothing_gets_minus_one(name):
    D = np.array([[1.0, 2.0], [np.inf, np.inf], [3.0, 1.0]])
    goals = call(name, D, [4, 5])
    assert goals[1] == -1 and goals[0] >= 0 and goals[2] >= 0


@pytest.mark.parametrize("name", STRATEGIES)
@pytest.mark.parametrize("D,S,match", [
    ([[1.0, float("nan")]], [1, 1], "NaN"),
    ([[1.0, -2.0]], [1, 1], ">= 0"),
    ([[1.0, -np.inf]], [1, 1], ">= 0"),
    ([1.0, 2.0], [1, 1], "2-D"),
    ([[1.0, 2.0]], [1, 1, 1], "sizes has 3 entries.*2 frontier"),
    ([[1.0, 2.0]], [[1, 1]], "1-D"),
    ([[1.0, 2.0]], [1, -1], "sizes must be >= 0"),
    ([[1.0, 2.0]], [1, float("nan")], "finite"),
    ([["a", 2.0]], [1, 1], "numeric"),
])
def test_bad_input_raises_value_error(name, D, S, match):
    with pytest.raises(ValueError, match=match):
        get_strategy(name).assign(D, S, 0, robot_xy=[[0, 0]], frontier_xy=[[0, 0], [1, 1]])


@pytest.mark.parametrize("rng,match", [(-1, ">= 0"), (1.5, "Generator"), (True, "bool"),
                                       ("seed", "Generator")])
def test_bad_rng(rng, match):
    with pytest.raises(ValueError, match=match):
        get_strategy("coexplore").assign([[1.0]], [1], rng)


def test_bad_positions():
    with pytest.raises(ValueError, match=r"frontier_xy must have shape \(2, 2\)"):
        get_strategy("burgard").assign([[1.0, 2.0]], [1, 1], frontier_xy=[[0, 0]])
    with pytest.raises(ValueError, match="finite"):
        get_strategy("burgard").assign([[1.0, 2.0]], [1, 1], frontier_xy=[[0, 0], [np.nan, 0]])


problem = st.tuples(st.integers(1, 7), st.integers(1, 7), st.integers(0, 2**32 - 1),
                    st.sampled_from([0.0, 0.3, 0.8]), st.booleans())


def build(n, m, seed, p_inf, integer):
    rng = np.random.default_rng(seed)
    D = rng.integers(0, 4, (n, m)).astype(float) if integer else rng.uniform(0, 50, (n, m))
    D[rng.random((n, m)) < p_inf] = np.inf
    S = rng.integers(0, 4, m) if integer else rng.integers(1, 500, m)
    return D, S, rng.uniform(-20, 20, (n, 2)), rng.uniform(-20, 20, (m, 2))


@settings(max_examples=60, deadline=None)
@given(problem)
def test_every_strategy_never_assigns_unreachable_and_never_idles_a_robot(args):
    D, S, rxy, fxy = build(*args)
    for name in STRATEGIES:
        goals = get_strategy(name).assign(D, S, args[2], robot_xy=rxy, frontier_xy=fxy)
        assert goals.shape == (D.shape[0],)
        for robot, goal in enumerate(goals):
            if np.isfinite(D[robot]).any():
                assert 0 <= goal < D.shape[1] and np.isfinite(D[robot, goal]), name
            else:
                assert goal == -1, name


@settings(max_examples=60, deadline=None)
@given(problem)
def test_one_to_one_strategies_do_not_share_frontiers_when_enough_exist(args):
    D, S, rxy, fxy = build(*args)
    if not np.isfinite(D).all() or D.shape[0] > D.shape[1]:
        return
    for name in ("coexplore", "co122", "co122_repo", "nextfrontier", "greedy"):
        goals = get_strategy(name).assign(D, S, 0)
        assert len(set(goals.tolist())) == len(goals), name


@settings(max_examples=100, deadline=None)
@given(st.integers(1, 8), st.integers(1, 8), st.integers(0, 2**32 - 1))
def test_ranks_equal_scipy_min_rank(n, m, seed):
    rng = np.random.default_rng(seed)
    D = rng.integers(0, 4, (n, m)).astype(float)
    D[rng.random((n, m)) < 0.25] = np.inf
    expected = np.column_stack([rankdata(D[:, j], method="min") - 1 for j in range(m)])
    np.testing.assert_array_equal(robot_ranks(D), expected)
    # unreachable ranks behind every reachable entry of its column
    for j in range(m):
        finite = np.isfinite(D[:, j])
        if finite.any() and (~finite).any():
            assert robot_ranks(D)[~finite, j].min() > robot_ranks(D)[finite, j].max()
    S = rng.integers(0, 4, m)
    np.testing.assert_array_equal(size_ranks(S), rankdata(-S, method="min") - 1)
