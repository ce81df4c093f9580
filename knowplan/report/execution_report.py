"""The execution report: what a run did, failed at, replanned and spent time on.

A report is a sequence of records (header, action, failure, replan, goal, summary).
``save(path)`` writes the records so far as JSON Lines and keeps the file attached:
every later record is appended and flushed as it happens, so an interrupted run
keeps everything up to the interruption. ``ExecutionReport.load`` reads it back, keeping
every intact record of a damaged file (``knowplan.report.files``); a write that fails (disk
full) raises ``ReportError`` once and the records stay in memory.

A run serves the goals the user *requested* and, when idle, restocking goals the Task
Manager posts on its own (*extra* goals: kind "replenish", not posted by the user).
``success`` and ``status`` tell whether the requested goals were achieved; the extra
goals have their own outcome (``extra_outcome``), so a failed restock after a delivered
order does not make the order look failed. Each goal record says ``requested``; the
summary record carries both outcomes. A run that ends on an error still ends with a
summary record: status ``INTERRUPTED`` (Ctrl-C) or ``ABORTED`` (any other error, named
in ``message``).
"""

from __future__ import annotations

import hashlib
import json
import os
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, IO

from core.errors import ReportError
from knowplan.report.action_records import ActionRecord, FailureRecord, jsonable
from knowplan.report.files import ReportWarning, check_report_path, check_snapshot_dir, read_records

__all__ = ["ActionRecord", "ExecutionReport", "FailureRecord", "ReportWarning", "check_report_path",
           "check_snapshot_dir"]

COMPONENTS = ("kb", "task", "tmi", "motion", "execution")


@dataclass
class ExecutionReport:
    """Everything a run did. ``success`` is True when every requested goal was achieved
    (extra restocking goals do not count: see ``extra_outcome`` and ``all_achieved``)."""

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
    commands: list[dict[str, Any]] = field(default_factory=list)  # the steps of a spoken command
    timings: dict[str, float] = field(default_factory=lambda: {name: 0.0 for name in COMPONENTS})
    final_state: dict[str, Any] = field(default_factory=dict)
    skipped_lines: list[int] = field(default_factory=list, repr=False, compare=False)  # by ``load``
    write_error: ReportError | None = field(default=None, repr=False, compare=False)  # the sink broke
    _sink: IO[str] | None = field(default=None, repr=False, compare=False)
    _path: Path | None = field(default=None, repr=False, compare=False)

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

    def add_command(self, step: dict[str, Any]) -> None:
        """One step of a spoken command (``knowplan.commands``): heard, classified, retrieved, ..."""
        self.commands.append(step)
        self._emit("command", step)

    def add_time(self, component: str, seconds: float) -> None:
        self.timings[component] = self.timings.get(component, 0.0) + float(seconds)

    def finish(self, *, success: bool, status: str, message: str = "", final_state: dict | None = None) -> None:
        self.success, self.status, self.message = success, status, message
        self.final_state = final_state or {}
        self._emit("summary", self._summary())
        self.close()

    # -- persistence ---------------------------------------------------------------
    def save(self, path: str | os.PathLike) -> Path:
        """Write all records so far to ``path`` (JSON Lines) and append later ones there.

        Raises ``ReportError`` naming the path when it cannot be written (a directory, under
        a file, no permission, disk full): before a run, not after its first action.
        """
        self.close()
        path = check_report_path(path)
        self._path, self.write_error = path, None
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            self._sink = path.open("w", encoding="utf-8")
        except OSError as error:
            raise self._broken(error) from None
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
        """Detach the file; quiet when the sink already failed (its error was raised then)."""
        sink, self._sink = self._sink, None
        if sink is not None:
            try:
                sink.close()
            except OSError:  # buffered data a full disk refused: ``_emit`` raised for it already
                pass

    @staticmethod
    def load(path: str | os.PathLike, *, strict: bool = False) -> "ExecutionReport":
        """Read a report written by ``save``.

        Every valid record is kept; a bad line (torn by a killed run, corrupt, not a record)
        is skipped with a ``ReportWarning`` naming its number, and listed in
        ``skipped_lines``. The status is the summary record's; a file without one (a run cut
        short) loads as INTERRUPTED.

        Raises ``ReportError`` naming the file when it is missing, a directory, empty or
        holds no valid record; with ``strict``, also at the first bad line (named).
        """
        read = read_records(path, strict=strict)
        report = ExecutionReport()
        report.status = "INTERRUPTED"
        for kind, record in read.records:
            _apply_record(report, kind, record)
        report.skipped_lines = [number for number, _ in read.skipped]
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

    # -- outcomes ------------------------------------------------------------------
    @property
    def requested_goals(self) -> list[dict[str, Any]]:
        """The goal records of the goals the user posted (records without the flag count as requested)."""
        return [g for g in self.goals if g.get("requested", True)]

    @property
    def extra_goals(self) -> list[dict[str, Any]]:
        """The goal records of the restocking the Task Manager posted on its own."""
        return [g for g in self.goals if not g.get("requested", True)]

    def requested_outcome(self) -> dict[str, Any]:
        """The requested goals: ``status`` (the run's), achieved formulas, the others with why."""
        return {"status": self.status, **_outcome_of(self.requested_goals)}

    def extra_outcome(self) -> dict[str, Any]:
        """The extra goals: ``status`` NONE (there were none), ACHIEVED (all) or FAILED (any
        not achieved), achieved formulas, the others with status and reason."""
        outcome = _outcome_of(self.extra_goals)
        status = "FAILED" if outcome["not_achieved"] else "ACHIEVED" if outcome["achieved"] else "NONE"
        return {"status": status, **outcome}

    @property
    def all_achieved(self) -> bool:
        """Requested and extra goals alike were achieved (what ``knowplan demo`` exits 0 on)."""
        return self.success and self.extra_outcome()["status"] != "FAILED"

    def summary_text(self) -> str:
        """A few human-readable lines: outcome, actions, failures, time per component;
        restocking the user did not request on a line of its own."""
        lines = [
            f"goal: {self.goal}",
            f"status: {self.status}{' - ' + self.message if self.message else ''}",
            f"actions: {len(self.actions)} executed, {len(self.failures)} failed, {len(self.replans)} replans",
        ]
        lines += [_goal_line(g) for g in self.requested_goals]
        if self.extra_goals:
            extra = self.extra_outcome()
            lines.append(f"restocking (not requested): {extra['status']} - {len(extra['achieved'])} of "
                         f"{len(self.extra_goals)} goals achieved")
            lines += [_goal_line(g) for g in self.extra_goals]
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
            "requested": self.requested_outcome(),
            "extra": self.extra_outcome(),
            "timings": self.timings,
            "final_state": self.final_state,
        }

    def _emit(self, kind: str, payload: dict[str, Any]) -> None:
        """Append one record to the file, if attached. A failed write raises ``ReportError``
        once and detaches the file: later records stay in memory only, so the abort path
        (``finish``, ``close``) does not fail again and the lines written stay intact."""
        if self._sink is None:
            return
        line = json.dumps({"type": kind, **jsonable(payload)}) + "\n"
        try:
            self._sink.write(line)
            self._sink.flush()
        except OSError as error:
            raise self._broken(error) from None

    def _broken(self, error: OSError) -> ReportError:
        """Detach the failed file; the ReportError to raise, kept in ``write_error``."""
        self.close()
        reason = error.strerror or str(error)
        self.write_error = ReportError(f"could not write the report to {self._path}: {reason}")
        return self.write_error


def _apply_record(report: ExecutionReport, kind: str, record: dict[str, Any]) -> None:
    """Add one validated record (``knowplan.report.records``) to ``report``."""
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
    elif kind == "command":
        report.commands.append(record)
    elif kind == "summary":
        report.success, report.status, report.message = record["success"], record["status"], record["message"]
        report.timings, report.final_state = record["timings"], record["final_state"]


def _outcome_of(goals: list[dict[str, Any]]) -> dict[str, Any]:
    """Achieved formulas, and the goals not achieved with their status and reason."""
    return {
        "achieved": [g["formula"] for g in goals if g["status"] == "ACHIEVED"],
        "not_achieved": [{"formula": g["formula"], "status": g["status"], "reason": g.get("reason", "")}
                         for g in goals if g["status"] != "ACHIEVED"],
    }


def _goal_line(goal: dict[str, Any]) -> str:
    return (f"  goal {goal['formula']} ({goal['kind']}, priority {goal['priority']}): {goal['status']}"
            + (f" - {goal['reason']}" if goal.get("reason") else ""))
