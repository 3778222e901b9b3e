#!/usr/bin/python3
"""Real-time factor of a headless lockstep ROS run next to the in-process engine's.

Runs ``roslaunch coexplore sim.launch headless:=true`` (lockstep, as fast as possible) on its own
ROS master and the same episode with ``coexplore.sim.Episode`` in-process, and prints for each:
sim time, wall time, real-time factor (sim / wall) and T_complete. For the ROS run two wall
times are given: the run itself (the recorder's ``wall_time``: from the first team map to the
end) and the whole launch (node start-up and shut-down included).

    source build/ws/devel/setup.bash
    /usr/bin/python3 bench/ros_rtf_bench.py [--world office] [--robots 3] [--strategy coexplore]
                                            [--seed 0] [--repeats 3]

Target (issue 5): ROS run >= 10x real time on office with 3 robots.
"""
from __future__ import annotations

import argparse
import os
import socket
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Optional, Sequence

from coexplore.errors import main_of
from coexplore.evaluation.summary_check import check_summary


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("localhost", 0))
        return s.getsockname()[1]


def ros_run(args, out: Path) -> dict:
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI=f"http://localhost:{port}",
               ROS_HOME=str(out.parent / "ros_home"))
    argv = ["roslaunch", "-p", str(port), "coexplore", "sim.launch", "headless:=true",
            f"world:={args.world}", f"robots:={args.robots}", f"strategy:={args.strategy}",
            f"seed:={args.seed}", f"results_dir:={out}"]
    start = time.perf_counter()
    with open(out.parent / f"{out.name}.log", "w") as log:
        code = subprocess.run(argv, env=env, stdout=log, stderr=subprocess.STDOUT,
                              timeout=args.timeout).returncode
    launch_wall = time.perf_counter() - start
    log = out.parent / f"{out.name}.log"
    if code != 0:
        raise RuntimeError(f"sim.launch failed (exit {code}); see {log}")
    try:   # roslaunch exits 0 whatever its nodes did: the summary decides
        summary = check_summary(out)
    except ValueError as exc:
        raise RuntimeError(f"sim.launch ended without a valid summary: {exc}; see {log}") from None
    summary["launch_wall"] = launch_wall
    return summary


def engine_run(args) -> dict:
    from coexplore.sim.engine import Episode
    episode = Episode(args.world, strategy=args.strategy, n_robots=args.robots, seed=args.seed)
    start = time.perf_counter()
    summary = episode.run().summary()
    summary["launch_wall"] = time.perf_counter() - start
    return summary


def _main(argv: Sequence[str]) -> Optional[int]:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--world", default="office")
    parser.add_argument("--robots", type=int, default=3)
    parser.add_argument("--strategy", default="coexplore")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--timeout", type=float, default=600.0, help="wall s per ROS run")
    args = parser.parse_args(argv)

    root = Path(tempfile.mkdtemp(prefix="ros_rtf_bench_"))
    ros = [ros_run(args, root / f"run{k}") for k in range(args.repeats)]
    engine = [engine_run(args) for _ in range(args.repeats)]

    def row(name, runs, wall_key):
        sim = runs[0]["sim_time"]
        walls = [r[wall_key] for r in runs]
        wall = statistics.median(walls)
        print(f"{name:34s} {sim:8.1f} {wall:9.2f} {sim / wall:8.1f}x   "
              f"{runs[0]['t_complete']}  (wall min {min(walls):.2f}, max {max(walls):.2f})")

    print(f"{args.world}, {args.robots} robots, {args.strategy}, seed {args.seed}; "
          f"median of {args.repeats}")
    print(f"{'driver':34s} {'sim [s]':>8s} {'wall [s]':>9s} {'RTF':>9s}   T_complete")
    row("ROS lockstep, run (recorder)", ros, "wall_time")
    row("ROS lockstep, whole launch", ros, "launch_wall")
    row("in-process engine (Episode.run)", engine, "launch_wall")
    same = all(r["t_complete"] == engine[0]["t_complete"] for r in ros)
    print(f"T_complete identical across drivers and repeats: {same}")
    cycles = [r["cycle_ms_p50"] for r in ros if r.get("cycle_ms_p50") is not None]
    if cycles:
        print(f"ROS planning cycle (map in -> assignment out), median p50: "
              f"{statistics.median(cycles):.1f} ms")
    return 0 if same else 1


main = main_of("bench/ros_rtf_bench.py", _main)


if __name__ == "__main__":
    sys.exit(main())
