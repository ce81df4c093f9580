"""Looking behind what may hide an item: the item on the line of sight is moved first, and the
number of removals is the caller's (real KB, real planners)."""

from __future__ import annotations

from planners.reactions.reactor import Reactor
from planners.reactions.table import load_recovery
from planners.state import symbolic_state
from planners.task import load_domain

from .conftest import SIZES, Spot, make_kb, world_pose

#: straight ahead of the display's middle two snack cans, one behind the other; a broad box aside
SEEN = {"snack_can_1": Spot("display_1", 0, 0.0, x=0.1), "snack_can_2": Spot("display_1", 0, 0.0, x=-0.02),
        "cookie_box_1": Spot("display_1", 0, 0.35, x=0.1)}


def _kb():
    kb = make_kb({"coffee_can_1": "display_1", **{item: "display_1" for item in SEEN}})
    for item, spot in SEEN.items():
        size = SIZES["SnackCan" if item.startswith("snack") else "CookieBox"]
        kb.perceive(item, None, world_pose(spot, size), size, time=1.0)
    for place in ("display_1", "storage_1"):  # looked for where it is likely: not seen
        kb.tell("not_found", "coffee_can_1", place)
    Reactor(kb, load_recovery(load_domain("fulfillment")))  # declares what the Task Manager tells
    return kb


def test_the_plans_first_relocation_is_the_item_on_the_line_of_sight(planner):
    state = symbolic_state(_kb())
    assert ("candidate", "coffee_can_1", "display_1") in state.facts
    assert ("next_in_way", "snack_can_1", "coffee_can_1") in state.facts
    plan = planner.plan(state, "(on coffee_can_1 counter_1)")
    actions = [str(a) for a in plan.actions]
    first = next(a for a in plan.actions if a.name == "ReleaseAside")
    assert first.args[1] == "snack_can_1", actions
    assert actions.index(str(first)) < actions.index("FindObj(robot_1, coffee_can_1, display_1)")


def test_the_removal_limit_is_the_callers():
    kb = _kb()
    kb.tell("moved_for", "snack_can_1", "coffee_can_1")
    state = symbolic_state(kb, max_uncover=2)
    assert ("next_in_way", "snack_can_2", "coffee_can_1") in state.facts  # the next one along the line
    kb.tell("moved_for", "snack_can_2", "coffee_can_1")
    assert ("candidate", "coffee_can_1", "display_1") not in symbolic_state(kb, max_uncover=2).facts  # limit reached
    state = symbolic_state(kb, max_uncover=3)
    assert ("next_in_way", "cookie_box_1", "coffee_can_1") in state.facts
