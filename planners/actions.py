"""The executive's interface: symbolic actions in, outcomes with causes out.

The Task Manager is written against ``Executor.execute(action) -> Outcome`` so a
scripted executor can stand in for the real one (``tmi.TaskMotionExecutor``).
Failure causes are the vocabulary the task planner acts on (DESIGN.md, step 5).
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field
from typing import Any, Protocol


@dataclass(frozen=True)
class Action:
    """One action predicate of a plan, e.g. ``PickObject(coffee_can_1, display_1)``."""

    name: str
    args: tuple[str, ...]
    annotation: str = ""

    def __str__(self) -> str:
        return f"{self.name}({', '.join(self.args)})"


class Cause(enum.Enum):
    """Why an action failed, in terms the task planner can act on."""

    OUT_OF_REACH = "out_of_reach"  # goal beyond the arm's workspace from this base pose -> MoveBase
    BLOCKED_BY = "blocked_by"  # objects in the way (Outcome.objects) -> relocate them first
    NO_GRASP = "no_grasp"  # no grasp fits the object
    NOT_FOUND = "not_found"  # perception did not see the target -> look elsewhere
    GRASP_LOST = "grasp_lost"  # the object left the gripper -> perceive again, retry
    RELEASE_FAILED = "release_failed"  # the object did not end where it was released
    MOTION_FAILED = "motion_failed"  # no motion found and no better explanation
    BASE_BLOCKED = "base_blocked"  # no collision-free base path / base pose


@dataclass
class Outcome:
    """What executing one action produced: success, or a failure with its cause.

    ``objects`` names the objects a cause is about (the occluders of BLOCKED_BY).
    ``motions`` lists the motions planned/executed (dicts: kind, status, time_s, ...),
    ``timings`` the seconds per component ("tmi", "motion", "execution", "perception").
    """

    action: Action
    success: bool
    cause: Cause | None = None
    objects: tuple[str, ...] = ()
    message: str = ""
    motions: list[dict[str, Any]] = field(default_factory=list)
    tries: int = 0
    checks: int = 0  # validity checks of the collision checker spent (the work budget's unit)
    timings: dict[str, float] = field(default_factory=dict)

    @staticmethod
    def ok(action: Action, **details: Any) -> "Outcome":
        return Outcome(action, True, **details)

    @staticmethod
    def failed(action: Action, cause: Cause, message: str = "", **details: Any) -> "Outcome":
        return Outcome(action, False, cause=cause, message=message, **details)


class Executor(Protocol):
    """Carries out one symbolic action in the world (simulated or real)."""

    def execute(self, action: Action) -> Outcome: ...
