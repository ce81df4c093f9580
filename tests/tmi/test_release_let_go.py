"""Letting go cleanly (issue 25): a released item still pressed on the open hand is sensed at
once (the simulator's contacts) and the hand backs off it before the retreat, so the retreat
next to a counter's front edge does not move it. Real simulator, motion planner and KB."""

from __future__ import annotations

import copy

import numpy as np
import pytest

from sim import FaultConfig
from tests.tmi.recovery_world import act, kinds, scene, status_of
from tests.tmi.test_release_recovery import COUNTER
from tmi import poses as ps
from tmi.actions.let_go import away_from
from tmi.params import TmiParams, TmiParamsError

#: a coffee can: 0.075 m across in the 0.08 m opening
COFFEE = {"id": "soda_can_1", "cls": "CoffeeCan", "shape": "cylinder", "size": [0.075, 0.075, 0.13], "mass": 0.4,
          "placement": {"on": "shelf_1", "level": 1, "offset": [0.10, 0.0]}}


def test_away_from_weighs_the_contacts_normals_by_their_force():
    # pressed on the right finger (normal along -y toward the robot's finger) and lightly on the palm
    direction = away_from([("finger", (0.0, -1.0, 0.0), 8.0), ("palm", (-1.0, 0.0, 0.0), 2.0)])
    assert direction == pytest.approx(np.array([-2.0, -8.0, 0.0]) / np.hypot(2.0, 8.0))
    # a touch without force still counts a little; opposite pushes of equal force cancel out
    assert away_from([("palm", (0.0, 0.0, 1.0), 0.0)]) == pytest.approx([0.0, 0.0, 1.0])
    assert away_from([("a", (0.0, 1.0, 0.0), 3.0), ("b", (0.0, -1.0, 0.0), 3.0)]) is None
    with pytest.raises(TmiParamsError, match="release_free_steps"):
        TmiParams(release_free_steps=0)


def test_a_can_pressed_on_the_palm_after_opening_is_backed_off_before_the_retreat(rig_factory):
    # the hand tilted 30 degrees down (as under a low board): its palm leans on the can's top
    # edge, which is left askew in the hand, and after opening still presses on the palm.
    # Retreating at once dragged it 7 mm along the counter; backed off first, the retreat
    # leaves it where it stands
    spec = scene([copy.deepcopy(COFFEE)])
    spec["furniture"].append(copy.deepcopy(COUNTER))
    rig = rig_factory(spec, params=TmiParams(pick_pitches_deg=(30.0,)))
    rig.tell_true_pose("soda_can_1")
    for action in (act("MoveBase", "robot_1_start", "soda_can_1"), act("PickObject", "soda_can_1", "shelf_1"),
                   act("MoveBase", "soda_can_1", "counter_1")):
        outcome = rig.tmi.execute(action)
        assert outcome.success, f"{action}: {outcome.cause} {outcome.message}"
    world, force = rig.world, rig.tmi.ctx.params.release_free_force_n
    seen = {}
    opens, follows = world.open_gripper, world.follow_arm_path

    def open_and_note(**options):
        result = opens(**options)
        seen["pressed"] = [c for c in world.hand_contacts("soda_can_1") if c[2] >= force]
        return result

    def follow_and_note(path, **options):
        if options.get("phase") == "retreat":
            seen["at_retreat"] = np.asarray(world.ground_truth_pose("soda_can_1").position)
            seen["pressed_at_retreat"] = [c for c in world.hand_contacts("soda_can_1") if c[2] >= force]
        return follows(path, **options)

    world.open_gripper, world.follow_arm_path = open_and_note, follow_and_note
    outcome = rig.tmi.execute(act("ReleaseObject", "soda_can_1", "counter_1"))
    assert outcome.success, f"{outcome.cause} {outcome.message}"
    assert seen["pressed"], "the scene no longer leaves the can pressed on the hand after opening"
    freed = status_of(outcome, "release_free")
    assert freed and set(freed) == {"SOLVED"}                    # sensed at once and backed off
    assert seen["pressed_at_retreat"] == []                      # nothing presses when the retreat starts
    truth = np.asarray(world.ground_truth_pose("soda_can_1").position)
    assert 100.0 * np.linalg.norm(truth[:2] - seen["at_retreat"][:2]) < 0.3   # the retreat did not move it
    furniture = ps.furniture_of(rig.kb, "counter_1")
    assert furniture.front_x - ps.local_xy(furniture, truth)[0] < 0.08       # it stands next to the front edge
    assert truth[2] == pytest.approx(0.75 + 0.065, abs=0.005)               # upright on the counter
    assert world.ground_truth_pose("soda_can_1").matrix()[2, 2] > 0.99
    assert world.hand_contacts("soda_can_1") == ()


def test_a_way_out_stopped_on_the_released_item_backs_off_and_goes_on(rig_factory):
    # the released can touched 3 waypoints into the retreat (a safety stop on contact, as a
    # settling item leaning on a finger causes): the hand backs off, plans the way out again
    # and leaves; before, a touch of the released item never stopped the way out
    stop = {"phase": "retreat", "after_waypoints": 3, "contact": "soda_can_1"}
    spec = scene([copy.deepcopy(COFFEE)])
    spec["furniture"].append(copy.deepcopy(COUNTER))
    rig = rig_factory(spec, faults=FaultConfig(contact_stop=stop))
    rig.tell_true_pose("soda_can_1")
    for action in (act("MoveBase", "robot_1_start", "soda_can_1"), act("PickObject", "soda_can_1", "shelf_1"),
                   act("MoveBase", "soda_can_1", "counter_1")):
        outcome = rig.tmi.execute(action)
        assert outcome.success, f"{action}: {outcome.cause} {outcome.message}"
    outcome = rig.tmi.execute(act("ReleaseObject", "soda_can_1", "counter_1"))
    assert outcome.success, f"{outcome.cause} {outcome.message}"
    names = kinds(outcome)
    assert "retreat_touched" in names                                  # the stop was seen as a touch of it
    after = names[names.index("retreat_touched"):]
    assert "retreat_replanned" in after                                # and the way out planned again
    assert max(abs(rig.robot.arm_configuration() - rig.robot.ready_configuration)) < 0.05
    assert rig.world.hand_contacts("soda_can_1") == ()
    assert rig.kb.ask("on_physical", "soda_can_1", "counter_1") == [{}]
