"""Perception (the paper's PR, Figures 4 and 5a): camera image -> object cuboids.

``perceive`` renders the robot's camera (RGB, depth, segmentation mask), back-projects
each visible object's pixels into a world point cloud and fits a bounding cuboid
(``sim.cuboid_fit``): yaw from the principal axes of the points' horizontal coordinates
(PCA), extents along those axes and z, and which face the item rests on (an item that
fell over is fitted lying). The segmentation mask stands in for the paper's 2D detector
(bounding boxes + kNN clustering), so the class of a detection is always right.

The camera sees only the faces turned to it, so the fitted cuboid is too thin. When
the class's dimensions are known (``known_sizes``: the KB knows every class's size a
priori), the cuboid is completed: each axis gets the known extent, and where the seen
extent is shorter the box is extended from the end the camera sees (``cut_ends``: an
end hidden by something in front is not a face of the box) and otherwise *away from
the camera* (the seen face is the near face). Without known sizes the seen extents are
returned as they are.

The robot's own links are occluders like any other body: the segmentation mask names
the robot's body, so an item partly behind the hand or the fingers (they cover the top
of the view while the arm works) is seen as partly hidden, its visible fraction counts
the pixels the robot covers, and its hidden end is not taken for a face.

Objects whose visible fraction (visible pixels / pixels of the object rendered with
nothing in front of it, the robot included) is below ``min_visible_fraction`` are not
detected: that is how occlusion hides the back row of a shelf.

That is ``detector="oracle"``, the ground truth. ``detector="svm"`` (``sim.svm_detector``)
segments the depth image instead, classifies each segment with the shape classifier
(seed 001) and takes the instance from the KB's beliefs (``beliefs``); a detection below
the classifier's confidence threshold comes back as class ``unknown``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pybullet as p

from core.detections import UNKNOWN_CLASS
from core.geometry import Pose
from core.camera import back_project
from sim.cuboid_fit import Cut, cut_ends, fit_cuboid, fit_item, principal_yaw, refine_yaw

DETECTORS = ("oracle", "svm")

__all__ = ["DETECTORS", "Detection", "Perception", "Cut", "cut_ends", "fit_cuboid", "fit_item", "principal_yaw",
           "refine_yaw"]

PARKED = (0.0, 0.0, -50.0)   # where occluders wait while an object is rendered alone
MIN_PIXELS = 12


@dataclass(frozen=True)
class Detection:
    """One perceived object: pose of its cuboid centre (yaw only), full size, when.

    ``up_axis``: which axis of the class's known size points up (2: upright; 0 or 1: the
    item lies on its side, and ``size`` is then its extents along the pose's yaw, across
    it and up)."""

    id: str
    cls: str
    pose: Pose
    size: tuple[float, float, float]
    visible_fraction: float
    confidence: float
    time: float
    up_axis: int = 2


class Perception:
    """The robot's object perception in a ``SimWorld``.

    Parameters: ``min_visible_fraction`` (occlusion threshold), ``noise_m`` /
    ``noise_rad`` (Gaussian sigma on position / yaw; when both are 0 the world's
    ``FaultConfig.pose_noise_*`` is used), ``seed`` (noise generator),
    ``known_sizes`` (class -> (sx, sy, sz)), ``width``/``height`` of the image;
    ``detector`` ("oracle" or "svm"), and for "svm" the KB as ``beliefs``, a
    ``classifier`` (a ``ShapeClassifier`` or a model path; default the shipped model) and
    its ``confidence_threshold`` (default the model's).
    """

    def __init__(self, world, *, min_visible_fraction: float = 0.3, noise_m: float = 0.0, noise_rad: float = 0.0,
                 seed: int = 0, known_sizes: dict | None = None, width: int = 320, height: int = 240,
                 detector: str = "oracle", beliefs=None, classifier=None, confidence_threshold: float | None = None):
        self.world = world
        self.min_visible_fraction = min_visible_fraction
        self.noise_m = noise_m or world.faults.pose_noise_m
        self.noise_rad = noise_rad or world.faults.pose_noise_rad
        self.rng = np.random.default_rng(seed)
        self.known_sizes = dict(known_sizes or {})
        self.width, self.height = width, height
        if detector not in DETECTORS:
            from core.errors import OptionError
            raise OptionError(f"detector: unknown {detector!r}; expected one of {', '.join(DETECTORS)}")
        self.detector = detector
        self.svm = (_svm_detector(world, beliefs, classifier, confidence_threshold, min_visible_fraction)
                    if detector == "svm" else None)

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
        if self.svm is not None:
            return self._perceive_svm(view, projection, frames, only)
        depth, segmentation = self._render(view, projection)
        points = back_project(depth, view, projection)
        camera = robot.camera_pose()
        eye = np.asarray(camera.position)
        right = -camera.matrix()[:3, 1]                # the camera frame's y axis is the image's left
        own = segmentation == robot.body               # the robot's own links hide what is behind them
        support = np.isin(segmentation, self._support_bodies())
        detections = []
        for name in self.world.item_ids():
            if name == self.world.grasped or (only is not None and name not in only):
                continue
            body = self.world.body_of(name)
            mask = segmentation == body
            count = int(mask.sum())
            if count < MIN_PIXELS:
                continue
            alone = self._unoccluded_mask(body, view, projection)
            fraction = min(1.0, count / max(count, int(alone.sum())))
            # the threshold is about what the world hides: pixels only the robot's own links
            # cover count as seen, since the fit is anchored on the end the camera sees (a
            # robot cut) and the robot can move its hand, while "not seen" would be told as
            # "not there" and send it searching elsewhere
            own_hidden = int((alone & own & ~mask).sum())
            if min(1.0, (count + own_hidden) / max(count, int(alone.sum()))) < self.min_visible_fraction:
                continue
            cls = self.world.class_of(name)
            fit = fit_item(points[mask], eye, self.known_sizes.get(cls),
                           cut=cut_ends(points, mask, eye, robot=own, support=support), right=right)
            for _ in range(max(1, int(frames))):
                detections.append(Detection(name, cls, self._noisy(fit.pose), fit.size, round(fraction, 3),
                                            round(min(1.0, fraction), 3), self.world.time, fit.up_axis))
        return detections

    def _perceive_svm(self, view, projection, frames: int, only) -> list[Detection]:
        """The "svm" detector's detections (classes from the classifier, ids from the KB)."""
        camera = self.world.robot.camera_pose()
        found = self.svm.detect(view, projection, self.width, self.height, np.asarray(camera.position),
                                -camera.matrix()[:3, 1], self.known_sizes)
        detections = []
        for name, cls, fit, visible, confidence in found:
            if only is not None and name not in only and cls != UNKNOWN_CLASS:
                continue
            for _ in range(max(1, int(frames))):
                detections.append(Detection(name, cls, self._noisy(fit.pose), fit.size, visible, confidence,
                                            self.world.time, fit.up_axis))
        return detections

    def _support_bodies(self) -> list[int]:
        """The bodies an item may stand on: the floor and the furniture (known a priori)."""
        return [self.world.body_of("floor")] + [self.world.body_of(f.id) for f in self.world.scene.furniture]

    # ------------------------------------------------------------ rendering
    def _render(self, view, projection):
        _, _, _, depth, segmentation = p.getCameraImage(self.width, self.height, view, projection,
                                                        renderer=p.ER_TINY_RENDERER,
                                                        physicsClientId=self.world.client)
        shape = (self.height, self.width)
        return np.asarray(depth, float).reshape(shape), np.asarray(segmentation).reshape(shape)

    def _unoccluded_mask(self, body: int, view, projection) -> np.ndarray:
        """The pixels of ``body`` with every other body, the robot included, parked out of sight.

        The view was computed before, so parking the robot does not move the camera."""
        client = self.world.client
        others = [b for b in self.world.obstacle_bodies(exclude=[body]) if b != self.world.body_of("floor")]
        others.append(self.world.robot.body)
        saved = {b: p.getBasePositionAndOrientation(b, physicsClientId=client) for b in others}
        for b in others:
            p.resetBasePositionAndOrientation(b, PARKED, (0, 0, 0, 1), physicsClientId=client)
        try:
            _, segmentation = self._render(view, projection)
        finally:
            for b, (position, orientation) in saved.items():
                p.resetBasePositionAndOrientation(b, position, orientation, physicsClientId=client)
        return segmentation == body

    def _noisy(self, pose: Pose) -> Pose:
        if self.noise_m <= 0 and self.noise_rad <= 0:
            return pose
        x, y, z = np.asarray(pose.position) + self.rng.normal(0.0, self.noise_m, 3) * (self.noise_m > 0)
        yaw = pose.yaw + (self.rng.normal(0.0, self.noise_rad) if self.noise_rad > 0 else 0.0)
        return Pose.from_xyz_yaw(x, y, z, yaw)


def _svm_detector(world, beliefs, classifier, threshold, min_visible):
    """The "svm" detector over the KB ``beliefs`` (a model path or None: loaded from file)."""
    from perception.classify.model import ShapeClassifier, load_classifier
    from sim.svm_detector import SvmDetector

    if beliefs is None:
        from core.errors import OptionError
        raise OptionError("detector 'svm': expected the KB as beliefs= (instances come from its a-priori knowledge)")
    model = classifier if isinstance(classifier, ShapeClassifier) else load_classifier(classifier)
    return SvmDetector(world, model, beliefs, threshold=threshold, min_visible=min_visible)
