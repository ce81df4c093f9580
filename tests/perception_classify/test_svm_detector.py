"""The "svm" detector in the grocery store: classes from the shipped shape classifier,
instances from the KB's beliefs, low confidence reported unknown, and the TMI's reaction
to what it could not recognise (a closer look, then the next viewpoint)."""

from __future__ import annotations

import math

import numpy as np
import pybullet as p
import pytest

from core.detections import UNKNOWN_CLASS
from core.errors import ClassifierModelError, OptionError
from knowplan.engine import Engine
from perception.classify.model import load_classifier
from planners.actions import Action, Cause
from sim.classify_training import class_specs, labelled_samples
from sim.scene import load_scene

CAMERA_Y_OFFSET = -0.21     # the head mast sits at base-frame y = -0.21 (tests/sim/test_perception.py)


@pytest.fixture(scope="module")
def engine():
    engine = Engine("grocery", detector="svm", tmi_params={"find_viewpoints": 2})
    yield engine
    engine.close()


def face(world, item_id, distance=1.1):
    """Stand in front of display_1 with the head camera in line with the item."""
    y = world.ground_truth_pose(item_id).position[1]
    world.robot.set_base_pose(distance, y + CAMERA_Y_OFFSET, math.pi)


def test_held_out_renders_are_classified_by_the_shipped_model():
    model = load_classifier()
    specs = class_specs(load_scene("grocery"))
    vectors, labels = labelled_samples(6, specs, seed=4242)      # the model was trained on seed 0
    predictions = model.predict(vectors, threshold=0.0)
    accuracy = np.mean([specs[i].cls == p.cls for i, p in zip(labels, predictions)])
    assert len(labels) >= 12 and accuracy >= 0.85


def test_front_items_are_classified_and_named_from_the_kb(engine):
    world = engine.world
    face(world, "coffee_can_1")
    target = world.ground_truth_pose("coffee_can_1").position
    detections = {d.id: d for d in engine.perception.perceive(target)}
    seen = detections["coffee_can_1"]
    assert seen.cls == "CoffeeCan" and seen.confidence >= engine.perception.svm.threshold
    assert np.linalg.norm(np.subtract(seen.pose.position, target)) < 0.02
    named = [d for d in detections.values() if d.cls != UNKNOWN_CLASS]
    # every named detection is an instance of its class believed on the display (the storage is out of view)
    assert all(engine.kb.class_of(d.id) == d.cls for d in named)
    assert all(engine.kb.ask("believed_at", d.id, "F")[0]["F"] == "display_1" for d in named)


def test_a_detection_below_the_confidence_threshold_is_unknown_never_guessed(engine):
    world, perception = engine.world, engine.perception
    face(world, "coffee_can_1")
    target = world.ground_truth_pose("coffee_can_1").position
    saved, perception.svm.threshold = perception.svm.threshold, 1.01
    try:
        detections = perception.perceive(target)
    finally:
        perception.svm.threshold = saved
    assert detections and all(d.cls == UNKNOWN_CLASS and d.id.startswith("unknown_") for d in detections)


def test_an_item_showing_less_than_the_visible_share_of_its_fitted_cuboid_is_not_reported(engine):
    world, perception = engine.world, engine.perception
    face(world, "cereal_box_1", distance=1.3)    # the top level is in view from 1.3 m
    target = world.ground_truth_pose("cereal_box_1").position
    seen = {d.id: d for d in perception.perceive(target)}["cereal_box_1"]
    # the front box, unhidden: most of its cuboid's projection shows
    assert 0.4 < seen.visible_fraction <= 1.0
    saved, perception.svm.min_visible = perception.svm.min_visible, seen.visible_fraction + 0.01
    try:
        hidden = {d.id for d in perception.perceive(target)}
    finally:
        perception.svm.min_visible = saved
    assert "cereal_box_1" not in hidden


def test_the_visible_share_counts_pixels_of_the_projected_cuboid_and_the_robot_hiding_it():
    from core.geometry import Pose
    from sim.cuboid_fit import CuboidFit
    from sim.svm_detector import visible_share

    view = p.computeViewMatrix([1.0, 0.0, 1.0], [0.0, 0.0, 1.0], [0, 0, 1])
    projection = p.computeProjectionMatrixFOV(60.0, 320 / 240, 0.05, 6.0)
    fit = CuboidFit(Pose.from_xyz_yaw(0.0, 0.0, 1.0, 0.0), (0.1, 0.2, 0.2))
    full = np.ones((240, 320), bool)
    assert visible_share(full, np.zeros_like(full), fit, view, projection) == pytest.approx(1.0)
    half = full.copy()
    half[:, 160:] = False
    assert visible_share(half, np.zeros_like(full), fit, view, projection) == pytest.approx(0.5, abs=0.03)
    # the pixels the robot's own links hide count as seen
    assert visible_share(half, ~half, fit, view, projection) == pytest.approx(1.0)


def test_find_obj_looks_closer_then_from_elsewhere_at_what_it_cannot_recognise(engine):
    world, perception = engine.world, engine.perception
    face(world, "coffee_can_1")
    engine.kb.set_robot_base(world.robot.base_pose(), world.time)
    saved, perception.svm.threshold = perception.svm.threshold, 1.01
    try:
        outcome = engine.tmi.execute(Action("FindObj", ("robot_1", "coffee_can_1", "display_1")))
    finally:
        perception.svm.threshold = saved
    assert not outcome.success and outcome.cause is Cause.NOT_FOUND
    assert "from 2 viewpoints" in outcome.message and "closer looks at what was not recognised" in outcome.message
    assert engine.kb.pose_of("coffee_can_1") is None


def test_a_foreign_model_file_and_an_unknown_detector_are_named_errors(tmp_path):
    bad = tmp_path / "model.npz"
    bad.write_text("weights, surely")
    with pytest.raises(ClassifierModelError, match=r"model\.npz: .*knowplan train-classifier"):
        Engine("grocery", detector="svm", classifier=bad)
    with pytest.raises(OptionError, match="detector: unknown 'yolo'; expected one of oracle, svm"):
        Engine("grocery", detector="yolo")
