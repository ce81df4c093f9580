"""may_hide/2 ranks the items that may hide a target along the line of sight from where the
robot looks: the item straight ahead first (even when it shares the cover with the one
behind it), then outwards; where the robot stands decides what is straight ahead."""

from __future__ import annotations

import math

from kb import KnowledgeBase
from core.geometry import Pose

CAN = (0.07, 0.07, 0.12)
SNACK = (0.07, 0.07, 0.15)
BOX = (0.05, 0.15, 0.2)  # broad side to the front (local y)
SHELF_Y = 3.0


def _shelf() -> KnowledgeBase:
    """The target can is believed on the shelf, not seen. Straight ahead of the shelf's middle
    two snack cans stand one behind the other; a broad box stands off to the side."""
    kb = KnowledgeBase()
    kb.add_furniture("display_1", "Shelf", pose=Pose.from_xyz_yaw(0, SHELF_Y, 0, 0), size=(0.4, 1.2, 1.2),
                     levels=[0.45, 0.8])
    kb.add_item("coffee_can_1", "CoffeeCan", size=CAN, believed_at="display_1")
    for item, cls, size, x, y in (("snack_can_1", "SnackCan", SNACK, 0.1, 0.0),
                                  ("snack_can_2", "SnackCan", SNACK, -0.02, 0.0),
                                  ("cookie_box_1", "CookieBox", BOX, 0.1, 0.35)):
        kb.add_item(item, cls, size=size, believed_at="display_1")
        kb.perceive(item, None, Pose.from_xyz_yaw(x, SHELF_Y + y, 0.45 + size[2] / 2, 0.0), size, time=1.0)
    return kb


def _hiders(kb: KnowledgeBase) -> list[str]:
    return [a["X"] for a in kb.ask("may_hide", "X", "coffee_can_1")]


def test_the_item_straight_ahead_comes_first_then_the_one_behind_it():
    kb = _shelf()
    kb.add_robot("robot_1", base_pose=Pose.from_xyz_yaw(0.75, SHELF_Y, 0.0, math.pi), time=0.0)
    # the two cans cover the spots behind them together (neither alone); the box covers more
    assert _hiders(kb) == ["snack_can_1", "snack_can_2", "cookie_box_1"]


def test_without_the_robot_at_the_shelf_the_view_is_straight_on_from_the_middle():
    kb = _shelf()
    kb.add_robot("robot_1", base_pose=Pose.from_xyz_yaw(0.0, 0.0, 0.0, 0.0), time=0.0)  # far away
    assert _hiders(kb) == ["snack_can_1", "snack_can_2", "cookie_box_1"]


def test_where_the_robot_looks_from_decides_what_is_straight_ahead():
    kb = _shelf()
    kb.add_robot("robot_1", base_pose=Pose.from_xyz_yaw(0.75, SHELF_Y + 0.35, 0.0, math.pi), time=0.0)
    assert _hiders(kb) == ["cookie_box_1", "snack_can_1", "snack_can_2"]
