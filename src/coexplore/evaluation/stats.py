"""Aggregates over runs: mean ± std per configuration, % difference against a baseline, and
significance tests (the paper's headline numbers).

Conventions (documented in docs/evaluation.md):

- A configuration is (world, strategy, robots). Its mean and standard deviation (sample std,
  ``ddof=1``) are over the runs that have the metric; runs without it (e.g. not completed before
  ``max_time``) are counted as ``missing`` and left out.
- The % difference of a strategy against the baseline (nextfrontier) for one world and robot
  count is ``100 * (mean_baseline - mean_strategy) / mean_baseline`` for a lower-is-better
  metric, so positive = better than the baseline, as in the paper's "outperform by 5 %".
  Per world it is the mean over the robot counts; overall the mean over every (world, robots)
  configuration.
- p-values: two-sided Mann–Whitney U between the strategy's and the baseline's runs of each
  configuration; per world and overall, the same test on runs normalised by the baseline's mean
  of their configuration (value / baseline mean), pooled.
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import Dict, Iterable, List, Optional, Sequence, Tuple

import numpy as np

__all__ = ["Describe", "describe", "percent_better", "mann_whitney", "Comparison",
           "compare_to_baseline"]

Group = Tuple[str, str, int]          # world, strategy, robots


@dataclass
class Describe:
    """Statistics of one configuration's metric values."""

    n: int
    missing: int
    mean: Optional[float]
    std: Optional[float]
    median: Optional[float]
    minimum: Optional[float]
    maximum: Optional[float]


def describe(values: Iterable[Optional[float]]) -> Describe:
    """Mean, sample std (0 for one value), median, min, max of the non-missing values."""
    all_values = list(values)
    present = np.array([v for v in all_values if v is not None and math.isfinite(v)], dtype=float)
    missing = len(all_values) - len(present)
    if len(present) == 0:
        return Describe(0, missing, None, None, None, None, None)
    std = float(np.std(present, ddof=1)) if len(present) > 1 else 0.0
    return Describe(len(present), missing, float(present.mean()), std, float(np.median(present)),
                    float(present.min()), float(present.max()))


def percent_better(value: Optional[float], baseline: Optional[float],
                   lower_is_better: bool = True) -> Optional[float]:
    """% by which ``value`` beats ``baseline`` (positive = better), ``None`` if undefined."""
    if value is None or baseline is None or baseline == 0:
        return None
    diff = (baseline - value) if lower_is_better else (value - baseline)
    return 100.0 * diff / abs(baseline)


def mann_whitney(a: Sequence[float], b: Sequence[float]) -> Optional[float]:
    """Two-sided Mann–Whitney U p-value, ``None`` with fewer than 2 values on a side."""
    from scipy.stats import mannwhitneyu

    a = [float(v) for v in a if v is not None and math.isfinite(v)]
    b = [float(v) for v in b if v is not None and math.isfinite(v)]
    if len(a) < 2 or len(b) < 2:
        return None
    if len(set(a) | set(b)) == 1:
        return 1.0            # identical samples: no evidence of a difference
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return float(mannwhitneyu(a, b, alternative="two-sided").pvalue)


@dataclass
class Comparison:
    """One row of the comparison table. ``n_robots`` is ``None`` for per-world and overall rows;
    ``world`` is ``None`` for the overall rows."""

    world: Optional[str]
    strategy: str
    n_robots: Optional[int]
    mean: Optional[float]
    baseline_mean: Optional[float]
    percent: Optional[float]
    p_value: Optional[float]
    n: int
    baseline_n: int


def compare_to_baseline(values: Dict[Group, List[Optional[float]]], baseline: str,
                        lower_is_better: bool = True,
                        worlds: Optional[Sequence[str]] = None,
                        strategies: Optional[Sequence[str]] = None) -> List[Comparison]:
    """Comparison rows of every strategy against ``baseline``: per (world, robots), per world
    and overall (see the module docstring). ``values`` maps a group to its runs' metric values.
    """
    worlds = list(worlds or sorted({g[0] for g in values}))
    strategies = [s for s in (strategies or sorted({g[1] for g in values})) if s != baseline]
    rows: List[Comparison] = []
    overall_pct: Dict[str, List[float]] = {s: [] for s in strategies}
    overall_norm: Dict[str, Tuple[List[float], List[float]]] = {s: ([], []) for s in strategies}
    overall_n: Dict[str, List[int]] = {s: [0, 0] for s in strategies}
    for world in worlds:
        robot_counts = sorted({g[2] for g in values if g[0] == world})
        for strategy in strategies:
            world_pct: List[float] = []
            norm_s: List[float] = []
            norm_b: List[float] = []
            n_s = n_b = 0
            for n in robot_counts:
                mine = [v for v in values.get((world, strategy, n), []) if v is not None]
                base = [v for v in values.get((world, baseline, n), []) if v is not None]
                if not mine and not base:
                    continue
                d_s, d_b = describe(mine), describe(base)
                pct = percent_better(d_s.mean, d_b.mean, lower_is_better)
                rows.append(Comparison(world, strategy, n, d_s.mean, d_b.mean, pct,
                                       mann_whitney(mine, base), d_s.n, d_b.n))
                n_s, n_b = n_s + d_s.n, n_b + d_b.n
                if pct is not None:
                    world_pct.append(pct)
                    overall_pct[strategy].append(pct)
                    norm_s += [v / d_b.mean for v in mine]
                    norm_b += [v / d_b.mean for v in base]
            if n_s == 0 and n_b == 0:
                continue
            rows.append(Comparison(world, strategy, None, None, None,
                                   float(np.mean(world_pct)) if world_pct else None,
                                   mann_whitney(norm_s, norm_b), n_s, n_b))
            overall_norm[strategy][0].extend(norm_s)
            overall_norm[strategy][1].extend(norm_b)
            overall_n[strategy][0] += n_s
            overall_n[strategy][1] += n_b
    for strategy in strategies:
        if overall_n[strategy] == [0, 0]:
            continue
        pcts = overall_pct[strategy]
        rows.append(Comparison(None, strategy, None, None, None,
                               float(np.mean(pcts)) if pcts else None,
                               mann_whitney(*overall_norm[strategy]), *overall_n[strategy]))
    return rows
