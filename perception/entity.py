"""Entities (the paper's Definition 1): type, id, pose, bounding box and their points.

An object is a top-level entity; its features (``surface``, ``base``, ``hole``, ``peg``,
``mass_center``, ...) are entities with ``parent`` set to the object's id. A bounding box
is oriented: ``rotation``'s columns are its axes in the world frame, ``extents`` the full
side lengths along them.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from core.geometry import Pose, pose_from_matrix


@dataclass(frozen=True)
class BBox:
    """An oriented bounding box: centre (world), axes (columns of ``rotation``), full extents."""

    center: np.ndarray
    rotation: np.ndarray
    extents: np.ndarray

    @staticmethod
    def fit(points: np.ndarray, rotation: np.ndarray | None = None) -> "BBox":
        """The box of ``points`` along ``rotation``'s axes (default: the world's)."""
        rotation = np.eye(3) if rotation is None else np.asarray(rotation, float)
        local = np.asarray(points, float) @ rotation
        low, high = local.min(axis=0), local.max(axis=0)
        return BBox(rotation @ ((low + high) / 2), rotation, high - low)

    def local(self, points: np.ndarray) -> np.ndarray:
        """``points`` in the box frame (origin at the centre)."""
        return (np.asarray(points, float) - self.center) @ self.rotation

    def corners(self) -> np.ndarray:
        signs = np.array([[i, j, k] for i in (-0.5, 0.5) for j in (-0.5, 0.5) for k in (-0.5, 0.5)])
        return self.center + (signs * self.extents) @ self.rotation.T

    def world_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """(min, max) of the axis-aligned box around this one."""
        corners = self.corners()
        return corners.min(axis=0), corners.max(axis=0)

    def volume(self) -> float:
        return float(np.prod(self.extents))

    def to_dict(self) -> dict:
        return {"center": [round(float(v), 4) for v in self.center],
                "rotation": [[round(float(v), 5) for v in row] for row in self.rotation],
                "extents": [round(float(v), 4) for v in self.extents]}


def yaw_rotation(points: np.ndarray) -> np.ndarray:
    """A z-up rotation whose x axis is the principal horizontal direction of ``points``."""
    xy = np.asarray(points, float)[:, :2]
    xy = xy - xy.mean(axis=0)
    if len(xy) < 3:
        return np.eye(3)
    values, vectors = np.linalg.eigh(xy.T @ xy)
    major = vectors[:, int(np.argmax(values))]
    c, s = float(major[0]), float(major[1])
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def principal_rotation(points: np.ndarray) -> np.ndarray:
    """A right-handed rotation whose columns are the principal axes of ``points``, largest first."""
    centred = np.asarray(points, float) - np.mean(points, axis=0)
    values, vectors = np.linalg.eigh(centred.T @ centred)
    vectors = vectors[:, np.argsort(values)[::-1]]
    if np.linalg.det(vectors) < 0:
        vectors[:, 2] = -vectors[:, 2]
    return vectors


@dataclass
class Entity:
    """One node of a scene graph: an object or a feature of one."""

    type: str
    id: str
    bbox: BBox
    points: np.ndarray
    normals: np.ndarray | None = None
    parent: str | None = None
    attributes: dict = field(default_factory=dict)

    @property
    def pose(self) -> Pose:
        """Pose of the box centre, oriented along the box axes."""
        matrix = np.eye(4)
        matrix[:3, :3] = self.bbox.rotation
        matrix[:3, 3] = self.bbox.center
        return pose_from_matrix(matrix)

    @property
    def center(self) -> np.ndarray:
        return self.bbox.center

    def describe(self) -> dict:
        """JSON-ready summary (no points): type, id, parent, box, number of points, attributes."""
        return {"type": self.type, "id": self.id, "parent": self.parent, "bbox": self.bbox.to_dict(),
                "points": int(len(self.points)), **{k: v for k, v in self.attributes.items()}}
