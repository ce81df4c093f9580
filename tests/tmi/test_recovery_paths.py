"""Every recovery path of the TMI's pick and base motions, each driven by a deterministic
fault (``FaultConfig.contact_stop``: a safety stop on contact at a chosen phase) on the
real simulator, motion planner and KB. Each test asserts the motions run in order, the
outcome's cause and objects, and what the KB believes afterwards about the hand and the
item. Only the executor's public API is used (``execute`` and the ``Outcome``)."""

from __future__ import annotations

import pytest

from planners.actions import Cause
from sim import FaultConfig
from tests.tmi.recovery_world import LEVEL_1_CAN_Z, PLANNED_PICK, act, assert_held, assert_let_go, can, kinds, \
    picking_rig, scene, status_of, stop


def test_a_stop_while_carrying_it_out_retraces_and_carries_it_home(rig_factory):
    rig = picking_rig(rig_factory, stop("postgrasp", after=3))
    outcome = rig.tmi.execute(act("PickObject", "soda_can_1", "shelf_1"))
    assert outcome.success, f"{outcome.cause} {outcome.message}"
    # planned as usual; the postgrasp stopped, backed off along its way, then the carry
    # pose replaced the library's return_ready (which did not run)
    assert kinds(outcome) == PLANNED_PICK + ["execute_postgrasp", "retrace", "carry_home"]
    assert status_of(outcome, "execute_postgrasp") == ["COLLISION"]
    assert outcome.motions[5]["contacts"] == ["soda_can_2"]
    assert status_of(outcome, "retrace") == ["SUCCEEDED"] and status_of(outcome, "carry_home") == ["SOLVED"]
    assert_held(rig)
    # carried out of the shelf (whose front is at x 0.2), above its level
    truth = rig.world.ground_truth_pose("soda_can_1").position
    assert truth[0] > 0.3 and truth[2] > LEVEL_1_CAN_Z + 0.05


def test_a_stopped_carry_home_escapes_straight_to_the_postgrasp_first(rig_factory):
    rig = picking_rig(rig_factory, stop("postgrasp", after=3), stop("carry_home"))
    outcome = rig.tmi.execute(act("PickObject", "soda_can_1", "shelf_1"))
    assert outcome.success, f"{outcome.cause} {outcome.message}"
    assert kinds(outcome) == PLANNED_PICK + ["execute_postgrasp", "retrace", "carry_home", "escape", "carry_home"]
    assert status_of(outcome, "escape") == ["SOLVED"]
    assert_held(rig)
    assert rig.world.ground_truth_pose("soda_can_1").position[0] > 0.3


# ----------------------------------------------------------------- (2) _let_go / told held
def test_no_way_out_with_the_hand_over_the_shelf_lets_go_and_backs_out(rig_factory):
    # the postgrasp, the carry home and the escape all stop: the hand is still in the shelf
    rig = picking_rig(rig_factory, stop("postgrasp", after=3), stop("carry_home"), stop("escape"))
    outcome = rig.tmi.execute(act("PickObject", "soda_can_1", "shelf_1"))
    assert not outcome.success and outcome.cause is Cause.MOTION_FAILED
    assert outcome.objects == ("soda_can_2",)
    assert "no way out holding soda_can_1: let go of it and backed out" in outcome.message
    assert kinds(outcome, "execute_postgrasp") == ["execute_postgrasp", "retrace", "carry_home", "escape",
                                                   "back_out", "return_ready"]
    assert status_of(outcome, "back_out") == ["SOLVED"] and status_of(outcome, "return_ready")[-1] == "SOLVED"
    assert_let_go(rig)
    # let go where it was lifted: it stands on its level again, the arm folded away
    truth = rig.world.ground_truth_pose("soda_can_1")
    assert truth.position[2] == pytest.approx(LEVEL_1_CAN_Z, abs=0.01) and truth.matrix()[2, 2] > 0.95
    assert max(abs(rig.robot.arm_configuration() - rig.robot.ready_configuration)) < 0.05


def test_stuck_holding_it_outside_the_shelf_the_kb_is_told_it_is_held(rig_factory):
    # the escape reaches the postgrasp (outside the shelf's footprint), both carries stop
    rig = picking_rig(rig_factory, stop("postgrasp", after=3), stop("carry_home", times=2))
    outcome = rig.tmi.execute(act("PickObject", "soda_can_1", "shelf_1"))
    assert not outcome.success and outcome.cause is Cause.BLOCKED_BY
    assert outcome.objects == ("soda_can_2",)
    assert outcome.message == "postgrasp: the arm stopped on contact with soda_can_2"
    assert kinds(outcome, "execute_postgrasp") == ["execute_postgrasp", "retrace", "carry_home", "escape", "carry_home"]
    assert "back_out" not in kinds(outcome)        # not let go: the planner must put it down
    assert_held(rig)
    assert rig.world.ground_truth_pose("soda_can_1").position[0] > 0.2     # out of the shelf
    # the TMI agrees: a second pick is refused while the hand holds it
    again = rig.tmi.execute(act("PickObject", "soda_can_2", "shelf_1"))
    assert again.cause is Cause.MOTION_FAILED and "already holds soda_can_1" in again.message


# ----------------------------------------------------------------- (4) BASE_BLOCKED
@pytest.mark.parametrize("phase, contact, objects, slip", [
    ("global_navigation", "soda_can_1", ("soda_can_1",), 0.0),   # an item: the planner may move it
    ("local_approach", "shelf_1", (), 0.1),                     # furniture: nothing to relocate
])
def test_a_base_stopped_on_contact_is_blocked_and_the_kb_knows_where_it_stopped(rig_factory, phase, contact,
                                                                               objects, slip):
    # faults seed 1: the global motion stops short (base slip), so the local approach runs
    faults = FaultConfig(base_slip_max_m=slip, seed=1,
                         contact_stop={"phase": phase, "after_waypoints": 2, "contact": contact})
    rig = rig_factory(scene([can("soda_can_1", 0.10, 0.0)]), faults=faults)
    rig.tell_true_pose("soda_can_1")
    start = rig.robot.base_pose().position
    outcome = rig.tmi.execute(act("MoveBase", "robot_1_start", "soda_can_1"))
    assert not outcome.success and outcome.cause is Cause.BASE_BLOCKED
    assert outcome.objects == objects
    assert outcome.message == f"MoveBase: the base stopped (COLLISION) on {contact}"
    assert kinds(outcome)[-2:] == [phase, f"execute_{phase}"]      # planned, then stopped while driving it
    assert status_of(outcome, f"execute_{phase}") == ["COLLISION"]
    stopped = rig.robot.base_pose().position
    assert rig.kb.pose_of("robot_1").position == pytest.approx(stopped, abs=1e-6)
    # it set off toward the shelf and stopped before its goal (0.77 m in front of the can)
    assert stopped[0] < start[0] - 0.02 and stopped[0] > 0.79
    # the stop fired once: the planner's retry drives on to the goal (short of it by the slip at most)
    retry = rig.tmi.execute(act("MoveBase", "robot_1_start", "soda_can_1"))
    assert retry.success, retry.message
    assert 0.76 < rig.kb.pose_of("robot_1").position[0] < min(stopped[0], 0.77 + slip + 0.01)
