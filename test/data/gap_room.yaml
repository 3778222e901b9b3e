# Footprint fixture 'gap_room' (test/data/make_footprint_fixtures.py; README.md)
image: gap_room.pgm
resolution: 0.05
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
starts:
  - [1.5, 2.5, 0.0]
