"""The rules under the grasp, reach and blame behaviour (issue 25), without a simulator:
which grasp comes first, what a finger gap says, how failures are explained."""

from __future__ import annotations

import math

import pytest

from core.geometry import Pose
from planners.actions import Cause
from tmi.actions.steps import merge_records
from tmi.failures import TryRecord, classify_motion_failures
from tmi.grasps import GripperModel, clearance, synthesize_grasps
from tmi.params import TmiParams

GRIPPER = GripperModel(max_opening=0.08)
PARAMS = TmiParams()


def _grasps(size, yaw_deg, **options):
    pose = Pose.from_xyz_yaw(0.55, 0.0, 0.8, math.radians(yaw_deg))
    return synthesize_grasps(pose, size, (0.0, 0.0), GRIPPER, width_noise=PARAMS.grasp_width_noise_m,
                             min_clearance=PARAMS.min_grasp_clearance_m, **options)


def test_the_face_with_margin_comes_before_the_better_aligned_tight_one():
    grasps = _grasps((0.05, 0.074, 0.12), 30.0)
    assert [round(g.width, 3) for g in grasps] == [0.05, 0.074]
    roomy, tight = grasps.split(PARAMS.min_grasp_clearance_m)
    assert [g.width for g in roomy] == [pytest.approx(0.05)] and [g.width for g in tight] == [pytest.approx(0.074)]
    assert grasps.initial_yaw == pytest.approx(roomy.best.approach_yaw)
    assert tight.initial_yaw == pytest.approx(tight.best.approach_yaw)
    assert tight[0].score > roomy[0].score   # better aligned, yet second: 3 mm a side minus the noise
    assert tight[0].clearance == pytest.approx(0.08 - 0.074 - PARAMS.grasp_width_noise_m)


def test_without_a_margin_the_better_aligned_face_is_first_as_before():
    pose = Pose.from_xyz_yaw(0.55, 0.0, 0.8, math.radians(30.0))
    grasps = synthesize_grasps(pose, (0.05, 0.074, 0.12), (0.0, 0.0), GRIPPER)
    assert [round(g.width, 3) for g in grasps] == [0.074, 0.05]


def test_clearance_shrinks_as_the_hand_turns_across_a_box():
    grasp = _grasps((0.05, 0.074, 0.12), 30.0).best
    turned = [clearance(grasp, GRIPPER, math.radians(d)) for d in (0, 20, 40)]
    assert turned[0] == pytest.approx(0.03) and turned[0] > turned[1] > turned[2]


def test_a_movable_blocker_on_the_path_is_blocked_by_never_out_of_reach():
    tries = [TryRecord(0.0, "plan", "approach_grasp", "PATH_IN_COLLISION", ("tea_box_1",)),
             TryRecord(0.1, "ik", "reach_pregrasp", "NO_IK", check="reach pre-check (pregrasp)"),
             TryRecord(0.2, "ik_collision", "approach_grasp", "GOAL_IN_COLLISION", check="reach pre-check (grasp)")]
    diagnosis = classify_motion_failures("soda_can_1", tries)
    assert diagnosis.cause is Cause.BLOCKED_BY and diagnosis.objects == ("tea_box_1",)


def test_out_of_reach_names_the_checks_that_said_so():
    tries = [TryRecord(0.0, "ik", "approach_grasp", "NO_IK", check="reach pre-check (grasp)"),
             TryRecord(0.1, "ik_collision", "reach_pregrasp", "GOAL_IN_COLLISION", check="reach pre-check (pregrasp)")]
    diagnosis = classify_motion_failures("soda_can_1", tries)
    assert diagnosis.cause is Cause.OUT_OF_REACH
    assert diagnosis.message.startswith("soda_can_1: reach pre-check (grasp), reach pre-check (pregrasp): ")


def test_a_straight_line_that_cannot_be_followed_is_not_out_of_reach():
    tries = [TryRecord(0.0, "line", "approach_grasp", "NO_IK"), TryRecord(0.1, "ik", "reach_pregrasp", "NO_IK")]
    diagnosis = classify_motion_failures("soda_can_1", tries)
    assert diagnosis.cause is Cause.MOTION_FAILED and "line: 1" in diagnosis.message


def test_a_yaw_names_every_blocker_any_hand_variant_meets_most_blocking_first():
    blocked = [TryRecord(0.0, "plan", "approach_grasp", "PATH_IN_COLLISION", ("soda_can_2", "tea_box_1")),
               TryRecord(0.0, "line", "approach_grasp", "NO_IK"),
               TryRecord(0.0, "plan", "approach_grasp", "PATH_IN_COLLISION", ("tea_box_1",))]
    merged = merge_records(0.0, blocked)
    assert merged.stage == "plan" and merged.blockers == ("tea_box_1", "soda_can_2")
    # one variant's grasp hits the shelf alone: the others' blockers are still reported (with
    # them moved, those variants may pass), and the failure is blocked, never out of reach
    shelf = TryRecord(0.0, "ik_collision", "approach_grasp", "GOAL_IN_COLLISION", (), check="reach pre-check (grasp)")
    merged = merge_records(0.0, [shelf] + blocked)
    assert merged.blockers == ("tea_box_1", "soda_can_2")
    diagnosis = classify_motion_failures("juice_bottle_1", [merged, TryRecord(0.14, "ik", "reach_pregrasp", "NO_IK")])
    assert diagnosis.cause is Cause.BLOCKED_BY and diagnosis.objects == ("tea_box_1", "soda_can_2")
    assert merge_records(0.0, [shelf]).check == "reach pre-check (grasp)"
