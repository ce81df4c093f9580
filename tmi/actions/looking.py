"""Looking: point the camera, fuse a few frames' detections per object, tell the KB.

Used by FindObj (search), PickObject (the close look before a grasp) and the release
check (is the item where it was let go?).
"""

from __future__ import annotations

import math
import time

import numpy as np

from core.detections import UNKNOWN_CLASS
from core.errors import SceneError
from core.geometry import Pose

from tmi.context import ActionRun, TmiContext

__all__ = ["look", "look_closely", "fuse_poses"]


def look(ctx: TmiContext, point, run: ActionRun, *, frames: int | None = None, only=None) -> set[str]:
    """Perceive around ``point``: the detections of ``frames`` camera frames are fused
    per object (median position, mean yaw about the first) into one KB perception.
    The ids seen (an object of a class the ontology does not know is left out: the KB
    cannot reason about it; the planning scene still avoids it)."""
    began = time.perf_counter()
    ctx.robot.point_camera_at(point)
    frames = ctx.params.look_frames if frames is None else int(frames)
    detections = ctx.perception.perceive(point, frames=frames, only=only)
    detections = relook_unknown(ctx, detections, run, frames=frames, only=only)
    run.add("perception", time.perf_counter() - began)
    by_id: dict[str, list] = {}
    for d in detections:
        by_id.setdefault(d.id, []).append(d)
    seen = set()
    for name, group in by_id.items():
        d = group[-1]
        pose = d.pose if len(group) == 1 else fuse_poses([g.pose for g in group])
        try:
            ctx.kb.perceived(d.id, d.cls, pose, d.size, d.confidence, d.time)
        except SceneError:  # an object of no class the ontology knows (an obstacle): not an individual
            continue
        seen.add(name)
    return seen


def relook_unknown(ctx: TmiContext, detections: list, run: ActionRun, *, frames: int, only=None) -> list:
    """What the detector could not name (class ``unknown``) is looked at again, closer: the
    camera centred on it, more frames (``unknown_relooks`` times at most). Named objects
    of the first look are kept; an object still unknown is left out, and a search goes on
    from its next viewpoint (FindObj: look from elsewhere)."""
    unknown = [d for d in detections if d.cls == UNKNOWN_CLASS]
    named = [d for d in detections if d.cls != UNKNOWN_CLASS]
    for _ in range(ctx.params.unknown_relooks):
        if not unknown or (only is not None and set(only) <= {d.id for d in named}):
            break   # nothing unrecognised, or everything asked for was recognised
        run.relooks += 1
        target = np.asarray(unknown[0].pose.position)
        ctx.robot.point_camera_at(target)
        again = ctx.perception.perceive(target, frames=max(frames, ctx.params.grasp_look_frames), only=only)
        known = {d.id for d in named}
        named += [d for d in again if d.cls != UNKNOWN_CLASS and d.id not in known]
        unknown = [d for d in again if d.cls == UNKNOWN_CLASS]
    return named


def look_closely(ctx: TmiContext, item: str, run: ActionRun) -> bool:
    """Before a grasp, from the base pose it is grasped from: perceive the target again
    over several frames (the pose noise of one detection is about the gripper's free
    play around a tall box or bottle). The belief is left as it was when not seen."""
    pose = ctx.kb.pose(item)
    if pose is None or ctx.params.grasp_look_frames <= 0:
        return False
    seen = look(ctx, np.asarray(pose.position), run, frames=ctx.params.grasp_look_frames, only={item})
    return item in seen


def fuse_poses(poses: list[Pose]) -> Pose:
    """One pose from several noisy detections of an item: the median position and the
    mean yaw (each yaw taken within a quarter turn of the first: a cuboid's half-turn
    symmetry)."""
    position = np.median(np.array([p.position for p in poses], float), axis=0)
    first = poses[0].yaw
    yaws = [first + ((p.yaw - first + math.pi / 2) % math.pi - math.pi / 2) for p in poses]
    return Pose.from_xyz_yaw(float(position[0]), float(position[1]), float(position[2]), float(np.mean(yaws)))
