"""The advice page (seed 001): a person suggests a shaking policy when the robot asks.

``WebAdvisor`` is a ``skills`` advisor answered through a small web app of its own
(``advice_app``; static files in ``knowplan/web/static/advice/``): ``suggest(state)``
publishes the question (the robot's state on Table I's 3-D grid and its current greedy
policy) and waits for ``POST /advice/answer``; a question not answered within
``limit_s`` seconds (waiting for a person is the one limit in seconds) expires, and the
robot stays autonomous (``suggest`` returns None, counted in ``expired``).

    GET  /                 the page: the 19 states as a 3-D grid, the policy, the question
    GET  /advice/question  {"id", "state", "state_name", "asked", "policy": [action names]} or {"id": null}
    POST /advice/answer    {"id": N, "actions": [action indices]} -> 200; 409 for a question not pending;
                           422 for an action that does not exist
"""

from __future__ import annotations

import queue
import threading
from pathlib import Path

from core.errors import SkillError, shown

STATIC = Path(__file__).resolve().parent / "static" / "advice"


class WebAdvisor:
    """Questions to a person at the advice page; ``state_names`` / ``action_names`` name them."""

    def __init__(self, state_names, action_names, *, limit_s: float = 120.0):
        if isinstance(limit_s, bool) or not isinstance(limit_s, (int, float)) or not limit_s > 0:
            raise SkillError(f"WebAdvisor.limit_s: expected a positive number of seconds, got {shown(limit_s)}")
        self.state_names, self.action_names = list(state_names), list(action_names)
        self.limit_s = float(limit_s)
        self.policy: list[int] = []
        self.asked = self.expired = 0
        self._lock = threading.Lock()
        self._question: dict | None = None
        self._answers: queue.Queue = queue.Queue(maxsize=1)

    def show_policy(self, policy) -> None:
        """The robot's current greedy policy (one action a state), shown on the page."""
        self.policy = [int(a) for a in policy]

    def suggest(self, state: int):
        with self._lock:
            self.asked += 1
            self._question = {"id": self.asked, "state": int(state), "state_name": self.state_names[state]}
            while not self._answers.empty():     # a late answer to an earlier question is not this one's
                self._answers.get_nowait()
        try:
            return self._answers.get(timeout=self.limit_s)
        except queue.Empty:
            self.expired += 1
            return None
        finally:
            with self._lock:
                self._question = None

    # ------------------------------------------------------------ the app's side
    def question(self) -> dict:
        with self._lock:
            pending = dict(self._question) if self._question else {"id": None}
        pending["asked"] = self.asked
        pending["expired"] = self.expired
        pending["policy"] = [self.action_names[a] for a in self.policy]
        return pending

    def answer(self, question_id, actions) -> str | None:
        """Deliver an answer; returns why it was refused, or None."""
        if not isinstance(actions, list) or not actions or any(
                isinstance(a, bool) or not isinstance(a, int) or not 0 <= a < len(self.action_names) for a in actions):
            return f"actions: expected a list of action indices in 0..{len(self.action_names) - 1}, got {shown(actions)}"
        with self._lock:
            if self._question is None or self._question["id"] != question_id:
                return f"question {shown(question_id)} is not pending"
            self._question = None
            self._answers.put(list(actions))
        return None


def advice_app(advisor: WebAdvisor):
    """The FastAPI app of the advice page over ``advisor``."""
    from fastapi import FastAPI
    from fastapi.responses import FileResponse, JSONResponse
    from fastapi.staticfiles import StaticFiles

    app = FastAPI(title="knowplan advice")
    app.mount("/advice/static", StaticFiles(directory=STATIC), name="advice-static")

    @app.get("/")
    def page():
        return FileResponse(STATIC / "advice.html")

    @app.get("/advice/meta")
    def meta():
        return {"states": advisor.state_names, "actions": advisor.action_names}

    @app.get("/advice/question")
    def question():
        return advisor.question()

    @app.post("/advice/answer")
    def answer(body: dict):
        refused = advisor.answer(body.get("id"), body.get("actions"))
        if refused is None:
            return {"ok": True}
        return JSONResponse({"detail": refused}, status_code=409 if "not pending" in refused else 422)

    return app


class AdviceServer(threading.Thread):
    """The advice app under uvicorn in a background thread: ``start()``, ``wait_started()``, ``stop()``."""

    def __init__(self, advisor: WebAdvisor, *, host: str = "127.0.0.1", port: int = 8010):
        import uvicorn
        super().__init__(name="knowplan-advice", daemon=True)
        self.url = f"http://{host}:{port}/"
        self.server = uvicorn.Server(uvicorn.Config(advice_app(advisor), host=host, port=port, log_level="warning",
                                                    access_log=False, lifespan="off"))

    def run(self) -> None:
        self.server.run()

    def wait_started(self, timeout_s: float = 60.0) -> None:
        waited = threading.Event()
        for _ in range(int(timeout_s / 0.05)):
            if self.server.started:
                return
            waited.wait(0.05)
        raise SkillError(f"the advice page did not start at {self.url}")

    def stop(self, timeout_s: float = 30.0) -> None:
        self.server.should_exit = True
        self.join(timeout_s)
