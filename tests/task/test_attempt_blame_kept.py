"""The attempt log through a relocation of the very item an attempt blamed: the same blame after
that item was set aside means the move did not clear the way. Such an attempt is kept (one
more failure allowed, for a set-aside farther off) instead of being forgotten like every other
attempt when something moves; a generated store set a sponge aside seven times beside the
bowl it blocked, until the replan limit."""

from __future__ import annotations

from planners.actions import Action, Cause, Outcome
from planners.reactions.attempts import AttemptLog

PICK = Action("PickObject", ("robot_1", "bowl_4", "shelf_1"))


def _blocked(by: str) -> Outcome:
    return Outcome(PICK, False, Cause.BLOCKED_BY, (by,), f"the best approach collides with {by}")


def test_a_blocker_set_aside_and_blamed_again_three_times_exhausts_the_pick():
    log = AttemptLog()
    assert log.failed(_blocked("sponge_4"), "bowl_4") is None
    log.world_changed(moved="sponge_4")          # picked and set aside
    assert log.failed(_blocked("sponge_4"), "bowl_4") is None   # one more chance, farther off
    log.world_changed(moved="sponge_4")
    exhausted = log.failed(_blocked("sponge_4"), "bowl_4")
    assert exhausted is not None and exhausted.objects == ("sponge_4",)


def test_moving_anything_else_opens_every_attempt_again():
    log = AttemptLog()
    log.failed(_blocked("sponge_4"), "bowl_4")
    log.world_changed(moved="mug_5")
    assert not log.counts and not log.kept
    assert log.failed(_blocked("sponge_4"), "bowl_4") is None
    log.world_changed()                          # a new goal, or an item of unknown kind moved
    assert not log.counts


def test_another_blocker_after_the_move_is_a_new_attempt():
    log = AttemptLog()
    log.failed(_blocked("sponge_4"), "bowl_4")
    log.world_changed(moved="sponge_4")
    assert log.failed(_blocked("snack_can_8"), "bowl_4") is None
    assert log.failed(_blocked("snack_can_8"), "bowl_4") is not None  # the plain limit of 2
