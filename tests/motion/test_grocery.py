"""The real mobile Panda in grocery.yaml: base to the display in SE2, then an arm plan to a side pregrasp."""

from __future__ import annotations

import math

import numpy as np
import pytest

from core.geometry import Pose
from motion import (ArmMotionPlanner, BasePlanner, CollisionChecker, Footprint, InverseKinematics,
                             MotionStatus, plan_to_pose)
from sim import SimWorld


@pytest.fixture(scope="module")
def world():
    with SimWorld("grocery") as built:
        yield built


def _front_of(furniture, distance):
    x, y, _ = furniture.world_from_furniture().transform_point((furniture.size[0] / 2 + distance, 0.0, 0.0))
    return np.array([x, y, furniture.pose.yaw + math.pi])


def _side_pregrasp(world, item_id, back=0.10) -> Pose:
    centre = np.asarray(world.ground_truth_pose(item_id).position)
    rotation = np.array([[0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]])  # z along world -x (display yaw 0)
    matrix = np.eye(4)
    matrix[:3, :3], matrix[:3, 3] = rotation, centre + np.array([back, 0.0, 0.0])
    return Pose.from_matrix(matrix)


def test_base_drives_from_the_counter_to_the_display(world):
    scene = world.scene
    footprints = [Footprint(f.pose.x, f.pose.y, f.pose.yaw, f.size[0], f.size[1], body=world.body_of(f.id))
                  for f in scene.furniture]
    planner = BasePlanner(footprints, world.robot.radius, (-2.0, 5.0, -4.5, 4.0), seed=0)
    display = scene.furniture_by_id("display_1")
    goal = _front_of(display, 0.5)
    result = planner.plan(world.robot.base_configuration(), goal)
    assert result.solved, result.status
    assert all(planner.is_valid(x, y) for x, y, _ in result.path)
    final = planner.approach_path(goal, _front_of(display, 0.4))
    assert final.solved


def test_arm_reaches_a_front_item_of_the_display(world):
    robot = world.robot
    display = world.scene.furniture_by_id("display_1")
    robot.set_base_pose(*_front_of(display, 0.5))
    robot.set_arm_configuration(robot.ready_configuration)
    obstacles = world.obstacle_bodies()
    checker = CollisionChecker(world.client, robot.body, robot.arm_joints, obstacles=obstacles, margin=0.01)
    ik = InverseKinematics(world.client, robot.body, robot.arm_joints, robot.ee_link, robot.arm_limits(),
                           ready_q=robot.ready_configuration, checker=checker)
    planner = ArmMotionPlanner(checker, seed=3, max_checks=20000)
    result = plan_to_pose(planner, ik, robot.ready_configuration, _side_pregrasp(world, "coffee_can_1"),
                          rng=np.random.default_rng(0))
    assert result.solved, result.status
    np.testing.assert_allclose(robot.arm_configuration(), robot.ready_configuration, atol=1e-9)  # state restored
    verifier = CollisionChecker(world.client, robot.body, robot.arm_joints, obstacles=obstacles)
    for a, b in zip(result.path, result.path[1:]):
        for t in np.linspace(0.0, 1.0, 5):
            assert verifier.is_valid(a + t * (b - a))


def test_item_inside_the_shelf_back_is_blocked_or_unreachable(world):
    robot = world.robot
    checker = CollisionChecker(world.client, robot.body, robot.arm_joints, obstacles=world.obstacle_bodies())
    ik = InverseKinematics(world.client, robot.body, robot.arm_joints, robot.ee_link, robot.arm_limits(),
                           ready_q=robot.ready_configuration, checker=checker)
    # the back-row tea box sits behind coffee_can_1: a side grasp on it puts the hand through the can
    result = plan_to_pose(ArmMotionPlanner(checker), ik, robot.ready_configuration,
                          _side_pregrasp(world, "tea_box_1", back=0.0), rng=np.random.default_rng(0))
    assert result.status in (MotionStatus.GOAL_IN_COLLISION, MotionStatus.NO_IK)
    if result.status is MotionStatus.GOAL_IN_COLLISION:
        assert world.body_of("coffee_can_1") in result.colliding_at_goal
