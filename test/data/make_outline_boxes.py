"""Writes outline_boxes.pgm: a 7 x 5 m room whose furniture is drawn as 1-pixel outlines, as in
Stage's bitmaps and many SLAM maps (issue 10, item 6). Two hollow diamonds (diagonal 1-pixel
lines: 8-connectivity leaks through their diagonal pixel gaps into insides no ray can reach), a
hollow axis-aligned box (closed under either connectivity) and a free stretch of the top map edge
(the map edge is a wall for rays as for motion). Run: python3 make_outline_boxes.py"""
from pathlib import Path

import numpy as np

H, W = 100, 140
FREE, WALL = 254, 0


def outline_boxes() -> np.ndarray:
    img = np.full((H, W), FREE, dtype=np.uint8)
    img[0, :] = img[-1, :] = img[:, 0] = img[:, -1] = WALL
    img[0, 60:100] = FREE                       # the first image row (the map's top edge) open
    rows, cols = np.mgrid[0:H, 0:W]
    for (r, c, k) in ((50, 75, 15), (25, 115, 9)):
        img[np.abs(rows - r) + np.abs(cols - c) == k] = WALL
    img[15:36, 15:36] = WALL                    # a hollow box: 1-pixel outline
    img[16:35, 16:35] = FREE
    return img


if __name__ == "__main__":
    img = outline_boxes()
    out = Path(__file__).with_name("outline_boxes.pgm")
    with out.open("wb") as f:
        f.write(b"P5\n# coexplore test fixture (make_outline_boxes.py)\n%d %d\n255\n" % (W, H))
        f.write(img.tobytes())
    print(out)
