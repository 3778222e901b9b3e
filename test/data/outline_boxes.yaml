# Test fixture (test/python/test_explorable.py): furniture drawn as 1-pixel outlines, 7 x 5 m at
# 0.05 m; made by make_outline_boxes.py.
image: outline_boxes.pgm
resolution: 0.05
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
starts:
  - [3.0, 4.5, 0.0]
  - [3.5, 4.5, 0.0]
