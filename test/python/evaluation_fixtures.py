"""Shared helpers of the test_evaluation_*.py tests (not a test module)."""
from pathlib import Path
from typing import Any, Dict
from unittest import mock

import yaml

from coexplore.evaluation.synthetic import synthetic_run

TINY_SWEEP: Dict[str, Any] = {
    "name": "tiny",
    "worlds": ["maze", "open"],
    "strategies": ["nextfrontier", "coexplore"],
    "robots": [2, 3],
    "seeds": 2,
    "params": {"max_time": 240},
}


def write_sweep(directory: Path, data: Dict[str, Any], name: str = "sweep.yaml") -> Path:
    """Write ``data`` as a sweep YAML file into ``directory``."""
    path = Path(directory) / name
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def expected_runs(sweep) -> Dict[tuple, tuple]:
    """Run key -> (summary, series) computed directly with the synthetic engine (the reference;
    its ``sleep`` parameter only slows it down, so it is skipped here)."""
    with mock.patch("coexplore.evaluation.synthetic.time.sleep"):
        return {run.key(): synthetic_run(run) for run in sweep.runs()}
