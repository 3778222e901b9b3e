"""Property tests (hypothesis) of coexplore.allocation on arbitrary distance matrices (issue 7, item 1).

Inputs are drawn far wider than the sims produce: distances with whole rows and columns of
``inf``, exact ties, zeros, denormals and 1e300; N > M, M = 0, N = 0, N = 1; every registered
strategy and a few dict specs.

What the one-to-one (Hungarian) strategies guarantee is stated here precisely. "At least as many
reachable frontiers as robots" is not enough for every robot to get its own frontier: robots 0 and
1 that both reach only frontier 0 must share it, however many frontiers robot 2 reaches. What the
penalty structure of ``hungarian_assignment`` does guarantee is that the robots placed on real
frontiers before the random fallback form a *maximum matching* of the bipartite graph "robot i
reaches frontier j". Sharing a frontier never adds distinct frontiers, so after the fallback

    number of distinct frontiers assigned == size of a maximum matching of that graph,

and in particular every robot gets its own frontier exactly when such a matching covers every robot
that reaches anything (Hall's condition; e.g. D all finite and M >= N). The tests check that
equality against a textbook augmenting-path matching.
"""
import itertools

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from coexplore.allocation import (NextFrontierStrategy, WeightedCostStrategy, get_strategy,
                                  greedy_assignment, hungarian_assignment, robot_ranks,
                                  strategy_names)
from coexplore.allocation.validation import MAX_WEIGHT

INF = float("inf")

#: Dict specs exercised next to the built-ins (one per assignment method / distance / base).
SPECS = {
    "spec_mine": {"name": "spec_mine", "weights": {"size": 1, "rank": 0.5, "dist": 2},
                  "assignment": "hungarian", "distance": "wavefront"},
    "spec_euclid": {"name": "spec_euclid", "weights": {"size": 1, "dist": 1},
                    "assignment": "hungarian", "distance": "euclidean"},
    "spec_size_only": {"name": "spec_size_only", "weights": {"size": 1}},
    "spec_rank_greedy": {"name": "spec_rank_greedy", "weights": {"rank": 1}, "assignment": "greedy"},
    "spec_dist_independent": {"name": "spec_dist_independent", "weights": {"dist": 1},
                              "assignment": "independent"},
    "spec_burgard": {"name": "spec_burgard", "base": "burgard",
                     "params": {"beta": 3.0, "sensor_range": 2.0}},
    "spec_nf_nospread": {"name": "spec_nf_nospread", "base": "nextfrontier",
                         "params": {"w_spread": 0}},
}
ALL = strategy_names() + list(SPECS)
#: Strategies that assign one-to-one with the Hungarian method (then fill up at random).
HUNGARIAN = {"coexplore", "co122", "co122_repo", "nextfrontier", "spec_mine", "spec_euclid",
             "spec_size_only", "spec_nf_nospread"}
GREEDY = {"greedy", "spec_rank_greedy"}
#: The tuned strategy (config/strategies/coexplore_tuned.yaml) is in the family its file says.
_TUNED = get_strategy("coexplore_tuned")
if isinstance(_TUNED, NextFrontierStrategy) or getattr(_TUNED, "assignment", "") == "hungarian":
    HUNGARIAN.add("coexplore_tuned")
elif getattr(_TUNED, "assignment", "") == "greedy":
    GREEDY.add("coexplore_tuned")

PROPERTY_SETTINGS = settings(max_examples=80, deadline=None,
                             suppress_health_check=[HealthCheck.too_slow,
                                                    HealthCheck.filter_too_much])

DISTANCE_VALUES = st.one_of(
    st.sampled_from([INF, INF, 0.0, 1.0, 1.0, 2.0, 3.0, 1e-300, 5e-324, 1e300]),
    st.floats(0.0, 1e4, allow_nan=False, allow_infinity=False),
)
SIZE_VALUES = st.one_of(st.sampled_from([0.0, 1.0, 1.0, 2.0, 7.0, 1e12]),
                        st.floats(0.0, 1e4, allow_nan=False, allow_infinity=False))
XY_VALUES = st.one_of(st.sampled_from([0.0, 1.0, -1.0]), st.floats(-30.0, 30.0))


def make(name):
    return get_strategy(SPECS.get(name, name))


@st.composite
def problems(draw, max_robots=7, max_frontiers=7, min_robots=0, min_frontiers=0):
    """(D, S, robot_xy, frontier_xy, seed) with whole inf rows and columns mixed in."""
    n = draw(st.integers(min_robots, max_robots))
    m = draw(st.integers(min_frontiers, max_frontiers))
    D = draw(arrays(np.float64, (n, m), elements=DISTANCE_VALUES))
    for i in draw(st.sets(st.integers(0, max(n - 1, 0)), max_size=n)) if n else ():
        D[i, :] = INF
    for j in draw(st.sets(st.integers(0, max(m - 1, 0)), max_size=m)) if m else ():
        D[:, j] = INF
    S = draw(arrays(np.float64, (m,), elements=SIZE_VALUES))
    robot_xy = draw(arrays(np.float64, (n, 2), elements=XY_VALUES))
    frontier_xy = draw(arrays(np.float64, (m, 2), elements=XY_VALUES))
    seed = draw(st.integers(0, 2**32 - 1))
    return D, S, robot_xy, frontier_xy, seed


def assign(name, D, S, robot_xy, frontier_xy, rng):
    return make(name).assign(D, S, rng, robot_xy=robot_xy, frontier_xy=frontier_xy)


def maximum_matching_size(reachable: np.ndarray) -> int:
    """Size of a maximum matching of the bipartite graph robot -> reachable frontier (Kuhn's
    augmenting paths; independent of the code under test)."""
    n, m = reachable.shape
    owner = [-1] * m

    def augment(robot, seen):
        for j in range(m):
            if reachable[robot, j] and not seen[j]:
                seen[j] = True
                if owner[j] == -1 or augment(owner[j], seen):
                    owner[j] = robot
                    return True
        return False

    return sum(augment(i, [False] * m) for i in range(n))


def distinct_frontiers(goals: np.ndarray) -> int:
    return len(set(goals[goals >= 0].tolist()))


# --- the contract of every strategy -------------------------------------------------------------

@pytest.mark.parametrize("name", ALL)
@PROPERTY_SETTINGS
@given(problem=problems())
def test_contract_shape_dtype_reachability_determinism(name, problem):
    D, S, robot_xy, frontier_xy, seed = problem
    D_before, S_before = D.copy(), S.copy()
    goals = assign(name, D, S, robot_xy, frontier_xy, np.random.default_rng(seed))
    n, m = D.shape
    assert isinstance(goals, np.ndarray) and goals.dtype == np.int64 and goals.shape == (n,)
    reaches_any = np.isfinite(D).any(axis=1) if m else np.zeros(n, dtype=bool)
    for robot, goal in enumerate(goals.tolist()):
        if reaches_any[robot]:
            # never idle a robot that can go somewhere, never send it somewhere it cannot go
            assert 0 <= goal < m and np.isfinite(D[robot, goal]), (robot, goal)
        else:
            assert goal == -1, (robot, goal)
    # the inputs are not modified, and the same seed gives the same goals (as Generator or int)
    np.testing.assert_array_equal(D, D_before)
    np.testing.assert_array_equal(S, S_before)
    again = assign(name, D, S, robot_xy, frontier_xy, np.random.default_rng(seed))
    np.testing.assert_array_equal(goals, again)
    np.testing.assert_array_equal(goals, assign(name, D, S, robot_xy, frontier_xy, seed))


@pytest.mark.parametrize("name", ALL)
@pytest.mark.parametrize("n,m", [(0, 0), (0, 3), (3, 0), (1, 0), (1, 1), (5, 1), (8, 2)])
def test_edge_shapes(name, n, m):
    D = np.ones((n, m))
    goals = assign(name, D, np.ones(m), np.zeros((n, 2)), np.arange(2.0 * m).reshape(m, 2), 0)
    assert goals.dtype == np.int64 and goals.shape == (n,)
    if m == 0:
        assert (goals == -1).all()
    else:
        assert ((goals >= 0) & (goals < m)).all()


@pytest.mark.parametrize("name", ALL)
def test_everything_unreachable_leaves_every_robot_idle(name):
    D = np.full((4, 3), INF)
    goals = assign(name, D, [1, 2, 3], np.zeros((4, 2)), np.zeros((3, 2)), 0)
    assert goals.tolist() == [-1, -1, -1, -1]


def test_the_strategy_families_are_what_the_tests_assume():
    """HUNGARIAN / GREEDY above must describe the registry (so the properties below test them)."""
    for name in ALL:
        strategy = make(name)
        is_hungarian = isinstance(strategy, NextFrontierStrategy) or (
            isinstance(strategy, WeightedCostStrategy) and strategy.assignment == "hungarian")
        is_greedy = isinstance(strategy, WeightedCostStrategy) and strategy.assignment == "greedy"
        assert is_hungarian == (name in HUNGARIAN), name
        assert is_greedy == (name in GREEDY), name


# --- one-to-one strategies ----------------------------------------------------------------------

@pytest.mark.parametrize("name", sorted(HUNGARIAN))
@PROPERTY_SETTINGS
@given(problem=problems(max_robots=8, max_frontiers=8))
def test_hungarian_spreads_robots_as_far_as_reachability_allows(name, problem):
    D, S, robot_xy, frontier_xy, seed = problem
    goals = assign(name, D, S, robot_xy, frontier_xy, seed)
    reachable = np.isfinite(D)
    best = maximum_matching_size(reachable)
    assert distinct_frontiers(goals) == best
    active = int(reachable.any(axis=1).sum()) if D.shape[1] else 0
    if best == active:  # Hall's condition: everyone can have a frontier of their own
        assert distinct_frontiers(goals) == int((goals >= 0).sum())


@pytest.mark.parametrize("name", sorted(HUNGARIAN))
@PROPERTY_SETTINGS
@given(problem=problems(min_robots=1, min_frontiers=1), data=st.data())
def test_hungarian_no_sharing_when_all_reachable_and_enough_frontiers(name, problem, data):
    """The issue's wording: every frontier reachable by every robot and M >= N -> no sharing;
    with N > M every frontier gets at least one robot."""
    D, S, robot_xy, frontier_xy, seed = problem
    D = np.where(np.isfinite(D), D, data.draw(st.sampled_from([0.0, 1.0, 1e3])))
    goals = assign(name, D, S, robot_xy, frontier_xy, seed)
    n, m = D.shape
    assert distinct_frontiers(goals) == min(n, m)


@PROPERTY_SETTINGS
@given(problem=problems(max_robots=4, max_frontiers=4),
       costs=arrays(np.float64, (4, 4), elements=st.sampled_from([0.0, 0.5, 1.0, 1.0, 2.0, 3.0])))
def test_hungarian_assignment_is_a_cheapest_maximum_matching(problem, costs):
    """Against brute force: as many robots as possible on distinct reachable frontiers, and among
    those placements the lowest total cost."""
    D = problem[0]
    n, m = D.shape
    reachable = np.isfinite(D)
    X = costs[:n, :m]
    goals = hungarian_assignment(X, reachable)
    placed = [(i, int(g)) for i, g in enumerate(goals) if g >= 0]
    assert len({g for _, g in placed}) == len(placed)
    assert all(reachable[i, g] for i, g in placed)
    best = (0, 0.0)
    for choice in itertools.product(*[[-1] + list(np.flatnonzero(reachable[i])) for i in range(n)]):
        used = [g for g in choice if g >= 0]
        if len(set(used)) == len(used):
            key = (len(used), -sum(X[i, g] for i, g in enumerate(choice) if g >= 0))
            best = max(best, key)
    assert len(placed) == best[0]
    assert sum(X[i, g] for i, g in placed) == pytest.approx(-best[1], abs=1e-9)


@pytest.mark.parametrize("name", sorted(HUNGARIAN))
@PROPERTY_SETTINGS
@given(problem=problems(min_robots=1, max_robots=1))
def test_single_robot_takes_its_cheapest_reachable_frontier(name, problem):
    D, S, robot_xy, frontier_xy, seed = problem
    goals = assign(name, D, S, robot_xy, frontier_xy, seed)
    strategy = make(name)
    if not np.isfinite(D).any():
        assert goals.tolist() == [-1]
        return
    if isinstance(strategy, NextFrontierStrategy):
        X = strategy.cost(D, S)
    else:
        X = strategy.cost(D, S, robot_xy, frontier_xy)
    reachable = np.isfinite(D[0])
    assert X[0, goals[0]] == pytest.approx(X[0, reachable].min(), rel=1e-12, abs=1e-12)


# --- greedy and independent strategies ----------------------------------------------------------

@PROPERTY_SETTINGS
@given(problem=problems(max_robots=8, max_frontiers=8),
       costs=arrays(np.float64, (8, 8), elements=st.sampled_from([0.0, 1.0, 1.0, 2.5, 7.0])))
def test_greedy_assignment_is_a_maximal_matching_in_robot_order(problem, costs):
    D = problem[0]
    n, m = D.shape
    reachable = np.isfinite(D)
    X = costs[:n, :m]
    goals = greedy_assignment(X, reachable)
    taken = set()
    for i in range(n):
        free = [j for j in range(m) if reachable[i, j] and j not in taken]
        if not free:
            assert goals[i] == -1
            continue
        # robot i takes its cheapest untaken frontier, the lowest index among equal costs
        expected = min(free, key=lambda j: (X[i, j], j))
        assert goals[i] == expected
        taken.add(expected)
    # a maximal matching has at least half the size of a maximum one
    assert 2 * len(taken) >= maximum_matching_size(reachable)


@pytest.mark.parametrize("name", sorted(GREEDY))
@PROPERTY_SETTINGS
@given(problem=problems(min_robots=1, min_frontiers=1))
def test_greedy_no_sharing_when_every_robot_reaches_enough(name, problem):
    D, S, robot_xy, frontier_xy, seed = problem
    reachable = np.isfinite(D)
    active = int(reachable.any(axis=1).sum())
    goals = assign(name, D, S, robot_xy, frontier_xy, seed)
    if all(reachable[i].sum() >= active for i in range(D.shape[0]) if reachable[i].any()):
        assert distinct_frontiers(goals) == active


@PROPERTY_SETTINGS
@given(problem=problems(min_robots=1, min_frontiers=1))
def test_nearest_and_minpos_take_their_best_reachable_frontier(problem):
    D, S, robot_xy, frontier_xy, seed = problem
    nearest = assign("nearest", D, S, robot_xy, frontier_xy, seed)
    minpos = assign("minpos", D, S, robot_xy, frontier_xy, seed)
    ranks = robot_ranks(D)
    for i in range(D.shape[0]):
        reachable = np.flatnonzero(np.isfinite(D[i]))
        if reachable.size == 0:
            continue
        assert D[i, nearest[i]] == D[i, reachable].min()
        lowest_rank = ranks[i, reachable].min()
        assert ranks[i, minpos[i]] == lowest_rank
        tied = reachable[ranks[i, reachable] == lowest_rank]
        assert D[i, minpos[i]] == D[i, tied].min()


# --- weights ------------------------------------------------------------------------------------

@PROPERTY_SETTINGS
@given(problem=problems(min_robots=1, min_frontiers=1),
       weights=st.tuples(*[st.sampled_from([0.0, 5e-324, 1e-9, 1.0, 3.0, MAX_WEIGHT])] * 3)
       .filter(lambda w: sum(w) > 0),
       assignment=st.sampled_from(["hungarian", "greedy", "independent"]))
def test_any_accepted_weights_keep_the_contract(problem, weights, assignment):
    D, S, robot_xy, frontier_xy, seed = problem
    strategy = WeightedCostStrategy("w", *weights, assignment=assignment)
    goals = strategy.assign(D, S, seed)
    reachable = np.isfinite(D)
    assert np.isfinite(strategy.cost(D, S)).all()
    for robot, goal in enumerate(goals):
        assert (goal == -1) == (not reachable[robot].any())
    if assignment == "hungarian":
        assert distinct_frontiers(goals) == maximum_matching_size(reachable)


@pytest.mark.parametrize("weight", [1e7, 1e308, float("inf")])
def test_huge_weights_are_rejected_naming_the_weight(weight):
    """Regression: weights of 1e308 overflowed the cost to inf and scipy failed with 'cost matrix
    is infeasible'."""
    with pytest.raises(ValueError, match=r"weight 'rank' must be a finite number in \[0, 1e\+06\]"):
        get_strategy({"name": "huge", "weights": {"size": 1, "rank": weight, "dist": 1}})
    with pytest.raises(ValueError, match="w_gain"):
        get_strategy("nextfrontier", w_gain=weight)
