"""What a search's weights say (issue 25; docs/tuning.md): how each parameter of a family goes
with the score over the complete trials, overall and within groups of train buildings by map
feature (terciles of free area, rooms and corridor share, as in the floor-plan ranking).

For a numeric parameter: Spearman's ρ between its value and the score over the complete trials
(ρ < 0: a larger value goes with a lower, i.e. better, score) and its p-value; for a choice: the
mean score of the trials that made it. Per feature group the score of a trial is the mean of its
per-building scores over the group's buildings, and the group's best trial is named with its
values: which combination of criteria wins where. A search's trials are not a designed
experiment (TPE samples where it expects good scores), so ρ describes the trials the search
made, not a causal effect; the p-values do not correct for the many parameters and groups.
"""
from __future__ import annotations

import math
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np

from coexplore.evaluation.families import Family
from coexplore.evaluation.tuning import TrialRecord

__all__ = ["weights_analysis", "world_features", "ANALYSED_FEATURES"]

#: Map features (coexplore.evaluation.features) whose terciles group the buildings.
ANALYSED_FEATURES = ("area_m2", "rooms", "corridor_share")


def _rho(values: Sequence[float], scores: Sequence[float]) -> Dict[str, Optional[float]]:
    from scipy.stats import spearmanr
    if len(values) < 3 or len(set(values)) < 2 or len(set(scores)) < 2:
        return {"spearman_rho": None, "p": None}
    rho, p = spearmanr(values, scores)
    if not math.isfinite(rho):
        return {"spearman_rho": None, "p": None}
    return {"spearman_rho": round(float(rho), 3), "p": round(float(p), 4)}


def _by_parameter(family: Family, trials: Sequence[TrialRecord],
                  scores: Sequence[float]) -> Dict[str, Any]:
    out: Dict[str, Any] = {}
    for param in family.params:
        values = [t.values[param.name] for t in trials]
        if param.choices:
            out[param.name] = {
                choice: {"mean_score": round(float(np.mean([s for v, s in zip(values, scores)
                                                             if v == choice])), 4),
                         "trials": values.count(choice)}
                for choice in param.choices if choice in values}
        else:
            out[param.name] = _rho([float(v) for v in values], scores)
    return out


def weights_analysis(family: Family, trials: Sequence[TrialRecord],
                     features: Mapping[str, Mapping[str, float]]) -> Dict[str, Any]:
    """The analysis of the complete ``trials`` (see the module docstring); ``features``: per
    building label its map features (every building the trials were scored on)."""
    from coexplore.evaluation.ranking import group_worlds

    complete = [t for t in trials if t.state == "complete" and t.per_world]
    result: Dict[str, Any] = {"complete_trials": len(complete),
                              "overall": _by_parameter(family, complete,
                                                       [float(t.score) for t in complete]),
                              "by_feature": {}}
    if not complete:
        return result
    worlds = [w for w in complete[0].per_world if w in features]
    for feature in ANALYSED_FEATURES:
        groups: List[Dict[str, Any]] = []
        for label, members in group_worlds({w: float(features[w][feature]) for w in worlds}):
            scores = [float(np.mean([t.per_world[w] for w in members])) for t in complete]
            best = int(np.argmin(scores))
            groups.append({"range": label, "buildings": len(members),
                           "best_trial": complete[best].number,
                           "best_values": dict(complete[best].values),
                           "best_score": round(scores[best], 4),
                           "parameters": _by_parameter(family, complete, scores)})
        result["by_feature"][feature] = groups
    return result


def world_features(worlds: Sequence[Tuple[str, str]]) -> Dict[str, Dict[str, float]]:
    """Per building label (``worlds``: label, reference) the analysed map features."""
    from coexplore.evaluation.features import map_features
    out: Dict[str, Dict[str, float]] = {}
    for label, ref in worlds:
        feats = map_features(ref)
        out[label] = {name: float(getattr(feats, name)) for name in ANALYSED_FEATURES}
    return out
