"""Looking is not achieving; a goal true at the start costs nothing; a held occluder can always
be set down somewhere; a move that keeps failing ends like any other attempt (real KB, real
planners, scripted executor)."""

from __future__ import annotations

import pytest

from core.errors import PlanNotFound
from planners.actions import Cause
from planners.manager import GoalStatus, TaskManager
from planners.reactions.reactor import Reactor
from planners.reactions.table import load_recovery
from planners.state import symbolic_state
from planners.task import load_domain, plan_names

from .conftest import HAND, SIZES, ScriptedExecutor, Spot, make_kb, world_pose


def _see(kb, item: str, spot: Spot, time: float = 1.0) -> None:
    cls = "".join(part.capitalize() for part in item.split("_")[:-1])
    kb.perceive(item, cls, world_pose(spot, SIZES[cls]), SIZES[cls], time=time)


def _declared(kb):
    """``kb`` with the facts the Task Manager tells declared (as its Reactor does)."""
    Reactor(kb, load_recovery(load_domain("fulfillment")))
    return kb


def test_a_look_does_not_satisfy_an_on_goal(planner):
    """Believed on the counter, not seen yet: after FindObj the plan still picks and releases."""
    kb = _declared(make_kb({"coffee_can_1": "counter_1"}))
    state = symbolic_state(kb)
    assert ("candidate", "coffee_can_1", "counter_1") in state.facts
    plan = planner.plan(state, "(on coffee_can_1 counter_1)")
    names = plan_names(plan)
    assert names[0] == "FindObj" and "PickObject" in names and names[-1] == "ReleaseObject", names
    assert str(plan.actions[-1]) == "ReleaseObject(robot_1, coffee_can_1, counter_1)"


def test_a_goal_true_at_the_start_runs_no_action(planner):
    kb = make_kb({"coffee_can_1": "display_1"})
    _see(kb, "coffee_can_1", Spot("counter_1", 0, 0.0))
    executor = ScriptedExecutor(kb, {"coffee_can_1": Spot("counter_1", 0, 0.0)})
    manager = TaskManager(kb, executor, planner=planner)
    manager.post_goal("(on coffee_can_1 counter_1)")
    [report] = manager.run(until_idle=False)
    assert report.status is GoalStatus.ACHIEVED
    assert report.actions == [] and executor.log == []


def test_an_item_seen_where_it_is_wanted_is_not_carried_there_again(planner):
    """Believed on the counter and there: the look shows the goal holds; nothing is picked."""
    kb = make_kb({"coffee_can_1": "counter_1"})
    executor = ScriptedExecutor(kb, {"coffee_can_1": Spot("counter_1", 0, 0.0)})
    manager = TaskManager(kb, executor, planner=planner)
    manager.post_goal("(on coffee_can_1 counter_1)")
    [report] = manager.run(until_idle=False)
    assert report.status is GoalStatus.ACHIEVED, report.reason
    assert [str(a) for a in report.actions] == ["FindObj(robot_1, coffee_can_1, counter_1)"]


def test_a_look_does_not_reopen_a_blocked_base_target(planner):
    kb = make_kb({"coffee_can_1": "display_1"})
    manager = TaskManager(kb, ScriptedExecutor(kb, {}), planner=planner)  # declares the told facts
    kb.tell("base_blocked", manager.robot, "coffee_can_1")
    state = symbolic_state(kb)
    assert ("approach_open", "coffee_can_1") not in state.facts and ("approach_open", "display_1") in state.facts
    with pytest.raises(PlanNotFound):  # FindObj would make can_approach true again; approach_open stays false
        planner.plan(state, "(holding coffee_can_1)")


def _held_occluder_kb():
    """The box, picked because it stood in front of the can, is in the hand; the base is at the counter."""
    kb = make_kb({"coffee_can_1": "display_1", "cookie_box_2": "display_1"})
    _see(kb, "coffee_can_1", Spot("display_1", 1, 0.0, x=-0.1))
    _see(kb, "cookie_box_2", Spot("display_1", 1, 0.0, x=0.08))
    kb.grasped("cookie_box_2", HAND, time=2.0)
    kb.tell("occludes", "cookie_box_2", "coffee_can_1")  # the computed one needs the box on the shelf
    return _declared(kb)


def test_a_held_occluder_away_from_its_spot_may_be_set_down_at_any_furniture_front(planner):
    kb = _held_occluder_kb()
    state = symbolic_state(kb)
    assert not [f for f in state.facts if f[0] == "release_from" and f[1] == "cookie_box_2"]
    assert {f for f in state.facts if f[0] == "release_from"} == {
        ("release_from", p, p) for p in ("counter_1", "display_1", "storage_1")}
    plan = planner.plan(state, "(on coffee_can_1 counter_1)")  # was proven unsolvable
    actions = [str(a) for a in plan.actions]
    aside = next(a for a in plan.actions if a.name == "ReleaseAside")
    assert aside.args[1] == "cookie_box_2" and actions.index(str(aside)) < actions.index(
        "PickObject(robot_1, coffee_can_1, display_1)")
    assert actions[-1] == "ReleaseObject(robot_1, coffee_can_1, counter_1)"


def test_a_held_occluder_with_the_base_close_to_it_goes_back_where_it_came_from(planner):
    kb = _held_occluder_kb()
    kb.tell("base_near", "robot_1", "cookie_box_2")
    state = symbolic_state(kb)
    assert {f for f in state.facts if f[0] == "release_from"} == {("release_from", "cookie_box_2", "display_1")}
    plan = planner.plan(state, "(on coffee_can_1 counter_1)")
    assert str(plan.actions[0]) == "ReleaseAside(robot_1, cookie_box_2, display_1, coffee_can_1, coffee_can_1)"


def test_a_base_move_that_keeps_failing_is_stopped_by_the_attempt_log(planner):
    fail = {("MoveBase", "coffee_can_1"): [(Cause.MOTION_FAILED, ())] * 10}
    kb = make_kb({"coffee_can_1": "display_1"})
    executor = ScriptedExecutor(kb, {"coffee_can_1": Spot("display_1", 1, 0.0)}, fail=fail)
    manager = TaskManager(kb, executor, planner=planner)
    manager.order("CoffeeCan")
    [report] = manager.run(until_idle=False)
    failed = [str(o.action) for o in report.outcomes if not o.success]
    assert failed == ["MoveBase(robot_1, display_1, coffee_can_1)"] * 2
    assert report.status is GoalStatus.GAVE_UP
    assert "MoveBase(robot_1, display_1, coffee_can_1) failed 2 times with MOTION_FAILED" in report.reason
    assert report.replans < manager.max_replans
    assert str(report.actions[-1]) == "MoveBase(robot_1, display_1, counter_1)"  # home, empty-handed
