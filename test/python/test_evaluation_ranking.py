"""Ranking over buildings (coexplore.evaluation.ranking): ranks, bootstrap intervals, win rates,
% vs the baseline and feature groups, against direct computations."""
import itertools

import numpy as np
import pytest

from coexplore.evaluation.ranking import (bootstrap_ranking, group_worlds, instance_ranks,
                                          percent_vs_baseline, win_rates, world_rank_matrix)

S = ["a", "b", "c"]


def test_instance_ranks():
    assert list(instance_ranks([3.0, 1.0, 2.0])) == [3, 1, 2]
    assert list(instance_ranks([1.0, 1.0, 2.0])) == [1.5, 1.5, 3]
    # no value ranks behind every value, ties among themselves
    assert list(instance_ranks([None, 5.0, float("nan"), 1.0])) == [3.5, 2, 3.5, 1]
    assert list(instance_ranks([3.0, 1.0], lower_is_better=False)) == [1, 2]
    # ranks of n strategies always sum to n (n + 1) / 2
    rng = np.random.default_rng(0)
    for _ in range(50):
        vals = [None if rng.uniform() < 0.2 else float(rng.integers(0, 4)) for _ in range(5)]
        assert instance_ranks(vals).sum() == pytest.approx(15.0)


def random_table(rng, n_worlds=12, robots=(2, 3), seeds=(0, 1), skill=(0.0, 0.3, 0.6)):
    table = {}
    for w in range(n_worlds):
        base = rng.uniform(50, 500)
        for n, s in itertools.product(robots, seeds):
            table[(f"w{w:02d}", n, s)] = {
                name: (None if rng.uniform() < 0.05 else base * (1 + k + rng.normal(0, 0.3)))
                for name, k in zip(S, skill)}
    return table


def test_world_rank_matrix_is_the_mean_of_instance_ranks():
    rng = np.random.default_rng(1)
    table = random_table(rng)
    worlds, matrix = world_rank_matrix(table, S)
    assert worlds == sorted({i[0] for i in table})
    for w, world in enumerate(worlds):
        ranks = [instance_ranks([table[i][s] for s in S]) for i in table if i[0] == world]
        assert matrix[w] == pytest.approx(np.mean(ranks, axis=0))


def test_bootstrap_ranking():
    rng = np.random.default_rng(2)
    table = random_table(rng, n_worlds=30)
    _, matrix = world_rank_matrix(table, S)
    ranked = bootstrap_ranking(matrix, S, n_boot=500, seed=7)
    assert [r.strategy for r in ranked] == ["a", "b", "c"]      # skill order
    for r in ranked:
        assert r.ci_low <= r.mean_rank <= r.ci_high
    assert ranked[0].p_best > 0.9
    assert sum(r.p_best for r in ranked) == pytest.approx(1.0)
    # seeded: the same seed, the same intervals; mean ranks over strategies sum to 6
    again = bootstrap_ranking(matrix, S, n_boot=500, seed=7)
    assert again == ranked
    assert sum(r.mean_rank for r in ranked) == pytest.approx(6.0)
    with pytest.raises(ValueError):
        bootstrap_ranking(matrix[:, :2], S)


def test_bootstrap_interval_shrinks_with_more_buildings():
    widths = []
    for n in (8, 80):
        table = random_table(np.random.default_rng(3), n_worlds=n, skill=(0.0, 0.05, 0.1))
        _, matrix = world_rank_matrix(table, S)
        r = {x.strategy: x for x in bootstrap_ranking(matrix, S, n_boot=400, seed=0)}
        widths.append(r["a"].ci_high - r["a"].ci_low)
    assert widths[1] < widths[0]


def test_equal_strategies_share_p_best():
    table = {("w", 2, s): {"a": 1.0, "b": 1.0} for s in range(3)}
    _, matrix = world_rank_matrix(table, ["a", "b"])
    ranked = bootstrap_ranking(matrix, ["a", "b"], n_boot=200)
    assert [r.p_best for r in ranked] == [0.5, 0.5]


def test_win_rates_against_a_direct_count():
    rng = np.random.default_rng(4)
    table = random_table(rng)
    wins = win_rates(table, S, n_boot=300)
    for a, b in itertools.permutations(S, 2):
        score, n = 0.0, 0
        for vals in table.values():
            x, y = vals[a], vals[b]
            if x is None and y is None:
                continue
            n += 1
            score += 1.0 if y is None else 0.0 if x is None else 0.5 if x == y else float(x < y)
        rate, low, high, count = wins[(a, b)]
        assert count == n
        assert rate == pytest.approx(score / n)
        assert low <= rate <= high
        assert rate + wins[(b, a)][0] == pytest.approx(1.0)


def test_percent_vs_baseline_against_a_direct_computation():
    rng = np.random.default_rng(5)
    table = random_table(rng)
    pct = percent_vs_baseline(table, S, "a", n_boot=300)
    per_world = {}
    for (world, _, _), vals in table.items():
        if vals["b"] is not None and vals["a"] is not None:
            per_world.setdefault(world, []).append(100 * (vals["a"] - vals["b"]) / vals["a"])
    expected = np.mean([np.mean(v) for v in per_world.values()])
    mean, low, high, used = pct["b"]
    assert mean == pytest.approx(expected)
    assert used == sum(len(v) for v in per_world.values())
    assert low <= mean <= high < 0          # b is slower than a
    assert pct["a"][:3] == (0.0, 0.0, 0.0)


def test_group_worlds():
    values = {f"w{i}": float(i) for i in range(9)}
    groups = group_worlds(values, 3)
    assert [len(g) for _, g in groups] == [3, 3, 3]
    assert [label for label, _ in groups] == ["0–2", "3–5", "6–8"]
    # equal values never split; all worlds appear once
    values = {f"w{i}": float(i % 2) for i in range(7)}
    groups = group_worlds(values, 3)
    assert [label for label, _ in groups] == ["0", "1"]
    assert sorted(w for _, g in groups for w in g) == sorted(values)
    assert group_worlds({}, 3) == []
    rng = np.random.default_rng(6)
    for _ in range(30):
        values = {f"w{i}": float(rng.integers(0, 6)) for i in range(rng.integers(1, 40))}
        groups = group_worlds(values, 3)
        assert 1 <= len(groups) <= 3
        flat = [w for _, g in groups for w in g]
        assert sorted(flat) == sorted(values)
        tops = [max(values[w] for w in g) for _, g in groups]
        bottoms = [min(values[w] for w in g) for _, g in groups]
        assert all(t < b for t, b in zip(tops, bottoms[1:]))   # disjoint, ordered ranges
