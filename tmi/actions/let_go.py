"""Letting go cleanly (issue 25): right after the fingers opened, the robot's contact sensing
says whether the released item still touches the hand (a can held askew wedges between a
finger and the palm and stays pressed on them); if it does, the open hand backs off along the
contacts' normals, away from the item, in small straight steps, until nothing touches it,
before any retreat. Retreating with the item still pressed on a finger carried it along
(seen: 10 cm back and 8 cm up off a counter, then it fell)."""

from __future__ import annotations

from typing import Callable

import numpy as np

from core.geometry import Pose
from core.status import ExecutionStatus
from tmi.actions import steps as st
from tmi.context import ActionRun, TmiContext, TmiMemory

__all__ = ["touching", "away_from", "free_hand", "retreat_watched"]


def touching(ctx: TmiContext, item: str) -> tuple:
    """The hand's contacts with ``item`` now: (part, normal toward the robot, force)."""
    sense = getattr(ctx.arm_executor, "hand_contacts", None)
    return tuple(sense(item)) if sense is not None else ()


def away_from(contacts, min_weight_n: float = 0.1) -> np.ndarray | None:
    """The unit direction that takes the hand off the item: the contacts' normals (each
    from the item toward the robot) weighted by their forces (a light touch counts as
    ``min_weight_n``); None when they cancel out (the item pinched from opposite sides)."""
    total = np.zeros(3)
    for contact in contacts:
        normal, force = contact[1], contact[2]
        total += max(float(force), min_weight_n) * np.asarray(normal, float)
    norm = float(np.linalg.norm(total))
    return total / norm if norm > 1e-6 else None


def free_hand(ctx: TmiContext, memory: TmiMemory, item: str, place: str, run: ActionRun, *,
              force_n: float | None = None) -> bool:
    """Back the open hand off ``item`` while it still presses on it (a contact of at least
    ``release_free_force_n``; a lighter touch the retreat slides past): at most
    ``release_free_steps`` straight steps along ``away_from``, the first
    ``release_free_step_m`` long, halved whenever the push comes from the other side (the
    item between the fingers with a few millimetres of play: a full step sideways presses it
    on the other finger). Each step is a ``release_free`` motion with the parts that
    pressed. Whether the hand ends without pressing on the item. ``force_n``: the least
    force that counts as pressing (default ``release_free_force_n``; 0: any touch)."""
    params = ctx.params
    least = params.release_free_force_n if force_n is None else float(force_n)
    step, previous = params.release_free_step_m, None
    for _ in range(params.release_free_steps):
        contacts = [c for c in touching(ctx, item) if c[2] >= least]
        if not contacts:
            return True
        direction = away_from(contacts)
        ee = ctx.robot.ee_pose()
        if direction is None:                       # pinched from both sides: back along the fingers
            direction = -ee.matrix()[:3, 2]
        if previous is not None and float(direction @ previous) < 0.0:
            step *= 0.5
        previous = direction
        goal = Pose(tuple(float(v) for v in np.asarray(ee.position) + step * direction), ee.orientation)
        result = ctx.motion.cartesian(st.arm_q(ctx), goal, ctx.motion.checker(exclude=[item, place]))
        run.motion("release_free", result, touching=sorted({c[0] for c in contacts}),
                   force_n=round(float(max(c[2] for c in contacts)), 2))
        if not result.solved:
            return False
        st.follow(ctx, memory, result.path, run, allowed=(item, place), phase="release_free")
    return not [c for c in touching(ctx, item) if c[2] >= least]


def retreat_watched(ctx: TmiContext, memory: TmiMemory, item: str, place: str, run: ActionRun, *, phase: str,
                    plan_path: Callable[[], list | None], fallback) -> object:
    """The open hand's way out after a release, stopped by any touch of the released item
    (it is not among the contacts the motion may make): an item still settling after the
    hand let go (a tall carton rocking back upright) leans on a finger and the way out drags
    it along. Stopped on it, the hand backs off it (``free_hand``) and the way out is planned
    again from there, at most ``release_retreat_stops`` times; then, the last time, touching
    it is allowed (the hand must get out). ``plan_path`` plans the way out from where the
    hand is (None: none found, ``fallback`` is followed). The executor's last result.

    Each way out starts from a hand that does not touch the item at all: a contact there at
    a motion's start is one the executor lets last while the motion leaves it (a carried
    item resting on a board), so a light touch left by ``free_hand`` (under
    ``release_free_force_n``) was dragged along (the demo's milk carton: 3.6 cm)."""
    result = None
    stops = ctx.params.release_retreat_stops
    for stop in range(stops + 1):
        if stop < stops and touching(ctx, item):
            free_hand(ctx, memory, item, place, run, force_n=0.0)
        path = plan_path() or fallback
        allowed = (place,) if stop < stops else (item, place)
        result = st.follow(ctx, memory, path, run, allowed=allowed, phase=phase)
        if result.status is not ExecutionStatus.COLLISION or item not in tuple(result.contacts):
            return result
        run.executed(f"{phase}_touched", result, touching=[item])
        free_hand(ctx, memory, item, place, run)
    return result
