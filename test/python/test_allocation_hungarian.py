"""The Hungarian assignment (with mock columns) against a brute-force search over permutations."""
import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from coexplore.allocation import (cost_matrix, get_strategy, hungarian_assignment,
                                  unreachable_cost)


def brute_force_best_total(X, reachable):
    """Lowest total over every one-to-one map of the robots that reach something onto the real
    columns plus N - M mock columns, counting unreachable pairs and mock columns as a penalty;
    returns (number of robots left without a real reachable frontier, total real cost)."""
    n, m = X.shape
    active = [i for i in range(n) if reachable[i].any()]
    columns = list(range(m)) + [None] * max(0, len(active) - m)
    best = None
    for chosen in itertools.permutations(columns, len(active)):
        misses, total = 0, 0.0
        for robot, col in zip(active, chosen):
            if col is None or not reachable[robot, col]:
                misses += 1
            else:
                total += X[robot, col]
        key = (misses, round(total, 9))
        best = key if best is None or key < best else best
    return best


def score(X, reachable, goals):
    misses, total = 0, 0.0
    for robot, col in enumerate(goals):
        if not reachable[robot].any():
            assert col == -1
            continue
        if col < 0:
            misses += 1
        else:
            assert reachable[robot, col]
            total += X[robot, col]
    return misses, round(total, 9)


def random_problem(rng, n, m, p_unreachable=0.0, ties=False):
    if ties:
        D = rng.integers(1, 4, size=(n, m)).astype(float)
        S = rng.integers(1, 3, size=m)
    else:
        D = rng.uniform(0.5, 20.0, size=(n, m))
        S = rng.integers(1, 100, size=m)
    D[rng.random((n, m)) < p_unreachable] = np.inf
    return D, S


@pytest.mark.parametrize("n,m", [(1, 1), (2, 3), (3, 3), (3, 5), (4, 2), (5, 3), (5, 1), (4, 6)])
@pytest.mark.parametrize("ties", [False, True])
@pytest.mark.parametrize("p_unreachable", [0.0, 0.3])
def test_hungarian_equals_brute_force(n, m, ties, p_unreachable):
    rng = np.random.default_rng(hash((n, m, ties, p_unreachable)) % 2**32)
    for _ in range(15):
        D, S = random_problem(rng, n, m, p_unreachable, ties)
        X = cost_matrix(D, S)
        reachable = np.isfinite(D)
        goals = hungarian_assignment(X, reachable)
        assert score(X, reachable, goals) == brute_force_best_total(X, reachable)
        assigned = goals[goals >= 0]
        assert len(set(assigned.tolist())) == assigned.size  # one robot per frontier


@settings(max_examples=150, deadline=None)
@given(st.integers(1, 5), st.integers(1, 5), st.integers(0, 2**32 - 1),
       st.sampled_from([0.0, 0.2, 0.6]), st.booleans())
def test_hungarian_equals_brute_force_property(n, m, seed, p_unreachable, ties):
    D, S = random_problem(np.random.default_rng(seed), n, m, p_unreachable, ties)
    X = cost_matrix(D, S, w_size=2, w_rank=1, w_dist=2)
    reachable = np.isfinite(D)
    assert score(X, reachable, hungarian_assignment(X, reachable)) == \
        brute_force_best_total(X, reachable)


@settings(max_examples=100, deadline=None)
@given(st.integers(1, 6), st.integers(1, 6), st.integers(0, 2**32 - 1),
       st.sampled_from([0.0, 0.3]))
def test_strategy_fills_mock_robots_with_reachable_frontiers(n, m, seed, p_unreachable):
    D, S = random_problem(np.random.default_rng(seed), n, m, p_unreachable)
    goals = get_strategy("coexplore").assign(D, S, rng=seed)
    X = cost_matrix(D, S)
    reachable = np.isfinite(D)
    optimal = hungarian_assignment(X, reachable)
    for robot in range(n):
        if not reachable[robot].any():
            assert goals[robot] == -1
        elif optimal[robot] >= 0:
            assert goals[robot] == optimal[robot]
        else:  # mock column or forced onto an unreachable frontier -> random reachable one
            assert reachable[robot, goals[robot]]


def test_unreachable_cost_exceeds_any_assignment_of_reachable_entries():
    D = np.array([[1.0, np.inf], [2.0, 3.0], [np.inf, 1.0]])
    X = cost_matrix(D, [5, 5])
    penalty = unreachable_cost(3, 3.0)
    assert X[0, 1] == penalty and X[2, 0] == penalty
    assert penalty > 3 * X[np.isfinite(D)].max()


def test_forced_onto_unreachable_frontier_gets_random_reachable_one():
    # Both robots reach only f0; f1 is reachable by nobody: one robot takes f0, the other is sent
    # to f0 too (the only frontier it can reach), never to f1.
    D = np.array([[1.0, np.inf], [2.0, np.inf]])
    goals = get_strategy("coexplore").assign(D, [3, 9], rng=0)
    np.testing.assert_array_equal(goals, [0, 0])
