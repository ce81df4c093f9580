"""FindObj on a wide shelf: the robot's own arm stands in front of its camera and hides a
wedge of the view beside the base's heading. The sideways viewpoints of a search of the
whole furniture go to its ends, so an item near an end is seen from one of them (before:
steps of 0.25 m left a can near the end of a 1.12 m shelf in that wedge from every view)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from planners.actions import Action
from core.geometry import Pose
from tmi import poses as ps

WIDE = {"id": "shelf_1", "cls": "Shelf", "pose": {"x": 0.0, "y": 0.0, "yaw": 0.0}, "size": [0.4, 1.12, 1.59],
        "levels": [0.62, 0.94, 1.24], "board": 0.02}
CAN = {"cls": "SodaCan", "shape": "cylinder", "size": [0.053, 0.053, 0.141], "mass": 0.3}


def _scene(y: float) -> dict:
    can = {"id": "soda_can_1", **CAN, "placement": {"on": "shelf_1", "level": 0, "offset": [0.09, y]}}
    return {"name": "wide_shelf", "robot": {"model": "mobile_panda", "id": "robot_1",
                                            "base": {"x": 1.2, "y": 0.0, "yaw": math.pi}},
            "furniture": [WIDE], "items": [can]}


def _act(name, *args):
    return Action(name, ("robot_1",) + args)


def test_an_item_near_a_wide_shelfs_end_is_seen_past_the_robots_own_arm(rig_factory):
    rig = rig_factory(_scene(-0.408))
    assert rig.tmi.execute(_act("MoveBase", "robot_1_start", "shelf_1")).success
    outcome = rig.tmi.execute(_act("FindObj", "soda_can_1", "shelf_1"))
    assert outcome.success, outcome.message
    pose = rig.kb.pose_of("soda_can_1")
    truth = rig.world.ground_truth_pose("soda_can_1")
    assert np.linalg.norm(np.asarray(pose.position[:2]) - np.asarray(truth.position[:2])) < 0.03


def test_a_search_of_the_whole_furniture_looks_from_in_front_of_its_ends():
    furniture = ps.Furniture("shelf_1", Pose.from_xyz_yaw(0.0, 0.0, 0.0, 0.0), (0.4, 1.12, 1.59), (0.62,))
    model = ps.BasePoseModel(arm_offset=(0.12, 0.0), robot_radius=0.36)
    centre = (0.0, 0.0, 0.7)
    lateral = [ps.viewpoint(furniture, centre, k, model, span=1.12).position[1] for k in range(3)]
    assert abs(lateral[1] - lateral[0]) == abs(lateral[2] - lateral[0]) == pytest.approx(0.56)
    assert (lateral[1] - lateral[0]) * (lateral[2] - lateral[0]) < 0  # one to each end
    narrow = [ps.viewpoint(furniture, centre, k, model).position[1] for k in range(3)]  # around a believed pose
    assert abs(narrow[1] - narrow[0]) == pytest.approx(model.lateral_step)
