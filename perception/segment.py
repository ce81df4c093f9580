"""Objects from a pre-processed cloud: DBSCAN clusters (the paper's Euclidean clusters).

Each object is an ``Entity`` of type ``object`` with its points, normals and a z-up box
along the principal horizontal direction of its points. Objects are numbered in a fixed
order (by position: x, then y) so a seeded scene always gives the same ids.
"""

from __future__ import annotations

import numpy as np

from perception.cloud import Cloud, to_open3d
from perception.entity import BBox, Entity, yaw_rotation
from perception.params import PerceptionParams


def object_entity(points: np.ndarray, normals: np.ndarray | None, id: str) -> Entity:
    """An ``object`` entity of ``points``: a z-up box along their principal horizontal axis."""
    return Entity("object", id, BBox.fit(points, yaw_rotation(points)), np.asarray(points, float),
                  None if normals is None else np.asarray(normals, float))


def dbscan(points: np.ndarray, eps_m: float, min_points: int) -> list[np.ndarray]:
    """Index arrays of Open3D's DBSCAN clusters of ``points`` (noise left out), in label order."""
    if len(points) == 0:
        return []
    labels = np.asarray(to_open3d(points).cluster_dbscan(eps_m, min_points))
    return [np.flatnonzero(labels == label) for label in range(int(labels.max()) + 1)] if len(labels) else []


def clusters(points: np.ndarray, params: PerceptionParams) -> list[np.ndarray]:
    """Index arrays of the DBSCAN clusters of ``points`` with at least ``min_object_points``."""
    found = dbscan(points, params.cluster_eps_m, params.cluster_min_points)
    return [index for index in found if len(index) >= params.min_object_points]


def segment(cloud: Cloud, params: PerceptionParams = PerceptionParams(), *, prefix: str = "o") -> list[Entity]:
    """The objects of ``cloud``: one entity per cluster, ids ``o0``, ``o1``, ... by position."""
    groups = clusters(cloud.points, params)
    groups.sort(key=lambda index: tuple(np.round(cloud.points[index].mean(axis=0)[:2], 3)))
    return [object_entity(cloud.points[index], cloud.normals[index], f"{prefix}{n}") for n, index in enumerate(groups)]
