# Test fixture for test/python/test_world.py (8 x 6 cells of 0.5 m).
image: tiny_world.pgm
resolution: 0.5
origin: [-1.0, 2.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
starts:
  - [-0.25, 2.75, 0.0]
  - [0.25, 3.25, 1.57]
