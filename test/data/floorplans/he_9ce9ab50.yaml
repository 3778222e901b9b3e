# he_9ce9ab50: a real floor plan converted by tools/floorplans.py (issue 15).
# Source: https://github.com/diesistdername/HouseExpo.git commit c84d5eb85c4cfb330a2af417a9ab86fb155312f7 path png/9ce9ab501a92ac343ab5f176545881c5.png (blob 75390033b3e3a710f538bf2cc090b2e7ecaafb7d).
# Licence: MIT (LICENSE of TeaganLi/HouseExpo, kept in the fork: Copyright (c) 2019 Tingguang Li); the layouts derive from SUNCG (Song et al. 2017).
# Cite: T. Li, D. Ho, C. Li, D. Zhu, C. Wang, M. Q.-H. Meng: HouseExpo: A Large-scale 2D Indoor Layout Dataset for Learning-based Algorithms on Mobile Robots, IROS 2020 (arXiv:1903.09845).
# No starts: the engine chooses them by seed (World.starts_for).
image: he_9ce9ab50.png
resolution: 0.05
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
mode: trinary
