"""A cylinder lying on its side (issue 25, classify dev seed 11's chips tube, refused as
"diameter 0.230 m"): its axis from the perceived cuboid, a grasp from above across its
diameter, and on the real simulator, perception, motion planner and KB: perceived lying,
picked, lifted and put down lying."""

from __future__ import annotations

import copy
import math

import pybullet as p
import pytest

from core.geometry import Pose
from tests.tmi.recovery_world import act, scene
from tests.tmi.test_release_recovery import COUNTER
from tmi import grasps as gr
from tmi.actions.slots import hand_heading
from tmi.lying import TOP_DOWN_RAD, fit_from_body, lying_axis

TUBE = {"id": "chips_tube_1", "cls": "ChipsTube", "shape": "cylinder", "size": [0.075, 0.075, 0.23], "mass": 0.2,
        "placement": {"on": "counter_1", "level": 0, "offset": [0.12, 0.0]}}


def test_a_lying_cylinders_axis_and_grasp_come_from_its_perceived_cuboid():
    yaw = 0.5
    lying = Pose.from_xyz_yaw(1.0, 1.2, 0.79, yaw)
    axis, diameter, length = lying_axis(lying, (0.23, 0.074, 0.076))
    assert abs(float(axis @ [math.cos(yaw), math.sin(yaw), 0.0])) == pytest.approx(1.0)
    assert (diameter, length) == pytest.approx((0.075, 0.23))
    assert lying_axis(lying, (0.075, 0.075, 0.23)) is None           # upright tube
    assert lying_axis(lying, (0.082, 0.078, 0.095)) is None          # a squat upright mug, noisy
    assert lying_axis(lying, (0.095, 0.08, 0.08)) is not None        # the same mug on its side
    grasps = gr.synthesize_grasps(lying, (0.23, 0.075, 0.075), (1.0, 0.5), shape="cylinder")
    assert grasps, grasps.reason                                     # was: "diameter 0.230 m does not fit"
    [grasp] = grasps
    assert grasp.width == pytest.approx(0.075) and grasp.pitches == (TOP_DOWN_RAD,)
    pose = gr.grasp_pose(grasp, pitch=TOP_DOWN_RAD)
    rotation = pose.matrix()[:3, :3]
    assert rotation[:, 2] == pytest.approx([0.0, 0.0, -1.0], abs=1e-9)       # straight down
    assert abs(float(rotation[:, 1] @ axis)) < 1e-9                           # closing across the axis
    assert hand_heading(pose) == pytest.approx(grasp.approach_yaw)
    # the item's body frame (axis along z) lies along the cuboid's x axis
    body = lying.compose(fit_from_body((0.23, 0.075, 0.075), "cylinder"))
    assert abs(float(body.matrix()[:3, 2] @ axis)) == pytest.approx(1.0)
    assert fit_from_body((0.075, 0.075, 0.23), "cylinder").orientation == (0.0, 0.0, 0.0, 1.0)
    assert fit_from_body((0.23, 0.075, 0.075), "box").orientation == (0.0, 0.0, 0.0, 1.0)
    # too thick to close across: refused as lying, naming its diameter
    thick = gr.synthesize_grasps(lying, (0.3, 0.12, 0.12), (1.0, 0.5), shape="cylinder")
    assert not thick and "lying, diameter 0.120 m" in thick.reason


def test_a_tube_lying_on_the_counter_is_picked_lifted_and_put_down_lying(rig_factory):
    spec = scene([copy.deepcopy(TUBE)])
    spec["furniture"].append(copy.deepcopy(COUNTER))
    rig = rig_factory(spec)
    world, body = rig.world, rig.world.body_of("chips_tube_1")
    # the tube tipped over on the counter, its axis 0.5 rad off the counter's front edge
    x, y, _ = world.ground_truth_pose("chips_tube_1").position
    p.resetBasePositionAndOrientation(body, [x, y, 0.75 + 0.0395], p.getQuaternionFromEuler([math.pi / 2, 0.0, 0.5]),
                                      physicsClientId=world.client)
    world.settle(1.0)
    for action in (act("MoveBase", "robot_1_start", "counter_1"), act("FindObj", "chips_tube_1", "counter_1"),
                   act("MoveBase", "counter_1", "chips_tube_1")):
        outcome = rig.tmi.execute(action)
        assert outcome.success, f"{action}: {outcome.cause} {outcome.message}"
    assert lying_axis(rig.tmi.ctx.kb.pose("chips_tube_1"), rig.tmi.ctx.kb.size("chips_tube_1")) is not None
    picked = rig.tmi.execute(act("PickObject", "chips_tube_1", "counter_1"))
    assert picked.success, f"{picked.cause} {picked.message}"
    assert world.held_object() == "chips_tube_1"
    assert world.ground_truth_pose("chips_tube_1").position[2] > 0.75 + 0.2          # lifted off the counter
    released = rig.tmi.execute(act("ReleaseObject", "chips_tube_1", "counter_1"))
    assert released.success, f"{released.cause} {released.message}"
    truth = world.ground_truth_pose("chips_tube_1")
    assert truth.position[2] == pytest.approx(0.75 + 0.0375, abs=0.005)          # lying on the counter
    assert abs(float(truth.matrix()[2, 2])) < 0.05
    assert rig.kb.ask("on_physical", "chips_tube_1", "counter_1") == [{}]
    assert world.hand_contacts("chips_tube_1") == ()                              # the hand left it
