"""How the "svm" detector names what it sees: not the furniture of the robot's map (a shelf's
side panel is not an item); among unseen instances of the class first the one believed on
the furniture the segment is on, then one believed nowhere, never one believed elsewhere;
not a segment where an item of another class was seen."""

from __future__ import annotations

import math
import re
from pathlib import Path

import pytest

from knowplan.engine import Engine

GROCERY = Path(__file__).parents[2] / "domains" / "scenes" / "grocery.yaml"
CAMERA_Y_OFFSET = -0.21     # the head mast sits at base-frame y = -0.21 (tests/sim/test_perception.py)


def grocery_believing(tmp_path: Path, beliefs: dict[str, str]) -> Path:
    """The grocery scene with ``beliefs`` (item -> furniture id or "null") as its believed_at."""
    text = GROCERY.read_text()
    for item, place in beliefs.items():
        text, count = re.subn(r"(\{id: %s,.*?\}\})" % re.escape(item),
                              lambda match: match.group(1)[:-1] + f", believed_at: {place}}}", text, count=1,
                              flags=re.S)
        assert count == 1, item
    path = tmp_path / "grocery_beliefs.yaml"
    path.write_text(text.replace("name: grocery", "name: grocery_beliefs", 1))
    return path


def seen_at_the_display(engine: Engine, item: str) -> dict:
    """The svm detections, by id, with the head camera in line with ``item`` on display_1."""
    world = engine.world
    target = world.ground_truth_pose(item).position
    world.robot.set_base_pose(1.1, target[1] + CAMERA_Y_OFFSET, math.pi)
    return {d.id: d for d in engine.perception.perceive(target)}


def test_an_unseen_item_believed_nowhere_is_named_where_it_is_seen(tmp_path):
    # juice_bottle_1 is the only JuiceBottle; it stands on the display
    with Engine(grocery_believing(tmp_path, {"juice_bottle_1": "null"}), detector="svm") as engine:
        detections = seen_at_the_display(engine, "juice_bottle_1")
        assert "juice_bottle_1" in detections and detections["juice_bottle_1"].cls == "JuiceBottle"


def test_an_item_believed_elsewhere_is_not_named_even_after_it_was_not_found_there(tmp_path):
    # a misclassified segment must not take the name of an item believed elsewhere (the
    # belief is the guard; the oracle finds such an item, this detector does not)
    with Engine(grocery_believing(tmp_path, {"juice_bottle_1": "storage_1"}), detector="svm") as engine:
        assert "juice_bottle_1" not in seen_at_the_display(engine, "juice_bottle_1")
        engine.kb.tell("not_found", "juice_bottle_1", "storage_1")     # what a failed FindObj tells
        assert "juice_bottle_1" not in seen_at_the_display(engine, "juice_bottle_1")


def test_of_two_unseen_instances_the_one_believed_on_this_furniture_is_named_first(tmp_path):
    # coffee_can_1 (on the display) is believed nowhere, coffee_can_2 (in the storage) is believed
    # on the display: the can seen on the display takes the name the KB believes there
    beliefs = {"coffee_can_1": "null", "coffee_can_2": "display_1"}
    with Engine(grocery_believing(tmp_path, beliefs), detector="svm") as engine:
        detections = seen_at_the_display(engine, "coffee_can_1")
        cans = [d.id for d in detections.values() if d.cls == "CoffeeCan"]
        assert cans == ["coffee_can_2"]


def test_the_shelf_side_panels_are_not_reported_as_items():
    # the front edges of display_1's side panels (y = +-0.49) were classified MilkCarton at
    # 0.94-0.97 from here; the milk carton is in the storage, and nothing else is unknown
    with Engine("grocery", detector="svm") as engine:
        for item in ("soup_can_1", "cookie_box_1"):       # the display's left end, two levels
            world = engine.world
            target = world.ground_truth_pose(item).position
            world.robot.set_base_pose(0.9, target[1] + CAMERA_Y_OFFSET, math.pi)
            for look_z in (0.45, 0.8):
                detections = engine.perception.perceive((0.0, target[1], look_z))
                assert detections
                assert all(d.cls not in ("MilkCarton", "unknown") for d in detections), detections


def test_a_segment_where_an_item_of_another_class_was_seen_takes_no_unseen_name():
    # the display's soup cans, unseen, could be any SoupCan segment on it, but not one standing
    # where the KB has seen coffee_can_1: that is the coffee can taken for a SoupCan
    with Engine("grocery", detector="svm") as engine:
        seen = seen_at_the_display(engine, "coffee_can_1")["coffee_can_1"]
        engine.kb.perceive("coffee_can_1", "CoffeeCan", seen.pose)           # what FindObj tells
        where = seen.pose.position
        beside = (where[0], where[1] + 0.3, where[2])
        # the naming step alone (the classifier's answer given): same spot -> unknown; elsewhere -> named
        assert engine.perception.svm._instances([("SoupCan", where)]) == [None]
        assert engine.perception.svm._instances([("SoupCan", beside)]) == ["soup_can_1"]
