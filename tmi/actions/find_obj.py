"""FindObj (paper IV.C.2): look for an item on a furniture from up to ``find_viewpoints``
viewpoints (straight on, then shifted sideways and back); a later FindObj of the same
item there goes on with the next viewpoints. Not seen -> NOT_FOUND and the KB forgets
the item's pose there.

The library's steps drive each viewpoint: ``point_camera`` moves the base to the view-
point (a fixed base looks from where it stands) and chooses where to point the camera,
``perceive`` looks at each of those points.
"""

from __future__ import annotations

import numpy as np

from planners.actions import Cause, Outcome

from tmi import poses as ps
from tmi.actions import steps as st
from tmi.actions.base import ActionHandler
from tmi.actions.looking import look
from tmi.actions.move_base import base_local
from tmi.context import ActionRun
from tmi.library import ActionSpec

__all__ = ["FindObj"]


class FindObj(ActionHandler):
    """Perceive ``item`` on ``place``."""

    required = ("item", "place")

    def _perform(self, spec: ActionSpec, args: dict, run: ActionRun) -> Outcome:
        ctx, memory = self.ctx, self.memory
        item, place = args["item"], args["place"]
        furniture = ps.furniture_of(ctx.kb.kb, place)
        key = (item, place)
        attempt = memory.look_attempts.get(key, 0)
        views = ctx.params.find_viewpoints if ctx.robot.mobile else 1  # a fixed base: one viewpoint
        for view in range(views):
            run.tries += 1
            if (view > 0 or attempt > 0) and run.exhausted():
                break
            if self._view(spec, furniture, item, attempt + view, run):
                memory.look_attempts[key] = 0
                return run.ok(f"{item} seen on {place} from view {attempt + view}")
        memory.look_attempts[key] = attempt + ctx.params.find_viewpoints
        ctx.kb.forget_pose(item, ctx.clock())
        unknown = f" ({run.relooks} closer looks at what was not recognised)" if run.relooks else ""
        return run.failed(Cause.NOT_FOUND, f"FindObj: {item} not seen on {place} from {run.tries} viewpoints{unknown}")

    def _view(self, spec: ActionSpec, furniture: ps.Furniture, item: str, view: int, run: ActionRun) -> bool:
        """One viewpoint's steps; whether the item was seen."""
        points = self._look_points(furniture, item)
        for step in spec.steps:
            if step.primitive == "point_camera":
                if view > 0 and self.ctx.robot.mobile and self._move_to_viewpoint(furniture, item, view, run):
                    return False  # the viewpoint cannot be reached: the next one
                points = self._look_points(furniture, item)
            elif step.primitive == "perceive":
                if any(item in look(self.ctx, point, run) for point in points):
                    return True
        return False

    def _look_points(self, furniture: ps.Furniture, item: str) -> list[np.ndarray]:
        """Where to point the camera: the item's believed pose, else each level's centre."""
        levels = furniture.levels or (furniture.size[2],)
        centre = np.asarray(furniture.pose.position[:2])
        above = self.ctx.params.look_above_level_m
        points = [np.array([centre[0], centre[1], z + above]) for z in levels]
        pose = self.ctx.kb.pose(item)
        if pose is not None:  # where it was seen last, then every level (it may have moved)
            points.insert(0, np.asarray(pose.position))
        return points

    def _move_to_viewpoint(self, furniture: ps.Furniture, item: str, view: int, run: ActionRun) -> bool:
        """Drive to the ``view``-th viewpoint; whether that failed."""
        pose = self.ctx.kb.pose(item)
        point = pose.position if pose is not None else furniture.pose.position
        # no believed pose: the whole furniture is looked over, the sideways views go to its ends
        span = None if pose is not None else furniture.size[1]
        goal = ps.viewpoint(furniture, point, view, self.ctx.base_model, span=span)
        failure = base_local(self.ctx, self.memory, goal, run)
        if failure is None:
            st.tell_base(self.ctx)
        return failure is not None
