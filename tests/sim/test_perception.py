"""Perception: PCA cuboids from the robot's camera, occlusion, noise."""

import math

import numpy as np
import pytest

from sim.faults import FaultConfig
from sim.perception import Perception
from sim.world import SimWorld

CAMERA_Y_OFFSET = -0.21     # the head mast sits at base-frame y = -0.21


def _known_sizes(world):
    return {item.cls: tuple(item.size) for item in world.scene.items}


def _face(world, item_id, distance=1.1):
    """Stand in front of display_1 with the head camera in line with the item."""
    y = world.ground_truth_pose(item_id).position[1]
    world.robot.set_base_pose(distance, y + CAMERA_Y_OFFSET, math.pi)   # yaw pi: local -y is world +y


def _yaw_error(a, b):
    """Cuboid yaw difference modulo a half turn."""
    return abs((a - b + math.pi / 2) % math.pi - math.pi / 2)


@pytest.mark.parametrize("item_id", ["cookie_box_1", "cereal_box_1", "coffee_can_1", "juice_bottle_1"])
def test_fully_visible_front_item_is_located_accurately(grocery, item_id):
    _face(grocery, item_id)
    target = grocery.ground_truth_pose(item_id)
    detections = {d.id: d for d in Perception(grocery, known_sizes=_known_sizes(grocery)).perceive(target.position)}
    seen = detections[item_id]
    assert seen.visible_fraction > 0.9 and seen.cls == grocery.class_of(item_id)
    assert np.linalg.norm(np.subtract(seen.pose.position, target.position)) < 0.015
    if grocery.scene.item_by_id(item_id).shape == "box":
        assert _yaw_error(seen.pose.yaw, target.yaw) < math.radians(5)
    assert seen.size == pytest.approx(grocery.size_of(item_id))
    assert seen.time == grocery.time


def test_without_known_sizes_the_cuboid_is_what_the_camera_saw(grocery):
    _face(grocery, "cookie_box_1")
    target = grocery.ground_truth_pose("cookie_box_1")
    seen = {d.id: d for d in Perception(grocery).perceive(target.position)}["cookie_box_1"]
    assert seen.size[0] < grocery.size_of("cookie_box_1")[0]        # only the front face and top are seen


@pytest.mark.parametrize("front, back", [("cookie_box_1", "cookie_box_2"), ("juice_bottle_1", "snack_can_2"),
                                         ("water_bottle_1", "soup_can_2"),
                                         ("coffee_can_1", "tea_box_1")])
def test_item_behind_another_is_not_detected_until_the_front_one_is_gone(grocery, front, back):
    _face(grocery, front)
    perception = Perception(grocery, known_sizes=_known_sizes(grocery))
    target = grocery.ground_truth_pose(front).position
    first = {d.id for d in perception.perceive(target)}
    assert front in first and back not in first
    body = grocery.body_of(front)
    import pybullet as p
    p.resetBasePositionAndOrientation(body, (5.0, 5.0, 0.1), (0, 0, 0, 1), physicsClientId=grocery.client)
    second = {d.id: d for d in perception.perceive(target)}
    assert back in second and front not in second
    truth = grocery.ground_truth_pose(back).position
    assert np.linalg.norm(np.subtract(second[back].pose.position, truth)) < 0.02


def test_threshold_is_configurable(grocery):
    _face(grocery, "cookie_box_1")
    target = grocery.ground_truth_pose("cookie_box_1").position
    everything = {d.id for d in Perception(grocery, min_visible_fraction=0.0).perceive(target)}
    strict = {d.id for d in Perception(grocery, min_visible_fraction=0.99).perceive(target)}
    assert strict < everything


def test_pose_noise_is_seeded():
    faults = FaultConfig(pose_noise_m=0.02, pose_noise_rad=0.1)
    with SimWorld("grocery", faults=faults) as world:
        _face(world, "coffee_can_1")
        target = world.ground_truth_pose("coffee_can_1").position
        runs = [{d.id: d.pose for d in Perception(world, seed=7).perceive(target)} for _ in range(2)]
        assert runs[0]["coffee_can_1"] == runs[1]["coffee_can_1"]
        other = {d.id: d.pose for d in Perception(world, seed=8).perceive(target)}["coffee_can_1"]
        assert other != runs[0]["coffee_can_1"]


def test_tabletop_target_is_hidden_by_the_clutter_in_front():
    with SimWorld("tabletop_clutter") as world:
        perception = Perception(world, known_sizes=_known_sizes(world))
        seen = {d.id for d in perception.perceive(world.ground_truth_pose("coffee_can_1").position)}
        assert "coffee_can_1" not in seen and "cereal_box_1" in seen
