"""An item the robot cannot move out of the way ends its own option, not the goal: it is told
``unmovable``, skipped, and the search goes on; the goal is given up only when no way to look
remains, with a reason naming it (real KB, real planners, scripted executor)."""

from __future__ import annotations

from planners.actions import Cause
from planners.manager import GoalStatus, TaskManager
from planners.reactions.reactor import Reactor
from planners.reactions.table import load_recovery
from planners.state import UNMOVABLE, symbolic_state
from planners.task import load_domain

from .conftest import SIZES, Spot, make_kb, world_pose
from .test_search import HidingExecutor

#: two boxes in front of the display's middle; the can stands behind the second one
TRUTH = {"coffee_can_1": Spot("display_1", 1, 0.05, x=-0.1), "cookie_box_2": Spot("display_1", 1, 0.0, x=0.08),
         "cookie_box_3": Spot("display_1", 1, 0.12, x=0.08)}
NO_MOTION = [(Cause.MOTION_FAILED, ()), (Cause.MOTION_FAILED, ())]
NO_REACH = [(Cause.OUT_OF_REACH, ())] * 3


def _manager(planner, hides: dict[str, str], fail) -> tuple[TaskManager, HidingExecutor]:
    kb = make_kb({item: "display_1" for item in TRUTH})
    executor = HidingExecutor(kb, dict(TRUTH), fail=fail, hides=hides)
    return TaskManager(kb, executor, planner=planner), executor


def _picks(report, item: str) -> list:
    return [o for o in report.outcomes if o.action.name == "PickObject" and o.action.args[1] == item]


def test_a_hider_that_cannot_be_picked_is_skipped_and_the_next_one_uncovers_the_item(planner):
    """The box first on the line of sight is out of reach twice: the other box is moved aside
    and the can behind it delivered (the goal was given up here before)."""
    manager, _ = _manager(planner, {"coffee_can_1": "cookie_box_3"}, {("PickObject", "cookie_box_2"): list(NO_REACH)})
    manager.post_goal("(on coffee_can_1 counter_1)")
    [report] = manager.run(until_idle=False)
    actions = [str(a) for a in report.actions]
    assert report.status is GoalStatus.ACHIEVED, (report.reason, actions)
    assert [o.cause for o in _picks(report, "cookie_box_2")] == [Cause.OUT_OF_REACH, Cause.OUT_OF_REACH]
    assert "ReleaseAside(robot_1, cookie_box_3, display_1, coffee_can_1, coffee_can_1)" in actions
    assert manager.kb.ask("on_physical", "coffee_can_1", "counter_1") == [{}]


def test_with_every_hider_unmovable_the_reason_names_them(planner):
    """Both boxes are out of reach: nowhere is left to look, and the give-up says which items
    could not be moved and why; neither is tried again after the other (the base moved)."""
    fail = {("PickObject", box): list(NO_REACH) for box in ("cookie_box_2", "cookie_box_3")}
    manager, _ = _manager(planner, {"coffee_can_1": "cookie_box_3"}, fail)
    manager.post_goal("(on coffee_can_1 counter_1)")
    [report] = manager.run(until_idle=False)
    assert report.status is GoalStatus.GAVE_UP
    assert report.reason.startswith("coffee_can_1 not found at "), report.reason
    assert "could not be moved out of the way: cookie_box_2: " in report.reason
    assert "cookie_box_3: PickObject(robot_1, cookie_box_3, display_1) failed 2 times with OUT_OF_REACH" \
        in report.reason
    for box in ("cookie_box_2", "cookie_box_3"):
        assert len(_picks(report, box)) == 2
    assert not any(a.name == "ReleaseAside" for a in report.actions)
    assert manager.kb.ask("grasped_by", "I", "H") == []


def test_an_occluder_that_cannot_be_moved_ends_the_goal_naming_it(planner):
    """The can's pick is blocked by a box the robot cannot pick up (moving the other box aside
    changed the world: the box is tried again, twice): the can is tried once more, and the
    reason names the blocker as unmovable."""
    fail = {("PickObject", "coffee_can_1"): [(Cause.BLOCKED_BY, ("cookie_box_2",))] * 4,
            ("PickObject", "cookie_box_2"): NO_MOTION * 3}
    manager, _ = _manager(planner, {}, fail)
    manager.post_goal("(on coffee_can_1 counter_1)")
    [report] = manager.run(until_idle=False)
    assert report.status is GoalStatus.GAVE_UP
    assert [o.cause for o in _picks(report, "coffee_can_1")] == [Cause.BLOCKED_BY] * 3
    assert [o.cause for o in _picks(report, "cookie_box_2")] == [Cause.MOTION_FAILED] * 4
    assert "BLOCKED_BY by cookie_box_2" in report.reason
    assert "(could not be moved out of the way: cookie_box_2: PickObject(robot_1, cookie_box_2, display_1) failed " \
           "2 times with MOTION_FAILED)" in report.reason


def _told_kb():
    kb = make_kb({item: "display_1" for item in TRUTH})
    for item, spot in TRUTH.items():
        if item != "coffee_can_1":
            kb.perceive(item, None, world_pose(spot, SIZES["CookieBox"]), SIZES["CookieBox"], time=1.0)
    for place in ("display_1", "storage_1"):
        kb.tell("not_found", "coffee_can_1", place)
    return kb, Reactor(kb, load_recovery(load_domain("fulfillment")))


def test_an_unmovable_hider_is_skipped_until_seen_elsewhere_or_the_base_moves():
    kb, reactor = _told_kb()
    assert ("next_in_way", "cookie_box_2", "coffee_can_1") in symbolic_state(kb).facts
    reactor.unmovable("cookie_box_2", "robot_1")
    assert ("next_in_way", "cookie_box_3", "coffee_can_1") in symbolic_state(kb).facts  # the next hider
    kb.perceive("cookie_box_2", None, world_pose(TRUTH["cookie_box_2"], SIZES["CookieBox"]), SIZES["CookieBox"],
                time=5.0)
    reactor.ledger.sweep()  # seen again where it stood: still unmovable
    assert kb.ask(UNMOVABLE, "cookie_box_2", "robot_1") == [{}]
    moved = Spot("display_1", 1, 0.3, x=0.08)
    kb.perceive("cookie_box_2", None, world_pose(moved, SIZES["CookieBox"]), SIZES["CookieBox"], time=6.0)
    reactor.ledger.sweep()  # seen elsewhere (a neighbour's grasp pushed it)
    assert kb.ask(UNMOVABLE, "X", "robot_1") == []
    reactor.unmovable("cookie_box_2", "robot_1")
    pose = kb.pose_of("robot_1")
    kb.set_robot_base(type(pose).from_xyz_yaw(pose.position[0], pose.position[1] + 0.5, 0.0, pose.yaw), time=7.0)
    reactor.ledger.sweep()  # the base stands elsewhere: another viewpoint, another reach
    assert kb.ask(UNMOVABLE, "X", "robot_1") == []
