"""Every recovery path of the TMI's pick and base motions, each driven by a deterministic
fault (``FaultConfig.contact_stop``: a safety stop on contact at a chosen phase) on the
real simulator, motion planner and KB. Each test asserts the motions run in order, the
outcome's cause and objects, and what the KB believes afterwards about the hand and the
item. Only the executor's public API is used (``execute`` and the ``Outcome``)."""

from __future__ import annotations

import copy

import pytest

from planners.actions import Action, Cause
from sim import FaultConfig

SHELF = {"id": "shelf_1", "cls": "Shelf", "pose": {"x": 0.0, "y": 0.0, "yaw": 0.0}, "size": [0.4, 0.8, 1.25],
         "levels": [0.3, 0.8], "board": 0.02}
CAN = {"cls": "SodaCan", "shape": "cylinder", "size": [0.066, 0.066, 0.12], "mass": 0.3}
LEVEL_1_CAN_Z = 0.8 + 0.06   # a can standing on the shelf's level 1


def scene(items):
    """One shelf facing +x, the robot 1 m in front of it, the given items on level 1."""
    return {"name": "recovery_test", "robot": {"model": "mobile_panda", "id": "robot_1",
                                               "base": {"x": 1.0, "y": 0.0, "yaw": 3.14159265}},
            "furniture": [copy.deepcopy(SHELF)], "items": items}


def can(item_id, x, y):
    return {"id": item_id, **copy.deepcopy(CAN), "placement": {"on": "shelf_1", "level": 1, "offset": [x, y]}}


def act(name, *args):
    return Action(name, ("robot_1",) + args)


def kinds(outcome, start: str | None = None) -> list[str]:
    """The kinds of the outcome's motions, from the first ``start`` on."""
    names = [m["kind"] for m in outcome.motions]
    return names[names.index(start):] if start else names


def status_of(outcome, kind: str) -> list[str]:
    return [m["status"] for m in outcome.motions if m["kind"] == kind]


def picking_rig(rig_factory, *stops):
    """soda_can_1 in front, its neighbour soda_can_2 15 cm to its side; the base at the
    target; the KB knows both poses. ``stops``: the contact_stop entries."""
    rig = rig_factory(scene([can("soda_can_1", 0.10, 0.0), can("soda_can_2", 0.10, 0.15)]),
                      faults=FaultConfig(contact_stop=list(stops)))
    for name in ("soda_can_1", "soda_can_2"):
        rig.tell_true_pose(name)
    moved = rig.tmi.execute(act("MoveBase", "robot_1_start", "soda_can_1"))
    assert moved.success, moved.message
    return rig


def stop(phase, after=1, contact="soda_can_2", times=1):
    return {"phase": phase, "after_waypoints": after, "contact": contact, "times": times}


PLANNED_PICK = ["reach_pregrasp", "approach_grasp", "lift", "postgrasp", "return_ready"]


def assert_held(rig, item="soda_can_1"):
    """The KB, the simulator and a second look at the hand agree: ``item`` is held."""
    assert rig.kb.ask("grasped_by", item, "H") == [{"H": "hand_1"}]
    hand = rig.kb.hand_state()
    assert hand["holding"] == item and hand["closed"]
    assert rig.world.held_object() == item


def assert_let_go(rig, item="soda_can_1"):
    """The hand is empty and open; the item's pose is not believed until perceived again."""
    assert rig.kb.ask("grasped_by", item, "H") == []
    hand = rig.kb.hand_state()
    assert hand["holding"] is None and not hand["closed"]
    assert rig.kb.pose_of(item) is None
    assert rig.world.held_object() is None


# ----------------------------------------------------------------- (1) _free_and_carry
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
