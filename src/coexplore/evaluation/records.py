"""Turning an episode's result into plain records for the results store.

The engine's contract (docs/evaluation.md: The run summary): ``result.summary()`` is a dict with those keys and
``result.series`` holds the 5 s samples (t, coverage, each robot's cumulative distance, number of
frontiers). The series may come as a list of dicts, a dict of columns, or a numpy structured
array; column names are matched leniently (``t``/``time``, ``n_frontiers``/``frontiers``, a list
``distance_per_robot``/``distances`` or one column per robot ``distance_0``, ``distance_1``...).
"""
from __future__ import annotations

import json
import math
import re
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple

from coexplore.evaluation.sweep import _json_default

__all__ = ["SUMMARY_FIELDS", "SAMPLE_FIELDS", "normalise_summary", "normalise_series",
           "split_result"]

#: Summary keys (docs/evaluation.md: The run summary) stored as columns of the ``runs`` table (type: "real", "int", "json").
SUMMARY_FIELDS: Tuple[Tuple[str, str], ...] = (
    ("t_90", "real"), ("t_95", "real"), ("t_99", "real"), ("t_complete", "real"),
    ("completed", "int"), ("final_coverage", "real"), ("achievable_coverage", "real"),
    ("distance_total", "real"),
    ("distance_per_robot", "json"), ("sim_time", "real"), ("wall_time", "real"),
    ("cycle_ms_p50", "real"), ("cycle_ms_p95", "real"),
    # robot-robot interaction (issue 10): NULL in runs recorded before the keys existed
    ("proximity_fraction", "real"), ("robot_blocks", "int"),
    # communication (issue 24, docs/communication.md): NULL in runs recorded before the keys
    ("comm_fraction", "real"), ("bytes_exchanged", "int"), ("overlap", "real"),
    ("knowledge_coverage", "json"), ("base_coverage_final", "real"), ("t_base_90", "real"),
    ("t_base_99", "real"),
)
SAMPLE_FIELDS = ("t", "coverage", "n_frontiers", "distance_total", "distance_per_robot")

_TIME_KEYS = ("t", "time", "sim_time", "stamp")
_FRONTIER_KEYS = ("n_frontiers", "frontiers", "num_frontiers", "frontier_count")
_DISTANCE_LIST_KEYS = ("distance_per_robot", "distances", "distance", "robot_distances")
_DISTANCE_COLUMN = re.compile(r"^(?:distance|dist|d)_?(\d+)$|^robot_?(\d+)_distance$")


def _plain(value: Any) -> Any:
    """JSON round trip: numpy scalars/arrays to Python, NaN kept as NaN (-> NULL later)."""
    return json.loads(json.dumps(value, default=_json_default))


def normalise_summary(summary: Mapping[str, Any]) -> Dict[str, Any]:
    """A JSON-safe copy of a run summary (numpy types converted; non-finite floats -> None)."""
    if not isinstance(summary, Mapping):
        raise TypeError(f"summary() must return a dict, got {type(summary).__name__}")
    return _finite(_plain(dict(summary)))


def _finite(value: Any) -> Any:
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_finite(v) for v in value]
    return value


def _rows(series: Any) -> List[Dict[str, Any]]:
    """Any supported series layout -> list of dicts."""
    if series is None:
        return []
    if hasattr(series, "to_dict") and callable(series.to_dict):     # a pandas DataFrame
        try:
            return list(series.to_dict("records"))
        except TypeError:
            pass
    dtype_names = getattr(getattr(series, "dtype", None), "names", None)
    if dtype_names:                                                 # numpy structured array
        return [{name: row[name] for name in dtype_names} for row in series]
    if isinstance(series, Mapping):                                 # dict of columns
        columns = {k: list(v) for k, v in series.items()}
        lengths = {len(v) for v in columns.values()}
        if len(lengths) > 1:
            raise ValueError(f"series columns have different lengths: "
                             f"{ {k: len(v) for k, v in columns.items()} }")
        n = lengths.pop() if lengths else 0
        return [{k: v[i] for k, v in columns.items()} for i in range(n)]
    if isinstance(series, Sequence) or hasattr(series, "__iter__"):
        rows = []
        for i, row in enumerate(series):
            if isinstance(row, Mapping):
                rows.append(dict(row))
            elif hasattr(row, "_asdict"):
                rows.append(dict(row._asdict()))
            elif hasattr(row, "__dict__"):
                rows.append(dict(vars(row)))
            else:
                raise ValueError(f"series[{i}] is not a mapping: {row!r}")
        return rows
    raise ValueError(f"unsupported series type {type(series).__name__}")


def _first(row: Mapping[str, Any], keys: Sequence[str]) -> Tuple[Optional[str], Any]:
    for key in keys:
        if key in row:
            return key, row[key]
    return None, None


def normalise_series(series: Any) -> List[Dict[str, Any]]:
    """The 5 s samples as dicts with keys :data:`SAMPLE_FIELDS` plus ``extra`` (other columns).

    ``distance_total`` is taken from the sample or summed over the robots.
    """
    samples = []
    for i, raw in enumerate(_rows(series)):
        row = _plain(raw)
        used = set()
        t_key, t = _first(row, _TIME_KEYS)
        if t_key is None:
            raise ValueError(f"series[{i}] has no time column (one of {', '.join(_TIME_KEYS)})")
        used.add(t_key)
        cov_key, coverage = _first(row, ("coverage",))
        used.update([cov_key] if cov_key else [])
        nf_key, n_frontiers = _first(row, _FRONTIER_KEYS)
        used.update([nf_key] if nf_key else [])
        d_key, distances = _first(row, _DISTANCE_LIST_KEYS)
        if d_key is not None and isinstance(distances, list):
            used.add(d_key)
        else:
            per_robot = {}
            for key, value in row.items():
                match = _DISTANCE_COLUMN.match(str(key))
                if match:
                    per_robot[int(match.group(1) or match.group(2))] = value
                    used.add(key)
            distances = [per_robot[k] for k in sorted(per_robot)] if per_robot else None
        total = row.get("distance_total")
        if "distance_total" in row:
            used.add("distance_total")
        if total is None and distances:
            total = float(sum(distances))
        extra = {k: v for k, v in row.items() if k not in used}
        samples.append({
            "t": float(t),
            "coverage": None if coverage is None else float(coverage),
            "n_frontiers": None if n_frontiers is None else int(n_frontiers),
            "distance_total": None if total is None else float(total),
            "distance_per_robot": None if distances is None else [float(d) for d in distances],
            "extra": _finite(extra),
        })
    return samples


def split_result(result: Any) -> Tuple[Dict[str, Any], List[Dict[str, Any]]]:
    """``(summary, samples)`` from an engine result (``.summary()`` and ``.series``) or from a
    ``(summary, series)`` pair."""
    if isinstance(result, tuple) and len(result) == 2:
        summary, series = result
    else:
        summary_attr = getattr(result, "summary", None)
        if summary_attr is None:
            raise TypeError(f"a run must return an episode result with summary() and series, "
                            f"or a (summary, series) pair; got {type(result).__name__}")
        summary = summary_attr() if callable(summary_attr) else summary_attr
        series = getattr(result, "series", None)
    return normalise_summary(summary), normalise_series(series)
