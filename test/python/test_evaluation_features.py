"""Map features of a layout (coexplore.evaluation.features): known layouts and a brute-force
reference on random maps."""
import math
from collections import deque

import numpy as np
import pytest

from coexplore.evaluation import features as F
from coexplore.evaluation.features import grid_features, map_features

RES = 0.05


def rooms_in_a_row(k: int, room_m: float = 3.0, door_m: float = 0.8, wall_m: float = 0.1):
    """k square rooms side by side, each wall with a centred door; True = free."""
    room, door, wall = (int(round(v / RES)) for v in (room_m, door_m, wall_m))
    height = room + 2 * wall
    width = k * room + (k + 1) * wall
    free = np.zeros((height, width), dtype=bool)
    for i in range(k):
        c0 = wall + i * (room + wall)
        free[wall:wall + room, c0:c0 + room] = True
        if i:
            r0 = wall + (room - door) // 2
            free[r0:r0 + door, c0 - wall:c0] = True
    return free


def test_rooms_of_rooms_in_a_row():
    for k in (1, 2, 5):
        assert grid_features(rooms_in_a_row(k), RES).rooms == k


def test_wide_openings_join_rooms():
    # a 1.4 m opening is wider than 2 * DOOR_HALF_WIDTH: the two rooms are one space
    assert grid_features(rooms_in_a_row(2, door_m=1.4), RES).rooms == 1


def test_shipped_office_has_its_36_rooms_and_corridor_cross():
    # worlds/office.yaml: "corridor cross, 36 small rooms" -> 36 rooms + the cross
    f = map_features("office")
    assert f.rooms == 37
    assert f.loops >= 4
    assert 300 < f.area_m2 < 400


def test_corridor_share():
    corridor = np.zeros((40, 400), dtype=bool)
    corridor[5:25, 5:395] = True            # 1.0 m wide, 19.5 m long
    assert grid_features(corridor, RES).corridor_share == 1.0
    hall = np.zeros((120, 120), dtype=bool)
    hall[5:115, 5:115] = True               # 5.5 m square: only the four corners are "narrow"
    share = grid_features(hall, RES).corridor_share
    corner = 4 * (1 - math.pi / 4) * (F.CORRIDOR_WIDTH / 2) ** 2 / 5.5 ** 2
    assert share == pytest.approx(corner, abs=0.01)


def test_loops():
    ring = np.zeros((100, 100), dtype=bool)
    ring[5:95, 5:95] = True
    ring[30:70, 30:70] = False               # a 2 m block in a hall: one way around
    assert grid_features(ring, RES).loops == 1
    two = ring.copy()
    two[30:70, 44:56] = True                 # a 0.6 m passage cuts it in two: two ways
    assert grid_features(two, RES).loops == 2
    slit = ring.copy()
    slit[30:70, 48:52] = True                # a 0.2 m slit: too narrow for the robot
    assert grid_features(slit, RES).loops == 1
    pillar = np.zeros((100, 100), dtype=bool)
    pillar[5:95, 5:95] = True
    pillar[45:55, 45:55] = False             # 0.5 m pillar: below MIN_LOOP_OBSTACLE_M
    assert grid_features(pillar, RES).loops == 0
    assert grid_features(rooms_in_a_row(3), RES).loops == 0


def test_only_the_largest_component_counts():
    free = rooms_in_a_row(1)
    other = np.zeros((20, 20), dtype=bool)
    other[5:15, 5:15] = True
    both = np.zeros((free.shape[0], free.shape[1] + 20), dtype=bool)
    both[:, :free.shape[1]] = free
    both[:20, free.shape[1]:] = other
    assert grid_features(both, RES) == grid_features(free, RES)


def test_bad_input():
    with pytest.raises(ValueError, match="no free cell"):
        grid_features(np.zeros((5, 5), dtype=bool), RES)
    with pytest.raises(ValueError, match="2D"):
        grid_features(np.ones(5, dtype=bool), RES)
    with pytest.raises(ValueError, match="resolution"):
        grid_features(np.ones((5, 5), dtype=bool), 0.0)


# -- brute-force references on random maps ----------------------------------------------------

def _largest(free):
    from scipy import ndimage
    labels, n = ndimage.label(free)
    sizes = np.bincount(labels.ravel())[1:]
    return labels == (np.argmax(sizes) + 1)


def _clearance_ref(free, res):
    """Distance from each cell centre to the nearest solid cell centre (edge = solid), brute
    force."""
    padded = np.pad(free, 1, constant_values=False)
    solid = np.argwhere(~padded)
    out = np.zeros(free.shape)
    for r, c in np.argwhere(free):
        d = np.min(np.hypot(solid[:, 0] - (r + 1), solid[:, 1] - (c + 1)))
        out[r, c] = d * res
    return out


def corridor_share_ref(free, res):
    """Cells covered by no fitting disc of diameter CORRIDOR_WIDTH, by checking every centre."""
    free = _largest(free)
    radius = F.CORRIDOR_WIDTH / 2
    clearance = _clearance_ref(free, res)
    centres = np.argwhere(free & (clearance + 0.5 * res >= radius))
    cells = np.argwhere(free)
    if len(centres) == 0:
        return 1.0
    narrow = 0
    for r, c in cells:
        if np.min(np.hypot(centres[:, 0] - r, centres[:, 1] - c)) * res > radius:
            narrow += 1
    return narrow / len(cells)


def loops_ref(free, res, robot_radius=F.DEFAULT_ROBOT_RADIUS):
    """Holes of the navigable space by flood fill from outside (8-connected solid)."""
    nav = _largest(free & (_clearance_ref(_largest(free), res) >= robot_radius))
    solid = np.pad(~nav, 1, constant_values=True)
    seen = np.zeros_like(solid)
    loops = 0
    h, w = solid.shape
    for sr, sc in np.argwhere(solid):
        if seen[sr, sc]:
            continue
        queue, cells = deque([(sr, sc)]), []
        seen[sr, sc] = True
        while queue:
            r, c = queue.popleft()
            cells.append((r, c))
            for dr in (-1, 0, 1):
                for dc in (-1, 0, 1):
                    rr, cc = r + dr, c + dc
                    if 0 <= rr < h and 0 <= cc < w and solid[rr, cc] and not seen[rr, cc]:
                        seen[rr, cc] = True
                        queue.append((rr, cc))
        rows = [r for r, _ in cells]
        cols = [c for _, c in cells]
        if min(rows) == 0:          # touches the padded edge: the outside
            continue
        extent = max(max(rows) - min(rows) + 1, max(cols) - min(cols) + 1) * res
        loops += extent >= F.MIN_LOOP_OBSTACLE_M
    return loops


def random_layout(rng, size=60):
    free = np.zeros((size, size), dtype=bool)
    free[2:-2, 2:-2] = True
    for _ in range(rng.integers(1, 6)):
        r, c = rng.integers(2, size - 10, size=2)
        h, w = rng.integers(2, 26, size=2)
        free[r:r + h, c:c + w] = False
    return free


@pytest.mark.parametrize("seed", range(8))
def test_against_brute_force(seed):
    rng = np.random.default_rng(seed)
    free = random_layout(rng)
    res = 0.1
    f = grid_features(free, res)
    assert f.corridor_share == pytest.approx(corridor_share_ref(free, res), abs=1e-9)
    assert f.loops == loops_ref(free, res)
    assert f.area_m2 == pytest.approx(_largest(free).sum() * res ** 2)
