"""bench/real_stack.py's bookkeeping without running anything (issue 21): a run's folder names its
stack when it is not the default one, the timing rule sets aside a run that did not keep up with
the clock, the table takes the false done from the recorder's summary, and --until is a time of
day (past midnight too)."""
import calendar
import importlib.util
import json
import sys
from pathlib import Path
from types import SimpleNamespace

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _load_bench():
    spec = importlib.util.spec_from_file_location("real_stack_bench", ROOT / "bench" / "real_stack.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


bench = _load_bench()


def test_a_run_on_another_stack_never_shares_the_default_runs_folder():
    default = SimpleNamespace(slam="gmapping", map_merge="multirobot_map_merge")
    toolbox = SimpleNamespace(slam="slam_toolbox", map_merge="coexplore")
    merge = SimpleNamespace(slam="gmapping", map_merge="coexplore")
    names = {bench.run_name("office", 2, "coexplore", 0, a) for a in (default, toolbox, merge)}
    assert names == {"office_coexplore_2robots_seed0",
                     "office_coexplore_2robots_seed0_slam_toolbox_merge_coexplore",
                     "office_coexplore_2robots_seed0_merge_coexplore"}


def test_the_timing_rule_rejects_a_slow_or_starved_run():
    rec = {"robots": 2, "wall_time": 400.0, "missed_control_loops": 100}
    assert bench.timing_fault(rec, {"sim_time": 390.0}, 0.92, 0.05) is None
    assert "sim/wall 0.88" in bench.timing_fault(rec, {"sim_time": 352.0}, 0.92, 0.05)
    # 2 robots x 390 s x 10 Hz = 7800 loops: 5 % is 390
    starved = dict(rec, missed_control_loops=391)
    assert "391 missed control loops" in bench.timing_fault(starved, {"sim_time": 390.0}, 0.92, 0.05)
    assert bench.timing_fault(rec, {}, 0.92, 0.05) is None      # no summary: not a timing fault
    # at half real time the rule asks for 0.92 of 0.5: 0.49 keeps up, 0.44 does not
    half = dict(rec, missed_control_loops=0)
    assert bench.timing_fault(half, {"sim_time": 196.0}, 0.92, 0.05, realtime_factor=0.5) is None
    assert "sim/wall 0.44" in bench.timing_fault(half, {"sim_time": 176.0}, 0.92, 0.05,
                                                 realtime_factor=0.5)
    # and at 2x real time a run at 1.5 falls behind although it beats real time
    assert "sim/wall 1.50" in bench.timing_fault(half, {"sim_time": 600.0}, 0.92, 0.05,
                                                 realtime_factor=2.0)


def _run(tmp_path: Path, name: str, summary: dict, **rec) -> None:
    d = tmp_path / name
    d.mkdir()
    (d / "run.json").write_text(json.dumps({"world": "office", "robots": 2, "explorer": "coexplore",
                                            "seed": 0, "wall_time": 300.0, **rec}))
    (d / "summary.json").write_text(json.dumps(summary))


def test_the_table_takes_the_false_done_from_the_recorders_summary(tmp_path):
    base = {"outcome": "completed", "completed": True, "final_coverage": 0.85, "achievable_coverage": 1.0,
            "sim_time": 290.0, "t_90": 200.0, "t_95": None}
    # the recorder judged this run with its own share (0.8): not a false done at 0.85
    _run(tmp_path, "a", dict(base, false_done=False, false_done_share=0.8), seed=0)
    # a summary from before the recorder had the field: the evaluation's rule at its 0.9
    _run(tmp_path, "b", base, seed=1)
    _run(tmp_path, "c", dict(base, final_coverage=0.99, false_done=True), seed=2,
         slam="slam_toolbox", map_merge="coexplore")
    text = bench.table(tmp_path)
    default, toolbox = text.split("### slam_toolbox + map_merge_node")
    assert default.startswith("### gmapping + multirobot_map_merge")
    runs = [line for line in default.splitlines() if line.startswith("| office | 2 | coexplore | ")]
    assert [line.split(" | ")[8] for line in runs[:2]] == ["no", "**yes**"]
    assert "| office | 2 | coexplore | 2 | 0 1 | 200 | 0/2 reached | completed 2 | 1 |" in default
    assert "| office | 2 | coexplore | 2 | completed" not in toolbox
    assert "| office | 2 | coexplore | 1 | 2 | " in toolbox and "**yes**" in toolbox


def test_until_is_the_next_such_time_of_day_even_past_midnight():
    at = calendar.timegm((2026, 12, 22, 23, 56, 0))
    assert bench.until_deadline("00:30", at) == calendar.timegm((2026, 12, 23, 0, 30, 0))
    assert bench.until_deadline("23:59", at) == calendar.timegm((2026, 12, 22, 23, 59, 0))
    assert bench.until_deadline("23:56", at) == calendar.timegm((2026, 12, 23, 23, 56, 0))
    for bad in ("24:00", "7", "ab:cd", " -0:30", "12:5"):
        with pytest.raises(SystemExit, match="--until must be a UTC time HH:MM"):
            bench.until_deadline(bad, at)
