"""Perception in the views that used to mislead it: the robot's own hand in front of an item,
and items that fell over. Each detection is told to a KB built from the scene's a-priori
knowledge, which must then put the item on the furniture it stands on."""

from __future__ import annotations

import math

import numpy as np
import pybullet as p
import pytest

from knowplan.engine import knowledge_from_scene
from sim.perception import Perception
from sim.world import SimWorld
from tmi.poses import support_of

TABLE_TOP = 0.72       # tabletop_clutter: table_1's level
AWAY = (4.0, 4.0)      # where the items a test does not look at are put (on the floor, out of view)


@pytest.fixture
def tabletop():
    with SimWorld("tabletop_clutter", seed=0) as world:
        yield world


def _perception(world):
    return Perception(world, known_sizes={item.cls: tuple(item.size) for item in world.scene.items})


def _only(world, keep):
    """Every item but ``keep`` moved out of view, so nothing but the robot can hide it."""
    for index, name in enumerate(sorted(world.item_ids())):
        if name != keep:
            p.resetBasePositionAndOrientation(world.body_of(name), (AWAY[0] + 0.3 * index, AWAY[1], 0.2),
                                              (0, 0, 0, 1), physicsClientId=world.client)


def _believed_support(world, detection):
    """(on_physical answers, support_of) after the KB is told the detection."""
    kb = knowledge_from_scene(world.scene, world.robot, loader="rdflib")
    try:
        kb.perceive(detection.id, detection.cls, detection.pose, detection.size, detection.confidence, 1.0)
        return [a["S"] for a in kb.ask("on_physical", detection.id, "S")], support_of(kb, detection.id)
    finally:
        kb.close()


def _hand_at(world, point) -> None:
    """Put the hand (fingers down) at a world point with the arm's own inverse kinematics."""
    robot = world.robot
    movable = [j for j in range(p.getNumJoints(robot.body, physicsClientId=world.client))
               if p.getJointInfo(robot.body, j, physicsClientId=world.client)[2] != p.JOINT_FIXED]
    down = p.getQuaternionFromEuler((math.pi, 0.0, 0.0))
    for _ in range(4):   # a few rounds from the last answer: PyBullet's IK is local
        q = p.calculateInverseKinematics(robot.body, robot.ee_link, list(point), down, maxNumIterations=200,
                                         physicsClientId=world.client)
        by_joint = dict(zip(movable, q))
        robot.set_arm_configuration([by_joint[j] for j in robot.arm_joints])


# ------------------------------------------------------------------- the robot's own hand

@pytest.mark.parametrize("item_id, share", [("cereal_box_1", 0.55), ("milk_carton_1", 0.5)])
def test_item_behind_the_robots_fingers_is_fitted_on_its_furniture(tabletop, item_id, share):
    """The hand hangs between the camera and the item's top: the item is seen partly hidden,
    its centre stays within 1.5 cm of the truth in z, and the KB puts it on the table."""
    world = tabletop
    _only(world, item_id)
    truth = world.ground_truth_pose(item_id)
    top = np.array(truth.position) + [0.0, 0.0, 0.5 * world.size_of(item_id)[2]]
    eye = np.asarray(world.robot.camera_pose().position)
    world.robot.point_camera_at(truth.position)
    _hand_at(world, eye + share * (top - eye))
    seen = {d.id: d for d in _perception(world).perceive(truth.position)}
    assert item_id in seen
    detection = seen[item_id]
    assert detection.visible_fraction < 0.9            # the robot's links count as occluders
    assert abs(detection.pose.position[2] - truth.position[2]) < 0.015
    assert detection.up_axis == 2
    on, support = _believed_support(world, detection)
    assert on == ["table_1"] and support == "table_1"


# ------------------------------------------------------------------------ lying items

def _lay(world, item_id, xy, yaw):
    """Lay an item on the table on its side, its own z axis horizontal along ``yaw``."""
    sx = world.size_of(item_id)[0]
    orientation = p.getQuaternionFromEuler((0.0, math.pi / 2, yaw))   # own x down, own z along yaw
    position = (xy[0], xy[1], TABLE_TOP + sx / 2)
    p.resetBasePositionAndOrientation(world.body_of(item_id), position, orientation, physicsClientId=world.client)
    return np.array(position)


def _axis_error(a, b):
    return abs((a - b + math.pi / 2) % math.pi - math.pi / 2)


@pytest.mark.parametrize("item_id, xy, yaw", [("soda_can_1", (0.45, 0.0), math.pi / 2),
                                              ("soda_can_1", (0.45, 0.05), 0.6),
                                              ("milk_carton_1", (0.5, -0.05), math.pi / 2 - 0.3)])
def test_item_lying_on_the_table_is_fitted_lying(tabletop, item_id, xy, yaw):
    world = tabletop
    _only(world, item_id)
    position = _lay(world, item_id, xy, yaw)
    sx, _, sz = world.size_of(item_id)
    seen = {d.id: d for d in _perception(world).perceive(position)}
    detection = seen[item_id]
    assert detection.up_axis != 2
    assert detection.size[2] == pytest.approx(sx)                       # its lying height
    assert max(detection.size[:2]) == pytest.approx(sz)                 # its length lies flat
    long_yaw = detection.pose.yaw if detection.size[0] >= detection.size[1] else detection.pose.yaw + math.pi / 2
    assert _axis_error(long_yaw, yaw) < math.radians(8)
    assert np.linalg.norm(np.subtract(detection.pose.position, position)) < 0.015
    assert abs(detection.pose.position[2] - (TABLE_TOP + sx / 2)) < 0.01
    on, support = _believed_support(world, detection)
    assert on == ["table_1"] and support == "table_1"


def test_upright_items_are_not_fitted_lying(tabletop):
    seen = _perception(tabletop).perceive(tabletop.ground_truth_pose("cereal_box_1").position)
    assert len(seen) >= 4
    assert all(d.up_axis == 2 for d in seen)
    assert all(d.size == pytest.approx(tabletop.size_of(d.id)) for d in seen)
