"""Bodies made of boxes (a peg rail, a ring, a hanger frame, a mug with a handle).

Scene files hold boxes and cylinders; a demonstration's teacher (``evaluation.demos``)
adds shapes with apertures and pegs through ``add_compound``. A compound of ``mass`` 0
is fixed (a rail mounted on the table); otherwise it is a movable object of the world.
Each box is (centre, full size) in the body's frame.
"""

from __future__ import annotations

import numpy as np
import pybullet as p

from core.geometry import Pose
from sim.scene.fields import check_id
from sim.world import ITEM_FRICTION, SimWorld


def add_compound(world: SimWorld, id: str, cls: str, boxes, *, mass: float, pose: Pose,
                 colour=(0.6, 0.6, 0.6, 1.0)) -> int:
    """Build the compound in ``world`` at ``pose`` (its frame's origin) and register it by ``id``."""
    check_id(id)
    half = [list(np.asarray(size, float) / 2) for _, size in boxes]
    centres = [list(map(float, centre)) for centre, _ in boxes]
    collision = p.createCollisionShapeArray([p.GEOM_BOX] * len(boxes), halfExtents=half,
                                            collisionFramePositions=centres, physicsClientId=world.client)
    visual = p.createVisualShapeArray([p.GEOM_BOX] * len(boxes), halfExtents=half, visualFramePositions=centres,
                                      rgbaColors=[list(colour)] * len(boxes), physicsClientId=world.client)
    body = p.createMultiBody(mass, collision, visual, list(pose.position), list(pose.orientation),
                             physicsClientId=world.client)
    p.changeDynamics(body, -1, lateralFriction=ITEM_FRICTION, spinningFriction=0.001, rollingFriction=0.0005,
                     physicsClientId=world.client)
    corners = np.array([[c[i] + s * h[i] for i in range(3)] for c, h in zip(centres, half) for s in (-1, 1)])
    size = tuple(float(v) for v in corners.max(axis=0) - corners.min(axis=0))
    world._register(id, body, cls, size if mass > 0 else None)
    return body


def set_pose(world: SimWorld, id: str, pose: Pose) -> None:
    """Put a body at ``pose`` at rest (the teacher's hand; the learner never calls it)."""
    body = world.body_of(id)
    p.resetBasePositionAndOrientation(body, list(pose.position), list(pose.orientation), physicsClientId=world.client)
    p.resetBaseVelocity(body, [0, 0, 0], [0, 0, 0], physicsClientId=world.client)
