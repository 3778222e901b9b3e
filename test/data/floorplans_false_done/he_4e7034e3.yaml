# he_4e7034e3: a real floor plan converted by tools/floorplans.py (issue 15).
# Source: https://github.com/diesistdername/HouseExpo.git commit c84d5eb85c4cfb330a2af417a9ab86fb155312f7 path png/4e7034e3b1d9ca9ea7abec588c4efffb.png (blob acd5481cd6ac448dd914c9fe0648d663711426ff).
# Licence: MIT (LICENSE of TeaganLi/HouseExpo, kept in the fork: Copyright (c) 2019 Tingguang Li); the layouts derive from SUNCG (Song et al. 2017).
# Cite: T. Li, D. Ho, C. Li, D. Zhu, C. Wang, M. Q.-H. Meng: HouseExpo: A Large-scale 2D Indoor Layout Dataset for Learning-based Algorithms on Mobile Robots, IROS 2020 (arXiv:1903.09845).
# No starts: the engine chooses them by seed (World.starts_for).
image: he_4e7034e3.png
resolution: 0.05
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
mode: trinary
