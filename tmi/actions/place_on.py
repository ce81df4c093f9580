"""PlaceOn: put the held item on top of another item (a learned stacking task's goal).

The release pose comes from the learned relations (``learn``): the item's base touches the
support's top surface and its mass centre is above it, so the item is set upright with
its centre over the centre of the support's top, its bottom ``release_drop_m`` above it.
The rest is ReleaseObject's: the yaw loop (``max_yaw_tries``, the work budget of each
motion), every motion planned before anything moves, the open hand's way out, and a look
that checks the item rests where it was let go.
"""

from __future__ import annotations

import math

import numpy as np

from planners.actions import Cause, Outcome

from tmi import failures as fl
from tmi import make_safe as rc
from tmi import poses as ps
from tmi.actions.release import ReleaseObject
from tmi.context import ActionRun
from tmi.library import ActionSpec

__all__ = ["PlaceOn", "top_centre"]


def top_centre(pose, size) -> np.ndarray:
    """The centre of an upright item's top face (the support surface it offers)."""
    return np.asarray(pose.position, float) + np.array([0.0, 0.0, 0.5 * float(size[2])])


class PlaceOn(ReleaseObject):
    """Release the held ``item`` on the top of ``onto`` (which stands on ``place``)."""

    required = ("item", "onto", "place")

    def _perform(self, spec: ActionSpec, args: dict, run: ActionRun) -> Outcome:
        ctx, memory = self.ctx, self.memory
        item, onto, place = args["item"], args["onto"], args["place"]
        refused = rc.check_held(ctx, memory, item, run, "PlaceOn", "before placing it")
        if refused is not None:
            return refused
        pose, size = ctx.kb.pose(onto), ctx.kb.size(onto)
        if pose is None or size is None:
            return run.failed(Cause.NOT_FOUND, f"PlaceOn: where {onto} is is not known; look for it first", (onto,))
        slot = top_centre(pose, size)
        furniture = ps.furniture_of(ctx.kb.kb, place)
        shoulder = ctx.motion.shoulder()
        world_from_ee = ctx.robot.ee_pose()
        heading = math.atan2(slot[1] - shoulder[1], slot[0] - shoulder[0])
        tries: list[fl.TryRecord] = []
        max_tries = ctx.params.max_yaw_tries if spec.yaw_variation else 1
        for yaw in fl.yaw_schedule(heading, step=ctx.params.yaw_step_rad, max_tries=max_tries):
            if run.tries and run.exhausted():
                break
            run.tries += 1
            # ``onto`` is the support the held item may touch on the way down (not the table)
            attempt = self._plan_try(spec, item, onto, furniture, False, slot, yaw, world_from_ee, run)
            tries.append(attempt.record)
            if attempt.record.stage == "ok":
                return self._execute(spec, item, onto, False, attempt, run)
        diagnosis = fl.classify_motion_failures(item, tries, timed_out=run.exhausted())
        return run.failed(diagnosis.cause, f"PlaceOn: {diagnosis.message}", diagnosis.objects)
