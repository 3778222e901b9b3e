"""Issue 14, item 4: the multi-robot lower bound (coexplore.evaluation.team_bound).

The exact minimisation against brute force, a corridor whose ends one robot must both visit
(exact value by hand), and the property t_lb_team <= every completed run on a small world.
"""
from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from coexplore.evaluation.bounds import bound_at, lower_bound
from coexplore.evaluation.bracket import configuration_bounds
from coexplore.evaluation.team_bound import chain_time, combine, team_bound, team_time
from coexplore.sim.engine import Episode
from coexplore.sim.params import SimParams

from sim_fixtures import make_world, room

RES = 0.05


def brute_force(m, d, n_robots):
    """min over every assignment of witnesses to robots and every order of the largest chain."""
    k = len(m)
    best = math.inf
    for labels in itertools.product(range(n_robots), repeat=k):
        worst = 0.0
        for r in range(n_robots):
            mine = [j for j in range(k) if labels[j] == r]
            if mine:
                worst = max(worst, min(chain_time(order, m, d)
                                       for order in itertools.permutations(mine)))
        best = min(best, worst)
    return best


@pytest.mark.parametrize("seed", range(6))
def test_team_time_is_the_exact_minimum_over_assignments_and_orders(seed):
    rng = np.random.default_rng(seed)
    k = int(rng.integers(1, 6))
    m = list(rng.uniform(0, 30, size=k))
    d = rng.uniform(0, 20, size=(k, k)) * (rng.uniform(size=(k, k)) > 0.3)
    d = np.maximum(d, d.T)
    np.fill_diagonal(d, 0.0)
    for n in (1, 2, 3):
        assert team_time(m, d, n) == pytest.approx(brute_force(m, d, n))
    assert team_time(m, d, k) == pytest.approx(max(m))     # a robot per witness: max m


def test_one_robot_in_a_corridor_must_visit_both_ends():
    """Start 6 m from the left end and 14 m from the right of a 20 m corridor, lidar 2 m: the
    robot must come within 2 m of one end and then of the other, (2 * 6 + 14 - 3 * 2) / v, while
    the single-cell bound only sees the far end, (14 - 2) / v."""
    p = SimParams.from_overrides({"lidar_range_max": 2.0, "range_noise": 0.0})
    g = room(12 + 6, 400 + 6, wall=3)                      # 20 m x 0.6 m of free space
    world = make_world(g)
    x0 = 3 * RES
    start = (x0 + 6.0, 9 * RES, 0.0)
    lb = lower_bound(world, [start], p)
    team = team_bound(world, [start], p, lb.cell_times)
    v = 0.45
    exact = (2 * 6.0 + 14.0 - 3 * 2.0) / v
    assert lb.t_lb == pytest.approx((14.0 - 2.0) / v, abs=0.5)
    assert team["t_lb_team"] <= exact + 1e-9                  # a bound ...
    assert team["t_lb_team"] == pytest.approx(exact, abs=0.5)  # ... and tight (cells, coarsening)
    # two robots at the same start: one per end, nothing to add
    two = team_bound(world, [start, (x0 + 6.2, 9 * RES, 0.0)], p,
                     lower_bound(world, [start, (x0 + 6.2, 9 * RES, 0.0)], p).cell_times)
    assert two["t_lb_team"] <= lb.t_lb + 1e-9


def test_combine_raises_only_full_coverage():
    bounds = {"t_lb": 10.0, "lb_curve": [[0.5, 2.0], [0.9999, 9.0], [1.0, 10.0]]}
    out = combine(bounds, {"t_lb_team": 25.0})
    assert out["t_lb"] == 25.0 and out["t_lb_single"] == 10.0
    assert out["lb_curve"] == [[0.5, 2.0], [0.9999, 9.0], [1.0, 25.0]]
    assert bound_at(out["lb_curve"], 0.99995) == 9.0
    assert combine(bounds, {"t_lb_team": 4.0})["t_lb"] == 10.0


def test_team_bound_below_every_completed_run(tmp_path, monkeypatch):
    """A T of three dead-end arms, short lidar, one and two robots at the junction: the team
    bound raises t_lb and stays below engine runs that saw every cell."""
    monkeypatch.setenv("COEXPLORE_CACHE_DIR", str(tmp_path))
    g = np.full((150, 150), 100, dtype=np.int8)
    g[69:81, 3:147] = 0                                     # a 7.2 m corridor
    g[3:81, 69:81] = 0                                      # and an arm off its middle
    world = make_world(g, starts=[(3.75, 3.75, 0.0), (3.75, 3.6, 0.0)], name="tee")
    params = {"lidar_range_max": 1.5, "max_time": 400.0, "fidelity": "ideal"}
    p = SimParams.from_overrides(params)
    for n in (1, 2):
        starts = [(3.75, 3.75, 0.0), (3.75, 3.6, 0.0)][:n]
        lb = lower_bound(world, starts, p)
        team = team_bound(world, starts, p, lb.cell_times)
        assert team["t_lb_team"] > lb.t_lb + 1.0            # three arms, two robots: one goes twice
        combined = combine(lb.summary(), team)
        for strategy in ("nearest", "coexplore"):
            s = Episode(world, strategy, n, 0, starts=starts, **params).run().summary()
            assert bound_at(combined["lb_curve"], s["final_coverage"]) <= s["t_complete"]
            if s["final_coverage"] >= 1.0:
                assert team["t_lb_team"] <= s["t_complete"]
    bounds = configuration_bounds(world, 2, 0, params, with_reference=False, team=True)
    assert bounds["t_lb"] == max(bounds["t_lb_single"], bounds["t_lb_team"])
    assert "t_lb_team" not in configuration_bounds(world, 2, 0, params, with_reference=False)
