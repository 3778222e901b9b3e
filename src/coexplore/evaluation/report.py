"""``coexplore report``: plots and tables from a results database (issue 6, the paper's Figs. 4-6).

Writes into ``out_dir``:

- ``time_vs_robots.png`` (one panel per world) and ``time_vs_robots_<world>.png``: mean ± std of
  the metric against the number of robots, one line per strategy;
- ``coverage_<world>.png``: coverage over time (mean line, ± std band) per robot count;
- ``distance.png``: mean distance travelled per robot and the spread between robots;
- ``summary.md`` / ``summary.csv``: mean ± std per world × strategy × robots;
- ``comparison.md`` / ``comparison.csv``: % better than the baseline (nextfrontier) per world ×
  robots, per world and overall, with Mann–Whitney U p-values (see :mod:`.stats`);
- ``interaction.md`` / ``interaction.csv``: per strategy (per world and over all worlds) the mean
  ± std of ``proximity_fraction`` and ``robot_blocks`` (robot-robot interaction, issue 10);
- ``runs.csv``: every run (failed ones with their error);
- ``bounds.md`` / ``bounds.csv`` / ``bounds_ratio.png``: T / T_LB and T / T_ref per world ×
  strategy × robots, when the database holds bounds (``coexplore bound --db``; issue 14);
- ``README.md``: an index linking all of the above, with the headline table inline.
"""
from __future__ import annotations

import csv
import math
import os
from collections import OrderedDict
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from coexplore import atomic, paths
from coexplore.evaluation.metrics import Metric, get_metric
from coexplore.evaluation.ranking import best_of, tied
from coexplore.evaluation.stats import Comparison, compare_to_baseline, describe
from coexplore.evaluation.store import STATUS_FAILED, STATUS_OK, ResultStore

__all__ = ["write_report", "ReportError", "PREFERRED_WORLD_ORDER"]

PREFERRED_WORLD_ORDER = ("maze", "office", "open")
SAMPLE_PERIOD = 5.0
Group = Tuple[str, str, int]


class ReportError(ValueError):
    """The database cannot be reported on (missing, empty, unknown metric...)."""


def _fmt(value: Optional[float], digits: int = 1) -> str:
    return "—" if value is None or (isinstance(value, float) and math.isnan(value)) \
        else f"{value:.{digits}f}"


def _fmt_p(p: Optional[float]) -> str:
    if p is None:
        return "—"
    return "<0.001" if p < 0.001 else f"{p:.3f}"


def _csv_value(value: Any) -> Any:
    return "" if value is None else value


def _ordered(items: Sequence[str], preferred: Sequence[str]) -> List[str]:
    seen = list(OrderedDict.fromkeys(items))
    return [p for p in preferred if p in seen] + [i for i in seen if i not in preferred]


def _strategy_order() -> List[str]:
    try:
        from coexplore.allocation import strategy_names
        names = strategy_names()
    except Exception:  # noqa: BLE001 - ordering only
        names = []
    # The paper's order first.
    paper = ["nearest", "minpos", "nextfrontier", "coexplore", "co122"]
    return paper + [n for n in names if n not in paper]


def _slug(text: str) -> str:
    return "".join(c if c.isalnum() or c in "-_" else "_" for c in text)


# ---------------------------------------------------------------------------------------------

class _Data:
    """The runs of a database, grouped, with the metric evaluated."""

    def __init__(self, db: Path, metric: Metric, sweep: Optional[str]):
        with ResultStore(db, readonly=True) as store:   # a report never writes the database
            self.ok = store.runs(status=STATUS_OK, sweep=sweep)
            self.failed = store.runs(status=STATUS_FAILED, sweep=sweep)
            self.samples = store.samples([r["id"] for r in self.ok])
            self.sweeps = sorted({r["sweep"] for r in self.ok + self.failed})
            self.bounds = store.bounds()
        self.metric = metric
        self.worlds = _ordered([r["world"] for r in self.ok], PREFERRED_WORLD_ORDER)
        self.strategies = _ordered([r["strategy"] for r in self.ok], _strategy_order())
        self.robots = sorted({int(r["n_robots"]) for r in self.ok})
        self.groups: Dict[Group, List[Dict[str, Any]]] = {}
        for run in self.ok:
            self.groups.setdefault((run["world"], run["strategy"], int(run["n_robots"])),
                                   []).append(run)
        self.values = self.evaluate(metric)
        self.mixed = sorted(g for g, runs in self.groups.items()
                            if len({repr(r["overrides"]) for r in runs}) > 1)

    def evaluate(self, metric: Metric) -> Dict[Group, List[Optional[float]]]:
        """Group -> the metric's value for each of its runs."""
        return {g: [metric(r, self.samples.get(r["id"], [])) for r in runs]
                for g, runs in self.groups.items()}

    def robots_of(self, world: str) -> List[int]:
        return sorted({g[2] for g in self.groups if g[0] == world})


def write_report(db: Union[str, os.PathLike], out_dir: Union[str, os.PathLike],
                 metric: str = "t_complete", baseline: str = "nextfrontier",
                 sweep: Optional[str] = None, plots: bool = True) -> List[Path]:
    """Write the report of ``db`` into ``out_dir``; returns the files written (README first).

    ``metric``: a registered metric (``T_complete``, ``T_90``, ``T_95``, ``T_99``, ...).
    ``baseline``: the strategy the % differences are taken against. ``sweep``: only runs of
    that sweep name. ``plots=False`` writes the tables only. Raises :class:`ReportError` when
    there is nothing to report.
    """
    db = Path(db)
    if not paths.is_file(db):
        raise ReportError(f"no such results database: {db}")
    try:
        chosen = get_metric(metric)
    except ValueError as exc:
        raise ReportError(str(exc)) from None
    data = _Data(db, chosen, sweep)
    if not data.ok:
        what = f" of sweep {sweep!r}" if sweep else ""
        raise ReportError(f"{db}: no successful runs{what} to report "
                          f"({len(data.failed)} failed)")
    final = Path(out_dir)
    # Every file is written into a staging directory and moved into place when all are written:
    # a failure (a full disk) or a kill leaves the earlier report as it was.
    with atomic.staged_directory(final, protect=[db]) as out:
        files = _write_all(out, db, data, chosen, baseline, plots)
        return [final / f.relative_to(out) for f in files]


def _write_all(out: Path, db: Path, data: "_Data", chosen: Metric, baseline: str,
               plots: bool) -> List[Path]:
    import matplotlib
    matplotlib.use("Agg")

    written: List[Path] = []
    summary_rows = _summary_rows(data)
    written += _write_summary(out, data, summary_rows)
    comparisons = compare_to_baseline(data.values, baseline, chosen.lower_is_better,
                                      data.worlds, data.strategies) \
        if baseline in data.strategies else []
    written += _write_comparison(out, data, comparisons, baseline)
    interaction = _interaction_rows(data)
    written += _write_interaction(out, interaction)
    written += _write_runs(out, data)
    from coexplore.evaluation.bounds_report import write_bounds_report
    written += write_bounds_report(out, data.groups, data.bounds, data.worlds, data.strategies,
                                   plots)
    figures: List[Path] = []
    if plots:
        figures += _plot_time_vs_robots(out, data)
        figures += _plot_coverage(out, data)
        figures += _plot_distance(out, data)
    readme = _write_index(out, db, data, baseline, comparisons, written + figures, plots,
                          interaction)
    return [readme] + written + figures


# -- tables -------------------------------------------------------------------------------------

def _summary_rows(data: _Data) -> List[Dict[str, Any]]:
    rows = []
    for world in data.worlds:
        for strategy in data.strategies:
            for n in data.robots_of(world):
                if (world, strategy, n) not in data.values:
                    continue
                d = describe(data.values[(world, strategy, n)])
                rows.append({"world": world, "strategy": strategy, "n_robots": n,
                             "metric": data.metric.name, "n": d.n, "missing": d.missing,
                             "mean": d.mean, "std": d.std, "median": d.median,
                             "min": d.minimum, "max": d.maximum})
    return rows


def _write_csv(path: Path, header: Sequence[str], rows: Sequence[Mapping[str, Any]]) -> Path:
    with path.open("w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(header), extrasaction="ignore")
        writer.writeheader()
        for row in rows:
            writer.writerow({k: _csv_value(row.get(k)) for k in header})
    return path


def _write_summary(out: Path, data: _Data, rows: List[Dict[str, Any]]) -> List[Path]:
    csv_path = _write_csv(out / "summary.csv", ["world", "strategy", "n_robots", "metric", "n",
                                                "missing", "mean", "std", "median", "min",
                                                "max"], rows)
    by_key = {(r["world"], r["strategy"], r["n_robots"]): r for r in rows}
    lines = [f"# {data.metric.axis_label}: mean ± std per world, strategy and robot count", "",
             "Cells: mean ± std (runs with the metric; `+k` runs without it, e.g. not "
             "completed). Best mean per column in bold.", ""]
    for world in data.worlds:
        robots = data.robots_of(world)
        lines += [f"## {world}", "",
                  "| strategy | " + " | ".join(f"{n} robots" for n in robots) + " |",
                  "|---|" + "---:|" * len(robots)]
        best = {}
        for n in robots:
            means = [by_key[(world, s, n)]["mean"] for s in data.strategies
                     if (world, s, n) in by_key and by_key[(world, s, n)]["mean"] is not None]
            chosen = best_of(means, data.metric.lower_is_better)
            best[n] = means[chosen[0]] if chosen else None
        for strategy in data.strategies:
            cells = []
            for n in robots:
                row = by_key.get((world, strategy, n))
                if row is None:
                    cells.append("")
                    continue
                if row["mean"] is None:
                    text = f"— (0 +{row['missing']})"
                else:
                    text = f"{_fmt(row['mean'])} ± {_fmt(row['std'])} ({row['n']}"
                    text += f" +{row['missing']})" if row["missing"] else ")"
                if row["mean"] is not None and best[n] is not None and tied(row["mean"], best[n]):
                    text = f"**{text}**"
                cells.append(text)
            if any(cells):
                lines.append(f"| {strategy} | " + " | ".join(cells) + " |")
        lines.append("")
    md_path = out / "summary.md"
    md_path.write_text("\n".join(lines))
    return [md_path, csv_path]


def _comparison_dicts(comparisons: Sequence[Comparison]) -> List[Dict[str, Any]]:
    return [{"world": c.world if c.world is not None else "all", "strategy": c.strategy,
             "n_robots": c.n_robots if c.n_robots is not None else "all", "mean": c.mean,
             "baseline_mean": c.baseline_mean, "percent_better": c.percent,
             "p_value": c.p_value, "n": c.n, "baseline_n": c.baseline_n}
            for c in comparisons]


def headline_table(comparisons: Sequence[Comparison], worlds: Sequence[str],
                   strategies: Sequence[str], baseline: str) -> List[str]:
    """Markdown lines: strategy × (worlds, overall) of '% better (p)'."""
    per_world = {(c.world, c.strategy): c for c in comparisons if c.n_robots is None}
    lines = [f"| strategy | " + " | ".join(worlds) + " | overall |",
             "|---|" + "---:|" * (len(worlds) + 1)]
    for strategy in strategies:
        if strategy == baseline:
            continue
        cells = []
        for world in list(worlds) + [None]:
            c = per_world.get((world, strategy))
            cells.append("" if c is None else f"{_fmt(c.percent)} % (p {_fmt_p(c.p_value)})")
        if any(cells):
            lines.append(f"| {strategy} | " + " | ".join(cells) + " |")
    return lines


def _write_comparison(out: Path, data: _Data, comparisons: Sequence[Comparison],
                      baseline: str) -> List[Path]:
    rows = _comparison_dicts(comparisons)
    csv_path = _write_csv(out / "comparison.csv", ["world", "strategy", "n_robots", "mean",
                                                   "baseline_mean", "percent_better", "p_value",
                                                   "n", "baseline_n"], rows)
    direction = "lower" if data.metric.lower_is_better else "higher"
    lines = [f"# % better than {baseline} ({data.metric.axis_label})", ""]
    if not comparisons:
        lines += [f"The baseline strategy `{baseline}` has no runs in this database, so there is "
                  "nothing to compare against.", ""]
    else:
        lines += [
            f"Per world and robot count: `100 * (mean_{baseline} - mean) / mean_{baseline}` "
            f"({direction} is better, so positive = better than {baseline}). Per world: the "
            "mean over its robot counts; overall: the mean over every (world, robots) "
            "configuration. p: two-sided Mann–Whitney U of the runs against the baseline's "
            "(per world / overall: on runs normalised by the baseline's mean of their "
            "configuration, pooled).", "",
            "## Per world and overall", ""]
        lines += headline_table(comparisons, data.worlds, data.strategies, baseline)
        lines += ["", "## Per world and robot count", "",
                  "| world | strategy | robots | mean | "
                  f"{baseline} | % better | p | n | n {baseline} |",
                  "|---|---|---:|---:|---:|---:|---:|---:|---:|"]
        for c in comparisons:
            if c.n_robots is None:
                continue
            lines.append(f"| {c.world} | {c.strategy} | {c.n_robots} | {_fmt(c.mean)} | "
                         f"{_fmt(c.baseline_mean)} | {_fmt(c.percent)} | {_fmt_p(c.p_value)} | "
                         f"{c.n} | {c.baseline_n} |")
        lines.append("")
    md_path = out / "comparison.md"
    md_path.write_text("\n".join(lines))
    return [md_path, csv_path]


#: Robot-robot interaction metrics reported per strategy (interaction.md).
INTERACTION_METRICS = ("proximity_fraction", "robot_blocks")
ALL_WORLDS = "all worlds"


def fidelity_of(run: Mapping[str, Any]) -> str:
    """A run's ``fidelity`` parameter; runs recorded before it existed are v1's, ``ideal``."""
    return str((run.get("params") or {}).get("fidelity", "ideal"))


def _interaction_rows(data: _Data) -> List[Dict[str, Any]]:
    """Per world (and all worlds) x strategy: runs, fidelities and mean ± std of each
    interaction metric (runs without the key, recorded before it existed, are left out)."""
    rows = []
    for world in list(data.worlds) + [ALL_WORLDS]:
        for strategy in data.strategies:
            runs = [r for (w, s, _), group in data.groups.items() for r in group
                    if s == strategy and world in (w, ALL_WORLDS)]
            if not runs:
                continue
            row: Dict[str, Any] = {"world": world, "strategy": strategy, "runs": len(runs),
                                   "fidelity": "/".join(sorted({fidelity_of(r) for r in runs}))}
            for name in INTERACTION_METRICS:
                metric = get_metric(name)
                d = describe([metric(r, data.samples.get(r["id"], [])) for r in runs])
                row[f"{name}_mean"], row[f"{name}_std"], row[f"{name}_n"] = d.mean, d.std, d.n
            rows.append(row)
    return rows


def interaction_table(rows: Sequence[Mapping[str, Any]], world: str) -> List[str]:
    """Markdown table of the interaction rows of ``world`` (one line per strategy)."""
    lines = ["| strategy | runs | fidelity | near a teammate (≤ 1 m) | robot-robot blocks |",
             "|---|---:|---|---:|---:|"]
    for row in rows:
        if row["world"] != world:
            continue
        cells = []
        for name, digits, scale in (("proximity_fraction", 1, 100.0), ("robot_blocks", 1, 1.0)):
            mean, std = row[f"{name}_mean"], row[f"{name}_std"]
            unit = " %" if scale == 100.0 else ""
            cells.append("—" if mean is None else
                         f"{_fmt(mean * scale, digits)} ± {_fmt((std or 0.0) * scale, digits)}{unit}")
        lines.append(f"| {row['strategy']} | {row['runs']} | {row['fidelity']} | "
                     + " | ".join(cells) + " |")
    return lines


def _write_interaction(out: Path, rows: List[Dict[str, Any]]) -> List[Path]:
    header = ["world", "strategy", "runs", "fidelity"] + [
        f"{name}_{stat}" for name in INTERACTION_METRICS for stat in ("mean", "std", "n")]
    csv_path = _write_csv(out / "interaction.csv", header, rows)
    lines = ["# Robot-robot interaction per strategy", "",
             "Mean ± std over the runs: `proximity_fraction`, the fraction of robot-time within "
             "1 m of a teammate (live robot-steps with another live robot's centre within 1 m), "
             "and `robot_blocks`, robot-robot block events per run (a run of consecutive steps "
             "in which a robot's commanded step would overlap another robot's disc; always 0 "
             "under fidelity `ideal`, where robots pass through each other). Runs recorded "
             "before these keys existed have neither (—).", ""]
    for world in dict.fromkeys(r["world"] for r in rows):
        lines += [f"## {world}", ""] + interaction_table(rows, world) + [""]
    md_path = out / "interaction.md"
    md_path.write_text("\n".join(lines))
    return [md_path, csv_path]


def _write_runs(out: Path, data: _Data) -> List[Path]:
    header = ["id", "sweep", "world", "strategy", "n_robots", "seed", "status", "metric",
              "t_90", "t_95", "t_99", "t_complete", "completed", "final_coverage",
              "achievable_coverage", "distance_total", "sim_time", "wall_time", "cycle_ms_p50",
              "cycle_ms_p95", "proximity_fraction", "robot_blocks", "fidelity", "overrides", "error"]
    rows = []
    for run in sorted(data.ok + data.failed, key=lambda r: r["id"]):
        row = dict(run)
        row["metric"] = data.metric(run, data.samples.get(run["id"], [])) \
            if run["status"] == STATUS_OK else None
        row["overrides"] = ";".join(f"{k}={v}" for k, v in sorted(run["overrides"].items()))
        row["fidelity"] = fidelity_of(run) if run.get("params") is not None else ""
        row["error"] = (run.get("error") or "").splitlines()[0] if run.get("error") else ""
        rows.append(row)
    return [_write_csv(out / "runs.csv", header, rows)]


# -- figures ------------------------------------------------------------------------------------

def _colours(strategies: Sequence[str]) -> Dict[str, Any]:
    import matplotlib.pyplot as plt
    cycle = plt.get_cmap("tab10").colors
    return {s: cycle[i % len(cycle)] for i, s in enumerate(strategies)}


def _dodge(index: int, count: int, width: float = 0.2) -> float:
    """x offset of line ``index`` of ``count`` so error bars at one x do not hide each other."""
    return 0.0 if count <= 1 else width * (index / (count - 1) - 0.5)


def _metric_panel(ax, data: _Data, world: str, colours: Mapping[str, Any],
                  values: Mapping[Group, Sequence[Optional[float]]], ylabel: str) -> None:
    """Mean ± std of ``values`` against the number of robots, one line per strategy."""
    for index, strategy in enumerate(data.strategies):
        offset = _dodge(index, len(data.strategies))
        xs, means, stds = [], [], []
        for n in data.robots_of(world):
            d = describe(values.get((world, strategy, n), []))
            if d.mean is None:
                continue
            xs.append(n + offset)
            means.append(d.mean)
            stds.append(d.std)
        if xs:
            ax.errorbar(xs, means, yerr=stds, label=strategy, color=colours[strategy],
                        marker="o", markersize=4, capsize=3, linewidth=1.4)
    ax.set_title(world)
    ax.set_xlabel("robots")
    ax.set_ylabel(ylabel)
    ax.set_xticks(data.robots_of(world))
    ax.grid(alpha=0.3)


def _plot_time_vs_robots(out: Path, data: _Data) -> List[Path]:
    import matplotlib.pyplot as plt
    colours = _colours(data.strategies)
    paths = []
    fig, axes = plt.subplots(1, len(data.worlds), figsize=(4.8 * len(data.worlds), 4.0),
                             squeeze=False)
    for ax, world in zip(axes[0], data.worlds):
        _metric_panel(ax, data, world, colours, data.values, data.metric.axis_label)
    axes[0][-1].legend(fontsize=8)
    fig.tight_layout()
    paths.append(out / "time_vs_robots.png")
    fig.savefig(paths[-1], dpi=100)
    plt.close(fig)
    for world in data.worlds:
        fig, ax = plt.subplots(figsize=(5.5, 4.2))
        _metric_panel(ax, data, world, colours, data.values, data.metric.axis_label)
        ax.set_title(f"{world}: mean ± std over runs")
        ax.legend(fontsize=8)
        fig.tight_layout()
        paths.append(out / f"time_vs_robots_{_slug(world)}.png")
        fig.savefig(paths[-1], dpi=100)
        plt.close(fig)
    return paths


def coverage_band(runs: Sequence[Mapping[str, Any]], samples: Mapping[int, Sequence[Mapping]],
                  grid: np.ndarray) -> Optional[Tuple[np.ndarray, np.ndarray]]:
    """Mean and std of coverage on ``grid`` (seconds) over ``runs``; a run's last value holds
    after it ended."""
    curves = []
    for run in runs:
        points = [(s["t"], s["coverage"]) for s in samples.get(run["id"], [])
                  if s.get("coverage") is not None]
        if not points:
            continue
        ts, cs = np.array(points, dtype=float).T
        curves.append(np.interp(grid, ts, cs, left=cs[0], right=cs[-1]))
    if not curves:
        return None
    stack = np.vstack(curves)
    return stack.mean(axis=0), stack.std(axis=0)


def _plot_coverage(out: Path, data: _Data) -> List[Path]:
    import matplotlib.pyplot as plt
    colours = _colours(data.strategies)
    paths = []
    for world in data.worlds:
        robots = data.robots_of(world)
        fig, axes = plt.subplots(1, len(robots), figsize=(4.2 * len(robots), 3.6),
                                 squeeze=False, sharey=True)
        for ax, n in zip(axes[0], robots):
            runs_here = [r for s in data.strategies for r in data.groups.get((world, s, n), [])]
            t_end = max((s["t"] for r in runs_here for s in data.samples.get(r["id"], [])),
                        default=0.0)
            grid = np.arange(0.0, t_end + SAMPLE_PERIOD, SAMPLE_PERIOD)
            for strategy in data.strategies:
                band = coverage_band(data.groups.get((world, strategy, n), []), data.samples,
                                     grid)
                if band is None:
                    continue
                mean, std = band
                ax.plot(grid, mean, color=colours[strategy], label=strategy, linewidth=1.3)
                ax.fill_between(grid, np.clip(mean - std, 0, 1), np.clip(mean + std, 0, 1),
                                color=colours[strategy], alpha=0.15, linewidth=0)
            ax.set_title(f"{world}, {n} robots")
            ax.set_xlabel("sim time [s]")
            ax.set_ylim(0, 1.02)
            ax.grid(alpha=0.3)
        axes[0][0].set_ylabel("coverage (mean ± std)")
        axes[0][-1].legend(fontsize=7, loc="lower right")
        fig.tight_layout()
        paths.append(out / f"coverage_{_slug(world)}.png")
        fig.savefig(paths[-1], dpi=100)
        plt.close(fig)
    return paths


def _plot_distance(out: Path, data: _Data) -> List[Path]:
    import matplotlib.pyplot as plt
    colours = _colours(data.strategies)
    metrics = [get_metric("distance_per_robot"), get_metric("distance_imbalance")]
    fig, axes = plt.subplots(2, len(data.worlds), figsize=(4.8 * len(data.worlds), 7.0),
                             squeeze=False)
    for row, metric in enumerate(metrics):
        values = data.evaluate(metric)
        for col, world in enumerate(data.worlds):
            _metric_panel(axes[row][col], data, world, colours, values,
                          metric.axis_label if col == 0 else "")
    axes[0][-1].legend(fontsize=7)
    fig.tight_layout()
    path = out / "distance.png"
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return [path]


# -- index --------------------------------------------------------------------------------------

def _fidelities(runs: Sequence[Mapping[str, Any]]) -> Dict[str, int]:
    counts: Dict[str, int] = {}
    for run in runs:
        counts[fidelity_of(run)] = counts.get(fidelity_of(run), 0) + 1
    return counts


def _write_index(out: Path, db: Path, data: _Data, baseline: str,
                 comparisons: Sequence[Comparison], files: Sequence[Path],
                 plots: bool = True, interaction: Sequence[Mapping[str, Any]] = ()) -> Path:
    missing = sum(v is None for values in data.values.values() for v in values)
    names = {p.name for p in files}
    lines = [
        f"# Evaluation report: {', '.join(data.sweeps) or 'results'}", "",
        f"- Database: `{db.name}`: {len(data.ok)} successful runs, {len(data.failed)} failed "
        f"({len(data.worlds)} worlds × {len(data.strategies)} strategies × robots "
        f"{', '.join(map(str, data.robots))}).",
        f"- Metric: `{data.metric.name}` ({data.metric.axis_label}); {missing} successful runs "
        "do not have it (not reached before `max_time`) and are left out of means.",
        f"- Baseline for the % differences: `{baseline}`.",
        "- Simulator fidelity: " + ", ".join(
            f"`{f}` ({n} runs)" for f, n in sorted(_fidelities(data.ok).items()))
        + " (`ideal`: robots pass through each other, v1; runs recorded before the parameter "
        "existed are `ideal`).", ""]
    if data.mixed:
        lines += ["> **Note:** some configurations mix runs with different parameter "
                  "overrides (e.g. " + ", ".join("/".join(map(str, g)) for g in data.mixed[:3])
                  + "); report one sweep at a time with `--sweep NAME`.", ""]
    if comparisons:
        lines += [f"## % better than {baseline} (positive = better)", ""]
        lines += headline_table(comparisons, data.worlds, data.strategies, baseline)
        lines += ["", "Details and method: [comparison.md](comparison.md) "
                  "([csv](comparison.csv)).", ""]
    lines += ["## Exploration time against the number of robots", ""]
    if plots:
        lines += ["![time vs robots](time_vs_robots.png)", ""]
        lines += [f"- {w}: [time_vs_robots_{_slug(w)}.png](time_vs_robots_{_slug(w)}.png)"
                  for w in data.worlds]
        lines.append("")
    lines += ["Mean ± std per world × strategy × robots: [summary.md](summary.md) "
              "([csv](summary.csv)).", ""]
    if plots:
        lines += ["## Coverage over time", ""]
        for world in data.worlds:
            lines += [f"![coverage {world}](coverage_{_slug(world)}.png)", ""]
        lines += ["## Distance travelled", "", "![distance](distance.png)", ""]
    if interaction:
        lines += ["## Robot-robot interaction (all worlds)", ""]
        lines += interaction_table(interaction, ALL_WORLDS)
        lines += ["", "Per world: [interaction.md](interaction.md) ([csv](interaction.csv)).", ""]
    if "bounds.md" in names:
        lines += ["## Against the bracket [T_LB, T_ref]", "",
                  "Each strategy's time over the proven lower bound and the full-knowledge "
                  "reference: [bounds.md](bounds.md) ([csv](bounds.csv)).", ""]
        if "bounds_ratio.png" in names:
            lines += ["![T over the bounds](bounds_ratio.png)", ""]
    lines += ["## All runs", "", "[runs.csv](runs.csv): one row per run (failed runs with the "
              "first line of their error).", ""]
    unlisted = sorted(n for n in names if n not in "\n".join(lines))
    if unlisted:
        lines += ["Other files: " + ", ".join(f"[{n}]({n})" for n in unlisted), ""]
    path = out / "README.md"
    path.write_text("\n".join(lines))
    return path
