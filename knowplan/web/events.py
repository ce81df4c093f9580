"""What the worker publishes and the page follows: a state snapshot and a stream of events.

The worker's pump thread (``knowplan.web.child``) replaces the snapshot (under a lock)
with every event the worker process sends; web handlers
only read it, so no request waits on planning. Events are numbered; the page follows
them by Server-Sent Events (``GET /events``) and re-reads ``GET /state`` on each, so a
reload shows the same state as a page that watched all along.

``server.log`` in the data folder records, in one order under one lock, the requests the
server answered and the events it published: it is how one can tell that the page
fetched an action's speech before that action's result was published.
"""

from __future__ import annotations

import asyncio
import copy
import json
import multiprocessing
import threading
import time
from collections import deque
from pathlib import Path
from typing import Any, AsyncIterator

MAX_EVENTS = 1000  # kept for clients that reconnect (Last-Event-ID)
POLL_S = 0.1
KEEPALIVE_S = 15.0


class Board:
    """The published state, the numbered events, the server log and the number of open streams."""

    def __init__(self, log_path: str | Path):
        self._lock = threading.Lock()
        self._state: dict[str, Any] = {"status": "starting", "version": 0}
        self._events: deque[dict[str, Any]] = deque(maxlen=MAX_EVENTS)
        self._seq = 0
        self._encoded: dict[str | None, tuple[int, bytes]] = {}  # part (None: all) -> (version, JSON)
        # open event streams: the worker (another process) waits for speech only if someone listens
        self.listener_count = multiprocessing.get_context("spawn").Value("i", 0)
        self.log_path = Path(log_path)
        self.log_path.parent.mkdir(parents=True, exist_ok=True)
        self._log = self.log_path.open("a", encoding="utf-8")

    @property
    def listeners(self) -> int:
        return self.listener_count.value

    @listeners.setter
    def listeners(self, count: int) -> None:
        self.listener_count.value = count

    def close(self) -> None:
        with self._lock:
            self._log.close()

    # -- the worker's side -----------------------------------------------------------
    def publish(self, kind: str, payload: dict[str, Any] | None = None, **state: Any) -> int:
        """Update the snapshot with ``state`` and add one event; returns its number."""
        with self._lock:
            self._seq += 1
            self._state.update(copy.deepcopy(state))
            self._state["version"] = self._seq
            event = {"seq": self._seq, "type": kind, "time": time.time(), **(payload or {})}
            self._events.append(event)
            self._write(f"event {kind} {json.dumps(payload or {}, sort_keys=True)}")
            return self._seq

    # -- the handlers' side ----------------------------------------------------------
    def part(self, key: str) -> Any:
        with self._lock:
            return copy.deepcopy(self._state.get(key))

    def state_json(self, key: str | None = None) -> bytes:
        """The snapshot (or its part ``key``) as JSON, encoded once per version: every
        ``GET /state`` between two events shares one encoding instead of copying and
        encoding the graph and the plan again (that was most of a request's time)."""
        with self._lock:
            cached = self._encoded.get(key)
            if cached is None or cached[0] != self._seq:
                value = self._state if key is None else self._state.get(key)
                cached = (self._seq, json.dumps(value, separators=(",", ":")).encode())
                self._encoded[key] = cached
            return cached[1]

    def events_after(self, seq: int) -> list[dict[str, Any]]:
        with self._lock:
            return [event for event in self._events if event["seq"] > seq]

    @property
    def seq(self) -> int:
        with self._lock:
            return self._seq

    def note_request(self, method: str, path: str, status: int) -> None:
        with self._lock:
            self._write(f"request {method} {path} {status}")

    def _write(self, line: str) -> None:
        if not self._log.closed:
            self._log.write(f"{time.time():.6f} {line}\n")
            self._log.flush()


async def event_stream(board: Board, after: int, is_disconnected, stopping) -> AsyncIterator[str]:
    """Server-Sent Events: every event after ``after``, then each new one as it comes.

    Polls the board (a lock-guarded read) every 0.1 s with ``asyncio.sleep``: the event
    loop is never blocked, and no thread is held per client."""
    board.listeners += 1
    try:
        yield "retry: 1000\n\n"
        last, quiet_since = after, time.monotonic()
        while not stopping() and not await is_disconnected():
            events = board.events_after(last)
            for event in events:
                last = event["seq"]
                yield f"id: {last}\nevent: {event['type']}\ndata: {json.dumps(event)}\n\n"
            if events:
                quiet_since = time.monotonic()
            elif time.monotonic() - quiet_since > KEEPALIVE_S:
                quiet_since = time.monotonic()
                yield ": keep-alive\n\n"
            await asyncio.sleep(POLL_S)
    finally:
        board.listeners -= 1
