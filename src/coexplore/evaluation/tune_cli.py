"""Entry points of ``coexplore split`` and ``coexplore tune`` (issue 25; docs/tuning.md).

Both return the exit code: 0 success, 1 some runs failed (tune; recorded in the store), 2 bad
arguments, manifest, world or database (a one-line error on stderr, nothing run).
"""
from __future__ import annotations

import argparse
import sqlite3
import sys
from pathlib import Path
from typing import Optional, Sequence

__all__ = ["split_main", "split_parser", "tune_main", "tune_parser"]


def _command(prog: str, argv: Optional[Sequence[str]]) -> str:
    return " ".join([prog] + [str(a) for a in (argv if argv is not None else sys.argv[1:])])


def split_parser() -> argparse.ArgumentParser:
    """The ``coexplore split`` argument parser."""
    parser = argparse.ArgumentParser(
        prog="coexplore split",
        description="Split a world suite into train / validation / test by building, fixed by "
                    "a seed, and write the split manifest (the shipped worlds and the real SLAM "
                    "maps are a final test set).")
    parser.add_argument("--suite", required=True, metavar="CSV",
                        help="tools/floorplans.py's manifest.csv (docs/results/floorplans/"
                             "manifest.csv)")
    parser.add_argument("--seed", type=int, required=True, help="the split's seed")
    parser.add_argument("--fractions", default="0.6,0.2,0.2", metavar="TRAIN,VAL,TEST",
                        help="shares of the buildings (default: %(default)s)")
    parser.add_argument("--out", required=True, metavar="YAML",
                        help="the split manifest to write (bench/splits.yaml)")
    return parser


def split_main(argv: Optional[Sequence[str]] = None) -> int:
    """``coexplore split --suite CSV --seed S --out YAML [--fractions 0.6,0.2,0.2]``."""
    from coexplore.evaluation.cli import _error, _parse   # the evaluation commands' helpers
    from coexplore.evaluation.splits import SPLITS, SplitError, build_split, write_split

    prog = "coexplore split"
    args, code = _parse(split_parser(), argv)
    if args is None:
        return code
    try:
        values = [float(v) for v in args.fractions.split(",")]
    except ValueError:
        values = []
    if len(values) != 3:
        return _error(prog, f"--fractions must be three numbers TRAIN,VAL,TEST, got "
                            f"{args.fractions!r}")
    try:
        manifest = build_split(args.suite, args.seed, dict(zip(SPLITS, values)))
        path = write_split(manifest, args.out, command=_command(prog, argv))
    except SplitError as exc:
        return _error(prog, str(exc))
    except OSError as exc:
        return _error(prog, f"cannot write --out {args.out}: {exc.strerror or exc}")
    counts = ", ".join(f"{len(manifest.names(s))} {s} ({len(manifest.buildings(s))} buildings)"
                       for s in SPLITS)
    print(f"{prog}: {counts}; wrote {path}", file=sys.stderr)
    return 0


def tune_parser() -> argparse.ArgumentParser:
    """The ``coexplore tune`` argument parser."""
    from coexplore.evaluation.families import FAMILIES
    families = "; ".join(f"{f.name}: " + ", ".join(p.describe() for p in f.params)
                         for f in FAMILIES.values())
    parser = argparse.ArgumentParser(
        prog="coexplore tune",
        description="Search a strategy family's parameters on the train buildings of a split "
                    "(Optuna TPE, seeded; median pruning on the cheapest worlds first), then "
                    "score the best on the validation buildings. Objective: mean over worlds of "
                    "the mean T / T_ref over their instances, T_ref the best baseline time of "
                    "the instance (docs/tuning.md). With --score, only score a strategy.",
        epilog=f"families: {families}")
    parser.add_argument("--split", required=True, metavar="YAML",
                        help="split manifest (bench/splits.yaml, coexplore split)")
    parser.add_argument("--worlds-dir", required=True, metavar="DIR",
                        help="where the suite's <world>.yaml are (tools/floorplans.py --out)")
    parser.add_argument("--family", default="weighted",
                        help=f"strategy family ({', '.join(FAMILIES)}; default %(default)s)")
    parser.add_argument("--score", default=None, metavar="STRATEGY",
                        help="no search: score this strategy (name, YAML file or inline spec) "
                             "on the split of --on")
    parser.add_argument("--on", default="validation", choices=("validation", "test"),
                        help="the split --score scores on (default: %(default)s)")
    parser.add_argument("--robots", default="2,3,4,5", help="robot counts (default %(default)s)")
    parser.add_argument("--seeds", default="0", help="seeds, e.g. 0,1 (default %(default)s)")
    parser.add_argument("--max-worlds", type=int, default=None, metavar="N",
                        help="use N worlds of the split, evenly spread over their areas "
                             "(default: all)")
    parser.add_argument("--trials", type=int, default=30, help="trials (default %(default)s)")
    parser.add_argument("--seed", type=int, default=0, help="the sampler's seed (default 0)")
    parser.add_argument("--rungs", type=int, default=3,
                        help="chunks of worlds (cheapest first) after which a trial may be "
                             "pruned (default %(default)s)")
    parser.add_argument("--startup-trials", type=int, default=8,
                        help="random trials before TPE and before any pruning "
                             "(default %(default)s)")
    parser.add_argument("--baseline", action="append", default=None, metavar="STRATEGY",
                        help="reference strategy (repeatable: T_ref is the best of them per "
                             "instance; default nextfrontier)")
    parser.add_argument("--param", action="append", default=[], metavar="KEY=VALUE",
                        help="engine parameter of every run (default fidelity=stage "
                             "max_time=1200, as bench/floorplans.yaml)")
    parser.add_argument("--db", default="results/tune.sqlite",
                        help="results database (default %(default)s); runs stored are reused")
    parser.add_argument("--out", default=None, metavar="DIR",
                        help="write trials.csv and search.yaml (the record) here")
    parser.add_argument("--write-strategy", default=None, metavar="YAML",
                        help="write the best point as a strategy file")
    parser.add_argument("--name", default="coexplore_tuned",
                        help="name of the strategy --write-strategy writes (default %(default)s)")
    parser.add_argument("--study", default=None,
                        help="study name in the store's sweep names (default <family>_seed<seed>; "
                             "with --score: score)")
    parser.add_argument("--workers", type=int, default=None,
                        help="local worker processes (default: one per core)")
    parser.add_argument("--scheduler", default=None, metavar="ADDRESS",
                        help="dask.distributed scheduler (tcp://host:port) instead of local "
                             "workers")
    parser.add_argument("--engine", default=None, metavar="MODULE:FUNCTION",
                        help="episode-run callable instead of the in-process engine")
    return parser


#: Validation worlds of the recorded cheap check of the tuned strategy file.
CHECK_WORLDS = 2


def _int_list(text: str, option: str, minimum: int) -> list:
    try:
        values = [int(v) for v in text.split(",") if v.strip()]
    except ValueError:
        values = []
    if not values or any(v < minimum for v in values) or len(set(values)) != len(values):
        raise ValueError(f"{option} must be distinct integers >= {minimum} separated by commas, "
                         f"got {text!r}")
    return values


def _spread(worlds: list, n: Optional[int]) -> list:
    """``n`` of ``worlds`` (in cost order) evenly spread over the order: every size is sampled."""
    if n is None or n >= len(worlds):
        return list(worlds)
    picks = sorted({int(round(i * (len(worlds) - 1) / max(n - 1, 1))) for i in range(n)})
    return [worlds[i] for i in picks]


def tune_main(argv: Optional[Sequence[str]] = None) -> int:
    """``coexplore tune --split YAML --worlds-dir DIR [--family F] [--trials N] ...``."""
    from coexplore.evaluation.cli import _error, _parse
    from coexplore.evaluation import tune_record
    from coexplore.evaluation.families import get_family
    from coexplore.evaluation.runner import resolve_callable
    from coexplore.evaluation.splits import SplitError, load_split
    from coexplore.evaluation.store import StoreError
    from coexplore.evaluation.sweep import SweepError, parse_sweep
    from coexplore.evaluation.tuning import (DEFAULT_BASELINES, Instances, cheapest_first,
                                             score_strategy, search, study_cost)

    prog = "coexplore tune"
    args, code = _parse(tune_parser(), argv)
    if args is None:
        return code
    command = _command(prog, argv)
    try:
        robots = _int_list(args.robots, "--robots", 1)
        seeds = _int_list(args.seeds, "--seeds", 0)
        for option, value, low in (("--trials", args.trials, 1), ("--rungs", args.rungs, 1),
                                   ("--startup-trials", args.startup_trials, 1),
                                   ("--workers", args.workers, 1),
                                   ("--max-worlds", args.max_worlds, 2)):
            if value is not None and value < low:
                raise ValueError(f"{option} must be >= {low}, got {value}")
        family = get_family(args.family)
        from coexplore.sim.params import SimParams, parse_param_overrides
        params = {"fidelity": "stage", "max_time": 1200}
        params.update(parse_param_overrides(args.param))
        run_fn = resolve_callable(args.engine) if args.engine else None
        if run_fn is None:
            SimParams.from_overrides(params)
    except ValueError as exc:
        return _error(prog, str(exc))
    scoring = args.score is not None
    on = args.on if scoring else "train"
    try:
        split = load_split(args.split)
        names = split.names(on)
        if not names:
            raise SplitError(f"{args.split}: the {on!r} split holds no world")
        refs = []
        for name in names:
            path = Path(args.worlds_dir) / f"{name}.yaml"
            if not path.is_file():
                raise SplitError(f"--worlds-dir {args.worlds_dir}: no {name}.yaml (world of "
                                 f"the {on} split; tools/floorplans.py --out writes them)")
            split.check_world(name, path, (on,))
            refs.append((name, str(path.resolve())))
    except SplitError as exc:
        return _error(prog, str(exc))
    baselines = args.baseline or list(DEFAULT_BASELINES)
    strategies = baselines + ([args.score] if scoring else [])
    try:   # worlds, strategies, robots vs starts and parameters, before any run
        sweep = parse_sweep({"worlds": [r for _, r in refs], "strategies": strategies,
                             "robots": robots, "seeds": seeds, "params": params},
                            where=f"{args.split} ({on} split)")
    except SweepError as exc:
        return _error(prog, str(exc))
    baseline_specs = [spec for _, spec in sweep.strategies[:len(baselines)]]
    worlds = _spread(cheapest_first(refs), args.max_worlds)
    instances = Instances(tuple(worlds), tuple(robots), tuple(seeds), params)
    study = args.study or ("score" if scoring else f"{family.name}_seed{args.seed}")
    out = Path(args.out) if args.out else None
    common = dict(baselines=baseline_specs, workers=args.workers, scheduler=args.scheduler,
                  run_fn=run_fn)
    try:
        if scoring:
            label, spec = sweep.strategies[-1]
            result = score_strategy(spec, instances, args.db, study, tag=on, **common)
            print(tune_record.score_line(label, on, result))
            return 1 if result.failed else 0
        log = tune_record.TrialLog(out / "trials.csv" if out else None, family)
        found = search(family, instances, args.db, study, args.trials, seed=args.seed,
                       rungs=args.rungs, startup_trials=args.startup_trials,
                       on_trial=log.write, **common)
        validation_names = split.names("validation")
        validation = [(n, str((Path(args.worlds_dir) / f"{n}.yaml").resolve()))
                      for n in validation_names]
        for name, ref in validation:
            split.check_world(name, ref, ("validation",))
        val_instances = instances.subset(cheapest_first(validation))
        val_score = score_strategy(found.best.spec, val_instances, args.db, study, **common)
        # A cheap subset that CI reruns with the strategy file (test_tune_strategy.py; a name
        # does not change a run): the first seed on the two validation worlds from the median
        # area up (the smallest houses tie every strategy to the planning tick: no check).
        middle = len(val_instances.worlds) // 2
        check_instances = Instances(val_instances.worlds[middle:middle + CHECK_WORLDS],
                                    instances.robots, instances.seeds[:1], params)
        check = score_strategy(found.best.spec, check_instances, args.db, study, tag="check",
                               **common)
        from coexplore.evaluation.tune_analysis import weights_analysis, world_features
        weights = weights_analysis(family, found.trials, world_features(instances.worlds))
        record = tune_record.search_record(command, args, family, instances, found, val_score,
                                           val_instances, check, check_instances, baselines,
                                           study_cost(args.db, study), weights)
        if out:
            tune_record.write_yaml(out / "search.yaml", record)
            tune_record.plot_learning_curve(log.rows, out / "learning_curve.png",
                                            validation=val_score.score)
        if args.write_strategy:
            tune_record.write_strategy(args.write_strategy, family, found.best, args.name,
                                       command, val_score)
    except SplitError as exc:
        return _error(prog, str(exc))
    except (StoreError, ValueError) as exc:
        return _error(prog, f"--db {exc}" if isinstance(exc, StoreError) else str(exc))
    except sqlite3.Error as exc:
        return _error(prog, f"--db {args.db}: cannot use the results database: {exc} (runs "
                            "stored so far are kept; rerun to resume)")
    except OSError as exc:
        return _error(prog, f"cannot write the results: {exc.strerror or exc}")
    print(tune_record.summary_line(found, val_score), file=sys.stderr)
    return 0
