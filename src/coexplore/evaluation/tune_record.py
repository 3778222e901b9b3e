"""What ``coexplore tune`` writes: ``trials.csv`` (the learning curve), ``search.yaml`` (the
record of a search: command, budget, best point, train and validation scores, a cheap check
subset) and the tuned strategy file (issue 25; docs/tuning.md)."""
from __future__ import annotations

import csv
import io
import os
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Sequence, Union

import yaml

from coexplore import atomic
from coexplore.evaluation.false_done import FALSE_DONE_SHARE
from coexplore.evaluation.families import Family
from coexplore.evaluation.tuning import RATIO_CLIP, Instances, Score, SearchResult, TrialRecord

__all__ = ["TrialLog", "search_record", "write_yaml", "write_strategy", "score_line",
           "summary_line", "score_dict", "plot_learning_curve", "OBJECTIVE"]

OBJECTIVE = ("mean over worlds of the mean over their instances (robots x seeds) of "
             f"T / T_ref clipped to [1/{RATIO_CLIP:g}, {RATIO_CLIP:g}]; T = t_complete "
             "(sim_time if not completed, max_time if failed or a "
             f"false done: completed below {FALSE_DONE_SHARE:g} of the achievable coverage), "
             "T_ref = the lowest T of the baselines in the instance; lower is better")


def _atomic_write(path: Union[str, os.PathLike], text: str) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    return atomic.write_text(path, text)     # the one helper: temp file, fsync, rename


class TrialLog:
    """``trials.csv``, rewritten after every trial: number, state, score, best so far, worlds
    done, new runs, wall time and the family's parameters."""

    def __init__(self, path: Optional[Union[str, os.PathLike]], family: Family) -> None:
        self.path = Path(path) if path is not None else None
        self.family = family
        self.rows: List[Dict[str, Any]] = []
        self.best: Optional[float] = None

    def write(self, trial: TrialRecord) -> None:
        """Add a trial (and rewrite the file)."""
        if trial.state == "complete" and (self.best is None or trial.score < self.best):
            self.best = trial.score
        row = {"trial": trial.number, "state": trial.state, "score": _round(trial.score),
               "best_so_far": _round(self.best), "worlds_done": trial.worlds_done,
               "new_runs": trial.new_runs, "false_dones": trial.false_dones,
               "wall_time_s": round(trial.wall_time, 2),
               "strategy": trial.spec["name"], "anchor": trial.anchor}
        row.update(trial.values)
        self.rows.append(row)
        if self.path is None:
            return
        buffer = io.StringIO()
        writer = csv.DictWriter(buffer, fieldnames=list(self.rows[0]), lineterminator="\n")
        writer.writeheader()
        writer.writerows(self.rows)
        _atomic_write(self.path, buffer.getvalue())


def _round(value: Optional[float], digits: int = 6) -> Optional[float]:
    return None if value is None else round(float(value), digits)


def _interval(per_world: Mapping[str, float]) -> Optional[List[float]]:
    """The 95 % bootstrap interval of the mean over the worlds (seed 0, 2000 resamples)."""
    from coexplore.evaluation.ranking import bootstrap_mean
    if len(per_world) < 2:
        return None
    _, low, high = bootstrap_mean(list(per_world.values()))
    return [_round(low), _round(high)]


def score_dict(score: Score, instances: Instances) -> Dict[str, Any]:
    """A score as plain data, with the instances it was measured on and its 95 % bootstrap
    interval over the worlds (``interval_95``; every world weighs the same)."""
    return {"score": _round(score.score),
            "interval_95": _interval(score.per_world),
            "percent_faster_than_reference": _round(100.0 * (1.0 - score.score), 3),
            "per_robots": {int(n): _round(v) for n, v in score.per_robots.items()},
            "per_world": {w: _round(v) for w, v in score.per_world.items()},
            "worlds": [label for label, _ in instances.worlds],
            "robots": list(instances.robots), "seeds": list(instances.seeds),
            "instances": score.instances, "incomplete": score.incomplete,
            "failed": score.failed, "false_dones": score.false_dones}


def search_record(command: str, args: Any, family: Family, instances: Instances,
                  found: SearchResult, validation: Score, validation_instances: Instances,
                  check: Score, check_instances: Instances, baselines: Sequence[str],
                  cost: Mapping[str, Any],
                  weights: Optional[Mapping[str, Any]] = None) -> Dict[str, Any]:
    """The record of a search (``search.yaml``); ``weights``: the analysis of
    :func:`coexplore.evaluation.tune_analysis.weights_analysis`."""
    complete = [t for t in found.trials if t.state == "complete"]
    return {
        "command": command,
        "family": family.name,
        "parameters": {p.name: p.describe() for p in family.params},
        "anchors": [name for name, _ in family.anchors],
        "objective": OBJECTIVE,
        "baselines": list(baselines),
        # completed runs below this share of the achievable coverage count as not completed
        "false_done_share": FALSE_DONE_SHARE,
        "false_dones": {"baselines_train": found.reference_false_dones,
                        "trials": sum(t.false_dones for t in found.trials)},
        "split": str(args.split),
        "engine_params": dict(instances.params),
        "sampler": {"name": "optuna TPESampler", "seed": args.seed,
                    "startup_trials": args.startup_trials},
        "pruner": {"name": "optuna MedianPruner", "rungs": args.rungs,
                   "order": "worlds by ascending free area"},
        # cost: every run of the study in the store, whichever invocation made it (a resumed
        # search made few); this_invocation: what the command that wrote this record did.
        "budget": {"trials": len(found.trials), "complete": len(complete),
                   "pruned": len(found.trials) - len(complete), "cost": dict(cost),
                   "this_invocation": {
                       "new_runs": sum(t.new_runs for t in found.trials)
                       + found.reference_new_runs,
                       "wall_time_s": round(found.wall_time, 1)}},
        "train": {"worlds": [label for label, _ in instances.worlds],
                  "robots": list(instances.robots), "seeds": list(instances.seeds)},
        "best": {"trial": found.best.number, "values": dict(found.best.values),
                 "spec": dict(found.best.spec), "train_score": _round(found.best.score),
                 "train_interval_95": _interval(found.best.per_world)},
        "validation": score_dict(validation, validation_instances),
        "check": score_dict(check, check_instances),
        **({"weights": dict(weights)} if weights is not None else {}),
    }


def write_yaml(path: Union[str, os.PathLike], data: Mapping[str, Any]) -> Path:
    """Write ``data`` as YAML (atomically)."""
    return _atomic_write(path, yaml.safe_dump(dict(data), sort_keys=False, width=100,
                                              allow_unicode=True))


def write_strategy(path: Union[str, os.PathLike], family: Family, best: TrialRecord, name: str,
                   command: str, validation: Score) -> Path:
    """The best point as a strategy file named ``name``, headed by the command that made it."""
    spec = family.spec(best.values, name=name)
    spec["description"] = (f"tuned {family.name} family (coexplore tune, trial {best.number}): "
                           f"validation score {validation.score:.4f} (T / T_ref)")
    header = (f"# {name}: the best point of a coexplore tune search (issue 25; docs/tuning.md).\n"
              f"# Reproduce: {command}\n"
              "# Its record (budget, trials, train / validation scores): search.yaml of --out.\n")
    return _atomic_write(path, header + yaml.safe_dump(spec, sort_keys=False, width=100,
                                                       allow_unicode=True))


def score_line(label: str, on: str, score: Score) -> str:
    """One line for ``coexplore tune --score``."""
    per = ", ".join(f"{n} robots {v:.4f}" for n, v in score.per_robots.items())
    return (f"{label} on {on}: score {score.score:.4f} (T / T_ref; {per}); "
            f"{score.instances} instances, {score.incomplete} incomplete ({score.false_dones} of "
            f"them false dones), {score.failed} failed, {score.new_runs} new runs")


def summary_line(found: SearchResult, validation: Score) -> str:
    """The last line of a search on stderr."""
    best = found.best
    return (f"coexplore tune: {len(found.trials)} trials in {found.wall_time:.0f} s; best trial "
            f"{best.number} {best.values}: train {best.score:.4f}, validation "
            f"{validation.score:.4f} (T / T_ref)")


def plot_learning_curve(rows: Sequence[Mapping[str, Any]], path: Union[str, os.PathLike],
                        validation: Optional[float] = None) -> Path:
    """``learning_curve.png``: each trial's train score (pruned trials: their partial score, on
    the cheapest worlds only, hollow), the best so far, and the best point's validation score."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4))
    for state, style in (("complete", dict(marker="o", color="tab:blue")),
                         ("pruned", dict(marker="o", markerfacecolor="none", color="tab:gray"))):
        points = [(int(r["trial"]), float(r["score"])) for r in rows if r["state"] == state]
        if points:
            ax.plot(*zip(*points), linestyle="none", label=f"{state} trial", **style)
    best = [(int(r["trial"]), float(r["best_so_far"])) for r in rows
            if r.get("best_so_far") not in (None, "")]
    if best:
        ax.step(*zip(*best), where="post", color="tab:blue", label="best so far (train)")
    if validation is not None:
        ax.axhline(validation, color="tab:green", linestyle="--",
                   label=f"best point on validation ({validation:.3f})")
    ax.axhline(1.0, color="black", linewidth=0.8, label="reference (T / T_ref = 1)")
    ax.set_xlabel("trial")
    ax.set_ylabel("score: mean T / T_ref (lower is better)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic.target(path) as temp:
        fig.savefig(temp, dpi=110, format="png")
    plt.close(fig)
    return path
