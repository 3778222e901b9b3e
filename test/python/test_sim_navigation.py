"""Navigation (the move_base stand-in) and robot motion."""
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from coexplore.sim import GoalStatus, SimParams, Simulator
from sim_fixtures import RES, disc_clear, make_world, maze_fixture, random_boxes, room


def _drive(sim, robot=0, max_steps=3000, check=None):
    for _ in range(max_steps):
        if sim.goal_status(robot) != GoalStatus.ACTIVE:
            break
        sim.step()
        if check:
            check(sim)
    return sim.goal_status(robot)


@pytest.mark.parametrize("known_map", [True, False])
def test_reaches_goals_through_the_maze(known_map):
    grid, start, goals = maze_fixture()
    world = make_world(grid, starts=[(*start, 0.0)])
    sim = Simulator(world, world.starts)
    if known_map:
        sim.team_map.preload(world.grid)
    for gx, gy in goals:
        sim.send_goal(0, gx, gy)
        assert _drive(sim) == GoalStatus.SUCCEEDED, (gx, gy, sim.pose(0))
        x, y, _ = sim.pose(0)
        assert math.hypot(x - gx, y - gy) <= sim.params.goal_tolerance + 1e-9
    # The way through the serpentine is long: far more than the straight-line distances.
    assert sim.distance(0) > 25.0


def test_aborts_an_unreachable_goal():
    grid = room(80, 120)
    grid[:, 60:62] = 100                 # a wall without a door splits the room
    world = make_world(grid, starts=[(1.0, 2.0, 0.0)])
    sim = Simulator(world, world.starts)
    sim.team_map.preload(world.grid)
    sim.send_goal(0, 5.0, 2.0)
    assert _drive(sim) == GoalStatus.ABORTED
    assert "no path" in sim.robots[0].navigator.abort_reason

    # a goal deep inside an obstacle aborts too (within goal_tolerance of it nothing is free)
    grid = room(80, 120)
    grid[20:60, 20:60] = 100
    world = make_world(grid, starts=[(0.5, 0.5, 0.0)])
    sim = Simulator(world, world.starts)
    sim.team_map.preload(world.grid)
    sim.send_goal(0, 2.0, 2.0)
    assert _drive(sim) == GoalStatus.ABORTED


def test_unreachable_through_unknown_aborts_by_lack_of_progress():
    # Unknown map: the planner tries through unknown space, finds the wall, and gives up.
    grid = room(80, 120)
    grid[:, 60:62] = 100
    world = make_world(grid, starts=[(1.0, 2.0, 0.0)])
    sim = Simulator(world, world.starts)
    sim.send_goal(0, 5.0, 2.0)
    assert _drive(sim, max_steps=5000) == GoalStatus.ABORTED


def test_goal_within_tolerance_turns_to_face_it_then_succeeds():
    world = make_world(room(60, 60), starts=[(1.5, 1.5, 0.0)])
    sim = Simulator(world, world.starts)
    sim.send_goal(0, 1.3, 1.5)            # 0.2 m behind the robot
    steps = 0
    while sim.goal_status(0) == GoalStatus.ACTIVE:
        sim.step()
        steps += 1
    assert sim.goal_status(0) == GoalStatus.SUCCEEDED
    assert abs(abs(sim.pose(0)[2]) - math.pi) <= 0.5 + 1e-9
    assert steps >= 25                    # turning pi - 0.5 rad at 1 rad/s takes > 2.6 s
    assert sim.distance(0) == 0.0


def test_speed_and_turn_limits():
    world = make_world(room(100, 100), starts=[(1.0, 1.0, 0.0)])
    sim = Simulator(world, world.starts)
    sim.send_goal(0, 4.0, 4.0)
    last = sim.pose(0)
    for _ in range(40):
        sim.step()
        now = sim.pose(0)
        assert math.hypot(now[0] - last[0], now[1] - last[1]) <= 0.45 * 0.1 + 1e-12
        turn = (now[2] - last[2] + math.pi) % (2 * math.pi) - math.pi
        assert abs(turn) <= 1.0 * 0.1 + 1e-12
        last = now


def test_cmd_vel_override_and_kill():
    world = make_world(room(100, 100), starts=[(2.0, 2.0, math.pi / 2)])
    sim = Simulator(world, world.starts)
    sim.set_cmd_vel(0, (0.3, 0.0, 0.0))   # forward in the body frame: +y in the map
    for _ in range(10):
        sim.step()
    x, y, _ = sim.pose(0)
    assert x == pytest.approx(2.0, abs=1e-9) and y == pytest.approx(2.3, abs=1e-9)
    assert sim.velocity(0)[0] == pytest.approx(0.3)
    sim.set_cmd_vel(0, None)
    sim.send_goal(0, 4.0, 2.3)
    sim.step()
    sim.kill(0)
    assert sim.goal_status(0) == GoalStatus.ABORTED and not sim.alive(0)
    pose = sim.pose(0)
    integrated = sim.robots[0].scans_integrated
    for _ in range(20):
        sim.step()
    assert sim.pose(0) == pose and sim.robots[0].scans_integrated == integrated
    sim.send_goal(0, 1.0, 1.0)
    assert sim.goal_status(0) == GoalStatus.ABORTED


def test_walls_stop_the_robot():
    world = make_world(room(60, 60), starts=[(1.0, 1.5, 0.0)])
    sim = Simulator(world, world.starts)
    sim.set_cmd_vel(0, (0.45, 0.0, 0.0))  # straight into the east wall (inner face x = 2.9)
    for _ in range(100):
        sim.step()
    x = sim.pose(0)[0]
    assert x <= 2.9 - 0.18 + 1e-9 and x > 2.9 - 0.18 - 0.05


def test_bad_starts_and_goals_raise():
    world = make_world(room(60, 60))
    with pytest.raises(ValueError, match="overlaps"):
        Simulator(world, [(0.1, 0.1, 0.0)])
    sim = Simulator(world, [(1.5, 1.5, 0.0)])
    with pytest.raises(ValueError):
        sim.send_goal(0, float("nan"), 1.0)
    with pytest.raises(ValueError, match="out of range"):
        sim.pose(3)


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 10_000), unknown_map=st.booleans())
def test_robots_never_enter_solid_ground_truth_cells(seed, unknown_map):
    rng = np.random.default_rng(seed)
    grid = random_boxes(rng, 90, 110, 14)
    world = make_world(grid)
    free = np.argwhere((grid >= 0) & (grid < 65))
    from coexplore import _core
    checker = _core.FootprintChecker(world.grid, RES)
    starts = []
    while len(starts) < 2:
        r, c = free[rng.integers(len(free))]
        x, y = (c + 0.5) * RES, (r + 0.5) * RES
        apart = all(np.hypot(x - sx, y - sy) > 0.37 for sx, sy, _ in starts)  # solid robots
        if not checker.collides(x, y, 0.18) and apart:
            starts.append((x, y, float(rng.uniform(-3, 3))))
    sim = Simulator(world, starts, SimParams(stuck_timeout=3.0))
    if not unknown_map:
        sim.team_map.preload(world.grid)
    for i in range(2):
        r, c = free[rng.integers(len(free))]
        sim.send_goal(i, (c + 0.5) * RES, (r + 0.5) * RES)

    def check(s):
        for i in range(2):
            x, y, _ = s.pose(i)
            row, col = int(y // RES), int(x // RES)
            assert 0 <= grid[row, col] < 65, "centre in a solid cell"
            assert disc_clear(grid, x, y, 0.18), "disc overlaps a solid cell"

    for _ in range(400):
        sim.step()
        check(sim)
