"""A blocker whose own pick slipped (GRASP_LOST) was knocked: the facts told about it are
retracted (the belief lifecycle), so the next plan tries the blocked item again, which may
be blocked by it again. That second blame is not "the same failure under unchanged
conditions": the blocker was moved in between, so it gets one more try, as after a
set-aside, and the robot picks the blocker again instead of giving the goal up (fulfillment
seed 20: cookie_box_2 blocked by juice_bottle_1, whose pick slipped; given up). Real KB,
real planners, scripted executor."""

from __future__ import annotations

from planners.actions import Action, Cause, Outcome
from planners.manager import GoalStatus, TaskManager
from planners.reactions.attempts import AttemptLog

from .conftest import Spot, make_kb
from .test_search import HidingExecutor

#: the box stands beside the can, not in front: only the told BLOCKED_BY says it is in the way
TRUTH = {"coffee_can_1": Spot("display_1", 1, 0.0, x=-0.1), "cookie_box_2": Spot("display_1", 1, 0.12, x=-0.1)}
PICK_CAN = Action("PickObject", ("robot_1", "coffee_can_1", "display_1"))


def _picks(report, item: str) -> list:
    return [o for o in report.outcomes if o.action.name == "PickObject" and o.action.args[1] == item]


def test_a_blocker_knocked_by_its_slipped_pick_is_picked_again(planner):
    kb = make_kb({item: "display_1" for item in TRUTH})
    blocked = (Cause.BLOCKED_BY, ("cookie_box_2",))
    executor = HidingExecutor(kb, dict(TRUTH), fail={("PickObject", "coffee_can_1"): [blocked, blocked],
                                                     ("PickObject", "cookie_box_2"): [(Cause.GRASP_LOST, ("cookie_box_2",))]})
    manager = TaskManager(kb, executor, planner=planner)
    manager.post_goal("(on coffee_can_1 counter_1)")
    [report] = manager.run(until_idle=False)
    actions = [str(a) for a in report.actions]
    assert report.status is GoalStatus.ACHIEVED, (report.reason, actions)
    assert [o.cause for o in _picks(report, "coffee_can_1")] == [Cause.BLOCKED_BY, Cause.BLOCKED_BY, None]
    assert [o.cause for o in _picks(report, "cookie_box_2")] == [Cause.GRASP_LOST, None], actions
    assert kb.ask("on_physical", "coffee_can_1", "counter_1") == [{}]


def _blocked(by: str) -> Outcome:
    return Outcome(PICK_CAN, False, Cause.BLOCKED_BY, (by,), f"the best approach collides with {by}")


def test_a_blocker_that_slipped_twice_is_picked_a_third_time(planner):
    """Fulfillment seed 1207: cereal_box_1 blocked cookie_box_2 and slipped from the hand
    twice (each slip chance); the third blame of the blocked pick ended the goal although
    the next pick of the blocker could hold. Each knock gives one more try."""
    kb = make_kb({item: "display_1" for item in TRUTH})
    blocked, slipped = (Cause.BLOCKED_BY, ("cookie_box_2",)), (Cause.GRASP_LOST, ("cookie_box_2",))
    executor = HidingExecutor(kb, dict(TRUTH), fail={("PickObject", "coffee_can_1"): [blocked] * 3,
                                                     ("PickObject", "cookie_box_2"): [slipped, slipped]})
    manager = TaskManager(kb, executor, planner=planner)
    manager.post_goal("(on coffee_can_1 counter_1)")
    [report] = manager.run(until_idle=False)
    actions = [str(a) for a in report.actions]
    assert report.status is GoalStatus.ACHIEVED, (report.reason, actions)
    assert [o.cause for o in _picks(report, "cookie_box_2")] == [Cause.GRASP_LOST, Cause.GRASP_LOST, None], actions
    assert [o.cause for o in _picks(report, "coffee_can_1")][-1] is None


def test_an_item_moved_by_a_failure_gives_its_blames_one_more_try_per_knock():
    log = AttemptLog()
    assert log.failed(_blocked("cookie_box_2"), "coffee_can_1") is None
    log.failure_moved("cookie_box_2")
    assert log.failed(_blocked("cookie_box_2"), "coffee_can_1") is None   # the knock may have cleared it
    log.failure_moved("cookie_box_2")                                     # a second slip: one more try
    assert log.failed(_blocked("cookie_box_2"), "coffee_can_1") is None
    assert log.failed(_blocked("cookie_box_2"), "coffee_can_1") is not None  # blamed again, no knock between


def test_a_failure_that_moved_another_item_keeps_the_count():
    log = AttemptLog()
    log.failed(_blocked("cookie_box_2"), "coffee_can_1")
    log.failure_moved("mug_5")
    assert log.failed(_blocked("cookie_box_2"), "coffee_can_1") is not None


def test_a_knock_adds_its_try_to_those_of_the_set_asides():
    """Blamed, knocked, blamed again, then set aside twice and blamed after each: the fourth
    blame ends it, as the third would without the knock."""
    log = AttemptLog()
    log.failed(_blocked("cookie_box_2"), "coffee_can_1")
    log.failure_moved("cookie_box_2")
    assert log.failed(_blocked("cookie_box_2"), "coffee_can_1") is None
    log.world_changed(moved="cookie_box_2")
    assert log.failed(_blocked("cookie_box_2"), "coffee_can_1") is None
    log.world_changed(moved="cookie_box_2")
    assert log.failed(_blocked("cookie_box_2"), "coffee_can_1") is not None
