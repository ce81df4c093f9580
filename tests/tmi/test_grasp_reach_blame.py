"""Hands that do not fumble (issue 25): blame from the whole motion, grasps with margin, a
grasp that closed on nothing, and reach known before trying.

Real simulator, perception, KB and OMPL on a fixed Panda and one bench (``bench_world``);
the ground truth is read only by the assertions.
"""

from __future__ import annotations

import numpy as np
import pytest

from core.geometry import Pose
from planners.actions import Cause
from tmi.params import TmiParams

from tests.tmi.bench_world import item, pick, planners_used, scene

CAN = (0.066, 0.066, 0.12)


# ----------------------------------------------------------------- blame from the path
def test_an_item_on_the_approach_line_not_at_the_goal_is_the_blocker(rig_factory):
    # a slim box beside the line to the can: the hand (wider than the can) sweeps through it
    # on the straight way into the bench; the hand at the pregrasp and at the grasp, and the
    # can carried out, are clear of it. One approach, the level hand only.
    params = TmiParams(max_yaw_tries=1, pick_pitches_deg=(0.0,), grasp_look_frames=0)
    rig = rig_factory(scene([item("soda_can_7", "SodaCan", (0.066, 0.066, 0.20), 0.70, 0.0, shape="cylinder"),
                             item("tea_box_7", "TeaBox", (0.04, 0.04, 0.12), 0.50, 0.085)]), params=params)
    for name in ("soda_can_7", "tea_box_7"):
        rig.tell_true_pose(name)
    outcome = rig.tmi.execute(pick("soda_can_7"))
    assert not outcome.success and outcome.cause is Cause.BLOCKED_BY, outcome.message
    assert outcome.objects == ("tea_box_7",)
    # the hand variants of that approach (held at its middle, the tall can also higher up)
    # reach their pregrasps; each straight line in passes through the box
    kinds = [(m["kind"], m["status"]) for m in outcome.motions]
    assert kinds == [("reach_pregrasp", "SOLVED"), ("approach_grasp", "PATH_IN_COLLISION")] * 2, kinds
    assert [m["blockers"] for m in outcome.motions if m["kind"] == "approach_grasp"] == [["tea_box_7"]] * 2
    assert np.allclose(rig.robot.arm_configuration(), rig.robot.ready_configuration, atol=1e-3)   # nothing moved
    # the blame is right: without the box the same pick goes through
    rig.world.remove_object("tea_box_7")
    planned, _ = rig.tmi.plan_pick("soda_can_7", "bench_a")
    assert planned.success, planned.message


def test_path_blockers_keep_only_states_that_movable_objects_alone_block(rig_factory):
    rig = rig_factory(scene([item("soda_can_7", "SodaCan", CAN, 0.60, 0.1, shape="cylinder"),
                             item("tea_box_7", "TeaBox", (0.05, 0.1, 0.05), 0.60, -0.1)]))
    motion, world = rig.tmi.ctx.motion, rig.world
    can, box, bench = (world.body_of(n) for n in ("soda_can_7", "tea_box_7", "bench_a"))
    movable = {"soda_can_7", "tea_box_7"}.__contains__
    hits = [frozenset(), frozenset({box}), frozenset({can, bench}), frozenset({rig.robot.body})]
    assert motion.path_blockers(hits, movable) == ("tea_box_7",)           # the bench stands by the can
    assert motion.path_blockers(hits, movable, every=True) == ("tea_box_7", "soda_can_7")
    assert motion.path_blockers(hits, movable, ignore=("tea_box_7",), every=True) == ("soda_can_7",)


# ----------------------------------------------------------------- grasps with margin
def test_a_tight_face_is_skipped_for_the_face_with_margin(rig_factory):
    # 0.074 m across its better-aligned faces (0.006 m of play in the 0.08 m opening), 0.05 m
    # across the others: the hand closes across the 0.05 m
    rig = rig_factory(scene([item("tea_box_7", "TeaBox", (0.05, 0.074, 0.12), 0.55, 0.0, yaw_deg=30.0)]),
                      params=TmiParams(grasp_look_frames=0))
    rig.tell_true_pose("tea_box_7")
    outcome = rig.tmi.execute(pick("tea_box_7"))
    assert outcome.success, outcome.message
    assert rig.world.held_object() == "tea_box_7"
    assert rig.robot.gripper_opening() == pytest.approx(0.05, abs=0.004)   # across the 0.05 m faces
    assert outcome.message.startswith("picked tea_box_7 at yaw -60 deg after 1 tries")   # that face's approach


def test_a_tight_face_is_still_tried_when_it_is_the_only_one(rig_factory):
    # square in section, 0.074 m every way: no roomier grasp exists
    rig = rig_factory(scene([item("tea_box_7", "TeaBox", (0.074, 0.074, 0.12), 0.65, 0.0)]),
                      params=TmiParams(grasp_look_frames=0))
    rig.tell_true_pose("tea_box_7")
    planned, motions = rig.tmi.plan_pick("tea_box_7", "bench_a")
    assert planned.success, planned.message
    assert motions["grasp"].width == pytest.approx(0.074)


# ----------------------------------------------------------------- a grasp that closed on nothing
def test_a_grasp_short_of_the_item_is_lost_at_once_and_the_item_seen_again(rig_factory):
    # no close look before the grasp (it would correct the belief): believed 9 cm nearer the
    # robot than it stands, the fingers close in front of it
    rig = rig_factory(scene([item("soda_can_7", "SodaCan", CAN, 0.62, 0.0, shape="cylinder")]),
                      params=TmiParams(grasp_look_frames=0))
    truth = rig.world.ground_truth_pose("soda_can_7").position
    rig.kb.perceive("soda_can_7", "SodaCan", Pose.from_xyz_yaw(truth[0] - 0.09, truth[1], truth[2], 0.0), CAN, 1.0,
                    rig.world.time)
    outcome = rig.tmi.execute(pick("soda_can_7"))
    assert not outcome.success and outcome.cause is Cause.GRASP_LOST and outcome.objects == ("soda_can_7",)
    assert "after closing the gripper" in outcome.message
    executed = [m["kind"] for m in outcome.motions if m["kind"] in ("back_out", "return_ready", "execute_lift")]
    assert "execute_lift" not in executed                  # nothing was lifted: found out at once
    assert rig.kb.ask("grasped_by", "soda_can_7", "H") == [] and rig.kb.hand_state()["holding"] is None
    believed = rig.kb.pose_of("soda_can_7")               # looked at again: the belief is the truth
    assert believed is not None and believed.position == pytest.approx(truth, abs=0.015)
    assert rig.world.held_object() is None


# ----------------------------------------------------------------- know before trying
def test_an_unreachable_grasp_is_known_without_a_planner_query(rig_factory):
    # far back on the bench: the pregrasp outside its front is reachable, the grasp is not
    rig = rig_factory(scene([item("soda_can_7", "SodaCan", (0.066, 0.066, 0.20), 1.02, 0.0, shape="cylinder")]),
                      params=TmiParams(max_yaw_tries=3))
    rig.tell_true_pose("soda_can_7")
    outcome = rig.tmi.execute(pick("soda_can_7"))
    assert not outcome.success and outcome.cause is Cause.OUT_OF_REACH, outcome.message
    assert "reach" in outcome.message
    assert planners_used(outcome) == {"ik"}                    # no OMPL, no straight-line query
    assert outcome.checks < rig.tmi.params.max_checks_per_query, outcome.checks
    checks = {m.get("check") for m in outcome.motions}
    assert checks & {"reach pre-check (grasp)", "reach pre-check (pregrasp)"}, checks
    assert np.allclose(rig.robot.arm_configuration(), rig.robot.ready_configuration, atol=1e-3)   # never moved
