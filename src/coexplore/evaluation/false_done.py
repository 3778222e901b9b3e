"""False dones: runs that ended "completed" having seen only part of what they could see (issue 25).

A team that declares exploration done ("no frontier left", or gave up) while it has seen a
fraction of the building did not explore it: its ``t_complete`` is the time it stopped, not an
exploration time. An objective of the form T / T_ref rewards such a run (a run that stops at 6 s
with 12 % seen is "94 % faster"), so a search drifts towards parameters that stop early, and a
mean over time ratios reports the stop as a saving.

The rule (one setting, :data:`FALSE_DONE_SHARE`): a run that ended ``completed`` with its
``final_coverage`` below ``FALSE_DONE_SHARE`` times its ``achievable_coverage`` (the share of the
explorable cells visible from poses the robots can reach at all, coexplore.sim.achievable) is a
*false done*. The evaluation counts it as **not completed**: ``coexplore tune``'s objective
(:mod:`coexplore.evaluation.tuning`) counts it at ``max_time``, as a run that ran out of time, and
``coexplore rank`` (:mod:`coexplore.evaluation.rank_report`) gives it no ``t_complete`` (it ranks
behind every run with one). Both say how many runs the rule affected. The stored runs are not
changed: the rule is applied when they are read, so it can be changed and the reports rewritten
without a rerun.

A run without ``final_coverage`` or ``achievable_coverage`` (a store recorded before the
achievable coverage existed, an external engine) cannot be judged and counts as recorded. The
share is a fraction of the *achievable* coverage, not of the explorable area, so a house whose
robots can see only part of it (a gap narrower than the robot) does not make an honest run a
false done.
"""
from __future__ import annotations

import math
from typing import Any, Dict, Mapping, Optional

__all__ = ["FALSE_DONE_SHARE", "is_false_done", "as_counted"]

#: A completed run below this share of its achievable coverage is a false done (counted as not
#: completed). 0.9 lies in the gap of what the runs show: of the 10055 completed runs of issue
#: 25's searches and test sweeps (results/tune.sqlite, engine of 2026-12-22), 88 ended at
#: 0.12-0.845 of their achievable coverage and every other one at >= 0.952.
FALSE_DONE_SHARE = 0.9


def _field(run: Mapping[str, Any], key: str) -> Any:
    value = run.get(key)
    if value is None:
        value = (run.get("summary") or {}).get(key)
    return value


def _number(value: Any) -> Optional[float]:
    if value is None or isinstance(value, bool):
        return None
    try:
        number = float(value)
    except (TypeError, ValueError):
        return None
    return number if math.isfinite(number) else None


def is_false_done(run: Mapping[str, Any], share: float = FALSE_DONE_SHARE) -> bool:
    """Whether ``run`` (a store row or an engine summary) ended ``completed`` below ``share`` of
    its achievable coverage. Runs that did not complete, or lack either coverage, are not."""
    if not _field(run, "completed"):
        return False
    final = _number(_field(run, "final_coverage"))
    achievable = _number(_field(run, "achievable_coverage"))
    if final is None or achievable is None or achievable <= 0:
        return False
    return final < share * achievable


def as_counted(run: Mapping[str, Any], share: float = FALSE_DONE_SHARE) -> Dict[str, Any]:
    """``run`` as the evaluation counts it: a false done gets ``completed`` False and no
    ``t_complete`` (in its summary too), and ``false_done`` True; any other run is copied as it
    is, with ``false_done`` False."""
    out = dict(run)
    out["false_done"] = is_false_done(run, share)
    if out["false_done"]:
        out["completed"], out["t_complete"] = False, None
        if isinstance(out.get("summary"), Mapping):
            out["summary"] = dict(out["summary"], completed=False, t_complete=None)
    return out
