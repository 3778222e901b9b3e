#!/usr/bin/python3
"""The team-size table of docs/results/comm/robots.md from a store of bench/comm_robots.yaml.

Per team size and communication setting: how many runs reached 99 % of the building in the
team map (``t_99``) and at the base station (``t_base_99``), their mean with a never-reached
time counted as ``max_time`` (so a lower bound where some never reached it), and the mean of
the per-instance ratios to the same instance (world, strategy, team size) at ``comm_range: inf``.

    /usr/bin/python3 tools/comm_robots_table.py results/comm_robots.sqlite
"""
from __future__ import annotations

import argparse
import json
import math
import sqlite3
import sys
from collections import defaultdict
from typing import Dict, List, Tuple

#: (comm_range, coordination, comm_return) -> the setting's name in the table, in table order
SETTINGS = [((math.inf, "centralised", False), "inf"),
            ((5.0, "centralised", False), "5 m, centralised"),
            ((5.0, "centralised", True), "5 m, centralised + return"),
            ((5.0, "decentralised", False), "5 m, decentralised"),
            ((5.0, "decentralised", True), "5 m, decentralised + return"),
            ((2.0, "decentralised", False), "2 m, decentralised"),
            ((2.0, "decentralised", True), "2 m, decentralised + return")]


def setting_of(params: dict) -> Tuple[float, str, bool]:
    """A run's communication setting from its recorded parameters (inf is stored as null)."""
    comm_range = params.get("comm_range")
    comm_range = math.inf if comm_range is None else float(comm_range)
    return (comm_range, str(params.get("coordination", "centralised")),
            bool(params.get("comm_return", False)))


def table(db: str) -> str:
    """The markdown table (see the module docstring)."""
    rows = sqlite3.connect(db).execute(
        "select world, strategy, n_robots, t_99, t_base_99, params from runs "
        "where status = 'ok'").fetchall()
    if not rows:
        raise ValueError(f"{db}: no finished runs")
    runs: Dict[Tuple, Dict[Tuple, Tuple[float, float, bool, bool]]] = defaultdict(dict)
    max_time = None
    for world, strategy, n, t99, tb99, params_json in rows:
        params = json.loads(params_json)
        max_time = float(params["max_time"])
        runs[setting_of(params)][(world, strategy, n)] = (
            max_time if t99 is None else t99, max_time if tb99 is None else tb99,
            t99 is not None, tb99 is not None)
    base = runs.get((math.inf, "centralised", False), {})
    teams = sorted({key[2] for setting in runs.values() for key in setting})
    lines = [f"| robots | setting | runs | t_99 reached | mean t_99 (× inf) | t_base_99 reached "
             f"| mean t_base_99 (× inf) |", "|---|---|---|---|---|---|---|"]
    for n in teams:
        for key, name in SETTINGS:
            cell = {k: v for k, v in runs.get(key, {}).items() if k[2] == n}
            if not cell:
                continue

            def summary(column: int) -> str:
                values = [v[column] for v in cell.values()]
                reached = sum(v[column + 2] for v in cell.values())
                ratios = [v[column] / base[k][column] for k, v in cell.items() if k in base]
                bound = "≥ " if reached < len(values) else ""
                ratio = f", {bound}{sum(ratios) / len(ratios):.2f}×" if ratios and key != \
                    SETTINGS[0][0] else ""
                return f"{reached}/{len(values)}", f"{bound}{sum(values) / len(values):.0f} s{ratio}"

            r99, m99 = summary(0)
            rb, mb = summary(1)
            lines.append(f"| {n} | {name} | {len(cell)} | {r99} | {m99} | {rb} | {mb} |")
    lines.append("")
    lines.append(f"Never reached counts as max_time = {max_time:g} s (≥: a lower bound).")
    return "\n".join(lines)


def main(argv: List[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("db", help="results store of bench/comm_robots.yaml")
    args = parser.parse_args(argv)
    try:
        print(table(args.db))
    except (ValueError, sqlite3.Error) as exc:
        print(f"comm_robots_table: error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
