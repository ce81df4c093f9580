"""Frozen poses shared by every layer (the world model, the simulator, the TMI).

Names follow what a transform maps: ``world_from_base`` maps base coordinates into
the world frame. Quaternions are (x, y, z, w) like PyBullet's.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Pose:
    """A rigid transform: position (metres) and unit quaternion (x, y, z, w)."""

    position: tuple[float, float, float] = (0.0, 0.0, 0.0)
    orientation: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 1.0)

    @staticmethod
    def from_xyz_yaw(x: float, y: float, z: float = 0.0, yaw: float = 0.0) -> "Pose":
        return Pose((float(x), float(y), float(z)), quaternion_from_yaw(yaw))

    @staticmethod
    def from_matrix(matrix: np.ndarray) -> "Pose":
        return pose_from_matrix(matrix)

    @property
    def yaw(self) -> float:
        x, y, z, w = self.orientation
        return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))

    def matrix(self) -> np.ndarray:
        """The 4x4 homogeneous matrix of this pose."""
        result = np.eye(4)
        result[:3, :3] = rotation_from_quaternion(self.orientation)
        result[:3, 3] = self.position
        return result

    def compose(self, other: "Pose") -> "Pose":
        """``self * other``: with self = a_from_b and other = b_from_c, returns a_from_c."""
        return pose_from_matrix(self.matrix() @ other.matrix())

    def inverse(self) -> "Pose":
        return pose_from_matrix(np.linalg.inv(self.matrix()))

    def transform_point(self, point) -> np.ndarray:
        return rotation_from_quaternion(self.orientation) @ np.asarray(point, float) + np.asarray(self.position)


def quaternion_from_yaw(yaw: float) -> tuple[float, float, float, float]:
    return (0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0))


def rotation_from_quaternion(quaternion) -> np.ndarray:
    x, y, z, w = quaternion
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def quaternion_from_rotation(rotation: np.ndarray) -> tuple[float, float, float, float]:
    """Shepperd's method: numerically stable for every rotation."""
    m = np.asarray(rotation, float)
    trace = m[0, 0] + m[1, 1] + m[2, 2]
    if trace > 0:
        s = 2.0 * math.sqrt(trace + 1.0)
        w, x, y, z = 0.25 * s, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = 2.0 * math.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
        w, x, y, z = (m[2, 1] - m[1, 2]) / s, 0.25 * s, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s
    elif m[1, 1] > m[2, 2]:
        s = 2.0 * math.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2])
        w, x, y, z = (m[0, 2] - m[2, 0]) / s, (m[0, 1] + m[1, 0]) / s, 0.25 * s, (m[1, 2] + m[2, 1]) / s
    else:
        s = 2.0 * math.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1])
        w, x, y, z = (m[1, 0] - m[0, 1]) / s, (m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, 0.25 * s
    norm = math.sqrt(x * x + y * y + z * z + w * w)
    return (x / norm, y / norm, z / norm, w / norm)


def pose_from_matrix(matrix: np.ndarray) -> Pose:
    matrix = np.asarray(matrix, float)
    return Pose(tuple(float(v) for v in matrix[:3, 3]), quaternion_from_rotation(matrix[:3, :3]))


def wrap_angle(angle: float) -> float:
    """``angle`` (radians) brought into [-pi, pi): the one angle wrap every layer uses."""
    return (float(angle) + math.pi) % (2.0 * math.pi) - math.pi
