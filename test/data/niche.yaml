# Footprint fixture 'niche' (test/data/make_footprint_fixtures.py; README.md)
image: niche.pgm
resolution: 0.05
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
starts:
  - [0.6, 0.6, 0.0]
