"""The way out after a release starts from a hand that does not touch the item at all
(``let_go.retreat_watched``): the executor lets a contact that is there when a motion starts
last while the motion leaves it, so a light touch that ``free_hand`` left (under
``release_free_force_n``) dragged the released item along (the grocery demo's milk carton:
3.6 cm off its slot, RELEASE_FAILED and a replan). Real simulator, motion planner and KB."""

from __future__ import annotations

import copy

import numpy as np

from tests.tmi.recovery_world import act, scene
from tests.tmi.test_release_recovery import COUNTER

#: the grocery demo's milk carton, tall and heavy: it leans on a finger after the hand opens
CARTON = {"id": "milk_carton_1", "cls": "MilkCarton", "shape": "box", "size": [0.07, 0.07, 0.2], "mass": 1.0,
          "placement": {"on": "shelf_1", "level": 1, "offset": [0.10, 0.0]}}


def test_no_touch_of_the_released_carton_when_the_way_out_starts(rig_factory):
    spec = scene([copy.deepcopy(CARTON)])
    spec["furniture"].append(copy.deepcopy(COUNTER))
    rig = rig_factory(spec)
    rig.tell_true_pose("milk_carton_1")
    for action in (act("MoveBase", "robot_1_start", "milk_carton_1"), act("PickObject", "milk_carton_1", "shelf_1"),
                   act("MoveBase", "milk_carton_1", "counter_1")):
        outcome = rig.tmi.execute(action)
        assert outcome.success, f"{action}: {outcome.cause} {outcome.message}"
    world = rig.world
    seen = {}
    opens, follows = world.open_gripper, world.follow_arm_path

    def open_and_note(**options):
        result = opens(**options)
        seen["opened"] = np.asarray(world.ground_truth_pose("milk_carton_1").position)
        seen["touching_after_open"] = world.hand_contacts("milk_carton_1")
        return result

    def follow_and_note(path, **options):
        if options.get("phase") == "retreat" and "touching_at_retreat" not in seen:
            seen["touching_at_retreat"] = world.hand_contacts("milk_carton_1")
        return follows(path, **options)

    world.open_gripper, world.follow_arm_path = open_and_note, follow_and_note
    outcome = rig.tmi.execute(act("ReleaseObject", "milk_carton_1", "counter_1"))
    assert outcome.success, f"{outcome.cause} {outcome.message}"
    assert seen["touching_at_retreat"] == ()                     # no touch, however light, when it starts
    truth = np.asarray(world.ground_truth_pose("milk_carton_1").position)
    assert 1000.0 * np.linalg.norm(truth[:2] - seen["opened"][:2]) < 10.0
