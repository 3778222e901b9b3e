#!/usr/bin/python3
"""Speed of limited communication (issue 24, item 8). Prints numbers against the target; asserts
nothing.

Office, 5 robots, coexplore, whole ``Episode.run()`` calls: ``comm_range`` 10 m under
``coordination: decentralised`` and ``centralised``, and ``comm_range: inf`` (today's team) as
the reference, interleaved in one process (configuration after configuration within each round,
so a slow period of the shared machine hits all alike). Per configuration: simulated seconds per
CPU second of this process (``time.process_time``: the machine is shared, wall time is not this
process's), and the ratio of its CPU per simulated second to the reference's.
Target: decentralised at 10 m >= 60x real time per CPU second.

``--profile``: after the timed rounds, one decentralised run under cProfile, the top entries.

Run: source <ws>/devel/setup.bash && nice -n 19 /usr/bin/python3 bench/comm_speed.py
     [--seeds 3] [--repeats 2] [--range 10] [--model disc] [--profile]
"""
from __future__ import annotations

import argparse
import cProfile
import io
import pstats
import statistics
import sys
import time
from typing import Dict, List, Optional, Sequence, Tuple

from coexplore.errors import main_of
from coexplore.sim import Episode

TARGET = 60.0


def configurations(comm_range: float, model: str) -> List[Tuple[str, Dict]]:
    """(label, engine parameters) of the compared runs; the first is the reference."""
    limited = {"comm_range": comm_range, "comm_model": model}
    return [("inf (reference)", {}),
            (f"{comm_range:g} m centralised", dict(limited, coordination="centralised")),
            (f"{comm_range:g} m decentralised", dict(limited, coordination="decentralised"))]


def run_once(params: Dict, seed: int, robots: int, world: str) -> Tuple[float, float, Dict]:
    """(CPU seconds, simulated seconds, summary) of one whole episode."""
    episode = Episode(world, "coexplore", robots, seed, start_jitter=0.3, **params)
    cpu = time.process_time()
    result = episode.run()
    cpu = time.process_time() - cpu
    summary = result.summary()
    return cpu, float(summary["sim_time"]), summary


def _main(argv: Sequence[str]) -> Optional[int]:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--world", default="office")
    parser.add_argument("--robots", type=int, default=5)
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--repeats", type=int, default=2, help="rounds over every seed")
    parser.add_argument("--range", type=float, default=10.0, dest="comm_range")
    parser.add_argument("--model", default="disc", choices=("disc", "line_of_sight"))
    parser.add_argument("--profile", action="store_true", help="cProfile one decentralised run")
    args = parser.parse_args(argv)

    configs = configurations(args.comm_range, args.model)
    for _, params in configs:   # warm up: world preparation and achievable coverage are cached
        run_once(params, 0, args.robots, args.world)
    cpu: Dict[str, List[float]] = {label: [] for label, _ in configs}
    sim: Dict[str, List[float]] = {label: [] for label, _ in configs}
    last: Dict[str, Dict] = {}
    for _ in range(args.repeats):
        for seed in range(args.seeds):
            for label, params in configs:
                c, s, summary = run_once(params, seed, args.robots, args.world)
                cpu[label].append(c)
                sim[label].append(s)
                last[(label, seed)] = summary

    print(f"== {args.world}, {args.robots} robots, coexplore, comm_model {args.model}, "
          f"{args.seeds} seeds x {args.repeats} rounds (start_jitter 0.3) ==")
    print(f"{'configuration':<24} {'sim s':>8} {'CPU s':>8} {'sim s / CPU s':>14} "
          f"{'CPU/sim vs inf':>15} {'comm_fraction':>14} {'t_base_99':>10}")
    reference = sum(cpu[configs[0][0]]) / sum(sim[configs[0][0]])
    rates = {}
    for label, _ in configs:
        rate = sum(sim[label]) / sum(cpu[label])
        rates[label] = rate
        per_sim = sum(cpu[label]) / sum(sim[label])
        fractions = [last[(label, s)]["comm_fraction"] for s in range(args.seeds)]
        fractions = [f for f in fractions if f is not None]
        t99 = [last[(label, s)]["t_base_99"] for s in range(args.seeds)]
        t99 = [t for t in t99 if t is not None]
        print(f"{label:<24} {sum(sim[label]) / len(sim[label]):8.1f} "
              f"{sum(cpu[label]) / len(cpu[label]):8.3f} {rate:13.1f}x "
              f"{per_sim / reference:14.2f}x "
              f"{statistics.mean(fractions) if fractions else float('nan'):14.3f} "
              f"{statistics.median(t99) if t99 else float('nan'):10.1f}")
    decentral = configs[2][0]
    print(f"decentralised / centralised CPU per sim s: "
          f"{rates[configs[1][0]] / rates[decentral]:.2f}x; decentralised "
          f"{rates[decentral]:.1f}x real time per CPU second (target >= {TARGET:g}x: "
          f"{'met' if rates[decentral] >= TARGET else 'NOT met'})")

    if args.profile:
        profiler = cProfile.Profile()
        episode = Episode(args.world, "coexplore", args.robots, 0, start_jitter=0.3,
                          **configs[2][1])
        profiler.enable()
        episode.run()
        profiler.disable()
        out = io.StringIO()
        pstats.Stats(profiler, stream=out).sort_stats("cumulative").print_stats(30)
        print(out.getvalue())


main = main_of("bench/comm_speed.py", _main)


if __name__ == "__main__":
    sys.exit(main())
