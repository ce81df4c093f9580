"""The fixed-base platform (paper Figure 12b / 19b) on ``tabletop_clutter.yaml``: the arm
on its post, the target hidden behind the clutter, drops into the basket, the full run (what
was in the way set aside on the table: the basket is the delivery target)."""

from __future__ import annotations

import numpy as np
import pytest

from knowplan.engine import Engine
from knowplan.scenarios import run_demo
from planners.actions import Action


@pytest.fixture
def tabletop():
    engine = Engine("tabletop_clutter")
    yield engine
    engine.close()


def test_the_fixed_arm_stands_on_its_post_at_table_height(tabletop):
    robot = tabletop.world.robot
    link0 = robot.link_pose(robot.link_index("panda_link0")).position
    assert link0 == pytest.approx((0.0, 0.0, 0.72), abs=1e-3)          # on top of the 0.72 m post
    assert robot.base_pose().position == pytest.approx((0.0, 0.0, 0.0), abs=1e-6)
    robot.set_base_pose(0.0, 0.0, 0.0)                                     # teleporting keeps it there
    assert robot.link_pose(robot.link_index("panda_link0")).position[2] == pytest.approx(0.72, abs=1e-3)
    assert not robot.mobile


def test_the_target_in_the_back_is_hidden_and_the_kb_names_the_box_in_front(tabletop):
    outcome = tabletop.tmi.execute(Action("FindObj", ("robot_1", "coffee_can_1", "table_1")))
    assert not outcome.success and outcome.cause.name == "NOT_FOUND"
    located = {a["X"] for a in tabletop.kb.ask("located", "X")}
    assert "coffee_can_1" not in located
    assert located == {i.id for i in tabletop.scene.items} - {"coffee_can_1"}   # every other item is seen
    hiders = [a["X"] for a in tabletop.kb.ask("may_hide", "X", "coffee_can_1")]
    assert hiders[0] == "cereal_box_1"


def test_release_aside_drops_the_occluder_into_the_basket(tabletop):
    tmi, kb = tabletop.tmi, tabletop.kb
    tmi.execute(Action("FindObj", ("robot_1", "coffee_can_1", "table_1")))
    assert tmi.execute(Action("PickObject", ("robot_1", "cereal_box_1", "table_1"))).success
    outcome = tmi.execute(Action("ReleaseAside", ("robot_1", "cereal_box_1", "table_1", "basket_1",
                                                  "coffee_can_1", "coffee_can_1")))
    assert outcome.success, outcome.message
    assert kb.ask("inside", "cereal_box_1", "basket_1") == [{}]
    assert kb.ask("on_physical", "cereal_box_1", "basket_1") == [{}]          # it landed upright
    truth = np.asarray(tabletop.world.ground_truth_pose("cereal_box_1").position)
    # in the basket's footprint (x -0.08 .. 0.28, y -0.58 .. -0.32), standing on its floor (0.50)
    assert -0.08 < truth[0] < 0.28 and -0.58 < truth[1] < -0.32
    assert truth[2] - 0.12 == pytest.approx(0.50, abs=0.01)
    # with the box gone the target shows
    assert tmi.execute(Action("FindObj", ("robot_1", "coffee_can_1", "table_1"))).success


def test_the_demo_clears_the_way_on_the_table_then_retrieves_the_target_into_the_basket(tabletop):
    report = run_demo(tabletop, printer=lambda line: None)
    assert report.success, report.summary_text()
    names = [(a.name, a.args) for a in report.actions]
    first_find = names[0]
    assert first_find[0] == "FindObj" and not report.actions[0].success            # hidden at first
    asides = [i for i, (name, args) in enumerate(names) if name == "ReleaseAside"]
    target_pick = next(i for i, (name, args) in enumerate(names) if name == "PickObject" and "coffee_can_1" in args)
    assert asides and asides[0] < target_pick
    # the basket is the delivery target: what was in the way is set aside on the table (issue 26)
    assert all(names[i][1][3] == "table_1" for i in asides), names
    assert names[-1][0] == "ReleaseObject" and list(names[-1][1][1:]) == ["coffee_can_1", "basket_1"]
    assert tabletop.kb.ask("on_physical", "coffee_can_1", "basket_1") == [{}]
    assert tabletop.kb.ask("on_physical", "cereal_box_1", "table_1") == [{}]
    assert tabletop.kb.ask("inside", "X", "basket_1") == [{"X": "coffee_can_1"}]
