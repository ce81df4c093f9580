"""A back-row item standing against a shelf's back wall, perceived a centimetre deeper (inside
the wall: perception noise of 1 cm), is picked: its model in the hand is carried as if out of
the wall (``TmiParams.held_settle_m``, ``motion.arm.settle``). Before, every try that reached
the grasp failed on the way out, the lifted item's model starting the postgrasp motion inside
the wall (START_IN_COLLISION), and the order was given up as "out of the arm's reach" after two
such picks (fulfillment seed 1004's cereal_box_2, 1043's cookie_box_2; issue 30)."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from core.geometry import Pose
from planners.actions import Action
from tmi.params import TmiParams

BOX = (0.16, 0.065, 0.24)        # a cereal box, deep along the shelf's x
LEVEL_M = 1.15
#: its centre 9 cm behind the middle of a 0.4 m deep shelf: its back 1 cm off the back wall
TRUE_XY = (-0.09, -0.36)
#: believed 1.2 cm deeper: 2 mm inside the wall
BELIEVED_X = -0.102


def shelf_scene() -> dict:
    shelf = {"id": "rack_7", "cls": "Shelf", "pose": {"x": 0.0, "y": 0.0, "yaw": 0.0}, "size": [0.4, 1.0, 1.55],
             "levels": [0.45, 0.80, LEVEL_M], "board": 0.02}
    box = {"id": "flakes_9", "cls": "CerealBox", "shape": "box", "size": list(BOX), "mass": 0.35,
           "pose": {"x": TRUE_XY[0], "y": TRUE_XY[1], "z": LEVEL_M + BOX[2] / 2, "yaw": 0.0}}
    return {"name": "back_wall", "robot": {"model": "mobile_panda", "id": "robot_1",
                                           "base": {"x": 1.2, "y": -0.36, "yaw": math.pi}},
            "furniture": [shelf], "items": [box]}


def _pick(rig_factory, settle_m: float):
    # no close look before the grasp: this world's perception has no noise, the belief
    # stands for a noisy one
    params = replace(TmiParams(), grasp_look_frames=0, held_settle_m=settle_m)
    rig = rig_factory(shelf_scene(), params=params)
    truth = rig.world.ground_truth_pose("flakes_9")
    believed = Pose((BELIEVED_X, *truth.position[1:]), truth.orientation)
    rig.kb.perceive("flakes_9", "CerealBox", believed, BOX, 1.0, rig.world.time)
    moved = rig.tmi.execute(Action("MoveBase", ("robot_1", "rack_7", "flakes_9")))
    assert moved.success, moved.message
    return rig, rig.tmi.execute(Action("PickObject", ("robot_1", "flakes_9", "rack_7")))


def test_an_item_believed_inside_the_back_wall_is_picked(rig_factory):
    rig, outcome = _pick(rig_factory, TmiParams().held_settle_m)
    assert outcome.success, outcome.message
    truth = np.asarray(rig.world.ground_truth_pose("flakes_9").position)
    assert truth[0] > 0.2 + 0.05                              # carried out past the shelf's front
    assert rig.kb.ask("grasped_by", "flakes_9", "H")


def test_without_settling_the_way_out_starts_in_the_wall(rig_factory):
    _, outcome = _pick(rig_factory, 0.0)
    assert not outcome.success
    way_out = [m for m in outcome.motions if m.get("kind") == "postgrasp"]
    assert way_out and all(m["status"] == "START_IN_COLLISION" for m in way_out)
