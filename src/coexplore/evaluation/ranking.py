"""Ranking strategies over many buildings, with confidence intervals (issue 15).

The unit of evidence is the *building*: runs of one world share its layout, so they are not
independent samples of "buildings in general". Conventions (docs/evaluation.md,
*Ranking over many buildings*):

- An *instance* is one (world, robots, seed): every strategy ran from the same start poses (the
  seed chooses them). In an instance the strategies are ranked by the metric (rank 1 = best,
  ties share the mean rank); a strategy without a value (run not completed, failed or missing)
  ranks behind every strategy with one (and ties with the others without).
- A strategy's score in a world is its mean rank over the world's instances; its overall score
  the mean over worlds (each building weighs the same, however many runs it has).
- Confidence intervals: percentile bootstrap over buildings (``n_boot`` resamples of the worlds
  with replacement, numpy's default_rng(seed)), so an interval says how much the ranking would
  move with another sample of buildings like these. ``p_best`` is the share of resamples in
  which the strategy has the best (lowest) mean rank.
- % vs the baseline per instance: ``100 * (baseline - value) / baseline`` (positive = faster),
  over instances where both have a value; per world the mean, overall the mean over worlds,
  with the same bootstrap.
- Pairwise win rate of A over B: over the instances where at least one of the two has a value,
  the share in which A is better (a tie counts one half; a value beats no value); its interval
  by the same bootstrap over buildings.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np

__all__ = ["Instance", "RankedStrategy", "instance_ranks", "world_rank_matrix",
           "bootstrap_ranking", "win_rates", "percent_vs_baseline", "group_worlds",
           "DEFAULT_BOOTSTRAP", "CONFIDENCE", "TIE_TOLERANCE", "tie_mask", "tied", "best_of",
           "places"]

Instance = Tuple[str, int, int]            # world, robots, seed
DEFAULT_BOOTSTRAP = 2000
CONFIDENCE = 0.95
#: Two scores tie when they differ by at most this, relative to the larger (and at least 1):
#: means over different numbers of instances differ in the last bits for equal results.
TIE_TOLERANCE = 1e-9


# -- ties: the one definition every table and plot uses ------------------------------------------

def tie_mask(values: np.ndarray, target: float) -> np.ndarray:
    """Which of ``values`` tie with ``target`` (:data:`TIE_TOLERANCE`)."""
    values = np.asarray(values, dtype=float)
    scale = np.maximum(1.0, np.maximum(np.abs(values), abs(float(target))))
    return np.abs(values - float(target)) <= TIE_TOLERANCE * scale


def tied(a: float, b: float) -> bool:
    """True when the scores ``a`` and ``b`` tie."""
    return bool(tie_mask(np.array([a]), b)[0])


def best_of(scores: Sequence[Optional[float]], lower_is_better: bool = True) -> List[int]:
    """Indices of every score that ties with the best (empty when none has a value): a table
    marks them all, and a "best" of more than one is a tie."""
    valid = [(i, float(s)) for i, s in enumerate(scores)
             if s is not None and math.isfinite(float(s))]
    if not valid:
        return []
    best = (min if lower_is_better else max)(s for _, s in valid)
    return [i for i, s in valid if tied(s, best)]


def places(scores: Sequence[float], lower_is_better: bool = True) -> List[int]:
    """Competition places (1, 1, 3, ...): one plus the number of scores strictly better (not
    tied)."""
    out = []
    for s in scores:
        better = sum(1 for o in scores if not tied(o, s) and ((o < s) == lower_is_better))
        out.append(1 + better)
    return out


def instance_ranks(values: Sequence[Optional[float]], lower_is_better: bool = True
                   ) -> np.ndarray:
    """Ranks (1 = best, ties averaged) of one instance's values; ``None`` / NaN rank last."""
    n = len(values)
    keyed = []
    for v in values:
        if v is None or not math.isfinite(float(v)):
            keyed.append((1, 0.0))
        else:
            keyed.append((0, float(v) if lower_is_better else -float(v)))
    order = sorted(range(n), key=lambda i: keyed[i])
    ranks = np.empty(n, dtype=float)
    i = 0
    while i < n:
        j = i
        while j + 1 < n and keyed[order[j + 1]][0] == keyed[order[i]][0] and \
                tied(keyed[order[j + 1]][1], keyed[order[i]][1]):
            j += 1
        for k in range(i, j + 1):
            ranks[order[k]] = (i + j) / 2.0 + 1.0
        i = j + 1
    return ranks


def _by_world(table: Mapping[Instance, Mapping[str, Optional[float]]]
              ) -> Dict[str, List[Instance]]:
    out: Dict[str, List[Instance]] = {}
    for inst in sorted(table):
        out.setdefault(inst[0], []).append(inst)
    return out


def world_rank_matrix(table: Mapping[Instance, Mapping[str, Optional[float]]],
                      strategies: Sequence[str], lower_is_better: bool = True
                      ) -> Tuple[List[str], np.ndarray]:
    """(worlds, W x S matrix of mean ranks per world). A strategy absent from an instance's
    mapping ranks last there, like a run without a value."""
    worlds = _by_world(table)
    names = sorted(worlds)
    matrix = np.zeros((len(names), len(strategies)))
    for w, world in enumerate(names):
        ranks = [instance_ranks([table[inst].get(s) for s in strategies], lower_is_better)
                 for inst in worlds[world]]
        matrix[w] = np.mean(ranks, axis=0)
    return names, matrix


@dataclass(frozen=True)
class RankedStrategy:
    """One strategy's place in a bootstrap ranking."""

    strategy: str
    mean_rank: float
    ci_low: float
    ci_high: float
    p_best: float


def _resamples(n_worlds: int, n_boot: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return rng.integers(0, n_worlds, size=(n_boot, n_worlds))


def _interval(samples: np.ndarray, confidence: float) -> Tuple[float, float]:
    alpha = (1.0 - confidence) / 2.0
    low, high = np.quantile(samples, [alpha, 1.0 - alpha])
    return float(low), float(high)


def bootstrap_mean(values: Sequence[float], n_boot: int = DEFAULT_BOOTSTRAP, seed: int = 0,
                   confidence: float = CONFIDENCE) -> Tuple[float, float, float]:
    """(mean, low, high): the mean of ``values`` (one per world) with its percentile bootstrap
    interval over the worlds."""
    arr = np.asarray(values, dtype=float)
    if arr.size == 0:
        raise ValueError("bootstrap_mean needs at least one value")
    boot = arr[_resamples(len(arr), n_boot, seed)].mean(axis=1)
    low, high = _interval(boot, confidence)
    return float(arr.mean()), low, high


def bootstrap_ranking(matrix: np.ndarray, strategies: Sequence[str],
                      n_boot: int = DEFAULT_BOOTSTRAP, seed: int = 0,
                      confidence: float = CONFIDENCE) -> List[RankedStrategy]:
    """Mean rank over worlds (rows of ``matrix``) with a percentile bootstrap interval over
    worlds and the probability of being best; sorted best first."""
    matrix = np.asarray(matrix, dtype=float)
    if matrix.ndim != 2 or matrix.shape[1] != len(strategies) or matrix.shape[0] == 0:
        raise ValueError(f"expected a (worlds x {len(strategies)}) matrix, got {matrix.shape}")
    idx = _resamples(matrix.shape[0], n_boot, seed)
    boot = matrix[idx].mean(axis=1)                     # n_boot x S
    best = boot.min(axis=1)
    is_best = np.array([tie_mask(row, b) for row, b in zip(boot, best)])
    share = is_best / is_best.sum(axis=1, keepdims=True)   # ties split the win
    mean = matrix.mean(axis=0)
    out = []
    for s, name in enumerate(strategies):
        low, high = _interval(boot[:, s], confidence)
        out.append(RankedStrategy(name, float(mean[s]), low, high, float(share[:, s].mean())))
    return sorted(out, key=lambda r: (r.mean_rank, r.strategy))


def percent_vs_baseline(table: Mapping[Instance, Mapping[str, Optional[float]]],
                        strategies: Sequence[str], baseline: str, lower_is_better: bool = True,
                        n_boot: int = DEFAULT_BOOTSTRAP, seed: int = 0,
                        confidence: float = CONFIDENCE
                        ) -> Dict[str, Tuple[Optional[float], Optional[float], Optional[float],
                                             int]]:
    """Strategy -> (mean % vs ``baseline`` over worlds, CI low, CI high, instances used)."""
    worlds = _by_world(table)
    names = sorted(worlds)
    sign = 1.0 if lower_is_better else -1.0
    result = {}
    for s in strategies:
        per_world, used = [], 0
        for world in names:
            diffs = []
            for inst in worlds[world]:
                v, b = table[inst].get(s), table[inst].get(baseline)
                if v is None or b is None or not (math.isfinite(v) and math.isfinite(b)) \
                        or b == 0:
                    continue
                diffs.append(sign * 100.0 * (b - v) / b)
            if diffs:
                per_world.append(float(np.mean(diffs)))
                used += len(diffs)
        if not per_world:
            result[s] = (None, None, None, 0)
            continue
        mean, low, high = bootstrap_mean(per_world, n_boot, seed, confidence)
        result[s] = (mean, low, high, used)
    return result


def _wins(a: Optional[float], b: Optional[float], lower_is_better: bool) -> Optional[float]:
    a_ok = a is not None and math.isfinite(a)
    b_ok = b is not None and math.isfinite(b)
    if not a_ok and not b_ok:
        return None
    if a_ok != b_ok:
        return 1.0 if a_ok else 0.0
    if tied(a, b):
        return 0.5
    return 1.0 if (a < b) == lower_is_better else 0.0


def win_rates(table: Mapping[Instance, Mapping[str, Optional[float]]],
              strategies: Sequence[str], lower_is_better: bool = True,
              n_boot: int = DEFAULT_BOOTSTRAP, seed: int = 0, confidence: float = CONFIDENCE
              ) -> Dict[Tuple[str, str], Tuple[float, float, float, int]]:
    """(A, B) -> (share of instances A beats B, CI low, CI high, instances compared), A != B.

    The interval resamples buildings: per world the wins and comparisons are summed, the
    resampled rate is total wins / total comparisons."""
    worlds = _by_world(table)
    names = sorted(worlds)
    idx = _resamples(len(names), n_boot, seed) if names else None
    out = {}
    for a in strategies:
        for b in strategies:
            if a == b:
                continue
            wins = np.zeros(len(names))
            count = np.zeros(len(names))
            for w, world in enumerate(names):
                for inst in worlds[world]:
                    r = _wins(table[inst].get(a), table[inst].get(b), lower_is_better)
                    if r is not None:
                        wins[w] += r
                        count[w] += 1
            total = count.sum()
            if total == 0:
                out[(a, b)] = (math.nan, math.nan, math.nan, 0)
                continue
            boot_count = count[idx].sum(axis=1)
            boot = np.where(boot_count > 0, wins[idx].sum(axis=1) / np.maximum(boot_count, 1),
                            np.nan)
            low, high = _interval(boot[~np.isnan(boot)], confidence)
            out[(a, b)] = (float(wins.sum() / total), low, high, int(total))
    return out


def group_worlds(values: Mapping[str, float], n_groups: int = 3
                 ) -> List[Tuple[str, List[str]]]:
    """Split worlds into up to ``n_groups`` groups of about equal size by a feature's value,
    lowest first, each labelled with its value range. Worlds with the same value always share a
    group (so a feature with few distinct values gives fewer, unequal groups)."""
    items = sorted(values.items(), key=lambda kv: (kv[1], kv[0]))
    if not items or n_groups < 1:
        return []
    groups: List[List[Tuple[str, float]]] = []
    current: List[Tuple[str, float]] = []
    for i, (world, value) in enumerate(items):
        current.append((world, value))
        done = sum(len(g) for g in groups) + len(current)
        # Close the group at the next quantile boundary, but never between equal values.
        boundary = len(items) * (len(groups) + 1) / n_groups
        last = i + 1 == len(items)
        if last or (len(groups) < n_groups - 1 and done >= boundary
                    and items[i + 1][1] != value):
            groups.append(current)
            current = []
    labelled = []
    for group in groups:
        vals = [v for _, v in group]
        labelled.append((_range_label(min(vals), max(vals)), [w for w, _ in group]))
    return labelled


def _range_label(lo: float, hi: float) -> str:
    def fmt(v: float) -> str:
        if float(v).is_integer():
            return f"{int(v)}"
        return f"{v:.3g}"
    return fmt(lo) if lo == hi else f"{fmt(lo)}–{fmt(hi)}"
