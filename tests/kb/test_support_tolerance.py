"""Support within perception's uncertainty: an item seen with its bottom hidden is fitted a
few centimetres off its board and still stands on it; a support that a newer perception
contradicts is not believed (``tmi.poses.support_of``)."""

from __future__ import annotations

import pytest

from core.geometry import Pose
from tmi.poses import support_of

from .conftest import CAN, answers, put, shelf

STORAGE = dict(id="storage_1", x=-2.0, y=0.0)


@pytest.mark.parametrize("offset", [-0.035, 0.035, 0.045])
def test_item_fitted_off_its_board_within_the_tolerance_stands_on_it(kb, offset):
    shelf(kb)
    put(kb, "coffee_can_1", 2.0, 0.0, 0.85 + offset)           # bottom `offset` off the middle board
    assert kb.ask("on_physical", "coffee_can_1", "S") == [{"S": "display_1"}]
    assert kb.ask("on_level", "coffee_can_1", "F", "I") == [{"F": "display_1", "I": 1}]
    assert answers(kb.ask("on_physical", "X", "display_1"), "X") == ["coffee_can_1"]
    assert kb.ask("on_level", "X", "display_1", 1) == [{"X": "coffee_can_1"}]
    assert kb.ask("believed_at", "coffee_can_1", "F") == [{"F": "display_1"}]


def test_item_farther_off_every_board_stands_on_nothing(kb):
    shelf(kb)
    put(kb, "coffee_can_1", 2.0, 0.0, 0.85 + 0.08)
    assert kb.ask("on_physical", "coffee_can_1", "S") == []
    assert kb.ask("on_physical", "X", "display_1") == []


def test_an_item_beside_the_footprint_is_not_carried_by_the_tolerance(kb):
    shelf(kb)
    put(kb, "coffee_can_1", 2.0, 0.6, 0.85 + 0.03)             # 0.6 m off centre: beyond the 1.0 m width
    assert kb.ask("on_physical", "coffee_can_1", "S") == []


def test_contact_within_z_tol_wins_over_a_level_within_the_tolerance(kb):
    """A low item stacked on another is on that item, not on the board 4 cm below."""
    shelf(kb)
    put(kb, "tea_box_1", 2.0, 0.0, 0.45, cls="TeaBox", size=(0.12, 0.07, 0.04))
    put(kb, "coffee_can_1", 2.0, 0.0, 0.49)
    assert kb.ask("on_physical", "coffee_can_1", "S") == [{"S": "tea_box_1"}]
    assert answers(kb.ask("on_physical", "X", "display_1"), "X") == ["tea_box_1"]
    assert kb.ask("on_level", "coffee_can_1", "F", "I") == []


def test_the_nearest_level_carries_a_loose_item(kb):
    shelf(kb, levels=[0.45, 0.53])                             # two surfaces 8 cm apart
    put(kb, "coffee_can_1", 2.0, 0.0, 0.45 + 0.03)             # 3 cm above the lower, 5 cm below the upper
    assert kb.ask("on_level", "coffee_can_1", "F", "I") == [{"F": "display_1", "I": 0}]
    assert kb.ask("on_level", "X", "display_1", 1) == []


def test_loose_items_share_a_level_with_the_items_that_touch_it(kb):
    shelf(kb)
    put(kb, "front", 2.15, 0.0, 0.45 - 0.03)                   # fitted 3 cm low
    put(kb, "back", 1.9, 0.0, 0.45)
    assert kb.ask("occludes", "front", "back") == [{}]
    assert kb.ask("in_front_of", "X", "back") == [{"X": "front"}]


# ----------------------------------------------------------------------- support_of

def _two_shelves(kb):
    shelf(kb)
    shelf(kb, **STORAGE)
    kb.add_item("coffee_can_1", "CoffeeCan", size=CAN, believed_at="display_1")


def test_support_of_an_unseen_item_is_where_it_is_stocked(kb):
    _two_shelves(kb)
    assert support_of(kb, "coffee_can_1") == "display_1"


def test_support_of_is_not_the_stock_place_when_the_item_was_seen_over_another(kb):
    """Seen floating over storage_1 (no surface carries it): not the stocked display_1."""
    _two_shelves(kb)
    put(kb, "coffee_can_1", -2.0, 0.0, 0.85 + 0.1, time=1.0)
    assert kb.ask("on_physical", "coffee_can_1", "S") == []
    assert kb.ask("believed_at", "coffee_can_1", "F") == [{"F": "display_1"}]
    assert support_of(kb, "coffee_can_1") == "storage_1"


def test_support_of_is_not_the_last_seen_place_when_a_newer_perception_is_elsewhere(kb):
    _two_shelves(kb)
    put(kb, "coffee_can_1", 2.0, 0.0, 0.45, time=1.0)
    assert support_of(kb, "coffee_can_1") == "display_1"
    # then seen on the floor between the shelves (it fell), and a failed pick forgot the pose
    kb.perceive("coffee_can_1", "CoffeeCan", Pose.from_xyz_yaw(0.0, 0.0, 0.06), CAN, time=2.0)
    kb.forget_pose("coffee_can_1", time=3.0)
    assert kb.ask("believed_at", "coffee_can_1", "F") == [{"F": "display_1"}]   # last seen on a shelf
    assert support_of(kb, "coffee_can_1") is None


def test_support_of_keeps_the_last_seen_place_the_latest_perception_agrees_with(kb):
    _two_shelves(kb)
    put(kb, "coffee_can_1", -2.0, 0.0, 0.45, time=1.0)
    kb.forget_pose("coffee_can_1", time=2.0)
    assert support_of(kb, "coffee_can_1") == "storage_1"


def test_support_of_a_held_item_is_its_last_place(kb):
    """Grasped since it was seen: no perception says where it is now (as before)."""
    _two_shelves(kb)
    kb.add_robot("robot_1", hand="hand_1")
    put(kb, "coffee_can_1", -2.0, 0.0, 0.45, time=1.0)
    kb.grasped("coffee_can_1", "hand_1", time=2.0)
    assert support_of(kb, "coffee_can_1") == "storage_1"
