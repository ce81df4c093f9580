"""Each spatial predicate against hand-made geometry, including the edge cases."""

import math

import pytest

from core.geometry import Pose

from .conftest import CAN, answers, put, shelf


def test_on_physical_items_on_levels_and_stacks(kb):
    shelf(kb)
    put(kb, "coffee_can_1", 2.0, 0.0, 0.45)
    put(kb, "coffee_can_2", 2.0, 0.2, 0.85)
    put(kb, "cookie_box_1", 2.0, -0.2, 0.45, cls="CookieBox", size=(0.1, 0.2, 0.2))
    put(kb, "snack_can_1", 2.0, -0.2, 0.65, cls="SnackCan")  # on top of the cookie box
    assert answers(kb.ask("on_physical", "Top", "display_1"), "Top") == ["coffee_can_1", "coffee_can_2", "cookie_box_1"]
    assert kb.ask("on_physical", "snack_can_1", "S") == [{"S": "cookie_box_1"}]
    assert kb.ask("on_physical", "X", "cookie_box_1") == [{"X": "snack_can_1"}]
    assert kb.ask("on_physical", "coffee_can_1", "display_1") == [{}]
    assert kb.ask("on_physical", "snack_can_1", "display_1") == []
    pairs = {(r["A"], r["B"]) for r in kb.ask("on_physical", "A", "B")}
    assert pairs == {("coffee_can_1", "display_1"), ("coffee_can_2", "display_1"),
                     ("cookie_box_1", "display_1"), ("snack_can_1", "cookie_box_1")}


def test_on_level_reports_the_level_index(kb):
    shelf(kb)
    put(kb, "coffee_can_1", 2.0, 0.0, 0.45)
    put(kb, "coffee_can_2", 2.0, 0.0, 1.25)
    assert kb.ask("on_level", "coffee_can_1", "display_1", "L") == [{"L": 0}]
    assert kb.ask("on_level", "X", "display_1", 2) == [{"X": "coffee_can_2"}]
    assert answers(kb.ask("on_level", "X", "F", "L"), "L") == [0, 2]


def test_touching_footprints_are_not_on(kb):
    shelf(kb)  # footprint x in [1.8, 2.2]
    put(kb, "coffee_can_1", 2.2 + CAN[0] / 2, 0.0, 0.45)   # just touches the front edge
    put(kb, "coffee_can_2", 2.2 + CAN[0] / 2 - 0.01, 0.2, 0.45)  # overhangs, 1 cm on the board
    assert answers(kb.ask("on_physical", "X", "display_1"), "X") == ["coffee_can_2"]


def test_z_contact_tolerance(kb):
    shelf(kb)
    put(kb, "coffee_can_1", 2.0, 0.0, 0.45 + 0.019)   # hovering within 2 cm: on
    put(kb, "coffee_can_2", 2.0, 0.2, 0.45 + 0.07)    # 7 cm above (beyond support_tol): not on
    put(kb, "coffee_can_3", 2.0, -0.2, 0.45 - 0.015)  # sunk 1.5 cm (perception noise): on
    assert answers(kb.ask("on_physical", "X", "display_1"), "X") == ["coffee_can_1", "coffee_can_3"]


def test_rotated_furniture_uses_its_own_frame(kb):
    shelf(kb, id="storage_1", x=-2.0, y=1.0, yaw=math.pi / 2, size=(0.4, 1.0, 1.4))  # depth along world y
    put(kb, "coffee_can_1", -2.0 + 0.45, 1.0, 0.45)   # within the 1.0 m width along world x
    put(kb, "coffee_can_2", -2.0, 1.0 + 0.3, 0.45)    # beyond the 0.4 m depth along world y
    assert answers(kb.ask("on_physical", "X", "storage_1"), "X") == ["coffee_can_1"]


def test_grasped_item_is_on_nothing(kb):
    shelf(kb)
    kb.add_robot("robot_1", hand="hand_1")
    put(kb, "coffee_can_1", 2.0, 0.0, 0.45)
    put(kb, "coffee_can_2", 2.0, 0.0, 0.57)   # stacked on coffee_can_1
    kb.grasped("coffee_can_1", "hand_1", time=2.0)
    assert kb.ask("on_physical", "coffee_can_1", "S") == []
    assert kb.ask("on_physical", "X", "coffee_can_1") == []
    assert kb.ask("grasped_by", "X", "H") == [{"X": "coffee_can_1", "H": "hand_1"}]
    assert kb.ask("empty_hand", "hand_1") == []
    kb.released("coffee_can_1", "hand_1", time=3.0, pose=Pose.from_xyz_yaw(2.0, 0.3, 0.51))
    assert kb.ask("on_physical", "coffee_can_1", "S") == [{"S": "display_1"}]
    assert kb.ask("empty_hand", "H") == [{"H": "hand_1"}]


def test_front_behind_left_right(kb):
    shelf(kb)  # front = +x; a viewer at +x looking along -x has -y on the left
    put(kb, "front", 2.1, 0.0, 0.45)
    put(kb, "back", 1.95, 0.01, 0.45)
    put(kb, "left", 2.1, -0.2, 0.45)
    put(kb, "right", 2.1, 0.2, 0.45)
    put(kb, "upstairs", 1.95, 0.0, 0.85)
    assert kb.ask("in_front_of", "front", "X") == [{"X": "back"}]
    assert kb.ask("behind", "X", "front") == [{"X": "back"}]
    assert kb.ask("in_front_of", "X", "upstairs") == []           # another level
    assert answers(kb.ask("left_of", "left", "X"), "X") == ["back", "front", "right"]
    assert answers(kb.ask("right_of", "right", "X"), "X") == ["back", "front", "left"]
    assert kb.ask("left_of", "front", "left") == []


def test_directions_follow_a_rotated_front(kb):
    shelf(kb, x=0.0, y=0.0, yaw=math.pi)  # front faces world -x, so world +y is the viewer's left
    put(kb, "a", 0.0, 0.2, 0.45)
    put(kb, "b", 0.0, -0.2, 0.45)
    put(kb, "c", -0.12, 0.2, 0.45)
    assert kb.ask("left_of", "a", "b") == [{}]
    assert kb.ask("in_front_of", "c", "a") == [{}]


def test_near(kb):
    shelf(kb)
    put(kb, "a", 2.0, 0.0, 0.45)
    put(kb, "b", 2.0, 0.2, 0.45)
    put(kb, "c", 2.0, 0.45, 0.45)
    assert answers(kb.ask("near", "a", "X"), "X") == ["b"]
    assert answers(kb.ask("near", "X", "b"), "X") == ["a", "c"]


def test_inside_basket(kb):
    kb.add_furniture("basket_1", "Basket", pose=Pose.from_xyz_yaw(0, 0, 0, 0), size=(0.3, 0.4, 0.25), levels=[0.02])
    put(kb, "mug_1", 0.05, 0.05, 0.02, cls="Mug", size=(0.08, 0.08, 0.1))
    put(kb, "mug_2", 0.5, 0.0, 0.0, cls="Mug", size=(0.08, 0.08, 0.1))
    assert kb.ask("inside", "X", "basket_1") == [{"X": "mug_1"}]
    assert kb.ask("inside", "mug_1", "B") == [{"B": "basket_1"}]


def test_occludes_needs_lateral_overlap_with_the_approach_corridor(kb):
    shelf(kb)
    put(kb, "target", 1.9, 0.0, 0.45)
    put(kb, "blocker", 2.1, 0.0, 0.45)           # straight in front
    put(kb, "finger_blocker", 2.1, 0.1, 0.45)    # corridor edge at 0.035 + 0.03 = 0.065; overlap 0.065-0.065 = 0
    put(kb, "grazing", 2.1, 0.095, 0.45)         # overlap 0.065 - 0.06 = 0.005 < 0.02: does not block
    put(kb, "side", 2.1, 0.08, 0.45, size=(0.07, 0.07, 0.12))  # overlap 0.065 - 0.045 = 0.02: blocks
    put(kb, "behind_target", 1.85, -0.3, 0.45)
    assert answers(kb.ask("occludes", "X", "target"), "X") == ["blocker", "side"]
    assert kb.ask("occludes", "target", "blocker") == []


def test_empty_slot_front_most_and_clear(kb):
    kb.add_furniture("counter_1", "Counter", pose=Pose.from_xyz_yaw(0, 0, 0, 0), size=(0.4, 0.6, 0.9))
    rows = kb.ask("empty_slot", "counter_1", [0.1, 0.1, 0.1], "P")
    first = rows[0]["P"]
    assert first == pytest.approx([0.2 - 0.02 - 0.05, 0.0, 0.9])
    put(kb, "mug_1", first[0], 0.0, 0.9, cls="Mug", size=(0.08, 0.08, 0.1))
    rows = kb.ask("empty_slot", "counter_1", [0.1, 0.1, 0.1], "P")
    for row in rows:
        x, y, z = row["P"]
        assert z == pytest.approx(0.9)
        assert abs(x) <= 0.2 - 0.02 - 0.05 + 1e-9 and abs(y) <= 0.3 - 0.02 - 0.05 + 1e-9
        gap_x, gap_y = abs(x - first[0]) - 0.09, abs(y) - 0.09
        assert max(gap_x, gap_y) >= 0.02 - 1e-9
    xs = [row["P"][0] for row in rows]
    assert xs == sorted(xs, reverse=True)
    assert kb.ask("empty_slot", "counter_1", [1.0, 1.0, 0.1], "P") == []


def test_empty_slot_respects_the_next_level(kb):
    shelf(kb, levels=[0.45, 0.6])
    rows = kb.ask("empty_slot", "display_1", [0.1, 0.1, 0.2], "P")
    assert {round(row["P"][2], 3) for row in rows} == {0.6}


def test_robot_at_front_within_a_metre(kb):
    shelf(kb)
    kb.add_robot("robot_1", hand="hand_1", base_pose=Pose.from_xyz_yaw(2.9, 0.3, 0, math.pi))
    assert kb.ask("robot_at", "robot_1", "F") == [{"F": "display_1"}]
    kb.set_robot_base(Pose.from_xyz_yaw(3.3, 0.0, 0, math.pi), time=1.0)
    assert kb.ask("robot_at", "robot_1", "F") == []
    kb.set_robot_base(Pose.from_xyz_yaw(1.5, 0.0, 0, 0), time=2.0)   # behind the shelf
    assert kb.ask("robot_at", "robot_1", "F") == []
