"""Results of motion queries: a dataclass with a status enum (the TMI reads the status)."""

from __future__ import annotations

import enum
from dataclasses import dataclass, field

import numpy as np


class MotionStatus(enum.Enum):
    """Why a motion query ended; the TMI maps the failures to task-level causes."""

    SOLVED = "solved"
    BUDGET_EXHAUSTED = "budget_exhausted"  # no exact solution within the validity-check budget
    TIMEOUT = "timeout"  # the wall-clock safety net stopped the query (not a normal outcome)
    START_IN_COLLISION = "start_in_collision"
    GOAL_IN_COLLISION = "goal_in_collision"  # colliding_at_goal says with what
    NO_IK = "no_ik"  # the end-effector pose is out of reach
    PATH_IN_COLLISION = "path_in_collision"  # a straight (local-mode) path is blocked


@dataclass
class MotionResult:
    """One motion query's outcome.

    ``path`` holds joint vectors (arm) or (x, y, yaw) arrays (base), start to goal,
    interpolated finely enough to execute. ``colliding_at_goal`` holds the body ids in
    collision at the goal when that is why it failed (the robot's own id for a self
    collision); the caller maps ids to names. A SOLVED arm path is ``certified``: its
    straight edges are proven collision-free (``min_clearance_m``: the nearest approach
    measured while proving it, capped at the certifier's look-ahead).
    """

    status: MotionStatus
    path: list[np.ndarray] = field(default_factory=list)
    planning_time_s: float = 0.0
    validity_checks: int = 0
    colliding_at_goal: set[int] = field(default_factory=set)
    planner: str = ""
    goal: np.ndarray | None = None
    certified: bool = False  # every edge proven collision-free (``motion.certify``)
    min_clearance_m: float = float("nan")  # the smallest clearance seen while certifying

    @property
    def solved(self) -> bool:
        return self.status is MotionStatus.SOLVED
