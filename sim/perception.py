"""Perception (the paper's PR, Figures 4 and 5a): camera image -> object cuboids.

``perceive`` renders the robot's camera (RGB, depth, segmentation mask), back-projects
each visible object's pixels into a world point cloud and fits a bounding cuboid:
yaw from the principal axes of the points' horizontal coordinates (PCA), extents
along those axes and z. The segmentation mask stands in for the paper's 2D detector
(bounding boxes + kNN clustering), so the class of a detection is always right.

The camera sees only the faces turned to it, so the fitted cuboid is too thin. When
the class's dimensions are known (``known_sizes``: the KB knows every class's size a
priori), the cuboid is completed: each axis gets the known extent, and where the seen
extent is shorter the box is extended *away from the camera* (the seen face is the
near face). Without known sizes the seen extents are returned as they are.

Objects whose visible fraction (visible pixels / pixels of the object rendered with
nothing in front of it) is below ``min_visible_fraction`` are not detected: that is
how occlusion hides the back row of a shelf.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pybullet as p

from core.geometry import Pose

PARKED = (0.0, 0.0, -50.0)   # where occluders wait while an object is rendered alone
MIN_PIXELS = 12


@dataclass(frozen=True)
class Detection:
    """One perceived object: pose of its cuboid centre (yaw only), full size, when."""

    id: str
    cls: str
    pose: Pose
    size: tuple[float, float, float]
    visible_fraction: float
    confidence: float
    time: float


class Perception:
    """The robot's object perception in a ``SimWorld``.

    Parameters: ``min_visible_fraction`` (occlusion threshold), ``noise_m`` /
    ``noise_rad`` (Gaussian sigma on position / yaw; when both are 0 the world's
    ``FaultConfig.pose_noise_*`` is used), ``seed`` (noise generator),
    ``known_sizes`` (class -> (sx, sy, sz)), ``width``/``height`` of the image.
    """

    def __init__(self, world, *, min_visible_fraction: float = 0.3, noise_m: float = 0.0, noise_rad: float = 0.0,
                 seed: int = 0, known_sizes: dict | None = None, width: int = 320, height: int = 240):
        self.world = world
        self.min_visible_fraction = min_visible_fraction
        self.noise_m = noise_m or world.faults.pose_noise_m
        self.noise_rad = noise_rad or world.faults.pose_noise_rad
        self.rng = np.random.default_rng(seed)
        self.known_sizes = dict(known_sizes or {})
        self.width, self.height = width, height

    # ------------------------------------------------------------------ api
    def perceive(self, target_point=None, *, frames: int = 1, only=None) -> list[Detection]:
        """Detect the movable objects the camera sees (after turning it to ``target_point``).

        ``frames``: detections from that many camera frames of the (static) scene, each with
        its own pose noise (one detection per object per frame; the scene is rendered once,
        since the frames would show the same image). ``only``: ids to detect (a detector
        asked for those objects); others are skipped."""
        robot = self.world.robot
        if target_point is not None:
            robot.point_camera_at(target_point)
        view, projection = robot.camera_matrices(self.width, self.height)
        depth, segmentation = self._render(view, projection)
        points = self._world_points(depth, view, projection)
        eye = np.asarray(robot.camera_pose().position)
        detections = []
        for name in self.world.item_ids():
            if name == self.world.grasped or (only is not None and name not in only):
                continue
            body = self.world.body_of(name)
            mask = segmentation == body
            count = int(mask.sum())
            if count < MIN_PIXELS:
                continue
            fraction = min(1.0, count / max(count, self._unoccluded_pixels(body, view, projection)))
            if fraction < self.min_visible_fraction:
                continue
            cls = self.world.class_of(name)
            pose, size = fit_cuboid(points[mask], eye, self.known_sizes.get(cls), cut=cut_ends(points, mask, eye))
            for _ in range(max(1, int(frames))):
                detections.append(Detection(name, cls, self._noisy(pose), size, round(fraction, 3),
                                            round(min(1.0, fraction), 3), self.world.time))
        return detections

    # ------------------------------------------------------------ rendering
    def _render(self, view, projection):
        _, _, _, depth, segmentation = p.getCameraImage(self.width, self.height, view, projection,
                                                        renderer=p.ER_TINY_RENDERER,
                                                        physicsClientId=self.world.client)
        shape = (self.height, self.width)
        return np.asarray(depth, float).reshape(shape), np.asarray(segmentation).reshape(shape)

    def _unoccluded_pixels(self, body: int, view, projection) -> int:
        """Pixels of ``body`` with every other body (but the robot) parked out of sight."""
        client = self.world.client
        others = [b for b in self.world.obstacle_bodies(exclude=[body]) if b != self.world.body_of("floor")]
        saved = {b: p.getBasePositionAndOrientation(b, physicsClientId=client) for b in others}
        for b in others:
            p.resetBasePositionAndOrientation(b, PARKED, (0, 0, 0, 1), physicsClientId=client)
        try:
            _, segmentation = self._render(view, projection)
        finally:
            for b, (position, orientation) in saved.items():
                p.resetBasePositionAndOrientation(b, position, orientation, physicsClientId=client)
        return int((segmentation == body).sum())

    def _world_points(self, depth, view, projection) -> np.ndarray:
        """Back-project every pixel through the inverse view-projection matrix."""
        h, w = depth.shape
        u = (2.0 * (np.arange(w) + 0.5) / w) - 1.0
        v = 1.0 - (2.0 * (np.arange(h) + 0.5) / h)
        uu, vv = np.meshgrid(u, v)
        ndc = np.stack([uu, vv, 2.0 * depth - 1.0, np.ones_like(depth)], axis=-1).reshape(-1, 4)
        matrix = np.asarray(projection).reshape(4, 4).T @ np.asarray(view).reshape(4, 4).T
        world = ndc @ np.linalg.inv(matrix).T
        return (world[:, :3] / world[:, 3:4]).reshape(h, w, 3)

    def _noisy(self, pose: Pose) -> Pose:
        if self.noise_m <= 0 and self.noise_rad <= 0:
            return pose
        x, y, z = np.asarray(pose.position) + self.rng.normal(0.0, self.noise_m, 3) * (self.noise_m > 0)
        yaw = pose.yaw + (self.rng.normal(0.0, self.noise_rad) if self.noise_rad > 0 else 0.0)
        return Pose.from_xyz_yaw(x, y, z, yaw)


def principal_yaw(xy: np.ndarray) -> float:
    """Yaw of the major principal axis of the horizontal coordinates (Figure 5a)."""
    centred = xy - xy.mean(axis=0)
    eigenvalues, eigenvectors = np.linalg.eigh(np.cov(centred.T) if len(xy) > 2 else np.eye(2))
    major = eigenvectors[:, int(np.argmax(eigenvalues))]
    return math.atan2(major[1], major[0])


def refine_yaw(xy: np.ndarray, initial: float, span_deg: float = 45.0, step_deg: float = 0.5) -> float:
    """The yaw near ``initial`` whose axis-aligned rectangle around the points is smallest.

    PCA alone is pulled off by the mix of faces a camera sees (front and top of a box);
    the minimum-area rectangle of the same points locks onto the box's edges.
    """
    angles = initial + np.radians(np.arange(-span_deg, span_deg + step_deg, step_deg))
    c, s = np.cos(angles), np.sin(angles)
    u = np.outer(c, xy[:, 0]) + np.outer(s, xy[:, 1])
    v = np.outer(-s, xy[:, 0]) + np.outer(c, xy[:, 1])
    # the faces a camera sees lie on the rectangle's edges: the mean distance of the points
    # to the nearest edge (the minimum area alone is ambiguous for the two faces of a box
    # seen at a corner: the triangle they span has the same area along its hypotenuse)
    u_lo, u_hi = u.min(axis=1, keepdims=True), u.max(axis=1, keepdims=True)
    v_lo, v_hi = v.min(axis=1, keepdims=True), v.max(axis=1, keepdims=True)
    edge = np.minimum(np.minimum(u - u_lo, u_hi - u), np.minimum(v - v_lo, v_hi - v)).mean(axis=1)
    areas = (u_hi - u_lo)[:, 0] * (v_hi - v_lo)[:, 0]
    best = int(np.argmin(edge + 1e-3 * np.sqrt(areas)))
    yaw = float(angles[best])
    if (v[best].max() - v[best].min()) > (u[best].max() - u[best].min()):
        yaw += math.pi / 2          # keep the major axis first
    return yaw


def cut_ends(points: np.ndarray, mask: np.ndarray, eye, *, step: float = 0.01) -> tuple[float, float]:
    """How much of an object's upper and lower image outline is cut by something in front
    of it: per image column of the mask, whether the pixel just above its top (below its
    bottom) is nearer to the camera than the object by more than ``step`` (a shelf board
    or another item hides that end) or lies outside the image. Fractions of the columns."""
    rows, cols = np.nonzero(mask)
    if rows.size == 0:
        return 0.0, 0.0
    h = mask.shape[0]
    eye = np.asarray(eye, float)
    distance = np.linalg.norm(points - eye, axis=-1)
    top, bottom = 0, 0
    columns = np.unique(cols)
    for c in columns:
        in_column = rows[cols == c]
        r_top, r_bottom = int(in_column.min()), int(in_column.max())
        if r_top == 0 or distance[r_top - 1, c] < distance[r_top, c] - step:
            top += 1
        if r_bottom == h - 1 or distance[r_bottom + 1, c] < distance[r_bottom, c] - step:
            bottom += 1
    return top / len(columns), bottom / len(columns)


def fit_cuboid(points: np.ndarray, eye, known_size=None, cut: tuple[float, float] = (0.0, 0.0)
               ) -> tuple[Pose, tuple[float, float, float]]:
    """Bounding cuboid of a point cloud: PCA yaw, extents, completion away from ``eye``.

    ``cut`` (``cut_ends``): the fractions of the outline's top and bottom hidden by
    something in front. A vertical extent seen short is completed toward the hidden end
    (an item under a shelf board shows its bottom, not its top), else away from the eye."""
    xy = points[:, :2]
    yaw = refine_yaw(xy, principal_yaw(xy))
    axes = np.array([[math.cos(yaw), math.sin(yaw)], [-math.sin(yaw), math.cos(yaw)]])
    local = xy @ axes.T                      # coordinates along (major, minor)
    low = np.array([*local.min(axis=0), points[:, 2].min()])
    high = np.array([*local.max(axis=0), points[:, 2].max()])
    seen = high - low
    eye_local = np.array([*(axes @ np.asarray(eye[:2], float)), eye[2]])
    if known_size is None:
        size = np.maximum(seen, 0.005)
        centre = (low + high) / 2
    else:
        sx, sy, sz = known_size
        # which known horizontal dimension lies along the major axis: the assignment whose well-seen
        # extents match (an extent seen edge-on is short and says little, hence the weights)
        along_major_first = (seen[0] * abs(seen[0] - sx) + seen[1] * abs(seen[1] - sy)
                             <= seen[0] * abs(seen[0] - sy) + seen[1] * abs(seen[1] - sx))
        if not along_major_first:
            yaw += math.pi / 2               # item x axis = the minor axis
        dims = np.array([sx, sy, sz]) if along_major_first else np.array([sy, sx, sz])
        centre = np.empty(3)
        for axis in range(3):
            if seen[axis] >= dims[axis] - 0.002:
                centre[axis] = (low[axis] + high[axis]) / 2
            elif axis == 2 and cut[0] > 0.5 > cut[1]:
                centre[axis] = low[axis] + dims[axis] / 2      # the top is hidden: extend up
            elif axis == 2 and cut[1] > 0.5 > cut[0]:
                centre[axis] = high[axis] - dims[axis] / 2     # the bottom is hidden: extend down
            elif eye_local[axis] <= (low[axis] + high[axis]) / 2:
                centre[axis] = low[axis] + dims[axis] / 2      # seen the low face: extend to high
            else:
                centre[axis] = high[axis] - dims[axis] / 2
        size = np.array([sx, sy, sz])
    world_xy = axes.T @ centre[:2]
    yaw = (yaw + math.pi / 2) % math.pi - math.pi / 2    # a cuboid is symmetric under a half turn
    pose = Pose.from_xyz_yaw(float(world_xy[0]), float(world_xy[1]), float(centre[2]), yaw)
    return pose, tuple(float(v) for v in size)
