"""A tilted hand's palm and a tall light item (issue 27: hanging in new scenes).

Tilted down, the palm leans into the item's near face above the fingers; on a tall light tag
it tipped the tag by 12 degrees before the fingers closed, the tag was held askew, and the
hang's prerelease ran its loop into the rail (HangOn BLOCKED_BY the rail, GAVE_UP). The pick
now tries the hand variants whose palm stays clear first, and a tilted one goes in less deep
until its palm stays clear.
"""

import math

import numpy as np
import pytest

from core.geometry import Pose, rotation_from_quaternion
from evaluation.demos import hang_scene
from knowplan import Engine
from planners.actions import Action
from sim.scene.model import scene_from_dict
from tmi.actions.pick import hand_variants, palm_intrusion
from tmi.grasps import GripperModel, horizontal_gad, synthesize_grasps
from tmi.params import TmiParams

GRIPPER = GripperModel(max_opening=0.08)
PARAMS = TmiParams()


def test_a_level_palm_stays_in_front_and_a_tilted_one_leans_into_what_stands_above_the_fingers():
    # the near face 4 cm behind the fingertips, the palm 4.5 cm behind them, 3.5 cm either side
    shape = {"finger_depth": 0.045, "half_thickness": 0.035}
    assert palm_intrusion(0.04, 0.15, 0.0, **shape) == 0.0
    tilted = math.radians(30)
    # its top edge: 4.5 cos30 - 3.5 sin30 = 2.15 cm behind the tips, 1.85 cm into the item
    assert palm_intrusion(0.04, 0.15, tilted, **shape) == pytest.approx(0.04 - 0.045 * math.cos(tilted)
                                                                      + 0.035 * math.sin(tilted))
    # an item whose top is below the whole palm meets none of it
    assert palm_intrusion(0.04, -0.02, tilted, **shape) == 0.0


def test_a_tall_light_item_is_tried_with_a_level_hand_first_and_a_tilted_palm_kept_clear():
    pose = Pose.from_xyz_yaw(0.47, 0.18, 0.86, math.pi / 2)
    size = (0.067, 0.04, 0.28)                           # a tag: a block with a loop on top
    grasp = synthesize_grasps(pose, size, (0.0, 0.0), GRIPPER).best
    variants, pushing = hand_variants(grasp, pose, size, PARAMS, GRIPPER)
    raised = PARAMS.tall_raise_fraction * size[2]
    # level, level held higher, then tilted going in less deep; tilted at full depth apart
    tilted = [math.radians(p) for p in PARAMS.pick_pitches_deg[1:]]
    assert variants[:2] == [(0.0, 0.0, 0.0), (0.0, raised, 0.0)]
    assert variants[2][0] == pytest.approx(tilted[0]) and variants[2][2] > 0.0
    assert pushing == [(p, 0.0, 0.0) for p in tilted]
    for pitch, raise_by, back in variants:
        gcp = np.asarray(grasp.gcp) - back * horizontal_gad(grasp)
        ahead = 0.5 * grasp.depth + float((gcp - np.asarray(pose.position)) @ horizontal_gad(grasp))
        top = pose.position[2] + size[2] / 2 - gcp[2] - raise_by
        assert palm_intrusion(ahead, top, pitch, finger_depth=GRIPPER.finger_depth,
                              half_thickness=PARAMS.hand_half_thickness_m) <= 0.0
        assert ahead >= PARAMS.tilted_min_enclosed_fraction * grasp.depth - 1e-9


def test_a_short_item_keeps_its_hand_variants():
    pose = Pose.from_xyz_yaw(0.6, 0.0, 0.78, 0.0)
    size = (0.066, 0.066, 0.12)
    grasp = synthesize_grasps(pose, size, (0.0, 0.0), GRIPPER, shape="cylinder").best
    assert hand_variants(grasp, pose, size, PARAMS, GRIPPER) == ([(p, 0.0, 0.0) for p in PARAMS.pick_pitches_rad], [])


def _askew_deg(believed: Pose, true: Pose) -> float:
    """The angle between two orientations of the item in the hand."""
    relative = rotation_from_quaternion(believed.orientation).T @ rotation_from_quaternion(true.orientation)
    return math.degrees(math.acos(float(np.clip((np.trace(relative) - 1.0) / 2.0, -1.0, 1.0))))


def test_the_tag_is_held_as_believed_where_a_level_hand_cannot_reach_it():
    # seed 109: the level hand has no way to the tag (its pregrasp hits the table, its straight
    # approach is not followable, the higher grasp is out of reach): the tilted hand picks it,
    # and the tag sits in the hand as the TMI believes (upright when picked), not tipped over
    with Engine(scene_from_dict(hang_scene(109)), seed=109) as engine:
        for action in (Action("FindObj", ("robot_1", "tag_1", "table_1")),
                       Action("PickObject", ("robot_1", "tag_1", "table_1"))):
            outcome = engine.tmi.execute(action)
            assert outcome.success, outcome.message
        assert engine.world.grasped == "tag_1"
        ee_from_item = engine.world.robot.ee_pose().inverse().compose(engine.world.ground_truth_pose("tag_1"))
        assert _askew_deg(engine.tmi.held.ee_from_item, ee_from_item) < 3.0
