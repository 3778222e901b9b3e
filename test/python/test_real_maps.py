"""Issue 16 on real SLAM maps (test/data/real, SOURCES.md): the engine explores a real
building's map to the end by itself, at its achievable coverage, in seconds.

The whole fetched set (13 runs of up to an hour of sim time) is bench/real_maps.py's table,
docs/results/real_maps.md.
"""
from pathlib import Path

import pytest

from coexplore.sim import Episode, load_world

REAL = Path(__file__).resolve().parents[1] / "data" / "real"


@pytest.mark.parametrize("name", ["lse_arena", "tb3_world"])
@pytest.mark.parametrize("strategy", ["coexplore", "nearest"])
def test_a_real_map_is_explored_to_its_achievable_coverage(name, strategy):
    s = Episode(load_world(str(REAL / f"{name}.yaml")), strategy, 3, 0, max_time=600).run().summary()
    assert s["completed"] and s["outcome"] == "completed", s["end_reason"]
    assert s["goals_aborted"] == 0 and s["frontiers_dropped"] == 0
    assert s["final_coverage"] >= 0.99 * s["achievable_coverage"]
    assert s["final_coverage"] <= s["achievable_coverage"] + 0.005
