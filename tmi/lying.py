"""Cylinders lying on their side (issue 25, dev seed 11's chips tube): which way a perceived
cylinder's axis points, and the grasp across its diameter from above.

Perception fits a lying item with its extents along the pose's yaw, across it and up
(``sim.perception.Detection``): a cylinder's two equal extents are its diameter, the third
its axis. An upright one presents its diameter to any side grasp (``grasps._cylinder_grasps``);
a lying one presents its length to a level hand coming from its side, so it is taken from
above, the fingers closing across the diameter (the hand's horizontal nominal direction along
the axis: the closing direction, across it, stays horizontal; ``grasps.hand_axes`` with the
grasp's pitch of 90 degrees turns the approach straight down).

Pure numpy, like ``tmi.grasps``.
"""

from __future__ import annotations

import math

import numpy as np

from core.geometry import Pose, rotation_from_quaternion

__all__ = ["LYING_MARGIN_M", "TOP_DOWN_RAD", "lying_axis", "lying_cylinder_grasps", "fit_from_body", "held_model", "top_down"]

#: a cylinder is taken as lying only when its extents across the axis agree better than its
#: footprint's by this much (a squat upright mug's height is close to its diameter)
LYING_MARGIN_M = 0.01
#: the pitch of a grasp from above (the approach straight down)
TOP_DOWN_RAD = math.pi / 2
#: a lying axis must be this close to horizontal (the z part of its unit vector)
_HORIZONTAL_Z = 0.5


def _lying_index(size) -> tuple[int, float, float] | None:
    """(which cuboid axis is the cylinder's, diameter, length) when the extents say it lies
    along local x or y; None when its footprint's two extents are the closest pair (give
    or take ``LYING_MARGIN_M``): upright."""
    sx, sy, sz = (float(v) for v in size)
    lying = [(abs(sy - sz), 0, 0.5 * (sy + sz), sx), (abs(sx - sz), 1, 0.5 * (sx + sz), sy)]
    spread, index, diameter, length = min(lying)
    if spread + LYING_MARGIN_M >= abs(sx - sy) or length <= diameter:
        return None
    return index, diameter, length


def lying_axis(pose: Pose, size) -> tuple[np.ndarray, float, float] | None:
    """(horizontal unit axis, diameter, length) of a cylinder that lies on its side, from
    its perceived cuboid ``pose`` and ``size``; None when it stands upright."""
    found = _lying_index(size)
    if found is None:
        return None
    index, diameter, length = found
    axis = rotation_from_quaternion(pose.orientation)[:, index].copy()
    if abs(float(axis[2])) > _HORIZONTAL_Z:
        return None
    axis[2] = 0.0
    return axis / float(np.linalg.norm(axis)), diameter, length


def fit_from_body(size, shape: str) -> Pose:
    """The item's own frame (a cylinder's axis along its z) in the frame of its perceived
    cuboid (for a lying one: extents along the yaw, across it, up): the identity, except for
    a lying cylinder, whose axis runs along the cuboid's x or y. The motion planning attaches
    the item's body in its own frame: a lying tube attached in the cuboid's frame would
    stand upright in the hand, 23 cm tall."""
    found = _lying_index(size) if shape == "cylinder" else None
    if found is None:
        return Pose((0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0))
    half = math.sqrt(0.5)
    # z onto x: a quarter turn about y; z onto y: a quarter turn about -x
    return Pose((0.0, 0.0, 0.0), (0.0, half, 0.0, half) if found[0] == 0 else (-half, 0.0, 0.0, half))


def top_down(grasp) -> bool:
    """Whether ``grasp`` is taken from above (its only pitch is about 90 degrees)."""
    return bool(grasp.pitches) and min(grasp.pitches) >= TOP_DOWN_RAD - 1e-6


def lying_cylinder_grasps(pose: Pose, size, view, gripper, allowed, object_id: str):
    """The grasp from above of a cylinder lying on its side, or None when it stands upright
    (``lying_axis``): the fingers close across its middle, horizontally across the axis, the
    fingertips ``_gcp``'s depth past its centre; the hand's nominal (level) direction runs
    along the axis, the way turned away from the robot. Empty with a reason when the
    diameter does not fit the opening."""
    from tmi import grasps as gr

    lying = lying_axis(pose, size)
    if lying is None:
        return None
    axis, diameter, length = lying
    view = np.asarray(view, float)
    along = axis if float(axis @ view) >= 0.0 else -axis
    yaw = math.atan2(along[1], along[0])
    if not gripper.fits(diameter):
        return gr.GraspSet((), f"{object_id}: lying, diameter {diameter:.3f} m does not fit the opening "
                               f"{gripper.min_opening:.3f}..{gripper.max_opening - 2 * gripper.margin:.3f} m",
                           yaw, tuple(size))
    if allowed is not None and not gr._in_yaw_range(yaw, allowed) and not gr._in_yaw_range(yaw + math.pi, allowed):
        return gr.GraspSet((), f"{object_id}: lying, its axis is outside the allowed approach yaws", yaw, tuple(size))
    down = np.array([0.0, 0.0, -1.0])
    gcp = gr._gcp(np.asarray(pose.position, float), down, diameter, gripper)
    grasp = gr.Grasp(gcp=tuple(float(v) for v in gcp), gad=(float(along[0]), float(along[1]), 0.0),
                     gcd=tuple(float(v) for v in np.cross([0.0, 0.0, 1.0], [along[0], along[1], 0.0])),
                     width=diameter, approach_yaw=yaw, score=1.0, depth=length,
                     yaw_range=gr.yaw_limit(diameter, length, gripper), face="top", pitches=(TOP_DOWN_RAD,))
    return gr.GraspSet((grasp,), "", yaw, tuple(size))


def held_model(motion, item: str, world_from_ee: Pose, world_from_item: Pose, size, shape: str, *,
               settle_m: float = 0.0):
    """The item as ``motion`` (``interfaces.MotionPlanning``) attaches it to the hand at
    ``world_from_ee``, its perceived cuboid at ``world_from_item`` (``fit_from_body``);
    ``settle_m``: moved out of a wall or board it overlaps by at most that (perception noise)."""
    return motion.held(item, world_from_ee, world_from_item.compose(fit_from_body(size, shape)), settle_m=settle_m)
