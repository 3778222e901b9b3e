#!/usr/bin/python3
"""Writes the footprint fixtures of test/python/test_footprint_reachability.py (issue 16), at
0.05 m/cell for a robot of radius 0.18 m (a 0.36 m disc); see test/data/README.md.

- ``gap_room``: two rooms divided by a thin wall with a 0.30 m gap: the right room can be seen
  through the gap, never entered.
- ``niche``: a room with a 0.25 m wide, 2 m deep niche in its top wall, far from the start, so
  the niche is first seen at a grazing angle and its end is a frontier the disc cannot reach.
- ``detour``: a corridor behind a wall with a 0.25 m slit right next to the start: through the
  slit it is 1 m away in free space, around the wall 12 m for the disc.
- ``grazing_doorway`` (issue 25's false done): a 9 x 8.3 m room whose only exit is a 0.45 m
  doorway at the left end of its bottom wall, and a 6.3 x 3.25 m room behind it; four robots
  start near the top-right, facing down-left, so the doorway is seen only at a grazing angle and
  leaves a 9-cell diagonal frontier, one cell below ``min_frontier_size`` (10 cells). The layout
  is the start room and doorway of the HouseExpo plan he_c4513f5d (bench/splits.yaml, a test
  house) drawn as rectangles, with its reproducer's starts (4 robots, seed 0).

Run: /usr/bin/python3 test/data/make_footprint_fixtures.py (deterministic; rewrites the files).
"""
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
RES = 0.05


def walls(h: int, w: int) -> np.ndarray:
    g = np.zeros((h, w), dtype=np.int8)
    g[:2, :] = g[-2:, :] = 100
    g[:, :2] = g[:, -2:] = 100
    return g


def gap_room() -> tuple:
    g = walls(100, 180)                 # 5 x 9 m
    g[:, 90:92] = 100                   # a 0.1 m wall ...
    g[47:53, 90:92] = 0                 # ... with a 0.3 m gap
    return g, [(1.5, 2.5, 0.0)]


def niche() -> tuple:
    g = walls(110, 160)                 # 5.5 x 8 m
    g[60:, :] = 100                     # room rows 2..59 (2.9 m), the niche goes up from it
    g[60:100, 140:145] = 0              # 0.25 m wide, 2 m deep, near the right end
    return g, [(0.6, 0.6, 0.0)]


def detour() -> tuple:
    g = walls(120, 160)                 # 6 x 8 m
    g[58:62, :140] = 100                # a wall across, open at its right end (cols 140..157)
    g[58:62, 20:25] = 0                 # a 0.25 m slit right above the start
    return g, [(1.1, 2.55, 1.5708)]


def grazing_doorway() -> tuple:
    g = np.full((241, 189), 100, dtype=np.int8)   # 9.45 x 12.05 m of wall
    g[70:236, 5:186] = 0                # the start room (rows 70..235: 8.3 m, cols 5..185: 9 m)
    g[67:70, 59:68] = 0                 # a 0.15 m wall with a 0.45 m doorway at its left end
    g[2:67, 59:186] = 0                 # the room behind it
    yaw = -1.1539877056062018
    return g, [(8.225, 7.625, yaw), (8.225, 6.625, yaw), (8.225, 8.625, yaw), (7.225, 7.625, yaw)]


def write(name: str, grid: np.ndarray, starts) -> None:
    h, w = grid.shape
    # map_server convention: row 0 of the image is the top of the map (the grid's last row).
    image = np.where(grid >= 65, 0, 254).astype(np.uint8)[::-1]
    with open(HERE / f"{name}.pgm", "wb") as fh:
        fh.write(f"P5\n{w} {h}\n255\n".encode())
        fh.write(image.tobytes())
    lines = [f"# Footprint fixture '{name}' (test/data/make_footprint_fixtures.py; README.md)",
             f"image: {name}.pgm", f"resolution: {RES}", "origin: [0.0, 0.0, 0.0]", "negate: 0",
             "occupied_thresh: 0.65", "free_thresh: 0.196", "starts:"]
    lines += [f"  - [{x}, {y}, {yaw}]" for x, y, yaw in starts]
    (HERE / f"{name}.yaml").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    for name, make in (("gap_room", gap_room), ("niche", niche), ("detour", detour),
                       ("grazing_doorway", grazing_doorway)):
        write(name, *make())
