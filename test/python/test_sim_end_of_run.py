"""Runs end by themselves (issue 16 item 3), in the engine: a region whose goals always abort is
dropped for good and the run ends; a team that stops gaining coverage gives up after
``gain_timeout`` instead of running to ``max_time``; the summary says how and why it ended.
Each fixture also runs with the v1 values of the new parameters to show what they change."""
import numpy as np
import pytest

from coexplore.sim import engine as engine_module
from coexplore.sim.engine import Episode
from coexplore.sim.params import V1_BEHAVIOUR
from coexplore.sim.simulator import Simulator

V1_PLANNER = {k: V1_BEHAVIOUR[k] for k in ("switch_cost", "progress_across_goals", "drop_after",
                                           "gain_timeout")}


def with_simulator(monkeypatch, cls):
    monkeypatch.setattr(engine_module, "Simulator", cls)


def unreachable_east_of(x_limit):
    class EastIsUnreachable(Simulator):
        """Every goal east of ``x_limit`` comes back ABORTED at once (move_base's "no path")."""

        def send_goal(self, index, x, y, yaw=None):
            super().send_goal(index, x, y, yaw)
            if x > x_limit:
                self._robot(index).navigator.abort("test: no path")
    return EastIsUnreachable


def run_office(monkeypatch, x_limit, **params):
    with_simulator(monkeypatch, unreachable_east_of(x_limit))
    return Episode("office", "nearest", 2, 0, max_time=1200.0, blacklist_timeout=20.0,
                   **params).run().summary()


def test_rooms_whose_goals_always_abort_are_dropped_and_the_run_ends(monkeypatch):
    s = run_office(monkeypatch, 14.0)          # the east rooms of the 20 m office
    assert s["completed"] and s["sim_time"] < 600.0
    assert s["outcome"] == "gave_up" and "dropped for good" in s["end_reason"], s["end_reason"]
    assert s["frontiers_dropped"] >= 1 and s["goals_blacklisted"] >= 3 * s["frontiers_dropped"]
    assert s["final_coverage"] > 0.6           # the reachable part was explored
    v1 = run_office(monkeypatch, 14.0, **V1_PLANNER)
    assert v1["frontiers_dropped"] == 0
    if v1["completed"]:                        # v1 ends when all happen to be blacklisted at once
        assert "all blacklisted" in v1["end_reason"]


def test_when_every_goal_aborts_v1_never_ends_and_the_drop_rule_does(monkeypatch):
    s = run_office(monkeypatch, 6.0)           # the robots start at x = 9, 10: nothing reachable
    assert s["completed"] and s["outcome"] == "gave_up" and s["sim_time"] < 300.0
    assert s["goals_aborted"] <= 150
    v1 = run_office(monkeypatch, 6.0, **V1_PLANNER)
    assert not v1["completed"] and v1["outcome"] == "max_time"
    assert v1["goals_aborted"] >= 1000         # blacklisted for 20 s, retried, for ever


class EveryoneStopsAt(Simulator):
    """Every robot is killed at t = 10 s: nobody gains coverage any more."""

    def step(self, dt=None):
        if abs(self.time - 10.0) < 1e-6:
            for i in range(self.n_robots):
                self.kill(i)
        return super().step(dt)


def test_no_coverage_gain_ends_the_run_as_gave_up(monkeypatch):
    with_simulator(monkeypatch, EveryoneStopsAt)
    s = Episode("office", "coexplore", 3, 0, max_time=900.0, gain_timeout=60.0).run().summary()
    assert s["completed"] and s["outcome"] == "gave_up"
    assert s["end_reason"] == "no coverage gain for 60 s"
    assert 70.0 <= s["sim_time"] <= 76.0          # killed at 10 s, last gain by then
    assert s["final_coverage"] < 0.9


def test_without_the_fail_safe_it_runs_to_max_time(monkeypatch):
    with_simulator(monkeypatch, EveryoneStopsAt)
    s = Episode("office", "coexplore", 3, 0, max_time=200.0, **V1_PLANNER).run().summary()
    assert not s["completed"] and s["outcome"] == "max_time" and s["sim_time"] == 200.0
    assert s["end_reason"] == "max_time (200 s) reached"


def test_a_complete_exploration_says_so():
    s = Episode("open", "coexplore", 2, 0, max_time=600.0).run().summary()
    assert s["completed"] and s["outcome"] == "completed"
    assert s["end_reason"] == "no frontier left" and s["final_coverage"] > 0.99
    for key, value in V1_PLANNER.items():
        assert s["params"][key] != value, key     # the new behaviour is the default
