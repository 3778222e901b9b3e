#!/usr/bin/python3
"""A strategy's % vs a baseline in a sweep with its *false dones* taken out (issue 25's report).

A false done is a run that ended ``completed`` (the team found no frontier left) while it had
seen less than ``--share`` (default ``FALSE_DONE_SHARE``, 0.9) of what it could see (final
coverage below that share of the achievable coverage; coexplore.evaluation.false_done, the rule
``coexplore rank`` and ``coexplore tune`` apply): its ``t_complete`` is not an exploration time,
and a mean over ratios rewards it. ("as recorded" below is the comparison without the rule.) Prints, overall and per robot count, the mean % saving over the worlds with its 95 %
bootstrap interval (as ``coexplore rank``) three ways: as recorded; with every instance in which
``--strategy`` false-done left out; with those runs counted at ``--max-time``. Lists the false
dones of every strategy of the sweep.

  /usr/bin/python3 tools/tuned_false_dones.py --db results/tune.sqlite --sweep tuned_test
"""
from __future__ import annotations

import argparse
import sqlite3
import sys
from typing import Dict, List, Tuple


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--db", default="results/tune.sqlite")
    parser.add_argument("--sweep", required=True)
    parser.add_argument("--strategy", default="coexplore_tuned")
    parser.add_argument("--baseline", default="nextfrontier")
    from coexplore.evaluation.false_done import FALSE_DONE_SHARE, is_false_done
    parser.add_argument("--share", type=float, default=FALSE_DONE_SHARE)
    parser.add_argument("--max-time", type=float, default=1200.0)
    args = parser.parse_args(argv)
    from coexplore.evaluation.ranking import percent_vs_baseline

    db = sqlite3.connect(f"file:{args.db}?mode=ro", uri=True)
    rows = db.execute(
        "select r.world, r.n_robots, r.seed, r.strategy, r.t_complete, r.completed, "
        "r.final_coverage, r.achievable_coverage from runs r join run_sweeps s "
        "on s.run_id = r.id where s.sweep = ?", (args.sweep,)).fetchall()
    if not rows:
        print(f"no runs of sweep {args.sweep!r} in {args.db}", file=sys.stderr)
        return 2
    false_dones: List[Tuple] = [
        r for r in rows if is_false_done({"completed": r[5], "final_coverage": r[6],
                                          "achievable_coverage": r[7]}, args.share)]
    for r in false_dones:
        print(f"false done: {r[3]} on {r[0]}, {r[1]} robots, seed {r[2]}: t_complete {r[4]:.0f} s "
              f"at coverage {r[6]:.3f} of achievable {r[7]:.3f}")
    own = {(r[0], r[1], r[2]) for r in false_dones if r[3] == args.strategy}
    for mode in ("as recorded", "false dones left out", f"false dones at {args.max_time:g} s"):
        table: Dict[Tuple, Dict[str, float]] = {}
        for world, n, seed, strategy, t, *_ in rows:
            key = (world, n, seed)
            if key in own and mode == "false dones left out":
                continue
            if key in own and strategy == args.strategy and mode.startswith("false dones at"):
                t = args.max_time
            table.setdefault(key, {})[strategy] = t
        for robots in [None] + sorted({r[1] for r in rows}):
            sub = {k: v for k, v in table.items() if robots is None or k[1] == robots}
            mean, low, high, used = percent_vs_baseline(sub, [args.strategy],
                                                        args.baseline)[args.strategy]
            print(f"{mode:26s} robots {robots or 'all'}: {args.strategy} vs {args.baseline} "
                  f"{mean:+.1f} % [{low:+.1f}, {high:+.1f}] ({used} instances)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
