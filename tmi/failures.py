"""Failure handling (paper III.B.4 (D), IV.C.4): adjust the goal, then explain the failure.

(i) When motion planning fails for a grasp, the approach yaw is varied about the initial
orientation in steps of ``TmiParams.yaw_step_deg``, alternating sides (by default 0, +8, -8,
+16, -16, ... degrees), at most ``TmiParams.max_yaw_tries`` tries (by default 11: -40..40
degrees), within the action's work budget.
(ii) When every try fails, the failures are classified into a ``Cause`` the task planner
can act on: ``OUT_OF_REACH`` (insert a MoveBase) only where a reach check said so (the
goal beyond the arm's reach, or no IK solution of the goals before planning),
``BLOCKED_BY`` with the names of the objects in the way of the whole motion, not only its
goal (relocate them), ``NO_GRASP``, ``NOT_FOUND``, and at execution time ``GRASP_LOST`` /
``RELEASE_FAILED``.
"""

from __future__ import annotations

import math
from collections import Counter
from dataclasses import dataclass
from typing import Iterable

from core.errors import DomainError
from planners.actions import Cause

__all__ = [
    "YAW_STEP_DEG",
    "MAX_TRIES",
    "yaw_schedule",
    "TryRecord",
    "merge_records",
    "Diagnosis",
    "classify_motion_failures",
    "best_approach_blockers",
    "gripper_holds",
    "release_ok",
]

#: module constant -> the ``TmiParams`` field it reads (the one source of the defaults)
_DEFAULTS = {"YAW_STEP_DEG": "yaw_step_deg", "MAX_TRIES": "max_yaw_tries"}


def _default(name: str):
    """A default of ``TmiParams``, read on first use: tmi.params imports OMPL (the motion
    budgets), and ``import tmi`` stays light."""
    from tmi.params import TmiParams

    return getattr(TmiParams, name)


def __getattr__(name: str):
    """``YAW_STEP_DEG`` and ``MAX_TRIES``: the defaults of ``TmiParams.yaw_step_deg`` and ``max_yaw_tries``."""
    if name in _DEFAULTS:
        return _default(_DEFAULTS[name])
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def yaw_schedule(
    initial: float = 0.0,
    *,
    step: float | None = None,
    max_tries: int | None = None,
    limit: float | None = None,
) -> list[float]:
    """Approach yaws to try, in order: initial, initial+step, initial-step, +2 step, ...

    ``step`` (radians) and ``max_tries`` default to ``TmiParams.yaw_step_deg`` and
    ``TmiParams.max_yaw_tries``. ``limit`` (radians) drops offsets whose magnitude exceeds
    it, e.g. where a box's chord no longer fits the gripper; with the defaults the offsets
    span -40..40 degrees.
    """
    if step is None:
        step = math.radians(_default("yaw_step_deg"))
    if max_tries is None:
        max_tries = _default("max_yaw_tries")
    if max_tries < 1:
        raise DomainError(f"expected max_tries >= 1, got {max_tries}")
    offsets = [0.0]
    k = 1
    while len(offsets) < max_tries:
        offsets.append(k * step)
        if len(offsets) < max_tries:
            offsets.append(-k * step)
        k += 1
    if limit is not None:
        offsets = [o for o in offsets if abs(o) <= limit + 1e-9]
    return [initial + o for o in offsets]


def yaw_offsets(**kwargs) -> list[float]:
    """The offsets of ``yaw_schedule`` about zero."""
    return yaw_schedule(0.0, **kwargs)


@dataclass
class TryRecord:
    """What one try (one approach yaw) of a pick or release ended with.

    ``stage`` names where it failed: ``ik`` (no IK solution for a goal), ``ik_collision``
    (every IK solution collides), ``line`` (the straight hand line to a reachable goal
    cannot be followed: a joint limit or a wrist flip on the way), ``plan`` (the motion
    planner failed, or the path collides) or ``ok``. ``check`` names the check that found
    an ``ik`` / ``ik_collision`` goal unreachable (``reach pre-check (grasp)``: the cheap
    IK + collision check of the goals before any motion is planned).
    ``blockers`` are KB ids of the movable objects in the way: at the goal, or at any
    state of the path (the swept hand and held item) when only movable objects stand there;
    ``reach`` is the distance from the arm base to the goal and ``max_reach`` the arm's.
    """

    yaw: float
    stage: str
    motion: str = ""
    status: str = ""
    blockers: tuple[str, ...] = ()
    reach: float = 0.0
    max_reach: float = math.inf
    message: str = ""
    check: str = ""


@dataclass(frozen=True)
class Diagnosis:
    """The explanation of a failed action: cause, the objects it is about, a message."""

    cause: Cause
    objects: tuple[str, ...] = ()
    message: str = ""


def classify_motion_failures(
    target: str,
    tries: Iterable[TryRecord],
    *,
    occluders: Iterable[str] = (),
    timed_out: bool = False,
) -> Diagnosis:
    """Explain why every try failed, in the terms of the paper's section III.B.4 (D).

    - IK solutions, or any state of the approach's path, collide with named movable
      objects -> BLOCKED_BY the fewest of them that block one approach
      (``best_approach_blockers``), else the KB's occluders of the target (relocate them
      first). A failure with a movable blocker is never out of reach.
    - The goal lies beyond the arm's reach from this base pose and IK found nothing
      -> OUT_OF_REACH (the planner inserts a MoveBase).
    - The reach checks (IK + collision of the goals, before any motion is planned) found
      no goal of any try reachable -> OUT_OF_REACH as well (the arm's workspace is not a
      ball; from another base pose it may be reachable); the message names the checks.
    - Otherwise MOTION_FAILED (a planner that found no path, a straight line that cannot
      be followed).
    """
    tries = list(tries)
    occluders = tuple(o for o in occluders if o != target)
    if not tries:
        if occluders:
            return Diagnosis(Cause.BLOCKED_BY, occluders, f"{target}: blocked by {', '.join(occluders)}")
        return Diagnosis(Cause.MOTION_FAILED, (), f"{target}: no try was made (time limit)")
    names = best_approach_blockers(target, tries)
    if names or (occluders and any(t.stage in ("ik_collision", "plan") for t in tries)):
        # something movable stands in the way of some approach: relocating it is the remedy,
        # whatever the other approaches met (never "out of reach")
        names = names or occluders
        return Diagnosis(
            Cause.BLOCKED_BY,
            names,
            f"{target}: the best of {len(tries)} approaches collides with {', '.join(names)}",
        )
    beyond = [t for t in tries if t.stage == "ik" and t.reach > t.max_reach]
    if len(beyond) == len(tries):
        t = beyond[0]
        return Diagnosis(
            Cause.OUT_OF_REACH,
            (),
            f"{target}: reach check: goal {t.reach:.2f} m from the arm base, beyond its reach of {t.max_reach:.2f} m",
        )
    if all(t.stage in ("ik", "ik_collision") for t in tries):
        return Diagnosis(Cause.OUT_OF_REACH, (), f"{target}: {_unreachable(tries)}")
    stages = Counter(t.stage for t in tries)
    detail = ", ".join(f"{k}: {v}" for k, v in sorted(stages.items()))
    suffix = " before the work budget ran out" if timed_out else ""
    return Diagnosis(Cause.MOTION_FAILED, (), f"{target}: no motion found in {len(tries)} tries{suffix} ({detail})")


def _unreachable(tries: list[TryRecord]) -> str:
    """Why no try reached its goals, naming the checks that said so (every try is ``ik`` or
    ``ik_collision``): IK found nothing, or only solutions that hit fixed things (the
    furniture's boards, the robot itself); no relocation helps, another base pose may."""
    named = (t.check or f"IK of {t.motion or 'a goal'}" for t in tries)
    checks = ", ".join(sorted({check for joined in named for check in joined.split(", ")}))
    if any(t.stage == "ik_collision" for t in tries):
        return (f"{checks}: every arm configuration reaching it hits the furniture or the robot from this "
                f"base pose ({len(tries)} approach yaws)")
    return f"{checks}: no IK solution for any of {len(tries)} approach yaws from this base pose"


def best_approach_blockers(target: str, tries: Iterable[TryRecord]) -> tuple[str, ...]:
    """The fewest movable objects that block one approach: moving them frees that approach.

    Not the union over every approach yaw: an item 25 cm to the side that a wide
    approach grazes is no reason to move it when a straight approach is blocked by one.
    Ties go to the earlier try (closer to the preferred approach); a try's own order is kept
    (its hand variants' blockers, the one blocking the most variants first).
    """
    sets = [tuple(b for b in dict.fromkeys(t.blockers) if b != target) for t in tries]
    sets = [blockers for blockers in sets if blockers]
    return min(sets, key=len) if sets else ()


def gripper_holds(opening: float, expected_width: float, *, min_opening: float, slack: float) -> bool:
    """Whether the finger opening says something is held (the paper reads the joint values).

    Fingers that closed fully (below ``min_opening``, ``TmiParams.fingers_closed_m``) hold
    nothing; fingers stopped within ``slack`` of the object's width hold it. No lower bound
    near the width: fingers that hold a box turned in the hand across a corner, or a can
    off its axis, stop well short of the width (0.031 m on a 0.065 m box, 0.015 m on a can)
    and do hold it.
    """
    return opening > min_opening and opening <= expected_width + slack


#: a released item perceived farther than this in height from where it was set is not resting there
RELEASE_TOLERANCE_Z_M = 0.03


def release_ok(intended, observed, *, tolerance_xy: float = 0.05, tolerance_z: float = RELEASE_TOLERANCE_Z_M) -> bool:
    """Whether an object perceived at ``observed`` rests where it was released (``intended``)."""
    if observed is None:
        return False
    dx = observed[0] - intended[0]
    dy = observed[1] - intended[1]
    dz = observed[2] - intended[2]
    return math.hypot(dx, dy) <= tolerance_xy and abs(dz) <= tolerance_z


def merge_records(yaw: float, records: list) -> TryRecord:
    """One record for a yaw from its hand variants: the most informative failure (a plan
    failure over a line that cannot be followed over an IK collision over no IK) and every
    movable object any variant collides with, those blocking the most variants first (ties:
    the earlier variant). A variant that meets only furniture does not clear the others'
    blockers: with them moved, that approach's other variants may pass, and a failure with a
    blocker is never "out of reach" (the rule that every colliding variant must name one
    dropped the tea box in the way of a level hand because a tilted hand grazed the board)."""
    if not records:
        return TryRecord(yaw, "ik", status="NO_IK")
    rank = {"plan": 0, "line": 1, "ik_collision": 2, "ik": 3}
    best = min(records, key=lambda r: rank.get(r.stage, 4))
    counts: Counter = Counter()
    first: dict[str, int] = {}
    for index, record in enumerate(records):
        for blocker in dict.fromkeys(record.blockers):
            counts[blocker] += 1
            first.setdefault(blocker, index)
    blockers = tuple(sorted(counts, key=lambda b: (-counts[b], first[b])))
    checks = ", ".join(dict.fromkeys(r.check for r in records if r.check))
    return TryRecord(yaw, best.stage, best.motion, best.status, blockers, best.reach, best.max_reach,
                        best.message, check=checks if best.stage in ("ik", "ik_collision") else best.check)
