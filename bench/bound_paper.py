#!/usr/bin/env python3
"""The paper protocol's stored v1 runs against the bracket [T_LB, T_ref] (issue 14, item 5).

Reads docs/results/runs.csv (the v1 sweep of bench/paper.yaml, fidelity ``ideal``), loads it
into a results database, computes ``coexplore bound`` for every (world, robots, seed) of the
chosen seeds with the sweep's parameters plus V1_BEHAVIOUR (bounds are cached, so a rerun only
reports), stores them next to the runs and writes the report's bracket files into --out:
bounds_tables.md, bounds.csv, bounds_ratio.png and bounds_configs.csv (one row per
configuration).

    nice python3 bench/bound_paper.py --seeds 0,1,2 --out docs/results

docs/results was made with the bounds of ``coexplore bound --sweep`` (the paper sweep's params
plus ``fidelity: ideal``, seeds 0-2) stored in a database and passed with --bounds-from.
"""
from __future__ import annotations

import argparse
import csv
import shutil
import sys
import tempfile
from pathlib import Path

from coexplore.evaluation.bracket import configuration_bounds
from coexplore.evaluation.report import write_report
from coexplore.evaluation.store import ResultStore
from coexplore.evaluation.sweep import RunSpec
from coexplore.sim.params import V1_BEHAVIOUR

ROOT = Path(__file__).resolve().parents[1]
REAL = ("t_90", "t_95", "t_99", "t_complete", "final_coverage", "distance_total", "sim_time",
        "wall_time", "cycle_ms_p50", "cycle_ms_p95")


def _value(text: str):
    if text == "":
        return None
    try:
        number = float(text)
    except ValueError:
        return text
    return int(number) if number.is_integer() and "." not in text and "e" not in text else number


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", default=str(ROOT / "docs/results/runs.csv"))
    parser.add_argument("--seeds", default="0,1,2", help="comma-separated seeds to bound")
    parser.add_argument("--out", default=str(ROOT / "docs/results"))
    parser.add_argument("--db", default=None, help="database to build (default: a temporary one)")
    parser.add_argument("--bounds-from", default=None, metavar="DB",
                        help="take the bounds from this database (written by 'coexplore bound "
                             "--sweep ... --db DB') instead of computing them")
    args = parser.parse_args()
    seeds = [int(s) for s in args.seeds.split(",") if s.strip()]
    work = Path(tempfile.mkdtemp(prefix="bound_paper_"))
    db = Path(args.db) if args.db else work / "paper.sqlite"
    configs = {}
    with ResultStore(db) as store, open(args.runs, newline="") as handle:
        stored = store.keys()
        for row in csv.DictReader(handle):
            if row["status"] != "ok" or int(row["seed"]) not in seeds:
                continue
            overrides = {k: _value(v) for k, v in
                         (item.split("=", 1) for item in row["overrides"].split(";") if item)}
            spec = RunSpec(world=row["world"], world_ref=row["world"], strategy=row["strategy"],
                           strategy_spec=row["strategy"], n_robots=int(row["n_robots"]),
                           seed=int(row["seed"]), params=overrides, sweep=row["sweep"])
            configs[(row["world"], int(row["n_robots"]), int(row["seed"]))] = overrides
            if spec.key() in stored:
                continue
            summary = {k: (None if row[k] == "" else float(row[k])) for k in REAL}
            summary["completed"] = row["completed"] == "1"
            store.record(spec, summary)
        given = {}
        if args.bounds_from:
            with ResultStore(args.bounds_from, readonly=True) as source:
                given = {(ref, n, seed): data for (ref, n, seed, _), data in source.bounds().items()}
        rows = []
        for (world, n, seed), overrides in sorted(configs.items()):
            result = given.get((world, n, seed)) or \
                configuration_bounds(world, n, seed, {**overrides, **V1_BEHAVIOUR})
            store.record_bounds(world, n, seed, overrides, result)
            rows.append({k: result.get(k) for k in (
                "world", "n_robots", "seed", "t_lb", "t_lb_90", "t_lb_95", "t_lb_99", "t_ref",
                "t_ref_90", "t_ref_95", "t_ref_99", "ref_coverage", "ref_viewpoints",
                "lb_wall_time", "ref_wall_time")})
            print(f"{world} {n} robots seed {seed}: t_lb {result['t_lb']:.1f} s, t_ref "
                  f"{result['t_ref']} s", file=sys.stderr, flush=True)
    report = work / "report"
    write_report(db, report, plots=True)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    shutil.copy(report / "bounds.md", out / "bounds_tables.md")
    for name in ("bounds.csv", "bounds_ratio.png"):
        shutil.copy(report / name, out / name)
    with (out / "bounds_configs.csv").open("w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    print(f"wrote {out}/bounds_tables.md, bounds.csv, bounds_ratio.png, bounds_configs.csv "
          f"({len(rows)} configurations)", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
