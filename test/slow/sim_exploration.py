#!/usr/bin/python3
"""Slow exploration check (issue 4): every shipped world explored to coverage >= 0.99 before
max_time, across strategies, team sizes and seeds. Exit code 1 if any run falls short.

The default `make test` runs a light version (test/python/test_sim_engine.py: 3 robots, seed 0,
coexplore and nearest). This one runs, by default, every registered strategy with 3 robots on
seeds 0-2 (72 runs); ``--full`` adds 2, 4 and 5 robots and seeds 0-4 (480 runs, the paper's
configurations); ``--paper`` uses bench/paper.yaml's randomness (start jitter 0.3 m / 0.5 rad
and 0.01 m range noise), so seeds differ.

Run: source <ws>/devel/setup.bash && /usr/bin/python3 test/slow/sim_exploration.py [--full]
     [--workers 2] [--worlds maze office] [--strategies coexplore nearest]
"""
from __future__ import annotations

import argparse
import itertools
import multiprocessing
import sys
import time

COVERAGE = 0.99


def run_one(job):
    world, strategy, robots, seed, params = job
    from coexplore.sim import Episode
    s = Episode(world, strategy, robots, seed, **params).run().summary()
    return job[:4], s["completed"], s["final_coverage"], s["t_complete"], s["t_99"], s["wall_time"]


def main() -> int:
    from coexplore.allocation import strategy_names
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--full", action="store_true", help="2-5 robots and seeds 0-4")
    parser.add_argument("--worlds", nargs="+", default=["maze", "office", "open"])
    parser.add_argument("--strategies", nargs="+", default=None,
                        help="default: every registered strategy")
    parser.add_argument("--robots", nargs="+", type=int, default=None)
    parser.add_argument("--seeds", type=int, default=None, help="number of seeds")
    parser.add_argument("--paper", action="store_true",
                        help="start_jitter=0.3, start_yaw_jitter=0.5, range_noise=0.01")
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    strategies = args.strategies or strategy_names()
    robots = args.robots or ([2, 3, 4, 5] if args.full else [3])
    seeds = range(args.seeds if args.seeds is not None else (5 if args.full else 3))
    params = {"start_jitter": 0.3, "start_yaw_jitter": 0.5, "range_noise": 0.01} if args.paper else {}
    jobs = [(w, s, n, k, params) for w, s, n, k in itertools.product(args.worlds, strategies, robots, seeds)]
    print(f"{len(jobs)} runs on {args.workers} workers", flush=True)
    start = time.perf_counter()
    failures = []
    with multiprocessing.Pool(args.workers) as pool:
        for key, completed, coverage, t_complete, t_99, wall in pool.imap(run_one, jobs):
            ok = completed and coverage >= COVERAGE
            line = (f"{'ok  ' if ok else 'FAIL'} {key[0]:7s} {key[1]:13s} robots {key[2]} seed {key[3]}: "
                    f"coverage {coverage:.4f}, t_99 {t_99}, t_complete {t_complete}, wall {wall:.1f} s")
            print(line, flush=True)
            if not ok:
                failures.append(line)
    print(f"{len(jobs) - len(failures)}/{len(jobs)} runs reached coverage >= {COVERAGE} and completed "
          f"({time.perf_counter() - start:.0f} s)")
    for line in failures:
        print(line)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
