"""An item blamed on the one behind it, which it stands in front of: each must be moved
before the other, no plan exists, and the give-up reason says so (fulfillment seed 1411:
cereal_box_1, knocked back by a slip, blamed on cereal_box_2 behind it). Real KB, real
planners, scripted executor."""

from __future__ import annotations

from planners.actions import Cause
from planners.manager import GoalStatus, TaskManager

from .conftest import Spot, make_kb
from .test_search import HidingExecutor

#: the can stands in front of the box (front is +x): the line of sight makes the can occlude it
TRUTH = {"coffee_can_1": Spot("display_1", 1, 0.0, x=0.08), "cookie_box_2": Spot("display_1", 1, 0.0, x=-0.1)}


def test_items_in_each_others_way_give_up_saying_so(planner):
    kb = make_kb({item: "display_1" for item in TRUTH})
    blocked = (Cause.BLOCKED_BY, ("cookie_box_2",))
    executor = HidingExecutor(kb, dict(TRUTH), fail={("PickObject", "coffee_can_1"): [blocked] * 3})
    manager = TaskManager(kb, executor, planner=planner)
    manager.post_goal("(on coffee_can_1 counter_1)")
    [report] = manager.run(until_idle=False)
    assert report.status in (GoalStatus.FAILED, GoalStatus.GAVE_UP)
    assert "coffee_can_1 and cookie_box_2 are each in the other's way" in report.reason, report.reason
