#!/usr/bin/python3
"""What navigation among teammates costs (issue 10 item 5). Prints numbers; asserts nothing.

Office, 5 robots, coexplore, start jitter 0.3 (as sim_bench's engine benchmark), whole episodes
under ``fidelity=ideal`` and ``stage``, interleaved seed by seed, in one process. Reports CPU time
(``time.process_time``: the machine is shared, wall time is not this process's) per episode and
per simulated second, the ratio stage / ideal (target: stage <= 1.5x ideal, sim_bench's criterion
for all of stage), and under stage the CPU spent in the teammate parts: perception
(``Traffic.perceive``), the yield protocol (``Traffic.coordinate``), conflict checks
(``Navigator._conflict``), detours (``Navigator.find_detour``) and the planner calls by kind.

Run: source <ws>/devel/setup.bash && /usr/bin/python3 bench/navigation_bench.py [--seeds N] [--repeats R]
"""
from __future__ import annotations

import argparse
import collections
import functools
import sys
import time
from typing import Optional, Sequence

from coexplore.errors import main_of
from coexplore.sim import Episode
from coexplore.sim import navigation, simulator, traffic

TIMED = collections.defaultdict(float)
CALLS = collections.Counter()


def _timed(cls, name: str) -> None:
    """Wraps ``cls.name`` to add its CPU time to TIMED[name]."""
    inner = getattr(cls, name)

    @functools.wraps(inner)
    def wrapper(*args, **kwargs):
        t0 = time.process_time()
        try:
            return inner(*args, **kwargs)
        finally:
            TIMED[name] += time.process_time() - t0
            CALLS[name] += 1
    setattr(cls, name, wrapper)


class _CountingPlanner:
    """The simulator's planner, counting calls by kind (direct / around teammates) and CPU."""

    def __init__(self, inner) -> None:
        self.inner = inner

    def plan(self, *args, **kwargs):
        discs = kwargs.get("obstacles")
        kind = "plan direct" if discs is None or not (discs[:, 2] > 0).any() else "plan around"
        t0 = time.process_time()
        out = self.inner.plan(*args, **kwargs)
        TIMED[kind] += time.process_time() - t0
        CALLS[kind] += 1
        return out

    def __getattr__(self, name):
        return getattr(self.inner, name)


def _main(argv: Sequence[str]) -> Optional[int]:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--repeats", type=int, default=2)
    args = ap.parse_args(argv)
    for cls, name in ((traffic.Traffic, "perceive"), (traffic.Traffic, "coordinate"),
                      (navigation.Navigator, "_conflict"), (navigation.Navigator, "find_detour")):
        _timed(cls, name)
    init = simulator.Simulator.__init__

    def counting_init(self, *a, **k):
        init(self, *a, **k)
        self.planner = _CountingPlanner(self.planner)
    simulator.Simulator.__init__ = counting_init

    totals = {f: [0.0, 0.0, 0] for f in ("ideal", "stage")}
    parts = {}
    print("== navigation among teammates: office, 5 robots, coexplore (CPU time) ==")
    for rep in range(args.repeats):
        for seed in range(args.seeds):
            for fidelity in ("ideal", "stage"):
                TIMED.clear()
                CALLS.clear()
                t0 = time.process_time()
                s = Episode("office", "coexplore", 5, seed, start_jitter=0.3,
                            fidelity=fidelity).run().summary()
                cpu = time.process_time() - t0
                t = totals[fidelity]
                t[0] += cpu
                t[1] += s["sim_time"]
                t[2] += 1
                if rep == 0:
                    print(f"seed {seed} {fidelity:5s}: {cpu:6.2f} s CPU, t_complete {s['t_complete']}, "
                          f"robot_blocks {s.get('robot_blocks')}")
                if fidelity == "stage":
                    for k, v in TIMED.items():
                        parts.setdefault(k, [0.0, 0])
                        parts[k][0] += v
                        parts[k][1] += CALLS[k]
    ideal, stage = totals["ideal"], totals["stage"]
    for name, (cpu, sim, n) in totals.items():
        print(f"{name:5s}: {cpu / n:6.2f} s CPU per episode, {1000 * cpu / sim:6.2f} ms CPU per sim s "
              f"({n} episodes)")
    print(f"stage / ideal: {stage[0] / ideal[0]:.2f}x per episode, "
          f"{(stage[0] / stage[1]) / (ideal[0] / ideal[1]):.2f}x per sim s (target <= 1.5x)")
    print("stage, teammate parts (CPU per episode, share of stage's CPU):")
    for name in ("perceive", "coordinate", "_conflict", "find_detour", "plan around", "plan direct"):
        cpu, calls = parts.get(name, (0.0, 0))
        print(f"  {name:12s} {cpu / stage[2] * 1000:8.1f} ms  {100 * cpu / stage[0]:5.1f} %  "
              f"({calls // stage[2]} calls)")


main = main_of("bench/navigation_bench.py", _main)


if __name__ == "__main__":
    sys.exit(main())
