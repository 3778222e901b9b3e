"""The SQLite results store: a ``runs`` table and a ``samples`` table (issue 6).

``runs`` holds one row per finished run (``status`` ``ok`` or ``failed`` with its ``error``): the
run's key columns (world, strategy, robots, seed and the sweep's parameter overrides, unique
together), every DESIGN §8 summary field as a column, all parameters of the run as JSON
(``params``), and the whole summary as JSON (``summary``, so metrics added later can read keys that
have no column). ``samples`` holds the 5 s series of each run.

Each run is written in its own transaction (the run row and all its samples, or nothing), and only
the sweep's parent process writes, so killing a sweep at any moment leaves no partial or duplicate
rows; rerunning skips the keys already present.
"""
from __future__ import annotations

import json
import os
import sqlite3
from pathlib import Path
from typing import Any, Dict, Iterable, List, Mapping, Optional, Set, Tuple, Union

from coexplore.evaluation.records import SUMMARY_FIELDS
from coexplore.evaluation.sweep import RunSpec, _json_default, canonical_json

__all__ = ["ResultStore", "SCHEMA_VERSION"]

SCHEMA_VERSION = 1
STATUS_OK, STATUS_FAILED = "ok", "failed"

_SQL_TYPES = {"real": "REAL", "int": "INTEGER", "json": "TEXT"}

_SCHEMA = f"""
CREATE TABLE IF NOT EXISTS runs (
    id INTEGER PRIMARY KEY,
    world TEXT NOT NULL,
    world_ref TEXT NOT NULL,
    strategy TEXT NOT NULL,
    strategy_spec TEXT NOT NULL,
    n_robots INTEGER NOT NULL,
    seed INTEGER NOT NULL,
    overrides TEXT NOT NULL,
    sweep TEXT NOT NULL DEFAULT '',
    status TEXT NOT NULL CHECK (status IN ('{STATUS_OK}', '{STATUS_FAILED}')),
    error TEXT,
    {", ".join(f"{name} {_SQL_TYPES[kind]}" for name, kind in SUMMARY_FIELDS)},
    params TEXT,
    summary TEXT,
    run_wall_time REAL,
    host TEXT,
    finished_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
    UNIQUE (world_ref, strategy_spec, n_robots, seed, overrides)
);
CREATE TABLE IF NOT EXISTS samples (
    run_id INTEGER NOT NULL REFERENCES runs(id) ON DELETE CASCADE,
    idx INTEGER NOT NULL,
    t REAL NOT NULL,
    coverage REAL,
    n_frontiers INTEGER,
    distance_total REAL,
    distance_per_robot TEXT,
    extra TEXT,
    PRIMARY KEY (run_id, idx)
);
CREATE INDEX IF NOT EXISTS runs_group ON runs (world, strategy, n_robots);
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT);
"""

Key = Tuple[str, str, int, int, str]


def _dumps(value: Any) -> Optional[str]:
    return None if value is None else json.dumps(value, default=_json_default)


class ResultStore:
    """Results database at ``path`` (created on first use). Usable as a context manager."""

    def __init__(self, path: Union[str, os.PathLike], timeout: float = 60.0):
        self.path = Path(path)
        if self.path.parent and not self.path.parent.exists():
            self.path.parent.mkdir(parents=True, exist_ok=True)
        self.conn = sqlite3.connect(str(self.path), timeout=timeout)
        self.conn.row_factory = sqlite3.Row
        self.conn.execute("PRAGMA foreign_keys = ON")
        with self.conn:
            self.conn.executescript(_SCHEMA)
            self.conn.execute("INSERT OR IGNORE INTO meta (key, value) VALUES (?, ?)",
                              ("schema_version", str(SCHEMA_VERSION)))

    # -- context manager -------------------------------------------------------------------------
    def close(self) -> None:
        """Close the connection."""
        self.conn.close()

    def __enter__(self) -> "ResultStore":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    # -- writing ---------------------------------------------------------------------------------
    def existing(self) -> Dict[Key, str]:
        """Key -> status of every run in the store."""
        rows = self.conn.execute(
            "SELECT world_ref, strategy_spec, n_robots, seed, overrides, status FROM runs")
        return {(r[0], r[1], int(r[2]), int(r[3]), r[4]): r[5] for r in rows}

    def record(self, run: RunSpec, summary: Optional[Mapping[str, Any]] = None,
               samples: Iterable[Mapping[str, Any]] = (), error: Optional[str] = None,
               run_wall_time: Optional[float] = None, host: Optional[str] = None,
               replace: bool = False) -> int:
        """Write one run (and its samples) in one transaction; returns the run's row id.

        ``error`` marks the run failed. With ``replace``, an existing row with the same key (e.g.
        an earlier failure being retried) is deleted in the same transaction; otherwise a
        duplicate key raises ``sqlite3.IntegrityError``.
        """
        summary = dict(summary or {})
        status = STATUS_FAILED if error is not None else STATUS_OK
        world_ref, spec_json, n_robots, seed, overrides = run.key()
        columns = ["world", "world_ref", "strategy", "strategy_spec", "n_robots", "seed",
                   "overrides", "sweep", "status", "error", "params", "summary",
                   "run_wall_time", "host"]
        values: List[Any] = [run.world, world_ref, run.strategy, spec_json, n_robots, seed,
                             overrides, run.sweep, status, error,
                             _dumps(summary.get("params")) if summary else None,
                             _dumps(summary) if summary else None, run_wall_time, host]
        for name, kind in SUMMARY_FIELDS:
            value = summary.get(name)
            if kind == "json":
                value = _dumps(value)
            elif kind == "int" and value is not None:
                value = int(bool(value)) if isinstance(value, bool) else int(value)
            elif value is not None:
                value = float(value)
            columns.append(name)
            values.append(value)
        placeholders = ", ".join("?" for _ in columns)
        with self.conn:   # one transaction: the run row and all its samples, or nothing
            if replace:
                self.conn.execute(
                    "DELETE FROM runs WHERE world_ref = ? AND strategy_spec = ? AND "
                    "n_robots = ? AND seed = ? AND overrides = ?", run.key())
            cursor = self.conn.execute(
                f"INSERT INTO runs ({', '.join(columns)}) VALUES ({placeholders})", values)
            run_id = int(cursor.lastrowid)
            self.conn.executemany(
                "INSERT INTO samples (run_id, idx, t, coverage, n_frontiers, distance_total, "
                "distance_per_robot, extra) VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
                [(run_id, i, s["t"], s.get("coverage"), s.get("n_frontiers"),
                  s.get("distance_total"), _dumps(s.get("distance_per_robot")),
                  _dumps(s.get("extra")) if s.get("extra") else None)
                 for i, s in enumerate(samples)])
        return run_id

    # -- reading ---------------------------------------------------------------------------------
    def runs(self, status: Optional[str] = STATUS_OK, sweep: Optional[str] = None
             ) -> List[Dict[str, Any]]:
        """Run rows as dicts (JSON columns decoded), ordered by id. ``status=None``: all."""
        query, args = "SELECT * FROM runs", []
        conditions = []
        if status is not None:
            conditions.append("status = ?")
            args.append(status)
        if sweep is not None:
            conditions.append("sweep = ?")
            args.append(sweep)
        if conditions:
            query += " WHERE " + " AND ".join(conditions)
        rows = []
        for row in self.conn.execute(query + " ORDER BY id", args):
            record = dict(row)
            for key in ("params", "summary", "distance_per_robot"):
                if record.get(key) is not None:
                    record[key] = json.loads(record[key])
            record["strategy_spec"] = json.loads(record["strategy_spec"])
            record["overrides"] = json.loads(record["overrides"])
            rows.append(record)
        return rows

    def samples(self, run_ids: Optional[Iterable[int]] = None) -> Dict[int, List[Dict[str, Any]]]:
        """run id -> its samples (ordered by time), for the given runs or all."""
        query = "SELECT * FROM samples"
        args: List[Any] = []
        if run_ids is not None:
            ids = sorted(set(int(i) for i in run_ids))
            if not ids:
                return {}
            query += f" WHERE run_id IN ({', '.join('?' for _ in ids)})"
            args = ids
        out: Dict[int, List[Dict[str, Any]]] = {}
        for row in self.conn.execute(query + " ORDER BY run_id, idx", args):
            record = dict(row)
            for key in ("distance_per_robot", "extra"):
                if record.get(key) is not None:
                    record[key] = json.loads(record[key])
            out.setdefault(int(record["run_id"]), []).append(record)
        return out

    def count(self, status: Optional[str] = None) -> int:
        """Number of runs (with that status)."""
        if status is None:
            return int(self.conn.execute("SELECT COUNT(*) FROM runs").fetchone()[0])
        return int(self.conn.execute("SELECT COUNT(*) FROM runs WHERE status = ?",
                                     (status,)).fetchone()[0])

    def sweeps(self) -> List[str]:
        """Names of the sweeps stored."""
        return [r[0] for r in self.conn.execute("SELECT DISTINCT sweep FROM runs ORDER BY sweep")]

    def keys(self) -> Set[Key]:
        """Keys of every stored run."""
        return set(self.existing())


def key_of_row(row: Mapping[str, Any]) -> Key:
    """The unique key of a decoded run row (as :meth:`RunSpec.key`)."""
    return (row["world_ref"], canonical_json(row["strategy_spec"]), int(row["n_robots"]),
            int(row["seed"]), canonical_json(row["overrides"]))
