# Footprint fixture 'grazing_doorway' (test/data/make_footprint_fixtures.py; README.md)
image: grazing_doorway.pgm
resolution: 0.05
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
starts:
  - [8.225, 7.625, -1.1539877056062018]
  - [8.225, 6.625, -1.1539877056062018]
  - [8.225, 8.625, -1.1539877056062018]
  - [7.225, 7.625, -1.1539877056062018]
