"""The records of one action and of one failure of a run, as dataclasses.

They are the one definition of these records: ``ExecutionReport`` writes them with
``dataclasses.asdict`` and the line models that check them when a report is read back
(``knowplan.report.records.ActionLine``, ``FailureLine``) are derived from their fields, so a
field added here is written and read alike.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # only for the annotation: the line models import this module without the planners
    from planners.actions import Outcome

__all__ = ["ActionRecord", "FailureRecord", "jsonable"]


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
            motions=[jsonable(motion) for motion in outcome.motions],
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



def jsonable(value: Any) -> Any:
    """Turn numpy arrays, tuples, enums and dataclasses into plain JSON values."""
    if isinstance(value, dict):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [jsonable(v) for v in value]
    if hasattr(value, "tolist"):
        return value.tolist()
    if hasattr(value, "name") and hasattr(value, "value") and type(value).__module__ != "builtins":
        return value.name
    if hasattr(value, "__dataclass_fields__"):
        return jsonable(asdict(value))
    if isinstance(value, float) and value != value:  # NaN is not JSON
        return None
    return value
