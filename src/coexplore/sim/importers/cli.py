"""``coexplore worlds import SRC... --out DIR``: any world source -> map_server YAML + PNG + starts.

Every other tool then reads one format. Each source gives ``DIR/<stem>.yaml`` and
``DIR/<stem>.png``; start poses are the source's (Stage ``position`` models, a YAML's
``starts``) or ``--starts`` poses generated with ``--seed`` in the largest free component, each
robot's disc (``--robot-radius``) clear of walls; the YAML gets ``start_component: largest``.
One JSON line per world goes to stdout (what was written, the grid size, the free area, the
import time), errors to stderr as one line (exit code 2).
"""
from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path
from typing import List, Optional, Sequence

from coexplore import paths, values
from coexplore.sim.params import MAX_LENGTH_M

__all__ = ["worlds_main", "import_world"]

DEFAULT_STARTS = 8
MAX_STARTS = 1000


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # noqa: D401 - argparse API
        raise ValueError(message)


def _parser() -> argparse.ArgumentParser:
    p = _Parser(prog="coexplore worlds import",
                description="Convert world sources (HouseExpo .json, Stage .world, map_server "
                            ".yaml) to map_server YAML + PNG (+ starts).")
    p.add_argument("sources", nargs="+", metavar="SRC", help="world source file(s)")
    p.add_argument("--out", required=True, help="output directory")
    p.add_argument("--resolution", type=float, default=None,
                   help="metres per cell for rasterised sources (default 0.05)")
    p.add_argument("--wall-thickness", type=float, default=None,
                   help="HouseExpo: pen width drawn along the outline, m (default one cell)")
    p.add_argument("--seed", type=int, default=0, help="seed of the generated starts (default 0)")
    p.add_argument("--starts", type=int, default=DEFAULT_STARTS,
                   help=f"start poses to generate when the source has none (default "
                        f"{DEFAULT_STARTS}; 0 = none, runs then draw them from their own seed)")
    p.add_argument("--robot-radius", type=float, default=None,
                   help="disc the generated starts keep clear of walls, m (default: the engine's "
                        "robot_radius)")
    p.add_argument("--name", default=None, help="output stem (one source only; default its stem)")
    return p


def import_world(source: Path, out: Path, *, resolution: Optional[float] = None,
                 wall_thickness: Optional[float] = None, seed: int = 0,
                 n_starts: int = DEFAULT_STARTS, robot_radius: Optional[float] = None,
                 name: Optional[str] = None) -> dict:
    """Import one source into ``out``; returns the report line (a dict)."""
    from coexplore.sim.importers import detect_format, load_world
    from coexplore.sim.importers.export import export_world
    from coexplore.sim.world import WorldError
    if robot_radius is None:
        from coexplore.sim.params import SimParams
        robot_radius = SimParams().robot_radius
    started = time.perf_counter()
    world = load_world(source, resolution=resolution, wall_thickness=wall_thickness)
    load_ms = (time.perf_counter() - started) * 1e3
    # Every imported world, a map_server (SLAM) map too, starts in its largest free component.
    world.start_component = "largest"
    starts = list(world.starts)
    if not starts and n_starts > 0:
        # As many as fit, up to n_starts: a tiny plan still imports (with fewer starts).
        last_error = None
        for count in range(n_starts, 0, -1):
            try:
                starts = world.starts_for(count, seed, robot_radius=robot_radius)
                break
            except WorldError as exc:
                last_error = exc
        if not starts:
            raise last_error
    meta = dict(world.meta)
    meta.setdefault("format", detect_format(world.path))
    meta["file"] = Path(source).name
    if not world.starts and starts:
        meta["starts_seed"] = int(seed)
        meta["starts_robot_radius"] = float(robot_radius)
    yaml_path = export_world(world, out, name=name, starts=starts, source=meta)
    free_m2 = float(world.free_mask.sum()) * world.resolution ** 2
    return {"source": str(source), "yaml": str(yaml_path), "format": meta["format"],
            "cells": [world.width, world.height], "resolution": world.resolution,
            "free_m2": round(free_m2, 3), "starts": len(starts),
            "load_ms": round(load_ms, 3),
            "total_ms": round((time.perf_counter() - started) * 1e3, 3)}


def _import(argv: Sequence[str]) -> int:
    from coexplore.sim.world import WorldError
    prog = "coexplore worlds import"
    try:
        args = _parser().parse_args(list(argv))
    except ValueError as exc:
        print(f"{prog}: error: {exc}", file=sys.stderr)
        return 2
    except SystemExit as exc:   # --help
        return int(exc.code or 0)
    for flag, value in (("--resolution", args.resolution), ("--robot-radius", args.robot_radius)):
        if value is not None and not (math.isfinite(value) and value > 0):
            print(f"{prog}: error: {flag} must be a positive number, got {value}", file=sys.stderr)
            return 2
    if args.wall_thickness is not None and not (math.isfinite(args.wall_thickness)
                                                and args.wall_thickness >= 0):
        print(f"{prog}: error: --wall-thickness must be a number >= 0, got "
              f"{args.wall_thickness}", file=sys.stderr)
        return 2
    if args.starts < 0 or args.seed < 0:
        print(f"{prog}: error: --starts and --seed must be >= 0", file=sys.stderr)
        return 2
    values.seed(args.seed, "--seed")
    values.integer(args.starts, "--starts", maximum=MAX_STARTS)
    if args.robot_radius is not None:
        values.real(args.robot_radius, "--robot-radius", maximum=MAX_LENGTH_M)
    if args.name is not None and len(args.sources) != 1:
        print(f"{prog}: error: --name needs exactly one SRC", file=sys.stderr)
        return 2
    out = Path(args.out)
    if paths.exists(out) and not out.is_dir():
        print(f"{prog}: error: --out {out} exists and is not a directory", file=sys.stderr)
        return 2
    stems: dict = {}
    for source in args.sources:
        stem = args.name or Path(source).stem
        if stem in stems:
            print(f"{prog}: error: {source} and {stems[stem]} would both be written as "
                  f"{stem}.yaml (import them into different --out directories)", file=sys.stderr)
            return 2
        stems[stem] = source
    for source in args.sources:
        try:
            line = import_world(Path(source), out, resolution=args.resolution,
                                wall_thickness=args.wall_thickness, seed=args.seed,
                                n_starts=args.starts, robot_radius=args.robot_radius,
                                name=args.name)
        except WorldError as exc:
            print(f"{prog}: error: {str(exc).splitlines()[0]}", file=sys.stderr)
            return 2
        print(json.dumps(line), flush=True)
    return 0


HELP = """usage: coexplore worlds <command> [options]

commands:
  import   convert world sources (HouseExpo .json, Stage .world, map_server .yaml) to
           map_server YAML + PNG (+ starts): coexplore worlds import SRC... --out DIR"""


def worlds_main(argv: Optional[Sequence[str]] = None) -> int:
    """``coexplore worlds <command>``; returns the exit code."""
    argv: List[str] = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] in ("-h", "--help", "help"):
        print(HELP)
        return 0 if argv else 2
    if argv[0] != "import":
        print(f"coexplore worlds: error: unknown command {argv[0]!r} (choose from import)",
              file=sys.stderr)
        return 2
    return _import(argv[1:])
