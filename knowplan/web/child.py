"""The worker's two ends: ``WorkerProcess`` in the web process, ``main`` in the child.

Why a child process: PyBullet, pyswip and OMPL hold the GIL while they plan and
simulate; in a thread of the web process they made ``GET /state`` wait hundreds of
milliseconds. The child (start method "spawn": the web process has threads, so it is
never forked) builds the Engine and serves the SQLite store with its own connection
(claiming stays one atomic statement). Only plain data crosses, over three channels:

- child -> parent, ``outbox``: ``("publish", kind, payload, state)`` and
  ``("sentences", {key: text})``; a pump thread here applies them to the ``Board``;
- parent -> child: ``wake`` and ``halt`` events, the ``fetched`` queue (the page fetched
  the speech KEY) and ``listeners`` (a shared integer: open event streams).

A child that dies is reported on the board (status ``error`` with its exit cause); the
order it ran stays ``running`` until the next start marks it interrupted. A child whose
parent is gone (the web process was killed) exits within ``ORPHAN_POLL_S``.

This module imports nothing heavy: the web process must not load the Engine's libraries.
"""

from __future__ import annotations

import multiprocessing
import os
import queue
import signal
import threading
import time
import traceback
from typing import Any

from knowplan.web.config import ServeConfig
from knowplan.web.events import Board

ORPHAN_POLL_S = 0.2
PUMP_POLL_S = 0.2
TERMINATE_WAIT_S = 10.0


class WorkerProcess:
    """The web process's handle on the worker child: start, wake, stop, sentences, fetches."""

    def __init__(self, config: ServeConfig, board: Board):
        self.config, self.board = config, board
        self._context = multiprocessing.get_context("spawn")
        self._outbox = self._context.Queue()
        self._fetched = self._context.Queue()
        self._wake = self._context.Event()
        self._halt = self._context.Event()
        self._sentences: dict[str, str] = {}  # speech key (action number or action text) -> sentence
        self._lock = threading.Lock()
        self._stopping = False
        self.process = None
        self._pump = threading.Thread(target=self._pump_messages, name="knowplan-worker-pump", daemon=True)

    @property
    def pid(self) -> int | None:
        return self.process.pid if self.process is not None else None

    def start(self) -> None:
        self.process = self._context.Process(
            target=main, name="knowplan-worker", daemon=True,
            args=(self.config, os.getpid(), self._outbox, self._fetched, self._wake, self._halt,
                  self.board.listener_count))
        self.process.start()
        self._pump.start()

    def wake(self) -> None:
        """A new order was stored: the child looks at the queue now."""
        self._wake.set()

    def note_fetched(self, key: str) -> None:
        """The page fetched the speech ``key``: the child may run that action."""
        self._fetched.put(key)

    def sentence_of(self, key: str) -> str | None:
        with self._lock:
            return self._sentences.get(key)

    def stop(self, timeout_s: float = 30.0) -> None:
        """Interrupt at the next action boundary; a child that does not stop is terminated."""
        self._stopping = True
        self._halt.set()
        self._wake.set()
        if self.process is None:
            return
        self.process.join(timeout_s)
        if self.process.is_alive():
            self.process.terminate()
            self.process.join(TERMINATE_WAIT_S)
        if self.process.is_alive():
            self.process.kill()
            self.process.join(TERMINATE_WAIT_S)
        self._pump.join(timeout_s)

    # -- the pump thread ---------------------------------------------------------------
    def _pump_messages(self) -> None:
        """Apply the child's messages to the board until it ended and its queue is empty."""
        while True:
            try:
                message = self._outbox.get(timeout=PUMP_POLL_S)
            except queue.Empty:
                if not self.process.is_alive():
                    break
                continue
            self._apply(message)
        if not self._stopping:
            self._report_death()

    def _apply(self, message: tuple) -> None:
        if message[0] == "sentences":
            with self._lock:
                self._sentences.update(message[1])
        elif message[0] == "publish":
            _, kind, payload, state = message
            self.board.publish(kind, payload, **state)

    def _report_death(self) -> None:
        code = self.process.exitcode
        cause = (f"killed by signal {signal.Signals(-code).name}" if code is not None and code < 0
                 else f"exit code {code}")
        error = f"the worker process (pid {self.process.pid}) died: {cause}; restart the server"
        if self.board.part("status") == "error" and self.board.part("error"):
            error = f"{self.board.part('error')} ({error})"
        self.board.publish("error", {"message": error}, status="error", error=error)


class ChildBoard:
    """The ``Board`` as the worker sees it in the child: every call is a message."""

    def __init__(self, outbox, fetched, listeners):
        self._outbox, self._fetched, self._listeners = outbox, fetched, listeners
        self._seen: set[str] = set()

    def publish(self, kind: str, payload: dict[str, Any] | None = None, **state: Any) -> None:
        self._outbox.put(("publish", kind, payload or {}, state))

    def announce(self, sentences: dict[str, str]) -> None:
        """Sentences the page may fetch; sent before the ``speak`` event (one FIFO queue)."""
        self._outbox.put(("sentences", dict(sentences)))

    @property
    def listeners(self) -> int:
        return self._listeners.value

    def wait_fetched(self, key: str, timeout_s: float) -> bool:
        """Wait until the page fetched the speech ``key`` (or the time-out); True if it did."""
        deadline = time.monotonic() + timeout_s
        while key not in self._seen:
            left = deadline - time.monotonic()
            if left <= 0:
                return False
            try:
                self._seen.add(self._fetched.get(timeout=left))
            except queue.Empty:
                return False
        return True


def main(config: ServeConfig, parent: int, outbox, fetched, wake, halt, listeners) -> None:
    """The child process: build the Engine and serve the store until ``halt`` or the parent's death."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C reaches the whole group: the parent stops us
    threading.Thread(target=_exit_when_orphaned, args=(parent,), name="knowplan-orphan-watch", daemon=True).start()
    from knowplan.quiet_import import import_pybullet_quietly
    from knowplan.web.speech import Speech
    from knowplan.web.store import OrderStore
    from knowplan.web.worker import Worker

    import_pybullet_quietly()
    board = ChildBoard(outbox, fetched, listeners)
    store = None
    try:
        store = OrderStore(config.data_dir / "orders.sqlite3")
        speech = Speech(config.data_dir / "speech", mute=config.mute)
        Worker(config, store, board, speech, wake=wake, halt=halt).run()
    except BaseException as error:  # noqa: BLE001 - the web process shows why the worker died
        traceback.print_exc()
        message = f"the worker failed: {type(error).__name__}: {error}"
        board.publish("error", {"message": message}, status="error", error=message)
        raise SystemExit(1) from None
    finally:
        if store is not None:
            store.close()
        outbox.close()
        outbox.join_thread()  # every message reaches the pipe before the process ends


def _exit_when_orphaned(parent: int) -> None:
    """The web process was killed (no stop came): end now, leaving no robot running alone."""
    while os.getppid() == parent:
        time.sleep(ORPHAN_POLL_S)
    os._exit(3)
