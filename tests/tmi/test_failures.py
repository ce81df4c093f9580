"""The yaw-variation schedule and the failure classification (paper IV.C.4, III.B.4 (D))."""

import math


import tmi
from planners.actions import Cause
from tmi import failures
from tmi.params import TmiParams
from tmi.failures import TryRecord, classify_motion_failures, gripper_holds, release_ok, yaw_schedule


def test_schedule_alternates_in_8_degree_steps_up_to_40():
    degrees = [round(math.degrees(y)) for y in yaw_schedule(0.0)]
    assert degrees == [0, 8, -8, 16, -16, 24, -24, 32, -32, 40, -40]


def test_the_schedule_defaults_are_read_from_tmi_params():
    params = TmiParams()
    assert yaw_schedule(0.3) == yaw_schedule(0.3, step=params.yaw_step_rad, max_tries=params.max_yaw_tries)
    assert failures.YAW_STEP_DEG == tmi.YAW_STEP_DEG == params.yaw_step_deg
    assert failures.MAX_TRIES == tmi.MAX_TRIES == params.max_yaw_tries


def test_schedule_is_centred_on_the_initial_orientation_and_limited():
    centre = math.radians(30)
    yaws = yaw_schedule(centre, limit=math.radians(17))
    assert [round(math.degrees(y - centre)) for y in yaws] == [0, 8, -8, 16, -16]


def test_out_of_reach_when_ik_fails_beyond_the_arm():
    tries = [TryRecord(0.1 * i, "ik", reach=1.4, max_reach=0.85) for i in range(3)]
    d = classify_motion_failures("coffee_can_1", tries)
    assert d.cause is Cause.OUT_OF_REACH and "0.85" in d.message


def test_blocked_by_names_the_fewest_items_that_block_one_approach_not_the_union():
    tries = [
        TryRecord(0.0, "plan", blockers=("cookie_box_1", "snack_can_2")),
        TryRecord(0.1, "ik_collision", blockers=("mug_1",)),
        TryRecord(0.2, "ik_collision", blockers=("coffee_can_1", "soup_can_1")),  # the target never blocks
        TryRecord(0.3, "ik_collision", blockers=("tea_box_1", "juice_bottle_1", "cereal_box_1")),
    ]
    d = classify_motion_failures("coffee_can_1", tries)
    assert d.cause is Cause.BLOCKED_BY and d.objects == ("mug_1",)


def test_occluders_from_the_kb_complete_the_blockers():
    tries = [TryRecord(0.0, "plan")]
    d = classify_motion_failures("coffee_can_1", tries, occluders=("juice_bottle_1",))
    assert d.cause is Cause.BLOCKED_BY and d.objects == ("juice_bottle_1",)


def test_motion_failed_otherwise():
    d = classify_motion_failures("x", [TryRecord(0.0, "plan", status="TIMEOUT")])
    assert d.cause is Cause.MOTION_FAILED


def test_gripper_and_release_checks():
    params = TmiParams()
    tolerances = {"min_opening": params.fingers_closed_m, "slack": params.grasp_slack_m}
    assert gripper_holds(0.05, 0.05, **tolerances)
    assert not gripper_holds(0.0, 0.05, **tolerances)          # fully closed: nothing between the fingers
    assert not gripper_holds(0.05 + 0.031, 0.05, **tolerances)  # open wider than the item: not on it
    assert release_ok((0, 0, 1), (0.01, 0.0, 1.0))
    assert not release_ok((0, 0, 1), (0.0, 0.0, 0.5))
    assert not release_ok((0, 0, 1), None)
