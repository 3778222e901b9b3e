"""Issue 16: one reachability for everyone, on the fixtures of test/data/make_footprint_fixtures.py.

The allocator's distances, the reachable-frontier filter and the goals come from the robot's
configuration space (the navigation's inscribed cells), so no frontier is offered that the
planner cannot get to, a frontier's goal is a reachable viewpoint, and every run ends by itself
(never at max_time) without an aborted or blacklisted goal, at its achievable coverage. ``V1_BEHAVIOUR`` shows what v1 did on the same worlds.
"""
from pathlib import Path

import numpy as np
import pytest

from coexplore import _core
from coexplore.frontiers import frontiers_with_distances
from coexplore.sim import Episode, load_world
from coexplore.sim.navigation import Navigator
from coexplore.sim.params import SimParams, V1_BEHAVIOUR

DATA = Path(__file__).resolve().parents[1] / "data"
RADIUS_CELLS = SimParams().robot_radius / 0.05


def world(name: str):
    return load_world(str(DATA / f"{name}.yaml"))


def run(name: str, **params):
    return Episode(world(name), "coexplore", 1, 0, max_time=900, **params).run().summary()


def detour_known_map():
    """The detour world's ground truth with the corridor's far wall known except two unknown
    openings: A right above the slit next to the start, B at the corridor's far end."""
    known = world("detour").grid.copy()
    known[76:, :] = 100
    known[76:, 18:29] = -1
    known[76:, 140:151] = -1
    return known


def test_free_space_and_footprint_distances_differ_tenfold():
    w = world("detour")
    start = [w.cell_of(*w.starts[0][:2])]
    known = detour_known_map()
    fs_v1, d_v1 = frontiers_with_distances(known, start, min_size=10)
    fs, d = frontiers_with_distances(known, start, min_size=10, footprint_radius=RADIUS_CELLS,
                                     view_distance=40)
    assert [tuple(f.target) for f in fs] == [tuple(f.goal) for f in fs_v1] == [(75, 23), (75, 145)]
    # A: 1.3 m through the 0.25 m slit in free space, 13 m around the wall for the disc.
    assert d[0, 0] >= 10 * d_v1[0, 0]
    # B: about the same either way (the footprint keeps the path off the walls).
    assert d_v1[0, 1] <= d[0, 1] <= 1.1 * d_v1[0, 1]
    # So the nearest frontier flips from A (v1) to B.
    assert np.argmin(d_v1[0]) == 0 and np.argmin(d[0]) == 1


def test_the_footprint_distance_is_the_planners_path_length():
    w = world("detour")
    start = w.cell_of(*w.starts[0][:2])
    known = detour_known_map()
    fs, d = frontiers_with_distances(known, [start], min_size=10, footprint_radius=RADIUS_CELLS,
                                     view_distance=40)
    layer = _core.InflationLayer(known.shape[0], known.shape[1], RADIUS_CELLS, RADIUS_CELLS)
    layer.rebuild(known)
    planner = _core.PathPlanner(1, 0.0, unknown_cost_factor=0)
    for f, distance in zip(fs, d[0]):
        path = planner.plan(known, layer, start[0], start[1], f.goal[0] + 0.5, f.goal[1] + 0.5, 0.1)
        assert path is not None
        steps = np.abs(np.diff(path, axis=0)).sum(axis=1)
        length = float(np.sum(np.where(steps == 2, np.sqrt(2.0), 1.0)))
        assert length == pytest.approx(distance, rel=1e-4)


def test_a_frontier_in_a_niche_narrower_than_the_robot_gets_a_viewpoint_outside():
    w = world("niche")
    known = w.grid.copy()
    known[75:, 140:145] = -1             # the niche's end is still unknown
    start = [w.cell_of(*w.starts[0][:2])]
    fs_v1, _ = frontiers_with_distances(known, start, min_size=0)
    fs, d = frontiers_with_distances(known, start, min_size=0, footprint_radius=RADIUS_CELLS,
                                     view_distance=40)
    assert len(fs_v1) == len(fs) == 1
    assert tuple(fs_v1[0].goal) == tuple(fs[0].target) and fs[0].target[0] == 74
    goal = fs[0].goal
    assert goal[0] < 60 and 140 <= goal[1] < 145       # in the room, below the niche's mouth
    assert np.isfinite(d[0, 0])
    # The planner reaches the viewpoint, not v1's goal (the frontier cell in the niche).
    layer = _core.InflationLayer(known.shape[0], known.shape[1], RADIUS_CELLS, RADIUS_CELLS + 2)
    layer.rebuild(known)
    planner = _core.PathPlanner(3, 0.0, unknown_cost_factor=0)
    tolerance = SimParams().goal_tolerance / 0.05
    assert planner.plan(known, layer, *start[0], goal[0] + 0.5, goal[1] + 0.5, tolerance) is not None
    v1 = fs_v1[0].goal
    assert planner.plan(known, layer, *start[0], v1[0] + 0.5, v1[1] + 0.5, tolerance) is None


@pytest.mark.parametrize("name, params, slack", [
    ("detour", {}, 0.0),        # everything is reachable: full coverage
    # the niche's mouth (0.25 m) is a frontier only below the default min_frontier_size (0.5 m)
    ("niche", {"min_frontier_size": 0.2}, 0.0),
    # the room behind the gap: achievable counts cells whose centre a reachable cell centre sees
    # (rays sampled every half cell), the lidar maps every cell a beam crosses, so the run may
    # see slightly more (or the few cells of a line no beam falls on, less); the end pass's
    # viewpoints out to end_view_distance look through the gap from farther poses too, and see
    # 2.3 % more than the achievable's fan of 720 rays per boundary cell counts, 16 s later
    # (with end_view_distance 0: 1.002, 34 s)
    ("gap_room", {}, 0.03),
])
def test_runs_end_by_themselves_at_their_achievable_coverage(name, params, slack, monkeypatch):
    reasons = []
    abort = Navigator.abort

    def recording_abort(self, reason):
        reasons.append(reason)
        return abort(self, reason)

    monkeypatch.setattr(Navigator, "abort", recording_abort)
    s = run(name, **params)
    assert s["completed"] and s["t_complete"] < 900          # ended by itself
    assert s["outcome"] == "completed" and s["goals_blacklisted"] == 0, s["end_reason"]
    # never a goal the planner cannot reach (v1's failure)
    assert not reasons, reasons
    ratio = s["final_coverage"] / s["achievable_coverage"]
    assert 1.0 - slack - 1e-9 <= ratio <= 1.0 + slack + 1e-9


def test_a_niche_narrower_than_min_frontier_size_is_seen_at_the_end():
    """With the default min_frontier_size (0.5 m) the 0.25 m niche never is a frontier of that
    size: without the end rule (end_unknown_area inf, the engine before issue 25's fix) the run
    completes below its achievable coverage (a limit of the frontier filter, not of reach). With
    it (default) the niche's mouth, a small frontier with the niche's open unknown behind it, is
    looked into before the run is done."""
    old = run("niche", end_unknown_area=float("inf"))
    assert old["outcome"] == "completed" and old["achievable_coverage"] == pytest.approx(1.0)
    assert 0.97 < old["final_coverage"] < 0.99
    s = run("niche")
    assert s["outcome"] == "completed" and s["final_coverage"] > 0.999
    assert s["t_complete"] > old["t_complete"] and s["goals_aborted"] == 0


@pytest.mark.parametrize("enter, status", [(True, "SUCCEEDED"), (False, "ABORTED")])
def test_a_goal_in_the_robots_own_cell_is_reached_not_aborted(enter, status):
    """niche's start (0.6, 0.6) lies on a cell corner: the centre of the robot's cell is within
    the 0.3 m goal tolerance of (0.425, 0.325), the robot itself is not. v1's navigation
    (enter_goal_cell false) planned a path of its own position only and stood still until
    stuck_timeout aborted the goal (in a run: three times, then the run gave up at the start)."""
    from coexplore.sim.simulator import Simulator
    sim = Simulator(world("niche"), [(0.6, 0.6, 0.0)], SimParams(enter_goal_cell=enter),
                    noise_seed=0)
    sim.step()
    sim.send_goal(0, 0.425, 0.325, 0.0)
    for _ in range(100):    # 10 s, twice stuck_timeout
        sim.step()
    assert sim.goal_status(0).value == status


def test_v1_sends_the_robot_to_frontiers_behind_the_gap():
    s = run("gap_room", **V1_BEHAVIOUR)
    assert s["goals_aborted"] > 0 and s["frontiers_left"] > 0


def test_achievable_coverage_of_the_fixtures():
    assert run("detour")["achievable_coverage"] == pytest.approx(1.0)
    s = run("gap_room")
    # the right room's area hidden behind the gap's edges cannot be seen from the left room
    assert 0.85 < s["achievable_coverage"] < 0.99
