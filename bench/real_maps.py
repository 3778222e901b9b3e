#!/usr/bin/python3
"""Real SLAM maps (issue 16): every map_server map in a folder x strategies x a team, to the end.

Each run is one ``coexplore.sim.Episode`` (default parameters: fidelity ``stage``, the issue-16
planner rules on) with ``--robots`` robots from the world's generated starts (seed ``--seed``),
``max_time`` ``--max-time`` s, in its own child process (``--jobs`` at a time; run the script
under ``nice -n 10`` on a shared machine). Maps are the ``*.yaml`` files of ``--maps`` whose
image exists; two YAML files naming the same image bytes are one map (the first by name).

Prints a Markdown table (and writes it with ``--out``; ``--json`` keeps every summary): map,
size (m) and resolution, how the run ended (completed, outcome, end_reason), coverage, achievable
coverage and their ratio, sim time, wall time and sim/wall, the run's CPU seconds and sim/CPU.
``--param KEY=VALUE`` (repeatable) overrides a SimParams field in every run, e.g.
``--param distance_downsample=4`` (docs/results/real_maps_downsample4.md). A run that ends at ``max_time``
while the team still gains is fine; one that sits there without gaining is a fault (the
``gain_timeout`` fail-safe should have ended it).

Reproduce docs/results/real_maps.md:
  /usr/bin/python3 tools/real_maps.py --out build/real_maps     # the 6 maps, pinned; SOURCES.md
  source build/ws/devel/setup.bash
  nice -n 10 /usr/bin/python3 bench/real_maps.py --maps build/real_maps \\
      --out docs/results/real_maps.md --json /tmp/real_maps.json
(two of the maps are committed with their licences in test/data/real/SOURCES.md.)
"""
from __future__ import annotations

import argparse
import hashlib
import json
import multiprocessing
import sys
import time
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence, Tuple

from coexplore.errors import main_of

STRATEGIES = ("coexplore", "nearest")


def find_maps(folder: Path) -> List[Path]:
    """The map YAML files of ``folder`` whose image exists, one per distinct image."""
    from coexplore import safe_yaml
    seen: Dict[str, Path] = {}
    for path in sorted(folder.glob("*.yaml")):
        try:
            meta = safe_yaml.load_file(path)
        except Exception:   # noqa: BLE001 - not a map
            continue
        if not isinstance(meta, dict) or "image" not in meta:
            continue
        image = path.parent / str(meta["image"])
        if not image.is_file():
            continue
        digest = hashlib.sha1(image.read_bytes()).hexdigest()
        seen.setdefault(digest, path)
    return sorted(seen.values())


def run_one(job: Tuple[str, str, int, int, float, Tuple[str, ...]]) -> Dict[str, Any]:
    """One episode in this (child) process; its summary plus the map's geometry and its CPU
    seconds (``cpu_time``: the machine is shared, wall time is not the run's own)."""
    world_file, strategy, robots, seed, max_time, overrides = job
    from coexplore.sim import Episode, load_world
    from coexplore.sim.params import parse_param_overrides
    world = load_world(world_file)
    start, cpu = time.perf_counter(), time.process_time()
    summary = Episode(world, strategy, robots, seed, max_time=max_time,
                      **parse_param_overrides(list(overrides))).run().summary()
    summary["wall_time_total"] = time.perf_counter() - start
    summary["cpu_time"] = time.process_time() - cpu
    h, w = world.grid.shape
    summary["map_file"] = Path(world_file).stem
    summary["size_m"] = (w * world.resolution, h * world.resolution)
    summary["resolution"] = world.resolution
    summary["cells"] = (w, h)
    return summary


def table(rows: List[Dict[str, Any]]) -> str:
    lines = ["| map | size (m), resolution | strategy | completed / outcome / end_reason | "
             "coverage | achievable | coverage / achievable | sim time (s) | wall time (s) | "
             "sim/wall | CPU (s) | sim/CPU |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for s in rows:
        w, h = s["size_m"]
        cov, ach = s["final_coverage"], s["achievable_coverage"]
        lines.append(
            f"| {s['map_file']} | {w:.1f} x {h:.1f} ({s['cells'][0]} x {s['cells'][1]} cells), "
            f"{s['resolution']:g} m | {s['strategy']} | {str(s['completed']).lower()} / "
            f"{s['outcome']} / {s['end_reason']} | {cov:.4f} | {ach:.4f} | "
            f"{cov / ach if ach else float('nan'):.4f} | {s['sim_time']:.0f} | "
            f"{s['wall_time']:.1f} | {s['sim_time'] / s['wall_time']:.1f} | "
            f"{s['cpu_time']:.1f} | {s['sim_time'] / s['cpu_time']:.1f} |")
    return "\n".join(lines) + "\n"


def engine_commit() -> str:
    """The repository's commit (and whether the tree has changes), for the record."""
    import subprocess
    here = Path(__file__).resolve().parent
    try:
        commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=here, text=True,
                                capture_output=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=here,
                               text=True, capture_output=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    return commit + (" (with local changes)" if dirty else "")


def document(text: str, rows: List[Dict[str, Any]], args, wall: float) -> str:
    """docs/results/real_maps.md: how it was made, the table, what ended how."""
    ended = sum(1 for s in rows if s["completed"])
    return (
        "# Real SLAM maps (issue 16)\n\n"
        f"Every map of `{args.maps}` (one per distinct image) x {', '.join(args.strategies)} x "
        f"{args.robots} robots, seed {args.seed}, `max_time` {args.max_time:g} s, default "
        "parameters (fidelity `stage`, the issue-16 planner rules on)"
        + (f" with {', '.join(f'`{p}`' for p in args.param)}" if args.param else "") + ", engine "
        f"{engine_commit()}. {ended} of {len(rows)} runs ended by themselves; "
        f"{len(rows)} runs took {wall:.0f} s wall on a shared 2-core machine (sim/wall is "
        "wall-clock, not CPU: it reflects the load of the other sessions).\n\n"
        "Reproduce (`tools/real_maps.py` fetches the maps at pinned commits, checks their "
        "sha256 and writes their sources and licences to SOURCES.md; lse_arena and tb3_world "
        "are also in `test/data/real/`):\n\n"
        "```bash\n/usr/bin/python3 tools/real_maps.py --out build/real_maps\n"
        "source build/ws/devel/setup.bash\n"
        f"nice -n 10 /usr/bin/python3 bench/real_maps.py --maps {args.maps} --jobs {args.jobs} "
        + "".join(f"--param {p} " for p in args.param)
        + f"--out {args.out} --json /tmp/real_maps.json\n```\n\n"
        "Columns: coverage = known explorable cells / explorable cells (ground-truth free cells "
        "8-connected to the starts); achievable = explorable cells visible from a pose the robot "
        "can reach (docs/evaluation.md); coverage / achievable = the share of what this robot "
        "could see.\n\n" + text)


def _main(argv: Sequence[str]) -> Optional[int]:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--maps", type=Path, required=True, help="folder of map_server YAML maps")
    parser.add_argument("--strategies", nargs="+", default=list(STRATEGIES))
    parser.add_argument("--robots", type=int, default=3)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--max-time", type=float, default=3600.0)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--out", type=Path, help="write the Markdown table here")
    parser.add_argument("--json", type=Path, help="write every summary here (JSON lines)")
    parser.add_argument("--param", action="append", default=[], metavar="KEY=VALUE",
                        help="a SimParams override for every run (repeatable), e.g. "
                             "distance_downsample=4")
    args = parser.parse_args(argv)
    maps = find_maps(args.maps)
    if not maps:
        sys.exit(f"no map_server YAML map with its image in {args.maps}")
    from coexplore.sim.params import parse_param_overrides
    parse_param_overrides(args.param)   # a bad override fails here, not in every child
    jobs = [(str(m), s, args.robots, args.seed, args.max_time, tuple(args.param)) for m in maps
            for s in args.strategies]
    started = time.perf_counter()
    # fork: the children inherit the parent's import path (catkin's devel space before src)
    with multiprocessing.get_context("fork").Pool(args.jobs, maxtasksperchild=1) as pool:
        rows = []
        for summary in pool.imap(run_one, jobs):
            rows.append(summary)
            print(f"{summary['map_file']} {summary['strategy']}: {summary['outcome']} "
                  f"({summary['end_reason']}), coverage {summary['final_coverage']:.4f} of "
                  f"achievable {summary['achievable_coverage']:.4f}, sim {summary['sim_time']:.0f}"
                  f" s, wall {summary['wall_time']:.1f} s, CPU {summary['cpu_time']:.1f} s",
                  flush=True)
    text = table(rows)
    print(text)
    print(f"{len(rows)} runs in {time.perf_counter() - started:.0f} s wall")
    if args.out:
        args.out.write_text(document(text, rows, args, time.perf_counter() - started))
    if args.json:
        with open(args.json, "w") as fh:
            for s in rows:
                fh.write(json.dumps(s, default=str) + "\n")


main = main_of("bench/real_maps.py", _main)


if __name__ == "__main__":
    sys.exit(main())
