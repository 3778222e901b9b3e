"""A synthetic stand-in for the exploration engine, for tests and for trying the tool quickly.

``synthetic_run(run)`` returns, in microseconds, a deterministic ``(summary, series)`` pair shaped
exactly like the engine's (docs/evaluation.md: The run summary): exploration time depends on the world, the strategy label,
the number of robots and the seed; coverage rises to 1 at ``t_complete``; robots travel at up to
0.45 m/s. It is *not* a simulation and its numbers mean nothing. Parameters it understands (all
optional, passed through the sweep's ``params``):

- ``max_time`` (s, default 900): runs not done by then end incomplete.
- ``sleep`` (wall seconds per run, default 0): to make a sweep slow enough to interrupt.
- ``fail_seeds`` (list of seeds): those runs raise ``RuntimeError`` (to test failure records).
- ``crash_seeds`` (list of seeds): those runs kill their worker process (``os._exit``).

Use it with ``coexplore bench SWEEP.yaml --engine coexplore.evaluation.synthetic:synthetic_run``.
"""
from __future__ import annotations

import math
import os
import time
import zlib
from typing import Any, Dict, List, Tuple

import numpy as np

from coexplore.evaluation.sweep import RunSpec, canonical_json

__all__ = ["synthetic_run"]

BASE_TIME = {"maze": 700.0, "office": 600.0, "open": 320.0}
SAMPLE_PERIOD, TICK, SPEED = 5.0, 2.0, 0.45


def _stable_unit(text: str) -> float:
    """A number in [0, 1) from a string, identical across processes and machines."""
    return (zlib.crc32(text.encode()) % 100003) / 100003.0


def synthetic_run(run: RunSpec) -> Tuple[Dict[str, Any], List[Dict[str, Any]]]:
    """Deterministic fake episode for ``run``: ``(summary, series)``; see the module docstring."""
    params = dict(run.params)
    if params.get("sleep"):
        time.sleep(float(params["sleep"]))
    if run.seed in (params.get("crash_seeds") or []):
        os._exit(3)
    if run.seed in (params.get("fail_seeds") or []):
        raise RuntimeError(f"synthetic failure for seed {run.seed}")
    max_time = float(params.get("max_time", 900.0))
    rng = np.random.default_rng(zlib.crc32(canonical_json(list(run.key())).encode()))
    base = BASE_TIME.get(run.world, 500.0)
    factor = 0.85 + 0.3 * _stable_unit(run.strategy)
    duration = base * factor / run.n_robots ** 0.8 * (1.0 + 0.08 * rng.standard_normal())
    t_complete = TICK * math.ceil(max(duration, 4 * TICK) / TICK)
    completed = t_complete <= max_time
    sim_time = t_complete if completed else max_time
    share = rng.uniform(0.7, 1.0, size=run.n_robots)

    def coverage(t: float) -> float:
        return 1.0 - (1.0 - min(t / t_complete, 1.0)) ** 2

    series = []
    times = list(np.arange(0.0, sim_time, SAMPLE_PERIOD)) + [sim_time]
    for t in times:
        distances = [float(SPEED * min(t, sim_time) * s) for s in share]
        series.append({"t": float(t), "coverage": coverage(float(t)),
                       "distance_per_robot": distances,
                       "n_frontiers": int(max(0, round(12 * (1 - coverage(float(t))))))})

    def reach(level: float) -> Any:
        t = t_complete * (1.0 - math.sqrt(1.0 - level))
        return float(TICK * math.ceil(t / TICK)) if t <= sim_time else None

    distance_per_robot = series[-1]["distance_per_robot"]
    summary = {
        "world": run.world, "strategy": run.strategy, "n_robots": run.n_robots,
        "seed": run.seed, "t_90": reach(0.90), "t_95": reach(0.95), "t_99": reach(0.99),
        "t_complete": float(t_complete) if completed else None, "completed": bool(completed),
        "final_coverage": coverage(sim_time), "distance_total": float(sum(distance_per_robot)),
        "distance_per_robot": distance_per_robot, "sim_time": float(sim_time),
        "wall_time": 0.001, "cycle_ms_p50": 1.0, "cycle_ms_p95": 2.0,
        "params": {"engine": "synthetic", "max_time": max_time,
                   **{k: v for k, v in params.items() if k != "max_time"}},
    }
    return summary, series
