"""``coexplore rank``: strategies ranked over many buildings (issue 15; bench/floorplans.yaml).

``coexplore report`` describes a few worlds in depth (per world and robot count); this report is
for a sweep over many worlds, where the question is "which strategy for a building like mine?".
It writes into ``out_dir``:

- ``ranking.md`` / ``.csv``: mean rank over buildings with a 95 % bootstrap interval (over
  buildings), the probability of being best, % vs the baseline with its interval, the share of
  runs that completed; overall and per robot count (:mod:`.ranking` has the definitions);
- ``win_rates.md`` / ``.csv`` and ``win_rates.png``: pairwise win rates with intervals;
- ``features.csv``: per world its layout features (:mod:`.features`), its mean rank per
  strategy and the best strategy;
- ``by_feature.md`` / ``.csv`` and ``ranking_by_feature.png``: the ranking within groups of
  buildings (terciles of area, rooms, corridor share, loops when they vary, and per robot count)
  with Spearman's rho between each feature and each strategy's per-world mean rank;
- ``best_by_world.png``: every building at its area and corridor share, marked with the strategy
  that ranked best there;
- ``README.md``: the index with the headline tables inline, the sources of the worlds (from a
  manifest CSV of tools/floorplans.py when given) and notes (``notes`` markdown, e.g. the wall
  time and the exact commands).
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
from coexplore.evaluation.false_done import FALSE_DONE_SHARE, as_counted
from coexplore.evaluation.features import FEATURE_LABELS, MapFeatures, map_features
from coexplore.evaluation.floorplan_manifest import read_manifest_rows
from coexplore.evaluation.metrics import Metric, get_metric
from coexplore.evaluation.ranking import (DEFAULT_BOOTSTRAP, Instance, best_of,
                                          bootstrap_ranking, group_worlds, percent_vs_baseline,
                                          places, win_rates, world_rank_matrix)
from coexplore.evaluation.store import STATUS_FAILED, STATUS_OK, ResultStore

__all__ = ["write_rank_report", "RankReportError", "load_instances"]

#: Features the ranking is split by (in this order), when they take more than one value.
SPLIT_FEATURES = ("area_m2", "rooms", "corridor_share", "loops")
#: features.csv's ``best`` of a building where several strategies share the lowest mean rank.
TIE = "tie"


class RankReportError(ValueError):
    """Nothing to rank (no database, no complete instance, unknown metric...)."""


def _strategy_order(names: Sequence[str]) -> List[str]:
    paper = ["nearest", "minpos", "nextfrontier", "coexplore", "co122", "burgard"]
    return [p for p in paper if p in names] + sorted(n for n in names if n not in paper)


def load_instances(db: Union[str, os.PathLike], metric: Metric, sweep: Optional[str] = None
                   ) -> Tuple[Dict[Instance, Dict[str, Optional[float]]], List[str],
                              Dict[str, str], Dict[str, Any]]:
    """Instances of a database: ``(table, strategies, world_refs, info)``.

    ``table[(world, robots, seed)][strategy]`` is the metric's value (``None`` for a run without
    it or a failed run). Only instances in which every strategy of the database has a run (ok or
    failed) are kept, and of those only the (robots, seed) pairs complete in every world (a
    balanced design), so an interrupted sweep gives no partial comparisons; ``info`` counts what
    was left out and holds the runs' wall-time figures. A *false done* (a run that ended completed
    below ``FALSE_DONE_SHARE`` of its achievable coverage, :mod:`.false_done`) counts as not
    completed: no ``t_complete``; ``info["false_dones"]`` counts them per strategy.
    """
    db = Path(db)
    if not paths.is_file(db):
        raise RankReportError(f"no such results database: {db}")
    with ResultStore(db, readonly=True) as store:
        runs = [as_counted(r) for r in store.runs(status=None, sweep=sweep)]
        ok_ids = [r["id"] for r in runs if r["status"] == STATUS_OK]
        samples = {} if metric.name in SUMMARY_METRICS else store.samples(ok_ids)
    if not runs:
        what = f" of sweep {sweep!r}" if sweep else ""
        raise RankReportError(f"{db}: no runs{what} to rank")
    strategies = _strategy_order(sorted({r["strategy"] for r in runs}))
    raw: Dict[Instance, Dict[str, Optional[float]]] = {}
    refs: Dict[str, str] = {}
    failed = 0
    for run in runs:
        inst = (run["world"], int(run["n_robots"]), int(run["seed"]))
        refs.setdefault(run["world"], run["world_ref"])
        if run["status"] == STATUS_FAILED:
            failed += 1
            value = None
        else:
            value = metric(run, samples.get(run["id"], []))
            if value is not None and not math.isfinite(value):
                value = None
        raw.setdefault(inst, {})[run["strategy"]] = value
    complete = {inst: vals for inst, vals in raw.items() if len(vals) == len(strategies)}
    # Balanced design: a (robots, seed) pair counts only when every world has it complete, so
    # that a partly run sweep does not mix robot counts differently in different buildings.
    worlds = {inst[0] for inst in raw}
    present: Dict[Tuple[int, int], set] = {}
    for world, n, seed in complete:
        present.setdefault((n, seed), set()).add(world)
    balanced = sorted(pair for pair, have in present.items() if have == worlds)
    table = {inst: vals for inst, vals in complete.items() if inst[1:] in set(balanced)}
    finished = sorted(r["finished_at"] for r in runs if r.get("finished_at"))
    info = {
        "runs": len(runs), "failed": failed, "dropped_instances": len(raw) - len(complete),
        "unbalanced_instances": len(complete) - len(table), "pairs": balanced,
        "instances": len(table),
        "run_wall_time_sum": float(sum(r.get("run_wall_time") or 0.0 for r in runs)),
        "first_finished": finished[0] if finished else None,
        "last_finished": finished[-1] if finished else None,
        "params": runs[0].get("overrides"),
        "fidelity": sorted({str((r.get("params") or {}).get("fidelity", "ideal"))
                            for r in runs if r["status"] == STATUS_OK}),
        "missing_values": {s: sum(1 for v in table.values() if v[s] is None)
                           for s in strategies},
        "false_dones": {s: sum(1 for r in runs if r["false_done"] and r["strategy"] == s)
                        for s in strategies},
    }
    if not complete:
        raise RankReportError(f"{db}: no instance (world, robots, seed) has a run of every "
                              f"strategy ({', '.join(strategies)})")
    if not table:
        raise RankReportError(f"{db}: no (robots, seed) has a run of every strategy in every "
                              f"one of the {len(worlds)} worlds (an interrupted sweep: run it on)")
    return table, strategies, refs, info


#: Metrics that read only the run row (for them the samples are not loaded).
SUMMARY_METRICS = frozenset({"t_complete", "t_90", "t_95", "t_99", "distance_total",
                             "distance_per_robot", "distance_imbalance", "final_coverage",
                             "achievable_coverage", "coverage_of_achievable", "sim_time",
                             "wall_time", "proximity_fraction", "robot_blocks"})


def _features(refs: Mapping[str, str], worlds_dir: Optional[Path]
              ) -> Tuple[Dict[str, MapFeatures], List[str]]:
    """Features per world: from its ``world_ref``, else ``worlds_dir/<world>.yaml``."""
    from coexplore.sim.world import WorldError
    out: Dict[str, MapFeatures] = {}
    missing: List[str] = []
    for world, ref in sorted(refs.items()):
        candidates = [ref]
        if worlds_dir is not None:
            candidates.insert(0, str(worlds_dir / f"{world}.yaml"))
        for candidate in candidates:
            try:
                out[world] = map_features(candidate)
                break
            except (WorldError, OSError, ValueError):
                continue
        else:
            missing.append(world)
    return out, missing


def _fmt(value: Optional[float], digits: int = 2) -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "—"
    return f"{value:.{digits}f}"


def _ranking_rows(table, strategies, metric, baseline, n_boot, seed) -> List[Dict[str, Any]]:
    worlds, matrix = world_rank_matrix(table, strategies, metric.lower_is_better)
    ranked = bootstrap_ranking(matrix, strategies, n_boot, seed)
    pct = percent_vs_baseline(table, strategies, baseline, metric.lower_is_better, n_boot, seed) \
        if baseline in strategies else {}
    rows = []
    shared = places([r.mean_rank for r in ranked])     # ties share a place
    for place, r in zip(shared, ranked):
        present = sum(1 for v in table.values() if v[r.strategy] is not None)
        p = pct.get(r.strategy, (None, None, None, 0))
        rows.append({"place": place, "strategy": r.strategy, "mean_rank": r.mean_rank,
                     "ci_low": r.ci_low, "ci_high": r.ci_high, "p_best": r.p_best,
                     "pct_vs_baseline": p[0], "pct_ci_low": p[1], "pct_ci_high": p[2],
                     "completed_share": present / len(table), "worlds": len(worlds),
                     "instances": len(table)})
    return rows


def _subset(table, predicate) -> Dict[Instance, Dict[str, Optional[float]]]:
    return {inst: v for inst, v in table.items() if predicate(inst)}


def _md_ranking(rows: Sequence[Mapping[str, Any]], baseline: str) -> List[str]:
    lines = [f"| place | strategy | mean rank [95 % CI] | P(best) | % vs {baseline} [95 % CI] "
             "| completed |",
             "|---:|---|---|---:|---|---:|"]
    for r in rows:
        pct = "—" if r["pct_vs_baseline"] is None else (
            f"{r['pct_vs_baseline']:+.1f} [{r['pct_ci_low']:+.1f}, {r['pct_ci_high']:+.1f}]")
        lines.append(f"| {r['place']} | {r['strategy']} | {r['mean_rank']:.2f} "
                     f"[{r['ci_low']:.2f}, {r['ci_high']:.2f}] | {r['p_best']:.2f} | {pct} | "
                     f"{100 * r['completed_share']:.1f} % |")
    return lines


def _write_csv(path: Path, rows: Sequence[Mapping[str, Any]], fields: Sequence[str]) -> Path:
    with open(path, "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(fields), extrasaction="ignore")
        writer.writeheader()
        for row in rows:
            writer.writerow({k: ("" if row.get(k) is None else row.get(k)) for k in fields})
    return path


RANK_FIELDS = ("group", "place", "strategy", "mean_rank", "ci_low", "ci_high", "p_best",
               "pct_vs_baseline", "pct_ci_low", "pct_ci_high", "completed_share", "worlds",
               "instances")


def write_rank_report(db: Union[str, os.PathLike], out_dir: Union[str, os.PathLike],
                      **kwargs: Any) -> List[Path]:
    """Write the ranking report of ``db`` into ``out_dir``; returns the files (README first).
    The keyword arguments are :func:`_write_rank_report`'s. Every file is written into a staging
    directory and moved into place when all are: a failure or a kill leaves the earlier report
    as it was."""
    final = Path(out_dir)
    inputs = [db, kwargs.get("manifest"), kwargs.get("notes")]
    with atomic.staged_directory(final, protect=[p for p in inputs if p]) as stage:
        files = _write_rank_report(db, stage, **kwargs)
        return [final / f.relative_to(stage) for f in files]


def _write_rank_report(db: Union[str, os.PathLike], out_dir: Union[str, os.PathLike],
                       metric: str = "t_complete", baseline: str = "nextfrontier",
                       sweep: Optional[str] = None,
                       worlds_dir: Optional[Union[str, os.PathLike]] = None,
                       manifest: Optional[Union[str, os.PathLike]] = None,
                       notes: Optional[Union[str, os.PathLike]] = None,
                       n_boot: int = DEFAULT_BOOTSTRAP, seed: int = 0, plots: bool = True,
                       command: Optional[str] = None) -> List[Path]:
    """The ranking report of ``db`` written into ``out_dir`` (see :func:`write_rank_report`).

    ``metric``: a registered metric (lower is better unless the metric says otherwise).
    ``worlds_dir``: where to find ``<world>.yaml`` when a run's ``world_ref`` is not readable
    here (features need the world). ``manifest``: tools/floorplans.py's manifest.csv, whose
    sources and licences are summarised. ``notes``: a markdown file included in the index.
    ``n_boot``, ``seed``: the bootstrap. Raises :class:`RankReportError` when there is nothing
    to rank."""
    try:
        chosen = get_metric(metric)
    except ValueError as exc:
        raise RankReportError(str(exc)) from None
    if n_boot < 100:
        raise RankReportError(f"n_boot must be at least 100, got {n_boot}")
    table, strategies, refs, info = load_instances(db, chosen, sweep)
    if len(strategies) < 2:
        raise RankReportError(f"{db}: only one strategy ({strategies[0]}): nothing to rank")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    worlds_path = Path(worlds_dir) if worlds_dir is not None else None
    features, no_features = _features(refs, worlds_path)
    written: List[Path] = []

    # -- ranking, overall and per robot count ---------------------------------------------------
    overall = _ranking_rows(table, strategies, chosen, baseline, n_boot, seed)
    robots = sorted({inst[1] for inst in table})
    per_robots = OrderedDict(
        (n, _ranking_rows(_subset(table, lambda i, n=n: i[1] == n), strategies, chosen,
                          baseline, n_boot, seed)) for n in robots)
    csv_rows = [dict(r, group="all") for r in overall]
    for n, rows in per_robots.items():
        csv_rows += [dict(r, group=f"robots={n}") for r in rows]
    written.append(_write_csv(out / "ranking.csv", csv_rows, RANK_FIELDS))
    ranking_md = [f"# Ranking by {chosen.label} over {overall[0]['worlds']} buildings", "",
                  "Mean rank (1 = best of the strategies in an instance) over buildings, 95 % "
                  f"percentile bootstrap interval over buildings ({n_boot} resamples, seed "
                  f"{seed}), P(best) = share of resamples in which the strategy ranks first.",
                  "", "## All robot counts", ""] + _md_ranking(overall, baseline)
    for n, rows in per_robots.items():
        ranking_md += ["", f"## {n} robots", ""] + _md_ranking(rows, baseline)
    (out / "ranking.md").write_text("\n".join(ranking_md) + "\n")
    written.append(out / "ranking.md")

    # -- win rates -----------------------------------------------------------------------------
    wins = win_rates(table, strategies, chosen.lower_is_better, n_boot, seed)
    order = [r["strategy"] for r in overall]
    win_rows = [{"strategy": a, "versus": b, "win_rate": wins[(a, b)][0],
                 "ci_low": wins[(a, b)][1], "ci_high": wins[(a, b)][2],
                 "instances": wins[(a, b)][3]} for a in order for b in order if a != b]
    written.append(_write_csv(out / "win_rates.csv", win_rows,
                              ("strategy", "versus", "win_rate", "ci_low", "ci_high",
                               "instances")))
    win_md = _md_win_matrix(order, wins)
    (out / "win_rates.md").write_text(
        "# Pairwise win rates\n\nRow beats column in this share of the instances (world, "
        "robots, seed) where at least one of the two has a value (a tie counts one half); "
        "in brackets the 95 % bootstrap interval over buildings.\n\n" + "\n".join(win_md)
        + "\n")
    written.append(out / "win_rates.md")

    # -- features ------------------------------------------------------------------------------
    worlds, matrix = world_rank_matrix(table, strategies, chosen.lower_is_better)
    feature_rows = []
    for w, world in enumerate(worlds):
        row: Dict[str, Any] = {"world": world,
                               "instances": sum(1 for i in table if i[0] == world)}
        if world in features:
            row.update(features[world].as_dict())
        for s, name in enumerate(strategies):
            row[f"rank_{name}"] = float(matrix[w, s])
        # A building where several strategies share the lowest mean rank has no single best:
        # crediting the first of them would count every all-tied small plan for it.
        lowest = best_of(list(matrix[w]))
        row["best"] = strategies[lowest[0]] if len(lowest) == 1 else TIE
        feature_rows.append(row)
    feature_fields = ["world", "instances"] + list(MapFeatures.__dataclass_fields__) + \
        [f"rank_{s}" for s in strategies] + ["best"]
    written.append(_write_csv(out / "features.csv", feature_rows, feature_fields))

    split_rows, spearman = _by_feature(table, strategies, chosen, baseline, features, n_boot,
                                       seed)
    written.append(_write_csv(out / "by_feature.csv", split_rows,
                              ("feature", "group", "worlds", "strategy", "mean_rank",
                               "ci_low", "ci_high", "p_best")))
    by_feature_md = _md_by_feature(split_rows, spearman, strategies)
    (out / "by_feature.md").write_text("\n".join(by_feature_md) + "\n")
    written.append(out / "by_feature.md")

    figures: List[Path] = []
    if plots:
        import matplotlib
        matplotlib.use("Agg")
        figures.append(_plot_by_feature(out, split_rows, per_robots, strategies))
        figures.append(_plot_win_rates(out, order, wins))
        if features:
            figures.append(_plot_best_by_world(out, feature_rows, features, strategies))

    readme = _write_index(out, db, chosen, baseline, overall, per_robots, order, wins,
                          split_rows, spearman, features, no_features, info, manifest, notes,
                          n_boot, seed, written + figures, command)
    return [readme] + written + figures


def _md_win_matrix(order: Sequence[str], wins) -> List[str]:
    lines = ["| row beats column | " + " | ".join(order) + " |",
             "|---|" + "---:|" * len(order)]
    for a in order:
        cells = []
        for b in order:
            if a == b:
                cells.append("—")
            else:
                rate, low, high, _ = wins[(a, b)]
                cells.append(f"{100 * rate:.0f} % [{100 * low:.0f}, {100 * high:.0f}]")
        lines.append(f"| **{a}** | " + " | ".join(cells) + " |")
    return lines


def _by_feature(table, strategies, metric, baseline, features, n_boot, seed):
    rows: List[Dict[str, Any]] = []
    spearman: Dict[str, Dict[str, Tuple[float, float]]] = {}
    if not features:
        return rows, spearman
    worlds, matrix = world_rank_matrix(table, strategies, metric.lower_is_better)
    for feature in SPLIT_FEATURES:
        values = {w: float(getattr(features[w], feature)) for w in worlds if w in features}
        if len(set(values.values())) < 2:
            continue
        for label, group in group_worlds(values, 3):
            members = set(group)
            sub = _subset(table, lambda i: i[0] in members)
            _, sub_matrix = world_rank_matrix(sub, strategies, metric.lower_is_better)
            for r in bootstrap_ranking(sub_matrix, strategies, n_boot, seed):
                rows.append({"feature": feature, "group": label, "worlds": len(group),
                             "strategy": r.strategy, "mean_rank": r.mean_rank,
                             "ci_low": r.ci_low, "ci_high": r.ci_high, "p_best": r.p_best})
        spearman[feature] = {}
        idx = [k for k, w in enumerate(worlds) if w in values]
        x = np.array([values[worlds[k]] for k in idx])
        for s, name in enumerate(strategies):
            rho, p = _spearman(x, matrix[idx, s])
            spearman[feature][name] = (rho, p)
    return rows, spearman


def _spearman(x: np.ndarray, y: np.ndarray) -> Tuple[float, float]:
    if len(x) < 3 or np.ptp(x) == 0 or np.ptp(y) == 0:
        return math.nan, math.nan
    from scipy import stats
    result = stats.spearmanr(x, y)
    return float(result[0]), float(result[1])


def _md_by_feature(rows, spearman, strategies) -> List[str]:
    lines = ["# The ranking by map features", "",
             "Buildings split into terciles of each feature (equal values stay together); in "
             "each group the mean rank with its 95 % bootstrap interval over the group's "
             "buildings, best in bold. Features: docs/evaluation.md, "
             "*Ranking over many buildings*.", ""]
    for feature in OrderedDict.fromkeys(r["feature"] for r in rows):
        groups = list(OrderedDict.fromkeys(r["group"] for r in rows if r["feature"] == feature))
        sizes = {r["group"]: r["worlds"] for r in rows if r["feature"] == feature}
        lines += [f"## {FEATURE_LABELS.get(feature, feature)}", "",
                  "| strategy | " + " | ".join(f"{g} ({sizes[g]} buildings)" for g in groups)
                  + " |",
                  "|---|" + "---|" * len(groups)]
        best = {}
        for g in groups:
            group = [r for r in rows if r["feature"] == feature and r["group"] == g]
            best[g] = {group[i]["strategy"] for i in best_of([r["mean_rank"] for r in group])}
        for s in strategies:
            cells = []
            for g in groups:
                r = next(r for r in rows if r["feature"] == feature and r["group"] == g
                         and r["strategy"] == s)
                text = f"{r['mean_rank']:.2f} [{r['ci_low']:.2f}, {r['ci_high']:.2f}]"
                cells.append(f"**{text}**" if s in best[g] else text)
            lines.append(f"| {s} | " + " | ".join(cells) + " |")
        lines.append("")
    if spearman:
        tests = len(spearman) * len(strategies)
        lines += ["## Spearman's rho: feature vs per-building mean rank", "",
                  "Positive: the strategy ranks worse in buildings with more of the feature "
                  f"(p-value in brackets, uncorrected; {tests} tests, so a Bonferroni level "
                  f"of 5 % is p < {0.05 / tests:.4f}).",
                  "", "| strategy | " + " | ".join(FEATURE_LABELS.get(f, f) for f in spearman)
                  + " |", "|---|" + "---:|" * len(spearman)]
        for s in strategies:
            cells = []
            for f in spearman:
                rho, p = spearman[f][s]
                cells.append("—" if math.isnan(rho) else f"{rho:+.2f} ({p:.3f})")
            lines.append(f"| {s} | " + " | ".join(cells) + " |")
    return lines


# -- plots --------------------------------------------------------------------------------------

def _colours(strategies: Sequence[str]) -> Dict[str, Any]:
    import matplotlib.pyplot as plt
    cmap = plt.get_cmap("tab10")
    return {s: cmap(i % 10) for i, s in enumerate(strategies)}


def _plot_by_feature(out: Path, rows, per_robots, strategies) -> Path:
    import matplotlib.pyplot as plt
    features = list(OrderedDict.fromkeys(r["feature"] for r in rows))
    panels = features + ["robots"]
    colours = _colours(strategies)
    fig, axes = plt.subplots(1, len(panels), figsize=(3.6 * len(panels), 4.0), sharey=True,
                             squeeze=False)
    n_s = len(strategies)
    for ax, panel in zip(axes[0], panels):
        if panel == "robots":
            groups = [str(n) for n in per_robots]
            lookup = {(str(n), r["strategy"]): r for n, rs in per_robots.items() for r in rs}
            title = "robots"
        else:
            groups = list(OrderedDict.fromkeys(r["group"] for r in rows
                                               if r["feature"] == panel))
            lookup = {(r["group"], r["strategy"]): r for r in rows if r["feature"] == panel}
            title = FEATURE_LABELS.get(panel, panel)
        x = np.arange(len(groups))
        for k, s in enumerate(strategies):
            offset = (k - (n_s - 1) / 2) * 0.06
            mean = [lookup[(g, s)]["mean_rank"] for g in groups]
            low = [lookup[(g, s)]["mean_rank"] - lookup[(g, s)]["ci_low"] for g in groups]
            high = [lookup[(g, s)]["ci_high"] - lookup[(g, s)]["mean_rank"] for g in groups]
            ax.errorbar(x + offset, mean, yerr=[low, high], marker="o", ms=4, capsize=2,
                        color=colours[s], label=s)
        ax.set_xticks(x)
        if panel != "robots":
            sizes = [next(r["worlds"] for r in rows if r["feature"] == panel and r["group"] == g)
                     for g in groups]
            ax.set_xticklabels([f"{g}\n({n})" for g, n in zip(groups, sizes)], fontsize=8)
        else:
            ax.set_xticklabels(groups)
        ax.set_title(title, fontsize=10)
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("mean rank (1 = best), 95 % CI over buildings")
    axes[0][0].invert_yaxis()
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=len(strategies), fontsize=9,
               frameon=False)
    fig.suptitle("Which strategy for which building: find your building's group in each panel; "
                 "the highest line ranks best", fontsize=10)
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    path = out / "ranking_by_feature.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _plot_win_rates(out: Path, order: Sequence[str], wins) -> Path:
    import matplotlib.pyplot as plt
    n = len(order)
    grid = np.full((n, n), np.nan)
    for i, a in enumerate(order):
        for j, b in enumerate(order):
            if a != b:
                grid[i, j] = wins[(a, b)][0]
    fig, ax = plt.subplots(figsize=(1.1 * n + 2, 1.0 * n + 1))
    image = ax.imshow(grid, cmap="RdBu", vmin=0.0, vmax=1.0)
    for i in range(n):
        for j in range(n):
            if i != j:
                ax.text(j, i, f"{100 * grid[i, j]:.0f}", ha="center", va="center", fontsize=9)
    ax.set_xticks(range(n))
    ax.set_xticklabels(order, rotation=30, ha="right")
    ax.set_yticks(range(n))
    ax.set_yticklabels(order)
    ax.set_xlabel("versus")
    ax.set_title("% of instances the row strategy beats the column")
    fig.colorbar(image, ax=ax, fraction=0.046)
    fig.tight_layout()
    path = out / "win_rates.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _plot_best_by_world(out: Path, feature_rows, features, strategies) -> Path:
    import matplotlib.pyplot as plt
    colours = _colours(strategies)
    markers = "osD^vP*X"
    fig, ax = plt.subplots(figsize=(7.5, 5.0))
    for k, s in enumerate(strategies):
        pts = [(r["area_m2"], r["corridor_share"]) for r in feature_rows
               if r["best"] == s and r["world"] in features]
        if pts:
            xs, ys = zip(*pts)
            ax.scatter(xs, ys, color=colours[s], marker=markers[k % len(markers)], s=36,
                       label=f"{s} ({len(pts)})", alpha=0.85, edgecolors="k", linewidths=0.3)
    ties = [(r["area_m2"], r["corridor_share"]) for r in feature_rows
            if r["best"] == TIE and r["world"] in features]
    if ties:
        xs, ys = zip(*ties)
        ax.scatter(xs, ys, color="0.75", marker=".", s=36, label=f"tie ({len(ties)})",
                   edgecolors="k", linewidths=0.3)
    ax.set_xscale("log")
    ax.set_xlabel("free area (m²)")
    ax.set_ylabel("corridor share (width < 1.5 m)")
    ax.set_title("Best strategy per building (lowest mean rank over its robots x seeds)")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8, title="best in (buildings)")
    fig.tight_layout()
    path = out / "best_by_world.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


# -- index ---------------------------------------------------------------------------------------

def _manifest_lines(manifest: Optional[Union[str, os.PathLike]]) -> List[str]:
    if manifest is None:
        return []
    path = Path(manifest)
    rows = read_manifest_rows(path, ("repo", "commit", "licence", "status"), RankReportError,
                              allow_empty=True)
    groups: Dict[Tuple[str, str, str], List[Dict[str, str]]] = OrderedDict()
    for row in rows:
        groups.setdefault((row["repo"], row["commit"], row["licence"]), []).append(row)
    lines = ["## Sources of the worlds", "",
             f"From `{path.name}` (tools/floorplans.py; one row per plan with its path, blob id "
             "and the sha256 of the converted image):", ""]
    for (repo, commit, licence), members in groups.items():
        ok = sum(1 for m in members if m["status"] == "ok")
        lines.append(f"- **{repo}** at commit `{commit}`: {ok} plans converted, "
                     f"{len(members) - ok} excluded. Licence: {licence}. "
                     f"Get it: `git clone https://github.com/{repo}.git && git -C "
                     f"{repo.split('/')[1]} checkout {commit}`.")
    return lines + [""]


def _write_index(out, db, metric, baseline, overall, per_robots, order, wins, split_rows,
                 spearman, features, no_features, info, manifest, notes, n_boot, seed,
                 files, command) -> Path:
    lines = [f"# Strategies ranked over {overall[0]['worlds']} buildings", ""]
    lines += [f"Database `{Path(db).name}`: {info['runs']} runs ({info['failed']} failed), "
              f"{info['instances']} complete instances (world, robots, seed) with a run of "
              f"every strategy"
              + (f", {info['dropped_instances']} incomplete ones left out" if
                 info['dropped_instances'] else "")
              + (f", {info['unbalanced_instances']} left out because their (robots, seed) is "
                 "not complete in every world" if info['unbalanced_instances'] else "")
              + "; (robots, seed) used: " + ", ".join(f"({n}, {s})" for n, s in info["pairs"])
              + f". Metric: {metric.label}" + (f" [{metric.unit}]" if metric.unit else "")
              + f"; simulator fidelity: {', '.join(info['fidelity']) or '—'}; sweep "
              f"parameters: `{info['params']}`.", ""]
    if info["first_finished"]:
        lines += [f"Runs finished between {info['first_finished']} and "
                  f"{info['last_finished']}; their wall times sum to "
                  f"{info['run_wall_time_sum']:.0f} s.", ""]
    false_dones = {s: n for s, n in info["false_dones"].items() if n}
    lines += [f"False dones (runs that ended completed below {FALSE_DONE_SHARE:g} of their "
              "achievable coverage; counted as not completed): "
              + (", ".join(f"{s} {n}" for s, n in false_dones.items()) if false_dones
                 else "none") + ".", ""]
    missing = {s: n for s, n in info["missing_values"].items() if n}
    if missing:
        lines += ["Runs without the metric (not completed by `max_time`, false dones, or "
                  "failed) rank last "
                  "in their instance: " + ", ".join(f"{s} {n}" for s, n in missing.items())
                  + ".", ""]
    if notes is not None:
        try:
            lines += [Path(notes).read_text().rstrip(), ""]
        except OSError as exc:
            raise RankReportError(f"cannot read the notes {notes}: {exc.strerror or exc}") \
                from None
    lines += ["## Ranking", "",
              f"Mean rank over buildings (each building weighs the same), 95 % bootstrap "
              f"interval over buildings ({n_boot} resamples, seed {seed}); P(best): share of "
              f"resamples where the strategy ranks first; % vs {baseline}: mean over buildings "
              "of the per-instance time saving (positive = faster).", ""]
    lines += _md_ranking(overall, baseline)
    lines += ["", "Per robot count (best strategy, mean rank [CI]; tied ones all named): " + "; ".join(
        f"{n} robots: " + ", ".join(
            f"**{r['strategy']}** {r['mean_rank']:.2f} [{r['ci_low']:.2f}, {r['ci_high']:.2f}]"
            for r in rows if r["place"] == 1)
        for n, rows in per_robots.items()) + " — all in [ranking.md](ranking.md).", ""]
    lines += ["## Pairwise win rates", "",
              "Row beats column in this share of instances (95 % bootstrap interval over "
              "buildings); " + ("[win_rates.png](win_rates.png), " if any(
                  p.name == "win_rates.png" for p in files) else "")
              + "[win_rates.csv](win_rates.csv).", ""]
    lines += _md_win_matrix(order, wins)
    lines += ["", "## How the ranking depends on the building", ""]
    plotted = {p.name for p in files}
    if features:
        if "ranking_by_feature.png" in plotted:
            lines += ["![mean rank per strategy within terciles of each map feature and per "
                      "robot count](ranking_by_feature.png)", "",
                      "*Mean rank (1 = best) with 95 % bootstrap intervals within groups of "
                      "buildings: terciles of each feature (numbers of buildings in brackets) "
                      "and per robot count. Find the group your building falls in; the highest "
                      "line there ranks best.*", ""]
        lines += ["Tables and Spearman's rho per feature: [by_feature.md](by_feature.md); per "
                  "building: [features.csv](features.csv).", ""]
        if "best_by_world.png" in plotted:
            lines += ["![best strategy per building by area and corridor share]"
                      "(best_by_world.png)", ""]
        lines += _feature_summary(features)
        constant = [f for f in SPLIT_FEATURES if f not in spearman]
        if constant:
            lines += ["", "Constant over these buildings (so no split by them): "
                      + ", ".join(f"{FEATURE_LABELS.get(f, f)} = "
                                  f"{getattr(next(iter(features.values())), f)}"
                                  for f in constant) + "."]
        if no_features:
            lines += ["", f"No features for {len(no_features)} worlds whose files are not "
                      f"readable here: {', '.join(no_features[:10])}"
                      + (" ..." if len(no_features) > 10 else "") + "."]
    else:
        lines += ["No world file is readable here (give `--worlds-dir`), so no features."]
    lines += [""] + _manifest_lines(manifest)
    lines += ["## Files", ""] + [f"- [{p.name}]({p.name})" for p in files]
    if command:
        lines += ["", f"Written by `{command}`."]
    path = out / "README.md"
    path.write_text("\n".join(lines) + "\n")
    return path


def _feature_summary(features: Mapping[str, MapFeatures]) -> List[str]:
    lines = ["| feature | min | median | max |", "|---|---:|---:|---:|"]
    for name in ("area_m2", "rooms", "corridor_share", "loops", "elongation"):
        vals = np.array([getattr(f, name) for f in features.values()], dtype=float)
        lines.append(f"| {FEATURE_LABELS.get(name, name)} | {np.min(vals):.3g} | "
                     f"{np.median(vals):.3g} | {np.max(vals):.3g} |")
    return lines
