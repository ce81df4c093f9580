"""Failure reasoning that generalises: no replanning into an attempt known to fail, items
too wide for the gripper known before the first try, another instance of an ordered class."""

from __future__ import annotations

from planners.actions import Cause
from planners.manager import GoalStatus, TaskManager

from .conftest import ScriptedExecutor, Spot, make_kb


def _picks(report, item):
    return [str(a) for a in report.actions if a.name == "PickObject" and a.args[1] == item]


def test_a_too_wide_occluder_is_planned_around_and_another_instance_is_taken(planner):
    truth = {"coffee_can_1": Spot("display_1", 1, 0.0, x=-0.1), "cookie_box_2": Spot("display_1", 1, 0.0, x=0.08),
             "coffee_can_2": Spot("storage_1", 1, 0.0)}
    believed = {"coffee_can_1": "display_1", "cookie_box_2": "display_1", "coffee_can_2": "storage_1"}
    kb = make_kb(believed)
    blocked = [(Cause.BLOCKED_BY, ("cookie_box_2",))] * 6
    executor = ScriptedExecutor(kb, truth, fail={("PickObject", "coffee_can_1"): blocked})
    manager = TaskManager(kb, executor, planner=planner,
                          grip_problem=lambda item: "cookie_box_2 is too wide" if item == "cookie_box_2" else None)
    manager.order("CoffeeCan")
    [report] = manager.run()
    assert report.status is GoalStatus.ACHIEVED
    assert not any(a.args[1] == "cookie_box_2" for a in report.actions if a.name != "MoveBase")  # never tried
    assert len(_picks(report, "coffee_can_1")) == 2  # tried, retried once, then the other instance
    assert "ordered coffee_can_2 instead" in report.reason
    assert kb.ask("on_physical", "coffee_can_2", "counter_1") == [{}]


def test_an_item_too_wide_to_hold_is_given_up_before_any_try(planner):
    kb = make_kb({"cookie_box_2": "display_1"})
    executor = ScriptedExecutor(kb, {"cookie_box_2": Spot("display_1", 1, 0.0)})
    manager = TaskManager(kb, executor, planner=planner,
                          grip_problem=lambda item: f"{item} is 0.150 m wide" if item == "cookie_box_2" else None)
    manager.post_goal("(on cookie_box_2 counter_1)")
    [report] = manager.run()
    assert report.status is GoalStatus.GAVE_UP
    assert report.actions == [] and "NO_GRASP" in report.reason and "0.150 m wide" in report.reason


def test_a_blame_that_relocation_cannot_cure_ends_after_two_tries(planner):
    # the pick is "blocked by" an item standing on the counter, far away (a wrong blame):
    # the occlusion is stale at once, and the same pick fails again: give up, do not loop
    truth = {"coffee_can_1": Spot("display_1", 1, 0.0), "snack_can_1": Spot("counter_1", 0, 0.3)}
    kb = make_kb({"coffee_can_1": "display_1", "snack_can_1": "counter_1"})
    executor = ScriptedExecutor(kb, truth, fail={("PickObject", "coffee_can_1"): [(Cause.BLOCKED_BY, ("snack_can_1",))] * 8})
    manager = TaskManager(kb, executor, planner=planner)
    manager.post_goal("(on coffee_can_1 counter_1)")
    [report] = manager.run()
    assert report.status is GoalStatus.GAVE_UP
    assert len(_picks(report, "coffee_can_1")) == 2 and report.replans <= 2
    assert "failed 2 times with BLOCKED_BY by snack_can_1" in report.reason


def test_an_unreachable_item_takes_at_most_two_tries_per_base_option(planner):
    truth = {"coffee_can_1": Spot("display_1", 1, 0.0)}
    kb = make_kb({"coffee_can_1": "display_1"})
    executor = ScriptedExecutor(kb, truth, fail={("PickObject", "coffee_can_1"): [(Cause.OUT_OF_REACH, ())] * 10})
    manager = TaskManager(kb, executor, planner=planner)
    manager.post_goal("(on coffee_can_1 counter_1)")
    [report] = manager.run()
    assert report.status in (GoalStatus.GAVE_UP, GoalStatus.FAILED)
    assert report.reason.startswith("out of the arm's reach (OUT_OF_REACH): ")
    assert len(_picks(report, "coffee_can_1")) <= 4
    assert kb.ask("grasped_by", "I", "H") == []
