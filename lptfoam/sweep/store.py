"""The results store: one SQLite file per sweep (standard library, WAL mode).

One row per case (``case_id`` is the primary key, so a case can only be counted once): its
parameters, status, diagnosis, metrics, wall time and folder. Every write is a short
``BEGIN IMMEDIATE`` transaction, so several processes (the orchestrator and the local tasks) may
write at once; SQLite serialises them and WAL lets readers go on meanwhile.

Status records (the ``status.json`` each task writes into its case folder) are merged with
:meth:`Store.apply`: a record of a newer attempt (later ``started``) replaces the row, a record
of the same attempt replaces it only if it is more recent (``updated``). So ingesting the
same status files again, in any order, from any process, gives the same store.

Slurm tasks on other nodes do not open the store (SQLite's WAL needs shared memory on one host,
which network file systems do not give): they write only their status files, and the
orchestrator or ``lptfoam sweep collect`` ingests them.
"""

from __future__ import annotations

import contextlib
import json
import sqlite3
import time
from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import Any

SCHEMA_VERSION = 1
STATUSES = ("pending", "queued", "running", "ok", "failed")
FINAL = ("ok", "failed")
JSON_COLUMNS = ("params", "diagnosis", "metrics", "metric_errors", "quantities")

_SCHEMA = """
CREATE TABLE IF NOT EXISTS meta (
    key   TEXT PRIMARY KEY,
    value TEXT NOT NULL
);
CREATE TABLE IF NOT EXISTS cases (
    case_id       TEXT PRIMARY KEY,
    idx           INTEGER,            -- position in the current design; NULL: no longer in it
    params        TEXT NOT NULL,      -- JSON {parameter: value}
    n_procs       INTEGER NOT NULL DEFAULT 1,
    status        TEXT NOT NULL DEFAULT 'pending'
                  CHECK (status IN ('pending', 'queued', 'running', 'ok', 'failed')),
    attempts      INTEGER NOT NULL DEFAULT 0,
    kind          TEXT,               -- diagnosis kind: success, divergence, fatal_error, ...
    message       TEXT,
    diagnosis     TEXT,               -- JSON
    metrics       TEXT,               -- JSON {metric: value}
    metric_errors TEXT,               -- JSON {metric: why it is missing}
    quantities    TEXT,               -- JSON {plan quantity: value}
    wall_time     REAL,
    solver_time   REAL,
    cpu_time      REAL,
    progress      REAL,
    case_path     TEXT NOT NULL,
    backend       TEXT,
    job_id        TEXT,
    host          TEXT,
    pid           INTEGER,
    started       REAL,
    finished      REAL,
    updated       REAL NOT NULL
);
CREATE INDEX IF NOT EXISTS cases_idx ON cases (idx);
CREATE TABLE IF NOT EXISTS jobs (
    job_id    TEXT PRIMARY KEY,
    submitted REAL NOT NULL,
    script    TEXT NOT NULL,
    cases     TEXT NOT NULL,         -- JSON [case_id of array task 0, 1, ...]
    n_procs   INTEGER NOT NULL,
    done      INTEGER NOT NULL DEFAULT 0
);
"""

_RECORD_COLUMNS = (
    "status",
    "kind",
    "message",
    "diagnosis",
    "metrics",
    "metric_errors",
    "quantities",
    "wall_time",
    "solver_time",
    "cpu_time",
    "progress",
    "backend",
    "job_id",
    "host",
    "pid",
    "started",
    "finished",
)


def _dumps(v: Any) -> str | None:
    return None if v is None else json.dumps(v, default=str, allow_nan=True)


class Store:
    """A sweep's results store (``results.sqlite``)."""

    def __init__(self, path: str | Path, *, timeout: float = 60.0):
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.conn = sqlite3.connect(self.path, timeout=timeout, isolation_level=None)
        self.conn.row_factory = sqlite3.Row
        self.conn.execute(f"PRAGMA busy_timeout = {int(timeout * 1000)}")
        mode = self.conn.execute("PRAGMA journal_mode = WAL").fetchone()[0]
        if str(mode).lower() != "wal":
            raise RuntimeError(f"{self.path}: cannot use WAL mode (got {mode})")
        self.conn.execute("PRAGMA synchronous = NORMAL")
        if (
            self.conn.execute("SELECT name FROM sqlite_master WHERE name = 'cases'").fetchone()
            is None
        ):
            self.conn.executescript(_SCHEMA)  # every statement is IF NOT EXISTS: races are harmless
        with self.tx() as c:
            c.execute("INSERT OR IGNORE INTO meta VALUES ('schema', ?)", (str(SCHEMA_VERSION),))

    def close(self) -> None:
        self.conn.close()

    def __enter__(self) -> Store:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    @contextlib.contextmanager
    def tx(self) -> Iterator[sqlite3.Connection]:
        """One write transaction (taken at once, so two writers never deadlock)."""
        for attempt in range(20):
            try:
                self.conn.execute("BEGIN IMMEDIATE")
                break
            except sqlite3.OperationalError as exc:  # busy beyond busy_timeout: try again
                if "locked" not in str(exc) and "busy" not in str(exc):
                    raise
                time.sleep(0.05 * (attempt + 1))
        else:
            raise sqlite3.OperationalError(f"{self.path}: database stayed locked")
        try:
            yield self.conn
        except BaseException:
            self.conn.execute("ROLLBACK")
            raise
        else:
            self.conn.execute("COMMIT")

    # ------------------------------------------------------------------ meta
    def get_meta(self, key: str, default: str | None = None) -> str | None:
        row = self.conn.execute("SELECT value FROM meta WHERE key = ?", (key,)).fetchone()
        return default if row is None else row[0]

    def set_meta(self, key: str, value: str) -> None:
        with self.tx() as c:
            c.execute("INSERT OR REPLACE INTO meta VALUES (?, ?)", (key, value))

    # ------------------------------------------------------------------ cases
    def sync_cases(self, cases: Iterable[Any], case_path: Any) -> None:
        """Make the rows match the design: add new cases, renumber, retire the others."""
        now = time.time()
        cases = list(cases)
        with self.tx() as c:
            c.execute("UPDATE cases SET idx = NULL")
            for cs in cases:
                c.execute(
                    "INSERT INTO cases (case_id, idx, params, n_procs, case_path, updated) "
                    "VALUES (?, ?, ?, ?, ?, ?) ON CONFLICT (case_id) DO UPDATE SET "
                    "idx = excluded.idx, params = excluded.params, n_procs = excluded.n_procs, "
                    "case_path = excluded.case_path",
                    (
                        cs.case_id,
                        cs.index,
                        _dumps(cs.params),
                        cs.n_procs,
                        str(case_path(cs.case_id)),
                        now,
                    ),
                )

    def apply(self, record: dict[str, Any]) -> bool:
        """Merge a task's status record; returns True if the row changed (see module doc)."""
        case_id = record["case_id"]
        started = float(record.get("started") or 0.0)
        updated = float(record.get("updated") or time.time())
        status = record.get("status")
        if status == "interrupted":
            status = "pending"
        if status not in STATUSES:
            raise ValueError(f"{case_id}: unknown status {status!r}")
        values = {k: record.get(k) for k in _RECORD_COLUMNS}
        values["status"] = status
        for k in JSON_COLUMNS:
            if k in values:
                values[k] = _dumps(values[k])
        with self.tx() as c:
            row = c.execute(
                "SELECT started, updated, attempts, idx FROM cases WHERE case_id = ?", (case_id,)
            ).fetchone()
            if row is None:
                c.execute(
                    "INSERT INTO cases (case_id, idx, params, n_procs, case_path, updated) "
                    "VALUES (?, ?, ?, ?, ?, ?)",
                    (
                        case_id,
                        record.get("index"),
                        _dumps(record.get("params") or {}),
                        int(record.get("n_procs") or 1),
                        str(record.get("case_path") or ""),
                        0.0,
                    ),
                )
                row = {"started": None, "updated": 0.0, "attempts": 0}
            old_started = row["started"] or 0.0
            new_attempt = started > old_started + 1e-6
            same_attempt = abs(started - old_started) <= 1e-6
            if not new_attempt and not (same_attempt and updated > (row["updated"] or 0.0)):
                return False
            attempts = row["attempts"] + (1 if new_attempt and started > 0 else 0)
            cols = ", ".join(f"{k} = ?" for k in values)
            c.execute(
                f"UPDATE cases SET {cols}, attempts = ?, updated = ? WHERE case_id = ?",
                (*values.values(), attempts, updated, case_id),
            )
            return True

    def set_progress(self, case_id: str, started: float, progress: float) -> None:
        with self.tx() as c:
            c.execute(
                "UPDATE cases SET progress = ? WHERE case_id = ? AND abs(started - ?) < 1e-6",
                (progress, case_id, started),
            )

    def mark(self, case_ids: Iterable[str], status: str, **fields: Any) -> None:
        """Orchestrator-side change of status (queued, pending, a failure Slurm reported)."""
        if status not in STATUSES:
            raise ValueError(status)
        sets = {"status": status, **fields}
        for k in JSON_COLUMNS:
            if k in sets:
                sets[k] = _dumps(sets[k])
        cols = ", ".join(f"{k} = ?" for k in sets)
        now = time.time()
        with self.tx() as c:
            for cid in case_ids:
                c.execute(
                    f"UPDATE cases SET {cols}, updated = ? WHERE case_id = ?",
                    (*sets.values(), now, cid),
                )

    def rows(self, *, all_cases: bool = False) -> list[dict[str, Any]]:
        """Rows of the current design (by index), or every row ever stored."""
        where = "" if all_cases else "WHERE idx IS NOT NULL"
        cur = self.conn.execute(f"SELECT * FROM cases {where} ORDER BY idx, case_id")
        return [self._decode(r) for r in cur.fetchall()]

    def row(self, case_id: str) -> dict[str, Any] | None:
        r = self.conn.execute("SELECT * FROM cases WHERE case_id = ?", (case_id,)).fetchone()
        return None if r is None else self._decode(r)

    @staticmethod
    def _decode(r: sqlite3.Row) -> dict[str, Any]:
        d = dict(r)
        for k in JSON_COLUMNS:
            if d.get(k) is not None:
                d[k] = json.loads(d[k])
        return d

    def counts(self) -> dict[str, int]:
        out = dict.fromkeys(STATUSES, 0)
        q = "SELECT status, count(*) FROM cases WHERE idx IS NOT NULL GROUP BY status"
        for status, n in self.conn.execute(q):
            out[status] = n
        return out

    # ------------------------------------------------------------------ Slurm jobs
    def add_job(self, job_id: str, script: str, case_ids: list[str], n_procs: int) -> None:
        with self.tx() as c:
            c.execute(
                "INSERT OR REPLACE INTO jobs VALUES (?, ?, ?, ?, ?, 0)",
                (job_id, time.time(), script, json.dumps(case_ids), n_procs),
            )

    def jobs(self, *, active_only: bool = True) -> list[dict[str, Any]]:
        where = "WHERE done = 0" if active_only else ""
        cur = self.conn.execute(f"SELECT * FROM jobs {where} ORDER BY submitted")
        out = []
        for r in cur.fetchall():
            d = dict(r)
            d["cases"] = json.loads(d["cases"])
            out.append(d)
        return out

    def job_done(self, job_id: str) -> None:
        with self.tx() as c:
            c.execute("UPDATE jobs SET done = 1 WHERE job_id = ?", (job_id,))

    def integrity(self) -> str:
        return str(self.conn.execute("PRAGMA integrity_check").fetchone()[0])
