"""Where the item sits in the hand (``tmi.actions.in_hand``): the hand's way in pushed the box
of generated store 14000 (coffee_can_2, 0.136 x 0.062 x 0.144 m, on gondola_a) 14 mm ahead
along the approach; believed where the grasp was planned, it was set down 14.7 mm from its
slot on sales_desk_4. The palm's and the pads' contacts after closing put the belief within
a few millimetres of the truth, and the box ends within 5 mm of its slot. Real simulator,
perception, KB."""

from __future__ import annotations

import numpy as np
import pytest

from evaluation import displacement
from knowplan.engine import Engine
from planners.actions import Action
from sim.generate import generate_store
from tmi.actions.in_hand import half_extent_along


def test_a_face_touched_a_little_askew_counts_half_the_size_across_it():
    box = (0.11, 0.061, 0.178)
    assert half_extent_along(box, "box", (-0.993, 0.0, 0.122)) == pytest.approx(0.055)   # not the corner's 0.066
    assert half_extent_along(box, "box", (0.0, 1.0, 0.0)) == pytest.approx(0.0305)
    edge = np.array([1.0, 1.0, 0.0]) / np.sqrt(2.0)
    assert half_extent_along(box, "box", edge) == pytest.approx(0.5 * (0.11 + 0.061) / np.sqrt(2.0))
    can = (0.07, 0.07, 0.12)
    assert half_extent_along(can, "cylinder", (0.6, 0.8, 0.0)) == pytest.approx(0.035)    # the mantle: its radius
    assert half_extent_along(can, "cylinder", (0.0, 0.0, -1.0)) == pytest.approx(0.06)
    lying = (0.12, 0.07, 0.07)                                                             # its axis along x
    assert half_extent_along(lying, "cylinder", (0.0, 0.0, 1.0)) == pytest.approx(0.035)


def test_a_box_pushed_in_the_hand_is_believed_where_it_sits_and_set_down_on_its_slot():
    world = generate_store(14000)
    with Engine(world.scene, seed=world.seed) as engine:
        tmi, sim = engine.tmi, engine.world
        for action in (("MoveBase", ("robot_1", world.home, "gondola_a")),
                       ("FindObj", ("robot_1", "coffee_can_2", "gondola_a")),
                       ("MoveBase", ("robot_1", "gondola_a", "coffee_can_2")),
                       ("PickObject", ("robot_1", "coffee_can_2", "gondola_a"))):
            outcome = tmi.execute(Action(*action))
            assert outcome.success, (action, outcome.message)
        held = tmi.memory.held
        truth = sim.robot.ee_pose().inverse().compose(sim.ground_truth_pose("coffee_can_2"))
        error = np.linalg.norm(np.asarray(held.ee_from_item.position) - np.asarray(truth.position))
        assert error < 0.004, (held.ee_from_item.position, truth.position)   # planned relation: 14 mm off
        for action in (("MoveBase", ("robot_1", "coffee_can_2", world.home)),
                       ("ReleaseObject", ("robot_1", "coffee_can_2", world.home))):
            outcome = tmi.execute(Action(*action))
            assert outcome.success, (action, outcome.message)
        offset = displacement.goal_offset_mm(sim, engine.kb, "coffee_can_2")
    assert offset is not None and offset < 5.0, offset                        # before: 14.7 mm
