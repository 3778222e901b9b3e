"""Entry points of ``coexplore bench`` and ``coexplore report`` (argparse; no rospy).

``bench_main(argv)`` and ``report_main(argv)`` take the arguments after the sub-command and
return the exit code: 0 success, 1 some runs failed (bench; the failures are recorded), 2 bad
arguments, sweep file or database (one-line error on stderr, nothing run). Also runnable as
``python3 -m coexplore.evaluation.cli bench|report ...``.
"""
from __future__ import annotations

import argparse
import os
import sqlite3
import sys
from typing import List, Optional, Sequence

__all__ = ["bench_main", "report_main", "bound_main", "rank_main", "bench_parser", "report_parser",
           "rank_parser", "main"]

from coexplore.errors import boundary, describe
from coexplore.evaluation.bound_cli import bound_main  # noqa: E402 - re-exported for coexplore bound
from coexplore.paths import is_file
from coexplore.values import seed, shown

#: Bootstrap resamples of ``coexplore rank`` at most (each is a worlds x strategies matrix).
MAX_BOOTSTRAP = 1_000_000


def bench_parser() -> argparse.ArgumentParser:
    """The ``coexplore bench`` argument parser."""
    parser = argparse.ArgumentParser(
        prog="coexplore bench",
        description="Run a sweep (worlds x strategies x robots x seeds) into a SQLite results "
                    "database. Rerunning skips runs already stored; failed runs are recorded.")
    parser.add_argument("sweep", help="sweep YAML file (keys: worlds, strategies, robots, "
                                      "seeds, optional params)")
    parser.add_argument("--db", default="results.sqlite",
                        help="results database (default: %(default)s)")
    parser.add_argument("--workers", type=int, default=None,
                        help="local worker processes (default: one per core; 1 = in this "
                             "process)")
    parser.add_argument("--scheduler", default=None, metavar="ADDRESS",
                        help="dask.distributed scheduler address (tcp://host:port) to run on "
                             "instead of local processes")
    parser.add_argument("--retry-failed", action="store_true",
                        help="rerun runs stored as failed")
    parser.add_argument("--dry-run", action="store_true",
                        help="validate the sweep, print what would run, run nothing")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    parser.add_argument("--limit", type=int, default=None, help=argparse.SUPPRESS)
    parser.add_argument("--engine", default=None, metavar="MODULE:FUNCTION",
                        help="episode-run callable instead of the in-process engine (e.g. "
                             "coexplore.evaluation.synthetic:synthetic_run for a quick try)")
    return parser


def _report_arguments(parser: argparse.ArgumentParser) -> None:
    """The arguments ``coexplore report`` and ``coexplore rank`` share: input and metric."""
    parser.add_argument("--db", default="results.sqlite",
                        help="results database (default: %(default)s)")
    parser.add_argument("--out", required=True, help="output directory (README.md index)")
    parser.add_argument("--metric", default="T_complete",
                        help="T_complete (default), T_90, T_95, T_99, or any registered metric")
    parser.add_argument("--baseline", default="nextfrontier",
                        help="strategy the %% differences are against (default: %(default)s)")
    parser.add_argument("--sweep", default=None, help="only runs of this sweep name")


def _output_arguments(parser: argparse.ArgumentParser) -> argparse.ArgumentParser:
    """The arguments ``coexplore report`` and ``coexplore rank`` share: plugins and plots."""
    parser.add_argument("--plugin", action="append", default=[], metavar="FILE_OR_MODULE",
                        help="Python file or module to import first (registers metrics)")
    parser.add_argument("--no-plots", action="store_true", help="write the tables only")
    return parser


def report_parser() -> argparse.ArgumentParser:
    """The ``coexplore report`` argument parser."""
    parser = argparse.ArgumentParser(
        prog="coexplore report",
        description="Plots and tables (mean ± std, coverage bands, distances, % vs the "
                    "baseline with Mann-Whitney U p-values) from a results database.")
    _report_arguments(parser)
    return _output_arguments(parser)


def rank_parser() -> argparse.ArgumentParser:
    """The ``coexplore rank`` argument parser."""
    parser = argparse.ArgumentParser(
        prog="coexplore rank",
        description="Rank the strategies of a sweep over many worlds: mean rank with bootstrap "
                    "intervals over buildings, pairwise win rates, the ranking by map features "
                    "(area, rooms, corridor share, loops). For bench/floorplans.yaml.")
    _report_arguments(parser)
    parser.add_argument("--worlds-dir", default=None, metavar="DIR",
                        help="where <world>.yaml is when a run's world file is not readable "
                             "here (map features need the world)")
    parser.add_argument("--manifest", default=None, metavar="CSV",
                        help="tools/floorplans.py's manifest.csv: the sources and licences go "
                             "into the index")
    parser.add_argument("--notes", default=None, metavar="MD",
                        help="markdown file included in the index (e.g. wall time, commands)")
    parser.add_argument("--bootstrap", type=int, default=2000, metavar="N",
                        help="bootstrap resamples of the buildings (default: %(default)s)")
    parser.add_argument("--seed", type=int, default=0,
                        help="seed of the bootstrap (default: %(default)s)")
    return _output_arguments(parser)


def _parse(parser: argparse.ArgumentParser, argv: Optional[Sequence[str]]):
    try:
        return parser.parse_args(list(argv) if argv is not None else None), None
    except SystemExit as exc:   # --help (0) or a usage error (2, message already printed)
        return None, int(exc.code or 0)


def _output_error(out: str, exc: OSError) -> str:
    """An OS error of a report: about --out, or (with a file name elsewhere) an input."""
    name = os.fsdecode(exc.filename) if exc.filename is not None else None
    if name is not None and not os.path.abspath(name).startswith(os.path.abspath(out)):
        return describe(exc)
    return f"cannot write the report to --out {out}: {exc.strerror or exc}"


def _error(prog: str, message: str) -> int:
    print(f"{prog}: error: {message}", file=sys.stderr)
    return 2


def bench_main(argv: Optional[Sequence[str]] = None) -> int:
    """``coexplore bench SWEEP.yaml [--db F] [--workers N] [--scheduler ADDR] ...``."""
    from coexplore.evaluation.runner import (check_scheduler, engine_param_names, pending_runs,
                                             resolve_callable, run_sweep, sweep_digests)
    from coexplore.evaluation.store import ResultStore, StoreError
    from coexplore.evaluation.sweep import SweepError, load_sweep

    prog = "coexplore bench"
    args, code = _parse(bench_parser(), argv)
    if args is None:
        return code
    if args.workers is not None and args.workers < 1:
        return _error(prog, f"--workers must be >= 1, got {args.workers}")
    if args.scheduler is not None:
        if "://" not in args.scheduler:
            return _error(prog, f"--scheduler must be an address like tcp://host:8786, "
                                f"got {args.scheduler!r}")
        if not args.dry_run:
            check_scheduler(args.scheduler)     # seconds, not a minute and a traceback
    known_params = None
    if args.engine:
        try:
            run_fn = resolve_callable(args.engine)
        except ValueError as exc:
            return _error(prog, str(exc))
    else:
        run_fn = None
        try:
            from coexplore.sim import Episode  # noqa: F401 - availability check only
        except ImportError as exc:
            return _error(prog, f"the in-process engine (coexplore.sim.Episode) is not "
                                f"available: {exc}")
        known_params = engine_param_names()
    try:
        sweep = load_sweep(args.sweep, known_params=known_params)
    except SweepError as exc:
        return _error(prog, str(exc))
    if run_fn is None:
        # Values too, before any run starts (else every run of the sweep fails the same way).
        from coexplore.sim.params import SimParams
        try:
            SimParams.from_overrides(sweep.params)
        except ValueError as exc:
            return _error(prog, f"{args.sweep}: 'params': {exc}")
        for i, variant in enumerate(sweep.variants):
            try:
                SimParams.from_overrides(dict(sweep.params, **variant))
            except ValueError as exc:
                return _error(prog, f"{args.sweep}: 'variants[{i}]': {exc}")

    if args.dry_run:
        stored: dict = {}
        if is_file(args.db):     # a dry run never creates or changes the database
            try:
                with ResultStore(args.db, readonly=True) as store:
                    stored = store.stored()
            except StoreError as exc:
                if "no results" not in str(exc):
                    return _error(prog, f"--db {exc}")
            except sqlite3.Error as exc:
                return _error(prog, f"--db {args.db}: not a usable results database: {exc}")
        runs = sweep.runs()
        # The sweep's own definition of what is still to run: keys and input digests.
        pending = len(pending_runs(runs, stored, sweep_digests(runs, run_fn), args.retry_failed))
        print(f"sweep {sweep.name!r}: {len(sweep.worlds)} worlds x {len(sweep.strategies)} "
              f"strategies x {len(sweep.robots)} robot counts x {len(sweep.seeds)} seeds x "
              f"{len(sweep.variants)} variants = "
              f"{len(runs)} runs; {pending} not yet in {args.db}")
        print("  worlds:     " + ", ".join(label for label, _ in sweep.worlds))
        print("  strategies: " + ", ".join(label for label, _ in sweep.strategies))
        print("  robots:     " + ", ".join(map(str, sweep.robots)))
        print(f"  seeds:      {sweep.seeds[0]}..{sweep.seeds[-1]} ({len(sweep.seeds)})")
        print(f"  params:     {sweep.params}")
        if sweep.variants != [{}]:
            print(f"  variants:   {len(sweep.variants)} (x every run above)")
            for variant in sweep.variants:
                print(f"    {variant}")
        return 0

    try:
        with ResultStore(args.db) as store:
            store.keys()
    except StoreError as exc:
        return _error(prog, f"--db {exc}")
    except (sqlite3.Error, OSError) as exc:
        return _error(prog, f"--db {args.db}: not a usable results database: {exc}")
    try:
        outcome = run_sweep(sweep, args.db, workers=args.workers, scheduler=args.scheduler,
                            run_fn=run_fn, progress=not args.no_progress,
                            retry_failed=args.retry_failed, limit=args.limit)
    except StoreError as exc:
        return _error(prog, f"--db {exc}")
    except sqlite3.Error as exc:   # e.g. the disk filled up: what was stored stays stored
        return _error(prog, f"--db {args.db}: cannot write the results: {exc} (the runs "
                            "stored before are kept; rerun to continue)")
    except OSError as exc:
        return _error(prog, f"cannot reach the scheduler or database: {exc}")
    print(f"{prog}: {outcome.line()}", file=sys.stderr)
    return 1 if outcome.failed else 0


def report_main(argv: Optional[Sequence[str]] = None) -> int:
    """``coexplore report --db F --out DIR [--metric T_complete|T_90|T_95|T_99] ...``."""
    from coexplore.evaluation.metrics import load_plugin
    from coexplore.evaluation.report import ReportError, write_report

    prog = "coexplore report"
    args, code = _parse(report_parser(), argv)
    if args is None:
        return code
    try:
        for plugin in args.plugin:
            load_plugin(plugin)
        files = write_report(args.db, args.out, metric=args.metric, baseline=args.baseline,
                             sweep=args.sweep, plots=not args.no_plots)
    except (ReportError, ValueError) as exc:
        return _error(prog, str(exc))
    except sqlite3.Error as exc:
        return _error(prog, f"--db {args.db}: not a usable results database: {exc}")
    except OSError as exc:   # e.g. --out names a file
        return _error(prog, _output_error(args.out, exc))
    print(f"{prog}: wrote {len(files)} files; index: {files[0]}", file=sys.stderr)
    return 0


def rank_main(argv: Optional[Sequence[str]] = None) -> int:
    """``coexplore rank --db F --out DIR [--worlds-dir D] [--manifest CSV] ...``."""
    from coexplore.evaluation.metrics import load_plugin
    from coexplore.evaluation.rank_report import RankReportError, write_rank_report

    prog = "coexplore rank"
    args, code = _parse(rank_parser(), argv)
    if args is None:
        return code
    if args.bootstrap < 100:
        return _error(prog, f"--bootstrap must be at least 100, got {shown(args.bootstrap)}")
    if args.bootstrap > MAX_BOOTSTRAP:
        return _error(prog, f"--bootstrap must be at most {MAX_BOOTSTRAP}, got "
                            f"{shown(args.bootstrap)}")
    seed(args.seed, "--seed")
    command = " ".join(["coexplore rank"] + [str(a) for a in (argv if argv is not None
                                                              else sys.argv[1:])])
    try:
        for plugin in args.plugin:
            load_plugin(plugin)
        files = write_rank_report(args.db, args.out, metric=args.metric,
                                  baseline=args.baseline, sweep=args.sweep,
                                  worlds_dir=args.worlds_dir, manifest=args.manifest,
                                  notes=args.notes, n_boot=args.bootstrap, seed=args.seed,
                                  plots=not args.no_plots, command=command)
    except (RankReportError, ValueError) as exc:
        return _error(prog, str(exc))
    except sqlite3.Error as exc:
        return _error(prog, f"--db {args.db}: not a usable results database: {exc}")
    except OSError as exc:
        return _error(prog, _output_error(args.out, exc))
    print(f"{prog}: wrote {len(files)} files; index: {files[0]}", file=sys.stderr)
    return 0


def main(argv: Optional[List[str]] = None) -> int:
    """``python3 -m coexplore.evaluation.cli bench|report|rank ...``."""
    argv = list(sys.argv[1:] if argv is None else argv)
    commands = {"bench": bench_main, "report": report_main, "rank": rank_main,
                "bound": bound_main}
    if not argv or argv[0] not in commands:
        print("usage: python3 -m coexplore.evaluation.cli {bench,report,rank,bound} ...",
              file=sys.stderr)
        return 2
    return boundary(f"coexplore {argv[0]}", commands[argv[0]], argv[1:])


if __name__ == "__main__":
    sys.exit(main())
