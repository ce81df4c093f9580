"""The execution report: what a run did, failed at, replanned and spent time on.

A report is a sequence of records (header, action, failure, replan, goal, summary).
``save(path)`` writes the records so far as JSON Lines and keeps the file attached:
every later record is appended and flushed as it happens, so an interrupted run
keeps everything up to the interruption. ``ExecutionReport.load`` reads it back.
"""

from __future__ import annotations

import hashlib
import json
import os
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, IO

from planners.actions import Outcome

COMPONENTS = ("kb", "task", "tmi", "motion", "execution")


@dataclass
class ActionRecord:
    """One executed action with its motions and outcome."""

    index: int
    goal: str
    action: str
    name: str
    args: list[str]
    annotation: str
    success: bool
    cause: str | None = None
    objects: list[str] = field(default_factory=list)
    message: str = ""
    tries: int = 0
    checks: int = 0  # validity checks the action's motion queries spent
    motions: list[dict[str, Any]] = field(default_factory=list)
    timings: dict[str, float] = field(default_factory=dict)

    def fingerprint(self) -> list:
        """What a seeded run must reproduce exactly: the action, its verdict and cause, and
        each motion's kind, status and validity checks (never seconds)."""
        motions = [[m.get("kind"), m.get("status"), m.get("checks", 0)] for m in self.motions]
        return [self.action, self.success, self.cause, list(self.objects), self.tries, self.checks, motions]

    @staticmethod
    def from_outcome(index: int, goal: str, outcome: Outcome) -> "ActionRecord":
        action = outcome.action
        return ActionRecord(
            index=index,
            goal=goal,
            action=str(action),
            name=action.name,
            args=list(action.args),
            annotation=action.annotation,
            success=outcome.success,
            cause=outcome.cause.name if outcome.cause else None,
            objects=list(outcome.objects),
            message=outcome.message,
            tries=outcome.tries,
            checks=outcome.checks,
            motions=[_jsonable(motion) for motion in outcome.motions],
            timings=dict(outcome.timings),
        )


@dataclass
class FailureRecord:
    """A failed action, its cause, and the replan it caused (None if it ended the goal)."""

    action_index: int
    goal: str
    action: str
    cause: str | None
    objects: list[str]
    message: str
    replan: int | None = None


@dataclass
class ExecutionReport:
    """Everything a run did. ``success`` is True when every goal was achieved."""

    goal: str = ""
    scene: str = ""
    seed: int = 0
    success: bool = False
    status: str = "RUNNING"
    message: str = ""
    actions: list[ActionRecord] = field(default_factory=list)
    failures: list[FailureRecord] = field(default_factory=list)
    replans: list[dict[str, Any]] = field(default_factory=list)
    goals: list[dict[str, Any]] = field(default_factory=list)
    timings: dict[str, float] = field(default_factory=lambda: {name: 0.0 for name in COMPONENTS})
    final_state: dict[str, Any] = field(default_factory=dict)
    _sink: IO[str] | None = field(default=None, repr=False, compare=False)

    # -- building the report while a run goes ------------------------------------
    def add_action(self, record: ActionRecord) -> None:
        self.actions.append(record)
        self._emit("action", asdict(record))

    def add_failure(self, record: FailureRecord) -> None:
        self.failures.append(record)
        self._emit("failure", asdict(record))

    def add_replan(self, replan: dict[str, Any]) -> None:
        self.replans.append(replan)
        self._emit("replan", replan)

    def add_goal(self, goal: dict[str, Any]) -> None:
        self.goals.append(goal)
        self._emit("goal", goal)

    def add_time(self, component: str, seconds: float) -> None:
        self.timings[component] = self.timings.get(component, 0.0) + float(seconds)

    def finish(self, *, success: bool, status: str, message: str = "", final_state: dict | None = None) -> None:
        self.success, self.status, self.message = success, status, message
        self.final_state = final_state or {}
        self._emit("summary", self._summary())
        self.close()

    # -- persistence ---------------------------------------------------------------
    def save(self, path: str | os.PathLike) -> Path:
        """Write all records so far to ``path`` (JSON Lines) and append later ones there."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        self.close()
        self._sink = path.open("w", encoding="utf-8")
        self._emit("header", self._header())
        for goal in self.goals:
            self._emit("goal", goal)
        for action in self.actions:
            self._emit("action", asdict(action))
        for failure in self.failures:
            self._emit("failure", asdict(failure))
        for replan in self.replans:
            self._emit("replan", replan)
        if self.status != "RUNNING":
            self._emit("summary", self._summary())
        return path

    def close(self) -> None:
        if self._sink is not None:
            self._sink.close()
            self._sink = None

    @staticmethod
    def load(path: str | os.PathLike) -> "ExecutionReport":
        """Read a report written by ``save``; a run cut short loads with status INTERRUPTED."""
        report = ExecutionReport()
        report.status = "INTERRUPTED"
        for number, line in enumerate(Path(path).read_text(encoding="utf-8").splitlines(), start=1):
            if not line.strip():
                continue
            try:
                record = json.loads(line)
            except json.JSONDecodeError:
                # The last line of a killed run may be torn; everything before it is intact.
                break
            _apply_record(report, record)
        return report

    def digest(self) -> str:
        """A hash of every action's fingerprint (``ActionRecord.fingerprint``): two runs of
        the same seeded episode have the same digest, on an idle or a busy machine."""
        payload = json.dumps([a.fingerprint() for a in self.actions], sort_keys=True, default=str)
        return hashlib.sha256(payload.encode()).hexdigest()[:16]

    def to_dict(self) -> dict[str, Any]:
        return {
            **self._header(),
            **self._summary(),
            "actions": [asdict(a) for a in self.actions],
            "failures": [asdict(f) for f in self.failures],
            "replans": self.replans,
            "goals": self.goals,
        }

    def summary_text(self) -> str:
        """A few human-readable lines: outcome, actions, failures, time per component."""
        lines = [
            f"goal: {self.goal}",
            f"status: {self.status}{' - ' + self.message if self.message else ''}",
            f"actions: {len(self.actions)} executed, {len(self.failures)} failed, {len(self.replans)} replans",
        ]
        lines += [f"  goal {g['formula']} ({g['kind']}, priority {g['priority']}): {g['status']}"
                  + (f" - {g['reason']}" if g.get("reason") else "") for g in self.goals]
        lines += [f"  failure: {f.action} -> {f.cause} {' '.join(f.objects)} {f.message}".rstrip() for f in self.failures]
        lines.append("time: " + ", ".join(f"{name} {self.timings.get(name, 0.0):.2f}s" for name in COMPONENTS))
        return "\n".join(lines)

    # -- internals -------------------------------------------------------------------
    def _header(self) -> dict[str, Any]:
        return {"goal": self.goal, "scene": self.scene, "seed": self.seed}

    def _summary(self) -> dict[str, Any]:
        return {
            "success": self.success,
            "status": self.status,
            "message": self.message,
            "timings": self.timings,
            "final_state": self.final_state,
        }

    def _emit(self, kind: str, payload: dict[str, Any]) -> None:
        if self._sink is None:
            return
        self._sink.write(json.dumps({"type": kind, **_jsonable(payload)}) + "\n")
        self._sink.flush()


def _apply_record(report: ExecutionReport, record: dict[str, Any]) -> None:
    kind = record.pop("type", None)
    if kind == "header":
        report.goal, report.scene, report.seed = record["goal"], record["scene"], record["seed"]
    elif kind == "action":
        report.actions.append(ActionRecord(**record))
    elif kind == "failure":
        report.failures.append(FailureRecord(**record))
    elif kind == "replan":
        report.replans.append(record)
    elif kind == "goal":
        report.goals.append(record)
    elif kind == "summary":
        report.success, report.status, report.message = record["success"], record["status"], record["message"]
        report.timings, report.final_state = record["timings"], record["final_state"]


def _jsonable(value: Any) -> Any:
    """Turn numpy arrays, tuples, enums and dataclasses into plain JSON values."""
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if hasattr(value, "tolist"):
        return value.tolist()
    if hasattr(value, "name") and hasattr(value, "value") and type(value).__module__ != "builtins":
        return value.name
    if hasattr(value, "__dataclass_fields__"):
        return _jsonable(asdict(value))
    if isinstance(value, float) and value != value:  # NaN is not JSON
        return None
    return value
