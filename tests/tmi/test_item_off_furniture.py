"""An item seen last over no furniture (a slip or a missed release dropped it to the floor:
fulfillment seeds 1125 and 1382) has no base pose to be picked from: MoveBase fails
BASE_BLOCKED saying where it was seen and that no furniture is under it, and the Task
Manager's give-up reason carries that instead of only "the base cannot reach" it. Real
simulator, KB and TMI."""

from __future__ import annotations

from core.geometry import Pose
from planners.actions import Action, Cause

from .test_find_past_own_arm import _scene


def test_an_item_on_the_floor_is_named_as_off_its_furniture(rig_factory):
    rig = rig_factory(_scene(0.0))
    floor = Pose.from_xyz_yaw(0.55, 0.1, 0.03, 0.0)  # in front of the shelf's front (x 0.2), lying
    rig.kb.perceive("soda_can_1", rig.world.class_of("soda_can_1"), floor, (0.141, 0.053, 0.053), 0.9, rig.world.time)
    outcome = rig.tmi.execute(Action("MoveBase", ("robot_1", "robot_1_start", "soda_can_1")))
    assert not outcome.success and outcome.cause is Cause.BASE_BLOCKED
    assert "last seen at (0.55, 0.10, 0.03), over no furniture" in outcome.message, outcome.message
    assert rig.tmi.execute(Action("MoveBase", ("robot_1", "robot_1_start", "shelf_1"))).success  # the shelf still is
