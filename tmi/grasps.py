"""Grasp synthesis from a perceived bounding cuboid (paper III.B.1 (D), Figure 5b).

A grasp is the triple the paper names: the Grasp Centre Point (GCP), the Gripper
Approaching Direction (GAD) and the Gripper Closing Direction (GCD). Only side
approaches from the robot's side are produced (overhand grasps are excluded as in the
paper: shelves leave no room above the items). The closing direction is the horizontal
axis across the face pair that fits the gripper opening.

Pure numpy: no simulator, no planner. ``grasp_pose`` turns a grasp into an end-effector
pose whose z axis is the GAD and whose y axis is the GCD (the Panda convention: the
fingers slide along the hand's y axis).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from core.errors import DomainError
from core.geometry import Pose, rotation_from_quaternion, wrap_angle
# the hand poses of a grasp live in tmi/hand_poses.py; re-exported so callers keep one name
from tmi.hand_poses import grasp_pose, hand_axes, horizontal_gad, lift_pose, postgrasp_pose, pregrasp_pose

__all__ = ["GripperModel", "Grasp", "GraspSet", "synthesize_grasps", "grasp_pose", "pregrasp_pose", "postgrasp_pose",
           "closing_width", "clearance", "yaw_limit", "hand_axes", "horizontal_gad", "lift_pose"]

_Z = np.array([0.0, 0.0, 1.0])


@dataclass(frozen=True)
class GripperModel:
    """A parallel-jaw gripper: the range of its opening and the depth of its fingers.

    ``margin`` is the clearance kept on each side between an open finger and the object
    when approaching, so an object fits when ``width + 2 * margin <= max_opening``.
    The grasp centre (the end-effector frame) sits at the fingertips. ``finger_depth`` is
    how far the fingers reach from it back to the palm; ``pad_centre`` is where along them
    the object's centre is best held (squeezing a cylinder at the tips pushes it out).
    ``finger_length`` is how much of the object's depth the fingers enclose (sets how far
    a box may be turned in the hand, see ``closing_width``).
    """

    max_opening: float = 0.08
    finger_depth: float = 0.045
    finger_length: float = 0.045
    pad_centre: float = 0.02
    palm_clearance: float = 0.005
    min_opening: float = 0.005
    margin: float = 0.002

    def fits(self, width: float) -> bool:
        """Whether an object ``width`` wide can be approached open and closed upon."""
        return self.min_opening <= width and width + 2.0 * self.margin <= self.max_opening


@dataclass(frozen=True)
class Grasp:
    """One grasp: GCP (world point), GAD and GCD (world unit vectors), closing width.

    ``approach_yaw`` is the world yaw of the GAD; ``yaw_range`` is how far (radians,
    each side) the approach yaw may turn about the vertical through the GCP while the
    chord along the GCD still fits the gripper (``inf`` for a cylinder).
    """

    gcp: tuple[float, float, float]
    gad: tuple[float, float, float]
    gcd: tuple[float, float, float]
    width: float
    approach_yaw: float
    score: float
    depth: float = 0.0  # object extent along the GAD (for the chord at a yaw offset)
    yaw_range: float = math.inf
    face: str = ""  # which face the hand enters through: "+x", "-x", "+y", "-y", "side"
    clearance: float = math.inf  # free play of the open fingers about the item (``clearance``)
    pitches: tuple[float, ...] = ()  # the only hand pitches it is taken at (() : the params'; ``tmi.lying``)


@dataclass(frozen=True)
class GraspSet:
    """Candidate grasps, best first; empty with a ``reason`` when nothing fits."""

    grasps: tuple[Grasp, ...] = ()
    reason: str = ""
    initial_yaw: float = 0.0  # the centre of the reachable approach directions
    object_size: tuple[float, float, float] = (0.0, 0.0, 0.0)
    meta: dict = field(default_factory=dict, compare=False)

    def __bool__(self) -> bool:
        return bool(self.grasps)

    def split(self, min_clearance: float) -> tuple["GraspSet", "GraspSet"]:
        """(the grasps with at least ``min_clearance`` of free play, the tighter ones), each
        best first and centred on its own best approach: the tight ones are for when no
        roomier grasp can be made."""
        roomy = tuple(g for g in self.grasps if g.clearance >= min_clearance)
        tight = tuple(g for g in self.grasps if g.clearance < min_clearance)

        def subset(grasps):
            initial = self.initial_yaw if grasps and grasps[0] is self.best else (
                grasps[0].approach_yaw if grasps else self.initial_yaw)
            return GraspSet(grasps, "" if grasps else self.reason, initial, self.object_size, self.meta)

        return subset(roomy), subset(tight)

    def __len__(self) -> int:
        return len(self.grasps)

    def __iter__(self):
        return iter(self.grasps)

    def __getitem__(self, index: int) -> Grasp:
        return self.grasps[index]

    @property
    def best(self) -> Grasp | None:
        return self.grasps[0] if self.grasps else None


def _unit(v) -> np.ndarray:
    v = np.asarray(v, float)
    n = float(np.linalg.norm(v))
    if n < 1e-12:
        raise DomainError(f"expected a non-zero vector, got {v.tolist()}")
    return v / n


def closing_width(grasp: Grasp, yaw_offset: float = 0.0, gripper: GripperModel | None = None) -> float:
    """The opening the fingers need after turning the hand by ``yaw_offset``.

    Parallel fingers closing on a box turned by theta must clear its extent across the
    closing direction, ``w |cos| + L |sin|``, where w is the width across the GCD and L
    the part of the depth the fingers enclose (``min(depth, finger_length)``: the
    fingertips reach only that far past the near face). A cylinder presents its diameter.
    """
    if math.isinf(grasp.yaw_range):
        return grasp.width
    gripper = gripper or GripperModel()
    enclosed = min(grasp.depth, gripper.finger_length)
    return grasp.width * abs(math.cos(yaw_offset)) + enclosed * abs(math.sin(yaw_offset))


def clearance(grasp: Grasp, gripper: GripperModel, yaw_offset: float = 0.0, *, width_noise: float = 0.0) -> float:
    """The free play (both sides together, metres) between the open fingers and the item:
    the opening minus the chord they must clear at ``yaw_offset`` (``closing_width``) and
    ``width_noise``, how much wider than perceived the item may be. Fingers with little of
    it brush the item on the way in and push it away, or close on its edge."""
    return gripper.max_opening - closing_width(grasp, yaw_offset, gripper) - width_noise


def yaw_limit(width: float, depth: float, gripper: GripperModel) -> float:
    """Largest |yaw offset| (up to 90 degrees) at which the box still fits the opening."""
    usable = gripper.max_opening - 2.0 * gripper.margin
    enclosed = min(depth, gripper.finger_length)
    if width > usable:
        return -1.0
    limit = 0.0
    for degrees in np.arange(0.0, 90.01, 0.5):
        theta = math.radians(degrees)
        if width * math.cos(theta) + enclosed * math.sin(theta) > usable:
            break
        limit = theta
    return limit


def _in_yaw_range(yaw: float, allowed: tuple[float, float] | None) -> bool:
    if allowed is None:
        return True
    low, high = allowed
    centre = 0.5 * (low + high)
    return abs(wrap_angle(yaw - centre)) <= 0.5 * (high - low) + 1e-9


def synthesize_grasps(
    cuboid_pose: Pose,
    size,
    robot_xy,
    gripper: GripperModel | None = None,
    *,
    shape: str = "box",
    allowed_yaw_range: tuple[float, float] | None = None,
    object_id: str = "object",
    width_noise: float = 0.0,
    min_clearance: float = 0.0,
) -> GraspSet:
    """Side grasps for an upright cuboid (or cylinder), seen from ``robot_xy``, best first.

    Parameters
    ----------
    cuboid_pose: centre and orientation of the bounding cuboid (world frame).
    size: full extents (sx, sy, sz) along the cuboid's local axes.
    robot_xy: where the robot (its arm base) stands; only faces turned toward it are used.
    shape: ``"box"`` (four faces) or ``"cylinder"`` (upright: any horizontal approach, width = sx;
        lying on its side: from above, across its diameter, ``tmi.lying``).
    allowed_yaw_range: (low, high) world yaws of the GAD the hand may take, e.g. for an
        object with limited reachable directions; its centre is the initial orientation.
    width_noise: how much wider than perceived the object may be (metres); each grasp's
        ``clearance`` is the opening minus its width and this.
    min_clearance: grasps with less clearance come after every roomier one (a 0.074 m
        face in a 0.08 m opening after the object's 0.05 m face, however better aligned).

    Returns
    -------
    A ``GraspSet``; empty with ``reason`` when the object is wider than the opening on
    every side turned to the robot (the caller reports ``Cause.NO_GRASP``).
    """
    gripper = gripper or GripperModel()
    size = tuple(float(v) for v in size)
    if len(size) != 3 or min(size) <= 0:
        raise DomainError(f"{object_id}: expected 3 positive extents for the cuboid size, got {size}")
    centre = np.asarray(cuboid_pose.position, float)
    to_object = centre[:2] - np.asarray(robot_xy, float)[:2]
    if float(np.linalg.norm(to_object)) < 1e-9:
        raise DomainError(f"{object_id}: the robot stands at the object's centre {centre.tolist()}")
    view = _unit(np.array([to_object[0], to_object[1], 0.0]))
    view_yaw = math.atan2(view[1], view[0])
    if shape == "cylinder":
        from tmi.lying import lying_cylinder_grasps  # it builds on this module's grasps
        grasps = lying_cylinder_grasps(cuboid_pose, size, view, gripper, allowed_yaw_range, object_id)
        if grasps is None:  # upright
            grasps = _cylinder_grasps(centre, size, view, view_yaw, gripper, allowed_yaw_range, object_id)
    else:
        grasps = _box_grasps(cuboid_pose, centre, size, view, gripper, allowed_yaw_range, object_id)
    return _with_clearance(grasps, gripper, width_noise, min_clearance)


def _with_clearance(grasps: GraspSet, gripper: GripperModel, width_noise: float, min_clearance: float) -> GraspSet:
    """The grasps with their clearance, the roomy ones (at least ``min_clearance``) first,
    each group by score; the initial yaw follows the best roomy grasp when it is first."""
    scored = [replace(g, clearance=clearance(g, gripper, width_noise=width_noise)) for g in grasps]
    ordered = sorted(scored, key=lambda g: (g.clearance < min_clearance, -g.score))
    initial = grasps.initial_yaw
    if ordered and ordered[0].face != grasps.grasps[0].face and initial == grasps.grasps[0].approach_yaw:
        initial = ordered[0].approach_yaw  # centred on the best grasp, as before (not on an allowed range)
    return GraspSet(tuple(ordered), grasps.reason, initial, grasps.object_size, grasps.meta)


def _gcp(centre: np.ndarray, gad: np.ndarray, depth: float, gripper: GripperModel) -> np.ndarray:
    """Grasp centre (where the fingertip frame goes): beyond the object's centre by
    ``pad_centre`` so the pads hold it across its middle, but never so deep that the palm
    touches the near face; always inside the cuboid."""
    insert = min(gripper.pad_centre, gripper.finger_depth - 0.5 * depth - gripper.palm_clearance)
    insert = float(np.clip(insert, -0.5 * depth + 1e-3, 0.5 * depth - 1e-3))
    return centre + gad * insert


def _box_grasps(pose, centre, size, view, gripper, allowed, object_id) -> GraspSet:
    rotation = rotation_from_quaternion(pose.orientation)
    if abs(rotation[2, 2]) < 0.9:
        # A lying-over cuboid: use whichever local axes are the most horizontal.
        order = np.argsort(np.abs(rotation[2, :]))
        axes = [order[0], order[1]]
    else:
        axes = [0, 1]
    candidates, rejected = [], []
    for axis in axes:
        other = axes[1] if axis == axes[0] else axes[0]
        normal = rotation[:, axis].copy()
        normal[2] = 0.0
        normal = _unit(normal)
        for sign, label in ((1.0, "+"), (-1.0, "-")):
            face_normal = sign * normal
            gad = -face_normal  # enter through the face, toward the centre
            alignment = float(gad @ view)
            if alignment <= 1e-6:
                continue  # a face turned away from the robot
            approach_yaw = math.atan2(gad[1], gad[0])
            if not _in_yaw_range(approach_yaw, allowed):
                rejected.append(f"face {label}{'xyz'[axis]} outside the allowed approach yaws")
                continue
            width, depth = size[other], size[axis]
            if not gripper.fits(width):
                rejected.append(
                    f"face {label}{'xyz'[axis]}: width {width:.3f} m does not fit the opening "
                    f"{gripper.min_opening:.3f}..{gripper.max_opening - 2 * gripper.margin:.3f} m"
                )
                continue
            gcd = np.cross(_Z, gad)
            gcd = _unit(gcd)
            gcp = _gcp(centre, gad, depth, gripper)
            centred = 1.0 - min(1.0, np.linalg.norm(gcp - centre) / max(1e-9, 0.5 * depth))
            score = alignment + 0.1 * centred + 0.05 * (1.0 - width / gripper.max_opening)
            candidates.append(
                Grasp(
                    gcp=tuple(float(v) for v in gcp),
                    gad=tuple(float(v) for v in gad),
                    gcd=tuple(float(v) for v in gcd),
                    width=width,
                    approach_yaw=approach_yaw,
                    score=score,
                    depth=depth,
                    yaw_range=yaw_limit(width, depth, gripper),
                    face=f"{label}{'xyz'[axis]}",
                )
            )
    candidates.sort(key=lambda g: -g.score)
    initial = candidates[0].approach_yaw if candidates else 0.0
    if allowed is not None:
        initial = 0.5 * (allowed[0] + allowed[1])
    if not candidates:
        why = "; ".join(rejected) or "no face is turned toward the robot"
        return GraspSet((), f"{object_id}: no side grasp fits ({why})", initial, size)
    return GraspSet(tuple(candidates), "", initial, size)


def _cylinder_grasps(centre, size, view, view_yaw, gripper, allowed, object_id) -> GraspSet:
    diameter = max(size[0], size[1])
    if not gripper.fits(diameter):
        return GraspSet(
            (),
            f"{object_id}: diameter {diameter:.3f} m does not fit the opening "
            f"{gripper.min_opening:.3f}..{gripper.max_opening - 2 * gripper.margin:.3f} m",
            view_yaw,
            size,
        )
    yaw = view_yaw
    if allowed is not None:
        yaw = 0.5 * (allowed[0] + allowed[1])
        if float(np.array([math.cos(yaw), math.sin(yaw), 0.0]) @ view) <= 0:
            return GraspSet((), f"{object_id}: the allowed approach yaws face away from the robot", yaw, size)
    gad = np.array([math.cos(yaw), math.sin(yaw), 0.0])
    gcd = _unit(np.cross(_Z, gad))
    gcp = _gcp(centre, gad, diameter, gripper)
    grasp = Grasp(
        gcp=tuple(float(v) for v in gcp),
        gad=tuple(float(v) for v in gad),
        gcd=tuple(float(v) for v in gcd),
        width=diameter,
        approach_yaw=yaw,
        score=float(gad @ view) + 0.1,
        depth=diameter,
        yaw_range=math.inf,
        face="side",
    )
    return GraspSet((grasp,), "", yaw, size)
