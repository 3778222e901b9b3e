"""The bracket section of ``coexplore report`` (issue 14): each strategy's time against the
configuration's lower bound ``t_lb`` and full-knowledge reference ``t_ref``.

Bounds come from the results database's ``bounds`` table (``coexplore bound ... --db``), one per
configuration (world, robots, seed, overrides), matched to runs by
:func:`~coexplore.evaluation.store.bound_key_of_row`. Per run:

- ``T/T_LB``: ``t_complete`` over the lower bound at the coverage the run ended with (a run may
  complete with a few cells never seen, so the full-coverage bound would not bound it);
- ``T99/T_LB99``: ``t_99`` over ``t_lb_99``;
- ``T/T_ref``: ``t_complete`` over ``t_ref`` (below 1: the strategy beat the reference heuristic).

Writes ``bounds.csv`` and ``bounds.md`` (per world × strategy × robots: means, and the ratios'
mean ± std) and ``bounds_ratio.png`` (T/T_ref and T/T_LB against robots).
"""
from __future__ import annotations

import csv
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple

from coexplore.evaluation.bounds import bound_at
from coexplore.evaluation.stats import describe
from coexplore.evaluation.store import bound_key_of_row

__all__ = ["run_ratios", "write_bounds_report"]

Group = Tuple[str, str, int]


def _ratio(a: Optional[float], b: Optional[float]) -> Optional[float]:
    return None if a is None or not b else float(a) / float(b)


def run_ratios(run: Mapping[str, Any], bounds: Mapping[str, Any]) -> Dict[str, Optional[float]]:
    """The bound-relative numbers of one run (see the module docstring)."""
    lb_final = bound_at(bounds.get("lb_curve") or [], run.get("final_coverage") or 0.0)
    return {"t_lb": bounds.get("t_lb"), "t_lb_final": lb_final, "t_lb_99": bounds.get("t_lb_99"),
            "t_ref": bounds.get("t_ref"), "t_complete": run.get("t_complete"),
            "t_99": run.get("t_99"),
            "T/T_LB": _ratio(run.get("t_complete"), lb_final),
            "T99/T_LB99": _ratio(run.get("t_99"), bounds.get("t_lb_99")),
            "T/T_ref": _ratio(run.get("t_complete"), bounds.get("t_ref"))}


def _fmt(value: Optional[float], digits: int = 2) -> str:
    return "—" if value is None else f"{value:.{digits}f}"


def write_bounds_report(out: Path, groups: Mapping[Group, Sequence[Mapping[str, Any]]],
                        bounds: Mapping[Tuple, Mapping[str, Any]], worlds: Sequence[str],
                        strategies: Sequence[str], plots: bool = True) -> List[Path]:
    """Writes the files (none when no run has bounds); returns them."""
    rows: List[Dict[str, Any]] = []
    for (world, strategy, n), runs in sorted(groups.items()):
        ratios = [run_ratios(r, bounds[bound_key_of_row(r)]) for r in runs
                  if bound_key_of_row(r) in bounds]
        if not ratios:
            continue
        row: Dict[str, Any] = {"world": world, "strategy": strategy, "n_robots": n,
                               "runs": len(ratios)}
        for key in ("t_lb", "t_lb_99", "t_ref", "t_complete", "t_99"):
            row[f"mean_{key}"] = describe([r[key] for r in ratios]).mean
        for key, name in (("T/T_LB", "t_over_lb"), ("T99/T_LB99", "t99_over_lb99"),
                          ("T/T_ref", "t_over_ref")):
            d = describe([r[key] for r in ratios])
            row[f"{name}_mean"], row[f"{name}_std"] = d.mean, d.std
        rows.append(row)
    if not rows:
        return []
    header = list(rows[0].keys())
    csv_path = out / "bounds.csv"
    with csv_path.open("w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=header)
        writer.writeheader()
        for row in rows:
            writer.writerow({k: ("" if v is None else v) for k, v in row.items()})
    by_key = {(r["world"], r["strategy"], r["n_robots"]): r for r in rows}
    lines = ["# Exploration time against the bracket [T_LB, T_ref]", "",
             "T_LB: proven lower bound (no strategy can be faster in this simulator); T_ref: the "
             "same team with the map known (greedy viewpoint cover, min-max routes, driven in "
             "the simulator). Cells: mean T/T_ref (mean T/T_LB); T = t_complete, T_LB at the "
             "run's final coverage. See docs/evaluation.md.", ""]
    for world in worlds:
        robots = sorted({k[2] for k in by_key if k[0] == world})
        if not robots:
            continue
        lines += [f"## {world}", "", "| | " + " | ".join(f"{n} robots" for n in robots) + " |",
                  "|---|" + "---:|" * len(robots)]
        first = {n: next((by_key[k] for k in by_key if k[0] == world and k[2] == n), None)
                 for n in robots}
        lines.append("| T_LB / T_ref (s) | " + " | ".join(
            f"{_fmt(first[n]['mean_t_lb'], 0)} / {_fmt(first[n]['mean_t_ref'], 0)}"
            if first[n] else "" for n in robots) + " |")
        for strategy in strategies:
            cells = []
            for n in robots:
                r = by_key.get((world, strategy, n))
                cells.append("" if r is None else
                             f"{_fmt(r['t_over_ref_mean'])} ({_fmt(r['t_over_lb_mean'], 1)})")
            if any(cells):
                lines.append(f"| {strategy} | " + " | ".join(cells) + " |")
        lines.append("")
    md_path = out / "bounds.md"
    md_path.write_text("\n".join(lines))
    paths = [md_path, csv_path]
    if plots:
        paths.append(_plot(out, rows, worlds, strategies))
    return paths


def _plot(out: Path, rows: Sequence[Mapping[str, Any]], worlds: Sequence[str],
          strategies: Sequence[str]) -> Path:
    import matplotlib.pyplot as plt
    shown = [w for w in worlds if any(r["world"] == w for r in rows)]
    fig, axes = plt.subplots(2, len(shown), figsize=(4.6 * len(shown), 7.0), squeeze=False)
    cycle = plt.get_cmap("tab10").colors
    for col, world in enumerate(shown):
        for row_index, (key, label) in enumerate((("t_over_ref", "T / T_ref"),
                                                  ("t_over_lb", "T / T_LB"))):
            ax = axes[row_index][col]
            for i, strategy in enumerate(strategies):
                pts = sorted((r["n_robots"], r[f"{key}_mean"], r[f"{key}_std"] or 0.0)
                             for r in rows if r["world"] == world and r["strategy"] == strategy
                             and r[f"{key}_mean"] is not None)
                if pts:
                    xs, ms, ss = zip(*pts)
                    ax.errorbar([x + 0.03 * (i - len(strategies) / 2) for x in xs], ms, yerr=ss,
                                label=strategy, color=cycle[i % len(cycle)], marker="o",
                                markersize=3, capsize=2, linewidth=1.2)
            if key == "t_over_ref":
                ax.axhline(1.0, color="k", linewidth=0.8, linestyle="--")
                floor = sorted({(r["n_robots"], r["mean_t_lb"] / r["mean_t_ref"])
                                for r in rows if r["world"] == world and r["mean_t_lb"]
                                and r["mean_t_ref"]})
                if floor:
                    ax.plot(*zip(*floor), color="grey", linestyle=":", label="T_LB / T_ref")
            ax.set_xticks(sorted({r["n_robots"] for r in rows if r["world"] == world}))
            ax.set_title(f"{world}: {label}")
            ax.set_xlabel("robots")
            ax.set_ylabel(label)
            ax.grid(alpha=0.3)
    axes[0][-1].legend(fontsize=7)
    fig.tight_layout()
    path = out / "bounds_ratio.png"
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
