"""Boxes and cylinders of a PyBullet scene in numpy arrays, and sphere-to-primitive signed distances.

The sphere model checks its spheres against the static bodies of the planning scene.
Each collision shape becomes a primitive in world coordinates: a box stays a box, a
cylinder stays a cylinder (axis along its local z), anything else (a mesh, a sphere, a
capsule) falls back to its oriented bounding box (the box of its hull points in the
shape's frame: conservative); a shape of unknown kind (a plane) to its world AABB.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable

import numpy as np
import pybullet as p

from core.errors import BackendError
from motion.spheres.build import shape_points

_FAR = 1e9  # a "coordinate" no distance test reaches: the unused y-slab of a cylinder


@dataclass
class Primitives:
    """P primitives: ``rotation`` (P, 3, 3) world_from_primitive, ``centre`` (P, 3),
    ``half`` (P, 3) half extents (a cylinder: radius, radius, half height), ``cylinder``
    (P,) bool, and ``owner`` (P,) the body (or robot link) each came from."""

    rotation: np.ndarray
    centre: np.ndarray
    half: np.ndarray
    cylinder: np.ndarray
    owner: list

    @classmethod
    def empty(cls) -> "Primitives":
        return cls(np.zeros((0, 3, 3)), np.zeros((0, 3)), np.zeros((0, 3)), np.zeros(0, bool), [])

    def __len__(self) -> int:
        return len(self.centre)

    def concat(self, other: "Primitives") -> "Primitives":
        return Primitives(np.concatenate([self.rotation, other.rotation]), np.concatenate([self.centre, other.centre]),
                          np.concatenate([self.half, other.half]), np.concatenate([self.cylinder, other.cylinder]),
                          self.owner + other.owner)

    def radius(self) -> np.ndarray:
        """(P,) radii of the primitives' bounding spheres about their centres."""
        return np.linalg.norm(self.half, axis=1) if len(self) else np.zeros(0)

    def subset(self, keep: np.ndarray) -> "Primitives":
        keep = np.asarray(keep, bool)
        return Primitives(self.rotation[keep], self.centre[keep], self.half[keep], self.cylinder[keep],
                          [o for o, k in zip(self.owner, keep) if k])


def _matrix(orientation) -> np.ndarray:
    return np.asarray(p.getMatrixFromQuaternion(orientation), float).reshape(3, 3)


def shape_primitive(shape, world_from_inertial) -> tuple[np.ndarray, np.ndarray, np.ndarray, bool]:
    """(rotation, centre, half extents, is_cylinder) of one ``getCollisionShapeData`` entry in the world."""
    position, orientation = p.multiplyTransforms(world_from_inertial[0], world_from_inertial[1], shape[5], shape[6])
    rotation, centre = _matrix(orientation), np.asarray(position, float)
    kind, dims = shape[2], shape[3]
    if kind == p.GEOM_BOX:
        return rotation, centre, np.asarray(dims, float) / 2, False
    if kind == p.GEOM_CYLINDER:
        height, radius = float(dims[0]), float(dims[1])
        return rotation, centre, np.array([radius, radius, height / 2]), True
    points = shape_points(shape)  # mesh, sphere, capsule: the oriented box of the hull points
    lo, hi = points.min(axis=0), points.max(axis=0)
    return rotation, centre + rotation @ ((lo + hi) / 2), (hi - lo) / 2, False


def body_primitives(client: int, body: int, links: Iterable[int] | None = None, owner=None) -> Primitives:
    """The primitives of ``body``'s ``links`` (default: all), in world coordinates."""
    if links is None:
        links = range(-1, p.getNumJoints(body, physicsClientId=client))
    rows = []
    for link in links:
        if link == -1:
            world_from_inertial = p.getBasePositionAndOrientation(body, physicsClientId=client)
        else:
            world_from_inertial = p.getLinkState(body, link, computeForwardKinematics=True, physicsClientId=client)[:2]
        for shape in p.getCollisionShapeData(body, link, physicsClientId=client):
            try:
                rows.append(shape_primitive(shape, world_from_inertial))
            except BackendError:  # a plane or a shape without hull points: its world AABB
                lo, hi = (np.asarray(v, float) for v in p.getAABB(body, link, physicsClientId=client))
                rows.append((np.eye(3), (lo + hi) / 2, (hi - lo) / 2, False))
    if not rows:
        return Primitives.empty()
    who = body if owner is None else owner
    return Primitives(np.array([r[0] for r in rows]), np.array([r[1] for r in rows]), np.array([r[2] for r in rows]),
                      np.array([r[3] for r in rows], bool), [who] * len(rows))


def signed_distance(points: np.ndarray, rotation: np.ndarray, centre: np.ndarray, half: np.ndarray,
                    cylinder: np.ndarray) -> np.ndarray:
    """Signed distances (...,) from ``points`` (..., 3) to primitives broadcast against them
    (``rotation`` (..., 3, 3), ``centre``/``half`` (..., 3), ``cylinder`` (...)); < 0 inside.

    Written out in elementwise operations: numpy's stacked ``matmul``/``einsum`` over many
    3x3 matrices costs several times more than these few broadcasts.
    """
    d = points - centre
    local = d[..., 0:1] * rotation[..., 0, :] + d[..., 1:2] * rotation[..., 1, :] + d[..., 2:3] * rotation[..., 2, :]
    q = np.abs(local) - half
    radial = np.sqrt(local[..., 0] ** 2 + local[..., 1] ** 2) - half[..., 0]
    q0 = np.where(cylinder, radial, q[..., 0])  # a cylinder: the radial slab replaces x and y
    q1 = np.where(cylinder, -_FAR, q[..., 1])
    q2 = q[..., 2]
    outside = np.sqrt(np.maximum(q0, 0.0) ** 2 + np.maximum(q1, 0.0) ** 2 + np.maximum(q2, 0.0) ** 2)
    return outside + np.minimum(np.maximum(np.maximum(q0, q1), q2), 0.0)
