"""The records of an execution report file, one pydantic model per record type.

Each line of a report (JSON Lines) is one object with a ``"type"``: header, goal, action,
failure, replan, command or summary. ``parse_record`` checks a decoded line against its model the way
scene files are checked (``sim.scene``): unknown fields are errors, and types are strict
(``"yes"`` is not a bool, ``"3"`` is not an int), so a damaged or foreign line is told apart
from a record instead of loading as a half-filled one.
"""

from __future__ import annotations

import dataclasses
from typing import Any, Literal, get_type_hints

from pydantic import BaseModel, ConfigDict, Field, ValidationError, create_model

from core.errors import shown
from knowplan.report.action_records import ActionRecord, FailureRecord

# What ``Engine`` writes as a goal's status: a ``planners.goals.GoalStatus`` name, or the run's
# status for the goal an error cut short (spelled out: importing planners.goals loads the planners).
GOAL_STATUSES = ("PENDING", "RUNNING", "ACHIEVED", "GAVE_UP", "FAILED", "INTERRUPTED", "ABORTED")
# What a summary's status may be: the run's own verdicts (UNRESOLVED: a spoken command that
# never became a goal, ``knowplan.commands``), or the first failed goal's status.
RUN_STATUSES = ("SUCCESS", "PLAN_NOT_FOUND", "UNFINISHED", "INTERRUPTED", "ABORTED", "UNRESOLVED",
                "PENDING", "RUNNING", "ACHIEVED", "GAVE_UP", "FAILED")


class _Record(BaseModel):
    """Unknown keys and loose types are errors: a damaged line must not load half-filled."""

    model_config = ConfigDict(extra="forbid", strict=True)


class HeaderRecord(_Record):
    goal: str
    scene: str
    seed: int


class GoalRecord(_Record):
    """``requested`` is missing in files older than the extra-goal outcome: they count as requested."""

    formula: str
    name: str = ""
    kind: str
    priority: int
    requested: bool = True
    status: Literal[GOAL_STATUSES]  # type: ignore[valid-type]
    reason: str = ""
    replans: int = 0
    preempted: int = 0
    actions: list[str] = []


def line_model(record: type, *, overrides: dict[str, Any] | None = None) -> type[_Record]:
    """The strict model of a report line holding the dataclass ``record``: its fields in their
    order, with their types and defaults, so the two cannot drift apart. ``overrides``: field
    name -> the type a line may hold instead (a NaN float is written as null)."""
    overrides = overrides or {}
    hints = get_type_hints(record)
    spec: dict[str, Any] = {}
    for item in dataclasses.fields(record):
        if item.default is not dataclasses.MISSING:
            default = item.default
        elif item.default_factory is not dataclasses.MISSING:
            default = Field(default_factory=item.default_factory)
        else:
            default = ...  # required
        spec[item.name] = (overrides.get(item.name, hints[item.name]), default)
    return create_model(f"{record.__name__.removesuffix('Record')}Line", __base__=_Record,
                        __doc__=f"The fields of ``knowplan.report.{record.__name__}``.", __module__=__name__, **spec)


ActionLine = line_model(ActionRecord, overrides={"timings": dict[str, float | None]})
FailureLine = line_model(FailureRecord)


class ReplanRecord(_Record):
    """A replan is a free-form object; the fields the Engine writes are typed."""

    model_config = ConfigDict(extra="allow", strict=True)

    after_action: int | None = None
    goal: str | None = None
    cause: str | None = None
    objects: list[str] | None = None


# The steps ``knowplan.commands`` writes for a spoken command, in the order they happen.
COMMAND_STEPS = ("heard", "classified", "grounded", "retrieved", "test_action", "response", "goal", "unresolved")


class CommandRecord(_Record):
    """One step of a spoken command; its other fields depend on the step."""

    model_config = ConfigDict(extra="allow", strict=True)

    step: Literal[COMMAND_STEPS]  # type: ignore[valid-type]


class SummaryRecord(_Record):
    success: bool
    status: Literal[RUN_STATUSES]  # type: ignore[valid-type]
    message: str = ""
    timings: dict[str, float | None] = {}  # a NaN is written as null
    final_state: dict[str, Any] = {}
    requested: dict[str, Any] = {}
    extra: dict[str, Any] = {}


MODELS: dict[str, type[_Record]] = {
    "header": HeaderRecord, "goal": GoalRecord, "action": ActionLine,
    "failure": FailureLine, "replan": ReplanRecord, "command": CommandRecord,
    "summary": SummaryRecord,
}
# Free-form records keep exactly the keys the line had (no defaults added), so they compare
# equal to what was saved; the others are filled in to the dataclass they load into.
_AS_WRITTEN = ("goal", "replan", "command")


class BadRecord(ValueError):
    """A line that is not a valid record; the message says why."""


def parse_record(value: Any) -> tuple[str, dict[str, Any]]:
    """``(type, fields)`` of a decoded JSON line, validated; raises ``BadRecord`` saying why not."""
    if not isinstance(value, dict):
        raise BadRecord(f"expected a JSON object with a \"type\", got a JSON {_json_kind(value)}")
    fields = dict(value)
    kind = fields.pop("type", None)
    if kind is None:
        raise BadRecord(f"no \"type\"; expected one of: {', '.join(MODELS)}")
    if not isinstance(kind, str) or kind not in MODELS:
        raise BadRecord(f"unknown type {shown(kind)}; known: {', '.join(MODELS)}")
    try:
        record = MODELS[kind].model_validate(fields)
        return kind, record.model_dump(exclude_unset=kind in _AS_WRITTEN)
    except ValidationError as error:
        raise BadRecord(f"{kind} record: {_first_problem(error)}") from None
    except RecursionError:
        raise BadRecord(f"{kind} record: nested too deeply") from None


def _first_problem(error: ValidationError) -> str:
    problems = error.errors(include_url=False)
    first = problems[0]
    where = ".".join(str(part) for part in first["loc"]) or "record"
    text = f"{where}: {first['msg']}"
    if first["type"] != "missing":
        text += f", got {shown(first.get('input'))}"
    return text + (f" (and {len(problems) - 1} more problems)" if len(problems) > 1 else "")


def _json_kind(value: Any) -> str:
    if isinstance(value, list):
        return "list"
    if isinstance(value, str):
        return "string"
    if isinstance(value, bool) or value is None:
        return "literal " + shown(value)
    return "number"
