"""A perceived item's pose moved out of the fixed bodies it cannot be inside.

Perception places an item with noise: an item standing against a shelf's back wall is
believed a centimetre deeper, inside the wall, or a millimetre into the board under it.
Carried in the hand at that believed pose, the item's model starts every held motion in
collision with the furniture (START_IN_COLLISION), although the real item touches nothing
that its lifting does not clear. ``settled_pose`` moves the pose out of the fixed bodies
(jointless and massless: furniture, floor) it overlaps by at most ``max_depth_m``, as the
physics keeps the real item out; a deeper overlap is not noise and is left to the checks.
"""

from __future__ import annotations

from typing import Iterable

import numpy as np
import pybullet as p

from core.geometry import Pose
from motion.collision import is_fixed

__all__ = ["settled_pose"]

#: rounds of pushing out (one overlap pushed out may reveal the next, e.g. wall then board)
SETTLE_ROUNDS = 4


def settled_pose(client: int, body: int, world_from_body: Pose, obstacles: Iterable[int], *,
                 max_depth_m: float, clearance_m: float = 0.001) -> Pose:
    """``world_from_body`` moved (translated only) out of every fixed body of ``obstacles``
    that ``body`` placed there overlaps by at most ``max_depth_m``, ``clearance_m`` clear of
    it; unchanged when nothing overlaps, or when an overlap is deeper (not perception noise).
    ``body`` is put back where it was."""
    fixed = [b for b in obstacles if b != body and is_fixed(client, b)]
    if max_depth_m <= 0.0 or not fixed:
        return world_from_body
    saved = p.getBasePositionAndOrientation(body, physicsClientId=client)
    position = np.asarray(world_from_body.position, float)
    moved = np.zeros(3)
    try:
        for _ in range(SETTLE_ROUNDS):
            p.resetBasePositionAndOrientation(body, (position + moved).tolist(), world_from_body.orientation,
                                              physicsClientId=client)
            push = np.zeros(3)
            for obstacle in fixed:
                for point in p.getClosestPoints(body, obstacle, 0.0, physicsClientId=client):
                    depth = -float(point[8])
                    if depth > max_depth_m:
                        return world_from_body  # inside it for real, or the belief is wrong: not noise
                    # contactNormalOnB points from the obstacle towards the item
                    step = (depth + clearance_m) * np.asarray(point[7], float)
                    push = np.where(np.abs(step) > np.abs(push), step, push)
            if not push.any():
                break
            moved += push
        if float(np.linalg.norm(moved)) > max_depth_m + clearance_m:
            return world_from_body
        return Pose(tuple(float(v) for v in position + moved), world_from_body.orientation)
    finally:
        p.resetBasePositionAndOrientation(body, saved[0], saved[1], physicsClientId=client)
