"""Recovery from failures the benchmark met: an occluder that cannot be set down aside,
and a base target the base cannot reach (real KB, real planners, scripted executor)."""

from __future__ import annotations

from planners.actions import Cause
from planners.manager import GoalStatus, TaskManager

from .conftest import ScriptedExecutor, Spot, make_kb

OCCLUDED = {"coffee_can_1": Spot("display_1", 1, 0.0, x=-0.1), "cookie_box_2": Spot("display_1", 1, 0.0, x=0.08)}
BLOCKED = (Cause.BLOCKED_BY, ("cookie_box_2",))


def _world(truth, **options):
    kb = make_kb({item: "display_1" for item in truth})
    return kb, ScriptedExecutor(kb, dict(truth), **options)


def _strs(report):
    return [str(a) for a in report.actions]


def test_failed_release_aside_puts_the_occluder_elsewhere_and_delivers_the_target(planner):
    fail = {("PickObject", "coffee_can_1"): [BLOCKED],
            ("ReleaseAside", "cookie_box_2"): [(Cause.MOTION_FAILED, ("display_1",))]}
    kb, executor = _world(OCCLUDED, fail=fail)
    manager = TaskManager(kb, executor, planner=planner)
    manager.order("CoffeeCan")
    [report] = manager.run()
    assert report.status is GoalStatus.ACHIEVED, (report.reason, _strs(report))
    actions = _strs(report)
    failed = actions.index("ReleaseAside(robot_1, cookie_box_2, display_1, coffee_can_1, coffee_can_1)")
    assert report.outcomes[failed].cause is Cause.MOTION_FAILED
    # the occluder is set down somewhere else (not from the same base pose onto the same shelf) ...
    aside = [i for i, a in enumerate(actions) if a.startswith("ReleaseAside(robot_1, cookie_box_2") and i > failed]
    assert len(aside) == 1 and report.outcomes[aside[0]].success
    assert actions[aside[0] - 1].startswith("MoveBase(robot_1, cookie_box_2, ")
    # ... then the target is picked and delivered
    assert actions[-3:] == ["PickObject(robot_1, coffee_can_1, display_1)", "MoveBase(robot_1, coffee_can_1, counter_1)",
                            "ReleaseObject(robot_1, coffee_can_1, counter_1)"]
    assert kb.ask("on_physical", "coffee_can_1", "counter_1") == [{}]
    assert executor.truth["cookie_box_2"] is not None and kb.ask("grasped_by", "X", "H") == []
    assert kb.ask("occludes", "O", "coffee_can_1") == [] and kb.ask("no_release", "T", "F") == []
    assert report.replans == 2


def test_release_aside_failing_everywhere_but_one_place_still_clears_the_target(planner):
    """Every other furniture refuses the occluder: it ends where there is room, the target follows."""
    refuse = [(Cause.MOTION_FAILED, ())] * 3
    fail = {("PickObject", "coffee_can_1"): [BLOCKED], ("ReleaseAside", "cookie_box_2"): list(refuse)}
    kb, executor = _world(OCCLUDED, fail=fail)
    manager = TaskManager(kb, executor, planner=planner)
    manager.order("CoffeeCan")
    [report] = manager.run(until_idle=False)  # the moved occluder may leave a restock due
    assert report.status is GoalStatus.ACHIEVED, (report.reason, _strs(report))
    asides = [(str(o.action), o.success) for o in report.outcomes if o.action.name == "ReleaseAside"]
    assert [ok for _, ok in asides] == [False, False, False, True]
    tried = [(o.action.args[2], report.outcomes[i - 1].action.args[2] if report.outcomes[i - 1].action.name == "MoveBase" else "")
             for i, o in enumerate(report.outcomes) if o.action.name == "ReleaseAside"]
    assert len(set(tried)) == 4  # never the same base target and furniture twice
    assert kb.ask("on_physical", "coffee_can_1", "counter_1") == [{}]


def test_repeated_base_blocked_approaches_from_the_furniture_front(planner):
    fail = {("MoveBase", "coffee_can_1"): [(Cause.BASE_BLOCKED, ("cereal_box_2",))] * 2}
    kb, executor = _world({"coffee_can_1": Spot("display_1", 1, 0.0)}, fail=fail)
    manager = TaskManager(kb, executor, planner=planner)
    manager.order("CoffeeCan")
    [report] = manager.run()
    assert report.status is GoalStatus.ACHIEVED, (report.reason, _strs(report))
    actions = _strs(report)
    blocked = [i for i, o in enumerate(report.outcomes) if o.cause is Cause.BASE_BLOCKED]
    assert len(blocked) == 2 and all(actions[i].endswith(", coffee_can_1)") for i in blocked)
    # the third approach is not the same base goal: the display front, then the pick
    assert actions[blocked[-1] + 1] == "MoveBase(robot_1, display_1, display_1)"
    assert actions[blocked[-1] + 2] == "PickObject(robot_1, coffee_can_1, display_1)"
    assert kb.ask("on_physical", "coffee_can_1", "counter_1") == [{}]
    assert report.replans == 2


def test_base_blocked_everywhere_gives_up_with_the_reason(planner):
    def block_display(executor, action, outcome):  # the box falls in front of the shelf after the look
        if action.name == "FindObj" and outcome.success:
            executor.fail[("MoveBase", "display_1")] = [(Cause.BASE_BLOCKED, ("cereal_box_2",))] * 10

    fail = {("MoveBase", "coffee_can_1"): [(Cause.BASE_BLOCKED, ("cereal_box_2",))] * 10}
    kb, executor = _world({"coffee_can_1": Spot("display_1", 1, 0.0)}, fail=fail, on_action=block_display)
    manager = TaskManager(kb, executor, planner=planner)
    manager.order("CoffeeCan")
    [report] = manager.run()
    assert report.status is GoalStatus.FAILED
    assert "cannot reach" in report.reason and "coffee_can_1" in report.reason
    assert "coffee_can_1: scripted base_blocked" in report.reason  # the failed move's own message: why
    assert report.replans <= 4 < manager.max_replans  # bounded, well before the replan limit
    blocked = [str(o.action) for o in report.outcomes if o.cause is Cause.BASE_BLOCKED]
    assert len(blocked) == 4 and len(set(blocked)) == 2  # each base goal twice, never more
    assert str(report.actions[-1]).startswith("MoveBase(robot_1, display_1, counter_1)")  # back home
    assert kb.ask("base_blocked", "R", "T") == []  # told for that goal only
