"""The palm stays off a held item (issue 25, the demo's milk carton): the gripper model takes
the robot's finger depth measured on its collision geometry (0.038 m on the Panda, not the
0.045 m assumed before, which put the palm 2 mm into a 7 cm deep carton: pressed on it at
30-40 N while carried, the palm pushed it askew when the fingers opened and the way out
dragged it 3 cm off its slot). Real simulator, motion planner and KB."""

from __future__ import annotations

from tests.tmi.recovery_world import act, scene
from tmi.executor import _gripper_of
from tmi.grasps import GripperModel

CARTON = {"id": "soda_can_1", "cls": "MilkCarton", "shape": "box", "size": [0.07, 0.07, 0.2], "mass": 1.0,
          "placement": {"on": "shelf_1", "level": 1, "offset": [0.10, 0.0]}}


class _Robot:
    max_opening = 0.08


def test_the_gripper_model_takes_the_robots_finger_depth():
    assert _gripper_of(_Robot()).finger_depth == GripperModel().finger_depth      # not known: the default
    robot = _Robot()
    robot.finger_depth = 0.03
    assert _gripper_of(robot).finger_depth == 0.03


def test_a_carton_is_carried_and_let_go_without_the_palm_pressing_on_it(rig_factory):
    rig = rig_factory(scene([dict(CARTON)]))
    assert rig.robot.finger_depth == 0.038                          # measured on the Panda's hand
    assert rig.tmi.ctx.gripper.finger_depth == rig.robot.finger_depth
    rig.tell_true_pose("soda_can_1")
    for action in (act("MoveBase", "robot_1_start", "soda_can_1"), act("PickObject", "soda_can_1", "shelf_1")):
        outcome = rig.tmi.execute(action)
        assert outcome.success, f"{action}: {outcome.cause} {outcome.message}"
    palm = [c for c in rig.world.hand_contacts("soda_can_1") if c[0] == "panda_hand"]
    assert palm == []                                               # held by the fingers only
    outcome = rig.tmi.execute(act("ReleaseObject", "soda_can_1", "shelf_1"))
    assert outcome.success, f"{outcome.cause} {outcome.message}"
    assert [m for m in outcome.motions if m["kind"] == "release_free"] == []   # nothing pressed after opening
