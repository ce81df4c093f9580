"""Releases that end where they should (issue 25): a tall item is let go just above a shallow
tray's floor (as low as the open hand stays clear of the rim), not dropped from the rim; a
set-aside whose item was pushed in the hand by the grasp is no failure when the item stands
upright on the table out of the way. Real simulator, perception, KB on ``tabletop_clutter.yaml``."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from core.geometry import Pose
from knowplan.engine import Engine
from planners.actions import Action
from tmi import poses as ps

TRAY = ps.Furniture("tray_1", Pose.from_xyz_yaw(0.0, 0.0, 0.0, 0.0), (0.3, 0.44, 0.55), (0.50,))


def test_drop_points_let_go_as_low_as_the_hand_clears_the_rim():
    can = (0.075, 0.075, 0.13)
    high = ps.drop_points(TRAY, can)
    assert {round(float(p[2]), 3) for p in high} == {0.56}                 # from the rim, 6 cm above the floor
    # the hand's lowest point 3 cm above the can's bottom: let go 1 cm above the rim minus that
    low = ps.drop_points(TRAY, can, hand_below=-0.03)
    assert {round(float(p[2]), 3) for p in low} == {0.53}
    # held by its very top: down to 1 cm above the floor, never into it
    assert {round(float(p[2]), 3) for p in ps.drop_points(TRAY, can, hand_below=-0.2)} == {0.51}
    # a hand reaching below the item's bottom: never higher than from the rim
    assert {round(float(p[2]), 3) for p in ps.drop_points(TRAY, can, hand_below=0.05)} == {0.56}
    # over an item inside: above its top, as before
    over = ps.drop_points(TRAY, can, hand_below=-0.2, occupied=[(0.0, 0.0, 0.62, 0.2)])
    assert {round(float(p[2]), 3) for p in over} == {0.63}


@pytest.fixture
def tabletop():
    engine = Engine("tabletop_clutter")
    yield engine
    engine.close()


def test_a_can_goes_into_the_shallow_tray_upright(tabletop):
    tmi, world = tabletop.tmi, tabletop.world
    for item in ("cereal_box_1", "coffee_can_1"):   # the box hides the can: set it aside first
        assert tmi.execute(Action("FindObj", ("robot_1", item, "table_1"))).success
        assert tmi.execute(Action("PickObject", ("robot_1", item, "table_1"))).success
        if item == "cereal_box_1":
            assert tmi.execute(Action("ReleaseAside", ("robot_1", item, "table_1", "table_1", "coffee_can_1",
                                                       "coffee_can_1"))).success
    outcome = tmi.execute(Action("ReleaseObject", ("robot_1", "coffee_can_1", "basket_1")))
    assert outcome.success, outcome.message
    truth = world.ground_truth_pose("coffee_can_1")
    assert truth.position[2] == pytest.approx(0.50 + 0.065, abs=0.01)    # standing on the floor
    up = truth.matrix()[:3, 2]
    assert up[2] > 0.99                                                 # upright


def test_a_set_aside_pushed_in_the_hand_is_no_failure_when_it_stands_out_of_the_way(tabletop):
    """A grasp that pushes the item in the hand (seen: the cereal box's grasp at a turned yaw
    pushed it 3 cm forward) leaves the TMI believing it where it is not, so it is set down
    off the slot, by more than release_tolerance_m: upright on the table and out of the
    hidden can's way, the set-aside did its job (a delivery, with no item it makes room for,
    is still checked against its slot: ``release_tolerance_m``). The push is made here by
    moving the belief of the item in the hand 4 cm towards the palm: the grasp that pushed
    is gone since the box is picked at the first, straight yaw."""
    tmi, world, kb = tabletop.tmi, tabletop.world, tabletop.kb
    assert tmi.execute(Action("FindObj", ("robot_1", "cereal_box_1", "table_1"))).success
    assert tmi.execute(Action("PickObject", ("robot_1", "cereal_box_1", "table_1"))).success
    held = tmi.memory.held
    x, y, z = held.ee_from_item.position
    tmi.memory.held = replace(held, ee_from_item=Pose((x, y, z - 0.04), held.ee_from_item.orientation))
    outcome = tmi.execute(Action("ReleaseAside", ("robot_1", "cereal_box_1", "table_1", "table_1", "coffee_can_1",
                                                  "coffee_can_1")))
    assert outcome.success, outcome.message
    assert "from the slot" in outcome.message                       # accepted off its slot, not at it
    assert kb.ask("on_physical", "cereal_box_1", "table_1") == [{}]
    assert kb.ask("occludes", "cereal_box_1", "coffee_can_1") == []
    assert world.ground_truth_pose("cereal_box_1").matrix()[2, 2] > 0.99
