"""The evaluation tool: sweeps, the SQLite results store, metrics, statistics and reports.

No rospy. Typical use::

    from coexplore.evaluation import load_sweep, run_sweep, write_report
    run_sweep("bench/paper.yaml", "results.sqlite")          # coexplore bench
    write_report("results.sqlite", "docs/results")            # coexplore report

See docs/evaluation.md.
"""
import importlib
from typing import Any

#: Public name -> the module that defines it. Imported on first use (PEP 562), so a module that
#: needs one piece (recorder_node: the done check) does not load the report's plotting, the
#: runner and the store with it.
_EXPORTS = {
    "Metric": "metrics", "get_metric": "metrics", "metric_names": "metrics",
    "register_metric": "metrics", "ReportError": "report", "write_report": "report",
    "SweepOutcome": "runner", "engine_run": "runner", "run_sweep": "runner",
    "compare_to_baseline": "stats", "describe": "stats", "percent_better": "stats",
    "ResultStore": "store", "RunSpec": "sweep", "Sweep": "sweep", "SweepError": "sweep",
    "load_sweep": "sweep", "parse_sweep": "sweep",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f"{__name__}.{module}"), name)
    globals()[name] = value
    return value


def __dir__() -> list:
    return sorted(set(globals()) | set(_EXPORTS))
