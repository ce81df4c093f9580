"""The order queue, persisted in SQLite (``orders.sqlite3`` in the data folder).

Every statement takes its values as bound parameters; no text of a request is ever
formatted into SQL. One connection is shared by the web handlers (a thread pool) and the
worker thread under one lock: SQLite serialises writes anyway, and the statements are
short (no handler waits on planning).

Order states: ``waiting`` -> ``running`` -> ``served`` | ``failed`` (with a cause);
``waiting`` -> ``cancelled`` (DELETE); ``running`` -> ``interrupted`` when the server
stopped or died while the order ran. ``interrupted`` orders are re-queued: they are
served again, in priority order, like ``waiting`` ones (a restarted server rebuilds the
simulated world from the scene file).
"""

from __future__ import annotations

import sqlite3
import threading
import time
from pathlib import Path
from typing import Any

QUEUED = ("waiting", "interrupted")  # served at their turn
FINAL = ("served", "failed", "cancelled")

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
        self._db = sqlite3.connect(str(self.path), check_same_thread=False, isolation_level=None)
        self._db.execute("PRAGMA journal_mode=WAL")
        self._db.execute("PRAGMA synchronous=FULL")  # an accepted order survives a kill
        self._db.executescript(_SCHEMA)

    def close(self) -> None:
        with self._lock:
            self._db.close()

    def recover(self) -> list[int]:
        """Orders a dead server left ``running``: marked ``interrupted`` (re-queued). Returns their ids."""
        with self._lock:
            ids = [row[0] for row in self._db.execute("SELECT id FROM orders WHERE status = ?", ("running",))]
            self._db.execute("UPDATE orders SET status = ?, cause = ? WHERE status = ?",
                             ("interrupted", "the server stopped while this order ran; re-queued", "running"))
        return ids

    def add(self, kind: str, target: str, priority: int) -> dict[str, Any]:
        """A new waiting order; returns its row."""
        with self._lock:
            cursor = self._db.execute(
                "INSERT INTO orders (kind, target, priority, status, created) VALUES (?, ?, ?, ?, ?)",
                (kind, target, priority, "waiting", time.time()))
            return self._get(cursor.lastrowid)

    def get(self, order_id: int) -> dict[str, Any] | None:
        with self._lock:
            return self._get(order_id)

    def _get(self, order_id: int) -> dict[str, Any] | None:
        row = self._db.execute(f"{_SELECT} WHERE id = ?", (order_id,)).fetchone()
        return _as_dict(row) if row else None

    def all(self) -> list[dict[str, Any]]:
        """Every order, highest priority first, then by arrival (the order they are served in)."""
        with self._lock:
            return [_as_dict(row) for row in self._db.execute(f"{_SELECT} ORDER BY priority DESC, id")]

    def cancel(self, order_id: int) -> tuple[bool, dict[str, Any] | None]:
        """Cancel a queued order: (True, row) if it was; (False, row or None) if it is not queued."""
        with self._lock:
            cursor = self._db.execute(
                "UPDATE orders SET status = ?, finished = ? WHERE id = ? AND status IN (?, ?)",
                ("cancelled", time.time(), order_id, *QUEUED))
            return cursor.rowcount == 1, self._get(order_id)

    def claim_next(self) -> dict[str, Any] | None:
        """The next queued order (priority, then arrival), marked ``running``; None if none.

        One statement picks and marks it, so a DELETE cannot cancel it half-way."""
        with self._lock:
            row = self._db.execute(
                f"{_SELECT} WHERE status IN (?, ?) ORDER BY priority DESC, id LIMIT 1", QUEUED).fetchone()
            if row is None:
                return None
            cursor = self._db.execute(
                "UPDATE orders SET status = ?, started = ?, attempts = attempts + 1 WHERE id = ? AND status IN (?, ?)",
                ("running", time.time(), row[0], *QUEUED))
            return self._get(row[0]) if cursor.rowcount == 1 else None

    def note_goal(self, order_id: int, goal: str, item: str) -> None:
        with self._lock:
            self._db.execute("UPDATE orders SET goal = ?, item = ? WHERE id = ?", (goal, item, order_id))

    def finish(self, order_id: int, status: str, cause: str = "") -> None:
        """A running order ends: ``served``, ``failed`` (with its cause) or ``interrupted``."""
        with self._lock:
            self._db.execute("UPDATE orders SET status = ?, cause = ?, finished = ? WHERE id = ? AND status = ?",
                             (status, cause, None if status == "interrupted" else time.time(), order_id, "running"))

    def queued_count(self) -> int:
        with self._lock:
            return self._db.execute("SELECT COUNT(*) FROM orders WHERE status IN (?, ?)", QUEUED).fetchone()[0]


def _as_dict(row: tuple) -> dict[str, Any]:
    return dict(zip(_COLUMNS, row))
