"""``coexplore bound``: the bracket [t_lb, t_ref] of run configurations (issue 14).

    coexplore bound --world maze --robots 3 --seed 0 [--param k=v ...] [--db F] [--team]
    coexplore bound --sweep bench/paper.yaml --db F [--seeds 0,1,2] [--robots 2,3]

prints one JSON line per configuration (``t_lb``, ``t_lb_90``, ``t_lb_95``, ``t_lb_99``, ``t_ref``,
``t_ref_90`` ... in seconds; the tabulated lower-bound curve is stored, not printed). Results are
cached (``coexplore.evaluation.bracket``); with ``--db`` they are also stored in the results
database next to the runs, where ``coexplore report`` finds them. Each line is printed before it
is stored, so a bound the database cannot take (a full disk, a foreign file) is not lost. Exit
codes: 0 ok, 2 bad arguments or a database that cannot be written.
"""
from __future__ import annotations

import argparse
import json
import sqlite3
import sys
from pathlib import Path
from typing import List, Optional, Sequence, Tuple

__all__ = ["bound_main", "bound_parser"]


def bound_parser() -> argparse.ArgumentParser:
    """The ``coexplore bound`` argument parser."""
    parser = argparse.ArgumentParser(
        prog="coexplore bound",
        description="Lower bound t_lb and full-knowledge reference t_ref of run configurations "
                    "(starts chosen as 'coexplore run' chooses them); one JSON line each.")
    parser.add_argument("--world", help="shipped world name or world file")
    parser.add_argument("--robots", default=None,
                        help="number of robots (with --sweep: a comma-separated subset)")
    parser.add_argument("--seed", type=int, default=0, help="seed (default: %(default)s)")
    parser.add_argument("--param", action="append", default=[], metavar="KEY=VALUE",
                        help="parameter override, as for 'coexplore run' (repeatable)")
    parser.add_argument("--sweep", default=None,
                        help="sweep YAML: every (world, robots, seed) of it, with its params")
    parser.add_argument("--seeds", default=None,
                        help="with --sweep: comma-separated subset of its seeds")
    parser.add_argument("--db", default=None, help="results database to store the bounds in")
    parser.add_argument("--no-reference", action="store_true",
                        help="lower bound only (t_ref is not computed)")
    parser.add_argument("--no-cache", action="store_true", help="recompute, do not cache")
    parser.add_argument("--team", action="store_true",
                        help="also the multi-robot bound t_lb_team (coexplore.evaluation.team_bound); "
                             "t_lb becomes the larger of the two")
    return parser


def _ints(text: Optional[str], what: str) -> Optional[List[int]]:
    if text is None:
        return None
    try:
        return [int(v) for v in str(text).split(",") if v.strip()]
    except ValueError:
        raise ValueError(f"{what} must be comma-separated integers, got {text!r}") from None


def _world_ref(world: str) -> str:
    from coexplore.sim.importers import shipped_worlds
    return world if world in shipped_worlds() else str(Path(world).expanduser().resolve())


def bound_main(argv: Optional[Sequence[str]] = None) -> int:
    """Entry point (arguments after ``bound``); returns the exit code."""
    from coexplore.evaluation.bracket import configuration_bounds
    from coexplore.sim.params import SimParams, parse_param_overrides

    prog = "coexplore bound"
    try:
        args = bound_parser().parse_args(list(argv) if argv is not None else None)
    except SystemExit as exc:
        return int(exc.code or 0)

    def error(message: str) -> int:
        print(f"{prog}: error: {message}", file=sys.stderr)
        return 2

    try:
        overrides = parse_param_overrides(args.param)
        robots = _ints(args.robots, "--robots")
        seeds = _ints(args.seeds, "--seeds")
    except ValueError as exc:
        return error(str(exc))
    configs: List[Tuple[str, str, int, int, dict]] = []   # (label, world_ref, n, seed, params)
    if args.sweep:
        from coexplore.evaluation.runner import engine_param_names
        from coexplore.evaluation.sweep import SweepError, load_sweep
        try:
            sweep = load_sweep(args.sweep, known_params=engine_param_names())
        except SweepError as exc:
            return error(str(exc))
        params = {**sweep.params, **overrides}
        for seed in sweep.seeds:
            if seeds is not None and seed not in seeds:
                continue
            for label, ref in sweep.worlds:
                for n in sweep.robots:
                    if robots is None or n in robots:
                        configs.append((label, ref, int(n), int(seed), params))
    else:
        if not args.world or not robots or len(robots) != 1:
            return error("give --world W --robots N (or --sweep SWEEP.yaml)")
        from coexplore.values import integer, seed
        integer(robots[0], "--robots", minimum=1, maximum=10_000)
        seed(args.seed, "--seed")
        configs.append((args.world, _world_ref(args.world), robots[0], args.seed, overrides))
    try:
        for _, _, _, _, params in configs[:1]:
            SimParams.from_overrides(params)
    except ValueError as exc:
        return error(str(exc))
    store = None
    if args.db:
        from coexplore.evaluation.store import ResultStore, StoreError
        try:
            store = ResultStore(args.db)
        except StoreError as exc:
            return error(f"--db {exc}")
        except (sqlite3.Error, OSError) as exc:
            return error(f"--db {args.db}: not a usable results database: {exc}")
    try:
        for label, ref, n, seed, params in configs:
            try:
                result = configuration_bounds(ref, n, seed, params,
                                              with_reference=not args.no_reference,
                                              use_cache=not args.no_cache, team=args.team)
            except ValueError as exc:
                return error(f"{label}, {n} robots, seed {seed}: {exc}")
            shown = {k: v for k, v in result.items() if k not in ("lb_curve", "params")}
            shown["world"] = label
            print(json.dumps(shown), flush=True)     # first: kept if the store fails
            if store is not None:
                try:
                    store.record_bounds(ref, n, seed, params, result)
                except (sqlite3.Error, OSError) as exc:
                    return error(f"--db {args.db}: cannot store the bound printed above: "
                                 f"{exc} (the bounds stored before are kept)")
    finally:
        if store is not None:
            store.close()
    return 0
