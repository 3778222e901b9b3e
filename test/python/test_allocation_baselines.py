"""Each baseline on hand-made cases where the right answer is obvious."""
import numpy as np
import pytest

from coexplore.allocation import (BurgardStrategy, NextFrontierStrategy, cost_matrix,
                                  get_strategy, greedy_assignment, hungarian_assignment)
from coexplore.allocation.baselines import nearest_other_robot_distance, overlap_probability

# Two robots; f0 is close to both (closer to r0), f1 is far but r1 is the closer robot to it.
D_SHARED_CLOSE = np.array([[1.0, 10.0],
                           [2.0, 8.0]])
EQUAL_SIZES = np.array([10, 10])


def test_nearest_sends_both_robots_to_the_same_close_frontier():
    np.testing.assert_array_equal(get_strategy("nearest").assign(D_SHARED_CLOSE, EQUAL_SIZES),
                                  [0, 0])


def test_nearest_ignores_sizes_and_breaks_ties_by_index():
    D = np.array([[3.0, 3.0, 1.0, 1.0]])
    np.testing.assert_array_equal(get_strategy("nearest").assign(D, [100, 100, 1, 1]), [2])


def test_minpos_spreads_the_robots():
    # Ra: f0 -> r0 rank 0, r1 rank 1; f1 -> r1 rank 0, r0 rank 1.
    np.testing.assert_array_equal(get_strategy("minpos").assign(D_SHARED_CLOSE, EQUAL_SIZES),
                                  [0, 1])


def test_minpos_breaks_equal_ranks_by_distance():
    # r0 is the closest robot to f0 and f1 (rank 0 for both): it takes the nearer one, f1.
    D = np.array([[4.0, 3.0, 9.0],
                  [5.0, 6.0, 1.0]])
    np.testing.assert_array_equal(get_strategy("minpos").assign(D, [1, 1, 1]), [1, 2])


def test_minpos_lets_robots_share_when_ranks_say_so():
    # r1 is second for every frontier: it takes the closest one among its rank-1 frontiers.
    D = np.array([[1.0, 1.0],
                  [2.0, 3.0]])
    np.testing.assert_array_equal(get_strategy("minpos").assign(D, [1, 1]), [0, 0])


def test_burgard_discounts_a_frontier_next_to_a_chosen_one():
    # f0 and f1 are 1 m apart, f2 is 20 m away. r0 takes f0 first (highest U - beta V); f1 then
    # loses P(1 m) = 1 - 1/10.6 of its utility, so r1 prefers the far but undiscounted f2.
    D = np.array([[1.0, 1.5, 4.0],
                  [1.2, 1.4, 4.0]])
    frontier_xy = np.array([[0.0, 0.0], [1.0, 0.0], [20.0, 0.0]])
    goals = get_strategy("burgard").assign(D, [1, 1, 1], frontier_xy=frontier_xy)
    np.testing.assert_array_equal(goals, [0, 2])
    # With a 0.5 m sensor nothing overlaps: r1 takes the nearby f1.
    short = BurgardStrategy(sensor_range=0.5)
    np.testing.assert_array_equal(short.assign(D, [1, 1, 1], frontier_xy=frontier_xy), [0, 1])


def test_burgard_beta_trades_utility_against_distance():
    # One robot, f0 near, f1 far. Both have utility 1, so the nearer wins for any beta > 0.
    D = np.array([[1.0, 5.0]])
    xy = np.array([[0.0, 0.0], [30.0, 0.0]])
    assert get_strategy("burgard", beta=0.1).assign(D, [1, 1], frontier_xy=xy)[0] == 0


def test_burgard_overlap_probability():
    np.testing.assert_allclose(overlap_probability([0.0, 5.3, 10.6, 20.0], 10.6),
                               [1.0, 0.5, 0.0, 0.0])


def test_burgard_needs_frontier_positions():
    with pytest.raises(ValueError, match="frontier_xy"):
        get_strategy("burgard").assign(D_SHARED_CLOSE, EQUAL_SIZES)


def test_greedy_differs_from_hungarian_on_a_case_built_for_it():
    # Equal sizes -> Rs = 0; Ra/1 + D/10: r0 [0.1, 0.2], r1 [1.11, 2.0].
    # Greedy: r0 grabs f0 (0.1), r1 is left with f1 (2.0): 2.1.
    # Hungarian: r0 -> f1 (0.2), r1 -> f0 (1.11): 1.31.
    D = np.array([[1.0, 2.0],
                  [1.1, 10.0]])
    X = cost_matrix(D, EQUAL_SIZES)
    np.testing.assert_allclose(X, [[0.1, 0.2], [1.11, 2.0]])
    np.testing.assert_array_equal(get_strategy("greedy").assign(D, EQUAL_SIZES), [0, 1])
    np.testing.assert_array_equal(get_strategy("coexplore").assign(D, EQUAL_SIZES), [1, 0])


def test_greedy_assignment_takes_robots_in_index_order():
    X = np.array([[1.0, 2.0, 3.0],
                  [1.0, 2.0, 3.0],
                  [1.0, 2.0, 3.0]])
    reach = np.ones_like(X, dtype=bool)
    np.testing.assert_array_equal(greedy_assignment(X, reach), [0, 1, 2])
    assert sorted(hungarian_assignment(X, reach).tolist()) == [0, 1, 2]


def test_greedy_robots_beyond_the_frontiers_get_random_reachable_ones():
    D = np.array([[1.0], [2.0], [3.0]])
    goals = get_strategy("greedy").assign(D, [4], rng=0)
    np.testing.assert_array_equal(goals, [0, 0, 0])


def test_nextfrontier_prefers_larger_frontier_at_similar_distance():
    D = np.array([[5.0, 5.5]])
    assert get_strategy("nextfrontier").assign(D, [10, 100])[0] == 1
    assert get_strategy("nearest").assign(D, [10, 100])[0] == 0


def test_nextfrontier_spread_term_favours_frontiers_far_from_other_robots():
    # r0 is 5 from f0 and f1, 20 from f2; r1 is 1 from f0, 12 from f1, 2 from f2.
    D = np.array([[5.0, 5.0, 20.0],
                  [1.0, 12.0, 2.0]])
    sizes = [1, 1, 1]
    # Without the spread term the cheapest total is r0 -> f1, r1 -> f0 (0.25 + 0.05).
    no_spread = NextFrontierStrategy(w_spread=0.0)
    np.testing.assert_array_equal(no_spread.assign(D, sizes), [1, 0])
    # With it, f0 (1 from r1) costs r0 0.95 extra and f2 (20 from r0) costs r1 nothing extra.
    np.testing.assert_array_equal(get_strategy("nextfrontier").assign(D, sizes), [1, 2])
    X = NextFrontierStrategy().cost(D, np.asarray(sizes, dtype=float))
    np.testing.assert_allclose(X, [[0.25 + 0.95, 0.25 + 0.4, 1.0 + 0.9],
                                   [0.05 + 0.75, 0.6 + 0.75, 0.1 + 0.0]])


def test_nearest_other_robot_distance():
    D = np.array([[1.0, 4.0],
                  [2.0, np.inf],
                  [3.0, 0.5]])
    np.testing.assert_array_equal(nearest_other_robot_distance(D),
                                  [[2.0, 0.5], [1.0, 0.5], [1.0, 4.0]])
    assert np.isinf(nearest_other_robot_distance(D[:1])).all()


def test_co122_repo_weights_rank_twice():
    D = np.array([[1.0, 2.0], [3.0, 1.5]])
    S = [5, 50]
    np.testing.assert_allclose(get_strategy("co122_repo").cost(D, np.asarray(S, float)),
                               cost_matrix(D, S, w_size=1, w_rank=2, w_dist=2))
