"""A hider whose set-aside failed while it is still in the hand has left the spot where it
hid the sought item all the same: the place is looked at again (recovery.yaml: relocate's
``when_held`` lists run ``uncovered``). Before, the not-found belief outlived the move: the
robot put the hider down elsewhere, searched the other places and gave up (generated
tabletop 14009, juice_bottle_7 behind water_bottle_8)."""

from __future__ import annotations

import pytest

from planners.actions import Cause
from planners.manager import GoalStatus, TaskManager

from .conftest import Spot
from .test_search import _world


@pytest.mark.parametrize("cause", [Cause.BLOCKED_BY, Cause.OUT_OF_REACH, Cause.MOTION_FAILED])
def test_a_hider_still_held_after_a_failed_set_aside_uncovers_its_place(planner, cause):
    truth = {"coffee_can_1": Spot("display_1", 1, 0.0, x=-0.1), "cookie_box_2": Spot("display_1", 1, 0.0, x=0.08),
             "cookie_box_3": Spot("display_1", 1, 0.3, x=0.08)}
    kb, executor = _world(truth, {"coffee_can_1": "cookie_box_2"}, {i: "display_1" for i in truth})
    blamed = ("cookie_box_3",) if cause is Cause.BLOCKED_BY else ()
    executor.fail = {("ReleaseAside", "cookie_box_2"): [(cause, blamed)] * 4}
    manager = TaskManager(kb, executor, planner=planner)
    manager.post_goal("(on coffee_can_1 counter_1)")
    [report] = manager.run()
    actions = [str(a) for a in report.actions]
    assert report.status is GoalStatus.ACHIEVED, (report.reason, actions)
    failed = next(i for i, o in enumerate(report.outcomes) if o.action.name == "ReleaseAside" and not o.success)
    later_finds = [a for a in actions[failed + 1:] if a.startswith("FindObj(robot_1, coffee_can_1")]
    assert later_finds and later_finds[0] == "FindObj(robot_1, coffee_can_1, display_1)", actions
    # looked at again before any other hider was moved (before: cookie_box_3 was moved too)
    assert not any(a.startswith("PickObject(robot_1, cookie_box_3") for a in actions), actions
    assert kb.ask("on_physical", "coffee_can_1", "counter_1") == [{}]
