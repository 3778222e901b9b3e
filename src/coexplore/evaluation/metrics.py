"""Metrics: named functions of a stored run, used by ``coexplore report --metric``.

A metric maps one run (its decoded ``runs`` row, whose ``summary`` holds the engine's whole
summary, and its samples) to a number, or ``None`` when the run does not have it (e.g. never
reached 99 % coverage). Metrics are computed at report time, so a metric added later works on
databases recorded before it existed. Add one with :func:`register_metric`::

    from coexplore.evaluation.metrics import register_metric

    def time_to_80(run, samples):
        hits = [s["t"] for s in samples if s["coverage"] is not None and s["coverage"] >= 0.8]
        return hits[0] if hits else None

    register_metric("t_80", time_to_80, label="time to 80 % coverage", unit="s")

and load the file with ``coexplore report --plugin my_metrics.py --metric t_80``.
"""
from __future__ import annotations

import importlib
import importlib.util
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence

__all__ = ["Metric", "register_metric", "get_metric", "metric_names", "load_plugin"]

MetricFn = Callable[[Mapping[str, Any], Sequence[Mapping[str, Any]]], Optional[float]]


@dataclass(frozen=True)
class Metric:
    """A named metric: ``fn(run, samples) -> float | None``; lower is better unless told."""

    name: str
    fn: MetricFn
    label: str
    unit: str = ""
    lower_is_better: bool = True

    def __call__(self, run: Mapping[str, Any], samples: Sequence[Mapping[str, Any]] = ()
                 ) -> Optional[float]:
        value = self.fn(run, samples)
        return None if value is None else float(value)

    @property
    def axis_label(self) -> str:
        """``label [unit]`` for plots."""
        return f"{self.label} [{self.unit}]" if self.unit else self.label


_METRICS: Dict[str, Metric] = {}


def register_metric(name: str, fn: MetricFn, label: Optional[str] = None, unit: str = "",
                    lower_is_better: bool = True, replace: bool = False) -> Metric:
    """Register ``fn`` under ``name`` (case-insensitive lookup) and return the :class:`Metric`."""
    key = name.strip().lower()
    if not key:
        raise ValueError("metric name must be a non-empty string")
    if key in _METRICS and not replace:
        raise ValueError(f"metric {name!r} is already registered")
    metric = Metric(name=key, fn=fn, label=label or key, unit=unit,
                    lower_is_better=lower_is_better)
    _METRICS[key] = metric
    return metric


def metric_names() -> List[str]:
    """Registered metric names."""
    return list(_METRICS)


def get_metric(name: str) -> Metric:
    """The metric called ``name`` (e.g. ``T_complete`` or ``t_complete``)."""
    key = str(name).strip().lower()
    if key not in _METRICS:
        raise ValueError(f"unknown metric {name!r}; valid: {', '.join(metric_names())}")
    return _METRICS[key]


def load_plugin(path_or_module: str) -> None:
    """Import a Python file or module (which registers metrics) for ``--plugin``."""
    path = Path(path_or_module)
    if path.suffix == ".py" or os.sep in path_or_module:
        if not path.is_file():
            raise ValueError(f"--plugin: no such file {path}")
        spec = importlib.util.spec_from_file_location(f"coexplore_plugin_{path.stem}", path)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
    else:
        try:
            importlib.import_module(path_or_module)
        except ImportError as exc:
            raise ValueError(f"--plugin: cannot import {path_or_module!r}: {exc}") from None


# -- built-ins ----------------------------------------------------------------------------------

def _summary_field(key: str) -> MetricFn:
    def fn(run: Mapping[str, Any], samples: Sequence[Mapping[str, Any]]) -> Optional[float]:
        value = run.get(key)
        if value is None:
            value = (run.get("summary") or {}).get(key)
        return None if value is None else float(value)
    fn.__name__ = key
    return fn


def _distance_per_robot(run: Mapping[str, Any], samples) -> Optional[float]:
    total, n = run.get("distance_total"), run.get("n_robots")
    return None if total is None or not n else float(total) / float(n)


def _distance_imbalance(run: Mapping[str, Any], samples) -> Optional[float]:
    per_robot = run.get("distance_per_robot")
    if not per_robot:
        return None
    return float(max(per_robot) - min(per_robot))


def _coverage_of_achievable(run: Mapping[str, Any], samples) -> Optional[float]:
    """final_coverage / achievable_coverage: the share of what the robots could see at all."""
    final = _summary_field("final_coverage")(run, samples)
    achievable = _summary_field("achievable_coverage")(run, samples)
    if final is None or not achievable:
        return None
    return final / achievable


for _key, _label in (("t_complete", "exploration time"),
                     ("t_90", "time to 90 % coverage"), ("t_95", "time to 95 % coverage"),
                     ("t_99", "time to 99 % coverage")):
    register_metric(_key, _summary_field(_key), label=_label, unit="s")
register_metric("distance_total", _summary_field("distance_total"),
                label="total distance travelled", unit="m")
register_metric("distance_per_robot", _distance_per_robot,
                label="mean distance travelled per robot", unit="m")
register_metric("distance_imbalance", _distance_imbalance,
                label="max - min distance travelled by the robots", unit="m")
register_metric("final_coverage", _summary_field("final_coverage"), label="final coverage",
                lower_is_better=False)
register_metric("achievable_coverage", _summary_field("achievable_coverage"),
                label="achievable coverage (explorable cells visible from reachable poses)",
                lower_is_better=False)
register_metric("coverage_of_achievable", _coverage_of_achievable,
                label="final coverage / achievable coverage", lower_is_better=False)
register_metric("sim_time", _summary_field("sim_time"), label="simulated time", unit="s")
register_metric("proximity_fraction", _summary_field("proximity_fraction"),
                label="fraction of robot-time within 1 m of a teammate")
register_metric("robot_blocks", _summary_field("robot_blocks"),
                label="robot-robot block events")
register_metric("wall_time", _summary_field("wall_time"), label="wall-clock time", unit="s")
# communication (issue 24, docs/communication.md); runs recorded before it have none (None)
register_metric("t_base_90", _summary_field("t_base_90"),
                label="time until the base station knows 90 %", unit="s")
register_metric("t_base_99", _summary_field("t_base_99"),
                label="time until the base station knows 99 %", unit="s")
register_metric("base_coverage_final", _summary_field("base_coverage_final"),
                label="what the base station knows at the end", lower_is_better=False)
register_metric("comm_fraction", _summary_field("comm_fraction"),
                label="share of robot pairs linked", lower_is_better=False)
register_metric("bytes_exchanged", _summary_field("bytes_exchanged"),
                label="bytes delivered between nodes", unit="B")
register_metric("overlap", _summary_field("overlap"),
                label="cells mapped by more than one robot / cells mapped")
