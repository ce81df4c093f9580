"""The order queue, persisted in SQLite (``orders.sqlite3`` in the data folder).

Every statement takes its values as bound parameters; no text of a request is ever
formatted into SQL. Two processes open the file: the web process (one connection shared
by its handlers' thread pool under one lock) and the worker child (its own connection).
Every write is one ``BEGIN IMMEDIATE`` transaction that reads the clock only once it holds
SQLite's write lock, so the ``created`` and ``started`` times follow the order in which
the writes happened: an order created before another was started was visible to it.

Order states: ``waiting`` -> ``running`` -> ``served`` | ``failed`` (with a cause);
``waiting`` -> ``cancelled`` (DELETE); ``running`` -> ``interrupted`` when the server
stopped or died while the order ran. ``interrupted`` orders are re-queued: they are
served again, in priority order, like ``waiting`` ones (a restarted server rebuilds the
simulated world from the scene file).
"""

from __future__ import annotations

import json
import sqlite3
import threading
import time
from contextlib import contextmanager
from pathlib import Path
from typing import Any

QUEUED = ("waiting", "interrupted")  # served at their turn
FINAL = ("served", "failed", "cancelled")
BUSY_TIMEOUT_S = 30.0  # how long a write waits for the other process's write to end

_SCHEMA = """
CREATE TABLE IF NOT EXISTS orders (
    id INTEGER PRIMARY KEY AUTOINCREMENT,
    kind TEXT NOT NULL CHECK (kind IN ('class', 'instance')),
    target TEXT NOT NULL,
    priority INTEGER NOT NULL,
    status TEXT NOT NULL,
    cause TEXT NOT NULL DEFAULT '',
    item TEXT NOT NULL DEFAULT '',
    goal TEXT NOT NULL DEFAULT '',
    attempts INTEGER NOT NULL DEFAULT 0,
    created REAL NOT NULL,
    started REAL,
    finished REAL
);
CREATE INDEX IF NOT EXISTS orders_queue ON orders (status, priority DESC, id);
"""
_COLUMNS = ("id", "kind", "target", "priority", "status", "cause", "item", "goal", "attempts", "created",
            "started", "finished")
_SELECT = f"SELECT {', '.join(_COLUMNS)} FROM orders"


class OrderStore:
    """Orders in a SQLite file; ``recover()`` once at start re-queues interrupted ones."""

    def __init__(self, path: str | Path):
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._lock = threading.Lock()
        self._db = sqlite3.connect(str(self.path), check_same_thread=False, isolation_level=None,
                                   timeout=BUSY_TIMEOUT_S)
        self._db.execute("PRAGMA journal_mode=WAL")
        self._db.execute("PRAGMA synchronous=FULL")  # an accepted order survives a kill
        self._db.executescript(_SCHEMA)
        self._writes = 0  # this connection's commits; PRAGMA data_version counts the other process's
        self._encoded: tuple[tuple[int, int], bytes] | None = None  # (versions, JSON of _all())

    def close(self) -> None:
        with self._lock:
            self._db.close()

    @contextmanager
    def _write(self):
        """One write transaction, holding SQLite's write lock from its start (and this
        process's lock); yields the time read under it."""
        with self._lock:
            self._db.execute("BEGIN IMMEDIATE")
            try:
                yield time.time()
            except BaseException:
                self._db.execute("ROLLBACK")
                raise
            self._db.execute("COMMIT")
            self._writes += 1

    def recover(self) -> list[int]:
        """Orders a dead server left ``running``: marked ``interrupted`` (re-queued). Returns their ids."""
        with self._write():
            ids = [row[0] for row in self._db.execute("SELECT id FROM orders WHERE status = ?", ("running",))]
            self._db.execute("UPDATE orders SET status = ?, cause = ? WHERE status = ?",
                             ("interrupted", "the server stopped while this order ran; re-queued", "running"))
        return ids

    def add(self, kind: str, target: str, priority: int) -> dict[str, Any]:
        """A new waiting order; returns its row."""
        with self._write() as now:
            cursor = self._db.execute(
                "INSERT INTO orders (kind, target, priority, status, created) VALUES (?, ?, ?, ?, ?)",
                (kind, target, priority, "waiting", now))
            return self._get(cursor.lastrowid)

    def get(self, order_id: int) -> dict[str, Any] | None:
        with self._lock:
            return self._get(order_id)

    def _get(self, order_id: int) -> dict[str, Any] | None:
        row = self._db.execute(f"{_SELECT} WHERE id = ?", (order_id,)).fetchone()
        return _as_dict(row) if row else None

    def _all(self) -> list[dict[str, Any]]:
        """Every order, highest priority first, then by arrival (the order they are served in)."""
        return [_as_dict(row) for row in self._db.execute(f"{_SELECT} ORDER BY priority DESC, id")]

    def all_json(self) -> bytes:
        """Every order (``_all``) as JSON, encoded again only when an order changed (here or in
        the worker's process: SQLite's data_version tells)."""
        with self._lock:
            versions = (self._db.execute("PRAGMA data_version").fetchone()[0], self._writes)
            if self._encoded is None or self._encoded[0] != versions:
                self._encoded = (versions, json.dumps(self._all(), separators=(",", ":")).encode())
            return self._encoded[1]

    def cancel(self, order_id: int) -> tuple[bool, dict[str, Any] | None]:
        """Cancel a queued order: (True, row) if it was; (False, row or None) if it is not queued."""
        with self._write() as now:
            cursor = self._db.execute(
                "UPDATE orders SET status = ?, finished = ? WHERE id = ? AND status IN (?, ?)",
                ("cancelled", now, order_id, *QUEUED))
            return cursor.rowcount == 1, self._get(order_id)

    def claim_next(self, above: int | None = None) -> dict[str, Any] | None:
        """The next queued order (priority, then arrival), marked ``running``; None if none.
        With ``above``, only an order of a strictly higher priority (one that preempts).

        One write transaction picks and marks it, so a DELETE cannot cancel it half-way and
        an order stored meanwhile (by the web process) is either seen or created later."""
        with self._write() as now:
            floor = -1 if above is None else above
            row = self._db.execute(
                f"{_SELECT} WHERE status IN (?, ?) AND priority > ? ORDER BY priority DESC, id LIMIT 1",
                (*QUEUED, floor)).fetchone()
            if row is None:
                return None
            cursor = self._db.execute(
                "UPDATE orders SET status = ?, started = ?, attempts = attempts + 1 WHERE id = ? AND status IN (?, ?)",
                ("running", now, row[0], *QUEUED))
            return self._get(row[0]) if cursor.rowcount == 1 else None

    def note_goal(self, order_id: int, goal: str, item: str) -> None:
        with self._write():
            self._db.execute("UPDATE orders SET goal = ?, item = ? WHERE id = ?", (goal, item, order_id))

    def note_cause(self, order_id: int, cause: str) -> None:
        """What happens to a running order (e.g. preempted by another), shown in its row."""
        with self._write():
            self._db.execute("UPDATE orders SET cause = ? WHERE id = ? AND status = ?", (cause, order_id, "running"))

    def finish(self, order_id: int, status: str, cause: str = "") -> None:
        """A running order ends: ``served``, ``failed`` (with its cause) or ``interrupted``."""
        with self._write() as now:
            self._db.execute("UPDATE orders SET status = ?, cause = ?, finished = ? WHERE id = ? AND status = ?",
                             (status, cause, None if status == "interrupted" else now, order_id, "running"))


def _as_dict(row: tuple) -> dict[str, Any]:
    return dict(zip(_COLUMNS, row))
