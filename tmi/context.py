"""What every TMI action handler shares: a frozen context, an explicit memory, one run.

- ``TmiContext`` (frozen): the KB view, the robot, perception, the executors, the
  motion-planning interface, the action library, the clock and the parameters.
- ``TmiMemory``: what persists between actions, and nothing else: the held item, look
  attempts, failed picks, IK verdicts.
- ``ActionRun``: the book-keeping of one action: motions, tries, seconds per phase, the
  work budget (validity checks) and the seeds of its queries. Each query's seed is
  derived from (episode seed, action index, try, query within the try), so it does not
  shift with how much work ran before.
"""

from __future__ import annotations

import time
import zlib
from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np

from core.geometry import Pose
from planners.actions import Action, Cause, Outcome

from tmi.grasps import GripperModel
from tmi.interfaces import ArmExecutor, BaseExecutor, MotionPlanning, Perception, PlanningScene, RobotBody
from tmi.kbview import KbView
from tmi.library import ActionLibrary
from tmi.params import TmiParams
from tmi.poses import BasePoseModel

__all__ = ["TmiContext", "TmiMemory", "HeldState", "ActionRun"]


@dataclass
class HeldState:
    """What the hand holds, as the TMI believes it: item, its pose in the hand, its size."""

    item: str
    ee_from_item: Pose
    size: tuple[float, float, float]
    shape: str = "box"
    picked_at: Pose | None = None  # the item's (upright) pose when it was grasped


@dataclass(frozen=True)
class TmiContext:
    """The parts an action handler works with; built once per executor."""

    kb: KbView
    robot: RobotBody
    perception: Perception
    arm_executor: ArmExecutor
    base_executor: BaseExecutor
    scene: PlanningScene
    motion: MotionPlanning
    library: ActionLibrary
    clock: Callable[[], float]
    params: TmiParams
    gripper: GripperModel
    base_model: BasePoseModel
    shape_of: Callable[[str], str]
    max_reach: float
    seed: int = 0
    skills: Any = None  # a tmi.interfaces.SkillRunner (learned skills, e.g. ShakeOut), or None


@dataclass
class TmiMemory:
    """What the TMI remembers from one action to the next."""

    held: HeldState | None = None
    look_attempts: dict[tuple[str, str], int] = field(default_factory=dict)  # (item, place) -> viewpoints used
    pick_failures: dict[str, int] = field(default_factory=dict)  # failed picks per item (shift the base)
    #: (item, place) -> the slot points of its failed releases there (the next try takes another)
    release_failures: dict[tuple[str, str], list] = field(default_factory=dict)
    ik_failures: dict[tuple, Any] = field(default_factory=dict)  # IK verdicts that need no second query
    #: item -> the arm's room its last blocked pick needed (a set-aside for it keeps out of it)
    arm_room: dict[str, list] = field(default_factory=dict)
    world_signature: tuple = ()  # the believed item poses the IK verdicts were found in
    actions_run: int = 0  # index of the next action (part of every query's seed)

    def held_ids(self) -> list[str]:
        return [self.held.item] if self.held else []


class ActionRun:
    """Book-keeping of one action: motions, tries, seconds per phase, work and seeds."""

    def __init__(self, action: Action, *, index: int, seed: int, params: TmiParams):
        self.action = action
        self.index = int(index)
        self.seed = int(seed)
        self.params = params
        self.motions: list[dict[str, Any]] = []
        self.tries = 0
        self.relooks = 0              # closer looks at unknown detections (tmi.actions.looking)
        self.arm_room: list[tuple] = []  # link boxes of IK solutions movable objects spoiled (tmi.actions.arm_room)
        self.checks_used = 0
        self.timings = {"tmi": 0.0, "motion": 0.0, "execution": 0.0, "perception": 0.0}
        self.started = time.perf_counter()
        self._queries = 0
        self._try_of_queries = -1

    # ------------------------------------------------------------ budget and seeds
    def charge(self, checks: int) -> None:
        """Count validity checks done outside a recorded motion (IK, verdict checks)."""
        self.checks_used += max(0, int(checks))

    def exhausted(self) -> bool:
        """Whether the action's work budget (or, as a safety net only, its time) is spent."""
        if self.checks_used >= self.params.max_checks_per_action:
            return True
        return time.perf_counter() - self.started > self.params.safety_time_s_per_action

    def query_checks(self, per_query: int | None = None) -> int:
        """The validity-check budget of the next query: the per-query limit, or what is
        left of the action's budget, whichever is smaller (never below the minimum)."""
        limit = self.params.max_checks_per_query if per_query is None else int(per_query)
        left = self.params.max_checks_per_action - self.checks_used
        return max(self.params.min_checks_per_query, min(limit, left))

    def query_seed(self) -> int:
        """A seed for the next motion or IK query of this action, from (episode seed,
        action index, try, query within the try): the same whatever ran before."""
        if self._try_of_queries != self.tries:
            self._try_of_queries, self._queries = self.tries, 0
        self._queries += 1
        entropy = [self.seed & 0xFFFFFFFF, self.index, self.tries, self._queries]
        return int(np.random.SeedSequence(entropy).generate_state(1)[0] & 0x7FFFFFFF)

    def side_seed(self, purpose: str) -> int:
        """A seed for an alternative query (``purpose`` names it) that leaves the seeds of
        the try's next queries as they would be without it: a fallback that finds
        nothing then changes nothing after it."""
        entropy = [self.seed & 0xFFFFFFFF, self.index, self.tries, self._queries, zlib.crc32(purpose.encode())]
        return int(np.random.SeedSequence(entropy).generate_state(1)[0] & 0x7FFFFFFF)

    # ------------------------------------------------------------ records
    def add(self, phase: str, seconds: float) -> None:
        self.timings[phase] = self.timings.get(phase, 0.0) + seconds

    def motion(self, kind: str, result, **extra) -> None:
        """Record a planned motion (and charge its validity checks to the budget)."""
        checks = int(getattr(result, "validity_checks", 0))
        self.checks_used += checks
        self.motions.append({
            "kind": kind,
            "status": result.status.name,
            "time_s": float(getattr(result, "planning_time_s", 0.0)),
            "checks": checks,
            "planner": getattr(result, "planner", ""),
            **extra,
        })

    def executed(self, kind: str, result, **extra) -> None:
        """Record an execution on the robot that did not run through (or a recovery's)."""
        self.motions.append({
            "kind": kind, "status": result.status.name, "time_s": float(getattr(result, "duration_s", 0.0)),
            "checks": 0, "planner": "", **extra,
        })

    def details(self) -> dict[str, Any]:
        total = time.perf_counter() - self.started
        accounted = sum(v for k, v in self.timings.items() if k != "tmi")
        self.timings["tmi"] = max(0.0, total - accounted)
        return {"motions": self.motions, "tries": self.tries, "checks": self.checks_used,
                "timings": dict(self.timings)}

    def ok(self, message: str = "") -> Outcome:
        return Outcome.ok(self.action, message=message, **self.details())

    def failed(self, cause: Cause, message: str, objects=()) -> Outcome:
        return Outcome.failed(self.action, cause, message, objects=tuple(objects), **self.details())
