#!/usr/bin/python3
"""Soak test (issue 7): many episodes on procedurally generated worlds (rooms, corridors, caves),
random robot counts and every strategy, through the in-process engine.

Every episode must either complete or say why not (max_time reached at some coverage; gave up
because every frontier left is blacklisted after aborted goals; or a world that cannot host that
many robots); an exception anywhere else is a crash and makes the script exit 1. Resident memory is printed after the first and the last episode (and its growth
per episode from a linear fit over the second half, where allocator caches are warm).
Run: source build/ws/devel/setup.bash && /usr/bin/python3 bench/soak.py [--episodes 200] [--seed 0]
"""
from __future__ import annotations

import argparse
import gc
import json
import sys
import time
import traceback
from collections import Counter
from pathlib import Path
from typing import Optional, Sequence

import numpy as np

from coexplore.allocation import strategy_names
from coexplore.errors import main_of
from coexplore.sim import Episode
from coexplore.sim.procedural import KINDS, random_grid
from coexplore.sim.world import World, WorldError

RESOLUTION = 0.05


def rss_mb() -> float:
    """Current resident set size of this process in MB."""
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    return float("nan")


def make_world(kind: str, seed: int, rng: np.random.Generator) -> World:
    side = rng.integers(240, 440, size=2)  # 12-22 m at 0.05 m
    grid = random_grid(kind, int(side[0]), int(side[1]), seed)
    return World(name=f"{kind}-{seed}", path=Path(f"<procedural {kind} seed {seed}>"), grid=grid,
                 resolution=RESOLUTION)


def _main(argv: Sequence[str]) -> Optional[int]:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=200)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--max-time", type=float, default=900.0)
    parser.add_argument("--json", help="write every episode's outcome to this file")
    args = parser.parse_args(argv)
    rng = np.random.default_rng(args.seed)
    strategies = strategy_names()
    kinds = list(KINDS)
    outcomes, rss = [], []
    crashes = 0
    t0 = time.perf_counter()
    for k in range(args.episodes):
        kind = kinds[k % len(kinds)]
        strategy = strategies[k % len(strategies)]
        n_robots = int(rng.integers(1, 9))
        seed = int(rng.integers(0, 2**31 - 1))
        record = {"episode": k, "kind": kind, "strategy": strategy, "n_robots": n_robots, "seed": seed}
        try:
            world = make_world(kind, seed, rng)
            result = Episode(world, strategy, n_robots, seed, max_time=args.max_time,
                             start_jitter=0.2, range_noise=0.01).run().summary()
            left = int(result.get("frontiers_left", 0))
            outcome = "max_time" if not result["completed"] else ("gave_up" if left else "completed")
            record.update(outcome=outcome, coverage=round(result["final_coverage"], 4),
                          t_complete=result["t_complete"], sim_time=result["sim_time"],
                          wall_time=round(result["wall_time"], 2))
            if outcome == "max_time":
                record["why"] = f"max_time {args.max_time:.0f} s reached at coverage {result['final_coverage']:.3f}"
            elif outcome == "gave_up":
                # Ended like allocator_node declares exploration_done: every frontier left is
                # blacklisted (its goals aborted: no path for the robot's footprint).
                record["why"] = (f"{left} frontiers left, all blacklisted after "
                                 f"{result.get('goals_aborted', '?')} aborted and "
                                 f"{result.get('goals_blacklisted', '?')} blacklisted goals, "
                                 f"coverage {result['final_coverage']:.3f}")
        except WorldError as e:  # a world too small or cramped for this team: reported, not a crash
            record.update(outcome="world_rejected", why=str(e))
        except Exception as e:  # noqa: BLE001 - the soak exists to find these
            crashes += 1
            record.update(outcome="crash", why=f"{type(e).__name__}: {e}", traceback=traceback.format_exc())
        outcomes.append(record)
        gc.collect()
        rss.append(rss_mb())
        extra = f" coverage {record.get('coverage')}" if "coverage" in record else ""
        print(f"[{k + 1:>3}/{args.episodes}] {kind:<9} {strategy:<12} N={n_robots} -> {record['outcome']}{extra}"
              f"{' (' + record['why'] + ')' if 'why' in record else ''}"
              f"  rss {rss[-1]:.0f} MB", flush=True)
    wall = time.perf_counter() - t0
    counts = Counter(o["outcome"] for o in outcomes)
    half = len(rss) // 2
    slope = float(np.polyfit(np.arange(half, len(rss)), rss[half:], 1)[0]) if len(rss) - half >= 2 else 0.0
    print(f"\nsoak: {args.episodes} episodes in {wall / 60:.1f} min: " + ", ".join(f"{v} {k}" for k, v in counts.items()))
    finished = [o["coverage"] for o in outcomes if o["outcome"] == "completed"]
    if finished:
        print(f"soak: completed episodes reached coverage {min(finished):.4f} at the lowest")
    print(f"soak: RSS after first episode {rss[0]:.0f} MB, after last {rss[-1]:.0f} MB, "
          f"trend over the second half {slope * 1024:+.1f} kB/episode")
    for o in outcomes:
        if o["outcome"] == "crash":
            print(f"CRASH episode {o['episode']}: {o['why']}\n{o['traceback']}", file=sys.stderr)
    if args.json:
        Path(args.json).write_text(json.dumps(outcomes, indent=1))
    return 1 if crashes else 0


main = main_of("bench/soak.py", _main)


if __name__ == "__main__":
    sys.exit(main())
