"""The TMI's release and grasp-lost recovery paths, each driven deterministically on the
real simulator, motion planner and KB: a contact stop (``FaultConfig.contact_stop``)
before or after the hand opens, a target with no room, a heaped basket, a wrong a-priori
height, a grasp closing on nothing, a seeded slip in transport. Public API only."""

from __future__ import annotations

import copy

import pytest

from core.geometry import Pose
from knowplan.assembly import tmi_for_world
from planners.actions import Cause
from sim import FaultConfig
from sim.scene import scene_from_dict
from tests.tmi.conftest import kb_from_scene
from tests.tmi.recovery_world import LEVEL_1_CAN_Z, act, assert_held, assert_let_go, can, kinds, \
    scene, status_of
from tmi.params import TmiParams

PLANNED_RELEASE = ["reach_prerelease", "approach_release", "retreat", "return_ready"]


def furnished(*furniture, items=None):
    """The recovery scene (shelf_1 and soda_can_1 on it) with more furniture and items."""
    spec = scene([can("soda_can_1", 0.10, 0.0)] + list(items or []))
    spec["furniture"] += [copy.deepcopy(f) for f in furniture]
    return spec


def holding_rig(rig_factory, spec=None, **options):
    """soda_can_1 picked from the shelf (every motion as planned), the KB told its pose."""
    rig = rig_factory(spec or scene([can("soda_can_1", 0.10, 0.0)]), **options)
    for item in rig.scene.items:
        rig.tell_true_pose(item.id)
    for action in (act("MoveBase", "robot_1_start", "soda_can_1"), act("PickObject", "soda_can_1", "shelf_1")):
        outcome = rig.tmi.execute(action)
        assert outcome.success, f"{action}: {outcome.cause} {outcome.message}"
    assert_held(rig)
    return rig


def released_planned(outcome) -> bool:
    """The release was planned whole (after the IK misses of the first try) before it moved."""
    planned = []
    for kind in kinds(outcome):          # the planning motions come first, then what ran
        if kind not in PLANNED_RELEASE:
            break
        planned.append(kind)
    return planned[-4:] == PLANNED_RELEASE


# ------------------------------------------------- (5) stopped while still carrying it
def test_a_stop_on_the_way_into_the_slot_carries_the_item_home_still_held(rig_factory):
    stop = {"phase": "approach_release", "after_waypoints": 3, "contact": "shelf_1"}
    rig = holding_rig(rig_factory, faults=FaultConfig(contact_stop=stop))
    outcome = rig.tmi.execute(act("ReleaseObject", "soda_can_1", "shelf_1"))
    assert not outcome.success and outcome.cause is Cause.MOTION_FAILED and outcome.objects == ()
    assert outcome.message.startswith("approach_release: execution failed (COLLISION: arm stopped on contact "
                                      "with shelf_1)")
    assert released_planned(outcome)
    assert kinds(outcome, "execute_approach_release") == ["execute_approach_release", "retrace", "carry_home"]
    assert status_of(outcome, "carry_home") == ["SOLVED"]
    assert_held(rig)                                   # not let go: the release can be tried again
    assert rig.world.ground_truth_pose("soda_can_1").position[0] > 0.3      # carried out of the shelf


# ------------------------------------------- (3) + (5) stopped after opening: the check
@pytest.mark.parametrize("after", [1, 2])
def test_a_stop_after_opening_backs_the_hand_out_and_perception_confirms_the_release(rig_factory, after):
    # the retreat stops early; the hand is not led back along the path it ran (that would
    # put the open hand back onto the can it let go): the fold starts from where it
    # stopped, backing out first when the hand still touches something
    stop = {"phase": "retreat", "after_waypoints": after, "contact": "shelf_1"}
    rig = holding_rig(rig_factory, faults=FaultConfig(contact_stop=stop))
    outcome = rig.tmi.execute(act("ReleaseObject", "soda_can_1", "shelf_1"))
    assert outcome.success, f"{outcome.cause} {outcome.message}"
    assert outcome.message == "released soda_can_1 on shelf_1"
    after_stop = kinds(outcome, "execute_retreat")
    assert after_stop[0] == "execute_retreat" and "retrace" not in after_stop
    assert status_of(outcome, "execute_retreat") == ["COLLISION"]
    assert after_stop[-1] == "return_ready" and status_of(outcome, "return_ready")[-1] == "SOLVED"
    assert set(after_stop[1:]) <= {"return_ready", "back_out"}
    # the KB: the hand is empty, the can perceived where it was let go
    assert rig.kb.ask("grasped_by", "soda_can_1", "H") == [] and rig.kb.hand_state()["holding"] is None
    truth = rig.world.ground_truth_pose("soda_can_1").position
    believed = rig.kb.pose_of("soda_can_1").position
    assert believed == pytest.approx(truth, abs=0.01) and truth[2] == pytest.approx(LEVEL_1_CAN_Z, abs=0.01)
    assert {"F": "shelf_1"} in rig.kb.ask("on_physical", "soda_can_1", "F")
    assert max(abs(rig.robot.arm_configuration() - rig.robot.ready_configuration)) < 0.05   # folded


# ----------------------------------------------------------- (5) RELEASE_FAILED branches
COUNTER = {"id": "counter_1", "cls": "Counter", "pose": {"x": 1.0, "y": 1.3, "yaw": -1.5707963},
           "size": [0.5, 0.8, 0.75], "levels": [0.75], "board": 0.02}


def test_no_empty_slot_on_the_target_fails_the_release_before_anything_moves(rig_factory):
    small = {**COUNTER, "size": [0.3, 0.3, 0.75], "pose": {"x": 1.0, "y": 1.2, "yaw": -1.5707963}}
    crate = {"id": "cereal_box_1", "cls": "CerealBox", "shape": "box", "size": [0.2, 0.2, 0.2], "mass": 0.5,
             "placement": {"on": "counter_1", "level": 0, "offset": [0.0, 0.0]}}
    rig = holding_rig(rig_factory, furnished(small, items=[crate]))
    assert rig.tmi.execute(act("MoveBase", "soda_can_1", "counter_1")).success
    outcome = rig.tmi.execute(act("ReleaseObject", "soda_can_1", "counter_1"))
    assert not outcome.success and outcome.cause is Cause.RELEASE_FAILED and outcome.objects == ()
    assert outcome.message == "ReleaseObject: no empty slot for soda_can_1 on counter_1"
    assert outcome.motions == []
    assert_held(rig)


def test_dropped_onto_what_heaps_a_basket_is_not_inside_it(rig_factory):
    basket = {"id": "basket_1", "cls": "Basket", "pose": {"x": 1.0, "y": 1.0, "yaw": -1.5707963},
              "size": [0.3, 0.44, 0.55], "levels": [0.5], "board": 0.015}
    # a box fills the basket and stands 15 cm above its rim: every drop point lies over it
    heap = {"id": "cereal_box_1", "cls": "CerealBox", "shape": "box", "size": [0.26, 0.40, 0.2], "mass": 0.5,
            "placement": {"on": "basket_1", "level": 0, "offset": [0.0, 0.0]}}
    rig = holding_rig(rig_factory, furnished(basket, items=[heap]))
    assert rig.kb.ask("inside", "cereal_box_1", "basket_1") == [{}]
    assert rig.tmi.execute(act("MoveBase", "soda_can_1", "basket_1")).success
    outcome = rig.tmi.execute(act("ReleaseObject", "soda_can_1", "basket_1"))
    assert not outcome.success and outcome.cause is Cause.RELEASE_FAILED and outcome.objects == ("soda_can_1",)
    assert "dropped over basket_1, not inside it: seen at" in outcome.message
    assert released_planned(outcome) and kinds(outcome)[-2:] == ["retreat_replanned", "return_ready"]
    # the KB: let go, believed where perception saw it, on the box, not inside the basket
    assert rig.kb.ask("grasped_by", "soda_can_1", "H") == [] and rig.world.held_object() is None
    truth = rig.world.ground_truth_pose("soda_can_1").position
    assert truth[2] == pytest.approx(0.5 + 0.2 + 0.06, abs=0.01)
    assert rig.kb.pose_of("soda_can_1").position == pytest.approx(truth, abs=0.01)
    assert rig.kb.ask("inside", "soda_can_1", "basket_1") == []


def test_an_item_seen_off_its_release_pose_fails_the_release_and_is_believed_where_seen(rig_factory):
    # the KB believes the counter 6 cm higher than it is: let go 1 cm above the believed
    # top, the can falls onto the real one and is perceived 6 cm below where it was released
    spec = furnished(COUNTER)
    rig = rig_factory(spec)
    believed = copy.deepcopy(spec)
    believed["furniture"][1]["size"][2] = believed["furniture"][1]["levels"][0] = 0.81
    rig.kb.close()
    rig.kb = kb_from_scene(scene_from_dict(believed, source="test"), rig.robot)
    rig.tmi = tmi_for_world(rig.world, rig.kb, rig.perception, seed=0, shape_of={"soda_can_1": "cylinder"}.get)
    rig.tell_true_pose("soda_can_1")
    for action in (act("MoveBase", "robot_1_start", "soda_can_1"), act("PickObject", "soda_can_1", "shelf_1"),
                   act("MoveBase", "soda_can_1", "counter_1")):
        assert rig.tmi.execute(action).success, action
    outcome = rig.tmi.execute(act("ReleaseObject", "soda_can_1", "counter_1"))
    assert not outcome.success and outcome.cause is Cause.RELEASE_FAILED and outcome.objects == ("soda_can_1",)
    assert "expected at" in outcome.message and "on counter_1, seen at" in outcome.message
    assert released_planned(outcome)
    assert rig.kb.ask("grasped_by", "soda_can_1", "H") == [] and rig.kb.hand_state()["holding"] is None
    truth = rig.world.ground_truth_pose("soda_can_1").position
    assert truth[2] == pytest.approx(0.75 + 0.06, abs=0.01)
    assert rig.kb.pose_of("soda_can_1").position == pytest.approx(truth, abs=0.01)


# ---------------------------------------------------------------- (6) GRASP_LOST
def test_a_grasp_that_closes_on_nothing_is_lost_and_the_hand_backs_out(rig_factory):
    # no close look before the grasp: it would correct the belief
    rig = rig_factory(scene([can("soda_can_1", 0.10, 0.0)]), params=TmiParams(grasp_look_frames=0))
    truth = rig.world.ground_truth_pose("soda_can_1").position
    # believed 12 cm to the side of where it stands
    rig.kb.perceive("soda_can_1", "SodaCan", Pose.from_xyz_yaw(truth[0], truth[1] + 0.12, truth[2], 0.0),
                    (0.066, 0.066, 0.12), 1.0, rig.world.time)
    assert rig.tmi.execute(act("MoveBase", "robot_1_start", "soda_can_1")).success
    outcome = rig.tmi.execute(act("PickObject", "soda_can_1", "shelf_1"))
    assert not outcome.success and outcome.cause is Cause.GRASP_LOST and outcome.objects == ("soda_can_1",)
    assert outcome.message == "PickObject: soda_can_1 is not in the hand after closing the gripper (opening 0.000 m)"
    assert kinds(outcome) == ["reach_pregrasp", "approach_grasp", "lift", "postgrasp", "return_ready",
                              "back_out", "return_ready"]
    assert_let_go(rig, seen_again=True)  # the TMI looked where it stood: the wrong belief is corrected
    assert rig.world.ground_truth_pose("soda_can_1").position == pytest.approx(truth, abs=0.01)   # untouched


def test_a_slip_in_transport_during_the_release_is_a_lost_grasp(rig_factory):
    # faults seed 4, p = 0.5, transport phase: the pick's three carrying motions hold
    # (draws 0.94, 0.51, 0.98), the release's first one (draw 0.08) drops the can
    faults = FaultConfig(grasp_slip_probability=0.5, grasp_slip_phase="transport", seed=4)
    rig = holding_rig(rig_factory, faults=faults)
    outcome = rig.tmi.execute(act("ReleaseObject", "soda_can_1", "shelf_1"))
    assert not outcome.success and outcome.cause is Cause.GRASP_LOST and outcome.objects == ("soda_can_1",)
    assert outcome.message.startswith("ReleaseObject: soda_can_1 is not in the hand during reach_prerelease")
    assert released_planned(outcome)
    assert kinds(outcome, "execute_reach_prerelease")[:2] == ["execute_reach_prerelease", "back_out"]
    assert status_of(outcome, "execute_reach_prerelease") == ["DROPPED"]
    assert_let_go(rig)
    # the TMI agrees the hand is empty: releasing it again says so, without moving
    again = rig.tmi.execute(act("ReleaseObject", "soda_can_1", "shelf_1"))
    assert again.cause is Cause.GRASP_LOST and again.motions == []


def test_an_item_lost_while_the_base_moves_is_a_lost_grasp_of_the_move(rig_factory):
    rig = holding_rig(rig_factory, furnished(COUNTER))
    rig.world.open_gripper()          # the can slips out of the folded hand before the base moves
    outcome = rig.tmi.execute(act("MoveBase", "soda_can_1", "counter_1"))
    assert not outcome.success and outcome.cause is Cause.GRASP_LOST and outcome.objects == ("soda_can_1",)
    assert outcome.message.startswith("MoveBase: soda_can_1 is not in the hand after moving to counter_1")
    assert kinds(outcome)[0] == "global_navigation"
    assert_let_go(rig)
