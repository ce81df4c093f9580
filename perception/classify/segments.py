"""Objects from one camera image, without the simulator's segmentation: structure-plane
removal and connected regions of the depth image.

Every pixel is back-projected to a world point. Large planes (the floor, shelf boards,
a counter top, side and back panels: RANSAC planes whose inliers span more than any
object, Open3D's ``segment_plane``, seeded) are structure: their pixels, and pixels the
robot knows to be its own (``exclude``: its links and what it holds, as a real robot's
self filter knows them from its model and joint state), are taken out. What is left is
split into regions of 4-connected pixels whose world points are within a depth gap of
each other (a gap that grows with the distance, as the pixels' footprint does), so two
items side by side, or one behind the other, are two regions. Regions too small, too
thin or larger than any object are dropped.

``Segment`` carries what the classifier needs: the mask, the world points, the RGB of its
pixels, the metres a pixel spans at its depth and the support plane under it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import open3d as o3d
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from perception.classify.params import SegmentParams
from perception.cloud import pixel_points

BACKGROUND_DEPTH = 1.0 - 1e-6   # depth-buffer values at or above this saw nothing


@dataclass
class Segment:
    """One object region of an image."""

    mask: np.ndarray            # (h, w) bool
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
    """The object segments of one RGB-D image (see the module docstring)."""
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
    remaining = valid & ~structure
    focal_px = float(np.asarray(projection, float).reshape(4, 4).T[1, 1]) * h / 2.0
    labels = _regions(points, remaining, camera_z, focal_px, params)
    rgb = np.asarray(rgb)[..., :3].astype(np.uint8).reshape(h, w, 3)
    segments = []
    for label in range(int(labels.max()) + 1 if labels.size else 0):
        mask = labels == label
        if int(mask.sum()) < params.min_pixels:
            continue
        pts = points[mask]
        span = np.ptp(pts, axis=0)
        if span.max() > params.max_object_span_m or np.sort(span)[1] < params.min_object_side_m:
            continue
        if _in_a_plane(pts, planes, params):
            continue
        distance = float(np.median(camera_z[mask]))
        segments.append(Segment(mask, pts, rgb[mask], distance / focal_px, _support_below(pts, horizontal, params),
                                distance))
    segments.sort(key=lambda s: s.distance_m)
    return ImageSegments(segments, points, structure)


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
    sample = np.asarray(o3d.geometry.PointCloud(o3d.utility.Vector3dVector(flat[index]))
                        .voxel_down_sample(params.plane_voxel_m).points)
    o3d.utility.random.seed(params.seed)
    for _ in range(params.max_planes):
        if len(sample) < params.min_plane_points:
            break
        model, inliers = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(sample)).segment_plane(
            params.plane_distance_m, 3, params.plane_iterations)
        if len(inliers) < params.min_plane_points:
            break
        normal, d = np.asarray(model[:3], float), float(model[3])
        pieces = _large_pieces(sample[inliers], params)
        if len(pieces):
            near = np.abs(flat[index] @ normal + d) < params.plane_distance_m
            close, _ = cKDTree(pieces).query(flat[index[near]], distance_upper_bound=2.0 * params.plane_voxel_m)
            structure[index[near][np.isfinite(close)]] = True
            sign = -1.0 if normal[2] < 0 else 1.0
            planes.append(tuple(float(v) * sign for v in (*normal, d)))
        sample = np.delete(sample, inliers, axis=0)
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
    """The points of ``points``' connected pieces (DBSCAN) that span more than any object.

    The gap is several voxels: a panel seen at a grazing angle shows as pixel columns
    centimetres apart."""
    labels = np.asarray(o3d.geometry.PointCloud(o3d.utility.Vector3dVector(points)).cluster_dbscan(
        params.piece_gap_m, 3))
    keep = np.zeros(len(points), bool)
    for label in range(int(labels.max()) + 1 if len(labels) else 0):
        piece = labels == label
        if np.linalg.norm(np.ptp(points[piece], axis=0)) >= params.structure_min_span_m:
            keep |= piece
    return points[keep]


def _regions(points: np.ndarray, mask: np.ndarray, camera_z: np.ndarray, focal_px: float,
             params: SegmentParams) -> np.ndarray:
    """Labels (-1 outside ``mask``) of the 4-connected regions whose neighbours are within the gap."""
    h, w = mask.shape
    ids = np.arange(h * w).reshape(h, w)
    rows, cols = [], []
    for a, b in (((slice(None), slice(0, -1)), (slice(None), slice(1, None))),
                 ((slice(0, -1), slice(None)), (slice(1, None), slice(None)))):
        both = mask[a] & mask[b]
        gap = np.linalg.norm(points[a] - points[b], axis=-1)
        limit = params.gap_m + params.gap_pixels * camera_z[a] / focal_px
        keep = both & (gap < limit)
        rows.append(ids[a][keep])
        cols.append(ids[b][keep])
    rows, cols = np.concatenate(rows), np.concatenate(cols)
    graph = coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(h * w, h * w))
    _, labels = connected_components(graph, directed=False)
    labels = labels.reshape(h, w)
    out = np.full((h, w), -1)
    inside = np.flatnonzero(mask.reshape(-1))
    _, compact = np.unique(labels.reshape(-1)[inside], return_inverse=True)
    out.reshape(-1)[inside] = compact
    return out


def _support_below(points: np.ndarray, horizontal: list[float], params: SegmentParams) -> float | None:
    """The highest horizontal structure plane at or below the segment's bottom."""
    bottom = float(points[:, 2].min())
    below = [z for z in horizontal if z <= bottom + params.support_slack_m]
    return max(below) if below else None
