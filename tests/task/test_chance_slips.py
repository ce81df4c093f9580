"""An item lost from the hand (GRASP_LOST) is chance, not a wrong plan: its replan is not
counted against the replan limit, up to half the replan limit per goal, so the failures that do ask for another plan
keep their budget (fulfillment seed 1130: slips of two blockers and of the ordered can left
no replan for a release that missed its slot). Real KB, real planners, scripted executor."""

from __future__ import annotations

from planners.actions import Cause
from planners.manager import GoalStatus, TaskManager

from .conftest import Spot, make_kb
from .test_search import HidingExecutor

TRUTH = {"coffee_can_1": Spot("display_1", 1, 0.0, x=-0.1), "cookie_box_2": Spot("display_1", 1, 0.12, x=-0.1)}
SLIP = (Cause.GRASP_LOST, ("coffee_can_1",))


def _run(fail: dict, max_replans: int):
    kb = make_kb({item: "display_1" for item in TRUTH})
    manager = TaskManager(kb, HidingExecutor(kb, dict(TRUTH), fail=fail), max_replans=max_replans)
    manager.post_goal("(on coffee_can_1 counter_1)")
    [report] = manager.run(until_idle=False)
    return kb, report


def test_a_slip_leaves_the_replan_budget_to_the_failures_that_need_a_plan():
    blocked = (Cause.BLOCKED_BY, ("cookie_box_2",))
    kb, report = _run({("PickObject", "coffee_can_1"): [SLIP, SLIP, blocked]}, max_replans=2)
    actions = [str(a) for a in report.actions]
    assert report.status is GoalStatus.ACHIEVED, (report.reason, actions)
    assert report.replans == 3  # every failure replans; the first slip is not counted against the limit
    assert kb.ask("on_physical", "coffee_can_1", "counter_1") == [{}]


def test_slips_beyond_half_the_replan_limit_count():
    kb, report = _run({("PickObject", "coffee_can_1"): [SLIP] * 4}, max_replans=2)
    assert report.status is GoalStatus.FAILED
    assert report.reason.startswith("gave up after 2 replans; last failure PickObject(robot_1, coffee_can_1, display_1)")
    picks = [o for o in report.outcomes if o.action.name == "PickObject"]
    assert [o.cause for o in picks] == [Cause.GRASP_LOST] * 4  # one free slip, then three counted
