#!/usr/bin/python3
"""The paper protocol's stored runs against the bracket [T_LB, T_ref] (issue 14, item 5), both
fidelity profiles, in one command.

Profiles (each: stored runs -> the parameters its bounds are computed with -> output folder):

- ``ideal``: v1's sweep of bench/paper.yaml (docs/results/runs.csv, engine 5e553cb, recorded
  before the fidelity parameter existed); bounds with the runs' overrides plus
  ``coexplore.sim.params.V1_BEHAVIOUR`` (the values under which the engine reproduces v1 bit for
  bit); written to docs/results.
- ``stage``: the stage rerun (docs/results/stage/runs.csv, or a results database such as
  results/paper_stage.sqlite: then each configuration's bounds use the full ``params`` its runs
  recorded); written to docs/results/stage.

T_ref is driven under the profile's own fidelity (stage: robots are bodies that block and avoid
each other), since it is meant as a time the *same* simulated team achieves; T_LB does not depend
on fidelity (``LOWER_BOUND_PARAMS``) and is computed once per configuration for both. For every
(world, robots, seed) of the chosen seeds it computes ``coexplore bound`` (cached, see
``coexplore.evaluation.bracket``), stores the bounds next to the runs in a results database and
writes the report's bracket files: bounds_tables.md, bounds.csv, bounds_ratio.png and
bounds_configs.csv (one row per configuration, with the property check: how many runs it
bounds, the smallest run time over its bound, violations). It checks T_LB <= every run's
t_complete (at the run's final coverage), t_90/t_95/t_99 >= T_LB,90/95/99 and T_LB <= T_ref, and
exits 1 if any check fails.

    nice -n 10 /usr/bin/python3 bench/bound_paper.py --jobs 2                  # both profiles
    nice -n 10 /usr/bin/python3 bench/bound_paper.py --profile stage \\
        --stage-runs /tmp/paper_stage.sqlite --fresh-reference                   # after a rerun
"""
from __future__ import annotations

import argparse
import csv
import dataclasses
import math
import multiprocessing
import shutil
import sqlite3
import sys
import tempfile
import time
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence, Tuple

from coexplore.errors import main_of
from coexplore.evaluation.bounds import bound_at
from coexplore.evaluation.bracket import configuration_bounds
from coexplore.evaluation.report import write_report
from coexplore.evaluation.store import ResultStore, bound_key_of_row
from coexplore.evaluation.sweep import RunSpec
from coexplore.sim.params import V1_BEHAVIOUR, SimParams

ROOT = Path(__file__).resolve().parents[1]
REAL = ("t_90", "t_95", "t_99", "t_complete", "final_coverage", "achievable_coverage",
        "distance_total", "sim_time", "wall_time", "cycle_ms_p50", "cycle_ms_p95",
        "proximity_fraction", "robot_blocks")
PROFILES = {"ideal": (ROOT / "docs/results/runs.csv", ROOT / "docs/results"),
            "stage": (ROOT / "docs/results/stage/runs.csv", ROOT / "docs/results/stage")}
FIELDS = {f.name for f in dataclasses.fields(SimParams)}
Config = Tuple[str, int, int]           # world, robots, seed
CONFIG_COLUMNS = ("world", "n_robots", "seed", "t_lb", "t_lb_90", "t_lb_95", "t_lb_99", "t_ref",
                  "t_ref_90", "t_ref_95", "t_ref_99", "ref_coverage", "ref_viewpoints",
                  "lb_wall_time", "ref_wall_time")


def _value(text: str):
    if text == "":
        return None
    try:
        number = float(text)
    except ValueError:
        return text
    return int(number) if number.is_integer() and "." not in text and "e" not in text else number


def load_runs(profile: str, source: Path, db: Path) -> Dict[Config, Dict[str, Any]]:
    """Puts the profile's stored runs into the results database ``db`` (from a runs.csv or a
    copy of a results database) and returns {configuration: {"overrides", "params"}}: the
    parameters its bounds are computed with."""
    configs: Dict[Config, Dict[str, Any]] = {}
    if source.suffix in (".sqlite", ".db"):
        shutil.copy(source, db)
        with ResultStore(db) as store:
            for row in store.runs():
                config = (row["world_ref"], int(row["n_robots"]), int(row["seed"]))
                recorded = {k: v for k, v in (row.get("params") or {}).items() if k in FIELDS}
                params = {**recorded, **row["overrides"]}
                if profile == "ideal" and "fidelity" not in row["overrides"]:
                    params.update(V1_BEHAVIOUR)
                entry = configs.setdefault(config, {"overrides": row["overrides"], "params": params})
                if entry["overrides"] != row["overrides"] or entry["params"] != params:
                    raise SystemExit(f"{source}: runs of {config} differ in their parameters; "
                                     "bound one sweep at a time")
        return configs
    with ResultStore(db) as store, source.open(newline="") as handle:
        stored = store.keys()
        for row in csv.DictReader(handle):
            if row["status"] != "ok":
                continue
            overrides = {k: _value(v) for k, v in
                         (item.split("=", 1) for item in row["overrides"].split(";") if item)}
            spec = RunSpec(world=row["world"], world_ref=row["world"], strategy=row["strategy"],
                           strategy_spec=row["strategy"], n_robots=int(row["n_robots"]),
                           seed=int(row["seed"]), params=overrides, sweep=row["sweep"])
            params = dict(overrides)
            if profile == "ideal" and "fidelity" not in overrides:
                params.update(V1_BEHAVIOUR)     # v1's runs predate the fidelity parameter
            configs[(row["world"], int(row["n_robots"]), int(row["seed"]))] = {
                "overrides": overrides, "params": params}
            if spec.key() in stored:
                continue
            summary = {k: _value(row[k]) if row.get(k, "") != "" else None for k in REAL}
            summary = {k: (None if v is None else float(v)) for k, v in summary.items()}
            summary["completed"] = row["completed"] == "1"
            if row.get("fidelity"):
                summary["params"] = {"fidelity": row["fidelity"]}
            store.record(spec, summary)
    return configs


def _bound_unit(unit):
    """One (world, robots, seed): the bounds of each profile (worker process)."""
    out = []
    for profile, (world, n, seed), params, fresh, only_cached in unit:
        begin = time.perf_counter()
        result = configuration_bounds(world, n, seed, params, cached_reference=not fresh,
                                      only_cached=only_cached)
        if result is not None:
            out.append((profile, (world, n, seed), result, time.perf_counter() - begin))
    return out


def check(run: Dict[str, Any], bounds: Dict[str, Any]) -> List[str]:
    """The property T_LB <= the run's times (a violation means a bug in the bound)."""
    problems = []
    eps = 1e-9
    final = bound_at(bounds.get("lb_curve") or [], run.get("final_coverage") or 0.0)
    if run.get("t_complete") is not None and final is not None and run["t_complete"] < final - eps:
        problems.append(f"t_complete {run['t_complete']} < T_LB(final coverage "
                        f"{run['final_coverage']}) {final:.3f}")
    for level in ("90", "95", "99"):
        t, lb = run.get(f"t_{level}"), bounds.get(f"t_lb_{level}")
        if t is not None and lb is not None and t < lb - eps:
            problems.append(f"t_{level} {t} < T_LB,{level} {lb:.3f}")
    return problems


def _rows(path: Path) -> List[Dict[str, Any]]:
    if not path.is_file():
        return []
    with path.open(newline="") as handle:
        return [{k: _value(v) for k, v in row.items()} for row in csv.DictReader(handle)]


def _f(value, digits: int = 2) -> str:
    return "—" if value is None or value == "" else f"{float(value):.{digits}f}"


def write_summary(path: Path, outs: Dict[str, Path]) -> None:
    """bounds_summary.md: per configuration (world, robots; means over seeds) the bracket and the
    best strategy's ratios of every profile whose bounds.csv exists, and the property checks."""
    lines = ["# The paper protocol against [T_LB, T_ref]: both profiles", "",
             "Generated by bench/bound_paper.py from each profile's bounds.csv and "
             "bounds_configs.csv (means over the seeds; the best strategy is the one with the "
             "lowest mean t_complete; ratios are means of per-run ratios; T_LB at the run's final "
             "coverage). See [bounds.md](bounds.md).", ""]
    tables = {name: _rows(out / "bounds.csv") for name, out in outs.items()}
    configs = {name: _rows(out / "bounds_configs.csv") for name, out in outs.items()}
    names = [n for n in outs if tables[n]]
    header = "| world | robots | T_LB (s) | T_LB,99 |"
    rule = "|---|---:|---:|---:|"
    for name in names:
        header += f" T_ref {name} | best {name}: T | T/T_LB | t99/T_LB,99 | T/T_ref |"
        rule += "---:|---|---:|---:|---:|"
    lines += [header, rule]
    keys = sorted({(r["world"], int(r["n_robots"])) for n in names for r in tables[n]})
    for world, n in keys:
        cells = []
        first = None
        for name in names:
            group = [r for r in tables[name] if r["world"] == world and int(r["n_robots"]) == n]
            if not group:
                cells.append("| | | | |")
                continue
            best = min(group, key=lambda r: float(r["mean_t_complete"]))
            first = first or best
            cells.append(f" {_f(best['mean_t_ref'], 0)} | {best['strategy']} "
                         f"{_f(best['mean_t_complete'], 0)} | {_f(best['t_over_lb_mean'], 1)} | "
                         f"{_f(best['t99_over_lb99_mean'], 1)} | {_f(best['t_over_ref_mean'])} |")
        lines.append(f"| {world} | {n} | {_f(first['mean_t_lb'], 1)} | {_f(first['mean_t_lb_99'], 1)} |"
                     + "".join(cells))
    lines += ["", "Every strategy per profile: " + ", ".join(
        f"[{name}]({(outs[name] / 'bounds_tables.md').relative_to(path.parent)})"
        if (outs[name] / "bounds_tables.md").is_relative_to(path.parent) else name
        for name in names) + ".", "", "## The property T_LB <= every run, T_LB <= T_ref", "",
        "| profile | configurations | seeds | runs checked | violations | smallest T/T_LB | "
        "T_LB <= T_ref |", "|---|---:|---:|---:|---:|---:|---|"]
    for name in names:
        rows = configs[name]
        if not rows:
            continue
        lowest = min((r for r in rows if r.get("min_t_over_lb") not in (None, "")),
                     key=lambda r: float(r["min_t_over_lb"]), default=None)
        ref_ok = all(r["t_ref"] in (None, "") or float(r["t_lb"]) <= float(r["t_ref"]) for r in rows)
        where = "" if lowest is None else (f"{_f(lowest['min_t_over_lb'])} ({lowest['world']}, "
                                           f"{lowest['n_robots']} robots, seed {lowest['seed']})")
        lines.append(f"| {name} | {len(rows)} | {len({r['seed'] for r in rows})} | "
                     f"{sum(int(r.get('runs_checked') or 0) for r in rows)} | "
                     f"{sum(int(r.get('violations') or 0) for r in rows)} | {where} | "
                     f"{'yes' if ref_ok else 'NO'} |")
    lines.append("")
    path.write_text("\n".join(lines))


def _main(argv: Sequence[str]) -> Optional[int]:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--profile", default="ideal,stage", help="ideal, stage or both (default)")
    parser.add_argument("--ideal-runs", default=str(PROFILES["ideal"][0]),
                        help="runs.csv or results database of the ideal profile")
    parser.add_argument("--stage-runs", default=str(PROFILES["stage"][0]),
                        help="runs.csv or results database of the stage profile")
    parser.add_argument("--seeds", default=None, help="comma-separated seeds (default: all)")
    parser.add_argument("--jobs", type=int, default=1, help="worker processes")
    parser.add_argument("--fresh-reference", action="store_true",
                        help="drive every reference again (after an engine change); lower "
                             "bounds still come from the cache")
    parser.add_argument("--out-ideal", default=str(PROFILES["ideal"][1]))
    parser.add_argument("--out-stage", default=str(PROFILES["stage"][1]))
    parser.add_argument("--summary", default=str(ROOT / "docs/results/bounds_summary.md"),
                        help="both profiles side by side (from the files in --out-ideal/--out-stage)")
    parser.add_argument("--work", default=None, help="keep the databases here (default: temporary)")
    parser.add_argument("--no-plots", action="store_true")
    parser.add_argument("--only-cached", action="store_true",
                        help="report the configurations whose reference is cached, drive none")
    parser.add_argument("--descending", action="store_true",
                        help="last seed first (a second process filling the same cache from the "
                             "other end; each configuration is looked up when its turn comes)")
    args = parser.parse_args(argv)
    begin = time.perf_counter()
    profiles = [p.strip() for p in args.profile.split(",") if p.strip()]
    for profile in profiles:
        if profile not in PROFILES:
            parser.error(f"--profile: unknown profile {profile!r} (ideal, stage)")
    seeds = None if args.seeds is None else {int(s) for s in args.seeds.split(",") if s.strip()}
    work = Path(args.work) if args.work else Path(tempfile.mkdtemp(prefix="bound_paper_"))
    work.mkdir(parents=True, exist_ok=True)
    sources = {"ideal": Path(args.ideal_runs), "stage": Path(args.stage_runs)}
    outs = {"ideal": Path(args.out_ideal).resolve(), "stage": Path(args.out_stage).resolve()}
    configs: Dict[str, Dict[Config, Dict[str, Any]]] = {}
    for profile in profiles:
        db = work / f"{profile}.sqlite"
        if db.exists():
            db.unlink()
        configs[profile] = {c: v for c, v in load_runs(profile, sources[profile], db).items()
                            if seeds is None or c[2] in seeds}
    # one unit per configuration, both profiles in the same worker (they share the reference's
    # viewpoint planning in-process and the lower bound through the cache); seeds first, so an
    # interrupted pass leaves whole seeds
    keys = sorted({c for p in profiles for c in configs[p]}, key=lambda c: (c[2], c[0], c[1]),
                  reverse=args.descending)
    units = [[(p, c, configs[p][c]["params"], args.fresh_reference, args.only_cached)
              for p in profiles if c in configs[p]] for c in keys]
    results: Dict[str, Dict[Config, Dict[str, Any]]] = {p: {} for p in profiles}
    with multiprocessing.Pool(max(1, args.jobs)) as pool:
        for done, unit in enumerate(pool.imap(_bound_unit, units), 1):
            for profile, config, result, seconds in unit:
                results[profile][config] = result
                print(f"[{done}/{len(units)} {time.perf_counter() - begin:7.0f} s] {profile} "
                      f"{config[0]} {config[1]} robots seed {config[2]}: t_lb {result['t_lb']:.1f} s,"
                      f" t_ref {result['t_ref']} s ({seconds:.0f} s)", file=sys.stderr, flush=True)
    failures = 0
    for profile in profiles:
        db = work / f"{profile}.sqlite"
        rows = []
        with ResultStore(db) as store:
            for config, result in sorted(results[profile].items()):
                store.record_bounds(*config, configs[profile][config]["overrides"], result)
            runs = store.runs()
            by_config: Dict[Config, List[Dict[str, Any]]] = {}
            for run in runs:
                by_config.setdefault((run["world_ref"], int(run["n_robots"]), int(run["seed"])),
                                     []).append(run)
            stored = store.bounds()
            for config, result in sorted(results[profile].items()):
                checked, problems, lowest = 0, [], math.inf
                for run in by_config.get(config, []):
                    bounds = stored.get(bound_key_of_row(run))
                    if bounds is None:
                        continue
                    checked += 1
                    problems += [f"{run['strategy']}: {p}" for p in check(run, bounds)]
                    final = bound_at(bounds.get("lb_curve") or [], run.get("final_coverage") or 0.0)
                    if run.get("t_complete") is not None and final:
                        lowest = min(lowest, run["t_complete"] / final)
                if result.get("t_ref") is not None and result["t_lb"] > result["t_ref"] + 1e-9:
                    problems.append(f"T_LB {result['t_lb']:.3f} > T_ref {result['t_ref']}")
                for problem in problems:
                    print(f"VIOLATION {profile} {config}: {problem}", file=sys.stderr)
                failures += len(problems)
                row = {k: result.get(k) for k in CONFIG_COLUMNS}
                row.update({"runs_checked": checked, "min_t_over_lb": lowest if checked else None,
                            "violations": len(problems)})
                rows.append(row)
        print(f"{profile}: {len(rows)} configurations, {sum(r['runs_checked'] for r in rows)} runs "
              f"checked against T_LB, {sum(r['violations'] for r in rows)} violations; smallest "
              f"T/T_LB {min((r['min_t_over_lb'] for r in rows if r['min_t_over_lb']), default=None)}",
              file=sys.stderr)
        report = work / f"report_{profile}"
        write_report(db, report, plots=not args.no_plots)
        out = outs[profile]
        out.mkdir(parents=True, exist_ok=True)
        shutil.copy(report / "bounds.md", out / "bounds_tables.md")
        for name in ("bounds.csv",) + (() if args.no_plots else ("bounds_ratio.png",)):
            shutil.copy(report / name, out / name)
        with (out / "bounds_configs.csv").open("w", newline="") as handle:
            writer = csv.DictWriter(handle, fieldnames=list(rows[0]))
            writer.writeheader()
            writer.writerows(rows)
        print(f"wrote {out}/bounds_tables.md, bounds.csv, bounds_ratio.png, bounds_configs.csv",
              file=sys.stderr)
    summary = Path(args.summary)
    write_summary(summary, outs)
    print(f"wrote {summary}", file=sys.stderr)
    print(f"done in {time.perf_counter() - begin:.0f} s wall; work files in {work}", file=sys.stderr)
    return 1 if failures else 0


main = main_of("bench/bound_paper.py", _main)


if __name__ == "__main__":
    sys.exit(main())
