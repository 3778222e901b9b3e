#!/usr/bin/env python3
"""Time per assignment of every allocation strategy (issue 3 benchmark).

Sizes: N=5 robots x M=200 frontiers and N=50 x M=3000. Targets for the Hungarian strategies
(coexplore, co122, co122_repo, nextfrontier): <= 1 ms and <= 25 ms. Prints the median and the
95th percentile of the wall time of ``Strategy.assign`` (validation and cost included) in ms.

    /usr/bin/python3 bench/allocation_bench.py [--repeats 50] [--seed 0]
"""
from __future__ import annotations

import argparse
import os
import sys
import time
from typing import Optional, Sequence

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "src"))

from coexplore.allocation import get_strategy, strategy_names  # noqa: E402
from coexplore.errors import main_of

HUNGARIAN = ("coexplore", "co122", "co122_repo", "nextfrontier")
CASES = ((5, 200, 1.0), (50, 3000, 25.0))


def make_problem(n: int, m: int, rng: np.random.Generator):
    """Robots and frontier goals scattered over a 40 m square; distances 1-1.5x straight line,
    5 % unreachable."""
    robot_xy = rng.uniform(0, 40, (n, 2))
    frontier_xy = rng.uniform(0, 40, (m, 2))
    straight = np.hypot(*(robot_xy[:, None, :] - frontier_xy[None, :, :]).transpose(2, 0, 1))
    D = straight * rng.uniform(1.0, 1.5, (n, m)) / 0.05  # cells
    D[rng.random((n, m)) < 0.05] = np.inf
    sizes = rng.integers(10, 400, m)
    return D, sizes, robot_xy, frontier_xy


def time_strategy(name: str, problem, repeats: int, seed: int):
    D, sizes, robot_xy, frontier_xy = problem
    strategy = get_strategy(name)
    strategy.assign(D, sizes, seed, robot_xy=robot_xy, frontier_xy=frontier_xy)  # warm-up
    samples = []
    for k in range(repeats):
        start = time.perf_counter()
        strategy.assign(D, sizes, seed + k, robot_xy=robot_xy, frontier_xy=frontier_xy)
        samples.append((time.perf_counter() - start) * 1e3)
    return float(np.median(samples)), float(np.percentile(samples, 95))


def _main(argv: Sequence[str]) -> Optional[int]:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=50)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    rng = np.random.default_rng(args.seed)
    failed = []
    print(f"{'strategy':<14}{'N':>4}{'M':>6}{'median ms':>11}{'p95 ms':>9}  target")
    for n, m, target in CASES:
        problem = make_problem(n, m, rng)
        repeats = args.repeats if m < 1000 else max(5, args.repeats // 5)
        for name in strategy_names():
            median, p95 = time_strategy(name, problem, repeats, args.seed)
            verdict = ""
            if name in HUNGARIAN:
                verdict = f"<= {target:g} ms " + ("ok" if median <= target else "MISSED")
                if median > target:
                    failed.append((name, n, m))
            print(f"{name:<14}{n:>4}{m:>6}{median:>11.3f}{p95:>9.3f}  {verdict}")
    if failed:
        print("targets missed:", failed)
    return 0


main = main_of("bench/allocation_bench.py", _main)


if __name__ == "__main__":
    sys.exit(main())
