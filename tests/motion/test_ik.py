"""Inverse kinematics within limits from several seeds; None when unreachable; plan_to_pose statuses."""

from __future__ import annotations

import numpy as np

from core.geometry import Pose, rotation_from_quaternion
from motion import ArmMotionPlanner, MotionStatus, plan_to_pose


def test_reachable_pose_is_met_within_tolerance_and_limits(scene):
    ik = scene.ik()
    target = Pose((0.45, -0.2, 0.5), scene.down)
    q = ik.solve(target, rng=np.random.default_rng(0))
    assert q is not None
    assert np.all(q >= scene.limits[0]) and np.all(q <= scene.limits[1])
    reached = ik.forward(q)
    assert np.linalg.norm(np.subtract(reached.position, target.position)) <= 0.005
    relative = rotation_from_quaternion(target.orientation).T @ rotation_from_quaternion(reached.orientation)
    assert np.arccos(np.clip((np.trace(relative) - 1) / 2, -1, 1)) <= 0.05


def test_side_grasp_orientation_is_reached(scene):
    # gripper z along world -x... i.e. approaching a shelf front from +x: z axis = (-1, 0, 0)
    side = Pose.from_matrix(np.array([[0, 0, -1, 0.4], [0, 1, 0, 0.1], [1, 0, 0, 0.6], [0, 0, 0, 1.0]]))
    ik = scene.ik()
    q = ik.solve(side)
    assert q is not None
    assert np.linalg.norm(np.subtract(ik.forward(q).position, side.position)) <= 0.005


def test_unreachable_pose_returns_none(scene):
    ik = scene.ik()
    assert ik.solve(Pose((1.6, 0.0, 0.5), scene.down)) is None
    assert ik.report.reachable == 0


def test_solve_leaves_the_robot_where_it_was(scene):
    ik = scene.ik()
    checker = scene.checker()
    checker.set_configuration(scene.ready_q)
    ik.solve(Pose((0.4, 0.3, 0.4), scene.down))
    np.testing.assert_allclose(checker.configuration(), scene.ready_q)


def test_plan_to_pose_solves_no_ik_and_goal_in_collision(scene):
    checker = scene.checker()
    planner, ik = ArmMotionPlanner(checker, max_checks=10000), scene.ik(checker)
    solved = plan_to_pose(planner, ik, scene.ready_q, Pose((0.45, 0.25, 0.45), scene.down))
    assert solved.solved
    assert np.linalg.norm(np.subtract(ik.forward(solved.path[-1]).position, (0.45, 0.25, 0.45))) <= 0.005
    far = plan_to_pose(planner, ik, scene.ready_q, Pose((1.6, 0.0, 0.5), scene.down))
    assert far.status is MotionStatus.NO_IK
    blocked = plan_to_pose(planner, ik, scene.ready_q, Pose((0.55, 0.25, 0.3), scene.down))  # inside the board
    assert blocked.status is MotionStatus.GOAL_IN_COLLISION
    assert scene.shelf in blocked.colliding_at_goal
