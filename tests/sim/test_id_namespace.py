"""One id namespace: the robot, its hand, the world's own bodies, furniture and items. A
scene whose item takes the hand's or the floor's name is refused by name, a scene may name
the hand itself, and the KB never lets a second individual take a used id."""

import pytest

from core.errors import SceneError
from core.geometry import Pose
from kb.knowledge_base import KnowledgeBase
from sim.scene import scene_from_dict
from sim.world import SimWorld

FURNITURE = {"id": "shelf_a", "cls": "Shelf", "pose": {"x": 0.0, "y": 0.0, "yaw": 0.0},
             "size": [0.4, 1.0, 1.55], "levels": [0.45, 0.8, 1.15]}


def scene(item_id: str, **robot) -> dict:
    return {"name": "t", "robot": {"model": "mobile_panda", "base": {"x": -1.0, "y": 0.0, "yaw": 0.0}, **robot},
            "furniture": [FURNITURE],
            "items": [{"id": item_id, "cls": "CookieBox", "shape": "box", "size": [0.05, 0.05, 0.1], "mass": 0.2,
                       "placement": {"on": "shelf_a", "level": 1, "offset": [0.0, 0.0]}}]}


@pytest.mark.parametrize("item_id, robot, message", [
    ("hand_1", {}, r"items\[0\]\.id: duplicate id 'hand_1' \(already used by robot\.hand\)"),
    ("gripper", {"hand": "gripper"}, r"items\[0\]\.id: duplicate id 'gripper' \(already used by robot\.hand\)"),
    ("floor", {}, r"items\[0\]\.id: duplicate id 'floor' \(already used by the world's floor\)"),
    ("box_a", {"id": "bot", "hand": "bot"}, r"robot\.hand: duplicate id 'bot' \(already used by robot\.id\)"),
])
def test_a_scene_id_equal_to_an_engine_id_is_refused_by_name(item_id, robot, message):
    with pytest.raises(SceneError, match=message):
        scene_from_dict(scene(item_id, **robot))


def test_the_scene_names_the_hand_and_the_world_uses_that_name():
    world = SimWorld(scene_from_dict(scene("hand_1", hand="gripper")))
    try:
        assert world.robot.hand_id == "gripper"
        assert world.body_of("hand_1") != world.robot.body  # the item keeps its own body
    finally:
        world.close()


def test_the_kb_refuses_a_second_individual_of_an_id_and_keeps_the_first():
    kb = KnowledgeBase()
    kb.add_furniture("shelf_a", "Shelf", pose=Pose.from_xyz_yaw(0, 0, 0, 0), size=(0.4, 1.0, 1.55), levels=[0.45])
    kb.add_item("hand_1", "CookieBox", size=(0.05, 0.05, 0.1), believed_at="shelf_a")
    with pytest.raises(SceneError, match="id 'hand_1' is already used by a CookieBox; expected a new id for the Robot"):
        kb.add_robot("robot_1", hand="hand_1")
    with pytest.raises(SceneError, match="id 'shelf_a' is already used by a Shelf"):
        kb.add_item("shelf_a", "CookieBox", size=(0.05, 0.05, 0.1))
    with pytest.raises(SceneError, match="id 'bot' is already used by a Robot"):
        kb.add_robot("bot", hand="bot")
    assert kb.class_of("hand_1") == "CookieBox" and kb.class_of("shelf_a") == "Shelf"
    assert kb.ask("empty_hand", "H") == []  # no robot, no hand was half-added
    kb.add_robot("robot_1", hand="hand_2")
    assert kb.ask("empty_hand", "H") == [{"H": "hand_2"}]


def test_the_kb_does_not_take_a_perception_of_a_robot_or_furniture_for_an_item():
    kb = KnowledgeBase()
    kb.add_furniture("shelf_a", "Shelf", pose=Pose.from_xyz_yaw(0, 0, 0, 0), size=(0.4, 1.0, 1.55), levels=[0.45])
    kb.add_robot("robot_1", hand="hand_1")
    for used in ("robot_1", "hand_1", "shelf_a"):
        with pytest.raises(SceneError, match=f"perception of '{used}': '{used}' is a .*, not an item"):
            kb.perceive(used, "CookieBox", Pose.from_xyz_yaw(0, 0, 0.5, 0), size=(0.05, 0.05, 0.1), time=1.0)
    assert kb.class_of("robot_1") == "Robot" and kb.class_of("hand_1") == "Hand"
