"""Objects in one RGB-D image: the point-cloud pipeline (``cloud``, ``segment``) on the
image's organised cloud, each object keeping its pixels (the shape classifier needs masks).

Every pixel is back-projected to a world point (``cloud.pixel_points``). Large planes (the
floor, shelf boards, a counter top, side and back panels: the RANSAC planes of
``cloud.ransac_planes`` whose inliers form one DBSCAN piece longer than any object) are
structure; their pixels, and pixels the robot knows to be its own (``exclude``: its links
and what it holds, as a real robot's self filter knows them from its model and joint
state), are taken out. What is left is clustered by DBSCAN (``segment.dbscan``) with a
neighbourhood of ``gap_m`` plus a few pixel footprints at the objects' median depth (the
points of a far object are sparser), and each cluster keeps the indices of its pixels, so
it has a mask. Clusters too small, too thin, larger than any object or lying in a
structure plane are dropped.

``Segment`` carries what the classifier needs: the mask and pixel indices, the world
points, the RGB of its pixels, the metres a pixel spans at its depth and the support plane
under it. Nothing here asks a simulator.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from perception.cloud import BACKGROUND_DEPTH, pixel_points, ransac_planes, to_open3d
from perception.params import SegmentParams
from perception.segment import dbscan


@dataclass
class Segment:
    """One object region of an image."""

    mask: np.ndarray            # (h, w) bool
    pixels: np.ndarray          # (n,) flat pixel indices (row-major) of the mask
    points: np.ndarray          # (n, 3) world points of its pixels
    rgb: np.ndarray             # (n, 3) uint8
    metres_per_pixel: float     # a pixel's footprint at the segment's median depth
    support_z: float | None     # the horizontal structure plane just below it, if any
    distance_m: float           # median distance from the camera

    @property
    def centre(self) -> np.ndarray:
        return np.median(self.points, axis=0)


@dataclass
class ImageSegments:
    """The segments of an image, the per-pixel world points and the structure mask."""

    segments: list[Segment]
    points: np.ndarray          # (h, w, 3)
    structure: np.ndarray       # (h, w) bool: pixels on a structure plane


def segment_image(rgb: np.ndarray, depth: np.ndarray, view, projection, *, exclude: np.ndarray | None = None,
                  params: SegmentParams = SegmentParams()) -> ImageSegments:
    """The object segments of one RGB-D image (see the module docstring), nearest first."""
    depth = np.asarray(depth, float)
    h, w = depth.shape
    points = pixel_points(depth, view, projection)
    view_matrix = np.asarray(view, float).reshape(4, 4).T
    camera_z = -(points.reshape(-1, 3) @ view_matrix[2, :3] + view_matrix[2, 3]).reshape(h, w)
    valid = np.isfinite(depth) & (depth < BACKGROUND_DEPTH) & (camera_z < params.max_range_m)
    if exclude is not None:
        valid &= ~np.asarray(exclude, bool)
    structure, planes = structure_planes(points, valid, params)
    horizontal = sorted(-d for (a, b, c, d) in planes if abs(c) >= params.horizontal_min_up)
    focal_px = float(np.asarray(projection, float).reshape(4, 4).T[1, 1]) * h / 2.0
    rgb = np.asarray(rgb)[..., :3].astype(np.uint8).reshape(h * w, 3)
    segments = []
    for pixels in object_pixels(points, valid & ~structure, camera_z, focal_px, params):
        pts = points.reshape(-1, 3)[pixels]
        span = np.ptp(pts, axis=0)
        if span.max() > params.max_object_span_m or np.sort(span)[1] < params.min_object_side_m:
            continue
        if _in_a_plane(pts, planes, params):
            continue
        mask = np.zeros(h * w, bool)
        mask[pixels] = True
        distance = float(np.median(camera_z.reshape(-1)[pixels]))
        segments.append(Segment(mask.reshape(h, w), pixels, pts, rgb[pixels], distance / focal_px,
                                _support_below(pts, horizontal, params), distance))
    segments.sort(key=lambda s: s.distance_m)
    return ImageSegments(segments, points, structure)


def object_pixels(points: np.ndarray, mask: np.ndarray, camera_z: np.ndarray, focal_px: float,
                  params: SegmentParams) -> list[np.ndarray]:
    """Flat pixel indices of the DBSCAN clusters of the points under ``mask`` with at least
    ``min_pixels`` pixels."""
    index = np.flatnonzero(mask.reshape(-1))
    if len(index) == 0:
        return []
    eps = params.gap_m + params.gap_pixels * float(np.median(camera_z.reshape(-1)[index])) / focal_px
    found = dbscan(points.reshape(-1, 3)[index], eps, params.cluster_min_points)
    return [index[group] for group in found if len(group) >= params.min_pixels]


def structure_planes(points: np.ndarray, valid: np.ndarray, params: SegmentParams):
    """The pixels on large planes, and those planes (a, b, c, d), horizontal ones with c > 0.

    A plane is structure where its inliers are one connected piece longer than any object:
    the front faces of a row of cans are coplanar too, but they are pieces apart."""
    h, w, _ = points.shape
    flat = points.reshape(-1, 3)
    index = np.flatnonzero(valid.reshape(-1))
    structure = np.zeros(h * w, bool)
    planes: list[tuple[float, float, float, float]] = []
    if len(index) < 3:
        return structure.reshape(h, w), planes
    sample = np.asarray(to_open3d(flat[index]).voxel_down_sample(params.plane_voxel_m).points)
    for model, inliers in ransac_planes(sample, distance_m=params.plane_distance_m,
                                        iterations=params.plane_iterations, seed=params.seed,
                                        max_planes=params.max_planes, min_points=params.min_plane_points):
        normal, d = np.asarray(model[:3], float), float(model[3])
        pieces = _large_pieces(sample[inliers], params)
        if len(pieces):
            near = np.abs(flat[index] @ normal + d) < params.plane_distance_m
            close, _ = cKDTree(pieces).query(flat[index[near]], distance_upper_bound=2.0 * params.plane_voxel_m)
            structure[index[near][np.isfinite(close)]] = True
            sign = -1.0 if normal[2] < 0 else 1.0
            planes.append(tuple(float(v) * sign for v in (*normal, d)))
    return structure.reshape(h, w), planes


def _in_a_plane(points: np.ndarray, planes, params: SegmentParams) -> bool:
    """Whether most of ``points`` lie in one structure plane: a piece of a panel seen at a
    grazing angle, whose sparse pixels did not join the plane's large piece."""
    for a, b, c, d in planes:
        distance = np.abs(points @ np.array([a, b, c]) + d)
        if np.mean(distance < params.plane_distance_m) >= params.in_plane_share:
            return True
    return False


def _large_pieces(points: np.ndarray, params: SegmentParams) -> np.ndarray:
    """The points of ``points``' DBSCAN pieces that span more than any object.

    The gap is several voxels: a panel seen at a grazing angle shows as pixel columns
    centimetres apart."""
    pieces = [piece for piece in dbscan(points, params.piece_gap_m, 3)
              if np.linalg.norm(np.ptp(points[piece], axis=0)) >= params.structure_min_span_m]
    return points[np.concatenate(pieces)] if pieces else points[:0]


def _support_below(points: np.ndarray, horizontal: list[float], params: SegmentParams) -> float | None:
    """The highest horizontal structure plane at or below the segment's bottom."""
    bottom = float(points[:, 2].min())
    below = [z for z in horizontal if z <= bottom + params.support_slack_m]
    return max(below) if below else None
