"""Alg. 1 of the paper worked by hand on 3 robots x 4 frontiers, for coexplore and co122.

    D (robots x frontiers)      sizes S = [20, 20, 10, 40]
        f0 f1 f2 f3
    r0   8  5  6  3
    r1   5  4  6  1
    r2   2  1  8  5

Rs: sizes descending -> 40 (f3) rank 0, 20 and 20 (f0, f1) share rank 1, 10 (f2) rank 3.
Ra: per column, robots by distance; column f2 has a tie (6, 6, 8) -> ranks 0, 0, 2.
Normalised: Rs / 3, Ra / 2, D / 8.
"""
import itertools
from fractions import Fraction as F

import numpy as np
import pytest

from coexplore.allocation import (cost_matrix, get_strategy, normalise_by_max,
                                  normalise_distances, robot_ranks, size_rank_matrix, size_ranks)

D = np.array([[8, 5, 6, 3],
              [5, 4, 6, 1],
              [2, 1, 8, 5]], dtype=float)
S = np.array([20, 20, 10, 40])

RA = np.array([[2, 2, 0, 1],
               [1, 1, 0, 0],
               [0, 0, 2, 2]])
FS = np.array([1, 1, 3, 0])

# X = Rs + Ra + D, entry by entry from Rs/3, Ra/2, D/8 (worked with fractions).
X_COEXPLORE = [[F(1, 3) + 1 + 1, F(1, 3) + 1 + F(5, 8), 1 + 0 + F(6, 8), 0 + F(1, 2) + F(3, 8)],
               [F(1, 3) + F(1, 2) + F(5, 8), F(1, 3) + F(1, 2) + F(4, 8), 1 + 0 + F(6, 8),
                0 + 0 + F(1, 8)],
               [F(1, 3) + 0 + F(2, 8), F(1, 3) + 0 + F(1, 8), 1 + 1 + 1, 0 + 1 + F(5, 8)]]
# = [[7/3, 47/24, 7/4, 7/8], [35/24, 4/3, 7/4, 1/8], [7/12, 11/24, 3, 13/8]]

# X = 2 Rs + Ra + 2 D
X_CO122 = [[F(2, 3) + 1 + 2, F(2, 3) + 1 + F(10, 8), 2 + 0 + F(12, 8), 0 + F(1, 2) + F(6, 8)],
           [F(2, 3) + F(1, 2) + F(10, 8), F(2, 3) + F(1, 2) + 1, 2 + 0 + F(12, 8), F(2, 8)],
           [F(2, 3) + 0 + F(4, 8), F(2, 3) + 0 + F(2, 8), 2 + 1 + 2, 0 + 1 + F(10, 8)]]
# = [[11/3, 35/12, 7/2, 5/4], [29/12, 13/6, 7/2, 1/4], [7/6, 11/12, 5, 9/4]]


def as_float(matrix):
    return np.array([[float(v) for v in row] for row in matrix])


def test_hand_written_fractions_are_what_the_comments_say():
    assert as_float(X_COEXPLORE)[0, 1] == pytest.approx(47 / 24)
    assert as_float(X_CO122)[1, 0] == pytest.approx(29 / 12)


def test_robot_ranks_match_hand_computation():
    np.testing.assert_array_equal(robot_ranks(D), RA)


def test_size_ranks_match_hand_computation():
    np.testing.assert_array_equal(size_ranks(S), FS)
    np.testing.assert_array_equal(size_rank_matrix(S, 3), np.tile(FS, (3, 1)))


def test_normalisations_match_hand_computation():
    np.testing.assert_allclose(normalise_by_max(RA), RA / 2)
    np.testing.assert_allclose(normalise_by_max(FS), FS / 3)
    np.testing.assert_allclose(normalise_distances(D), D / 8)


def test_coexplore_cost_matrix_matches_hand_computation():
    np.testing.assert_allclose(cost_matrix(D, S), as_float(X_COEXPLORE), rtol=0, atol=1e-12)


def test_co122_cost_matrix_matches_hand_computation():
    np.testing.assert_allclose(cost_matrix(D, S, w_size=2, w_rank=1, w_dist=2),
                               as_float(X_CO122), rtol=0, atol=1e-12)


def test_hand_optimum_is_unique():
    for X, best in ((X_COEXPLORE, (2, 3, 1)), (X_CO122, (1, 3, 0))):
        totals = {p: sum(X[i][p[i]] for i in range(3)) for p in itertools.permutations(range(4), 3)}
        winner = min(totals, key=totals.get)
        assert winner == best
        assert sorted(totals.values())[1] > totals[winner]


def test_coexplore_assignment():
    # r0 -> f2 (7/4), r1 -> f3 (1/8), r2 -> f1 (11/24): total 7/3
    np.testing.assert_array_equal(get_strategy("coexplore").assign(D, S, rng=0), [2, 3, 1])


def test_co122_assignment_differs_from_coexplore():
    # r0 -> f1 (35/12), r1 -> f3 (1/4), r2 -> f0 (7/6): total 13/3
    np.testing.assert_array_equal(get_strategy("co122").assign(D, S, rng=0), [1, 3, 0])


def test_mock_columns_with_more_robots_than_frontiers():
    # Only frontiers f1 and f3 of the example: 3 robots, 2 frontiers -> one mock column.
    sub_d, sub_s = D[:, [1, 3]], S[[1, 3]]
    goals = get_strategy("coexplore").assign(sub_d, sub_s, rng=0)
    X = cost_matrix(sub_d, sub_s)
    # By brute force over (robot -> column) with a constant mock column, the two real columns go
    # to the pair of robots with the lowest total; the third robot gets a random real frontier.
    pairs = {(a, b): X[a, 0] + X[b, 1] for a in range(3) for b in range(3) if a != b}
    (a, b) = min(pairs, key=pairs.get)
    assert goals[a] == 0 and goals[b] == 1
    third = ({0, 1, 2} - {a, b}).pop()
    assert goals[third] in (0, 1)
