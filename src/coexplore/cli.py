"""The ``coexplore`` command.

::

    coexplore run --world W --strategy S --robots N --seed K [--max-time T] [--out DIR]
                  [--fidelity stage|ideal] [--param key=value ...]
    coexplore strategies
    coexplore bench SWEEP.yaml ...      (coexplore.evaluation.cli.bench_main)
    coexplore report ...                (coexplore.evaluation.cli.report_main)
    coexplore split ...                 (coexplore.evaluation.tune_cli.split_main)
    coexplore tune ...                  (coexplore.evaluation.tune_cli.tune_main)
    coexplore worlds import SRC... --out DIR   (coexplore.sim.importers.cli.worlds_main)

``run`` prints the episode summary as one JSON object on stdout (logs go to stderr) and, with
``--out``, writes ``series.csv``, ``summary.json`` and ``map.png`` (the final merged map with each
robot's trajectory and start) there, all at once (:func:`coexplore.atomic.staged_directory`:
a failed write leaves the earlier outputs as they were; the summary is printed first, so a run
whose files cannot be written is not lost). Every command runs behind
:func:`coexplore.errors.boundary`: bad arguments, worlds, strategies, parameters and OS faults
give a one-line error on stderr and exit code 2, a bug one line naming its saved traceback and
exit code 70.
"""
from __future__ import annotations

import argparse
import json
import logging
import math
import os
import sys
from pathlib import Path
from typing import List, Optional, Sequence

__all__ = ["main", "run_main", "strategies_main"]

from coexplore.errors import USAGE_ERROR, InputError, boundary

LOG = logging.getLogger("coexplore")
#: What ``coexplore run --out DIR`` writes there.
RUN_OUTPUTS = ("series.csv", "summary.json", "map.png")


class _UsageError(InputError):
    """A bad command line: reported in one line, exit code 2."""


class _Parser(argparse.ArgumentParser):
    """argparse that raises instead of printing usage and exiting."""

    def error(self, message: str) -> None:  # noqa: D401 - argparse API
        raise _UsageError(message)


def _run_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="coexplore run", description="Run one exploration episode in-process.")
    p.add_argument("--world", required=True,
                   help="shipped world name (maze, office, open) or a map_server world YAML")
    p.add_argument("--strategy", default="coexplore",
                   help="strategy name (see 'coexplore strategies'), a strategy YAML file, or an "
                        "inline spec such as '{name: mine, weights: {size: 1, rank: 1, dist: 2}}'")
    p.add_argument("--robots", type=int, default=3, help="number of robots (default 3)")
    p.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    p.add_argument("--max-time", type=float, default=None,
                   help="sim seconds before giving up (default: the max_time parameter, 1800)")
    p.add_argument("--out", default=None, help="directory for series.csv, summary.json, map.png")
    p.add_argument("--fidelity", default=None, choices=("stage", "ideal"),
                   help="simulator profile (the fidelity parameter; default stage): stage = robots "
                        "are bodies, ideal = v1's ghosts")
    p.add_argument("--param", action="append", default=[], metavar="KEY=VALUE",
                   help="engine parameter override (repeatable); 'coexplore run --list-params' "
                        "shows them")
    p.add_argument("--list-params", action="store_true", help=argparse.SUPPRESS)
    p.add_argument("--quiet", action="store_true", help="no progress logs on stderr")
    return p


def _strategy_arg(text: str):
    """A name / YAML file path stays a string; an inline ``{...}`` spec becomes a dict."""
    stripped = text.strip()
    if stripped.startswith("{"):
        import yaml
        from coexplore import safe_yaml
        try:
            spec = safe_yaml.load(stripped)
        except yaml.YAMLError as exc:
            raise _UsageError(f"--strategy: inline spec is not valid YAML: "
                              f"{str(exc).splitlines()[0]}") from None
        if not isinstance(spec, dict):
            raise _UsageError("--strategy: an inline spec must be a mapping")
        return spec
    return stripped


def run_main(argv: Optional[Sequence[str]] = None) -> int:
    """``coexplore run``; returns the exit code."""
    args = _run_parser().parse_args(list(argv) if argv is not None else None)
    from coexplore.sim.params import SimParams, parse_param_overrides
    if args.list_params:
        for name, value in SimParams.defaults().items():
            print(f"{name}={json.dumps(value)}")
        return 0
    from coexplore import values
    values.integer(args.robots, "--robots", minimum=1, maximum=1000)
    values.seed(args.seed, "--seed")
    try:
        overrides = parse_param_overrides(args.param)
    except ValueError as exc:
        raise _UsageError(str(exc)) from None
    if args.max_time is not None:
        if not (math.isfinite(args.max_time) and args.max_time > 0):
            raise _UsageError(f"--max-time must be a positive number of seconds, got {args.max_time}")
        overrides["max_time"] = args.max_time
    if args.fidelity is not None:
        overrides["fidelity"] = args.fidelity
    out = Path(args.out) if args.out else None
    if out is not None:
        _check_out_dir(out)

    from coexplore.sim.engine import Episode
    # A ValueError of the world, the strategy or a check only the simulator makes (a start pose
    # the robot's disc does not fit at with --param robot_radius=...) is bad input: the boundary
    # reports it in one line.
    episode = Episode(args.world, strategy=_strategy_arg(args.strategy), n_robots=args.robots,
                      seed=args.seed, **overrides)
    if out is not None:
        from coexplore.paths import refuse_overwrite
        world = episode.world
        refuse_overwrite([out / n for n in RUN_OUTPUTS],
                         list(getattr(world, "inputs", None) or []) +
                         [p for p in (world.path, getattr(world, "image_path", None)) if p])
    if not args.quiet:
        LOG.info("running %s with %s, %d robots, seed %d", episode.world.name,
                 episode.strategy.name, args.robots, args.seed)
    result = episode.run()
    summary = result.summary()
    if not args.quiet:
        state = "complete" if summary["completed"] else "not complete"
        LOG.info("%s at %.0f s sim time, coverage %.3f, %.1f s wall (%.0fx real time)", state,
                 summary["sim_time"], summary["final_coverage"], summary["wall_time"],
                 summary["sim_time"] / max(summary["wall_time"], 1e-9))
    # First, so that a run whose files cannot be written (a full disk) is not lost.
    print(json.dumps(summary), flush=True)
    if out is not None:
        from coexplore import atomic, errors
        try:
            with atomic.staged_directory(out) as stage:
                result.write_series_csv(stage / "series.csv")
                (stage / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
                result.plot(stage / "map.png")
        except OSError as exc:
            raise _UsageError(f"--out {out}: cannot write {', '.join(RUN_OUTPUTS)}: "
                              f"{errors.describe(exc)}; the summary is printed above") from None
        if not args.quiet:
            LOG.info("wrote %s, %s and %s", out / "series.csv", out / "summary.json", out / "map.png")
    return 0


def _check_out_dir(out: Path) -> None:
    """Before the run, not after it: an unusable --out must not cost the whole episode."""
    from coexplore import paths
    if paths.exists(out) and not out.is_dir():
        raise _UsageError(f"--out {out} exists and is not a directory")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise _UsageError(f"--out {out}: cannot create the directory: "
                          f"{exc.strerror or exc}") from None
    if not os.access(out, os.W_OK | os.X_OK):
        raise _UsageError(f"--out {out}: the directory is not writable")


def strategies_main(argv: Optional[Sequence[str]] = None) -> int:
    """``coexplore strategies``: one registered strategy per line, with its description."""
    parser = _Parser(prog="coexplore strategies", description="List the allocation strategies.")
    parser.parse_args(list(argv) if argv is not None else None)
    from coexplore.allocation import get_strategy, strategy_names
    for name in strategy_names():
        strategy = get_strategy(name)
        description = str(strategy.to_spec().get("description")
                          or getattr(strategy, "description", "")).strip()
        print(f"{name:16s} {description}".rstrip())
    return 0


def _evaluation(name: str):
    def run(argv: Sequence[str]) -> int:
        try:
            from coexplore.evaluation import cli as evaluation_cli
        except ImportError as exc:
            raise _UsageError(f"'coexplore {name}' needs coexplore.evaluation: {exc}") from None
        return int(getattr(evaluation_cli, f"{name}_main")(list(argv)) or 0)
    return run


def _tuning(name: str):
    def run(argv: Sequence[str]) -> int:
        from coexplore.evaluation import tune_cli
        return int(getattr(tune_cli, f"{name}_main")(list(argv)) or 0)
    return run


def _launch(argv: Sequence[str]) -> int:
    from coexplore.launcher import launch_main
    return launch_main(argv)


def _record_bag(argv: Sequence[str]) -> int:
    from coexplore.launcher import record_bag_main
    return record_bag_main(argv)


def _worlds(argv: Sequence[str]) -> int:
    from coexplore.sim.importers.cli import worlds_main
    return worlds_main(list(argv))


COMMANDS = {
    "run": run_main,
    "strategies": strategies_main,
    "bench": _evaluation("bench"),
    "report": _evaluation("report"),
    "bound": _evaluation("bound"),
    "rank": _evaluation("rank"),
    "split": _tuning("split"),
    "tune": _tuning("tune"),
    "worlds": _worlds,
    "launch": _launch,
    "record-bag": _record_bag,      # what sim.launch runs for record:=true (not in HELP)
}

HELP = """usage: coexplore <command> [options]

commands:
  run         run one exploration episode in-process and print its summary (JSON)
  strategies  list the allocation strategies
  bench       run a sweep of episodes (coexplore bench SWEEP.yaml)
  report      tables and plots from sweep results
  rank        strategies ranked over many worlds (bootstrap CIs, win rates, map features)
  split       train / validation / test split of a world suite by building (manifest YAML)
  tune        search a strategy family's parameters on the train split (Optuna TPE)
  bound       lower bound t_lb and full-knowledge reference t_ref of a configuration (JSON)
  worlds      import world sources (HouseExpo .json, Stage .world) as map_server YAML + PNG
  launch      roslaunch sim.launch NAME:=VALUE...; exits non-zero (summary.json outcome: failed)
              when the run fails

'coexplore <command> --help' describes each command."""


def main(argv: Optional[List[str]] = None) -> int:
    """Entry point of ``scripts/coexplore``; returns the exit code."""
    argv = list(sys.argv[1:] if argv is None else argv)
    logging.basicConfig(stream=sys.stderr, level=logging.INFO, format="coexplore: %(message)s")
    if not argv or argv[0] in ("-h", "--help", "help"):
        print(HELP)
        return 0 if argv else USAGE_ERROR
    command, rest = argv[0], argv[1:]
    if command not in COMMANDS:
        print(f"coexplore: error: unknown command {command!r} (choose from "
              f"{', '.join(COMMANDS)})", file=sys.stderr)
        return USAGE_ERROR
    return boundary(f"coexplore {command}", COMMANDS[command], rest)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
