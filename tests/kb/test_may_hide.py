"""may_hide/2: located items that may hide an item not seen where it is believed."""

from __future__ import annotations

from kb import KnowledgeBase
from core.geometry import Pose

CAN = (0.07, 0.07, 0.12)
BOX = (0.05, 0.15, 0.2)  # broad side to the front (local y)


def _shelf() -> KnowledgeBase:
    kb = KnowledgeBase()
    kb.add_furniture("display_1", "Shelf", pose=Pose.from_xyz_yaw(0, 3, 0, 0), size=(0.4, 1.2, 1.2), levels=[0.45, 0.8])
    kb.add_item("coffee_can_1", "CoffeeCan", size=CAN, believed_at="display_1")
    kb.add_item("cookie_box_1", "CookieBox", size=BOX, believed_at="display_1")
    kb.add_item("snack_can_1", "SnackCan", size=(0.07, 0.07, 0.05), believed_at="display_1")
    return kb


def _put(kb, item, size, x, y, level=0.45):
    kb.perceive(item, None, Pose.from_xyz_yaw(x, 3 + y, level + size[2] / 2, 0.0), size, time=1.0)


def test_front_item_may_hide_the_back_row():
    kb = _shelf()
    _put(kb, "cookie_box_1", BOX, 0.1, 0.0)  # front row: the back is hidden behind it
    assert kb.ask("may_hide", "X", "coffee_can_1") == [{"X": "cookie_box_1"}]
    # every unseen item believed there may be behind it
    assert kb.ask("may_hide", "cookie_box_1", "T") == [{"T": "coffee_can_1"}, {"T": "snack_can_1"}]


def test_nothing_hides_a_located_item_or_a_visible_back_row():
    kb = _shelf()
    _put(kb, "cookie_box_1", BOX, -0.15, 0.0)  # in the back row itself: nothing behind it fits
    assert kb.ask("may_hide", "X", "coffee_can_1") == []
    _put(kb, "cookie_box_1", BOX, 0.1, 0.0)
    _put(kb, "coffee_can_1", CAN, -0.1, 0.0)  # seen: not hidden
    assert kb.ask("may_hide", "X", "coffee_can_1") == []


def test_low_items_do_not_hide_taller_ones():
    kb = _shelf()
    _put(kb, "snack_can_1", (0.07, 0.07, 0.05), 0.1, 0.0)  # 5 cm: less than half the can
    assert kb.ask("may_hide", "X", "coffee_can_1") == []


def test_hidden_region_must_fit_the_item():
    kb = _shelf()
    kb.add_item("cereal_box_1", "CerealBox", size=(0.07, 0.07, 0.4), believed_at="display_1")
    _put(kb, "cookie_box_1", BOX, 0.1, 0.0)
    # 0.4 m tall: does not fit under the board above level 0, and level 1 hides nothing
    assert kb.ask("may_hide", "X", "cereal_box_1") == []
    # a can fits between the box and an item standing behind it (the gap is 0.14 m deep)
    _put(kb, "snack_can_1", (0.07, 0.07, 0.15), -0.1, 0.0)
    assert kb.ask("may_hide", "X", "coffee_can_1") == [{"X": "cookie_box_1"}]
    # fill the gap: nowhere left for the can behind the box
    kb.add_item("snack_can_2", "SnackCan", size=(0.07, 0.07, 0.15), believed_at="display_1")
    _put(kb, "snack_can_2", (0.07, 0.07, 0.15), 0.02, 0.0)
    assert kb.ask("may_hide", "X", "coffee_can_1") == []
