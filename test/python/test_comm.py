"""The communication model (coexplore.sim.comm, issue 24 item 1) against simple references:
links by distance and by a per-cell line-of-sight test, components by breadth-first search, and
the parameters' one-line errors."""
import math
from collections import deque

import numpy as np
import pytest

from coexplore import _core
from coexplore.sim import comm
from coexplore.sim.params import SimParams

RES = 0.1


def _segment_hits_cell(a, b, row, col):
    """Liang-Barsky: the segment a-b (cell units) passes through the square of (row, col)."""
    t0, t1 = 0.0, 1.0
    dx, dy = b[0] - a[0], b[1] - a[1]
    for p, q in ((-dx, a[0] - col), (dx, col + 1 - a[0]), (-dy, a[1] - row), (dy, row + 1 - a[1])):
        if p == 0:
            if q < 0:
                return False
            continue
        t = q / p
        if p < 0:
            t0 = max(t0, t)
        else:
            t1 = min(t1, t)
        if t0 > t1:
            return False
    return True


def _reference_sight(grid, a, b):
    """Per cell: no solid cell (occupied >= 65 or unknown) meets the segment (metres -> cells)."""
    ca, cb = np.asarray(a) / RES, np.asarray(b) / RES
    r0, r1 = int(math.floor(min(ca[1], cb[1]))), int(math.floor(max(ca[1], cb[1])))
    c0, c1 = int(math.floor(min(ca[0], cb[0]))), int(math.floor(max(ca[0], cb[0])))
    for row in range(r0, r1 + 1):
        for col in range(c0, c1 + 1):
            solid = grid[row, col] < 0 or grid[row, col] >= 65
            if solid and _segment_hits_cell(ca, cb, row, col):
                return False
    return True


def _reference_components(adjacency):
    k = adjacency.shape[0]
    label = [-1] * k
    for s in range(k):
        if label[s] >= 0:
            continue
        label[s] = s
        queue = deque([s])
        while queue:
            a = queue.popleft()
            for b in range(k):
                if adjacency[a, b] and label[b] < 0:
                    label[b] = s
                    queue.append(b)
    return np.array(label)


def _random_world(rng, height=40, width=50):
    grid = np.zeros((height, width), dtype=np.int8)
    grid[rng.random((height, width)) < 0.06] = 100
    grid[rng.random((height, width)) < 0.01] = -1
    return grid


def _free_points(rng, grid, k):
    rows, cols = np.nonzero(grid == 0)
    pick = rng.choice(rows.size, size=k, replace=False)
    jitter = rng.random((k, 2))
    return np.column_stack([(cols[pick] + jitter[:, 0]) * RES, (rows[pick] + jitter[:, 1]) * RES])


def _caster(grid):
    return _core.RayCaster(grid, RES, 0.0, 0.0, 8, math.pi, 0.0, 10.0, edge_is_wall=True)


def test_disc_links_are_the_pairs_within_range_on_random_sets():
    rng = np.random.default_rng(0)
    for _ in range(50):
        xy = rng.random((int(rng.integers(1, 9)), 2)) * 20
        r = float(rng.uniform(0, 15))
        adjacency = comm.links(xy, r, "disc")
        for a in range(len(xy)):
            for b in range(len(xy)):
                expected = a != b and math.dist(xy[a], xy[b]) <= r
                assert adjacency[a, b] == expected


def test_infinite_range_links_every_pair():
    xy = np.random.default_rng(1).random((6, 2)) * 1e3
    adjacency = comm.links(xy, math.inf, "disc")
    assert adjacency.sum() == 30 and not adjacency.diagonal().any()


def test_line_of_sight_matches_a_per_cell_reference_on_random_worlds():
    rng = np.random.default_rng(2)
    compared = blocked = 0
    for _ in range(30):
        grid = _random_world(rng)
        caster = _caster(grid)
        xy = _free_points(rng, grid, 8)
        adjacency = comm.links(xy, math.inf, "line_of_sight", caster)
        for a in range(8):
            for b in range(a + 1, 8):
                expected = _reference_sight(grid, xy[a], xy[b])
                assert adjacency[a, b] == adjacency[b, a] == expected, (a, b)
                compared += 1
                blocked += not expected
    assert compared == 30 * 28 and 0 < blocked < compared   # both cases occur


def test_line_of_sight_also_needs_the_range():
    grid = np.zeros((10, 100), dtype=np.int8)
    xy = np.array([[0.5, 0.5], [5.5, 0.5], [9.5, 0.5]])
    adjacency = comm.links(xy, 6.0, "line_of_sight", _caster(grid))
    assert adjacency[0, 1] and adjacency[1, 2] and not adjacency[0, 2]
    grid[:, 30] = 100   # a wall between 0 and 1
    adjacency = comm.links(xy, 6.0, "line_of_sight", _caster(grid))
    assert not adjacency[0, 1] and adjacency[1, 2]


def test_components_match_breadth_first_search_on_random_graphs():
    rng = np.random.default_rng(3)
    for _ in range(200):
        k = int(rng.integers(1, 12))
        upper = np.triu(rng.random((k, k)) < rng.uniform(0, 0.5), 1)
        adjacency = upper | upper.T
        assert (comm.components(adjacency) == _reference_components(adjacency)).all()
        hears = comm.hears(adjacency, relay=True)
        labels = _reference_components(adjacency)
        assert (hears == (labels[:, None] == labels[None, :])).all()
        direct = comm.hears(adjacency, relay=False)
        assert (direct == (adjacency | np.eye(k, dtype=bool))).all()


def test_linked_pair_fraction():
    adjacency = comm.links(np.array([[0, 0], [1, 0], [5, 0]]), 1.5)
    assert comm.linked_pair_fraction(adjacency) == pytest.approx(1 / 3)
    assert comm.linked_pair_fraction(np.zeros((1, 1), dtype=bool)) is None


@pytest.mark.parametrize("overrides, field", [
    ({"comm_range": -1.0}, "comm_range"), ({"comm_range": float("nan")}, "comm_range"),
    ({"comm_range": "far"}, "comm_range"), ({"comm_model": "radio"}, "comm_model"),
    ({"comm_relay": "yes"}, "comm_relay"), ({"comm_base": "1,2,3"}, "comm_base"),
    ({"comm_base": "here"}, "comm_base"), ({"robot_failures": "1@"}, "robot_failures"),
    ({"robot_failures": "x@5"}, "robot_failures"), ({"robot_failures": "1@-3"}, "robot_failures"),
    ({"coordination": "anarchy"}, "coordination"), ({"claim_timeout": -1.0}, "claim_timeout"),
    ({"claim_timeout": float("nan")}, "claim_timeout"),
])
def test_bad_communication_parameters_get_a_one_line_error(overrides, field):
    with pytest.raises(ValueError) as error:
        SimParams.from_overrides(overrides)
    message = str(error.value)
    assert field in message and "\n" not in message


def test_communication_parameters_parse_and_default_to_todays_team():
    p = SimParams()
    assert math.isinf(p.comm_range) and not p.limited_comm and p.failures() == ()
    q = SimParams.from_overrides({"comm_range": "10", "robot_failures": "2@30, 0@5.5"})
    assert q.comm_range == 10.0 and q.limited_comm
    assert q.failures() == ((0, 5.5), (2, 30.0))
    assert math.isinf(SimParams.from_overrides({"comm_range": None}).comm_range)  # stored inf
    assert comm.parse_base_station("start") is None
    assert comm.parse_base_station("1.5, -2") == (1.5, -2.0)


def test_take_freshest_matches_a_per_pair_reference_on_random_graphs():
    """The exchange rule the engine and the ROS relay share: each node ends with, per robot,
    the freshest report among the nodes it hears, as held before the tick."""
    from types import SimpleNamespace
    from coexplore.sim.knowledge import take_freshest
    rng = np.random.default_rng(3)
    for _ in range(50):
        k, n = int(rng.integers(2, 7)), int(rng.integers(1, 5))
        heard = [[None if rng.random() < 0.3 else SimpleNamespace(stamp=float(rng.integers(0, 9)))
                  for _ in range(n)] for _ in range(k)]
        before = [list(row) for row in heard]
        nodes = list(rng.permutation(k)[:int(rng.integers(1, k + 1))])
        adjacency = np.triu(rng.random((len(nodes), len(nodes))) < 0.4, 1)
        hears = comm.hears(adjacency | adjacency.T, bool(rng.random() < 0.5))
        changes = take_freshest(heard, nodes, hears)
        for a, node in enumerate(nodes):
            for j in range(n):
                candidates = [before[nodes[b]][j] for b in range(len(nodes)) if hears[a, b]]
                stamps = [r.stamp for r in candidates if r is not None]
                if not stamps:
                    assert heard[node][j] is None
                else:
                    assert heard[node][j].stamp == max(stamps)
        for node in set(range(k)) - set(nodes):
            assert heard[node] == before[node]
        assert {(c[0], c[1]) for c in changes} == {
            (node, j) for node in nodes for j in range(n) if heard[node][j] is not before[node][j]}
