"""Navigation avoids teammates under fidelity=stage (issue 10, item 5): a dynamic obstacle layer of
perceived teammates, detours, waiting, and the yield rule (coexplore.sim.traffic) so that robots
meeting in corridors, doorways and junctions never deadlock. Every scenario checks the no-overlap
invariant (no two discs overlap, no disc overlaps a wall) after every step."""
import math

import numpy as np
import pytest

from coexplore.sim import GoalStatus, SimParams, Simulator
from coexplore.sim.traffic import Traffic

from sim_fixtures import RES, disc_clear, make_world, room

RADIUS = SimParams().robot_radius
#: Few beams: these tests are about navigation, not the lidar, and must stay fast.
FAST = dict(lidar_beams=61)


def _params(fidelity="stage", **more):
    return SimParams.from_overrides({**FAST, "fidelity": fidelity, **more})


def corridor_world(length=8.0, width=1.0):
    """A closed corridor ``width`` m wide (free inner width) and ``length`` m long."""
    return room(int(round(width / RES)) + 4, int(round(length / RES)) + 4)


def junction_world(arm=3.0, width=1.0):
    """A plus-shaped junction of two 1 m corridors; returns (grid, centre coordinate in m)."""
    half, a = int(round(width / RES / 2)), int(round(arm / RES))
    n = 2 * a + 2 * half + 4
    g = np.full((n, n), 100, dtype=np.int8)
    c = n // 2
    g[c - half:c + half, 2:n - 2] = 0
    g[2:n - 2, c - half:c + half] = 0
    return g, c * RES


def doorway_world(door=0.8):
    """Two 4 x 4 m rooms side by side, joined by a ``door`` m wide doorway at y = 2 m."""
    g = room(80, 160)
    g[:, 79:81] = 100
    h = int(round(door / RES / 2))
    g[40 - h:40 + h, 79:81] = 0
    return g


def linked_rooms_world():
    """Two 3 x 3 m rooms joined by a 3 m corridor only 0.6 m wide (one robot at a time)."""
    g = np.full((64, 184), 100, dtype=np.int8)
    g[2:62, 2:62] = 0
    g[2:62, 122:182] = 0
    g[26:38, 62:122] = 0
    return g


class Run:
    """A simulator on ``grid`` stepped with the no-overlap invariant checked after every step."""

    def __init__(self, grid, starts, params=None, known_map=True, exact_walls=True):
        self.grid = grid
        #: Walls checked with the reference disc_clear (slow) or the C++ FootprintChecker.
        self.exact_walls = exact_walls
        world = make_world(grid, starts=starts)
        self.sim = Simulator(world, world.starts, params or _params())
        if known_map:
            self.sim.team_map.preload(world.grid)
        self.min_distance = math.inf

    def check(self):
        pts = [(r.x, r.y) for r in self.sim.robots]
        for i, (x, y) in enumerate(pts):
            clear = disc_clear(self.grid, x, y, RADIUS) if self.exact_walls \
                else not self.sim.footprint.collides(x, y, RADIUS)
            assert clear, f"robot {i} overlaps a wall at ({x}, {y})"
            for j in range(i):
                d = math.hypot(x - pts[j][0], y - pts[j][1])
                self.min_distance = min(self.min_distance, d)
                if self.sim.params.fidelity == "stage":
                    assert d >= 2 * RADIUS - 1e-9, f"robots {i} and {j} overlap ({d:.4f} m)"

    def until_done(self, max_time):
        """Step until no goal is active and nobody yields, or ``max_time``; returns the time."""
        sim = self.sim
        while sim.time < max_time - 1e-9:
            sim.step()
            self.check()
            if not any(r.navigator.active or r.navigator.yield_to is not None for r in sim.robots):
                break
        return sim.time

    def status(self):
        return [self.sim.goal_status(i) for i in range(self.sim.n_robots)]


@pytest.mark.parametrize("known_map", [True, False])
@pytest.mark.parametrize("flip", [False, True])
def test_corridor_swap(known_map, flip):
    """Two robots exchange the ends of a 1 m corridor: one steps aside to the wall (the corridor is
    too narrow for two robots on its centre line but wide enough side by side), both arrive."""
    y = 0.1 + 0.5
    west, east = (0.7, y, 0.0), (7.5, y, math.pi)
    starts = [east, west] if flip else [west, east]
    run = Run(corridor_world(), starts, known_map=known_map)
    for i in range(2):
        other = starts[1 - i]
        run.sim.send_goal(i, other[0], other[1])
    t = run.until_done(60.0)
    assert run.status() == [GoalStatus.SUCCEEDED] * 2, (t, [r.navigator.abort_reason
                                                            for r in run.sim.robots])
    assert t < 35.0                           # 6.8 m at 0.45 m/s is 15 s; a swap costs a few more
    # The lower-ranked robot gave way; the other never had to.
    assert run.sim.robots[1].navigator.yields >= 1
    assert run.sim.robots[0].navigator.yields == 0
    for i in range(2):
        x, yy, _ = run.sim.pose(i)
        assert math.hypot(x - starts[1 - i][0], yy - starts[1 - i][1]) <= 0.3 + 1e-9


def test_corridor_swap_under_ideal_passes_through():
    """Reference: with v1's ghosts the same swap runs straight through (so the test above means
    something): the discs overlap on the way and nobody yields."""
    y = 0.6
    run = Run(corridor_world(), [(0.7, y, 0.0), (7.5, y, math.pi)], params=_params("ideal"))
    run.sim.send_goal(0, 7.5, y)
    run.sim.send_goal(1, 0.7, y)
    run.until_done(60.0)
    assert run.status() == [GoalStatus.SUCCEEDED] * 2
    assert run.min_distance < 0.05
    assert run.sim.traffic is None
    assert all(r.navigator.yields == 0 and r.navigator.teammate_replans == 0
               for r in run.sim.robots)


def test_narrow_corridor_swap_backs_off():
    """A corridor only 0.6 m wide: no side-stepping; the lower-ranked robot backs out of it into
    its room, lets the other pass, then both arrive."""
    run = Run(linked_rooms_world(), [(1.5, 1.6, 0.0), (7.7, 1.6, math.pi)])
    run.sim.send_goal(0, 7.7, 1.6)
    run.sim.send_goal(1, 1.5, 1.6)
    t = run.until_done(90.0)
    assert run.status() == [GoalStatus.SUCCEEDED] * 2, t
    assert run.sim.robots[1].navigator.yields >= 1


@pytest.mark.parametrize("parked", [0, 1])
def test_doorway_parked_idle_robot_makes_way(parked):
    """A live robot without a goal parked in a doorway ranks below any robot with a goal, whatever
    the indices: it steps out of the doorway (off the other's path) and the other gets through."""
    mover = 1 - parked
    starts = [None, None]
    starts[parked] = (4.0, 2.0, 0.0)             # in the doorway
    starts[mover] = (1.5, 2.0, 0.0)
    run = Run(doorway_world(), starts)
    run.sim.send_goal(mover, 6.5, 2.0)
    run.until_done(40.0)
    assert run.sim.goal_status(mover) == GoalStatus.SUCCEEDED
    assert run.sim.goal_status(parked) == GoalStatus.IDLE
    assert run.sim.robots[parked].navigator.yields == 1
    x, y, _ = run.sim.pose(parked)
    assert abs(x - 4.0) > RADIUS or abs(y - 2.0) > 0.4      # no longer in the doorway


def test_doorway_dead_robot_gives_up_cleanly():
    """A dead robot in the doorway cannot yield: the other waits before it (never touching it)
    and its goal is ABORTED after stuck_timeout, naming the blocker; nothing waits for ever."""
    run = Run(doorway_world(), [(1.5, 2.0, 0.0), (4.0, 2.0, 0.0)])
    run.sim.kill(1)
    run.sim.send_goal(0, 6.5, 2.0)
    t = run.until_done(60.0)
    nav = run.sim.robots[0].navigator
    assert run.sim.goal_status(0) == GoalStatus.ABORTED
    assert "blocked by robot_1" in nav.abort_reason
    # 2.5 m to the doorway at 0.45 m/s, then stuck_timeout (5 s) of waiting.
    assert t <= 2.5 / 0.45 + run.sim.params.stuck_timeout + 2.0
    assert run.min_distance > 2 * RADIUS + 0.1                # it waited short of the dead robot
    assert run.sim.pose(1)[:2] == pytest.approx((4.0, 2.0))


def test_junction_four_robots_cross():
    """Four robots at the ends of a plus-shaped junction of 1 m corridors drive to the opposite
    ends: they meet in the middle, give way by rank, and all arrive."""
    grid, c = junction_world()
    ends = [(0.5, c, 0.0), (2 * c - 0.5, c, math.pi), (c, 0.5, math.pi / 2),
            (c, 2 * c - 0.5, -math.pi / 2)]
    opposite = [1, 0, 3, 2]
    run = Run(grid, ends)
    for i, j in enumerate(opposite):
        run.sim.send_goal(i, ends[j][0], ends[j][1])
    t = run.until_done(90.0)
    assert run.status() == [GoalStatus.SUCCEEDED] * 4, (t, [r.navigator.abort_reason
                                                            for r in run.sim.robots])
    assert sum(r.navigator.yields for r in run.sim.robots) >= 1
    assert run.sim.robots[0].navigator.yields == 0            # the highest rank never yields


@pytest.mark.parametrize("known_map", [True, False])
def test_meetings_with_robots_in_each_others_maps(known_map):
    """Without the robot filter (filter_teammates false) teammates get into the (log-odds) maps:
    planning masks them out where they stand and the maps clear where they stood, so the corridor
    swap and (on a mapped junction) the crossing still end with everybody at its goal. (On an
    unmapped junction a robot's first scan maps the robot opposite on its own goal, that robot then
    stands between them and hides the mark, and the goal is ABORTED after stuck_timeout: what the
    filter is for, see test_unmapped_junction_four_robots_cross_with_the_robot_filter.)"""
    y = 0.6
    params = _params(filter_teammates=False)
    run = Run(corridor_world(), [(0.7, y, 0.0), (7.5, y, math.pi)], params, known_map=known_map)
    run.sim.send_goal(0, 7.5, y)
    run.sim.send_goal(1, 0.7, y)
    run.until_done(60.0)
    assert run.status() == [GoalStatus.SUCCEEDED] * 2
    if not known_map:
        return
    grid, c = junction_world()
    ends = [(0.5, c, 0.0), (2 * c - 0.5, c, math.pi), (c, 0.5, math.pi / 2),
            (c, 2 * c - 0.5, -math.pi / 2)]
    run = Run(grid, ends, params, known_map=known_map)
    for i, j in enumerate([1, 0, 3, 2]):
        run.sim.send_goal(i, ends[j][0], ends[j][1])
    run.until_done(90.0)
    assert run.status() == [GoalStatus.SUCCEEDED] * 4
    # The teammates were mapped on the way (the test means something) ...
    assert any(r.navigator.teammate_replans for r in run.sim.robots)


@pytest.mark.parametrize("filter_teammates", [False, True])
def test_unmapped_junction_four_robots_cross_with_the_robot_filter(filter_teammates):
    """The crossing on an unmapped junction: with teammates mapped, each robot's first scan maps
    the robot opposite on its own goal and the marks, hidden by the robots in between, stay: the
    goals are ABORTED. With the robot filter nobody is ever mapped and all four arrive."""
    grid, c = junction_world()
    ends = [(0.5, c, 0.0), (2 * c - 0.5, c, math.pi), (c, 0.5, math.pi / 2),
            (c, 2 * c - 0.5, -math.pi / 2)]
    run = Run(grid, ends, _params(filter_teammates=filter_teammates), known_map=False)
    for i, j in enumerate([1, 0, 3, 2]):
        run.sim.send_goal(i, ends[j][0], ends[j][1])
    t = run.until_done(90.0)
    reasons = [r.navigator.abort_reason for r in run.sim.robots]
    if filter_teammates:
        assert run.status() == [GoalStatus.SUCCEEDED] * 4, (t, reasons)
        assert any(r.navigator.teammate_replans for r in run.sim.robots)   # they did meet
    else:
        assert GoalStatus.ABORTED in run.status(), (t, reasons)


def test_detour_around_a_teammate_in_open_space_and_cleared_when_it_leaves():
    """In a room, a robot standing on the straight line is driven round, not waited for; once it
    has gone, the next plan runs straight through where it stood (nothing was left in the map)."""
    run = Run(room(80, 120), [(1.0, 2.0, 0.0), (3.0, 2.0, 0.0)])
    sim = run.sim
    merged = sim.merged_map.copy()
    sim.send_goal(0, 5.0, 2.0)
    sim.step()
    nav = sim.robots[0].navigator
    assert nav.teammate_replans >= 1 and nav.blocked_by is None
    assert np.max(np.abs(nav.path[:, 1] - 2.0)) > 2 * RADIUS     # the path bends round robot 1
    assert np.all(np.hypot(nav.path[1:, 0] - 3.0, nav.path[1:, 1] - 2.0)
                  >= 2 * RADIUS + sim.params.teammate_margin - 1e-9)
    sim.set_cmd_vel(1, (0.0, 0.45, 0.0))                        # robot 1 drives off sideways
    for _ in range(30):
        sim.step()
        run.check()
    sim.set_cmd_vel(1, None)
    sim.robots[0].navigator._replan = True
    sim.step()
    assert np.max(np.abs(nav.path[:, 1] - nav.path[0, 1])) < 0.1  # straight again
    assert np.array_equal(sim.merged_map, merged)                 # teammates are not in the map
    run.until_done(30.0)
    assert sim.goal_status(0) == GoalStatus.SUCCEEDED


def test_perception_range_line_of_sight_and_the_dead():
    g = room(80, 200)
    g[:, 100:102] = 100                                         # a wall at x = 5 m
    starts = [(1.0, 2.0, 0.0), (2.5, 2.0, 0.0), (4.2, 2.0, 0.0), (5.5, 2.0, 0.0), (1.0, 3.5, 0.0)]
    sim = Simulator(make_world(g, starts=starts), starts, _params())
    seen = sim.traffic.perceive(sim.robots)
    ids = [sorted(t[0] for t in s) for s in seen]
    # Robot 0 sees 1 (1.5 m) and 4, not 2 (3.2 m, beyond obstacle_range 2.5 + radius) nor 3 (wall).
    assert ids[0] == [1, 4]
    assert 3 not in ids[2] and 2 not in ids[3]                  # the wall between them
    assert ids[3] == []
    sim.kill(1)
    seen = sim.traffic.perceive(sim.robots)
    assert [t[0] for t in seen[0]].count(1) == 1                # a dead robot is an obstacle
    assert seen[1] == []                                        # and perceives nothing
    entry = [t for t in seen[0] if t[0] == 1][0]
    assert entry[1:] == pytest.approx((2.5, 2.0, RADIUS))
    # Large teams take the numpy branch: same answer.
    many = [(0.5 + 0.5 * k, 1.0 + 0.9 * (k % 3), 0.0) for k in range(15)]
    sim = Simulator(make_world(room(80, 200), starts=many), many, _params())
    fast = sim.traffic.perceive(sim.robots)
    plain = Traffic(sim.params, RES, sim.caster)
    import coexplore.sim.traffic as traffic
    old, traffic.NUMPY_PAIRS = traffic.NUMPY_PAIRS, 100
    try:
        slow = plain.perceive(sim.robots)
    finally:
        traffic.NUMPY_PAIRS = old
    assert [sorted(s) for s in fast] == [sorted(s) for s in slow]


def test_perception_remembers_until_the_spot_is_seen_empty():
    """As a costmap's obstacle layer: a teammate out of view stays where it was last seen until
    that spot is in view and empty (or the teammate is seen elsewhere)."""
    g = room(80, 120)
    g[:60, 60:62] = 100                        # a wall at x = 3 m from the floor up to y = 3 m
    starts = [(3.6, 3.5, 0.0), (3.6, 1.0, 0.0)]
    sim = Simulator(make_world(g, starts=starts), starts, _params())
    a, b = sim.robots
    traffic = sim.traffic

    def obstacles():
        return [(t[0], round(t[1], 6), round(t[2], 6)) for t in traffic.perceive(sim.robots)[0]]

    assert obstacles() == [(1, 3.6, 1.0)] and traffic.visible[0] == {1}
    a.x, a.y = 2.4, 3.5                        # robot 0 behind the wall's end: no line of sight
    b.x, b.y = 3.6, 0.5
    assert obstacles() == [(1, 3.6, 1.0)] and traffic.visible[0] == set()   # remembered
    a.x, a.y = 3.6, 3.5                        # the old spot is in view (2.5 m) and empty
    assert obstacles() == []                   # cleared (robot 1 itself is 3 m away: not seen)
    b.x, b.y = 3.6, 1.5
    assert obstacles() == [(1, 3.6, 1.5)]


def test_no_path_is_retried_for_stuck_timeout_under_stage_only():
    """A goal behind a wall without a door: stage retries (a teammate mapped where it stood might
    shut the way until the map clears) and aborts after stuck_timeout; ideal aborts at once (v1); a
    goal outside the map aborts at once under both."""
    g = room(80, 120)
    g[:, 60:62] = 100
    # stage: the stuck timer fires in the first step after stuck_timeout (5 s) has passed
    for fidelity, goal, steps in (("stage", (5.0, 2.0), 52), ("ideal", (5.0, 2.0), 1),
                                  ("stage", (-50.0, -50.0), 1)):
        world = make_world(g, starts=[(1.0, 2.0, 0.0)])
        sim = Simulator(world, world.starts, _params(fidelity))
        sim.team_map.preload(world.grid)
        sim.send_goal(0, *goal)
        n = 0
        while sim.goal_status(0) == GoalStatus.ACTIVE:
            sim.step()
            n += 1
        assert sim.goal_status(0) == GoalStatus.ABORTED
        assert n == steps, (fidelity, goal, n)
        assert "no path" in sim.robots[0].navigator.abort_reason


def test_ranking():
    world = make_world(room(60, 60))
    sim = Simulator(world, [(0.5, 0.5, 0.0), (1.5, 1.5, 0.0), (2.5, 2.5, 0.0)], _params())
    sim.send_goal(2, 1.0, 2.5)
    ranks = sorted(range(3), key=lambda i: Traffic.rank(sim.robots[i]))
    assert ranks == [2, 0, 1]                                   # an active goal first, then index


def _rooms_world(rng: np.random.Generator):
    """A 3 x 2 grid of 1.3 m rooms joined by doorways 0.5-1 m wide at random places (robots meet
    in the doorways)."""
    side = 26
    g = np.full((2 * side + 6, 3 * side + 8), 100, dtype=np.int8)
    for i in range(2):
        for j in range(3):
            r0, c0 = 2 + i * (side + 2), 2 + j * (side + 2)
            g[r0:r0 + side, c0:c0 + side] = 0
            if j < 2:                                           # door to the east
                at, width = int(rng.integers(0, side - 20)), int(rng.integers(10, 20))
                g[r0 + at:r0 + at + width, c0 + side:c0 + side + 2] = 0
            if i < 1:                                           # door to the north
                at, width = int(rng.integers(0, side - 20)), int(rng.integers(10, 20))
                g[r0 + side:r0 + side + 2, c0 + at:c0 + at + width] = 0
    return g


@pytest.mark.parametrize("seed", range(8))
def test_random_meetings_never_overlap_and_always_end(seed):
    """Five robots sent to random free points in a narrow world, again and again: discs never
    overlap, and every goal ends (SUCCEEDED or ABORTED) within a bounded time: no deadlock,
    no livelock."""
    rng = np.random.default_rng(seed)
    grid = _rooms_world(rng)
    world = make_world(grid)
    from coexplore import _core
    checker = _core.FootprintChecker(world.grid, RES)
    free = np.argwhere(grid == 0)

    def free_point(taken):
        while True:
            r, c = free[rng.integers(len(free))]
            x, y = (c + 0.5) * RES, (r + 0.5) * RES
            if not checker.collides(x, y, RADIUS + 0.02) and \
                    all(math.hypot(x - a, y - b) > 2 * RADIUS + 0.05 for a, b in taken):
                return x, y

    starts = []
    for _ in range(5):
        starts.append(free_point(starts))
    run = Run(grid, [(x, y, 0.0) for x, y in starts], params=_params(stuck_timeout=4.0),
              exact_walls=False)
    sim = run.sim
    sent = [0.0] * 5
    longest = 0.0
    for _ in range(3):                                        # three rounds of goals
        for i in range(5):
            sim.send_goal(i, *free_point([]))
            sent[i] = sim.time
        while any(sim.goal_status(i) == GoalStatus.ACTIVE for i in range(5)):
            sim.step()
            run.check()
            for i in range(5):
                if sim.goal_status(i) == GoalStatus.ACTIVE:
                    longest = max(longest, sim.time - sent[i])
            assert longest < 120.0, "a goal neither succeeded nor aborted in 120 s"
    # They did meet: somebody had to give way.
    assert sum(r.navigator.yields for r in sim.robots) >= 1
