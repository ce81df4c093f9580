"""End-effector poses of a grasp: the hand at the grasp, before it, lifted and backed out.

Pure numpy, split from ``tmi/grasps.py`` (which re-exports these names): a grasp's GAD and
GCD, turned by a yaw offset and tilted by a pitch, become the hand's axes (z along the
approach, y along the fingers' closing, the Panda convention).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from core.geometry import Pose, quaternion_from_rotation

if TYPE_CHECKING:  # only for annotations: grasps.py imports this module
    from tmi.grasps import Grasp

__all__ = ["hand_axes", "horizontal_gad", "grasp_pose", "pregrasp_pose", "postgrasp_pose", "lift_pose"]

_Z = np.array([0.0, 0.0, 1.0])

def _rotation_about_z(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def hand_axes(grasp: Grasp, yaw_offset: float = 0.0, *, flip: bool = False,
              pitch: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """(GAD, GCD) after turning the hand by ``yaw_offset`` about the vertical and tilting
    the approach ``pitch`` radians downward (the GCD stays horizontal).

    A downward tilt keeps the wrist above the fingers: a short object on a shelf board,
    reached deep inside a shelf, leaves no room under the wrist for a level hand.
    """
    turn = _rotation_about_z(yaw_offset)
    gad = turn @ np.asarray(grasp.gad)
    gcd = turn @ np.asarray(grasp.gcd)
    if pitch:
        gad = math.cos(pitch) * gad - math.sin(pitch) * _Z
    return gad, (-gcd if flip else gcd)


def horizontal_gad(grasp: Grasp, yaw_offset: float = 0.0) -> np.ndarray:
    """The approach direction turned by ``yaw_offset``, level (for retreats and slots)."""
    return _rotation_about_z(yaw_offset) @ np.asarray(grasp.gad)


def grasp_pose(grasp: Grasp, yaw_offset: float = 0.0, *, flip: bool = False, pitch: float = 0.0) -> Pose:
    """End-effector pose at the GCP: z along the GAD, y (fingers) along the GCD.

    ``flip`` turns the hand 180 degrees about the approach axis (the same grasp for a
    parallel gripper, another wrist configuration for the arm).
    """
    gad, gcd = hand_axes(grasp, yaw_offset, flip=flip, pitch=pitch)
    x_axis = np.cross(gcd, gad)
    rotation = np.column_stack([x_axis, gcd, gad])
    return Pose(tuple(float(v) for v in grasp.gcp), quaternion_from_rotation(rotation))


def pregrasp_pose(grasp: Grasp, distance: float = 0.10, yaw_offset: float = 0.0, *, flip: bool = False,
                  pitch: float = 0.0) -> Pose:
    """The grasp pose backed off ``distance`` along -GAD: the end of the free-space motion."""
    pose = grasp_pose(grasp, yaw_offset, flip=flip, pitch=pitch)
    gad, _ = hand_axes(grasp, yaw_offset, pitch=pitch)
    position = np.asarray(grasp.gcp) - gad * distance
    return Pose(tuple(float(v) for v in position), pose.orientation)


def postgrasp_pose(
    grasp: Grasp, lift: float = 0.03, retreat: float = 0.10, yaw_offset: float = 0.0, *, flip: bool = False,
    pitch: float = 0.0,
) -> Pose:
    """Lift the object off its support by ``lift``, then back off ``retreat`` along the
    level -GAD (a tilted hand still backs out level, keeping the object off the boards)."""
    pose = grasp_pose(grasp, yaw_offset, flip=flip, pitch=pitch)
    gad = horizontal_gad(grasp, yaw_offset)
    position = np.asarray(grasp.gcp) + _Z * lift - gad * retreat
    return Pose(tuple(float(v) for v in position), pose.orientation)


def lift_pose(grasp: Grasp, lift: float = 0.03, yaw_offset: float = 0.0, *, flip: bool = False,
              pitch: float = 0.0) -> Pose:
    """The grasp pose raised by ``lift``: the object clears its support before retreating."""
    pose = grasp_pose(grasp, yaw_offset, flip=flip, pitch=pitch)
    position = np.asarray(grasp.gcp) + _Z * lift
    return Pose(tuple(float(v) for v in position), pose.orientation)
