"""Is a run's ``summary.json`` the record of a run that ended as planned? (issue 11, item 2)

``roslaunch`` exits 0 whatever its nodes did, so a launch that lost its run (a dead node, Ctrl-C,
a broken lockstep graph) looked like a success to ``make demo``. Every wrapper we ship decides
from the summary instead: it must exist, be a JSON object with the DESIGN §8 keys, and, when it
has an ``outcome``, that must be one of the engine's (``completed``, ``gave_up``, ``max_time``):
the recorder writes ``interrupted`` or ``failed`` (with ``completed: false`` and ``end_reason``)
for a run that ended early.

``python3 -m coexplore.evaluation.summary_check RESULTS_DIR_OR_SUMMARY`` prints a one-line reason
and exits 1 when the summary is not valid, else exits 0 silently.
"""
from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any, Dict, List, Optional, Union

from coexplore.errors import boundary
from coexplore.paths import read_bytes

__all__ = ["check_summary", "SUMMARY_KEYS", "PLANNED_OUTCOMES", "main"]

MAX_SUMMARY_BYTES = 64 * 1024 * 1024

#: Keys of DESIGN §8 every summary has.
SUMMARY_KEYS = ("world", "strategy", "n_robots", "seed", "t_90", "t_95", "t_99", "t_complete",
                "completed", "final_coverage", "distance_total", "distance_per_robot",
                "sim_time", "wall_time", "cycle_ms_p50", "cycle_ms_p95", "params")
#: ``outcome`` values of runs that ended as planned.
PLANNED_OUTCOMES = ("completed", "gave_up", "max_time")


def check_summary(path: Union[str, Path]) -> Dict[str, Any]:
    """The summary in ``path`` (a ``summary.json`` or the directory holding it), or ValueError
    saying why it is not the record of a run that ended as planned."""
    path = Path(path)
    if path.is_dir():
        path = path / "summary.json"
    try:
        summary = json.loads(read_bytes(path, limit=MAX_SUMMARY_BYTES))   # a FIFO does not hang
    except OSError as exc:
        raise ValueError(f"{path}: no summary: {exc.strerror or exc}") from None
    except ValueError as exc:
        raise ValueError(f"{path}: not valid JSON: {exc}") from None
    if not isinstance(summary, dict):
        raise ValueError(f"{path}: a summary is a JSON object, got {type(summary).__name__}")
    missing = [k for k in SUMMARY_KEYS if k not in summary]
    if missing:
        raise ValueError(f"{path}: summary lacks {', '.join(missing)}")
    outcome = summary.get("outcome")
    if outcome is not None and outcome not in PLANNED_OUTCOMES:
        raise ValueError(f"{path}: the run did not end as planned: {outcome} "
                         f"({summary.get('end_reason')}; completed: "
                         f"{str(summary.get('completed')).lower()}, coverage "
                         f"{summary.get('final_coverage')})")
    if summary.get("completed") is True and summary.get("t_complete") is None:
        raise ValueError(f"{path}: completed without t_complete")
    return summary


def main(argv: Optional[List[str]] = None) -> int:
    """Command line; see the module docstring."""
    return boundary("summary_check", _main, list(sys.argv[1:] if argv is None else argv))


def _main(args: List[str]) -> int:
    if len(args) != 1:
        print("usage: python3 -m coexplore.evaluation.summary_check RESULTS_DIR|summary.json",
              file=sys.stderr)
        return 2
    try:
        check_summary(args[0])
    except ValueError as exc:
        print(f"summary_check: {exc}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
