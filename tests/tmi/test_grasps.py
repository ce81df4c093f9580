"""Grasp synthesis, checked geometrically (paper IV.C.4: GCPs inside objects, GADs from
the robot's side, the gripper can close along the GCDs)."""

import math

import numpy as np
import pytest

from core.geometry import Pose, rotation_from_quaternion
from tmi.grasps import (
    GripperModel,
    closing_width,
    grasp_pose,
    postgrasp_pose,
    pregrasp_pose,
    synthesize_grasps,
)

GRIPPER = GripperModel(max_opening=0.08)


def _inside(point, pose, size, tol=1e-9):
    local = rotation_from_quaternion(pose.orientation).T @ (np.asarray(point) - np.asarray(pose.position))
    return all(abs(local[i]) <= size[i] / 2 + tol for i in range(3))


@pytest.mark.parametrize("yaw", [0.0, 0.3, -0.7, math.pi / 4, 2.5])
@pytest.mark.parametrize("robot_xy", [(1.0, 0.0), (0.8, 0.6), (0.2, -1.0)])
def test_grasps_are_inside_from_the_robot_side_and_fit(yaw, robot_xy):
    pose = Pose.from_xyz_yaw(0.0, 0.0, 0.9, yaw)
    size = (0.06, 0.07, 0.2)
    grasps = synthesize_grasps(pose, size, robot_xy, GRIPPER)
    assert grasps, grasps.reason
    to_object = -np.asarray(robot_xy)
    for g in grasps:
        assert _inside(g.gcp, pose, size)
        gad, gcd = np.asarray(g.gad), np.asarray(g.gcd)
        assert abs(np.linalg.norm(gad) - 1) < 1e-9 and abs(np.linalg.norm(gcd) - 1) < 1e-9
        assert gad[:2] @ to_object > 0, "GAD must point from the robot's side"
        assert abs(gad[2]) < 1e-9 and abs(gcd[2]) < 1e-9, "side grasps only: no top approach"
        assert abs(gad @ gcd) < 1e-9
        assert GRIPPER.min_opening <= g.width <= GRIPPER.max_opening - 2 * GRIPPER.margin


def test_only_face_pairs_that_fit_the_opening_are_used():
    pose = Pose.from_xyz_yaw(0.0, 0.0, 0.9, 0.3)
    grasps = synthesize_grasps(pose, (0.06, 0.12, 0.2), (0.8, 0.6), GRIPPER)
    assert grasps
    # only the 0.06 face pair fits an 0.08 gripper: every grasp closes across it
    assert all(abs(g.width - 0.06) < 1e-9 for g in grasps)


def test_best_grasp_faces_the_robot():
    pose = Pose.from_xyz_yaw(0.0, 0.0, 0.9, 0.0)
    grasps = synthesize_grasps(pose, (0.05, 0.05, 0.1), (1.0, 0.1), GRIPPER)
    assert len(grasps) == 2
    best = grasps.best
    assert best.gad == pytest.approx((-1.0, 0.0, 0.0))
    assert grasps[0].score >= grasps[1].score


def test_oversized_box_has_no_grasp_and_says_why():
    pose = Pose.from_xyz_yaw(0.0, 0.0, 0.9, 0.2)
    grasps = synthesize_grasps(pose, (0.15, 0.2, 0.2), (1.0, 0.0), GRIPPER, object_id="big_box_1")
    assert not grasps
    assert "big_box_1" in grasps.reason and "does not fit" in grasps.reason


def test_deep_object_moves_gcp_toward_the_robot_but_stays_inside():
    pose = Pose.from_xyz_yaw(0.0, 0.0, 0.9, 0.0)
    size = (0.20, 0.06, 0.1)
    g = synthesize_grasps(pose, size, (1.0, 0.0), GRIPPER).best
    assert g.gcp[0] > 0.0 and _inside(g.gcp, pose, size)
    # the palm (finger_depth behind the fingertips) stops palm_clearance short of the near face
    assert g.gcp[0] + GRIPPER.finger_depth == pytest.approx(0.1 + GRIPPER.palm_clearance)


def test_small_object_is_held_across_its_middle():
    pose = Pose.from_xyz_yaw(0.0, 0.0, 0.9, 0.0)
    long_fingers = GripperModel(finger_depth=0.06)
    g = synthesize_grasps(pose, (0.05, 0.05, 0.1), (1.0, 0.0), long_fingers).best
    assert g.gcp[0] == pytest.approx(-long_fingers.pad_centre)  # fingertips beyond the centre


def test_cylinder_any_horizontal_approach_width_is_diameter():
    pose = Pose.from_xyz_yaw(0.3, 0.2, 0.9, 1.0)
    grasps = synthesize_grasps(pose, (0.07, 0.07, 0.12), (1.0, 1.0), GRIPPER, shape="cylinder")
    g = grasps.best
    direction = np.array([0.3 - 1.0, 0.2 - 1.0])
    direction /= np.linalg.norm(direction)
    assert np.asarray(g.gad[:2]) == pytest.approx(direction)
    assert g.width == pytest.approx(0.07)
    assert closing_width(g, math.radians(40)) == pytest.approx(0.07)


def test_allowed_yaw_range_sets_the_initial_orientation():
    pose = Pose.from_xyz_yaw(0.0, 0.0, 0.9, 0.0)
    grasps = synthesize_grasps(
        pose, (0.07, 0.07, 0.12), (1.0, 0.0), GRIPPER, shape="cylinder", allowed_yaw_range=(math.pi - 0.4, math.pi)
    )
    assert grasps.initial_yaw == pytest.approx(math.pi - 0.2)
    assert grasps.best.approach_yaw == pytest.approx(math.pi - 0.2)


def test_box_chord_grows_with_the_yaw_offset():
    pose = Pose.from_xyz_yaw(0.0, 0.0, 0.9, 0.0)
    g = synthesize_grasps(pose, (0.12, 0.06, 0.1), (1.0, 0.0), GRIPPER).best
    assert closing_width(g, 0.0) == pytest.approx(0.06)
    theta = math.radians(20)
    expected = 0.06 * math.cos(theta) + GRIPPER.finger_length * math.sin(theta)
    assert closing_width(g, theta, GRIPPER) == pytest.approx(expected)
    assert closing_width(g, g.yaw_range, GRIPPER) <= GRIPPER.max_opening - 2 * GRIPPER.margin
    wide = synthesize_grasps(pose, (0.12, 0.07, 0.1), (1.0, 0.0), GRIPPER).best
    assert 0 < wide.yaw_range < math.radians(40), "a wide box can only be turned a little in the hand"
    assert closing_width(wide, wide.yaw_range, GRIPPER) <= GRIPPER.max_opening - 2 * GRIPPER.margin
    assert closing_width(wide, wide.yaw_range + 0.05, GRIPPER) > GRIPPER.max_opening - 2 * GRIPPER.margin


def test_poses_follow_the_approach_direction():
    pose = Pose.from_xyz_yaw(0.0, 0.0, 0.9, 0.0)
    g = synthesize_grasps(pose, (0.05, 0.05, 0.1), (1.0, 0.0), GRIPPER).best
    hand = grasp_pose(g)
    rotation = rotation_from_quaternion(hand.orientation)
    assert rotation[:, 2] == pytest.approx(g.gad)  # z along GAD
    assert abs(rotation[:, 1] @ np.asarray(g.gcd)) == pytest.approx(1.0)  # fingers close along GCD
    pre = pregrasp_pose(g, 0.1)
    assert np.asarray(pre.position) == pytest.approx(np.asarray(g.gcp) - 0.1 * np.asarray(g.gad))
    post = postgrasp_pose(g, lift=0.03, retreat=0.1)
    assert post.position[2] == pytest.approx(g.gcp[2] + 0.03)
    assert post.position[0] == pytest.approx(g.gcp[0] + 0.1)
    turned = rotation_from_quaternion(grasp_pose(g, math.radians(8)).orientation)
    assert math.degrees(math.atan2(turned[1, 2], turned[0, 2])) == pytest.approx(180 + 8 - 360)
