"""Set-aside places (issue 26): an item moved only because it may hide the target is set aside
where it does not fill the delivery target: a basket beside the table that the goal delivers
nothing into, else a free spot of the table itself, off the line of sight through the spot it
came from (the delivery basket only when the table is full). Real simulator, perception, KB, planners on ``tabletop_clutter.yaml``."""

from __future__ import annotations

import numpy as np
import pytest

from core.geometry import Pose
from knowplan.engine import Engine
from planners.actions import Action
from planners.state import free_capacity, symbolic_state
from tmi import poses as ps

TARGET, HIDER = "coffee_can_1", "cereal_box_1"
FILLER = (0.1, 0.1, 0.12)  # what stands in the basket already (known only to the KB)


@pytest.fixture(scope="module")
def tabletop():
    engine = Engine("tabletop_clutter")
    look = engine.tmi.execute(Action("FindObj", ("robot_1", TARGET, "table_1")))
    assert not look.success and look.cause.name == "NOT_FOUND"  # the box in front hides it
    engine.manager.reactor.failed(look, TARGET)  # told not_found, as the Task Manager does
    yield engine
    engine.close()


def _fill_basket(kb, leave: int) -> list[str]:
    """Believed items in the basket until ``leave`` free places are left; returns their ids."""
    fillers: list[str] = []
    while free_capacity(kb, "basket_1") > leave:
        [slot] = kb.ask("empty_slot", "basket_1", list(FILLER), "P")[:1]
        x, y, z = slot["P"]
        fillers.append(f"filler_box_{len(fillers)}")
        kb.perceive(fillers[-1], "TeaBox", Pose.from_xyz_yaw(x, y, z + FILLER[2] / 2, 0.0), FILLER,
                    time=1e6 + len(fillers))
    return fillers


def _aside(state) -> set[str]:
    """Where the items in the way on the table may be set aside."""
    return {f[2] for f in state.facts if f[0] == "clear_into" and f[1] == "table_1"}


def test_the_basket_takes_what_is_in_the_way_only_when_the_goal_delivers_nothing_into_it(tabletop):
    kb = tabletop.kb
    assert free_capacity(kb, "basket_1") > 1
    assert _aside(symbolic_state(kb, "robot_1", mobile=False, reserved={})) == {"basket_1"}
    # the delivery target: the table's free spots take what is in the way, though the basket has room
    assert _aside(symbolic_state(kb, "robot_1", mobile=False, reserved={"basket_1": 1})) == {"table_1"}


def test_a_tabletop_with_a_full_basket_sets_an_occluder_aside_on_the_table(tabletop):
    kb = tabletop.kb
    fillers = _fill_basket(kb, leave=1)  # one place left: the can's
    state = symbolic_state(kb, "robot_1", mobile=False, reserved={"basket_1": 1})
    assert _aside(state) == {"table_1"}
    plan = tabletop.manager.planner.plan(state, f"(on {TARGET} basket_1)")
    actions = [str(a) for a in plan.actions]
    aside = next(a for a in plan.actions if a.name == "ReleaseAside")
    assert aside.args[1:4] == (HIDER, "table_1", "table_1"), actions
    assert actions[-1] == f"ReleaseObject(robot_1, {TARGET}, basket_1)", actions
    # carried out by the Task Manager: the box is set down on the table, off the line of
    # sight through its old spot, the can shows and goes into the basket. The fillers were
    # only believed (the real basket is empty): forgotten, so that the can is let go just above
    # the real floor, not dropped from above believed boxes that are not there
    for filler in fillers:
        kb.remove_item(filler)
    assert _aside(symbolic_state(kb, "robot_1", mobile=False, reserved={"basket_1": 1})) == {"table_1"}
    before = np.asarray(tabletop.world.ground_truth_pose(HIDER).position)
    tabletop.post_goal(f"(on {TARGET} basket_1)")
    report = tabletop.run(until_idle=False)
    done = [a.action for a in report.actions]
    assert report.success, report.summary_text()
    assert any(a.startswith(f"ReleaseAside(robot_1, {HIDER}, table_1, table_1") for a in done), done
    assert kb.ask("on_physical", TARGET, "basket_1") == [{}]
    table = ps.furniture_of(kb, "table_1")
    after = np.asarray(tabletop.world.ground_truth_pose(HIDER).position)
    assert after[2] == pytest.approx(before[2], abs=0.01)  # upright on the table top
    assert abs(ps.local_xy(table, after)[0]) < 0.25 and abs(ps.local_xy(table, after)[1]) < 0.45
    assert abs(ps.local_xy(table, after)[1] - ps.local_xy(table, before)[1]) > 0.1
