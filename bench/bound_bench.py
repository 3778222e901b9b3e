#!/usr/bin/python3
"""Bound benchmark (issue 14): how long ``coexplore bound`` takes on the shipped worlds.

For each shipped world (3 robots, the paper protocol's parameters, seed 0) it times, in one
process: the robot region, the C++ path-length bound (``PathLengthBound.compute``, both layers),
the line-of-sight refinement (``minimum_in_sight`` per cell tested), the whole ``lower_bound``
and the full-knowledge reference ``reference`` (cover + routes + the simulated drive), and, for
scale, one single-source wavefront ``distance_field`` of the engine on the same world (the ratio
"bound / wavefront" says what the proof costs over the planner's own distance). Prints numbers;
asserts nothing.

Run: source <ws>/devel/setup.bash && nice /usr/bin/python3 bench/bound_bench.py
"""
from __future__ import annotations

import argparse
import sys
import time
from typing import Optional, Sequence

import numpy as np

from coexplore import _core
from coexplore.errors import main_of
from coexplore.evaluation.bounds import BLOCK_SIZE, lower_bound, robot_region
from coexplore.evaluation.reference import reference
from coexplore.frontiers import distance_field
from coexplore.sim.params import V1_BEHAVIOUR, SimParams
from coexplore.sim.preparation import prepare_run

PARAMS = {"max_time": 1200, "start_jitter": 0.3, "start_yaw_jitter": 0.5, "range_noise": 0.01,
          **V1_BEHAVIOUR}


def _main(argv: Sequence[str]) -> Optional[int]:
    argparse.ArgumentParser(description=__doc__.splitlines()[0]).parse_args(argv)
    p = SimParams.from_overrides(PARAMS)
    print(f"{'world':8s} {'cells':>7s} {'region':>7s} {'paths':>7s} {'wavefront':>9s} "
          f"{'ratio':>6s} {'sight/cell':>10s} {'t_lb':>6s} {'lower':>6s} {'t_ref':>6s} "
          f"{'ref':>6s} {'lb wall':>8s}")
    for name in ("maze", "office", "open"):
        run = prepare_run(name, 3, 0, p)
        world, starts = run.world, run.starts
        t0 = time.process_time()
        robot = robot_region(world, p.robot_radius - 0.002)
        t1 = time.process_time()
        res = world.resolution
        src = np.array([[s[0] / res, s[1] / res] for s in starts])
        drive, _ = _core.PathLengthBound(BLOCK_SIZE).compute(robot, world.free_mask, src)
        t2 = time.process_time()
        grid = np.ascontiguousarray(np.where(world.free_mask, 0, 100).astype(np.int8))
        distance_field(grid, np.array([world.cell_of(*starts[0][:2])]))
        t3 = time.process_time()
        cells = np.flatnonzero(world.free_mask)[::400]
        _core.minimum_in_sight(~world.free_mask, drive, cells, p.lidar_range_max / res, 1.6)
        t4 = time.process_time()
        lb = lower_bound(world, starts, p)
        t5 = time.process_time()
        ref = reference(world, starts, p, seed=0)
        t6 = time.process_time()
        wall = lb.wall_time
        print(f"{name:8s} {world.free_mask.sum():7d} {t1 - t0:6.2f}s {t2 - t1:6.2f}s "
              f"{t3 - t2:8.3f}s {(t2 - t1) / (t3 - t2):6.0f} {(t4 - t3) / len(cells) * 1e3:8.2f}ms "
              f"{lb.t_lb:6.1f} {t5 - t4:5.1f}s {ref['t_ref']:6.1f} {t6 - t5:5.1f}s {wall:7.1f}s")


main = main_of("bench/bound_bench.py", _main)


if __name__ == "__main__":
    sys.exit(main())
