"""The loop that owns the Engine: PyBullet, SWI-Prolog and the planners live here.

It runs in a child process (``knowplan.web.child``), never in the web process: PyBullet,
pyswip and OMPL hold the GIL while they work, and a web handler waiting on the GIL is a
slow answer. The loop talks to the web process only through the ``board`` it is given
(a ``ChildBoard``: every publish, sentence and "fetched?" goes over multiprocessing
queues) and the SQLite store (its own connection).

It builds the Engine, publishes the catalogue, then serves the order queue of the store,
highest priority first (FIFO among equals). An order of a higher priority than the running
goal is posted at the next action boundary, and the Task Manager preempts the running goal
for it (it resumes after, replanned), as ``Engine.run`` does; idle between orders, the robot
restocks its displays (the replenishment rule; events ``restock``, ``restocked``, ``preempted``).
An order is posted to the Engine only at its turn (``engine.order(cls)`` for a class, ``engine.post_goal("(on
ITEM HOME)")`` for an instance), so cancelling a waiting order never has to reach into
the Task Manager's queue. Before each action it synthesises the action's sentence and
announces it (event ``speak``), and when a page listens it waits until the page fetched
the sentence (at most ``speech_wait_s``): the robot speaks before it acts. After each
action it publishes the plan, the failures and the knowledge graph (event ``action``).
With ``hand_over`` a customer takes each served item from the home place
(``Engine.hand_over``: it leaves the world and the KB; event ``hand_over``), so the counter
never fills up and a class whose last instance was taken is sold out.

Each order's execution report streams to ``reports/ORDER_ATTEMPT.jsonl`` in the data
folder (JSON Lines, flushed per record), so a killed server keeps it.
"""

from __future__ import annotations

import os
import traceback
from pathlib import Path
from typing import Any

from core.errors import KnowplanError

from knowplan.web.config import ServeConfig
from knowplan.web.speech import Speech, SpeechError
from knowplan.web.store import OrderStore
from knowplan.web.views import catalogue, graph_view, plan_view

IDLE_POLL_S = 0.5


class _Stopping(BaseException):
    """Raised between actions when the server shuts down: the running order is interrupted."""


class Worker:
    """Serves the store's orders with one Engine built and used in this process only.

    ``wake`` and ``halt`` are events the web process sets (a new order; stop at the next
    action boundary); ``board`` publishes, announces sentences and waits for fetches."""

    def __init__(self, config: ServeConfig, store: OrderStore, board, speech: Speech, *, wake, halt):
        self.config, self.store, self.board, self.speech = config, store, board, speech
        self.reports_dir = Path(config.data_dir) / "reports"
        self.images_dir = Path(config.data_dir) / "images"
        self._wake, self._halt = wake, halt
        self._parent = os.getppid()  # an orphan (the web process was killed) claims nothing more
        self._count = 0  # actions announced since the server started
        self._order: dict[str, Any] | None = None
        self._running: dict[int, tuple[dict[str, Any], Any]] = {}  # goal seq -> (order, goal) of this run
        self._restocks = 0
        self._notes: dict[int, str] = {}  # order id -> what happened to it while it ran ("preempted by ...")
        self._failures: list[dict[str, Any]] = []
        self.engine = None

    def _stopping(self) -> bool:
        return self._halt.is_set() or os.getppid() != self._parent

    def run(self) -> None:
        from knowplan.engine import Engine

        try:
            engine = Engine(self.config.scene, seed=self.config.seed, store=self.config.store)
        except Exception as error:  # a bad scene: the page and GET /state say why
            self.board.publish("error", {"message": f"{type(error).__name__}: {error}"}, status="error",
                               error=f"{type(error).__name__}: {error}")
            return
        self.engine = engine
        try:
            engine.before_action_hooks.append(self._before_action)
            engine.action_hooks.append(self._after_action)
            self.board.publish("ready", {}, status="idle", scene=engine.scene.name, home=engine.home,
                               catalogue=catalogue(engine.kb), graph=graph_view(engine.kb), plan=[], failures=[],
                               order=None, speaking=None)
            while not self._stopping():
                order = self.store.claim_next()
                if order is None:
                    if not self._restock(engine):
                        self._wake.wait(IDLE_POLL_S)
                        self._wake.clear()
                    continue
                try:
                    self._serve(engine, order)
                except Exception as error:  # a bug must not stop the queue: the orders fail, named
                    traceback.print_exc()
                    for running, _ in [(order, None), *self._running.values()]:
                        self.store.finish(running["id"], "failed", f"internal error: {type(error).__name__}: {error}")
                    self._running = {}
        except _Stopping:
            pass
        finally:
            self.board.publish("stopped", {}, status="stopped")
            engine.close()

    def _serve(self, engine, order: dict[str, Any]) -> None:
        """Serve ``order``, and every order of a higher priority that arrives while it runs: each
        is posted to the Engine at an action boundary (``_before_action``) and its Task Manager
        preempts the running goal, as ``Engine.run`` does for posted goals."""
        self._running = {}
        if not self._start(engine, order):
            return
        engine.report_path = self.reports_dir / f"{order['id']:06d}_{order['attempts']}.jsonl"
        self._run_engine(engine)

    def _run_engine(self, engine) -> None:
        try:
            engine.run(until_idle=False)
        except _Stopping:
            for running, _ in self._running.values():
                self._finish(running, "interrupted", "the server stopped while this order ran; re-queued")
            self._running = {}
            raise
        except Exception as error:  # the run ended on an error: its orders failed with it
            self._forget_running(engine)
            detail = f"{type(error).__name__}: {error}"
            if not isinstance(error, KnowplanError):
                traceback.print_exc()
                detail = f"internal error: {detail}"
            for running, _ in self._running.values():
                self._finish(running, "failed", detail)
            self._running = {}
            return
        self._settle(engine)

    def _start(self, engine, order: dict[str, Any]) -> bool:
        """Post ``order``'s goal to the Engine; False (the order failed, named) when it cannot be."""
        self._order = order
        self.board.publish("order", {"id": order["id"], "status": "running"}, status="working", order=order,
                           plan=[], speaking=None)
        try:
            goal = self._post(engine, order)
        except KnowplanError as error:  # e.g. no instance of the class left: fails at once, honestly
            self._finish(order, "failed", f"{type(error).__name__}: {error}")
            return False
        self.store.note_goal(order["id"], goal.formula, goal.item or order["target"])
        self._running[goal.seq] = (order, goal)
        return True

    def _settle(self, engine) -> None:
        """Each order of the run finishes with its goal's report (in the order they finished)."""
        reports = {r.goal.seq: r for r in engine.manager.reports}
        for seq, (order, goal) in sorted(self._running.items(),
                                         key=lambda kv: engine.manager.reports.index(reports[kv[0]])
                                         if kv[0] in reports else len(reports)):
            report = reports.get(seq)
            if report is not None and report.success:
                self._finish(order, "served", self._notes.pop(order["id"], ""))
                if self.config.hand_over:
                    self._hand_over(engine, goal.item or order["target"])
            else:
                why = (report.reason or report.status.name) if report is not None else "the goal did not finish"
                self._finish(order, "failed", f"{report.status.name if report else 'UNFINISHED'}: {why}")
        self._running = {}

    def _restock(self, engine) -> bool:
        """Idle between orders: restock the displays (the Task Manager's replenishment rule);
        an order that arrives meanwhile preempts it at the next action boundary. False when
        nothing is due."""
        if not self.config.restock:
            return False
        posted = engine.manager.check_replenishment()
        if not posted:
            return False
        self._restocks += 1
        goals = [g.formula for g in posted]
        self.board.publish("restock", {"goals": goals}, status="restocking", restocking=goals, order=None)
        self._running = {}
        engine.report_path = self.reports_dir / f"restock_{self._restocks:06d}.jsonl"
        self._run_engine(engine)
        done = [{"goal": r.goal.formula, "status": r.status.name} for r in engine.manager.reports
                if r.goal.formula in goals]
        self.board.publish("restocked", {"goals": done}, status="idle", restocking=[], restocked=done[-20:],
                           catalogue=catalogue(engine.kb), graph=graph_view(engine.kb))
        return True

    def _preempt_by_waiting(self) -> None:
        """At an action boundary: a waiting order of a higher priority than the running goal is
        posted now; the Task Manager switches to it after this action (and resumes the other)."""
        current = self.engine.manager.current
        if current is None:
            return
        newer = self.store.claim_next(above=current.goal.priority)
        if newer is None:
            return
        running = next((order for seq, (order, _) in self._running.items() if seq == current.goal.seq), None)
        what = f"order #{running['id']}" if running else f"restocking ({current.goal.formula})"
        if running:
            note = f"preempted by order #{newer['id']} (priority {newer['priority']})"
            self._notes[running["id"]] = note
            self.store.note_cause(running["id"], note)
        self.board.publish("preempted", {"running": what, "by": newer["id"], "priority": newer["priority"]},
                           preempted={"running": what, "by": newer["id"]})
        self._start(self.engine, newer)

    def _hand_over(self, engine, item: str) -> None:
        """The customer takes the served item: it leaves the world and the KB, so the
        catalogue and the graph change (a sold-out class can no longer be ordered)."""
        try:
            engine.hand_over(item)
        except KnowplanError as error:  # e.g. it fell off the counter: it stays, the order is served
            self.board.publish("hand_over_error", {"item": item, "message": str(error)})
            return
        self.board.publish("hand_over", {"item": item}, catalogue=catalogue(engine.kb), graph=graph_view(engine.kb))

    def _post(self, engine, order: dict[str, Any]):
        """The order as a goal of the Engine; its own checks name a bad value."""
        if order["kind"] == "class":
            return engine.order(order["target"], priority=order["priority"])
        return engine.post_goal(f"(on {order['target']} {engine.home})", order["priority"])

    @staticmethod
    def _forget_running(engine) -> None:
        """After a run an error ended, the goal it left running is dropped: the order failed,
        and the next order must not resume it (the worker posts one goal at a time)."""
        engine.manager.current = None
        engine.manager.queue.clear()

    def _finish(self, order: dict[str, Any], status: str, cause: str) -> None:
        self.store.finish(order["id"], status, cause)
        self._order = None
        self.board.publish("order", {"id": order["id"], "status": status, "cause": cause},
                           status="idle", order=None, speaking=None)

    # -- engine hooks (called between actions) -------------------------
    def _before_action(self, action) -> None:
        """Speak, then act: the sentence is synthesised and announced before the action runs."""
        if self._stopping():
            raise _Stopping()
        self._preempt_by_waiting()
        self._count += 1
        key = str(self._count)
        audio = None
        if action.annotation and not self.speech.mute:
            self.board.announce({key: action.annotation, str(action): action.annotation})
            try:
                self.speech.wav(action.annotation)
                audio = f"/speech/{key}"
            except SpeechError as error:
                self.board.publish("speech_error", {"message": str(error)})
        speaking = {"index": key, "action": str(action), "say": action.annotation, "audio": audio,
                    "order": self._order["id"] if self._order else None}
        self.board.publish("speak", speaking, speaking=speaking, plan=plan_view(self.engine, running=action))
        if audio is not None and self.board.listeners > 0:
            self.board.wait_fetched(key, self.config.speech_wait_s)

    def _after_action(self, record) -> None:
        if not record.success:
            self._failures.append({"order": self._order["id"] if self._order else None, "action": record.action,
                                   "say": record.annotation, "cause": record.cause, "objects": list(record.objects),
                                   "message": record.message, "replan": len(self.engine.report.replans)})
        result = {"index": str(self._count), "action": record.action, "success": record.success,
                  "cause": record.cause, "order": self._order["id"] if self._order else None}
        if self.config.images:
            try:
                result["images"] = self._snapshots(result["index"])
            except Exception as error:  # a picture that fails to render must not fail the order
                self.board.publish("image_error", {"message": f"{type(error).__name__}: {error}"})
        self.board.publish("action", result, plan=plan_view(self.engine, finished=record),
                           failures=self._failures[-50:], graph=graph_view(self.engine.kb), last_action=result)

    def _snapshots(self, key: str) -> dict[str, str]:
        """The robot camera's image and the scene's overview (its camera named overview, else
        its first one) after an action, as PNG files; their URLs by view."""
        cameras = list(self.engine.scene.cameras)
        views = {"robot": "robot"}
        if cameras:
            views["overview"] = "overview" if "overview" in cameras else cameras[0]
        self.images_dir.mkdir(parents=True, exist_ok=True)
        urls = {}
        for view, camera in views.items():
            self.engine.world.snapshot(self.images_dir / f"{key}_{view}.png", camera=camera)
            urls[view] = f"/snapshots/{key}/{view}"
        return urls

