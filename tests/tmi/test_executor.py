"""The TMI executor on the real simulator, motion planner and KB: each cause from a
purpose-built scene, and a whole fetch (find, pick, carry, release) on grocery.yaml."""

from __future__ import annotations

import copy

import pytest

from planners.actions import Action, Cause
from sim import FaultConfig
from tmi.params import TmiParams

SHELF = {"id": "shelf_1", "cls": "Shelf", "pose": {"x": 0.0, "y": 0.0, "yaw": 0.0}, "size": [0.4, 0.8, 1.25],
         "levels": [0.3, 0.8], "board": 0.02}
CAN = {"cls": "SodaCan", "shape": "cylinder", "size": [0.066, 0.066, 0.12], "mass": 0.3}
BOX = {"cls": "CookieBox", "shape": "box", "size": [0.12, 0.06, 0.18], "mass": 0.2}


def scene(items, base=(1.0, 0.0, 3.14159265)):
    """One shelf facing +x, the robot in front of it, the given items on level 1."""
    return {"name": "tmi_test", "robot": {"model": "mobile_panda", "id": "robot_1",
                                          "base": {"x": base[0], "y": base[1], "yaw": base[2]}},
            "furniture": [copy.deepcopy(SHELF)], "items": items}


def item(item_id, spec, x, y, yaw=0.0, level=1):
    return {"id": item_id, **copy.deepcopy(spec), "placement": {"on": "shelf_1", "level": level,
                                                                  "offset": [x, y], "yaw": yaw}}


def act(name, *args):
    return Action(name, ("robot_1",) + args)


def assert_reported(outcome):
    """Every outcome carries the motions planned, the tries and the seconds per phase."""
    assert set(outcome.timings) >= {"tmi", "motion", "execution", "perception"}
    assert all({"kind", "status", "time_s", "checks"} <= set(m) for m in outcome.motions)


def test_item_behind_another_is_blocked_by_the_front_item(rig_factory):
    rig = rig_factory(scene([item("soda_can_1", CAN, 0.10, 0.0), item("soda_can_2", CAN, -0.05, 0.0)]))
    for name in ("soda_can_1", "soda_can_2"):
        rig.tell_true_pose(name)
    assert rig.tmi.execute(act("MoveBase", "robot_1_start", "soda_can_2")).success
    outcome = rig.tmi.execute(act("PickObject", "soda_can_2", "shelf_1"))
    assert not outcome.success and outcome.cause is Cause.BLOCKED_BY, outcome.message
    assert outcome.objects[0] == "soda_can_1"
    assert outcome.tries == 11 and len(outcome.motions) >= 11
    assert_reported(outcome)


def test_base_too_far_is_out_of_reach(rig_factory):
    rig = rig_factory(scene([item("soda_can_1", CAN, 0.10, 0.0)], base=(1.6, 0.0, 3.14159265)))
    rig.tell_true_pose("soda_can_1")
    outcome = rig.tmi.execute(act("PickObject", "soda_can_1", "shelf_1"))
    assert not outcome.success and outcome.cause is Cause.OUT_OF_REACH, outcome.message
    assert "beyond its reach" in outcome.message
    assert_reported(outcome)
    # the planner's remedy works: move closer, then the pick is planned
    assert rig.tmi.execute(act("MoveBase", "robot_1_start", "soda_can_1")).success
    planned, motions = rig.tmi.plan_pick("soda_can_1", "shelf_1")
    assert planned.success, planned.message


def test_oversized_box_has_no_grasp(rig_factory):
    big = {"cls": "CerealBox", "shape": "box", "size": [0.15, 0.15, 0.2], "mass": 0.5}
    rig = rig_factory(scene([item("cereal_box_1", big, 0.05, 0.0)], base=(0.75, 0.0, 3.14159265)))
    rig.tell_true_pose("cereal_box_1")
    outcome = rig.tmi.execute(act("PickObject", "cereal_box_1", "shelf_1"))
    assert not outcome.success and outcome.cause is Cause.NO_GRASP
    assert "cereal_box_1" in outcome.message and "does not fit" in outcome.message
    assert outcome.motions == []  # nothing was planned for an object no grasp fits


def test_hidden_item_is_not_found_and_its_belief_is_dropped(rig_factory):
    wall = {"cls": "CerealBox", "shape": "box", "size": [0.05, 0.3, 0.3], "mass": 0.5}
    rig = rig_factory(scene([item("cereal_box_1", wall, 0.12, 0.0), item("soda_can_1", CAN, -0.1, 0.0)]))
    assert rig.tmi.execute(act("MoveBase", "robot_1_start", "shelf_1")).success
    outcome = rig.tmi.execute(act("FindObj", "soda_can_1", "shelf_1"))
    assert not outcome.success and outcome.cause is Cause.NOT_FOUND
    assert outcome.tries >= 2  # looked again from another base pose
    assert outcome.timings["perception"] > 0
    assert rig.kb.pose_of("soda_can_1") is None
    assert rig.kb.pose_of("cereal_box_1") is not None  # what it did see went into the KB


def test_pick_without_a_belief_asks_for_findobj(rig_factory):
    rig = rig_factory(scene([item("soda_can_1", CAN, 0.10, 0.0)]))
    outcome = rig.tmi.execute(act("PickObject", "soda_can_1", "shelf_1"))
    assert outcome.cause is Cause.NOT_FOUND and "FindObj" in outcome.message


def test_slipping_grasp_is_detected_as_grasp_lost(rig_factory):
    rig = rig_factory(scene([item("cookie_box_1", BOX, 0.10, 0.0)]), faults=FaultConfig(grasp_slip_probability=1.0))
    rig.tell_true_pose("cookie_box_1")
    assert rig.tmi.execute(act("MoveBase", "robot_1_start", "cookie_box_1")).success
    outcome = rig.tmi.execute(act("PickObject", "cookie_box_1", "shelf_1"))
    assert not outcome.success and outcome.cause is Cause.GRASP_LOST, outcome.message
    assert rig.tmi.held is None and rig.kb.pose_of("cookie_box_1") is None


def test_a_slip_while_lifting_leaves_the_item_on_its_shelf_and_a_retry_picks_it(rig_factory):
    # faults seed 8: the first grasp slips (p = 0.5), the second holds
    rig = rig_factory(scene([item("soda_can_1", CAN, 0.10, 0.0)]),
                      faults=FaultConfig(grasp_slip_probability=0.5, seed=8))
    assert rig.tmi.execute(act("FindObj", "soda_can_1", "shelf_1")).success
    assert rig.tmi.execute(act("MoveBase", "robot_1_start", "soda_can_1")).success
    lost = rig.tmi.execute(act("PickObject", "soda_can_1", "shelf_1"))
    assert lost.cause is Cause.GRASP_LOST and "lift" in lost.message, lost.message
    assert rig.tmi.held is None and rig.world.held_object() is None
    assert rig.kb.ask("grasped_by", "soda_can_1", "H") == [] and rig.kb.pose_of("soda_can_1") is None
    assert not rig.kb.hand_state()["closed"]
    assert any(m["kind"] == "back_out" and m["status"] == "SOLVED" for m in lost.motions)
    truth = rig.world.ground_truth_pose("soda_can_1")
    assert truth.position[2] == pytest.approx(0.8 + 0.06, abs=0.01) and truth.matrix()[2, 2] > 0.95  # upright on level 1
    # the paper's retry (Figure 17b): perceive again, adjust the base, pick
    for action in (act("FindObj", "soda_can_1", "shelf_1"), act("MoveBase", "soda_can_1", "soda_can_1"),
                   act("PickObject", "soda_can_1", "shelf_1")):
        outcome = rig.tmi.execute(action)
        assert outcome.success, f"{action}: {outcome.cause} {outcome.message}"
    assert rig.kb.ask("grasped_by", "soda_can_1", "H") == [{"H": "hand_1"}]
    assert rig.world.held_object() == "soda_can_1"


def test_an_item_lost_before_the_release_is_no_longer_believed_held(rig_factory):
    rig = rig_factory(scene([item("soda_can_1", CAN, 0.10, 0.0)]))
    rig.tell_true_pose("soda_can_1")
    assert rig.tmi.execute(act("MoveBase", "robot_1_start", "soda_can_1")).success
    assert rig.tmi.execute(act("PickObject", "soda_can_1", "shelf_1")).success
    assert rig.kb.ask("grasped_by", "soda_can_1", "H") == [{"H": "hand_1"}]
    rig.world.open_gripper()  # the can slips out of the hand in transport
    outcome = rig.tmi.execute(act("ReleaseObject", "soda_can_1", "shelf_1"))
    assert outcome.cause is Cause.GRASP_LOST, outcome.message
    assert rig.kb.ask("grasped_by", "soda_can_1", "H") == [] and rig.kb.hand_state()["holding"] is None
    assert rig.kb.pose_of("soda_can_1") is None and not rig.kb.hand_state()["closed"]
    # the TMI and the KB agree that the hand is empty: a second release says so again
    again = rig.tmi.execute(act("ReleaseObject", "soda_can_1", "shelf_1"))
    assert again.cause is Cause.GRASP_LOST and rig.kb.ask("grasped_by", "soda_can_1", "H") == []


def test_fetch_on_grocery_finds_picks_carries_and_releases(rig_factory):
    rig = rig_factory("grocery")
    plan = [
        act("MoveBase", "robot_1_start", "display_1"),
        act("FindObj", "cookie_box_1", "display_1"),
        act("MoveBase", "display_1", "cookie_box_1"),
        act("PickObject", "cookie_box_1", "display_1"),
        act("MoveBase", "cookie_box_1", "counter_1"),
        act("ReleaseObject", "cookie_box_1", "counter_1"),
    ]
    outcomes = []
    for action in plan:
        outcome = rig.tmi.execute(action)
        outcomes.append(outcome)
        assert outcome.success, f"{action}: {outcome.cause} {outcome.message}"
        assert_reported(outcome)
        if action.name == "PickObject":
            assert rig.kb.ask("grasped_by", "cookie_box_1", "H") == [{"H": "hand_1"}]
            assert rig.world.held_object() == "cookie_box_1"
            kinds = [m["kind"] for m in outcome.motions if m["status"] == "SOLVED"]
            assert kinds[-5:] == ["reach_pregrasp", "approach_grasp", "lift", "postgrasp", "return_ready"]
    assert {"F": "counter_1"} in rig.kb.ask("on_physical", "cookie_box_1", "F")
    assert rig.kb.ask("grasped_by", "cookie_box_1", "H") == []
    truth = rig.world.ground_truth_pose("cookie_box_1")
    assert truth.position[2] == pytest.approx(0.75 + 0.09, abs=0.02)  # standing upright on the counter
    assert outcomes[1].timings["perception"] > 0 and outcomes[3].timings["motion"] > 0


def test_relocating_an_occluder_clears_the_way(rig_factory):
    rig = rig_factory(scene([item("cookie_box_1", BOX, 0.12, 0.0), item("cookie_box_2", BOX, -0.06, 0.0)]))
    for name in ("cookie_box_1", "cookie_box_2"):
        rig.tell_true_pose(name)
    assert {"X": "cookie_box_1"} in rig.kb.ask("occludes", "X", "cookie_box_2")
    assert rig.tmi.execute(act("MoveBase", "robot_1_start", "cookie_box_1")).success
    picked = rig.tmi.execute(act("PickObject", "cookie_box_1", "shelf_1"))
    assert picked.success, picked.message
    aside = rig.tmi.execute(act("ReleaseAside", "cookie_box_1", "shelf_1", "cookie_box_2", "cookie_box_2"))
    assert aside.success, aside.message
    assert rig.kb.ask("occludes", "X", "cookie_box_2") == []
    assert rig.tmi.execute(act("MoveBase", "cookie_box_1", "cookie_box_2")).success
    planned, _ = rig.tmi.plan_pick("cookie_box_2", "shelf_1")
    assert planned.success, planned.message


def _grocery_without(rig_factory, *removed):
    """grocery.yaml with some items taken away (the front row already cleared)."""
    from sim import load_scene

    base = load_scene("grocery")
    rig = rig_factory(base.model_copy(update={"items": [i for i in base.items if i.id not in removed]}))
    for i in rig.scene.items:
        rig.tell_true_pose(i.id)
    return rig


def test_back_row_box_is_picked_once_the_front_slot_is_clear(rig_factory):
    # tea_box_1 (7 cm tall) stands behind coffee_can_1: a level wrist would rest on the board
    rig = _grocery_without(rig_factory, "coffee_can_1")
    assert rig.tmi.execute(act("MoveBase", "robot_1_start", "tea_box_1")).success
    outcome = rig.tmi.execute(act("PickObject", "tea_box_1", "display_1"))
    assert outcome.success, f"{outcome.cause} {outcome.message}"
    assert rig.world.held_object() == "tea_box_1"
    assert rig.kb.ask("grasped_by", "tea_box_1", "H") == [{"H": "hand_1"}]


def test_storage_back_row_can_is_picked_and_restocked_on_the_display(rig_factory):
    rig = _grocery_without(rig_factory, "soda_can_1")
    assert rig.tmi.execute(act("MoveBase", "robot_1_start", "soda_can_2")).success
    outcome = rig.tmi.execute(act("PickObject", "soda_can_2", "storage_1"))
    assert outcome.success, f"{outcome.cause} {outcome.message}"
    assert rig.tmi.execute(act("MoveBase", "soda_can_2", "display_1")).success
    released = rig.tmi.execute(act("ReleaseObject", "soda_can_2", "display_1"))
    assert released.success, f"{released.cause} {released.message}"
    assert {"F": "display_1"} in rig.kb.ask("on_physical", "soda_can_2", "F")


def test_low_front_row_storage_pick(rig_factory):
    # milk_carton_1 stands on storage level 0 (z 0.45), the lowest board
    rig = _grocery_without(rig_factory)
    assert rig.tmi.execute(act("MoveBase", "robot_1_start", "milk_carton_1")).success
    outcome = rig.tmi.execute(act("PickObject", "milk_carton_1", "storage_1"))
    assert outcome.success, f"{outcome.cause} {outcome.message}"
    assert rig.world.held_object() == "milk_carton_1"


def test_furniture_only_ik_collisions_are_out_of_reach_and_cheap(rig_factory):
    # a back-row can on the lowest board: every arm configuration meets the board above
    budget = 40000
    rig = rig_factory(scene([item("soda_can_2", CAN, -0.09, 0.0, level=0)]),
                      params=TmiParams(max_checks_per_action=budget))
    rig.tell_true_pose("soda_can_2")
    assert rig.tmi.execute(act("MoveBase", "robot_1_start", "soda_can_2")).success
    outcome = rig.tmi.execute(act("PickObject", "soda_can_2", "shelf_1"))
    assert not outcome.success
    assert outcome.cause in (Cause.OUT_OF_REACH, Cause.MOTION_FAILED)
    assert outcome.objects == ()  # no item to relocate: the shelf is in the way
    # the action's work budget bounds it: at most one query's worth beyond it
    assert outcome.checks <= budget + rig.tmi.params.max_checks_per_query, outcome.checks


def test_an_obstacle_of_no_known_class_in_view_is_left_out_of_the_kb(rig_factory):
    # a box of no ontology class appears on the display next to the front row: the look
    # that sees it must not fail, and the KB gets no individual for it
    obstacle = {"at_action": 0, "size": [0.08, 0.08, 0.12], "pose": {"x": 0.12, "y": 0.42, "z": 0.86}}
    rig = rig_factory("grocery", faults=FaultConfig(extra_obstacle=obstacle))
    name = rig.world.trigger_extra_obstacle()
    assert rig.tmi.execute(act("MoveBase", "counter_1", "display_1")).success
    found = rig.tmi.execute(act("FindObj", "coffee_can_1", "display_1"))
    assert found.success, found.message
    assert name not in rig.kb.individuals("SpatialThing")
    assert any(d.id == name for d in rig.perception.perceive((0.12, 0.42, 0.86)))  # it was in view
