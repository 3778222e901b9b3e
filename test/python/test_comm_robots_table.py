"""tools/comm_robots_table.py: the team-size table of docs/results/comm/robots.md, on a small
store made here: a never-reached time counts as max_time and marks the mean as a lower bound,
ratios are per instance against the same instance at comm_range inf."""
import importlib.util
import json
import sqlite3
from pathlib import Path

import pytest

TOOL = Path(__file__).resolve().parents[2] / "tools" / "comm_robots_table.py"
spec = importlib.util.spec_from_file_location("comm_robots_table", TOOL)
comm_robots_table = importlib.util.module_from_spec(spec)
spec.loader.exec_module(comm_robots_table)


def store(path, rows):
    db = sqlite3.connect(path)
    db.execute("create table runs (world, strategy, n_robots, t_99, t_base_99, params, status)")
    for world, strategy, n, t99, tb99, params in rows:
        db.execute("insert into runs values (?, ?, ?, ?, ?, ?, 'ok')",
                   (world, strategy, n, t99, tb99, json.dumps({"max_time": 1000, **params})))
    db.commit()


def test_never_reached_is_max_time_and_ratios_are_per_instance(tmp_path):
    five = {"comm_range": 5, "coordination": "decentralised", "comm_return": False}
    store(tmp_path / "s.sqlite", [
        ("office", "nearest", 2, 100.0, 100.0, {"comm_range": None}),
        ("maze", "nearest", 2, 200.0, 200.0, {"comm_range": None}),
        ("office", "nearest", 2, 150.0, None, five),     # the base never knows 99 %
        ("maze", "nearest", 2, 200.0, 400.0, five)])
    text = comm_robots_table.table(str(tmp_path / "s.sqlite"))
    row = next(line for line in text.splitlines() if "5 m, decentralised |" in line)
    cells = [c.strip() for c in row.strip("|").split("|")]
    assert cells[:4] == ["2", "5 m, decentralised", "2", "2/2"]
    assert cells[4] == "175 s, 1.25×"                    # (150/100 + 200/200) / 2
    assert cells[5] == "1/2"
    assert cells[6] == "≥ 700 s, ≥ 6.00×"                # (1000/100 + 400/200) / 2


def test_an_empty_store_is_an_error(tmp_path):
    store(tmp_path / "e.sqlite", [])
    with pytest.raises(ValueError, match="no finished runs"):
        comm_robots_table.table(str(tmp_path / "e.sqlite"))
