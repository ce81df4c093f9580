"""A store nobody tuned for: renamed furniture, a declared class, two displays."""

from pathlib import Path

from knowplan.engine import Engine

SCENE = Path(__file__).parent / "scenes" / "renamed_store.yaml"


def _finds(report):
    return [a.action for a in report.actions if a.action.startswith("FindObj")]


def test_an_order_of_a_declared_class_believed_on_the_wrong_shelf_is_found_and_delivered_home():
    with Engine(SCENE, seed=0) as engine:
        assert engine.home == "till_1"
        engine.order("Yogurt")
        report = engine.run(until_idle=False)
        assert report.success, report.summary_text()
        assert _finds(report)[0] == "FindObj(robot_1, yogurt_1, aisle_a)"        # the belief first
        assert _finds(report)[-1] == "FindObj(robot_1, yogurt_1, back_room)"     # then the storage
        assert engine.kb.ask("on_physical", "yogurt_1", "till_1") == [{}]


def test_an_item_with_no_belief_on_a_second_display_is_searched_for_and_found():
    with Engine(SCENE, seed=0) as engine:
        engine.post_goal("(on mug_1 till_1)")
        report = engine.run(until_idle=False)
        assert report.success, report.summary_text()
        assert _finds(report)[-1] == "FindObj(robot_1, mug_1, aisle_b)"
        assert engine.kb.ask("on_physical", "mug_1", "till_1") == [{}]


def test_giving_up_in_a_renamed_store_goes_to_its_home_and_the_report_has_a_summary(tmp_path):
    with Engine(SCENE, seed=0, report_path=tmp_path / "run.jsonl") as engine:
        engine.manager.max_uncover = 0  # looking behind items is covered in tests/task/test_search.py
        engine.order("SoupCan")
        report = engine.run(until_idle=False)
        assert not report.success and report.status == "GAVE_UP"
        searched = {a.split(", ")[-1].rstrip(")") for a in _finds(report)}
        assert searched == {"till_1", "aisle_a", "aisle_b", "back_room"}                # every furniture
        assert "ghost_can_1 not found at aisle_a, aisle_b, back_room, till_1" in report.message
        assert engine.kb.ask("robot_at", "robot_1", "till_1") == [{}]
    assert (tmp_path / "run.jsonl").read_text().splitlines()[-1].startswith('{"type": "summary"')
