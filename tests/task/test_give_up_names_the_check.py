"""A pick given up with nothing movable in the way is named for what its checks found: out of
the arm's reach only when the TMI's reach checks said so (OUT_OF_REACH); motions that failed
otherwise (MOTION_FAILED: a planner without a path, a hand line that could not be followed)
are not called out of reach. Either reason carries the TMI's last message, which says which
check or stage failed (issues 25, 30)."""

from __future__ import annotations

from planners.actions import Action, Cause, Outcome
from planners.reactions.attempts import AttemptLog

PICK = Action("PickObject", ("robot_1", "cookie_box_2", "display_1"))


def _exhausted(cause: Cause, message: str):
    log = AttemptLog()
    outcome = Outcome.failed(PICK, cause, message)
    assert log.failed(outcome, "cookie_box_2") is None
    return log.failed(outcome, "cookie_box_2")


def test_an_unblocked_pick_whose_motions_failed_is_not_called_out_of_reach():
    message = "PickObject: cookie_box_2: no motion found in 22 tries (ik_collision: 11, plan: 11)"
    reason = _exhausted(Cause.MOTION_FAILED, message).describe(2, "pick")
    assert reason.startswith("no arm motion found, nothing movable in the way (MOTION_FAILED): ")
    assert "out of the arm's reach" not in reason and "OUT_OF_REACH" not in reason
    assert reason.endswith(f"({message})")                 # the stages the motions failed at


def test_an_item_the_reach_checks_found_unreachable_is_out_of_reach_with_the_check():
    message = ("PickObject: cookie_box_2: reach pre-check (grasp): every arm configuration reaching it hits "
               "the furniture or the robot from this base pose (11 approach yaws)")
    reason = _exhausted(Cause.OUT_OF_REACH, message).describe(2, "pick")
    assert reason.startswith("out of the arm's reach (OUT_OF_REACH): ")
    assert "reach pre-check (grasp)" in reason


def test_a_blocked_pick_is_never_out_of_reach():
    log = AttemptLog()
    outcome = Outcome.failed(PICK, Cause.BLOCKED_BY, "collides with cookie_box_1", objects=("cookie_box_1",))
    log.failed(outcome, "cookie_box_2")
    reason = log.failed(outcome, "cookie_box_2").describe(2, "pick")
    assert "reach" not in reason.split(";")[0] and "by cookie_box_1" in reason
