"""Training and held-out images for the shape classifier (seed 001), rendered in PyBullet.

Each render is a seeded random scene: a support (a table top or a shelf board, sometimes
with a back panel and a board above it, as on the shop's shelves), two to five items of
the scene's classes (shape, size and colour as the scene file gives them, colour
jittered) at random positions and yaws, some lying on their side, sometimes an occluder
between the camera and an item, a camera at a random distance, height and bearing like
the robot's head camera, random lighting, and noise on depth and colour. The image goes
through the same segmentation as at run time (``perception.image.segment_image``);
a segment is labelled with the class of the item that covers most of its pixels (the
renderer's segmentation is the ground truth here, and only here).

``train_classifier`` renders a training set, selects features and kernel by
cross-validation and writes the model file, with the scene's classes in it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pybullet as p
import pybullet_data

from core.errors import ClassifierTrainingError
from core.geometry import quaternion_from_yaw
from perception.classify.model import DEFAULT_MODEL, ShapeClassifier
from perception.params import SegmentParams
from perception.image import segment_image
from perception.classify.select import confidence_threshold, select_model
from perception.shape_features import FEATURE_NAMES, segment_features
from sim.scene import Scene, load_scene

WIDTH, HEIGHT, FOV_DEG, NEAR_M, FAR_M = 320, 240, 60.0, 0.05, 6.0   # the robot's head camera
#: a segment is labelled when one item covers this share of its pixels
LABEL_PURITY = 0.8
#: each class needs this many samples (3-fold cross-validation, then calibration within folds)
MIN_SAMPLES_PER_CLASS = 9


@dataclass(frozen=True)
class ClassSpec:
    """What a class looks like: the scene's shape, size and colour of its items."""

    cls: str
    shape: str
    size: tuple[float, float, float]
    colour: tuple[float, float, float, float]


def class_specs(scene: Scene) -> list[ClassSpec]:
    """One spec per item class of ``scene`` (its first item's), sorted by class."""
    specs: dict[str, ClassSpec] = {}
    for item in scene.items:
        specs.setdefault(item.cls, ClassSpec(item.cls, item.shape, tuple(item.size), tuple(item.colour)))
    return [specs[name] for name in sorted(specs)]


class Renderer:
    """A private PyBullet client that builds random scenes and renders them."""

    def __init__(self, specs: list[ClassSpec], params: SegmentParams = SegmentParams()):
        self.specs, self.params = specs, params
        self.client = p.connect(p.DIRECT)

    def close(self) -> None:
        if p.isConnected(self.client):
            p.disconnect(self.client)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def _box(self, size, position, colour, orientation=(0, 0, 0, 1)) -> int:
        half = [s / 2 for s in size]
        visual = p.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=colour, physicsClientId=self.client)
        return p.createMultiBody(0, -1, visual, list(position), list(orientation), physicsClientId=self.client)

    def _item(self, spec: ClassSpec, xy, top: float, rng: np.random.Generator) -> int:
        sx, sy, sz = spec.size
        colour = list(np.clip(np.asarray(spec.colour[:3]) + rng.normal(0, 0.03, 3), 0, 1)) + [1.0]
        yaw = float(rng.uniform(-math.pi, math.pi))
        lying = rng.random() < 0.1
        if lying:   # on its side: the item's z axis turned horizontal
            lift = sy / 2 if spec.shape == "box" else sx / 2
            orientation = p.getQuaternionFromEuler([math.pi / 2, 0.0, yaw])
        else:
            lift, orientation = sz / 2, quaternion_from_yaw(yaw)
        position = [xy[0], xy[1], top + lift]
        if spec.shape == "box":
            visual = p.createVisualShape(p.GEOM_BOX, halfExtents=[sx / 2, sy / 2, sz / 2], rgbaColor=colour,
                                         physicsClientId=self.client)
        else:
            visual = p.createVisualShape(p.GEOM_CYLINDER, radius=sx / 2, length=sz, rgbaColor=colour,
                                         physicsClientId=self.client)
        return p.createMultiBody(0, -1, visual, position, list(orientation), physicsClientId=self.client)

    def scene(self, rng: np.random.Generator):
        """Build one random scene; returns (item bodies -> class, camera eye, target)."""
        p.resetSimulation(physicsClientId=self.client)
        p.loadURDF(str(Path(pybullet_data.getDataPath()) / "plane.urdf"), physicsClientId=self.client)
        top = float(rng.uniform(0.4, 1.2))
        depth, width = float(rng.uniform(0.35, 0.7)), float(rng.uniform(0.7, 1.2))
        wood = list(np.clip(rng.uniform(0.3, 0.9, 3), 0, 1)) + [1.0]
        self._box((depth, width, 0.02), (0, 0, top - 0.01), wood)
        if rng.random() < 0.5:
            self._box((0.02, width, 0.5), (-depth / 2 - 0.01, 0, top + 0.25), wood)
        if rng.random() < 0.3:
            self._box((depth, width, 0.02), (0, 0, top + 0.35 + 0.01), wood)
        bodies: dict[int, str] = {}
        placed: list[np.ndarray] = []
        for _ in range(int(rng.integers(2, 6))):
            spec = self.specs[int(rng.integers(len(self.specs)))]
            radius = max(spec.size[:2]) / 2 + 0.01
            for _ in range(20):
                xy = rng.uniform([-depth / 2 + radius, -width / 2 + radius], [depth / 2 - radius, width / 2 - radius])
                if all(np.linalg.norm(xy - q[:2]) > radius + q[2] for q in placed):
                    placed.append(np.array([xy[0], xy[1], radius]))
                    bodies[self._item(spec, xy, top, rng)] = spec.cls
                    break
        bearing = float(rng.uniform(-0.9, 0.9))
        distance = float(rng.uniform(0.75, 1.6))
        target = np.array([0.0, float(rng.uniform(-0.2, 0.2)), top + 0.08])
        eye = np.array([distance * math.cos(bearing), distance * math.sin(bearing) + target[1],
                        top + float(rng.uniform(0.15, 0.75))])
        if bodies and rng.random() < 0.4:
            self._occluder(rng, eye, list(bodies))
        return bodies, eye, target

    def _occluder(self, rng, eye, bodies) -> None:
        """A box part way between the camera and one item, shifted sideways to hide part of it."""
        body = bodies[int(rng.integers(len(bodies)))]
        position = np.asarray(p.getBasePositionAndOrientation(body, physicsClientId=self.client)[0])
        along = position + float(rng.uniform(0.25, 0.5)) * (eye - position)
        side = np.cross(eye - position, [0, 0, 1.0])
        side /= max(np.linalg.norm(side), 1e-9)
        along += side * float(rng.uniform(-0.06, 0.06))
        self._box(rng.uniform([0.03, 0.04, 0.05], [0.08, 0.12, 0.2]), along, list(rng.uniform(0.2, 0.9, 3)) + [1.0])

    def render(self, eye, target, rng: np.random.Generator):
        """RGB, depth and segmentation of the camera at ``eye`` looking at ``target``, with
        random lighting and camera noise."""
        view = p.computeViewMatrix(list(eye), list(target), [0, 0, 1], physicsClientId=self.client)
        projection = p.computeProjectionMatrixFOV(FOV_DEG, WIDTH / HEIGHT, NEAR_M, FAR_M, physicsClientId=self.client)
        light = rng.normal(0, 1, 3) + [0, 0, 2.0]
        _, _, rgb, depth, seg = p.getCameraImage(
            WIDTH, HEIGHT, view, projection, renderer=p.ER_TINY_RENDERER, lightDirection=list(light),
            lightColor=list(rng.uniform(0.85, 1.0, 3)), lightAmbientCoeff=float(rng.uniform(0.45, 0.75)),
            lightDiffuseCoeff=float(rng.uniform(0.25, 0.5)), lightSpecularCoeff=float(rng.uniform(0.0, 0.1)),
            physicsClientId=self.client)
        rgb = np.asarray(rgb, np.uint8).reshape(HEIGHT, WIDTH, 4)[..., :3].astype(float)
        rgb = np.clip(rgb + rng.normal(0, 3.0, rgb.shape), 0, 255).astype(np.uint8)
        depth = _noisy_depth(np.asarray(depth, float).reshape(HEIGHT, WIDTH), rng)
        return rgb, depth, np.asarray(seg).reshape(HEIGHT, WIDTH), view, projection


def _noisy_depth(buffer: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Gaussian noise on metric depth (sigma 1 mm + 2 mm per metre, a stereo camera's growth)."""
    seen = buffer < 1.0 - 1e-6
    metric = FAR_M * NEAR_M / (FAR_M - (FAR_M - NEAR_M) * buffer[seen])
    metric = metric + rng.normal(0, 1.0, metric.shape) * (0.001 + 0.002 * metric)
    out = buffer.copy()
    out[seen] = (FAR_M - FAR_M * NEAR_M / metric) / (FAR_M - NEAR_M)
    return out


def labelled_samples(renders: int, specs: list[ClassSpec], *, seed: int, params: SegmentParams = SegmentParams(),
                     images: list | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Feature vectors and class indices (into ``specs``) of the segments of ``renders`` images;
    ``images``, when given, gets the image number of each sample appended."""
    index = {spec.cls: i for i, spec in enumerate(specs)}
    vectors, labels = [], []
    rng = np.random.default_rng(seed)
    with Renderer(specs, params) as renderer:
        for image in range(renders):
            bodies, eye, target = renderer.scene(rng)
            rgb, depth, seg, view, projection = renderer.render(eye, target, rng)
            for segment in segment_image(rgb, depth, view, projection, params=params).segments:
                ids, counts = np.unique(seg[segment.mask], return_counts=True)
                body = int(ids[np.argmax(counts)])
                if body not in bodies or counts.max() < LABEL_PURITY * counts.sum():
                    continue
                vectors.append(segment_features(segment.mask, segment.points, segment.rgb, segment.metres_per_pixel,
                                                segment.support_z))
                labels.append(index[bodies[body]])
                if images is not None:
                    images.append(image)
    return np.array(vectors, float).reshape(-1, len(vectors[0]) if vectors else 0), np.array(labels, int)


def check_samples(labels: np.ndarray, specs: list[ClassSpec], *, scene: str, renders: int) -> None:
    """``ClassifierTrainingError`` naming each class with fewer than ``MIN_SAMPLES_PER_CLASS`` samples."""
    counts = np.bincount(np.asarray(labels, int), minlength=len(specs)) if len(labels) else np.zeros(len(specs), int)
    few = [f"{spec.cls} ({int(n)})" for spec, n in zip(specs, counts) if n < MIN_SAMPLES_PER_CLASS]
    if few:
        raise ClassifierTrainingError(f"training renders of scene {scene}: too few samples of "
                                      f"{', '.join(few)}; expected at least {MIN_SAMPLES_PER_CLASS} of each "
                                      f"class (render more: --renders, now {renders})")


def train_classifier(scene: Scene | str = "grocery", *, renders: int = 400, seed: int = 0, max_subsets: int = 40,
                     out: str | Path = DEFAULT_MODEL, threshold: float | None = None,
                     unknown_share: float = 0.05) -> ShapeClassifier:
    """Render ``renders`` training images of ``scene``'s classes, select features and kernel,
    and write the model to ``out``. ``threshold``: the confidence below which a detection is
    unknown; None: the confidence of the ``unknown_share`` least confident cross-validated
    predictions (``perception.classify.select.confidence_threshold``)."""
    scene = scene if isinstance(scene, Scene) else load_scene(scene)
    specs = class_specs(scene)
    images: list[int] = []
    vectors, labels = labelled_samples(renders, specs, seed=seed, images=images)
    check_samples(labels, specs, scene=scene.name, renders=renders)
    selection = select_model(vectors, labels, max_subsets=max_subsets, seed=seed, images=np.array(images))
    columns = [i for i, name in enumerate(FEATURE_NAMES) if name in selection.features]
    if threshold is None:
        threshold = confidence_threshold(vectors[:, columns], labels, selection.kernel, unknown_share=unknown_share,
                                         seed=seed)
    info = {"scene": scene.name, "renders": renders, "seed": seed, "samples": int(len(labels)),
            "cv_accuracy": selection.cv_accuracy, "best_poly_cv": selection.best_poly,
            "best_rbf_cv": selection.best_rbf, "subsets_tried": len(selection.tried), "cv_folds": "3, grouped by image",
            "class_specs": {s.cls: {"shape": s.shape, "size": list(s.size)} for s in specs}}
    model = ShapeClassifier(tuple(s.cls for s in specs), selection.features, selection.kernel,
                            vectors[:, columns], labels, threshold, info)
    model.save(out)
    return model

