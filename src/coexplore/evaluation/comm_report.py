"""The communication sweep's report (issue 24 item 7; bench/comm.yaml, docs/results/comm/).

``python3 -m coexplore.evaluation.comm_report --db results/comm.sqlite --out docs/results/comm``
reads the runs of a sweep whose runs differ by their communication settings (``comm_range``,
``comm_model``, ``coordination``, ``comm_return`` in their overrides) and writes

- ``time_vs_range.png`` / ``time_vs_range.md``: per model, coordination and range, the team's
  exploration time (``t_99``: 99 % of the explorable cells in the team map) and the time the base
  station knows 99 % (``t_base_99``), as the mean over instances and its ratio to the same
  instance at ``comm_range: inf``;
- ``base_coverage.png``: the base station's coverage over time (mean over instances);
- ``return.md``: returning to report (``comm_return``) against the plain runs of the same
  instance, per range, model and coordination;
- ``team_size.md`` / ``team_size.png``: the same per team size (robots): every setting's times
  and their ratios to full contact, and ``comm_return`` against the plain runs, with how many
  pairs it made sooner, equal or later;
- ``runs.csv``: one row per run with its settings and measures.

Only instances with a run of every setting count (:func:`balanced`; the others are named).

An *instance* is one world × strategy × robots × seed: the runs of one instance start alike and
differ only in their communication settings. A time that was never reached (the run ended, or hit
``max_time``, first) counts as the run's ``max_time``: a censored value, so means and ratios with
such runs are lower bounds of the truth, and the tables give how many runs reached it. Intervals
are 95 % percentile bootstraps over instances (``--bootstrap`` resamples, seeded), given only for
a cell of at least :data:`MIN_INTERVAL_INSTANCES` instances (fewer: the mean alone).
"""
from __future__ import annotations

import argparse
import csv
import math
import sys
from collections import defaultdict
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np

__all__ = ["CommRun", "load_runs", "balanced", "bootstrap_mean", "paired_percent",
           "team_size_table", "team_size_return_table", "MIN_INTERVAL_INSTANCES", "main"]

COORDINATIONS = ("centralised", "decentralised")
MODELS = ("disc", "line_of_sight")
#: A cell of fewer instances gets its mean without a bootstrap interval (a percentile interval
#: over 2-5 resampled values says little but how few they are).
MIN_INTERVAL_INSTANCES = 6


class CommRun:
    """One run's settings and measures (times in s; ``None``: never reached)."""

    def __init__(self, row: Dict[str, Any]) -> None:
        params = row.get("params") or {}
        overrides = row.get("overrides") or {}
        value = overrides.get("comm_range", params.get("comm_range"))
        self.comm_range = math.inf if value is None else float(value)
        self.model = str(overrides.get("comm_model", "disc"))
        self.coordination = str(overrides.get("coordination", "centralised"))
        self.comm_return = bool(overrides.get("comm_return", False))
        self.world, self.strategy = row["world"], row["strategy"]
        self.n_robots, self.seed = int(row["n_robots"]), int(row["seed"])
        self.max_time = float(params.get("max_time", overrides.get("max_time", 1800.0)))
        self.t_99 = row.get("t_99")
        self.t_base_90 = row.get("t_base_90")
        self.t_base_99 = row.get("t_base_99")
        self.sim_time = float(row.get("sim_time") or 0.0)
        self.final_coverage = row.get("final_coverage")
        self.base_final = row.get("base_coverage_final")
        self.comm_fraction = row.get("comm_fraction")
        self.outcome = (row.get("summary") or {}).get("outcome")
        self.base_series = (row.get("summary") or {}).get("base_coverage_series") or []

    @property
    def instance(self) -> Tuple[str, str, int, int]:
        return (self.world, self.strategy, self.n_robots, self.seed)

    def censored(self, key: str) -> float:
        """``key``'s time, or ``max_time`` when it was never reached."""
        value = getattr(self, key)
        return self.max_time if value is None else float(value)


def load_runs(db: str, sweep: Optional[str] = None) -> List[CommRun]:
    """The ``ok`` runs of ``sweep`` (every sweep: None) in the results store ``db``."""
    from coexplore.evaluation.store import ResultStore
    with ResultStore(db, readonly=True) as store:
        return [CommRun(row) for row in store.runs(sweep=sweep)]


def bootstrap_mean(values: Sequence[float], n_boot: int = 2000, seed: int = 0
                   ) -> Tuple[float, float, float]:
    """(mean, low, high): the 95 % percentile bootstrap interval of the mean of ``values``."""
    x = np.asarray(values, dtype=np.float64)
    if len(x) == 0:
        return math.nan, math.nan, math.nan
    rng = np.random.default_rng(seed)
    means = x[rng.integers(0, len(x), size=(n_boot, len(x)))].mean(axis=1)
    low, high = np.quantile(means, [0.025, 0.975])
    return float(x.mean()), float(low), float(high)


def paired_percent(plain: Sequence[float], option: Sequence[float], n_boot: int = 2000,
                   seed: int = 0) -> Tuple[float, float, float]:
    """Mean over pairs of ``100 (plain - option) / plain`` (positive: the option is faster),
    with its 95 % bootstrap interval over the pairs."""
    a = np.asarray(plain, dtype=np.float64)
    b = np.asarray(option, dtype=np.float64)
    return bootstrap_mean(100.0 * (a - b) / a, n_boot, seed)


def balanced(runs: Sequence[CommRun]) -> Tuple[List[CommRun], List[Tuple]]:
    """The runs of the instances that have a run of every setting present (a sweep interrupted
    mid-world compares nothing partially), and the instances left out."""
    settings = {_setting(r) for r in runs}
    by_instance: Dict[Tuple, set] = defaultdict(set)
    for run in runs:
        by_instance[run.instance].add(_setting(run))
    keep = {i for i, s in by_instance.items() if s == settings}
    return [r for r in runs if r.instance in keep], sorted(set(by_instance) - keep)


def _range_label(value: float) -> str:
    return "inf" if math.isinf(value) else f"{value:g} m"


def _ranges(runs: Sequence[CommRun]) -> List[float]:
    return sorted({r.comm_range for r in runs}, key=lambda v: -v)   # inf first


def _setting(run: CommRun) -> Tuple[float, str, str, bool]:
    return (run.comm_range, run.model, run.coordination, run.comm_return)


def _index(runs: Sequence[CommRun]) -> Dict[Tuple, Dict[Tuple, CommRun]]:
    """setting -> instance -> run; the ``inf`` runs stand for every model and coordination."""
    table: Dict[Tuple, Dict[Tuple, CommRun]] = defaultdict(dict)
    for run in runs:
        if math.isinf(run.comm_range):
            for model in MODELS:
                for coordination in COORDINATIONS:
                    table[(run.comm_range, model, coordination, run.comm_return)][
                        run.instance] = run
        else:
            table[_setting(run)][run.instance] = run
    return table


def _fmt(mean: float, low: float, high: float, digits: int = 0,
         n: Optional[int] = None) -> str:
    """``mean [low, high]``; the mean alone for a cell of ``n`` < MIN_INTERVAL_INSTANCES."""
    if math.isnan(mean):
        return "–"
    if n is not None and n < MIN_INTERVAL_INSTANCES:
        return f"{mean:.{digits}f}"
    return f"{mean:.{digits}f} [{low:.{digits}f}, {high:.{digits}f}]"


def time_vs_range(runs: Sequence[CommRun], n_boot: int) -> Tuple[List[List[str]], Dict]:
    """Rows of the time-vs-range table and the plotted means."""
    table = _index(runs)
    reference = table[(math.inf, "disc", "centralised", False)]
    rows, plotted = [], {}
    for model in MODELS:
        for coordination in COORDINATIONS:
            for comm_range in _ranges(runs):
                for comm_return in (False, True):
                    cell = table.get((comm_range, model, coordination, comm_return))
                    if not cell:
                        continue
                    pairs = [(run, reference[i]) for i, run in sorted(cell.items())
                             if i in reference]
                    out = [model, coordination, _range_label(comm_range),
                           "yes" if comm_return else "no", str(len(cell))]
                    for key in ("t_99", "t_base_99"):
                        values = [run.censored(key) for run in cell.values()]
                        reached = sum(getattr(run, key) is not None for run in cell.values())
                        mean = bootstrap_mean(values, n_boot)
                        ratio = bootstrap_mean([run.censored(key) / ref.censored(key)
                                                for run, ref in pairs], n_boot)
                        out += [f"{reached}/{len(cell)}", _fmt(*mean, n=len(cell)),
                                _fmt(*ratio, digits=2, n=len(pairs))]
                        plotted[(model, coordination, comm_return, key, comm_range)] = mean
                    fractions = [r.comm_fraction for r in cell.values()
                                 if r.comm_fraction is not None]
                    out.append(f"{np.mean(fractions):.2f}" if fractions else "–")
                    rows.append(out)
    return rows, plotted


def return_table(runs: Sequence[CommRun], n_boot: int) -> List[List[str]]:
    """comm_return against the plain runs of the same instances, where both exist."""
    table = _index(runs)
    rows = []
    for comm_range in _ranges(runs):
        for model in MODELS:
            for coordination in COORDINATIONS:
                plain = table.get((comm_range, model, coordination, False), {})
                option = table.get((comm_range, model, coordination, True), {})
                common = sorted(set(plain) & set(option))
                if not common or math.isinf(comm_range):
                    continue
                out = [_range_label(comm_range), model, coordination, str(len(common))]
                for key in ("t_base_99", "t_base_90", "t_99"):
                    a = [plain[i].censored(key) for i in common]
                    b = [option[i].censored(key) for i in common]
                    reached = (sum(getattr(plain[i], key) is not None for i in common),
                               sum(getattr(option[i], key) is not None for i in common))
                    n = len(common)
                    out += [f"{reached[0]} / {reached[1]}", _fmt(*bootstrap_mean(a, n_boot), n=n),
                            _fmt(*bootstrap_mean(b, n_boot), n=n),
                            _fmt(*paired_percent(a, b, n_boot), digits=1, n=n)]
                rows.append(out)
    return rows


def per_strategy_return(runs: Sequence[CommRun], n_boot: int) -> List[List[str]]:
    """comm_return vs plain t_base_99 per strategy, pooled over ranges, models, coordinations
    with both."""
    table = _index(runs)
    pooled: Dict[str, List[Tuple[float, float]]] = defaultdict(list)
    for (comm_range, model, coordination, comm_return), cell in table.items():
        if comm_return or math.isinf(comm_range):
            continue
        option = table.get((comm_range, model, coordination, True), {})
        for instance, run in cell.items():
            if instance in option:
                pooled[run.strategy].append((run.censored("t_base_99"),
                                             option[instance].censored("t_base_99")))
    rows = []
    for strategy in sorted(pooled):
        a, b = zip(*pooled[strategy])
        n = len(a)
        rows.append([strategy, str(n), _fmt(*bootstrap_mean(a, n_boot), n=n),
                     _fmt(*bootstrap_mean(b, n_boot), n=n),
                     _fmt(*paired_percent(a, b, n_boot), 1, n=n)])
    return rows


def _settings(runs: Sequence[CommRun]) -> List[Tuple[float, str, str, bool]]:
    """The sweep's settings in table order: ``inf`` once, then per range (longest first) every
    model, coordination and comm_return present."""
    present = {_setting(r) for r in runs if not math.isinf(r.comm_range)}
    ordered = [(math.inf, "disc", "centralised", False)] if any(
        math.isinf(r.comm_range) for r in runs) else []
    for comm_range in _ranges(runs):
        for model in MODELS:
            for coordination in COORDINATIONS:
                for comm_return in (False, True):
                    if (comm_range, model, coordination, comm_return) in present:
                        ordered.append((comm_range, model, coordination, comm_return))
    return ordered


def _setting_label(setting: Tuple[float, str, str, bool]) -> str:
    comm_range, model, coordination, comm_return = setting
    if math.isinf(comm_range):
        return "inf"
    return f"{_range_label(comm_range)} {model} {coordination}" + (
        " + return" if comm_return else "")


def _teams(runs: Sequence[CommRun]) -> List[int]:
    return sorted({r.n_robots for r in runs})


def _of_team(cell: Dict[Tuple, CommRun], n_robots: int) -> Dict[Tuple, CommRun]:
    return {i: r for i, r in cell.items() if r.n_robots == n_robots}


def team_size_table(runs: Sequence[CommRun], n_boot: int) -> Tuple[List[List[str]], Dict]:
    """Per team size and setting: runs, how many reached ``t_99`` / ``t_base_99``, the mean
    (censored) and the mean of the per-instance ratios to the same instance at ``inf``, the base
    station's final coverage and ``comm_fraction``; and the ratios per (team size, setting) as
    plotted (mean, low, high)."""
    table = _index(runs)
    reference = table[(math.inf, "disc", "centralised", False)]
    rows, plotted = [], {}
    for n_robots in _teams(runs):
        for setting in _settings(runs):
            cell = _of_team(table.get(setting, {}), n_robots)
            if not cell:
                continue
            pairs = [(run, reference[i]) for i, run in sorted(cell.items()) if i in reference]
            n = len(cell)
            out = [str(n_robots), _setting_label(setting), str(n)]
            for key in ("t_99", "t_base_99"):
                reached = sum(getattr(run, key) is not None for run in cell.values())
                mean = bootstrap_mean([run.censored(key) for run in cell.values()], n_boot)
                out += [f"{reached}/{n}", _fmt(*mean, n=n)]
                if math.isinf(setting[0]):
                    out.append("1")
                    continue
                ratio = bootstrap_mean([run.censored(key) / ref.censored(key)
                                        for run, ref in pairs], n_boot)
                out.append(_fmt(*ratio, digits=2, n=len(pairs)))
                plotted[(n_robots, setting, key)] = ratio
            finals = [r.base_final for r in cell.values() if r.base_final is not None]
            out.append(_fmt(*bootstrap_mean(finals, n_boot), digits=2, n=len(finals))
                       if finals else "–")
            fractions = [r.comm_fraction for r in cell.values() if r.comm_fraction is not None]
            out.append(f"{np.mean(fractions):.2f}" if fractions else "–")
            rows.append(out)
    return rows, plotted


def _signs(plain: Sequence[float], option: Sequence[float]) -> str:
    """``sooner / equal / later``: how many pairs the option made earlier, equal, later."""
    sooner = sum(b < a for a, b in zip(plain, option))
    later = sum(b > a for a, b in zip(plain, option))
    return f"{sooner} / {len(plain) - sooner - later} / {later}"


def team_size_return_table(runs: Sequence[CommRun], n_boot: int) -> List[List[str]]:
    """Per team size, range, model and coordination with both: ``comm_return`` against the
    plain runs of the same instances on ``t_base_99`` (reached, means, % sooner, and how many
    pairs sooner / equal / later) and on ``t_99`` (pairs earlier / equal / later)."""
    table = _index(runs)
    rows = []
    for n_robots in _teams(runs):
        for comm_range in _ranges(runs):
            if math.isinf(comm_range):
                continue
            for model in MODELS:
                for coordination in COORDINATIONS:
                    plain = _of_team(table.get((comm_range, model, coordination, False), {}),
                                     n_robots)
                    option = _of_team(table.get((comm_range, model, coordination, True), {}),
                                      n_robots)
                    common = sorted(set(plain) & set(option))
                    if not common:
                        continue
                    n = len(common)
                    a = [plain[i].censored("t_base_99") for i in common]
                    b = [option[i].censored("t_base_99") for i in common]
                    reached = (sum(plain[i].t_base_99 is not None for i in common),
                               sum(option[i].t_base_99 is not None for i in common))
                    team_a = [plain[i].censored("t_99") for i in common]
                    team_b = [option[i].censored("t_99") for i in common]
                    rows.append([str(n_robots), _range_label(comm_range), model, coordination,
                                 str(n), f"{reached[0]} / {reached[1]}",
                                 _fmt(*bootstrap_mean(a, n_boot), n=n),
                                 _fmt(*bootstrap_mean(b, n_boot), n=n),
                                 _fmt(*paired_percent(a, b, n_boot), digits=1, n=n),
                                 _signs(a, b), _signs(team_a, team_b)])
    return rows


def _markdown(header: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(row) + " |" for row in rows]
    return "\n".join(lines) + "\n"


def plot_time_vs_range(plotted: Dict, ranges: Sequence[float], path: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(2, 2, figsize=(11, 8), sharex=True)
    xs = list(range(len(ranges)))
    styles = {("centralised", False): ("C0", "-", "centralised"),
              ("decentralised", False): ("C1", "-", "decentralised"),
              ("centralised", True): ("C0", ":", "centralised + comm_return"),
              ("decentralised", True): ("C1", ":", "decentralised + comm_return")}
    for col, model in enumerate(MODELS):
        for row, (key, title) in enumerate((("t_99", "team knows 99 % (t_99)"),
                                            ("t_base_99", "base station knows 99 % "
                                                          "(t_base_99)"))):
            ax = axes[row][col]
            for (coordination, comm_return), (colour, style, label) in styles.items():
                pts = [(x, plotted.get((model, coordination, comm_return, key, r)))
                       for x, r in zip(xs, ranges)]
                pts = [(x, v) for x, v in pts if v is not None]
                if not pts:
                    continue
                px = [x for x, _ in pts]
                mean = [v[0] for _, v in pts]
                ax.plot(px, mean, style, color=colour, marker="o", label=label)
                ax.fill_between(px, [v[1] for _, v in pts], [v[2] for _, v in pts],
                                color=colour, alpha=0.12)
            ax.set_title(f"{model}: {title}")
            ax.set_ylabel("s (never: max_time)")
            ax.grid(alpha=0.3)
            ax.set_xticks(xs)
            ax.set_xticklabels([_range_label(r) for r in ranges])
    axes[1][0].set_xlabel("comm_range")
    axes[1][1].set_xlabel("comm_range")
    axes[0][0].legend(fontsize=8)
    fig.suptitle("Exploration time against communication range (mean over instances, 95 % "
                 "bootstrap band)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_base_coverage(runs: Sequence[CommRun], ranges: Sequence[float], path: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    finite = [r for r in ranges if not math.isinf(r)]
    t_max = max((r.max_time for r in runs), default=1200.0)
    grid = np.arange(0.0, t_max + 1e-9, 5.0)
    fig, axes = plt.subplots(len(MODELS), len(finite), figsize=(4 * len(finite), 7),
                             sharex=True, sharey=True, squeeze=False)
    table = _index(runs)

    def curve(cell) -> Optional[np.ndarray]:
        curves = []
        for run in cell.values():
            series = np.asarray(run.base_series, dtype=np.float64).reshape(-1, 2)
            if len(series) == 0:
                continue
            idx = np.searchsorted(series[:, 0], grid, side="right") - 1
            curves.append(series[np.maximum(idx, 0), 1])   # a finished run keeps its value
        return np.mean(curves, axis=0) if curves else None

    for row, model in enumerate(MODELS):
        for col, comm_range in enumerate(finite):
            ax = axes[row][col]
            ref = curve(table.get((math.inf, model, "centralised", False), {}))
            if ref is not None:
                ax.plot(grid, ref, color="0.5", label="inf")
            for coordination, colour in zip(COORDINATIONS, ("C0", "C1")):
                for comm_return, style in ((False, "-"), (True, ":")):
                    mean = curve(table.get((comm_range, model, coordination, comm_return), {}))
                    if mean is not None:
                        ax.plot(grid, mean, style, color=colour,
                                label=coordination + (" + return" if comm_return else ""))
            ax.set_title(f"{model}, {_range_label(comm_range)}")
            ax.grid(alpha=0.3)
            if col == 0:
                ax.set_ylabel("base station coverage")
            if row == len(MODELS) - 1:
                ax.set_xlabel("sim time (s)")
    axes[-1][-1].legend(fontsize=7, loc="lower right")
    fig.suptitle("What the base station knows over time (mean over instances)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_team_size(plotted: Dict, runs: Sequence[CommRun], path: Path) -> None:
    """Ratio to full contact against range, one line per team size and coordination."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    ranges = [r for r in _ranges(runs) if not math.isinf(r)]
    teams = _teams(runs)
    xs = list(range(len(ranges)))
    fig, axes = plt.subplots(2, len(MODELS), figsize=(11, 8), sharex=True, squeeze=False)
    for col, model in enumerate(MODELS):
        for row, (key, title) in enumerate((("t_99", "team: t_99 / inf"),
                                            ("t_base_99", "base station: t_base_99 / inf"))):
            ax = axes[row][col]
            for k, n_robots in enumerate(teams):
                for coordination, comm_return, style in (("centralised", False, "--"),
                                                         ("decentralised", False, "-"),
                                                         ("decentralised", True, ":")):
                    pts = [(x, plotted.get((n_robots, (r, model, coordination, comm_return),
                                            key))) for x, r in zip(xs, ranges)]
                    pts = [(x, v) for x, v in pts if v is not None]
                    if not pts:
                        continue
                    label = f"{n_robots} robots, {coordination}" + (
                        " + return" if comm_return else "")
                    ax.plot([x for x, _ in pts], [v[0] for _, v in pts], style,
                            color=f"C{k}", marker="o", label=label)
            ax.set_yscale("log")
            ax.axhline(1.0, color="0.5", lw=0.8)
            ax.set_title(f"{model}: {title}")
            ax.grid(alpha=0.3, which="both")
            ax.set_xticks(xs)
            ax.set_xticklabels([_range_label(r) for r in ranges])
    for ax in axes[-1]:
        ax.set_xlabel("comm_range")
    axes[0][0].legend(fontsize=6, ncol=2)
    fig.suptitle("Time against range per team size: mean ratio to the same instance at inf "
                 "(never reached: max_time; log scale)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def write_runs_csv(runs: Sequence[CommRun], path: Path) -> None:
    with path.open("w", newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow(["world", "strategy", "n_robots", "seed", "comm_range", "comm_model",
                         "coordination", "comm_return", "outcome", "sim_time", "t_99",
                         "final_coverage", "t_base_90", "t_base_99", "base_coverage_final",
                         "comm_fraction"])
        for r in sorted(runs, key=lambda r: (r.instance, -r.comm_range, r.model,
                                             r.coordination, r.comm_return)):
            writer.writerow([r.world, r.strategy, r.n_robots, r.seed,
                             _range_label(r.comm_range), r.model, r.coordination,
                             int(r.comm_return), r.outcome, r.sim_time, r.t_99,
                             r.final_coverage, r.t_base_90, r.t_base_99, r.base_final,
                             r.comm_fraction])


def main(argv: Optional[Sequence[str]] = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--db", required=True)
    parser.add_argument("--out", required=True)
    parser.add_argument("--sweep", default="comm")
    parser.add_argument("--bootstrap", type=int, default=2000)
    parser.add_argument("--no-plots", action="store_true")
    args = parser.parse_args(argv)
    runs = load_runs(args.db, args.sweep)
    if not runs:
        print(f"comm_report: no ok runs of sweep {args.sweep!r} in {args.db}", file=sys.stderr)
        return 1
    runs, left_out = balanced(runs)
    if left_out:
        print(f"comm_report: {len(left_out)} instance(s) without a run of every setting left "
              f"out: {', '.join('/'.join(map(str, i)) for i in left_out)}", file=sys.stderr)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    ranges = _ranges(runs)
    rows, plotted = time_vs_range(runs, args.bootstrap)
    header = ["model", "coordination", "range", "comm_return", "runs", "t_99 reached",
              "t_99 mean [95 %]", "t_99 / inf", "t_base_99 reached", "t_base_99 mean [95 %]",
              "t_base_99 / inf", "comm_fraction"]
    (out / "time_vs_range.md").write_text(_markdown(header, rows))
    header = ["range", "model", "coordination", "pairs"]
    for key in ("t_base_99", "t_base_90", "t_99"):
        header += [f"{key} reached plain / return", f"{key} plain", f"{key} return",
                   f"{key}: % faster with return"]
    text = _markdown(header, return_table(runs, args.bootstrap))
    text += "\nPer strategy, t_base_99 pooled over the ranges, models and coordinations " \
            "with both:\n\n"
    text += _markdown(["strategy", "pairs", "plain", "return", "% faster with return"],
                      per_strategy_return(runs, args.bootstrap))
    (out / "return.md").write_text(text)
    team_rows, team_plotted = team_size_table(runs, args.bootstrap)
    text = _markdown(["robots", "setting", "runs", "t_99 reached", "t_99 mean [95 %]",
                      "t_99 / inf", "t_base_99 reached", "t_base_99 mean [95 %]",
                      "t_base_99 / inf", "base_coverage_final", "comm_fraction"], team_rows)
    text += "\ncomm_return against the plain runs of the same instances, per team size " \
            "(sooner / equal / later: pairs in which the option's time is smaller, the same, " \
            "larger):\n\n"
    text += _markdown(["robots", "range", "model", "coordination", "pairs",
                       "t_base_99 reached plain / return", "t_base_99 plain",
                       "t_base_99 return", "t_base_99: % sooner with return",
                       "t_base_99 sooner / equal / later", "t_99 sooner / equal / later"],
                      team_size_return_table(runs, args.bootstrap))
    (out / "team_size.md").write_text(text)
    write_runs_csv(runs, out / "runs.csv")
    if not args.no_plots:
        plot_time_vs_range(plotted, ranges, out / "time_vs_range.png")
        plot_base_coverage(runs, ranges, out / "base_coverage.png")
        plot_team_size(team_plotted, runs, out / "team_size.png")
    print(f"comm_report: {len(runs)} runs -> {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
