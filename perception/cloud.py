"""Depth images -> world point clouds, and the pre-processing of section 3.3.

A ``DepthView`` is what a camera hands out: the OpenGL depth buffer (values in [0, 1],
1 = nothing seen) with the view and projection matrices it was rendered with
(column-major, PyBullet's and OpenGL's layout). Any camera that can say where it looked
from and how it projects provides one; this package never asks a simulator.

``preprocess`` is the paper's pipeline: voxel down-sampling, RANSAC removal of the support
plane (the largest horizontal plane) with everything on or below it, statistical outlier
removal and normals (the last two on what is left: the same points, a third of the work).
Each step is Open3D's; RANSAC is seeded.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import open3d as o3d

from core.camera import back_project
from core.errors import PerceptionError
from perception.params import PerceptionParams

BACKGROUND_DEPTH = 1.0 - 1e-6   # depth-buffer values at or above this saw nothing


@dataclass(frozen=True)
class DepthView:
    """One camera image: depth buffer (h, w) and the matrices it was rendered with."""

    depth: np.ndarray
    view: tuple
    projection: tuple


@dataclass
class Cloud:
    """A pre-processed cloud: points, their normals, the support plane (a, b, c, d) removed."""

    points: np.ndarray
    normals: np.ndarray
    plane: tuple[float, float, float, float] | None
    counts: dict = field(default_factory=dict)


def pixel_points(depth: np.ndarray, view, projection) -> np.ndarray:
    """``back_project`` of a depth image given as any array; ``PerceptionError`` unless 2-D."""
    depth = np.asarray(depth, float)
    if depth.ndim != 2:
        raise PerceptionError(f"depth image: expected a 2-D array, got shape {depth.shape}")
    return back_project(depth, view, projection)


def cloud_from_view(view: DepthView) -> np.ndarray:
    """World points of every pixel that saw something (nearer than the far plane)."""
    points = pixel_points(view.depth, view.view, view.projection)
    depth = np.asarray(view.depth, float)
    seen = np.isfinite(depth) & (depth < BACKGROUND_DEPTH)
    return points[seen]


def clouds_from_views(views, *, bounds=None) -> np.ndarray:
    """One cloud of all ``views`` (several viewpoints fill each other's hidden faces),
    cropped to ``bounds`` ((x0, y0, z0), (x1, y1, z1)) when given: the workspace."""
    parts = [cloud_from_view(view) for view in views]
    points = np.concatenate(parts) if parts else np.zeros((0, 3))
    if bounds is not None:
        low, high = np.asarray(bounds[0], float), np.asarray(bounds[1], float)
        points = points[np.all((points >= low) & (points <= high), axis=1)]
    return points


def to_open3d(points: np.ndarray, normals: np.ndarray | None = None) -> o3d.geometry.PointCloud:
    cloud = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(np.asarray(points, float)))
    if normals is not None:
        cloud.normals = o3d.utility.Vector3dVector(np.asarray(normals, float))
    return cloud


def preprocess(points: np.ndarray, params: PerceptionParams = PerceptionParams(), *,
               remove_plane: bool = True) -> Cloud:
    """Outlier removal, down-sampling, normals, support-plane removal (section 3.3).

    Raises ``PerceptionError`` for an empty cloud and for one that is all support plane."""
    points = np.asarray(points, float).reshape(-1, 3)
    points = points[np.all(np.isfinite(points), axis=1)]
    if len(points) == 0:
        raise PerceptionError("point cloud: empty (the cameras saw nothing in the workspace)")
    counts = {"raw": int(len(points))}
    cloud = to_open3d(points).voxel_down_sample(params.voxel_m)
    counts["downsampled"] = len(cloud.points)
    plane = None
    if remove_plane:
        # the plane first: outliers and normals are then found among the object points only
        # (a third of the cloud on a tabletop), which is most of the pipeline's time
        plane, keep = _support_plane(cloud, params)
        counts["plane"] = int((~keep).sum())
        cloud = cloud.select_by_index(np.flatnonzero(keep).tolist())
    if len(cloud.points) > params.outlier_neighbours:
        cloud, _ = cloud.remove_statistical_outlier(params.outlier_neighbours, params.outlier_std_ratio)
    counts["inliers"] = len(cloud.points)
    if len(cloud.points):
        cloud.estimate_normals(o3d.geometry.KDTreeSearchParamHybrid(radius=params.normal_radius_m,
                                                                    max_nn=params.normal_max_nn))
    points, normals = np.asarray(cloud.points), np.asarray(cloud.normals).reshape(-1, 3)
    counts["objects"] = int(len(points))
    if len(points) == 0:
        raise PerceptionError(f"point cloud: all support plane ({counts.get('plane', 0)} points on or below "
                              f"the plane, none above it)")
    return Cloud(points, normals, plane, counts)


def ransac_planes(points: np.ndarray, *, distance_m: float, iterations: int, seed: int, max_planes: int,
                  min_points: int = 3):
    """Open3D RANSAC planes of ``points`` one after another, each among the points the earlier
    ones left: yields ((a, b, c, d), indices of its inliers into ``points``). Stops after
    ``max_planes``, or when fewer than ``min_points`` points or inliers are left. Seeded once,
    so the sequence is the same for the same points. The support plane of ``preprocess`` and
    the structure planes of ``perception.image`` are both found by it."""
    o3d.utility.random.seed(seed)
    points = np.asarray(points, float)
    remaining = np.arange(len(points))
    for _ in range(max_planes):
        if len(remaining) < max(3, min_points):
            return
        model, inliers = to_open3d(points[remaining]).segment_plane(distance_m, 3, iterations)
        if len(inliers) < min_points:
            return
        yield tuple(float(v) for v in model), remaining[np.asarray(inliers, int)]
        remaining = np.delete(remaining, inliers)


def _support_plane(cloud: o3d.geometry.PointCloud, params: PerceptionParams):
    """The largest horizontal RANSAC plane and the mask of the points above it.

    A vertical plane found first (a wall, a big box side) is set aside and the search goes on."""
    points = np.asarray(cloud.points)
    for (a, b, c, d), _ in ransac_planes(points, distance_m=params.plane_distance_m,
                                         iterations=params.plane_iterations, seed=params.seed, max_planes=3):
        if abs(c) >= params.plane_min_up:
            if c < 0:
                a, b, c, d = -a, -b, -c, -d
            height = points @ np.array([a, b, c]) + d
            return (a, b, c, d), height > params.above_plane_m
    return None, np.ones(len(points), bool)
