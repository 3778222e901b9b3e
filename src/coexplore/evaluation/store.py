"""The SQLite results store: a ``runs`` table and a ``samples`` table (issue 6).

``runs`` holds one row per finished run (``status`` ``ok`` or ``failed`` with its ``error``): the
run's key columns (world, strategy, robots, seed and the sweep's parameter overrides, unique
together), every summary field (see The run summary) as a column, all parameters of the run as JSON
(``params``), and the whole summary as JSON (``summary``, so metrics added later can read keys that
have no column). ``samples`` holds the 5 s series of each run.

Each run is written in its own transaction (the run row and all its samples, or nothing), and only
the sweep's parent process writes, so killing a sweep at any moment leaves no partial or duplicate
rows; rerunning skips the keys already present.

Issue 11 (schema 2): each run also records ``inputs``, a digest of the content of everything it
depends on (world file and image bytes, the resolved strategy spec, all parameters, the engine
version; see ``coexplore.evaluation.runner.inputs_digest``): a stored run whose inputs changed is
rerun and replaced, an unchanged one is skipped. ``run_sweeps`` records every sweep a run belongs to,
so two sweeps over the same runs both report them. Several processes may write one database at once:
every write is one ``BEGIN IMMEDIATE`` transaction that re-reads the key inside it, so a run finished
by two processes is stored once. A database that is not ours (tables but no coexplore ``meta``) or
of a newer schema is refused before anything is written to it.
"""
from __future__ import annotations

import json
import os
import sqlite3
from pathlib import Path
from typing import Any, Dict, Iterable, List, Mapping, Optional, Set, Tuple, Union

from coexplore.evaluation.records import SUMMARY_FIELDS
from coexplore.evaluation.sweep import RunSpec, _json_default, canonical_json

__all__ = ["ResultStore", "StoreError", "SCHEMA_VERSION", "BOUND_FIELDS", "bound_key_of_row"]

SCHEMA_VERSION = 2
STATUS_OK, STATUS_FAILED = "ok", "failed"

_SQL_TYPES = {"real": "REAL", "int": "INTEGER", "json": "TEXT"}
#: Columns holding JSON, decoded by :meth:`ResultStore.runs`.
_JSON_COLUMNS = ("params", "summary") + tuple(name for name, kind in SUMMARY_FIELDS
                                              if kind == "json")
#: A configuration's bracket (issue 14), stored per (world_ref, n_robots, seed, overrides).
BOUND_FIELDS = ("t_lb", "t_lb_90", "t_lb_95", "t_lb_99", "t_ref", "t_ref_90", "t_ref_95", "t_ref_99")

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
CREATE TABLE IF NOT EXISTS bounds (
    world_ref TEXT NOT NULL,
    n_robots INTEGER NOT NULL,
    seed INTEGER NOT NULL,
    overrides TEXT NOT NULL,
    {", ".join(f"{name} REAL" for name in BOUND_FIELDS)},
    data TEXT NOT NULL,
    computed_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
    PRIMARY KEY (world_ref, n_robots, seed, overrides)
);
"""
#: Schema 2 (issue 11): the inputs digest and the sweeps each run belongs to.
_SCHEMA_2 = """
CREATE TABLE IF NOT EXISTS run_sweeps (
    run_id INTEGER NOT NULL REFERENCES runs(id) ON DELETE CASCADE,
    sweep TEXT NOT NULL,
    PRIMARY KEY (run_id, sweep)
);
INSERT OR IGNORE INTO run_sweeps (run_id, sweep) SELECT id, sweep FROM runs;
"""


class StoreError(ValueError):
    """The database cannot be used as a results store (not ours, newer, unreadable); the message
    says why. Nothing has been written to it."""


def _check_ours(path: Path) -> bool:
    """Whether ``path`` holds a coexplore results database (``False``: a new, empty one). Opens it
    read-only; raises :class:`StoreError` for a foreign or newer database."""
    if not path.exists() or (path.is_file() and path.stat().st_size == 0):
        return False
    if not path.is_file():
        raise StoreError(f"{path}: not a usable results database: not a file")
    try:
        conn = sqlite3.connect(f"file:{path}?mode=ro", uri=True, timeout=60.0)
    except sqlite3.Error as exc:
        raise StoreError(f"{path}: not a usable results database: {exc}") from None
    try:
        tables = {r[0] for r in conn.execute(
            "SELECT name FROM sqlite_master WHERE type = 'table'")}
        if not tables:
            return False
        version = None
        if "meta" in tables:
            row = conn.execute("SELECT value FROM meta WHERE key = 'schema_version'").fetchone()
            version = row[0] if row else None
    except sqlite3.Error as exc:
        raise StoreError(f"{path}: not a usable results database: {exc}") from None
    finally:
        conn.close()
    if version is None or "runs" not in tables:
        listed = ", ".join(sorted(tables)[:5])
        raise StoreError(f"{path}: not a coexplore results database (it holds the tables "
                         f"{listed}); refusing to write to it")
    if not str(version).isdigit() or int(version) > SCHEMA_VERSION:
        raise StoreError(f"{path}: results database of schema {version}, newer than this "
                         f"coexplore's {SCHEMA_VERSION}; refusing to write to it")
    return True


Key = Tuple[str, str, int, int, str]
BoundKey = Tuple[str, int, int, str]


def _dumps(value: Any) -> Optional[str]:
    return None if value is None else json.dumps(value, default=_json_default)


class ResultStore:
    """Results database at ``path`` (created on first use). Usable as a context manager."""

    def __init__(self, path: Union[str, os.PathLike], timeout: float = 60.0,
                 readonly: bool = False):
        """``readonly``: open an existing store for reading only (reports): nothing is created,
        migrated or written. Raises :class:`StoreError` for a database that is not ours."""
        self.path = Path(path)
        self.readonly = readonly
        ours = _check_ours(self.path)
        if readonly:
            if not ours:
                raise StoreError(f"{self.path}: no results in this database")
            self.conn = sqlite3.connect(f"file:{self.path}?mode=ro", uri=True, timeout=timeout)
            self.conn.row_factory = sqlite3.Row
            self._version = int(self._meta("schema_version") or 1)
            return
        if self.path.parent and not self.path.parent.exists():
            self.path.parent.mkdir(parents=True, exist_ok=True)
        # isolation_level=None: transactions are explicit (BEGIN IMMEDIATE takes the write lock
        # before anything is read, so concurrent writers serialise instead of failing).
        self.conn = sqlite3.connect(str(self.path), timeout=timeout, isolation_level=None)
        self.conn.row_factory = sqlite3.Row
        self.conn.execute("PRAGMA foreign_keys = ON")
        with self._write():
            for statement in _SCHEMA.split(";"):
                if statement.strip():
                    self.conn.execute(statement)
            self.conn.execute("INSERT OR IGNORE INTO meta (key, value) VALUES (?, ?)",
                              ("schema_version", str(SCHEMA_VERSION)))
            columns = {r[1] for r in self.conn.execute("PRAGMA table_info(runs)")}
            if "inputs" not in columns:
                self.conn.execute("ALTER TABLE runs ADD COLUMN inputs TEXT")
            # A database written before a summary field got its column gains the column (NULL
            # in its old rows, whose whole summary JSON is still there): old databases stay
            # readable and resumable.
            for name, kind in SUMMARY_FIELDS:
                if name not in columns:
                    self.conn.execute(f"ALTER TABLE runs ADD COLUMN {name} {_SQL_TYPES[kind]}")
            for statement in _SCHEMA_2.split(";"):
                if statement.strip():
                    self.conn.execute(statement)
            self.conn.execute("UPDATE meta SET value = ? WHERE key = 'schema_version'",
                              (str(SCHEMA_VERSION),))
        self._version = SCHEMA_VERSION

    def _meta(self, key: str) -> Optional[str]:
        row = self.conn.execute("SELECT value FROM meta WHERE key = ?", (key,)).fetchone()
        return row[0] if row else None

    def _write(self):
        """A write transaction (``with store._write(): ...``) holding the database's write lock
        from its first statement on."""
        store = self

        class _Transaction:
            def __enter__(self):
                store.conn.execute("BEGIN IMMEDIATE")

            def __exit__(self, kind, *rest):
                if kind is None:
                    store.conn.execute("COMMIT")
                elif store.conn.in_transaction:   # SQLite may have rolled back itself (disk full)
                    store.conn.execute("ROLLBACK")
                return False
        return _Transaction()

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
        return {key: status for key, (status, _) in self.stored().items()}

    def stored(self) -> Dict[Key, Tuple[str, Optional[str]]]:
        """Key -> (status, inputs digest or None for runs stored before schema 2)."""
        inputs = "inputs" if self._version >= 2 else "NULL"
        rows = self.conn.execute(
            f"SELECT world_ref, strategy_spec, n_robots, seed, overrides, status, {inputs} "
            "FROM runs")
        return {(r[0], r[1], int(r[2]), int(r[3]), r[4]): (r[5], r[6]) for r in rows}

    @staticmethod
    def is_current(stored_inputs: Optional[str], digest: Optional[str]) -> bool:
        """A stored run is the sweep's run of now when it was computed from the same inputs
        (runs stored before schema 2 have none: they are rerun once). The one test of "already
        done" (``runner.pending_runs``, :meth:`set_sweep`)."""
        return stored_inputs is not None and stored_inputs == digest

    def set_sweep(self, sweep: str, current: Mapping[Key, Optional[str]]) -> int:
        """Make ``sweep``'s runs the stored runs of ``current`` (key -> inputs digest) whose
        inputs match: a run another sweep stored joins it, a run no longer in the sweep's file
        or stored with other inputs (rerun later) leaves it. Returns the number of members."""
        with self._write():
            members = set()
            for row in self.conn.execute(
                    "SELECT id, world_ref, strategy_spec, n_robots, seed, overrides, inputs "
                    "FROM runs"):
                key = (row[1], row[2], int(row[3]), int(row[4]), row[5])
                if key in current and self.is_current(row[6], current[key]):
                    members.add(int(row[0]))
            old = {int(r[0]) for r in self.conn.execute(
                "SELECT run_id FROM run_sweeps WHERE sweep = ?", (sweep,))}
            self.conn.executemany("DELETE FROM run_sweeps WHERE run_id = ? AND sweep = ?",
                                  [(i, sweep) for i in sorted(old - members)])
            self.conn.executemany("INSERT INTO run_sweeps (run_id, sweep) VALUES (?, ?)",
                                  [(i, sweep) for i in sorted(members - old)])
        return len(members)

    def record(self, run: RunSpec, summary: Optional[Mapping[str, Any]] = None,
               samples: Iterable[Mapping[str, Any]] = (), error: Optional[str] = None,
               run_wall_time: Optional[float] = None, host: Optional[str] = None,
               replace: bool = False, inputs: Optional[str] = None) -> int:
        """Write one run (and its samples) in one transaction; returns the run's row id.

        ``error`` marks the run failed; ``inputs`` is its inputs digest. With ``replace``, an
        existing row with the same key (an earlier failure being retried, or a run whose inputs
        changed) is deleted in the same transaction. Without it, a row with the same key is kept
        when another process stored it meanwhile with the same inputs and it is a success or this
        run failed too (the run is then only added to this sweep); otherwise it is replaced.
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
        columns.append("inputs")
        values.append(inputs)
        placeholders = ", ".join("?" for _ in columns)
        with self._write():   # one transaction: the run row and all its samples, or nothing
            # Re-read the key under the write lock: another process may have stored it since
            # this one decided to run it.
            other = self.conn.execute(
                "SELECT id, status, inputs FROM runs WHERE world_ref = ? AND strategy_spec = ? "
                "AND n_robots = ? AND seed = ? AND overrides = ?", run.key()).fetchone()
            if other is not None and not replace and other[2] == inputs \
                    and (other[1] == STATUS_OK or status == STATUS_FAILED):
                self.conn.execute("INSERT OR IGNORE INTO run_sweeps (run_id, sweep) VALUES (?, ?)",
                                  (other[0], run.sweep))
                return int(other[0])
            sweeps = {run.sweep}
            if other is not None:   # replaced: the new row keeps the old one's sweeps
                sweeps.update(r[0] for r in self.conn.execute(
                    "SELECT sweep FROM run_sweeps WHERE run_id = ?", (other[0],)))
                self.conn.execute("DELETE FROM runs WHERE id = ?", (other[0],))
            cursor = self.conn.execute(
                f"INSERT INTO runs ({', '.join(columns)}) VALUES ({placeholders})", values)
            run_id = int(cursor.lastrowid)
            self.conn.executemany("INSERT INTO run_sweeps (run_id, sweep) VALUES (?, ?)",
                                  [(run_id, name) for name in sorted(sweeps)])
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
            if self._version >= 2:
                conditions.append("id IN (SELECT run_id FROM run_sweeps WHERE sweep = ?)")
            else:
                conditions.append("sweep = ?")
            args.append(sweep)
        if conditions:
            query += " WHERE " + " AND ".join(conditions)
        rows = []
        for row in self.conn.execute(query + " ORDER BY id", args):
            record = dict(row)
            if sweep is not None:
                record["sweep"] = sweep   # the run may have been stored by another sweep first
            for key in _JSON_COLUMNS:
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
        table = "run_sweeps" if self._version >= 2 else "runs"
        return [r[0] for r in self.conn.execute(f"SELECT DISTINCT sweep FROM {table} ORDER BY sweep")]

    # -- bounds (issue 14) -----------------------------------------------------------------------
    def record_bounds(self, world_ref: str, n_robots: int, seed: int,
                      overrides: Mapping[str, Any], bounds: Mapping[str, Any]) -> None:
        """Store (or replace) a configuration's bounds (``coexplore bound`` output)."""
        values = [bounds.get(name) for name in BOUND_FIELDS]
        with self._write():
            self.conn.execute(
                f"INSERT OR REPLACE INTO bounds (world_ref, n_robots, seed, overrides, "
                f"{', '.join(BOUND_FIELDS)}, data) VALUES (?, ?, ?, ?, "
                f"{', '.join('?' for _ in BOUND_FIELDS)}, ?)",
                [world_ref, int(n_robots), int(seed), canonical_json(dict(overrides))]
                + [None if v is None else float(v) for v in values] + [_dumps(dict(bounds))])

    def bounds(self) -> Dict[BoundKey, Dict[str, Any]]:
        """(world_ref, n_robots, seed, canonical overrides) -> the stored bounds."""
        try:
            rows = self.conn.execute(
                "SELECT world_ref, n_robots, seed, overrides, data FROM bounds").fetchall()
        except sqlite3.OperationalError:   # a read-only store written before the bounds table
            return {}
        return {(r[0], int(r[1]), int(r[2]), r[3]): json.loads(r[4]) for r in rows}

    def keys(self) -> Set[Key]:
        """Keys of every stored run."""
        return set(self.existing())


def key_of_row(row: Mapping[str, Any]) -> Key:
    """The unique key of a decoded run row (as :meth:`RunSpec.key`)."""
    return (row["world_ref"], canonical_json(row["strategy_spec"]), int(row["n_robots"]),
            int(row["seed"]), canonical_json(row["overrides"]))


def bound_key_of_row(row: Mapping[str, Any]) -> BoundKey:
    """The key of a decoded run row's configuration in the ``bounds`` table."""
    return (row["world_ref"], int(row["n_robots"]), int(row["seed"]),
            canonical_json(row["overrides"]))
