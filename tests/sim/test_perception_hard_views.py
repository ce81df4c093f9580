"""Perception in the views that used to mislead it: the robot's own hand in front of an item,
and items that fell over. Each detection is told to a KB built from the scene's a-priori
knowledge, which must then put the item on the furniture it stands on."""

from __future__ import annotations

import math

import numpy as np
import pybullet as p
import pytest

from knowplan.assembly import knowledge_from_scene
from sim.perception import Perception
from sim.world import SimWorld
from tmi.poses import BasePoseModel, base_pose_for_point, furniture_of, support_of

TABLE_TOP = 0.72       # tabletop_clutter: table_1's level
AWAY = (4.0, 4.0, -5.0)   # where the items a test does not look at are put (under the floor, out of view)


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
            p.resetBasePositionAndOrientation(world.body_of(name), (AWAY[0] + 0.3 * index, AWAY[1], AWAY[2]),
                                              (0, 0, 0, 1), physicsClientId=world.client)


def _believed_support(world, detection):
    """(on_physical answers, support_of) after the KB is told the detection."""
    kb = knowledge_from_scene(world.scene, world.robot, loader="rdflib")
    try:
        kb.perceive(detection.id, detection.cls, detection.pose, detection.size, detection.confidence, 1.0)
        return [a["S"] for a in kb.ask("on_physical", detection.id, "S")], support_of(kb, detection.id)
    finally:
        kb.close()


def _hand_at(world, point, iterations: int = 300) -> None:
    """Put the grasp centre at a world point, fingers down and closed: damped least squares
    on the arm's joints only (the base stays where it is), from the current configuration."""
    robot, client = world.robot, world.client
    movable = [j for j in range(p.getNumJoints(robot.body, physicsClientId=client))
               if p.getJointInfo(robot.body, j, physicsClientId=client)[2] != p.JOINT_FIXED]
    columns = [movable.index(j) for j in robot.arm_joints]
    lower, upper = robot.arm_limits()
    down = np.diag([1.0, -1.0, -1.0])                      # the approach (z) straight down
    robot.set_gripper(0.0)
    q = robot.arm_configuration()
    for _ in range(iterations):
        ee = robot.ee_pose()
        rotation = ee.matrix()[:3, :3]
        error = np.concatenate([np.asarray(point) - ee.position, 0.5 * _rotation_error(down, rotation)])
        positions = [s[0] for s in p.getJointStates(robot.body, movable, physicsClientId=client)]
        linear, angular = p.calculateJacobian(robot.body, robot.ee_link, (0, 0, 0), positions,
                                              [0.0] * len(movable), [0.0] * len(movable), physicsClientId=client)
        jacobian = np.vstack([np.asarray(linear)[:, columns], np.asarray(angular)[:, columns]])
        step = jacobian.T @ np.linalg.solve(jacobian @ jacobian.T + 1e-3 * np.eye(6), error)
        q = np.clip(q + step, lower, upper)
        robot.set_arm_configuration(q)


def _rotation_error(target: np.ndarray, current: np.ndarray) -> np.ndarray:
    """The small rotation (axis times angle, world frame) from ``current`` to ``target``."""
    delta = target @ current.T
    return 0.5 * np.array([delta[2, 1] - delta[1, 2], delta[0, 2] - delta[2, 0], delta[1, 0] - delta[0, 1]])


# ------------------------------------------------------------------- the robot's own hand

def _hand_in_view(world, item_id, share, height):
    """The hand on the camera's line of sight to a point of the item (``height``: of its half
    height above its centre), ``share`` of the way from the camera."""
    truth = world.ground_truth_pose(item_id)
    world.robot.point_camera_at(truth.position)
    eye = np.asarray(world.robot.camera_pose().position)
    point = np.array(truth.position) + [0.0, 0.0, height * 0.5 * world.size_of(item_id)[2]]
    _hand_at(world, eye + share * (point - eye))


@pytest.mark.parametrize("item_id, share, height", [("juice_bottle_1", 0.75, 0.3), ("coffee_can_1", 0.6, 0.9)])
def test_item_behind_the_robots_hand_in_a_store_is_fitted_on_its_shelf(item_id, share, height):
    """Standing at the display, the hand covers the item's top and the arm the foot of some
    of its columns: the robot counts as an occluder and the box is anchored on the bottom
    that shows (it used to be stretched down from the hidden top, 2 cm low, onto no board)."""
    with SimWorld("grocery", seed=0) as world:
        kb = knowledge_from_scene(world.scene, world.robot, loader="rdflib")
        truth = world.ground_truth_pose(item_id)
        furniture = world.scene.item_by_id(item_id).placement.on
        base = base_pose_for_point(furniture_of(kb, furniture), truth.position, BasePoseModel(robot_radius=0.36))
        kb.close()
        world.robot.set_base_pose(base.position[0], base.position[1], base.yaw)
        _hand_in_view(world, item_id, share, height)
        detection = {d.id: d for d in _perception(world).perceive(truth.position)}[item_id]
        assert detection.visible_fraction < 0.8            # the robot's links hide part of it
        assert abs(detection.pose.position[2] - truth.position[2]) < 0.015
        on, support = _believed_support(world, detection)
        assert on == [furniture] and support == furniture


def test_item_whose_foot_a_board_edge_hides_under_the_hand_stands_on_the_board():
    """The head camera (1.13 m) looks up at the top board (1.15 m): its front edge hides the
    foot of an item in the back row while the hand hides the top. The box stands on the
    highest board point bordering its bottom (it used to rise 1.3 cm off the board)."""
    with SimWorld("grocery", seed=0) as world:
        body = world.body_of("chips_tube_1")
        x, y, z = world.ground_truth_pose("chips_tube_1").position
        p.resetBasePositionAndOrientation(body, (x - 0.18, y, z), (0, 0, 0, 1), physicsClientId=world.client)
        truth = world.ground_truth_pose("chips_tube_1")                       # the free back slot of level 2
        kb = knowledge_from_scene(world.scene, world.robot, loader="rdflib")
        base = base_pose_for_point(furniture_of(kb, "display_1"), truth.position, BasePoseModel(robot_radius=0.36))
        kb.close()
        world.robot.set_base_pose(base.position[0], base.position[1], base.yaw)
        _hand_in_view(world, "chips_tube_1", 0.75, 0.3)
        detection = {d.id: d for d in _perception(world).perceive(truth.position)}["chips_tube_1"]
        assert detection.visible_fraction < 0.8
        assert abs(detection.pose.position[2] - truth.position[2]) < 0.005
        on, support = _believed_support(world, detection)
        assert on == ["display_1"] and support == "display_1"


def test_item_under_the_hand_on_a_table_is_fitted_on_it(tabletop):
    """The hand hangs in front of the top of a tall box on the table."""
    _only(tabletop, "cereal_box_1")
    truth = tabletop.ground_truth_pose("cereal_box_1")
    _hand_in_view(tabletop, "cereal_box_1", 0.7, 0.5)
    detection = {d.id: d for d in _perception(tabletop).perceive(truth.position)}["cereal_box_1"]
    assert detection.visible_fraction < 0.9
    assert abs(detection.pose.position[2] - truth.position[2]) < 0.015
    assert detection.up_axis == 2
    on, support = _believed_support(tabletop, detection)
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
