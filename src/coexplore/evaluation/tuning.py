"""``coexplore tune``: search a strategy family's parameters on the train buildings (issue 25).

The objective (docs/tuning.md) of a strategy on a set of worlds, robot counts and seeds:

    score = mean over worlds w of  mean over the instances (w, robots, seed) of  clip(T / T_ref)

``T`` is the run's ``t_complete``; a run that did not complete counts with the time it ran
(``sim_time``, i.e. ``max_time``) and a failed run with ``max_time``. A *false done* (a run that
ended completed below ``FALSE_DONE_SHARE`` = 0.9 of its achievable coverage,
:mod:`coexplore.evaluation.false_done`) did not complete: it counts with ``max_time`` too, so
stopping early with the house unseen is the worst a trial can do, not the best. ``T_ref`` is the best
(lowest) time of the *baselines* in the same instance (default: nextfrontier alone, the best
baseline of the floor-plan ranking; several baselines make it the per-instance best of them).
Every building weighs the same, as in ``coexplore rank``. Lower is better; 0.95 reads "5 % faster
than the reference on average"; the reference itself scores 1 (or more, with several baselines).
``clip`` bounds each instance's ratio to [1 / ``RATIO_CLIP``, ``RATIO_CLIP``] (4): one instance
where a run (or the reference) stopped early or ran to ``max_time`` would otherwise outweigh
every other difference (a false done counted at 1200 s against a 45 s reference is a ratio of
27, as many as 26 other instances' worth of being twice as slow); beyond 4x faster or slower the
objective only asks "much better" or "much worse".

The search (:func:`search`) is Optuna's TPE sampler with a fixed seed. Each trial runs the
strategy of its point on the worlds *cheapest first* (ascending free area) in ``rungs`` chunks;
after each chunk the running score (mean over the worlds done) is reported and Optuna's median
pruner stops a trial that is worse than the median of the earlier trials at the same step. Every
run goes through :func:`coexplore.evaluation.runner.run_sweep` (local workers or a dask
scheduler) into the results store, one sweep name per trial and chunk
(``tune/<study>/<trial>/<chunk>``, baselines ``tune/<study>/baselines``), so:

- runs already stored (an earlier search, the floor-plan suite's baselines, a point that another
  trial visited) are reused, not rerun;
- a search is resumed by running the same command again: the sampler is replayed from its seed,
  every trial finds its runs in the store, and the search goes on where it stopped, with the same
  trials as an uninterrupted search;
- every trial can be audited from the store (its sweeps) and ``trials.csv``.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from coexplore.evaluation.false_done import is_false_done
from coexplore.evaluation.families import Family
from coexplore.evaluation.runner import run_sweep
from coexplore.evaluation.store import STATUS_FAILED, ResultStore
from coexplore.evaluation.sweep import Sweep

__all__ = ["Instances", "Score", "TrialRecord", "SearchResult", "score_strategy",
           "reference_times", "search", "cheapest_first", "study_cost", "DEFAULT_BASELINES",
           "RATIO_CLIP", "clipped_ratio"]

DEFAULT_BASELINES = ("nextfrontier",)
#: Each instance's T / T_ref is clipped to [1 / RATIO_CLIP, RATIO_CLIP] (the module docstring).
RATIO_CLIP = 4.0
Instance = Tuple[str, int, int]          # world_ref, robots, seed
StrategySpec = Union[str, Dict[str, Any]]


@dataclass(frozen=True)
class Instances:
    """Worlds (label, reference) x robot counts x seeds, run with the engine parameters
    ``params``: what a score is measured on."""

    worlds: Tuple[Tuple[str, str], ...]
    robots: Tuple[int, ...]
    seeds: Tuple[int, ...]
    params: Mapping[str, Any] = field(default_factory=dict)

    def subset(self, worlds: Sequence[Tuple[str, str]]) -> "Instances":
        """The same robots, seeds and parameters on other worlds."""
        return Instances(tuple(worlds), self.robots, self.seeds, dict(self.params))

    def keys(self) -> List[Instance]:
        """Every instance."""
        return [(ref, n, s) for _, ref in self.worlds for n in self.robots for s in self.seeds]


@dataclass
class Score:
    """A strategy's score on some instances (see the module docstring)."""

    score: float
    per_world: Dict[str, float]
    per_robots: Dict[int, float]
    instances: int
    incomplete: int           #: runs that did not complete, false dones included
    failed: int
    new_runs: int = 0
    false_dones: int = 0      #: completed runs counted as not completed (false_done.py)


@dataclass
class TrialRecord:
    """One trial of a search, as written to ``trials.csv``."""

    number: int
    state: str                # complete | pruned
    values: Dict[str, Any]
    spec: Dict[str, Any]
    score: Optional[float]    # over all train worlds (complete) or the worlds done (pruned)
    worlds_done: int
    new_runs: int
    wall_time: float
    anchor: str = ""          # the family's anchor this trial is (tried first), if any
    per_world: Dict[str, float] = field(default_factory=dict)   # over the worlds done
    false_dones: int = 0      # its runs counted as not completed (false_done.py)


@dataclass
class SearchResult:
    """What :func:`search` did: every trial in order and the best complete one."""

    trials: List[TrialRecord]
    best: TrialRecord
    reference_new_runs: int
    wall_time: float
    reference_false_dones: int = 0   #: the baselines' train runs counted as not completed


def _max_time(params: Mapping[str, Any]) -> float:
    if "max_time" in params:
        return float(params["max_time"])
    from coexplore.sim.params import SimParams
    return float(SimParams.defaults()["max_time"])


@dataclass
class _Times:
    """What :func:`_run` read back: instance -> T, and the counts behind it."""

    times: Dict[Instance, float]
    new_runs: int = 0
    incomplete: int = 0       #: false dones included
    failed: int = 0
    false_dones: int = 0


def _run(spec: StrategySpec, label: str, instances: Instances, sweep_name: str, db,
         workers: Optional[int], scheduler: Optional[str], run_fn) -> _Times:
    """Run ``spec`` on ``instances`` (what is not stored yet) and read back its times."""
    sweep = Sweep(name=sweep_name, worlds=list(instances.worlds), strategies=[(label, spec)],
                  robots=list(instances.robots), seeds=list(instances.seeds),
                  params=dict(instances.params))
    outcome = run_sweep(sweep, db, workers=workers, scheduler=scheduler, run_fn=run_fn,
                        progress=False)
    cap = _max_time(instances.params)
    out = _Times({}, new_runs=outcome.done + outcome.failed)
    with ResultStore(db, readonly=True) as store:
        rows = store.runs(status=None, sweep=sweep_name)
    for row in rows:
        key = (row["world_ref"], int(row["n_robots"]), int(row["seed"]))
        if row["status"] == STATUS_FAILED:
            out.failed += 1
            out.times[key] = cap
        elif is_false_done(row):     # stopped early: counts as having run out of time
            out.false_dones += 1
            out.incomplete += 1
            out.times[key] = cap
        elif row.get("completed") and row.get("t_complete") is not None:
            out.times[key] = float(row["t_complete"])
        else:
            out.incomplete += 1
            out.times[key] = float(row.get("sim_time") or cap)
    missing = [k for k in instances.keys() if k not in out.times]
    if missing:   # cannot happen unless the store was changed under us
        raise RuntimeError(f"sweep {sweep_name}: {len(missing)} runs missing from {db} after "
                           f"running, e.g. {missing[0]}")
    return out


def _baseline_label(spec: StrategySpec) -> str:
    return spec if isinstance(spec, str) else str(spec.get("name", "baseline"))


def reference_times(baselines: Sequence[StrategySpec], instances: Instances, db, study: str,
                    workers: Optional[int] = None, scheduler: Optional[str] = None,
                    run_fn=None, tag: str = "train") -> Tuple[Dict[Instance, float], int, int]:
    """Per instance the lowest T of the ``baselines`` (run when not stored); (times, new runs,
    false dones among the baselines' runs). Their sweeps are
    ``tune/<study>/baselines/<tag>/<name>`` (``tag``: which instances)."""
    best: Dict[Instance, float] = {}
    new = false_dones = 0
    for spec in baselines:
        label = _baseline_label(spec)
        got = _run(spec, label, instances, f"tune/{study}/baselines/{tag}/{label}", db,
                   workers, scheduler, run_fn)
        new += got.new_runs
        false_dones += got.false_dones
        for key, value in got.times.items():
            best[key] = min(best.get(key, math.inf), value)
    return best, new, false_dones


def clipped_ratio(t: float, t_ref: float) -> float:
    """An instance's term of the objective: ``t / t_ref`` clipped to [1 / RATIO_CLIP, RATIO_CLIP]."""
    return min(max(t / max(t_ref, 1e-9), 1.0 / RATIO_CLIP), RATIO_CLIP)


def _score(times: Mapping[Instance, float], reference: Mapping[Instance, float],
           instances: Instances, incomplete: int = 0, failed: int = 0, new_runs: int = 0,
           false_dones: int = 0) -> Score:
    per_world: Dict[str, float] = {}
    by_robots: Dict[int, List[float]] = {n: [] for n in instances.robots}
    for label, ref in instances.worlds:
        ratios = []
        for n in instances.robots:
            world_n = [clipped_ratio(times[(ref, n, s)], reference[(ref, n, s)])
                       for s in instances.seeds]
            ratios.extend(world_n)
            by_robots[n].append(float(np.mean(world_n)))
        per_world[label] = float(np.mean(ratios))
    return Score(score=float(np.mean(list(per_world.values()))), per_world=per_world,
                 per_robots={n: float(np.mean(v)) for n, v in by_robots.items()},
                 instances=len(instances.keys()), incomplete=incomplete, failed=failed,
                 new_runs=new_runs, false_dones=false_dones)


def score_strategy(spec: StrategySpec, instances: Instances, db, study: str,
                   baselines: Sequence[StrategySpec] = DEFAULT_BASELINES,
                   workers: Optional[int] = None, scheduler: Optional[str] = None,
                   run_fn=None, tag: str = "validation") -> Score:
    """The score of ``spec`` on ``instances`` against the ``baselines`` (all runs through the
    store ``db``; sweeps ``tune/<study>/score/<tag>/<name>`` and ``.../baselines/<tag>/...``).
    Its ``false_dones`` counts those of ``spec``'s runs (the baselines' are counted in their
    reference times too)."""
    reference, new, _ = reference_times(baselines, instances, db, study, workers, scheduler,
                                        run_fn, tag=tag)
    label = _baseline_label(spec)
    got = _run(spec, label, instances, f"tune/{study}/score/{tag}/{label}", db, workers,
               scheduler, run_fn)
    return _score(got.times, reference, instances, got.incomplete, got.failed,
                  new + got.new_runs, got.false_dones)


def study_cost(db, study: str) -> Dict[str, Any]:
    """What the runs of a study cost, whichever invocation made them: per part (``search``: the
    trials and their baselines; ``validation``, ``check``, ...: the scores) the distinct runs and
    the sum of their wall times (s)."""
    parts: Dict[str, Dict[int, float]] = {}
    with ResultStore(db, readonly=True) as store:
        for name in store.sweeps():
            if not name.startswith(f"tune/{study}/"):
                continue
            rest = name[len(f"tune/{study}/"):].split("/")
            if rest[0] in ("score", "baselines"):
                if len(rest) != 3:
                    continue        # not a sweep of this version's layout
                part = "search" if rest[1] == "train" else rest[1]
            else:
                part = "search"
            runs = parts.setdefault(part, {})
            for row in store.runs(status=None, sweep=name):
                runs[int(row["id"])] = float(row.get("run_wall_time") or 0.0)
    return {part: {"runs": len(runs), "run_wall_time_s": round(sum(runs.values()), 1)}
            for part, runs in sorted(parts.items())}


def cheapest_first(worlds: Sequence[Tuple[str, str]]) -> List[Tuple[str, str]]:
    """Worlds in ascending order of free cells (the cost of an episode grows with the area);
    ties by label."""
    from coexplore.sim.importers import load_world

    def free_cells(ref: str) -> int:
        return int(np.count_nonzero(load_world(ref).grid == 0))
    return sorted(worlds, key=lambda w: (free_cells(w[1]), w[0]))


def _chunks(n: int, rungs: int) -> List[int]:
    """Cumulative world counts after each of ``rungs`` chunks (the last is ``n``)."""
    rungs = max(1, min(rungs, n))
    return sorted({int(math.ceil(n * (k + 1) / rungs)) for k in range(rungs)})


def search(family: Family, instances: Instances, db, study: str, trials: int, seed: int = 0,
           baselines: Sequence[StrategySpec] = DEFAULT_BASELINES, rungs: int = 3,
           startup_trials: int = 5, workers: Optional[int] = None,
           scheduler: Optional[str] = None, run_fn=None,
           on_trial: Optional[Callable[[TrialRecord], None]] = None) -> SearchResult:
    """Seeded TPE over ``family``'s parameters on ``instances`` (worlds in the order given: pass
    them :func:`cheapest_first`), ``trials`` trials (the family's anchors first), median pruning
    after each of ``rungs`` chunks of worlds once ``startup_trials`` trials are complete. ``on_trial`` is called after
    every trial (e.g. to write ``trials.csv`` as the search goes)."""
    import optuna

    if trials < 1:
        raise ValueError(f"trials must be >= 1, got {trials}")
    started = time.perf_counter()
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    reference, reference_new, reference_false = reference_times(baselines, instances, db, study,
                                                                workers, scheduler, run_fn)
    sampler = optuna.samplers.TPESampler(seed=seed, n_startup_trials=startup_trials)
    pruner = optuna.pruners.MedianPruner(n_startup_trials=startup_trials, n_warmup_steps=0)
    optuna_study = optuna.create_study(direction="minimize", sampler=sampler, pruner=pruner,
                                       study_name=study)
    for _, point in family.anchors:     # known strategies first, before the random start-up
        optuna_study.enqueue_trial(dict(point))
    ends = _chunks(len(instances.worlds), rungs)
    records: List[TrialRecord] = []

    def objective(trial) -> float:
        t0 = time.perf_counter()
        values = family.suggest(trial)
        spec = family.spec(values)
        anchor = family.anchors[trial.number][0] if trial.number < len(family.anchors) else ""
        times: Dict[Instance, float] = {}
        new = false_dones = 0
        start = 0
        done = 0
        running = math.nan
        for step, end in enumerate(ends):
            part = instances.subset(instances.worlds[start:end])
            got = _run(spec, spec["name"], part, f"tune/{study}/{trial.number:04d}/{step}", db,
                       workers, scheduler, run_fn)
            times.update(got.times)
            new, false_dones = new + got.new_runs, false_dones + got.false_dones
            start = done = end
            partial = _score(times, reference, instances.subset(instances.worlds[:end]))
            running = partial.score
            trial.report(running, step)
            if end < len(instances.worlds) and trial.should_prune():
                records.append(TrialRecord(trial.number, "pruned", values, spec, running, done,
                                           new, time.perf_counter() - t0, anchor,
                                           partial.per_world, false_dones))
                if on_trial:
                    on_trial(records[-1])
                raise optuna.TrialPruned()
        records.append(TrialRecord(trial.number, "complete", values, spec, running, done, new,
                                   time.perf_counter() - t0, anchor, partial.per_world,
                                   false_dones))
        if on_trial:
            on_trial(records[-1])
        return running

    optuna_study.optimize(objective, n_trials=trials, gc_after_trial=False,
                          catch=())
    complete = [r for r in records if r.state == "complete"]
    best = min(complete, key=lambda r: (r.score, r.number))
    return SearchResult(trials=records, best=best, reference_new_runs=reference_new,
                        wall_time=time.perf_counter() - started,
                        reference_false_dones=reference_false)
