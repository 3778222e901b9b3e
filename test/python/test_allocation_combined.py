"""Issue 25's combined cost and a strategy's own switching cost.

A weighted spec may add nextFrontier's gain and spread terms to coExplore's ranks
(``weights: {gain, spread}``); with the ranks off it is nextFrontier. Any spec may carry its own
``switch_cost`` (m), which the team planner uses instead of its rule for that strategy only
(test_team_planner.py)."""
import numpy as np
import pytest

from coexplore.allocation import get_strategy
from coexplore.allocation.ranks import robot_ranks, size_rank_matrix


def reference_cost(D, S, size, rank, dist, gain, spread):
    """The combined cost written out entry by entry (docs/strategies.md), reachable pairs only."""
    n, m = D.shape
    finite = D[np.isfinite(D)]
    d_max = finite.max()
    Ra = robot_ranks(D)
    Rs = size_rank_matrix(S, n)
    X = np.full((n, m), np.nan)
    for i in range(n):
        for j in range(m):
            if not np.isfinite(D[i, j]):
                continue
            others = [D[k, j] for k in range(n) if k != i]
            c = min(others) if others else np.inf
            X[i, j] = (size * (Rs[i, j] / Rs.max() if Rs.max() > 0 else Rs[i, j])
                       + rank * (Ra[i, j] / Ra.max() if Ra.max() > 0 else Ra[i, j])
                       + dist * D[i, j] / d_max
                       + gain * (1 - S[j] / S.max())
                       + spread * (1 - min(c, d_max) / d_max))
    return X


def random_case(rng, n, m):
    D = rng.uniform(0.5, 30.0, (n, m))
    D[rng.random((n, m)) < 0.15] = np.inf
    D[:, 0] = rng.uniform(0.5, 30.0, n)          # every robot reaches something
    S = rng.integers(1, 60, m).astype(float)
    return D, S


def test_combined_cost_is_the_documented_sum_on_random_inputs():
    rng = np.random.default_rng(25)
    for _ in range(40):
        n, m = int(rng.integers(1, 6)), int(rng.integers(1, 9))
        D, S = random_case(rng, n, m)
        w = rng.uniform(0, 3, 4)
        strategy = get_strategy({"name": "mix", "weights": {"size": w[0], "rank": w[1],
                                                            "dist": 1.0, "gain": w[2],
                                                            "spread": w[3]}})
        X = strategy.cost(D, S)
        reachable = np.isfinite(D)
        np.testing.assert_allclose(X[reachable],
                                   reference_cost(D, S, w[0], w[1], 1.0, w[2], w[3])[reachable],
                                   rtol=1e-12, atol=1e-12)
        assert (X[~reachable] > X[reachable].max() * n).all()   # unreachable: never worth it


def test_with_the_ranks_off_it_assigns_as_nextfrontier():
    rng = np.random.default_rng(7)
    for gain, spread in [(1.0, 1.0), (0.95, 3.25), (0.0, 2.0)]:
        nf = get_strategy("nextfrontier", w_gain=gain, w_spread=spread)
        mix = get_strategy({"name": "mix", "weights": {"dist": 1.0, "gain": gain,
                                                       "spread": spread}})
        for trial in range(60):
            D, S = random_case(rng, int(rng.integers(1, 6)), int(rng.integers(1, 9)))
            np.testing.assert_array_equal(mix.assign(D, S, rng=trial), nf.assign(D, S, rng=trial))


def test_spread_changes_the_choice_and_old_specs_are_unchanged():
    # Robot 1 sits on frontier 0: with a spread term robot 0 leaves it to it.
    D = np.array([[1.0, 3.0], [0.1, 6.0]])
    S = np.array([10.0, 10.0])
    plain = get_strategy({"name": "p", "weights": {"dist": 1.0}, "assignment": "independent"})
    spread = get_strategy({"name": "s", "weights": {"dist": 1.0, "spread": 2.0},
                           "assignment": "independent"})
    assert plain.assign(D, S)[0] == 0 and spread.assign(D, S)[0] == 1
    # coExplore's spec has no gain or spread weight (the runs recorded before stay current).
    assert get_strategy("coexplore").to_spec()["weights"] == {"size": 1.0, "rank": 1.0,
                                                             "dist": 1.0}
    assert "switch_cost" not in get_strategy("nextfrontier").to_spec()


@pytest.mark.parametrize("spec", [
    {"name": "mix", "weights": {"size": 1, "gain": 0.5, "spread": 2}, "switch_cost": 3.5},
    {"name": "nf3", "base": "nextfrontier", "params": {"w_spread": 3.0}, "switch_cost": 0.0},
    {"name": "b", "base": "burgard", "params": {"beta": 2.0}, "switch_cost": 1.0},
])
def test_own_switch_cost_round_trips(spec):
    strategy = get_strategy(spec)
    assert strategy.switch_cost == spec["switch_cost"]
    assert get_strategy(strategy.to_spec()).to_spec() == strategy.to_spec()
    assert strategy.to_spec()["switch_cost"] == spec["switch_cost"]


@pytest.mark.parametrize("bad, message", [(-1, "'switch_cost' must be a finite number >= 0"),
                                          ("far", "'switch_cost' must be a number")])
def test_bad_switch_cost_is_named(bad, message):
    with pytest.raises(ValueError, match=message):
        get_strategy({"name": "x", "weights": {"dist": 1}, "switch_cost": bad})
    with pytest.raises(ValueError, match=message):
        get_strategy({"name": "x", "base": "nearest", "switch_cost": bad})
