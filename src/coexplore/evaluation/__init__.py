"""The evaluation tool: sweeps, the SQLite results store, metrics, statistics and reports.

No rospy. Typical use::

    from coexplore.evaluation import load_sweep, run_sweep, write_report
    run_sweep("bench/paper.yaml", "results.sqlite")          # coexplore bench
    write_report("results.sqlite", "docs/results")            # coexplore report

See docs/evaluation.md.
"""
from coexplore.evaluation.metrics import Metric, get_metric, metric_names, register_metric
from coexplore.evaluation.report import ReportError, write_report
from coexplore.evaluation.runner import SweepOutcome, engine_run, run_sweep
from coexplore.evaluation.stats import compare_to_baseline, describe, percent_better
from coexplore.evaluation.store import ResultStore
from coexplore.evaluation.sweep import RunSpec, Sweep, SweepError, load_sweep, parse_sweep

__all__ = [
    "Metric", "get_metric", "metric_names", "register_metric", "ReportError", "write_report",
    "SweepOutcome", "engine_run", "run_sweep", "compare_to_baseline", "describe",
    "percent_better", "ResultStore", "RunSpec", "Sweep", "SweepError", "load_sweep",
    "parse_sweep",
]
