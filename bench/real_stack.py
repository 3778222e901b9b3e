#!/usr/bin/python3
"""coexplore vs explore_lite on the real ROS stack (issue 21; docs/results/real_stack.md).

Every run is one ``roslaunch coexplore real_stack_sim.launch`` (sim_node as the robots' driver,
per robot SLAM + move_base from upstream, the team map, the explorer, recorder_node), on its own
ROS master port and ROS_HOME, one at a time or ``--jobs`` at once (the runs are CPU-bound:
move_base's 10 Hz loop and SLAM must keep up with the simulator's clock; each run's sim/wall
and move_base's missed control loops in run.json say whether they did). Configurations are the cross product of ``--worlds``,
``--robots``, ``--explorers`` and ``--seeds``, seed-major (every configuration gets seed 0 before
any gets seed 1, so a table cut short by time has the same seeds everywhere). Each run leaves
the recorder's ``summary.json`` (coverage against the world's ground truth) in
``--out-dir/<world>_<explorer>_<N>robots_seed<S>/`` (``_<slam>`` / ``_merge_<map_merge>``
appended off the default stack, gmapping + multirobot_map_merge); the script adds ``run.json`` there: the
command, the wall time, move_base's aborted goals and missed control loops (from rosout.log),
the jobs that ran alongside, and the CPU
seconds of each of our nodes (sim_node, map_merge_node, frontier_node, allocator_node,
recorder_node) and of the upstream ones (sampled from /proc while the run goes).

Timing rule: a run below ``--min-sim-wall`` (0.92) or whose move_base missed more than
``--max-missed`` (5 %) of its control loops did not keep up with the clock; it is moved to
``--out-dir/rejected/`` and rerun (``--reruns``; a last attempt that still breaks the rule stays,
its ``timing_fault`` shown in the table). The table's false done is the recorder's
(``summary.json``'s ``false_done``).

A configuration already present in ``--out-dir`` (a ``run.json``) is not run again, so the
script resumes. ``--table FILE`` writes the Markdown table of every run found in ``--out-dir``.

Needs navigation, slam_gmapping (or slam_toolbox) and m-explore built and sourced before this
package's workspace (tools/realstack/; ``rospack find move_base`` must work):
  source /work/realstack/ws/devel/setup.bash
  source build/ws/devel/setup.bash --extend
  nice /usr/bin/python3 bench/real_stack.py --out-dir build/real_stack \\
      --worlds office maze --robots 2 3 --explorers coexplore explore_lite --seeds 0 1 2 3 4 \\
      --table docs/results/real_stack_runs.md
"""
from __future__ import annotations

import argparse
import json
import math
import os
import re
import signal
import socket
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Dict, List, Optional, Sequence

from coexplore.errors import main_of

from coexplore.evaluation import false_done

#: processes whose CPU time a run reports, by what their command line contains
NODES = {
    "sim_node": "coexplore/sim_node", "map_merge_node": "coexplore/map_merge_node",
    "frontier_node": "coexplore/frontier_node", "allocator_node": "coexplore/allocator_node",
    "recorder_node": "coexplore/recorder_node", "move_base": "move_base/move_base",
    "slam": "slam_gmapping", "slam_toolbox": "async_slam_toolbox_node",
    "multirobot_map_merge": "multirobot_map_merge/map_merge", "explore_lite": "explore_lite/explore",
}
#: "CPU ours": coexplore's nodes in the graph (sim_node and recorder_node are the test rig)
OURS = ("map_merge_node", "frontier_node", "allocator_node")
CLK_TCK = os.sysconf("SC_CLK_TCK")


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("localhost", 0))
        return s.getsockname()[1]


def process_cpu(pids_seen: Dict[int, tuple], run_mark: str) -> None:
    """Samples utime + stime of this run's processes (their command line holds the run's log
    folder, ``run_mark``: the machine may run other ROS graphs) that name a node of NODES."""
    for entry in os.scandir("/proc"):
        if not entry.name.isdigit():
            continue
        try:
            cmd = Path(entry.path, "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
            fields = Path(entry.path, "stat").read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        for name, needle in NODES.items():
            if needle in cmd and "__name:=" in cmd and run_mark in cmd:
                cpu = (int(fields[11]) + int(fields[12])) / CLK_TCK
                pids_seen[int(entry.name)] = (name, cpu)
                break


#: the stack of the table's main runs; a run on another SLAM or merge has them in its folder name
DEFAULT_SLAM, DEFAULT_MAP_MERGE = "gmapping", "multirobot_map_merge"


def run_name(world: str, robots: int, explorer: str, seed: int, args) -> str:
    """A run's folder: ``<world>_<explorer>_<N>robots_seed<S>``, with ``_<slam>`` and
    ``_merge_<map_merge>`` appended when they are not the defaults (so a slam_toolbox run never
    takes, or is skipped for, the gmapping run of the same configuration)."""
    name = f"{world}_{explorer}_{robots}robots_seed{seed}"
    if args.slam != DEFAULT_SLAM:
        name += f"_{args.slam}"
    if args.map_merge != DEFAULT_MAP_MERGE:
        name += f"_merge_{args.map_merge}"
    return name


def run_one(world: str, robots: int, explorer: str, seed: int, args, out: Path) -> dict:
    out = out.resolve()   # roslaunch runs the nodes in $ROS_HOME: a relative results_dir lands there
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI=f"http://localhost:{port}",
               ROS_LOG_DIR=str(out / "logs"), ROS_HOME=str(out / "ros_home"))
    cmd = ["roslaunch", "-p", str(port), "coexplore", "real_stack_sim.launch",
           f"world:={world}", f"robots:={robots}", f"explorer:={explorer}", f"seed:={seed}",
           f"slam:={args.slam}", f"map_merge:={args.map_merge}", f"results_dir:={out}",
           f"max_time:={args.max_time}", f"idle_timeout:={args.idle_timeout}",
           f"realtime_factor:={args.realtime_factor}"]
    out.mkdir(parents=True, exist_ok=True)
    log = open(out / "launch.log", "wb")
    wall0 = time.monotonic()
    proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, env=env,
                            start_new_session=True)
    cpu: Dict[int, tuple] = {}
    deadline = wall0 + args.wall_limit
    while proc.poll() is None:
        process_cpu(cpu, str(out / "logs"))
        if time.monotonic() > deadline:
            os.killpg(proc.pid, signal.SIGINT)
            try:
                proc.wait(30)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
            break
        time.sleep(2.0)
    wall = time.monotonic() - wall0
    log.close()
    per_node: Dict[str, float] = {}
    for name, value in cpu.values():
        per_node[name] = per_node.get(name, 0.0) + value
    record = {"command": " ".join(cmd), "wall_time": wall, "returncode": proc.returncode,
              "cpu_s": per_node, "cpu_ours_s": sum(per_node.get(n, 0.0) for n in OURS),
              "world": world, "robots": robots, "explorer": explorer, "seed": seed,
              "slam": args.slam, "map_merge": args.map_merge, "code": code_version()}
    (out / "run.json").write_text(json.dumps(record, indent=1))
    return record


def code_version() -> Optional[str]:
    """The checkout's commit (``git describe --always --dirty``) the run ran from, if known."""
    try:
        return subprocess.run(["git", "describe", "--always", "--dirty"], cwd=Path(__file__).parent,
                              capture_output=True, text=True, check=True, timeout=10).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return None


def move_base_count(run_dir: Path, words: str) -> Optional[int]:
    """How often any robot's move_base logged ``words`` (a regex) in the run's rosout.log."""
    total, found = 0, False
    for path in (run_dir / "logs").rglob("rosout.log"):
        found = True
        total += len(re.findall(r"/robot_\d+/move_base .*" + words,
                                path.read_text(errors="replace")))
    return total if found else None


def aborted_goals(run_dir: Path) -> Optional[int]:
    """Goals move_base ABORTED, counted from its own words in the run's rosout.log ("Aborting
    because a valid plan / control could not be found ...", "... oscillating ...")."""
    return move_base_count(run_dir, "Aborting because")


def missed_control_loops(run_dir: Path) -> Optional[int]:
    """move_base's "Control loop missed its desired rate": the run did not keep up with the clock."""
    return move_base_count(run_dir, "Control loop missed its desired rate")


#: move_base's controller_frequency (config/move_base.yaml), Hz of sim time
CONTROLLER_HZ = 10.0


def timing_fault(rec: dict, summary: dict, min_sim_wall: float, max_missed: float,
                 realtime_factor: float = 1.0) -> Optional[str]:
    """Why a run did not keep up with the clock (None if it did): sim/wall below
    ``min_sim_wall`` of the ``realtime_factor`` it was asked to run at, or move_base missing
    more than ``max_missed`` of its control loops (the robots' loops over the run's sim time).
    Such a run measures the machine, not the explorer."""
    sim, wall = summary.get("sim_time"), rec.get("wall_time")
    if not sim or not wall:
        return None     # no summary: the run failed, which is the table's to show
    if sim / wall < min_sim_wall * realtime_factor:
        return f"sim/wall {sim / wall:.2f} < {min_sim_wall} x realtime factor {realtime_factor:g}"
    missed = rec.get("missed_control_loops") or 0
    loops = rec["robots"] * sim * CONTROLLER_HZ
    if missed > max_missed * loops:
        return f"{missed} missed control loops > {max_missed:.0%} of {loops:.0f}"
    return None


def explorer_cpu(rec: dict) -> Optional[float]:
    """CPU s of the exploration decisions: frontier_node + allocator_node, or every explore_lite."""
    cpu = rec.get("cpu_s") or {}
    if not cpu:
        return None
    if rec["explorer"] == "explore_lite":
        return cpu.get("explore_lite", 0.0)
    return cpu.get("frontier_node", 0.0) + cpu.get("allocator_node", 0.0)


def is_false_done(s: dict) -> bool:
    """The recorder's ground-truth verdict on the run's declared end (its summary's
    ``false_done``); a summary written before the recorder had it is judged by the same rule
    (coexplore.evaluation.false_done) at its default share."""
    if "false_done" in s:
        return bool(s["false_done"])
    return false_done.is_false_done(s)


def stack_name(rec: dict) -> str:
    """The SLAM and team-map merge a run ran on, as the table's section names them."""
    merge = rec.get("map_merge", DEFAULT_MAP_MERGE)
    return (f"{rec.get('slam', DEFAULT_SLAM)} + "
            f"{'map_merge_node' if merge == 'coexplore' else merge}")


def median(values):
    """The median of the values that are not None (None if none is)."""
    values = sorted(v for v in values if v is not None)
    if not values:
        return None
    mid = len(values) // 2
    return values[mid] if len(values) % 2 else 0.5 * (values[mid - 1] + values[mid])


def level_median(reached: List[Optional[float]]) -> str:
    """Median time to a coverage level, a run that never reached it counting as later than any
    that did; undefined (shown as a count) when half the runs or more never reached it."""
    hit = sorted(v for v in reached if v is not None)
    n, missing = len(reached), sum(v is None for v in reached)
    if 2 * missing >= n:
        return f"{len(hit)}/{n} reached"
    values = hit + [float("inf")] * missing
    mid = n // 2
    m = values[mid] if n % 2 else 0.5 * (values[mid - 1] + values[mid])
    return f"{m:.0f}" + ("" if missing == 0 else f" ({len(hit)}/{n} reached)")


def fmt(v, spec="{:.0f}"):
    return "—" if v is None else spec.format(v)


def run_rows(rows) -> List[str]:
    """The table of single runs."""
    lines = ["| world | robots | explorer | seed | t_90 (s) | t_95 (s) | end | final coverage | "
             "false done | distance (m) | least by one robot (m) | aborted goals | missed control loops | jobs | "
             "CPU ours (s) | CPU explorer (s) | CPU move_base (s) | CPU SLAM (s) | sim/wall | code |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for rec, s in rows:
        cpu = rec.get("cpu_s", {})
        sim_wall = s.get("sim_time", 0) / rec["wall_time"] if rec.get("wall_time") else None
        lines.append("| " + " | ".join(str(c) for c in (
            rec["world"], rec["robots"], rec["explorer"], rec["seed"],
            fmt(s.get("t_90")), fmt(s.get("t_95")),
            s.get("outcome", "no summary"), fmt(s.get("final_coverage"), "{:.3f}"),
            "**yes**" if is_false_done(s) else "no",
            fmt(s.get("distance_total")), fmt(min(s.get("distance_per_robot") or [None])),
            fmt(rec.get("aborted_goals")),
            fmt(rec.get("missed_control_loops")), rec.get("jobs", 1),
            fmt(rec.get("cpu_ours_s"), "{:.1f}"), fmt(explorer_cpu(rec), "{:.1f}"),
            fmt(cpu.get("move_base"), "{:.0f}"),
            fmt(cpu.get("slam", cpu.get("slam_toolbox")), "{:.0f}"),
            fmt(sim_wall, "{:.2f}") + (" (timing: " + rec["timing_fault"] + ")"
                                       if rec.get("timing_fault") else ""),
            rec.get("code") or "—")) + " |")
    return lines


def config_rows(rows) -> List[str]:
    """The per-configuration medians, with the seeds each configuration has."""
    lines = ["| world | robots | explorer | runs | seeds | t_90 (s) | t_95 (s) | ends | false dones | "
             "runs ≥ 95 % | distance (m) | aborted goals (median / total) | CPU explorer (s) |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    groups: Dict[tuple, list] = {}
    for rec, s in rows:
        groups.setdefault((rec["world"], rec["robots"], rec["explorer"]), []).append((rec, s))
    for (world, robots, explorer), runs in sorted(groups.items()):
        ends: Dict[str, int] = {}
        for _, s in runs:
            ends[s.get("outcome", "no summary")] = ends.get(s.get("outcome", "no summary"), 0) + 1
        aborted = [r.get("aborted_goals") for r, _ in runs]
        lines.append("| " + " | ".join(str(c) for c in (
            world, robots, explorer, len(runs), " ".join(str(r["seed"]) for r, _ in runs),
            level_median([s.get("t_90") for _, s in runs]),
            level_median([s.get("t_95") for _, s in runs]),
            ", ".join(f"{k} {v}" for k, v in sorted(ends.items())),
            sum(is_false_done(s) for _, s in runs),
            sum((s.get("final_coverage") or 0.0) >= 0.95 for _, s in runs),
            fmt(median(s.get("distance_total") for _, s in runs)),
            f"{fmt(median(aborted))} / {sum(a or 0 for a in aborted)}",
            fmt(median(explorer_cpu(r) for r, _ in runs), "{:.1f}"))) + " |")
    return lines


def table(out_dir: Path) -> str:
    """The Markdown tables of every run in ``out_dir``: the runs and the per-configuration
    medians, one section per stack (SLAM + merge), the default stack first."""
    stacks: Dict[str, list] = {}
    for run in sorted(out_dir.glob("*/run.json")):
        rec = json.loads(run.read_text())
        summary_path = run.parent / "summary.json"
        s = json.loads(summary_path.read_text()) if summary_path.exists() else {}
        stacks.setdefault(stack_name(rec), []).append((rec, s))
    default = stack_name({})
    lines: List[str] = []
    for stack in sorted(stacks, key=lambda name: (name != default, name)):
        rows = sorted(stacks[stack], key=lambda r: (r[0]["world"], r[0]["robots"],
                                                     r[0]["explorer"], r[0]["seed"]))
        if lines:
            lines.append("")
        lines += [f"### {stack}", ""] + run_rows(rows)
        lines += ["", "Per configuration (medians over its runs; a run that never reached a level "
                  "counts as later than any that did, and the median is undefined when half the "
                  "runs never reached it):", ""] + config_rows(rows)
    return "\n".join(lines) + "\n"


def _main(argv: Sequence[str]) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out-dir", type=Path, required=True)
    ap.add_argument("--worlds", nargs="+", default=["office", "maze"])
    ap.add_argument("--robots", nargs="+", type=int, default=[2, 3])
    ap.add_argument("--explorers", nargs="+", default=["coexplore", "explore_lite"])
    ap.add_argument("--seeds", nargs="+", type=int, default=[0, 1, 2, 3, 4])
    ap.add_argument("--slam", default=DEFAULT_SLAM, choices=["gmapping", "slam_toolbox"])
    ap.add_argument("--map-merge", default=DEFAULT_MAP_MERGE, choices=["multirobot_map_merge", "coexplore"])
    ap.add_argument("--max-time", type=float, default=900.0, help="sim s per run")
    ap.add_argument("--idle-timeout", type=float, default=60.0, help="sim s (recorder ~idle_timeout)")
    ap.add_argument("--realtime-factor", type=float, default=1.0)
    ap.add_argument("--wall-limit", type=float, default=1500.0, help="wall s after which a run is stopped")
    ap.add_argument("--until", default="",
                    help="UTC HH:MM: start no run after the next such time of day (past midnight too)")
    ap.add_argument("--jobs", type=int, default=1,
                    help="runs at once (each its own ROS master); check sim/wall and missed control loops")
    ap.add_argument("--min-sim-wall", type=float, default=0.92,
                    help="timing rule: a run below this share of --realtime-factor (its sim/wall over the "
                         "factor) is set aside (rejected/) and rerun")
    ap.add_argument("--max-missed", type=float, default=0.05,
                    help="timing rule: fraction of move_base's control loops a run may miss")
    ap.add_argument("--reruns", type=int, default=1, help="reruns of a run that broke the timing rule")
    ap.add_argument("--table", type=Path, help="write the Markdown table of every run in --out-dir")
    ap.add_argument("--table-only", action="store_true")
    args = ap.parse_args(argv)
    if not args.table_only:
        run_all(args)
    text = table(args.out_dir)
    if args.table:
        args.table.write_text(text)
    print(text)
    return 0


def until_deadline(hh_mm: str, start: float) -> float:
    """The first UTC ``HH:MM`` after ``start`` (epoch s), as epoch s: a batch started at 23:56
    with ``--until 00:30`` runs until the next day's 00:30 (a text comparison of the clock, as
    before, stopped it at once)."""
    match = re.fullmatch(r"(\d{1,2}):(\d{2})", hh_mm)
    hours, minutes = (int(match[1]), int(match[2])) if match else (24, 60)
    if hours > 23 or minutes > 59:
        raise SystemExit(f"--until must be a UTC time HH:MM, got {hh_mm!r}")
    day = start - start % 86400.0
    deadline = day + hours * 3600.0 + minutes * 60.0
    return deadline if deadline > start else deadline + 86400.0


def run_all(args) -> None:
    """Every configuration not yet in ``--out-dir``, seed-major, ``--jobs`` at a time, none
    started after ``--until``."""
    todo = [(world, robots, explorer, seed)
            for seed in args.seeds for world in args.worlds for robots in args.robots
            for explorer in args.explorers
            if not (args.out_dir / run_name(world, robots, explorer, seed, args) / "run.json").exists()]

    deadline = until_deadline(args.until, time.time()) if args.until else math.inf
    if args.until:
        print(f"--until {args.until}: no run starts after "
              f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime(deadline))}", flush=True)

    def job(config) -> None:
        world, robots, explorer, seed = config
        if time.time() >= deadline:
            print(f"{args.until} UTC reached: {world}/{robots}/{explorer}/seed {seed} not run",
                  flush=True)
            return
        out = args.out_dir / run_name(world, robots, explorer, seed, args)
        for attempt in range(args.reruns + 1):
            rec = run_one(world, robots, explorer, seed, args, out)
            rec["jobs"] = args.jobs
            rec["aborted_goals"] = aborted_goals(out)
            rec["missed_control_loops"] = missed_control_loops(out)
            summary_path = out / "summary.json"
            summary = json.loads(summary_path.read_text()) if summary_path.exists() else {}
            fault = timing_fault(rec, summary, args.min_sim_wall, args.max_missed,
                                 args.realtime_factor)
            rec["timing_fault"] = fault
            (out / "run.json").write_text(json.dumps(rec, indent=1))
            if fault is None or attempt == args.reruns:
                break
            aside = args.out_dir / "rejected" / f"{out.name}_{time.strftime('%H%M%S', time.gmtime())}"
            aside.parent.mkdir(parents=True, exist_ok=True)
            out.rename(aside)
            print(f"{out.name}: {fault}; set aside in {aside}, rerun", flush=True)
        print(json.dumps({k: summary.get(k) for k in (
            "world", "strategy", "n_robots", "seed", "t_90", "t_95", "outcome",
            "final_coverage", "distance_total", "sim_time")}
            | {"wall": round(rec["wall_time"]), "cpu_ours": rec["cpu_ours_s"],
               "aborted": rec["aborted_goals"], "missed_loops": rec["missed_control_loops"]}),
            flush=True)

    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        futures = []
        for i, config in enumerate(todo):
            futures.append(pool.submit(job, config))
            if i < args.jobs:
                time.sleep(5.0)   # stagger the first starts: roslaunch's start is the busiest moment
        for future in futures:
            future.result()       # a run's exception ends the batch loudly


main = main_of("bench/real_stack.py", _main)


if __name__ == "__main__":
    sys.exit(main())
