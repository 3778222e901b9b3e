# Footprint fixture 'detour' (test/data/make_footprint_fixtures.py; README.md)
image: detour.pgm
resolution: 0.05
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
starts:
  - [1.1, 2.55, 1.5708]
