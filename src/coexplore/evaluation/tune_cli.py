"""Entry points of ``coexplore split`` and ``coexplore tune`` (issue 25; docs/tuning.md).

Both return the exit code: 0 success, 1 some runs failed (tune; recorded in the store), 2 bad
arguments, manifest, world or database (a one-line error on stderr, nothing run).
"""
from __future__ import annotations

import argparse
import sqlite3
import sys
from typing import Optional, Sequence

__all__ = ["split_main", "split_parser"]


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
