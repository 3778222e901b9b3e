"""v1's results stay reproducible: a sample of the paper-protocol runs stored in
docs/results/runs.csv (engine 5e553cb, the ``ideal`` world of ghosts) is rerun with
``SimParams.V1_BEHAVIOUR`` and must give the stored numbers exactly. Every behaviour change
that would alter them must come with a parameter whose v1 value is added to V1_BEHAVIOUR."""
import csv
from pathlib import Path

import pytest

from coexplore.sim import Episode
from coexplore.sim.params import V1_BEHAVIOUR, parse_param_overrides

REPO = Path(__file__).resolve().parents[2]
RUNS_CSV = REPO / "docs" / "results" / "runs.csv"
#: Run ids: per world, short runs of different strategies and team sizes (a few seconds in all).
SAMPLE_IDS = ("18", "787", "710", "1000", "646", "1314")
FLOAT_KEYS = ("t_90", "t_95", "t_99", "t_complete", "final_coverage", "distance_total", "sim_time")


def _stored_runs():
    with RUNS_CSV.open() as handle:
        rows = {row["id"]: row for row in csv.DictReader(handle)}
    return [rows[i] for i in SAMPLE_IDS]


def _number(text):
    return None if text == "" else float(text)


@pytest.mark.parametrize("row", _stored_runs(), ids=lambda r: f"{r['world']}-{r['strategy']}-"
                         f"{r['n_robots']}-s{r['seed']}")
def test_stored_v1_run_reproduces_exactly(row):
    overrides = parse_param_overrides(row["overrides"].split(";"))
    params = {**overrides, **V1_BEHAVIOUR}
    summary = Episode(row["world"], row["strategy"], int(row["n_robots"]), int(row["seed"]),
                      **params).run().summary()
    assert summary["completed"] == bool(int(row["completed"]))
    for key in FLOAT_KEYS:
        expected = _number(row[key])
        if expected is None:
            assert summary[key] is None, key
        else:
            assert summary[key] == pytest.approx(expected, rel=1e-12, abs=1e-9), key
