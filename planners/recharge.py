"""The Task Manager's recharge rule (seed 001: autonomous recharging).

Two checks, both from the KB only (planners reads the world through the KB's query API):

- **Low battery.** Between actions, when the latest told ``battery_level(R, Wh, T)`` is below the
  robot's ``recharge_below(R, Wh)``, a goal ``(docked R D)`` is posted for the nearest furniture
  of the ontology class ``Dock``, with ``RECHARGE_PRIORITY``: above restocking (it preempts a
  restock at the next action boundary) and below an order (a running order is not preempted:
  the robot docks after it, unless the next check says it must not start the next one).
- **Energy before a trip.** Before a goal starts, its energy is estimated from the KB's map:
  the drive from the base to each place the goal's items are believed at, to each place the
  goal names, and on to the dock (the robot must still get home to charge), times a detour
  factor, at ``battery_drain``'s Wh per metre, plus the arm's seconds per item moved and the
  idle drain. A goal whose estimate exceeds the level gets a recharge first, with the goal's own
  priority (nothing it outranks preempts the recharge; the goal resumes once it is charged).

The plan of a recharge goal is MoveBase to the dock, then Dock (``tmi/actions/dock.py``). A
robot already docked gets no recharge goal (it has charged as far as the Dock action goes).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from core.errors import QueryError
from planners.goals import ORDER_PRIORITY, REPLENISH_PRIORITY, Goal
from planners.state import DOCK_CLASS, DOCKED, told_answers

__all__ = ["RECHARGE_PRIORITY", "RECHARGE_KIND", "RechargeParams", "RechargeRule", "POWER_PREDICATES"]

RECHARGE_PRIORITY = (REPLENISH_PRIORITY + ORDER_PRIORITY) // 2
RECHARGE_KIND = "recharge"
#: the told predicates the rule reads (name -> arity); ``knowplan.power`` declares and tells them
POWER_PREDICATES = {
    "battery_level": 3,    # battery_level(Robot, Wh, Time): the latest level, timestamped
    "battery_capacity": 2,  # battery_capacity(Robot, Wh)
    "recharge_below": 2,   # recharge_below(Robot, Wh): the threshold of the low-battery check
    "battery_drain": 4,    # battery_drain(Robot, WhPerMetre, WhPerArmSecond, IdleWhPerSecond)
    DOCKED: 2,             # docked(Robot, Dock): told by the Dock action, retracted when it leaves
}


@dataclass(frozen=True)
class RechargeParams:
    """The energy estimate's assumptions, with units in their names."""

    detour_factor: float = 1.5      # driven path over straight-line distance between the stops
    stand_off_m: float = 0.8        # where the base stands in front of a furniture's front face
    arm_s_per_item: float = 60.0    # arm seconds to find, pick and place one item (retries included)
    idle_s_per_item: float = 90.0   # simulated seconds a goal takes per item (idle drain)
    reserve_wh: float = 2.0         # kept in hand on arrival at the dock
    max_failed_in_row: int = 2      # recharge goals that failed in a row before the rule stops posting


class RechargeRule:
    """Posts recharge goals for one robot from the battery facts in the KB."""

    def __init__(self, kb: Any, robot: str, params: RechargeParams | None = None):
        self.kb, self.robot = kb, robot
        self.params = params or RechargeParams()
        self.posted = 0
        self.failed_in_row = 0

    # ------------------------------------------------------------------ KB reads
    def _one(self, predicate: str, *args: str) -> dict | None:
        answers = told_answers(self.kb, predicate, self.robot, *args)
        return answers[0] if answers else None

    def level(self) -> float | None:
        """The latest told level (Wh), None when no battery is told."""
        answers = told_answers(self.kb, "battery_level", self.robot, "L", "T")
        return float(max(answers, key=lambda a: float(a["T"]))["L"]) if answers else None

    def threshold(self) -> float | None:
        answer = self._one("recharge_below", "W")
        return None if answer is None else float(answer["W"])

    def docked(self) -> bool:
        return bool(told_answers(self.kb, DOCKED, self.robot, "D"))

    def dock(self) -> str | None:
        """The dock nearest the base (straight line), None when the KB knows none."""
        try:
            docks = sorted(self.kb.individuals(cls=DOCK_CLASS))
        except QueryError:  # an ontology without the Dock class
            return None
        here = self._robot_xy()
        return min(docks, key=lambda d: math.dist(here, self._front(d)), default=None)

    # ------------------------------------------------------------------ the checks
    def recharge_goal(self, priority: int = RECHARGE_PRIORITY) -> Goal | None:
        dock = self.dock()
        if dock is None or self.docked() or self.failed_in_row >= self.params.max_failed_in_row:
            return None
        self.posted += 1
        return Goal(f"(docked {self.robot} {dock})", priority, RECHARGE_KIND, f"recharge_{self.posted}")

    def check(self, manager: Any) -> Goal | None:
        """Between actions: a recharge goal when the level is below the threshold (posted on ``manager``)."""
        level, threshold = self.level(), self.threshold()
        if level is None or threshold is None or level >= threshold or _recharging(manager):
            return None
        goal = self.recharge_goal()
        return None if goal is None else manager.post_goal(goal)

    def before_start(self, manager: Any, goal: Goal) -> Goal | None:
        """Before ``goal`` starts: a recharge to run first when its estimated energy exceeds the level."""
        level = self.level()
        if level is None or goal.kind == RECHARGE_KIND or self.estimate_wh(goal) <= level:
            return None
        priority = max(RECHARGE_PRIORITY, goal.priority)
        queued = [e.goal for e in manager.queue if e.goal.kind == RECHARGE_KIND]
        if queued:  # the low-battery check posted one already: it runs now, with the goal's priority
            queued[0].priority = max(queued[0].priority, priority)
            return queued[0]
        return self.recharge_goal(priority=priority)

    def finished(self, report: Any) -> None:
        """Count recharge goals that failed in a row (a dock that cannot be reached is not retried forever)."""
        if report.goal.kind == RECHARGE_KIND:
            self.failed_in_row = 0 if report.success else self.failed_in_row + 1

    # ------------------------------------------------------------------ the estimate
    def estimate_wh(self, goal: Goal) -> float:
        """Energy (Wh) to achieve ``goal`` and then reach the dock, from the KB's map and drains."""
        drain = self._one("battery_drain", "M", "A", "I")
        if drain is None:
            return 0.0
        per_m, per_arm_s, idle_per_s = (float(drain[k]) for k in ("M", "A", "I"))
        items, places = self._goal_objects(goal)
        stops = [self._front(p) for item in items for p in self._item_places(item)[:1]]
        stops += [self._front(p) for p in places]
        dock = self.dock()
        if dock is not None:
            stops.append(self._front(dock))
        route, here = 0.0, self._robot_xy()
        for stop in stops:
            route, here = route + math.dist(here, stop), stop
        p = self.params
        count = max(1, len(items))
        return (route * p.detour_factor * per_m + count * p.arm_s_per_item * per_arm_s
                + count * p.idle_s_per_item * idle_per_s + p.reserve_wh)

    def _goal_objects(self, goal: Goal) -> tuple[list[str], list[str]]:
        """The items and the furniture a goal formula names, in order."""
        words = goal.formula.replace("(", " ").replace(")", " ").split()
        furniture = set(self.kb.individuals(cls="Furniture"))
        item_ids = set(self.kb.individuals(cls="Item"))
        items = [w for w in words if w in item_ids]
        places = [w for w in words if w in furniture]
        return list(dict.fromkeys(items)), list(dict.fromkeys(places))

    def _item_places(self, item: str) -> list[str]:
        on = [a["F"] for a in self.kb.ask("on_physical", item, "F")]
        return on or [a["F"] for a in self.kb.ask("believed_at", item, "F")]

    def _front(self, furniture: str) -> tuple[float, float]:
        info = self.kb.furniture_info(furniture)
        pose, depth = info["pose"], float(info["size"][0])
        x, y, _ = pose.transform_point((depth / 2 + self.params.stand_off_m, 0.0, 0.0))
        return float(x), float(y)

    def _robot_xy(self) -> tuple[float, float]:
        pose = self.kb.pose_of(self.robot)
        return (0.0, 0.0) if pose is None else (float(pose.position[0]), float(pose.position[1]))


def _recharging(manager: Any) -> bool:
    """A recharge goal is queued or running."""
    entries = list(manager.queue) + ([manager.current] if manager.current is not None else [])
    return any(e.goal.kind == RECHARGE_KIND for e in entries)
