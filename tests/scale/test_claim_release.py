"""A goal's claims in the shared store end with the goal: once it is achieved or given up,
its items are free for another robot's later goal (a restock, a new order); an item a goal
still queued names stays claimed. Before, claims were never released, so an item once
ordered by one robot was refused to every other robot for ever."""

from __future__ import annotations

from knowplan import shared_world
from knowplan.engine import Engine

ON_TWO_PLACES = "(and (on tea_box_2 counter_1) (on tea_box_2 display_1))"  # fails before any action


def _claims(engine) -> set[str]:
    return {item for robot in engine.store.robots() for item in robot["claims"]}


def test_an_ended_goal_releases_its_items(tmp_path):
    with Engine("grocery", seed=0, store=str(tmp_path / "store")) as engine:
        engine.post_goal(ON_TWO_PLACES)
        assert _claims(engine) == {"tea_box_2"}
        report = engine.run(until_idle=False)
        assert not report.success and report.actions == []
        assert _claims(engine) == set()


def test_an_item_a_queued_goal_names_stays_claimed(tmp_path):
    with Engine("grocery", seed=0, store=str(tmp_path / "store")) as engine:
        engine.post_goal(ON_TWO_PLACES)
        [first] = engine.manager.run(until_idle=False)
        engine.post_goal("(on tea_box_2 counter_1)")
        engine.post_goal("(on tea_box_1 counter_1)")
        assert shared_world.release_items(engine, [first]) == []
        assert _claims(engine) == {"tea_box_1", "tea_box_2"}
