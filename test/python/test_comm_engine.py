"""Limited communication in the engine (issue 24): knowledge per robot and at the base station,
the planner at the base station, robot failures, the metrics, and identity with today's runs
when every pair of nodes is linked."""
import math

import numpy as np
import pytest

from coexplore.allocation import get_strategy
from coexplore.sim import Episode, SimParams, load_world
from coexplore.sim.knowledge import MAP_HEADER_BYTES, REPORT_BYTES, TeamKnowledge
from coexplore.sim.simulator import Simulator

TIMING_KEYS = ("wall_time", "cycle_ms_p50", "cycle_ms_p95")
COMM_METRICS = ("comm_fraction", "bytes_exchanged", "overlap", "knowledge_coverage",
                "base_coverage_final", "t_base_90", "t_base_99", "base_coverage_series",
                "robots_failed")


def _run(world, strategy, robots, seed, **params):
    summary = Episode(world, strategy, robots, seed, **params).run().summary()
    for key in TIMING_KEYS:
        summary.pop(key)
    return summary


def _behaviour(summary):
    """What the run did (everything but the parameters and the communication measures)."""
    return {k: v for k, v in summary.items() if k not in COMM_METRICS + ("params",)}


# -- identity with today's team ---------------------------------------------------------------------
@pytest.mark.parametrize("world, strategy, robots, seed, extra", [
    ("office", "coexplore", 3, 0, {}),
    ("maze", "nearest", 2, 1, {"fidelity": "ideal"}),
    ("open", "minpos", 4, 2, {"start_jitter": 0.3, "range_noise": 0.01}),
])
def test_every_pair_linked_through_the_exchange_gives_todays_run(world, strategy, robots, seed,
                                                                  extra, monkeypatch):
    """comm_range inf (today) against a finite range that links everyone, with the base
    station's knowledge map built from the exchanged snapshots (never the team map itself): the
    exchange reproduces the team map cell for cell, so the runs are the same bit for bit."""
    today = _run(world, strategy, robots, seed, **extra)
    monkeypatch.setattr(TeamKnowledge, "holds_current", lambda self, node: False)
    exchanged = _run(world, strategy, robots, seed, comm_range=1e4, **extra)
    assert _behaviour(exchanged) == _behaviour(today)
    assert exchanged["base_coverage_final"] == today["base_coverage_final"]
    assert exchanged["comm_fraction"] == today["comm_fraction"] == 1.0
    assert exchanged["knowledge_coverage"] == today["knowledge_coverage"]
    assert math.isinf(today["params"]["comm_range"]) and exchanged["params"]["comm_range"] == 1e4


@pytest.mark.parametrize("world, strategy, robots, seed, extra", [
    ("office", "coexplore", 3, 0, {}),
    ("maze", "co122", 2, 1, {"fidelity": "ideal", "robot_failures": "1@40"}),
    ("open", "nearest", 4, 2, {"start_jitter": 0.3, "range_noise": 0.01}),
])
def test_decentralised_with_every_pair_linked_is_the_centralised_run(world, strategy, robots,
                                                                     seed, extra):
    """One group that never changes keeps one planner: the run is the centralised one (and so
    today's), also when a robot dies (the group shrinks, its planner stays)."""
    central = _run(world, strategy, robots, seed, **extra)
    group = _run(world, strategy, robots, seed, coordination="decentralised", **extra)
    assert group["params"].pop("coordination") == "decentralised"
    central["params"].pop("coordination")
    assert group == central


def test_with_every_pair_linked_the_base_station_knows_what_the_team_knows():
    s = _run("office", "coexplore", 3, 0)
    assert s["t_base_90"] is not None and s["t_90"] <= s["t_base_90"] <= s["t_90"] + 2.0
    assert s["base_coverage_final"] == pytest.approx(s["final_coverage"], abs=1e-12)
    assert s["knowledge_coverage"] == [s["base_coverage_final"]] * 3
    assert 0 < s["overlap"] < 1 and s["bytes_exchanged"] > 0 and s["robots_failed"] == []
    t = [row[0] for row in s["base_coverage_series"]]
    assert t == sorted(t) and len(t) >= s["sim_time"] // 5


# -- limited range ------------------------------------------------------------------------------------
def test_a_short_range_leaves_the_base_station_knowing_less_than_the_team():
    full = _run("office", "coexplore", 3, 0)
    short = _run("office", "coexplore", 3, 0, comm_range=6.0)
    assert short["comm_fraction"] < 1.0
    assert short["base_coverage_final"] < short["final_coverage"]
    assert min(short["knowledge_coverage"]) <= short["final_coverage"] + 1e-12
    assert short["bytes_exchanged"] < full["bytes_exchanged"]
    assert short["t_base_99"] is None or short["t_base_99"] > full["t_base_99"]


def test_a_base_station_out_of_every_robots_range_assigns_nothing():
    s = _run("office", "coexplore", 2, 0, comm_range=0.5, comm_base="1.0,1.0", max_time=60.0)
    assert s["goals_sent"] == 0 and s["base_coverage_final"] == 0.0 and s["t_base_90"] is None
    assert s["distance_total"] == 0.0   # nobody was told to go anywhere


def test_line_of_sight_links_fewer_pairs_than_the_disc():
    disc = _run("office", "coexplore", 3, 0, comm_range=8.0, max_time=200.0)
    sight = _run("office", "coexplore", 3, 0, comm_range=8.0, comm_model="line_of_sight",
                 max_time=200.0)
    assert sight["comm_fraction"] < disc["comm_fraction"]


def test_limited_communication_needs_robot_maps():
    with pytest.raises(ValueError, match="comm_range < inf needs map_mode per_robot"):
        Episode("office", "coexplore", 2, 0, comm_range=5.0, map_mode="shared")


def test_a_base_station_in_a_wall_is_refused():
    with pytest.raises(ValueError, match="comm_base"):
        Episode("office", "coexplore", 2, 0, comm_base="-100,-100")


def test_decentralised_groups_plan_out_of_the_base_stations_reach():
    """With a short range the centralised team stalls once its robots leave the base station's
    reach; groups planning on their own knowledge explore on and bring it back."""
    central = _run("office", "coexplore", 3, 0, comm_range=8.0)
    groups = _run("office", "coexplore", 3, 0, comm_range=8.0, coordination="decentralised")
    assert central["final_coverage"] < 0.9 <= groups["final_coverage"]
    assert groups["completed"] and groups["outcome"] == "completed"
    assert groups["comm_fraction"] < 1.0
    assert min(groups["knowledge_coverage"]) >= 0.99   # every group's knowledge is complete


def test_limited_runs_are_deterministic_under_both_coordinations():
    for coordination in ("centralised", "decentralised"):
        params = dict(comm_range=7.0, comm_model="line_of_sight", coordination=coordination,
                      start_jitter=0.3, range_noise=0.01, max_time=300.0)
        assert _run("office", "greedy", 3, 5, **params) == _run("office", "greedy", 3, 5, **params)


def test_decentralised_any_robot_can_die_and_the_others_finish():
    # fidelity ideal: under stage a dead robot is an obstacle, and robot 2 dying at 30 s stands
    # in a 0.9 m door of the office that no survivor can pass (a body, not the coordination)
    for robot in range(3):
        s = _run("office", "coexplore", 3, 0, comm_range=8.0, coordination="decentralised",
                 robot_failures=f"{robot}@30", fidelity="ideal")
        assert s["robots_failed"] == [robot] and s["outcome"] == "completed", robot
        alive = [c for i, c in enumerate(s["knowledge_coverage"]) if i != robot]
        assert min(alive) >= 0.999 and s["final_coverage"] >= 0.999, robot


def test_decentralised_without_the_relay_every_robot_plans_alone_and_the_team_finishes():
    sim, k = _line_sim(SimParams(comm_range=4.5, comm_relay=False, coordination="decentralised"))
    k.exchange(0.0, [None] * 3)
    assert k.groups == [(0,), (1,), (2,)]   # 0-1 and 1-2 are linked, yet nobody shares inputs
    s = _run("office", "coexplore", 3, 0, comm_range=8.0, coordination="decentralised",
             comm_relay=False, fidelity="ideal")
    assert s["outcome"] == "completed" and min(s["knowledge_coverage"]) >= 0.999
    linked = _run("office", "coexplore", 3, 0, comm_range=8.0, coordination="decentralised",
                  fidelity="ideal")
    assert s["goals_sent"] != linked["goals_sent"]   # it is another coordination


def test_decentralised_the_base_station_is_no_single_point_of_failure():
    s = _run("office", "coexplore", 3, 0, comm_range=8.0, coordination="decentralised",
             comm_base_failure=20.0)
    assert s["outcome"] == "completed" and s["final_coverage"] >= 0.99
    assert min(s["knowledge_coverage"]) >= 0.99
    after = [c for t, c in s["base_coverage_series"] if t >= 20.0]
    assert s["base_coverage_final"] < 0.6 and len(set(after)) == 1   # it stopped listening
    assert s["t_base_99"] is None


def test_centralised_the_base_station_is_the_single_point_of_failure():
    s = _run("office", "coexplore", 3, 0, comm_base_failure=20.0, max_time=300.0)
    alive = _run("office", "coexplore", 3, 0, max_time=300.0)   # every pair linked
    assert alive["outcome"] == "completed" and alive["final_coverage"] >= 0.99
    assert s["outcome"] == "max_time" and s["final_coverage"] < 0.7
    assert s["goals_sent"] < alive["goals_sent"]


def test_a_bad_base_station_failure_or_return_flag_is_refused():
    for value in (-1.0, math.nan, "soon"):
        with pytest.raises(ValueError, match="parameter comm_base_failure"):
            SimParams(comm_base_failure=value)
    with pytest.raises(ValueError, match="parameter comm_return must be true or false"):
        SimParams(comm_return="yes")


# -- returning to report (comm_return) ---------------------------------------------------------------
def test_returning_to_report_completes_what_the_centralised_base_station_never_learns():
    plain = _run("office", "coexplore", 3, 0, comm_range=5.0, start_jitter=0.3)
    back = _run("office", "coexplore", 3, 0, comm_range=5.0, start_jitter=0.3, comm_return=True)
    assert plain["t_base_99"] is None and plain["base_coverage_final"] < 0.5
    assert back["outcome"] == "completed" and back["t_base_99"] is not None
    assert back["base_coverage_final"] >= 0.99


def test_returning_at_infinite_range_changes_nothing():
    for coordination in ("centralised", "decentralised"):
        a = _run("maze", "nearest", 2, 1, coordination=coordination, fidelity="ideal")
        b = _run("maze", "nearest", 2, 1, coordination=coordination, fidelity="ideal",
                 comm_return=True)
        assert _behaviour(a) == _behaviour(b)


def test_a_robot_sent_back_keeps_its_finished_goal_for_the_planner_that_hears_it_next():
    from coexplore.sim.allocator import TeamAllocator
    from coexplore.sim.navigation import GoalStatus
    from coexplore.allocation import GoalOutcome
    params = SimParams(comm_range=4.5)
    sim, k = _line_sim(params)
    allocator = TeamAllocator(get_strategy("nearest"), 3, 0, params)
    port = allocator.port
    port.sim, port.knowledge = sim, k
    x, y = sim.pose(0)[:2]
    port.send_goal(0, 7, x + 0.05, y, 0.0)   # the planner's goal 7, reached at once
    sim.step(1.0)
    assert sim.goal_status(0) == GoalStatus.SUCCEEDED
    allocator.take_over(sim, 0)
    sim.send_goal(0, x + 3.0, y)             # comm_return drives it elsewhere
    sim.step(0.5)
    assert sim.goal_status(0) == GoalStatus.ACTIVE
    events = list(port.goal_events())
    assert [(e.robot, e.goal_id, e.outcome) for e in events] == [(0, 7, GoalOutcome.SUCCEEDED)]
    assert list(port.goal_events()) == []    # reported once


# -- the exchange, step by step ---------------------------------------------------------------------
def _line_sim(params):
    """Three robots on a line in the open world, 4 m apart."""
    world = load_world("open")
    x0, y0 = 3.0 + world.origin[0], 3.0 + world.origin[1]
    starts = [(x0, y0, 0.0), (x0 + 4.0, y0, 0.0), (x0 + 8.0, y0, 0.0)]
    sim = Simulator(world, starts, params)
    base = sim.frame.to_grid(x0 - 1.0, y0)
    return sim, TeamKnowledge(sim, params, base)


def test_with_relay_a_chain_reaches_the_base_station_at_once():
    sim, k = _line_sim(SimParams(comm_range=4.5, comm_relay=True))
    contact = k.exchange(0.0, [None] * 3)
    assert contact.tolist() == [True, True, True]
    assert all(k.last_heard(k.base, j).stamp == 0.0 for j in range(3))
    assert k.holds_current(k.base)


def test_without_relay_news_travels_one_hop_per_tick():
    sim, k = _line_sim(SimParams(comm_range=4.5, comm_relay=False))
    contact = k.exchange(0.0, [None, None, (9.0, 9.0)])
    assert contact.tolist() == [True, False, False]
    assert k.last_heard(k.base, 1) is None and k.last_heard(1, 2).goal == (9.0, 9.0)
    k.exchange(2.0, [None] * 3)   # the base hears robot 0, which heard robot 1 at 0 s
    assert k.last_heard(k.base, 1).stamp == 0.0 and k.last_heard(k.base, 2) is None
    k.exchange(4.0, [None] * 3)
    assert k.last_heard(k.base, 1).stamp == 2.0 and k.last_heard(k.base, 2).stamp == 0.0
    assert k.last_heard(k.base, 2).goal == (9.0, 9.0)   # robot 2's goal, 4 s old, two hops


def test_a_teammate_out_of_contact_is_known_by_its_last_report():
    sim, k = _line_sim(SimParams(comm_range=4.5))
    k.exchange(0.0, [None] * 3)
    before = k.last_heard(0, 2)
    sim.robots[2].x += 20.0   # out of everybody's range
    k.exchange(2.0, [None] * 3)
    assert k.last_heard(0, 2) is before and before.stamp == 0.0   # 2 s old now
    assert k.last_heard(2, 2).stamp == 2.0
    assert not k.contact[2] and k.contact[0] and k.contact[1]


def test_knowledge_map_is_the_max_of_the_held_maps_and_the_team_map_when_all_are_current():
    for fidelity in ("ideal", "stage"):
        sim, k = _line_sim(SimParams(fidelity=fidelity, comm_range=4.5))
        k.exchange(0.0, [None] * 3)
        assert k.knowledge_map(k.base) is sim.merged_map
        assert np.array_equal(k.merge_held(k.base), sim.merged_map)
        sim.robots[2].x += 20.0
        for _ in range(30):
            sim.step()
        k.exchange(3.0, [None] * 3)
        held = k.knowledge_map(k.base)
        expected = np.maximum(sim.robot_map(0), sim.robot_map(1))
        expected = np.maximum(expected, k.last_heard(k.base, 2).snapshot)
        assert np.array_equal(held, expected)


def _robot_2_maps_the_far_side_out_of_contact(sim, k):
    """Robot 2 goes out of everybody's range and maps (ground truth) the area right of x0 + 20 m (beyond every scan robot 0 holds),
    which then only it knows; returns a free map-frame point there."""
    k.exchange(0.0, [None] * 3)
    sim.robots[2].x += 20.0
    world = sim.world
    known = np.where(world.grid >= 65, 100, 0).astype(np.int8)
    right = int((sim.robots[0].x + 9.0) / world.resolution)
    known[:, :right] = -1
    team = sim.team_map
    np.maximum(team.robot_map(2), known, out=team.robot_maps[2])
    np.maximum(team.merged, team.robot_maps[2], out=team.merged)
    team.inflation.rebuild(team.merged)
    team.robot_versions[2] += 1
    k.exchange(2.0, [None] * 3)
    row, col = sim.robot_cell(0)
    free = np.flatnonzero(known[row, right + 100:] == 0)
    gx, gy = (right + 100 + free[0] + 0.5) * world.resolution, sim.robots[0].y
    return sim.frame.to_map(gx, gy)


def test_a_robot_navigates_on_its_own_knowledge_not_on_the_team_map():
    for fidelity in ("ideal", "stage"):
        sim, k = _line_sim(SimParams(fidelity=fidelity, comm_range=4.5, lidar_range_max=4.5,
                                      unknown_cost_factor=0))
        goal = _robot_2_maps_the_far_side_out_of_contact(sim, k)
        maps = k.navigation_maps()
        assert maps[2] is None   # robot 2 holds every current map: the team map
        assert maps[0].merged is maps[1].merged is k.knowledge_map(0)   # one map per group
        expected = np.maximum(np.maximum(sim.robot_map(0), sim.robot_map(1)),
                              k.last_heard(0, 2).snapshot)   # robot 2 as it was at 0 s
        assert np.array_equal(maps[0].merged, expected)
        assert not np.array_equal(maps[0].merged, sim.merged_map)
        assert np.array_equal(maps[0].inflation.levels,
                              _inflation_levels(sim, maps[0].merged))
        # the far side is known to the team (robot 2), not to robot 0: no way there
        sim.navigation_maps = maps
        sim.send_goal(0, *goal)
        sim.step(3.0)
        assert sim.goal_status(0).name in ("ABORTED", "ACTIVE")
        assert sim.robots[0].navigator.path is None, fidelity
        # on the team map (as before issue 24) it would drive there
        sim2, k2 = _line_sim(SimParams(fidelity=fidelity, comm_range=4.5, lidar_range_max=4.5,
                                      unknown_cost_factor=0))
        goal = _robot_2_maps_the_far_side_out_of_contact(sim2, k2)
        sim2.send_goal(0, *goal)
        sim2.step(3.0)
        assert sim2.goal_status(0).name == "ACTIVE" and sim2.robots[0].navigator.path is not None


def test_the_engine_gives_robots_out_of_contact_their_own_knowledge_to_navigate_on(monkeypatch):
    from coexplore.sim.knowledge import NavigationMap
    from coexplore.sim.navigation import Navigator
    planned_on = []
    original = Navigator._plan

    def recording(self, x, y, now, team_map, *args, **kwargs):
        planned_on.append(type(team_map))
        return original(self, x, y, now, team_map, *args, **kwargs)

    monkeypatch.setattr(Navigator, "_plan", recording)
    for comm_range in (math.inf, 6.0):
        planned_on.clear()
        _run("office", "nearest", 3, 0, comm_range=comm_range, max_time=120.0)
        own = planned_on.count(NavigationMap)
        assert own == 0 if math.isinf(comm_range) else 0 < own < len(planned_on), comm_range


def _inflation_levels(sim, grid):
    from coexplore import _core
    p, res = sim.params, sim.frame.resolution
    layer = _core.InflationLayer(grid.shape[0], grid.shape[1], p.robot_radius / res,
                                 p.inflation_radius / res)
    layer.rebuild(grid)
    return layer.levels


def test_with_every_pair_linked_every_robot_navigates_on_the_team_map():
    sim, k = _line_sim(SimParams(comm_range=math.inf))
    for t in (0.0, 2.0):
        k.exchange(t, [None] * 3)
        assert k.navigation_maps() == [None] * 3
        sim.step(2.0)


def test_bytes_count_reports_and_changed_maps():
    sim, k = _line_sim(SimParams(comm_range=4.5))
    k.exchange(0.0, [None] * 3)
    map_bytes = sim.team_map.shape[0] * sim.team_map.shape[1] + MAP_HEADER_BYTES
    # every node but the robot itself receives each robot's first report, with its map
    assert k.bytes_exchanged == 3 * 3 * (REPORT_BYTES + map_bytes)
    k.exchange(2.0, [None] * 3)   # nothing moved: new reports, the same maps
    assert k.bytes_exchanged == 3 * 3 * (REPORT_BYTES + map_bytes) + 3 * 3 * REPORT_BYTES


# -- robot failures -----------------------------------------------------------------------------------
def test_a_robot_that_dies_leaves_the_others_to_finish():
    s = _run("office", "coexplore", 3, 0, robot_failures="1@20")
    assert s["robots_failed"] == [1] and s["completed"] and s["final_coverage"] >= 0.99
    alone = _run("office", "coexplore", 3, 0)
    assert s["distance_per_robot"][1] < alone["distance_per_robot"][1]


def test_a_failure_of_a_robot_that_does_not_exist_is_refused():
    with pytest.raises(ValueError, match="robot_failures: robot 3 does not exist"):
        Episode("office", "coexplore", 3, 0, robot_failures="3@10")


def test_a_cancel_for_a_robot_out_of_contact_reaches_neither_it_nor_its_awaited_outcome():
    """A group that ends its exploration cancels every goal it knows of; a robot of another
    group is not told, and its own planner still awaits its goal's outcome."""
    from coexplore.sim.allocator import SimulatorPort

    class Sim:
        cancelled = []

        def cancel_goal(self, robot):
            self.cancelled.append(robot)

    sent = {0: 3, 1: 5}
    port = SimulatorPort(sent)
    port.sim, port.members = Sim(), frozenset({0})
    port.cancel_goal(1)
    port.cancel_goal(0)
    assert Sim.cancelled == [0] and sent == {1: 5}


def test_the_communication_measures_reach_the_store_and_the_report_metrics(tmp_path):
    from coexplore.evaluation.metrics import get_metric
    from coexplore.evaluation.records import split_result
    from coexplore.evaluation.store import ResultStore
    from coexplore.evaluation.sweep import RunSpec
    params = {"comm_range": 6.0, "max_time": 120.0}
    result = Episode("office", "coexplore", 3, 0, **params).run()
    summary, samples = split_result(result)
    run = RunSpec(world="office", world_ref="office", strategy="coexplore",
                  strategy_spec="coexplore", n_robots=3, seed=0, params=params, sweep="c")
    with ResultStore(tmp_path / "c.sqlite") as store:
        store.record(run, summary, samples)
        (row,) = store.runs()
    expected = result.summary()
    for key in ("comm_fraction", "bytes_exchanged", "overlap", "base_coverage_final",
                "t_base_90", "t_base_99"):
        assert row[key] == expected[key], key
        value = get_metric(key)(row, [])
        assert value == (None if expected[key] is None else float(expected[key])), key
    assert row["knowledge_coverage"] == expected["knowledge_coverage"]
    assert row["summary"]["base_coverage_series"] == expected["base_coverage_series"]
    assert row["params"]["comm_range"] == 6.0
