"""Goals of the Task Manager and what happened to each (status, actions, failures, replans)."""

from __future__ import annotations

import enum
import numbers
from dataclasses import dataclass, field
from typing import Any

from core.errors import OptionError, shown

from planners.actions import Action, Outcome
from planners.task import Plan

ORDER_PRIORITY = 10
REPLENISH_PRIORITY = 1


def check_priority(value: Any, option: str = "priority") -> int:
    """``value`` as an int if it is a non-negative integer, else OptionError naming ``option``.

    Why so strict: the queue sorts by priority, and NaN (never equal, never smaller) or a
    string would break its order; a float like 2.5 would be one more order the user did not
    mean. Higher is served first: orders have 10, restocking 1.
    """
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < 0:
        raise OptionError(f"{option}: expected a non-negative integer (orders {ORDER_PRIORITY}, "
                          f"restocking {REPLENISH_PRIORITY}), got {shown(value)}")
    return int(value)


class GoalStatus(enum.Enum):
    PENDING = "pending"
    RUNNING = "running"
    ACHIEVED = "achieved"
    GAVE_UP = "gave_up"  # a give-up rule ended the goal (robot sent back home)
    FAILED = "failed"  # too many replans or no plan without a give-up rule


@dataclass
class Goal:
    """A PDDL goal formula with a priority; ``item`` is the ordered/restocked item, if any."""

    formula: str
    priority: int = ORDER_PRIORITY
    kind: str = "order"  # "order" | "replenish" | other user kinds
    name: str = ""
    item: str | None = None
    cls: str | None = None
    seq: int = 0
    to: str | None = None  # where an ordered class goes (another instance may replace ``item``)
    dropped: list[str] = field(default_factory=list)  # instances given up on for this order


@dataclass
class GoalReport:
    """What happened to one goal: status, executed actions with outcomes, failures, replans."""

    goal: Goal
    status: GoalStatus = GoalStatus.PENDING
    outcomes: list[Outcome] = field(default_factory=list)
    failures: list[Outcome] = field(default_factory=list)
    plans: list[Plan] = field(default_factory=list)
    replans: int = 0
    preempted: int = 0
    reason: str = ""
    timings: dict[str, float] = field(default_factory=lambda: {"kb": 0.0, "task": 0.0, "execution": 0.0})

    @property
    def actions(self) -> list[Action]:
        return [o.action for o in self.outcomes]

    @property
    def success(self) -> bool:
        return self.status is GoalStatus.ACHIEVED
