"""The world of the TMI's recovery-path tests: one shelf, cans on its level 1, the robot
in front of it, and the assertions on the hand's state the tests share."""

from __future__ import annotations

import copy

import pytest

from planners.actions import Action
from sim import FaultConfig

SHELF = {"id": "shelf_1", "cls": "Shelf", "pose": {"x": 0.0, "y": 0.0, "yaw": 0.0}, "size": [0.4, 0.8, 1.25],
         "levels": [0.3, 0.8], "board": 0.02}
CAN = {"cls": "SodaCan", "shape": "cylinder", "size": [0.066, 0.066, 0.12], "mass": 0.3}
LEVEL_1_CAN_Z = 0.8 + 0.06   # a can standing on the shelf's level 1


def scene(items):
    """One shelf facing +x, the robot 1 m in front of it, the given items on level 1."""
    return {"name": "recovery_test", "robot": {"model": "mobile_panda", "id": "robot_1",
                                               "base": {"x": 1.0, "y": 0.0, "yaw": 3.14159265}},
            "furniture": [copy.deepcopy(SHELF)], "items": items}


def can(item_id, x, y):
    return {"id": item_id, **copy.deepcopy(CAN), "placement": {"on": "shelf_1", "level": 1, "offset": [x, y]}}


def act(name, *args):
    return Action(name, ("robot_1",) + args)


def kinds(outcome, start: str | None = None) -> list[str]:
    """The kinds of the outcome's motions, from the first ``start`` on."""
    names = [m["kind"] for m in outcome.motions]
    return names[names.index(start):] if start else names


def status_of(outcome, kind: str) -> list[str]:
    return [m["status"] for m in outcome.motions if m["kind"] == kind]


def picking_rig(rig_factory, *stops):
    """soda_can_1 in front, its neighbour soda_can_2 15 cm to its side; the base at the
    target; the KB knows both poses. ``stops``: the contact_stop entries."""
    rig = rig_factory(scene([can("soda_can_1", 0.10, 0.0), can("soda_can_2", 0.10, 0.15)]),
                      faults=FaultConfig(contact_stop=list(stops)))
    for name in ("soda_can_1", "soda_can_2"):
        rig.tell_true_pose(name)
    moved = rig.tmi.execute(act("MoveBase", "robot_1_start", "soda_can_1"))
    assert moved.success, moved.message
    return rig


def stop(phase, after=1, contact="soda_can_2", times=1):
    return {"phase": phase, "after_waypoints": after, "contact": contact, "times": times}


PLANNED_PICK = ["reach_pregrasp", "approach_grasp", "lift", "postgrasp", "return_ready"]


def assert_held(rig, item="soda_can_1"):
    """The KB, the simulator and a second look at the hand agree: ``item`` is held."""
    assert rig.kb.ask("grasped_by", item, "H") == [{"H": "hand_1"}]
    hand = rig.kb.hand_state()
    assert hand["holding"] == item and hand["closed"]
    assert rig.world.held_object() == item


def assert_let_go(rig, item="soda_can_1", *, seen_again: bool = False):
    """The hand is empty and open; the item's pose is not believed until perceived again
    (``seen_again``: the TMI has looked, the KB believes it where it truly stands)."""
    assert rig.kb.ask("grasped_by", item, "H") == []
    hand = rig.kb.hand_state()
    assert hand["holding"] is None and not hand["closed"]
    if seen_again:
        truth = rig.world.ground_truth_pose(item).position
        assert rig.kb.pose_of(item).position == pytest.approx(truth, abs=0.02)
    else:
        assert rig.kb.pose_of(item) is None
    assert rig.world.held_object() is None


# ----------------------------------------------------------------- (1) _free_and_carry
